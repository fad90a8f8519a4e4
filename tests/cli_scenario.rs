//! `dipc simulate --scenario FILE`: a run's `--json` output, or a link to
//! its scenario, runs again to the last bit (the same metrics and CSV);
//! malformed, foreign and unknown input, and scenario flags beside the
//! file, are one-line errors with exit 2.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use std::path::Path;
use std::process::Output;

use common::cli::{dipc, read_json, tmp};
use dipc::sim::json::read_scenario;
use dipc::sim::share::{encode, Shared};
use serde_json::Value;

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The `--json` output without its timing.
fn untimed(path: &Path) -> Value {
    let mut v = read_json(path);
    v.as_object_mut().unwrap().remove("wall_ms");
    v
}

fn one_line_error(out: &Output, needles: &[&str]) {
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` in {err}");
    }
}

/// Runs `flags`, then `--scenario` of its JSON; both JSON (minus wall_ms)
/// and CSV files, and the exit statuses (0, or 3 for a run that stopped
/// early), must be equal.
fn reruns_identically(name: &str, flags: &[&str]) -> Value {
    let (json1, csv1) = (
        tmp(&format!("{name}-1.json")),
        tmp(&format!("{name}-1.csv")),
    );
    let (json2, csv2) = (
        tmp(&format!("{name}-2.json")),
        tmp(&format!("{name}-2.csv")),
    );
    let mut args = vec![
        "simulate",
        "--quiet",
        "--json",
        s(&json1),
        "--csv",
        s(&csv1),
    ];
    args.extend(flags);
    let one = dipc(&args);
    let two = dipc(&[
        "simulate",
        "--quiet",
        "--scenario",
        s(&json1),
        "--json",
        s(&json2),
        "--csv",
        s(&csv2),
    ]);
    assert!(matches!(one.status.code(), Some(0 | 3)), "{one:?}");
    assert_eq!(
        (one.status.code(), &one.stderr),
        (two.status.code(), &two.stderr)
    );
    let first = untimed(&json1);
    assert_eq!(first, untimed(&json2), "{name}");
    assert_eq!(std::fs::read(&csv1).unwrap(), std::fs::read(&csv2).unwrap());
    first
}

#[test]
fn a_json_output_runs_again_to_the_last_bit() {
    let v = reruns_identically("hold", &["--hold", "tip2:3:8", "--t-end", "20"]);
    assert_eq!(v["t_end"], 20.0);
    assert_eq!(v["scenario"]["perturbations"][0]["kind"], "hold");
    // Every realism knob the flags have, and the solver's options: the
    // sampled rig with input noise (at 1 kHz with a 0.5 ms delay the brake
    // itself diverges: k3·(T + delay) is past its limit), then limits,
    // noise and mismatch.
    let v = reruns_identically(
        "rig",
        &[
            "--t-end",
            "3",
            "--control-rate",
            "5000",
            "--delay",
            "0.0002",
            "--actuator-lag",
            "0.0005",
            "--u1-noise",
            "0.4",
            "--u2-noise",
            "0.02",
            "--enc-counts",
            "262144",
            "--enc-cart",
            "1e-6",
            "--enc-filter",
            "300",
            "--noise-seed",
            "7",
            "--solver",
            "dop853",
            "--rtol",
            "1e-9",
            "--max-steps",
            "1000000",
            "--peak-dt",
            "0.02",
            "--push",
            "cart:1:0.3",
            "--drag",
            "tip2:1.5:2:0.2:0.5",
        ],
    );
    assert_eq!(v["failure"], Value::Null, "ran to the end");
    let limits = reruns_identically(
        "limits",
        &[
            "--t-end",
            "3",
            "--noise",
            "1e-4,1e-3,1e-4,1e-3,1e-4,1e-3",
            "--noise-seed",
            "5",
            "--believe",
            "m2=0.11",
            "--u1-max",
            "60",
            "--u2-max",
            "20",
            "--rail",
            "2",
        ],
    );
    assert_eq!(limits["failure"], Value::Null, "ran to the end");
    assert_eq!(limits["scenario"]["realism"]["noise"]["seed"], 5);
    let r = &v["scenario"]["realism"];
    assert_eq!(
        (r["delay"].as_f64(), r["seed"].as_u64()),
        (Some(0.0002), Some(7))
    );
}

#[test]
fn a_link_file_runs_the_same_scenario() {
    let (json1, json2) = (tmp("link-1.json"), tmp("link-2.json"));
    ok(&dipc(&[
        "simulate",
        "--quiet",
        "--json",
        s(&json1),
        "--hold",
        "tip2:3:8",
        "--push",
        "tip2:1:0.05",
        "--u1-noise",
        "0.3",
    ]));
    let text = std::fs::read_to_string(&json1).unwrap();
    let link = encode(&Shared {
        scenario: read_scenario(&text).unwrap(),
        speed: 1.0,
        ..Shared::default()
    });
    for (name, content) in [
        ("link.txt", format!("{link}\n")),
        (
            "url.txt",
            format!("copied from the app:\nhttp://127.0.0.1:8080/{link}\n"),
        ),
    ] {
        let file = tmp(name);
        std::fs::write(&file, content).unwrap();
        ok(&dipc(&[
            "simulate",
            "--quiet",
            "--scenario",
            s(&file),
            "--json",
            s(&json2),
        ]));
        assert_eq!(untimed(&json1), untimed(&json2), "{name}");
    }
}

#[test]
fn bad_scenario_files_are_one_line_errors() {
    let good = tmp("good.json");
    ok(&dipc(&[
        "simulate",
        "--quiet",
        "--t-end",
        "1",
        "--json",
        s(&good),
    ]));
    let text = std::fs::read_to_string(&good).unwrap();
    let write = |name: &str, content: &str| {
        let p = tmp(name);
        std::fs::write(&p, content).unwrap();
        p
    };
    let cut = write("cut.json", &text[..text.len() / 3]);
    one_line_error(
        &dipc(&["simulate", "--scenario", s(&cut)]),
        &[
            "--scenario",
            "cut.json: not valid JSON: EOF while parsing",
            " line ",
        ],
    );
    let card = write("card.json", "{\"card\": [1, 2]}\n");
    one_line_error(
        &dipc(&["simulate", "--scenario", s(&card)]),
        &["card.json: not a scenario"],
    );
    let bad = text.replacen("\"enc_cart\"", "\"enc_kart\"", 1);
    let line = bad[..bad.find("enc_kart").unwrap()].matches('\n').count() + 1;
    let unknown = write("unknown.json", &bad);
    one_line_error(
        &dipc(&["simulate", "--scenario", s(&unknown)]),
        &[&format!(
            "line {line}: `scenario.realism.enc_kart`: unknown field"
        )],
    );
    let invalid = write("invalid.json", "{\"t_end\": -2}");
    one_line_error(
        &dipc(&["simulate", "--scenario", s(&invalid)]),
        &["invalid.json: t_end must be positive"],
    );
    let prose = write("prose.txt", "no scenario here\n");
    one_line_error(
        &dipc(&["simulate", "--scenario", s(&prose)]),
        &["neither a JSON scenario nor a share link"],
    );
    let link = write("bad-link.txt", "#v1&k1=-3\n");
    one_line_error(
        &dipc(&["simulate", "--scenario", s(&link)]),
        &["bad-link.txt: the linked scenario is invalid (k1 must be positive"],
    );
    one_line_error(
        &dipc(&["simulate", "--scenario", s(&tmp("missing.json"))]),
        &["missing.json: cannot read it"],
    );
}

#[test]
fn scenario_flags_beside_the_file_are_refused_by_name() {
    let good = tmp("beside.json");
    ok(&dipc(&[
        "simulate",
        "--quiet",
        "--t-end",
        "1",
        "--json",
        s(&good),
    ]));
    one_line_error(
        &dipc(&[
            "simulate",
            "--scenario",
            s(&good),
            "--t-end",
            "2",
            "--hold",
            "tip2:0:1",
            "--gain",
            "k1=2",
            "--preset",
            "paper",
        ]),
        &["--scenario defines the whole scenario: remove --preset, --gain, --hold, --t-end"],
    );
    // Output flags are welcome.
    let csv = tmp("beside.csv");
    ok(&dipc(&[
        "simulate",
        "--scenario",
        s(&good),
        "--quiet",
        "--csv",
        s(&csv),
        "--csv-dt",
        "0.1",
    ]));
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 12);
}

#[test]
fn a_study_takes_a_scenario_file_and_refuses_scenario_flags_beside_it() {
    let good = tmp("study_beside.json");
    ok(&dipc(&[
        "simulate",
        "--quiet",
        "--gain",
        "k1=1.5",
        "--json",
        s(&good),
    ]));
    one_line_error(
        &dipc(&[
            "basin",
            "--scenario",
            s(&good),
            "--starts",
            "2",
            "--param",
            "m2=0.1",
        ]),
        &["--scenario defines the whole scenario: remove --param"],
    );
    // The study's own flags (its horizon among them) are welcome, and the
    // file's gains are the study's: its starts run with k1 = 1.5.
    let csv = tmp("study_file.csv");
    let with = |extra: &[&str]| {
        let mut a = vec![
            "basin",
            "--starts",
            "3",
            "--seed",
            "2",
            "--t-end",
            "4",
            "--threads",
            "1",
            "--csv",
            s(&csv),
        ];
        a.extend_from_slice(extra);
        ok(&dipc(&a));
        std::fs::read_to_string(&csv).unwrap()
    };
    let from_file = with(&["--scenario", s(&good)]);
    assert_eq!(from_file, with(&["--gain", "k1=1.5"]));
    assert_ne!(from_file, with(&[]), "the file's gain changed nothing");
}
