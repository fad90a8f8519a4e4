//! Dependency hygiene, offline (`cargo metadata --offline --locked`): every
//! crate in the tree (all targets, all features, dev-dependencies too) has
//! a licence expression the allow-list satisfies, and the big crates
//! (wgpu, egui, nalgebra, …) appear in one version only. The licence table
//! is written to target/licenses.txt.
#![cfg(not(target_arch = "wasm32"))]

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

/// Licences this MIT OR Apache-2.0 project may ship. MPL-2.0 is file-level
/// copyleft (allowed: we do not modify such crates); fonts come under
/// OFL-1.1 and the Ubuntu font licence.
const ALLOWED: [&str; 14] = [
    "MIT",
    "Apache-2.0",
    "Apache-2.0 WITH LLVM-exception",
    "Zlib",
    "Unlicense",
    "BSL-1.0",
    "BSD-2-Clause",
    "BSD-3-Clause",
    "0BSD",
    "ISC",
    "MPL-2.0",
    "Unicode-3.0",
    "OFL-1.1",
    "Ubuntu-font-1.0",
];

/// Crates that must not appear twice (each is large).
const SINGLE: [&str; 9] = [
    "wgpu",
    "wgpu-core",
    "wgpu-hal",
    "naga",
    "egui",
    "epaint",
    "eframe",
    "nalgebra",
    "winit",
];

/// Does an SPDX expression (`A OR (B AND C)`, `A/B`, `X WITH Y`) hold
/// under the allow-list?
fn allowed(expr: &str) -> bool {
    let spaced = expr
        .replace('/', " OR ")
        .replace('(', " ( ")
        .replace(')', " ) ");
    let tokens: Vec<&str> = spaced.split_whitespace().collect();
    let mut pos = 0;
    let ok = or(&tokens, &mut pos);
    ok && pos == tokens.len()
}

fn or(t: &[&str], pos: &mut usize) -> bool {
    let mut ok = and(t, pos);
    while t.get(*pos) == Some(&"OR") {
        *pos += 1;
        ok |= and(t, pos);
    }
    ok
}

fn and(t: &[&str], pos: &mut usize) -> bool {
    let mut ok = atom(t, pos);
    while t.get(*pos) == Some(&"AND") {
        *pos += 1;
        ok &= atom(t, pos);
    }
    ok
}

fn atom(t: &[&str], pos: &mut usize) -> bool {
    match t.get(*pos) {
        Some(&"(") => {
            *pos += 1;
            let ok = or(t, pos);
            if t.get(*pos) == Some(&")") {
                *pos += 1;
            }
            ok
        }
        Some(id) => {
            *pos += 1;
            let mut name = id.to_string();
            if t.get(*pos) == Some(&"WITH") {
                name = format!("{name} WITH {}", t.get(*pos + 1).unwrap_or(&""));
                *pos += 2;
            }
            ALLOWED.contains(&name.as_str())
        }
        None => false,
    }
}

#[test]
fn the_expression_parser_reads_spdx() {
    assert!(allowed("MIT OR Apache-2.0"));
    assert!(allowed("(MIT OR Apache-2.0) AND Unicode-3.0"));
    assert!(allowed("Apache-2.0 OR GPL-2.0-only"));
    assert!(allowed("MIT/Apache-2.0"));
    assert!(!allowed("GPL-3.0-only"));
    assert!(!allowed("MIT AND GPL-2.0-only"));
    assert!(!allowed(""));
}

#[test]
fn licences_are_allowed_and_big_crates_are_not_duplicated() {
    let out = Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--offline", "--locked"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mut table = String::new();
    let mut bad = Vec::new();
    let mut versions: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for p in meta["packages"].as_array().unwrap() {
        let (name, version) = (p["name"].as_str().unwrap(), p["version"].as_str().unwrap());
        let license = p["license"].as_str().unwrap_or("");
        table.push_str(&format!("{name} {version}\t{license}\n"));
        if !allowed(license) {
            bad.push(format!("{name} {version}: `{license}`"));
        }
        versions
            .entry(name.to_owned())
            .or_default()
            .insert(version.to_owned());
    }
    let target = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target");
    std::fs::create_dir_all(&target).unwrap();
    std::fs::write(target.join("licenses.txt"), &table).unwrap();
    assert!(
        bad.is_empty(),
        "licences outside the allow-list:\n{}",
        bad.join("\n")
    );
    for name in SINGLE {
        let v = versions.get(name).map_or(0, BTreeSet::len);
        assert!(v <= 1, "{name} in {v} versions: {:?}", versions[name]);
    }
    assert!(versions.contains_key("wgpu") && versions.contains_key("nalgebra"));
}
