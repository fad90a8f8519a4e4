//! `dipc robustness`'s contract: a row per criterion, the summary line's
//! keys and numbers, the JSON's keys, the same card from the same seed,
//! and one-line errors with exit status 2.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use std::collections::HashMap;
use std::process::Output;

use common::cli::{dipc, read_json, tmp};

const NAMES: [&str; 6] = [
    "model",
    "noise",
    "torque_noise",
    "torque_response",
    "delay",
    "perturbation",
];

/// A small card: one or two levels per criterion, one run each, a short
/// horizon (the test binary is a debug build).
const SMALL: [&str; 21] = [
    "robustness",
    "--preset",
    "paper",
    "--runs",
    "1",
    "--t-end",
    "4",
    "--seed",
    "3",
    "--levels",
    "model=0.05,0.9",
    "--levels",
    "noise=1e-4",
    "--levels",
    "torque_noise=0.3",
    "--levels",
    "torque_response=1e-3",
    "--levels",
    "delay=1e-4,0.05",
    "--levels",
    "perturbation=0.5",
];

fn small(extra: &[&str]) -> Output {
    let mut a = SMALL.to_vec();
    a.extend(extra);
    let out = dipc(&a);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The `key=value` pairs of the last stdout line, in order.
fn summary(out: &Output) -> Vec<(String, String)> {
    let stdout = String::from_utf8_lossy(&out.stdout);
    let last = stdout.trim_end().lines().last().unwrap_or_default();
    last.split_whitespace()
        .map(|kv| {
            let (k, v) = kv.split_once('=').unwrap_or((kv, ""));
            (k.to_owned(), v.to_owned())
        })
        .collect()
}

#[test]
fn robustness_prints_a_row_per_criterion_and_the_summary_line() {
    let json = tmp("robustness.json");
    let out = small(&["--threads", "2", "--json", json.to_str().unwrap()]);
    let s = summary(&out);
    let keys: Vec<&str> = s.iter().map(|(k, _)| k.as_str()).collect();
    let mut want = vec!["score"];
    want.extend(NAMES);
    want.push("wall_ms");
    assert_eq!(keys, want);
    let values: HashMap<&str, f64> = s
        .iter()
        .map(|(k, v)| {
            (
                k.as_str(),
                v.parse::<f64>().unwrap_or_else(|_| panic!("{k}={v}")),
            )
        })
        .collect();
    // One level of two fails for model and delay (an absurd one), the rest pass.
    assert_eq!(values["model"], 0.5);
    assert_eq!(values["delay"], 0.5);
    assert_eq!(values["noise"], 1.0);
    assert!((values["score"] - 5.0 / 6.0).abs() < 1e-3, "{s:?}");
    assert!(s[0].1.split_once('.').is_some_and(|(_, d)| d.len() == 3));
    let stdout = String::from_utf8_lossy(&out.stdout);
    for name in NAMES {
        assert!(
            stdout.lines().any(|l| l.starts_with(name)),
            "no row for {name}:\n{stdout}"
        );
    }

    let v = read_json(&json);
    for k in ["score", "seed", "runs", "t_end", "preset", "criteria"] {
        assert!(v.get(k).is_some(), "missing {k} in {v}");
    }
    assert_eq!(v["seed"], 3);
    assert_eq!(v["runs"], 1);
    assert_eq!(v["t_end"], 4.0);
    assert_eq!(v["preset"], "paper");
    let criteria = v["criteria"].as_object().unwrap();
    assert_eq!(criteria.len(), 6);
    for name in NAMES {
        let c = &criteria[name];
        for k in ["levels", "unit", "fractions", "score", "outcomes"] {
            assert!(c.get(k).is_some(), "{name}: missing {k}");
        }
        let levels = c["levels"].as_array().unwrap().len();
        assert_eq!(c["fractions"].as_array().unwrap().len(), levels);
        let outcomes = c["outcomes"].as_array().unwrap();
        assert_eq!(outcomes.len(), levels);
        for runs in outcomes {
            let runs = runs.as_array().unwrap();
            assert_eq!(runs.len(), 1);
            for k in ["run", "success", "error", "max_abs_x", "hold_angle"] {
                assert!(runs[0].get(k).is_some(), "{name}: outcome without {k}");
            }
        }
    }
    assert_eq!(criteria["delay"]["unit"], "s");
    assert_eq!(criteria["model"]["fractions"][1], 0.0);
    assert!(criteria["perturbation"]["outcomes"][0][0]["push"].is_object());
    let delay = &criteria["delay"]["outcomes"][1][0];
    assert!(delay["error"].as_str().unwrap().contains("diverged"));

    // The same seed gives the same card.
    let again = tmp("robustness-again.json");
    small(&["--threads", "1", "--json", again.to_str().unwrap()]);
    assert_eq!(read_json(&again)["criteria"], v["criteria"]);
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    for bad in [
        &["robustness", "--bogus"][..],
        &["robustness", "--preset", "nowhere"],
        &["robustness", "--runs", "0"],
        &["robustness", "--t-end", "1.5"],
        &["robustness", "--levels", "speed=1"],
        &["robustness", "--levels", "model=1.2"],
        &["robustness", "--levels", "delay=-1"],
        &["robustness", "--levels", "delay"],
    ] {
        let out = dipc(bad);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.trim_end().lines().count(), 1, "{bad:?}: {stderr}");
        assert!(out.stdout.is_empty(), "{bad:?}");
    }
}

/// `simulate --json`'s `balanced` is the scorecard's test of the same run:
/// with noise that keeps it from the noise-free `stabilised`, and without.
#[test]
fn simulates_balanced_is_the_scorecards_verdict() {
    use dipc::sim::Scenario;
    use dipc::study::robustness::{run_job, Criterion, Job};
    let cases: [(&[&str], bool); 3] = [
        (&[], true),
        (&["--noise", "0.003,0.03,0.003,0.03,0.003,0.03"], true),
        (&["--controller", "none"], false),
    ];
    for (flags, expected) in cases {
        let json = tmp("balanced.json");
        let mut args = vec!["simulate", "--quiet", "--json", json.to_str().unwrap()];
        args.extend_from_slice(flags);
        let out = dipc(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let m = read_json(&json);
        let scenario: Scenario =
            dipc::sim::json::read_scenario(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let job = Job {
            criterion: Criterion::Noise,
            level: 0,
            run: 0,
            scenario,
        };
        let card = run_job(&job);
        assert_eq!(
            m["balanced"], card.success,
            "{flags:?}: simulate and the scorecard disagree"
        );
        assert_eq!(card.success, expected, "{flags:?}");
        if !flags.is_empty() && expected {
            assert_eq!(
                m["stabilised"], false,
                "{flags:?}: noise keeps it out of the 1e-2 box"
            );
        }
    }
}
