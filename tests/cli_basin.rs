//! `dipc basin`'s contract (the summary line's keys, a CSV row per start,
//! reproducible from the seed, one-line errors), `simulate --json`'s
//! `catches`, and sweep axes over initial-state components.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use std::collections::HashMap;
use std::process::Output;

use common::cli::{dipc, read_json, rows, tmp};

/// The `key=value` pairs of the last stdout line.
fn summary(out: &Output) -> HashMap<String, String> {
    let stdout = String::from_utf8_lossy(&out.stdout);
    let last = stdout.trim_end().lines().last().unwrap_or_default();
    last.split_whitespace()
        .filter_map(|kv| kv.split_once('='))
        .map(|(k, v)| (k.to_owned(), v.to_owned()))
        .collect()
}

#[test]
fn basin_ends_with_the_summary_line_and_writes_a_row_per_start() {
    let csv = tmp("basin.csv");
    let args = [
        "basin",
        "--preset",
        "paper",
        "--starts",
        "12",
        "--seed",
        "4",
        "--t-end",
        "15",
        "--threads",
        "1",
        "--csv",
    ];
    let mut a = args.to_vec();
    a.push(csv.to_str().unwrap());
    let out = dipc(&a);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = summary(&out);
    let keys = [
        "starts",
        "stabilised",
        "runaways",
        "t_stab_median",
        "t_stab_p90",
        "max_abs_x_p90",
        "max_abs_u1_p90",
        "wall_ms",
    ];
    for k in keys {
        assert!(s.contains_key(k), "missing {k} in {s:?}");
    }
    assert_eq!(s["starts"], "12");
    let stabilised: usize = s["stabilised"].parse().unwrap();
    assert!(stabilised <= 12);
    let (header, rows) = rows(&csv);
    assert_eq!(rows.len(), 12);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let in_csv = rows
        .iter()
        .filter(|row| row[col("stabilised")] == "true")
        .count();
    assert_eq!(in_csv, stabilised, "the CSV and the summary agree");
    // Starts lie in the documented box.
    for row in &rows {
        let v = |name: &str| row[col(name)].parse::<f64>().unwrap();
        assert!(v("x0").abs() <= 0.3 && v("xdot0").abs() <= 1.0);
        assert!(v("th1dot0").abs() <= 10.0 && v("th2dot0").abs() <= 40.0);
    }
    // The same seed gives the same starts and results; another seed not.
    let again = dipc(&a);
    let s2 = summary(&again);
    for k in ["stabilised", "runaways", "t_stab_median", "max_abs_u1_p90"] {
        assert_eq!(s[k], s2[k], "{k}");
    }
    let other = dipc(&["basin", "--starts", "12", "--seed", "5", "--t-end", "15"]);
    assert_ne!(summary(&other)["max_abs_u1_p90"], s["max_abs_u1_p90"]);
}

#[test]
fn basin_rejects_bad_input_in_one_line() {
    for args in [
        vec!["basin", "--starts", "0"],
        vec!["basin", "--t-end", "-1"],
        vec!["basin", "--gain", "k9=1"],
        vec!["basin", "--param", "m1=-1"],
    ] {
        let out = dipc(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    }
}

#[test]
fn simulate_json_lists_every_catch_and_t_lqr_is_the_first() {
    let json = tmp("catches.json");
    let out = dipc(&[
        "simulate",
        "--preset",
        "paper",
        "--quiet",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let v = read_json(&json);
    let catches = v["catches"].as_array().expect("catches is a list");
    assert_eq!(catches.len(), 1, "the paper run catches once");
    assert_eq!(catches[0], v["t_lqr"]);
}

#[test]
fn sweep_axes_take_initial_state_components() {
    let csv = tmp("basin-map.csv");
    let out = dipc(&[
        "sweep",
        "--x",
        "th1_0=1.4:1.7:2",
        "--y",
        "th2dot0=-10:10:2",
        "--t-end",
        "12",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (header, rows) = rows(&csv);
    assert_eq!(&header[..2], ["th1_0", "th2dot0"]);
    assert_eq!(rows.len(), 4);
    // Different starts give different runs.
    let t_lqr: Vec<&str> = rows.iter().map(|row| row[3].as_str()).collect();
    assert!(t_lqr.windows(2).any(|w| w[0] != w[1]), "{t_lqr:?}");
}

/// Issue 23: the summary's `runaways=` counts the runs whose largest E2
/// passed `runaway_level`, as the CSV's column and the library's runs of the
/// same starts say. The cart-energy baseline runs away from most starts of
/// the box, not all, so a count stuck at 0 or at every start shows.
#[test]
fn basin_counts_the_runaways_of_its_starts() {
    use dipc::control::ControllerKind;
    use dipc::sim::{Preset, Scenario};
    use dipc::study::basin::{run_from, StartBox};
    let csv = tmp("basin_runaways.csv");
    let out = dipc(&[
        "basin",
        "--controller",
        "cart-energy",
        "--starts",
        "16",
        "--seed",
        "1",
        "--t-end",
        "8",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let runaways: usize = summary(&out)["runaways"].parse().unwrap();
    let (header, rows) = rows(&csv);
    let col = header.iter().position(|h| h == "runaway").unwrap();
    let in_csv = rows.iter().filter(|row| row[col] == "true").count();
    assert_eq!(runaways, in_csv, "the summary and the CSV agree");
    let base = Scenario {
        controller: ControllerKind::CART_ENERGY,
        t_end: 8.0,
        ..Preset::Paper.scenario()
    };
    let here = StartBox::default()
        .starts(1, 16)
        .iter()
        .filter(|s| run_from(&base, **s).runaway())
        .count();
    assert_eq!(runaways, here, "the library's runs of the same starts");
    assert!(runaways > 0 && runaways < 16, "{runaways} of 16");
}
