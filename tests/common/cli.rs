//! Running the built `dipc` binary, for the CLI tests (native only).

use std::path::PathBuf;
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
