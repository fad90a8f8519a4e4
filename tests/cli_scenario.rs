//! `dipc simulate --scenario FILE`: a run's `--json` output, or a link to
//! its scenario, runs again to the last bit (the same metrics and CSV);
//! malformed, foreign and unknown input, and scenario flags beside the
//! file, are one-line errors with exit 2.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::cli::{dipc, read_json, tmp};
use dipc::control::Gains;
use dipc::sim::json::read_scenario;
use dipc::sim::share::{encode, Resume, Shared};
use dipc::sim::Scenario;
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
fn scenario_flags_beside_the_file_are_refused_by_name_and_t_end_overrides_its_horizon() {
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
        &["--scenario defines the whole scenario: remove --preset, --gain, --hold"],
    );
    // --t-end overrides the file's horizon, with a note (issue 37), in
    // simulate, plot and tune as in the studies.
    let longer = tmp("beside-longer.json");
    let out = dipc(&[
        "simulate",
        "--scenario",
        s(&good),
        "--t-end",
        "2.5",
        "--quiet",
        "--json",
        s(&longer),
    ]);
    ok(&out);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("note: --t-end 2.5 overrides the horizon of the --scenario file"),
        "{err}"
    );
    assert_eq!(read_json(&longer)["t_end"], 2.5);
    assert_eq!(read_json(&longer)["scenario"]["t_end"], 2.5);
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

/// The paper's scenario as a link, with `resumes` (the app's Continue from
/// here), `ghost` and `lesson`, written to `name`.
fn link_file(name: &str, resumes: &[Resume], ghost: bool, lesson: bool) -> PathBuf {
    let scenario = Scenario::default();
    let link = encode(&Shared {
        ghost: ghost.then(|| Scenario {
            gains: Gains {
                k1: 3.0,
                ..scenario.gains
            },
            ..scenario.clone()
        }),
        resumes: resumes.to_vec(),
        lesson,
        scenario,
        ..Shared::default()
    });
    let file = tmp(name);
    std::fs::write(&file, format!("{link}\n")).unwrap();
    file
}

/// At 1.2 s the gains become k1 = 2 (as Continue from here writes it).
fn k1_at_1_2() -> Resume {
    Resume {
        t: 1.2,
        gains: Gains {
            k1: 2.0,
            ..Gains::default()
        },
    }
}

/// The times and the CSV rows of `--scenario file`.
fn csv_of(file: &Path, name: &str) -> Vec<(f64, String)> {
    let csv = tmp(name);
    ok(&dipc(&[
        "simulate",
        "--quiet",
        "--scenario",
        s(file),
        "--csv",
        s(&csv),
    ]));
    let text = std::fs::read_to_string(&csv).unwrap();
    text.lines()
        .skip(1)
        .map(|l| (l.split(',').next().unwrap().parse().unwrap(), l.to_owned()))
        .collect()
}

#[test]
fn a_link_after_continue_from_here_changes_the_gains_at_its_instant() {
    let plain_file = link_file("plain.txt", &[], false, false);
    let plain = csv_of(&plain_file, "plain.csv");
    let cont = link_file("continued.txt", &[k1_at_1_2()], false, false);
    let continued = csv_of(&cont, "continued.csv");
    // The same run until 1.2 s, a step ending there (as the app's continue
    // re-simulates exactly to it), another run after.
    let before = |rows: &[(f64, String)]| rows.iter().take_while(|r| r.0 < 1.2).count();
    let n = before(&plain);
    assert!(n > 10 && n == before(&continued), "{n}");
    assert_eq!(plain[..n], continued[..n]);
    assert_eq!(continued[n].0, 1.2, "a row at the continue's instant");
    assert_ne!(plain[n + 1..], continued[n + 1..]);
    // Its --json keeps the continue in `link`, so it runs again exactly,
    // and so does an app export (the scenario's keys beside `link`).
    let v = reruns_identically("continued", &["--scenario", s(&cont)]);
    let link = v["link"].as_str().unwrap();
    assert!(link.ends_with("&continue=1.2:k1=2"), "{link}");
    let mut export = v["scenario"].as_object().unwrap().clone();
    export.insert("link".into(), v["link"].clone());
    let export_file = tmp("continued-export.json");
    std::fs::write(&export_file, Value::Object(export).to_string()).unwrap();
    assert_eq!(csv_of(&export_file, "continued-export.csv"), continued);
    // Without a continue, no `link` key (the output's keys as ever).
    let json = tmp("plain.json");
    ok(&dipc(&[
        "simulate",
        "--quiet",
        "--scenario",
        s(&plain_file),
        "--json",
        s(&json),
    ]));
    assert_eq!(read_json(&json).get("link"), None);
    // A continue past the horizon (6 s, a link has none) is said to be unreached.
    let late = Resume {
        t: 7.5,
        ..k1_at_1_2()
    };
    let late_file = link_file("late.txt", &[k1_at_1_2(), late], false, false);
    let out = dipc(&["simulate", "--quiet", "--scenario", s(&late_file)]);
    ok(&out);
    assert_eq!(
        String::from_utf8_lossy(&out.stderr).trim_end(),
        "note: the link's continue at 7.5 s lies at or past the horizon (6 s): not reached"
    );
}

#[test]
fn a_verb_that_cannot_replay_a_continue_refuses_the_link_naming_it() {
    let cont = link_file("continued-study.txt", &[k1_at_1_2()], false, false);
    for verb in [
        vec!["basin", "--starts", "2"],
        vec!["bench", "--runs", "1"],
        vec![
            "tune", "--max-u1", "30", "--max-u2", "10", "--max-x", "0.3", "--budget", "2",
        ],
    ] {
        let mut args = verb.clone();
        args.extend(["--scenario", s(&cont)]);
        one_line_error(
            &dipc(&args),
            &[
                "the link's `continue=1.2` changes the gains during the run",
                "only simulate and plot replay it",
            ],
        );
    }
}

#[test]
fn a_links_ghost_and_lesson_mode_are_noted_as_the_apps_only() {
    let run = |file: &Path, name: &str| {
        let json = tmp(name);
        let out = dipc(&[
            "simulate",
            "--quiet",
            "--scenario",
            s(file),
            "--json",
            s(&json),
        ]);
        ok(&out);
        (
            String::from_utf8_lossy(&out.stderr).into_owned(),
            untimed(&json),
        )
    };
    let (quiet, live) = run(&link_file("app-off.txt", &[], false, false), "app-off.json");
    assert_eq!(quiet, "", "lesson=off&ghost=off: nothing to say");
    for (ghost, lesson, what) in [
        (
            true,
            true,
            "the link's ghost and lesson mode are the app's only",
        ),
        (true, false, "the link's ghost is the app's only"),
        (false, true, "the link's lesson mode is the app's only"),
    ] {
        let file = link_file("app-on.txt", &[], ghost, lesson);
        let (note, v) = run(&file, "app-on.json");
        assert_eq!(note.lines().count(), 1, "one note: {note}");
        assert!(
            note.starts_with("note: --scenario ") && note.contains(what),
            "{note}"
        );
        assert!(note.contains("this runs the live run alone"), "{note}");
        assert_eq!(v, live, "the live run, as without them");
    }
}
