//! Running the built `dipc` binary, for the CLI tests (native only).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs `dipc` with `args`.
pub fn dipc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dipc"))
        .args(args)
        .output()
        .expect("run dipc")
}

/// A path in a directory of this test process's own.
pub fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dipc-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A CSV file's header and rows, as strings.
pub fn rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(str::to_owned).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(str::to_owned).collect())
        .collect();
    (header, rows)
}

/// A JSON file, parsed.
pub fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}
