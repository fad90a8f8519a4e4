//! `dipc tune` and `dipc bench`'s contracts: tune's last line and its
//! gains string, read back by `dipc simulate --gain` to the same peaks;
//! bench's new flags and its unchanged last line; one-line errors.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use std::collections::HashMap;

use common::cli::{dipc, read_json, tmp};

/// The `key=value` pairs of a line (the gains value keeps its own `=`s).
fn pairs(line: &str) -> HashMap<String, String> {
    line.split(' ')
        .filter_map(|kv| kv.split_once('='))
        .map(|(k, v)| (k.to_owned(), v.to_owned()))
        .collect()
}

fn last_line(out: &std::process::Output) -> String {
    let stdout = String::from_utf8_lossy(&out.stdout);
    stdout.lines().last().unwrap_or_default().to_owned()
}

#[test]
fn tune_ends_with_gains_that_simulate_reads_back_to_the_same_run() {
    let json = tmp("tuned.json");
    let out = dipc(&[
        "tune",
        "--preset",
        "paper",
        "--max-u1",
        "30",
        "--max-u2",
        "10",
        "--max-x",
        "0.3",
        "--budget",
        "30",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.lines().any(|l| l.starts_with("run ")),
        "no progress:\n{stdout}"
    );
    let last = last_line(&out);
    let keys: Vec<&str> = last
        .split(' ')
        .filter_map(|kv| kv.split_once('='))
        .map(|p| p.0)
        .collect();
    assert_eq!(
        keys,
        [
            "evaluations",
            "t_lqr",
            "max_abs_u1",
            "max_abs_u2",
            "max_abs_x",
            "gains"
        ]
    );
    let p = pairs(&last);
    let evaluations: usize = p["evaluations"].parse().unwrap();
    assert!((1..=30).contains(&evaluations), "{last}");
    let gains = &p["gains"];
    let names: Vec<&str> = gains
        .split(',')
        .map(|kv| kv.split_once('=').unwrap().0)
        .collect();
    assert_eq!(names, ["k1", "k2", "k3", "alpha"]);
    // The gains string, as is, through `simulate --gain`: the same run.
    let again = tmp("again.json");
    let sim = dipc(&[
        "simulate",
        "--preset",
        "paper",
        "--quiet",
        "--gain",
        gains,
        "--json",
        again.to_str().unwrap(),
    ]);
    assert!(
        sim.status.success(),
        "{}",
        String::from_utf8_lossy(&sim.stderr)
    );
    let (a, b) = (read_json(&json), read_json(&again));
    for key in ["max_abs_u1", "max_abs_u2", "max_abs_x", "t_lqr"] {
        assert_eq!(a[key], b[key], "{key}");
        let printed: f64 = p[key].parse().unwrap();
        assert_eq!(Some(printed), b[key].as_f64(), "{key}");
    }
}

#[test]
fn tune_refuses_bad_input_in_one_line() {
    for (args, want) in [
        (vec!["tune", "--free", "k9"], "k9"),
        (vec!["tune", "--max-u1", "-3"], "max_u1"),
        (vec!["tune", "--budget", "0"], "--budget"),
        (vec!["tune", "--objective", "speed"], "speed"),
    ] {
        let out = dipc(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(want) && err.trim().lines().count() == 1,
            "{args:?}: {err}"
        );
    }
}

#[test]
fn bench_times_the_passive_pendulum_with_either_solver() {
    let mut steps = Vec::new();
    for solver in ["dopri5", "dop853"] {
        let out = dipc(&[
            "bench",
            "--controller",
            "none",
            "--runs",
            "2",
            "--t-end",
            "5",
            "--rtol",
            "1e-12",
            "--atol",
            "1e-12",
            "--solver",
            solver,
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let p = pairs(&last_line(&out));
        let keys = ["median_ms", "min_ms", "steps"];
        assert!(keys.iter().all(|k| p.contains_key(*k)), "{p:?}");
        steps.push(p["steps"].parse::<u64>().unwrap());
    }
    // The 8th-order pair takes far fewer steps at a tight tolerance.
    assert!(steps[1] * 3 < steps[0], "steps {steps:?}");
}
