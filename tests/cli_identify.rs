//! The rig loop through the built binary (issue 38): `excite`, `simulate
//! --inputs --rig-log` on a bench the excitation was not designed on,
//! `identify` with `--believe-args` and `--json`, and the one-line refusals
//! (exit 2) of bad logs, maps and flags.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::cli::{dipc, tmp};

/// Exit 2 and one line on stderr that contains `says`.
fn refused(args: &[&str], says: &str) {
    let out = dipc(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(says), "{args:?}: {err}");
}

#[test]
fn the_rig_loop_identifies_a_bench_and_writes_its_model() {
    let (ex, log, json) = (tmp("excite.csv"), tmp("bench.csv"), tmp("fit.json"));
    let ex_s = ex.to_str().unwrap();
    let out = dipc(&[
        "excite",
        "--preset",
        "rig",
        "--duration",
        "20",
        "--out",
        ex_s,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bench = [
        "--param",
        "m0=1.43",
        "--param",
        "m2=0.08",
        "--param",
        "l1=0.4345",
        "--param",
        "c0=1.5",
        "--param",
        "b0=3",
    ];
    let run = tmp("run.json");
    let mut args = vec![
        "simulate",
        "--preset",
        "rig",
        "--inputs",
        ex_s,
        "--t-end",
        "20",
        "--quiet",
        // From hanging at rest, as a bench plays it.
        "--init=0,0,-1.5707963267948966,0,0,0",
        "--json",
        run.to_str().unwrap(),
    ];
    args.extend(bench);
    args.extend(["--rig-log", log.to_str().unwrap()]);
    let out = dipc(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = dipc(&[
        "identify",
        log.to_str().unwrap(),
        "--preset",
        "rig",
        "--fix",
        "m2=0.08",
        "--believe-args",
        "--json",
        json.to_str().unwrap(),
    ]);
    let report = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{report}");
    assert!(report.contains("every combination excited"), "{report}");
    // stdout: the flags alone, for `$(dipc identify … --believe-args)`.
    let flags = String::from_utf8_lossy(&out.stdout);
    let value = |name: &str| -> f64 {
        let key = format!("--believe {name}=");
        let at = flags
            .find(&key)
            .unwrap_or_else(|| panic!("{name} in {flags}"))
            + key.len();
        flags[at..]
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    for (name, truth, tol) in [
        ("m0", 1.43, 0.02),
        ("l1", 0.4345, 0.02),
        ("b0", 3.0, 0.1),
        ("c0", 1.5, 0.1),
    ] {
        let v = value(name);
        assert!(
            ((v - truth) / truth).abs() < tol,
            "{name} = {v}, truth {truth}"
        );
    }
    // The played run's JSON carries the commands and their stated PD: it
    // replays to the bit.
    let again = tmp("again.json");
    let out = dipc(&[
        "simulate",
        "--scenario",
        run.to_str().unwrap(),
        "--json",
        again.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (a, b) = (common::cli::read_json(&run), common::cli::read_json(&again));
    assert_eq!(
        a["scenario"]["commands_pd"],
        serde_json::json!([100.0, 40.0])
    );
    assert_eq!(a["final_state"], b["final_state"]);
    // The written scenario runs as every verb's --scenario.
    let out = dipc(&[
        "simulate",
        "--scenario",
        json.to_str().unwrap(),
        "--t-end",
        "1",
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn bad_logs_maps_and_flags_are_refused_in_one_line() {
    let bad = tmp("bad.csv");
    std::fs::write(&bad, "t,x,th1,th2,u1,u2\n0,0,0,0,0,0\n0.001,0,x,0,0,0\n").unwrap();
    let bad_s = bad.to_str().unwrap();
    refused(
        &["identify", bad_s],
        "line 3, column `th1`: not a number: `x`",
    );
    let no_u2 = tmp("no_u2.csv");
    std::fs::write(&no_u2, "t,u1\n0,1\n0.001,1\n").unwrap();
    refused(
        &["simulate", "--inputs", no_u2.to_str().unwrap()],
        "line 1: no column `u2`",
    );
    refused(
        &["identify", bad_s, "--columns", "th3=q"],
        "`th3` is no reading",
    );
    refused(
        &["identify", bad_s, "--fix", "m1=0.2,d1=0.3"],
        "give m1 or d1, not both",
    );
    refused(
        &["simulate", "--rig-log", bad_s],
        "--rig-log writes one row per control sample",
    );
    refused(&["excite", "--out", bad_s], "give --control-rate");
}
