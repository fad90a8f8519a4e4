//! `dipc simulate --believe`: the built binary's controller uses the
//! believed model, and the run follows it. Checked from the written CSV and
//! JSON against the model's own equations, not against numbers of a run.
#![cfg(not(target_arch = "wasm32"))]

use std::path::PathBuf;
use std::process::Command;

use dipc::model::{energy, Params, State, Terms};
use serde_json::Value;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("dipc-cli-believe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A row of the CSV: state, inputs, the plant's E2, mode and law.
struct Row {
    t: f64,
    state: State,
    u: [f64; 2],
    e2: f64,
    mode: String,
    law: String,
}

/// Runs `dipc simulate --preset paper` with `extra` flags; returns the rows
/// and the JSON metrics.
fn simulate(name: &str, extra: &[&str]) -> (Vec<Row>, Value) {
    let (csv, json) = (tmp(&format!("{name}.csv")), tmp(&format!("{name}.json")));
    let mut args = vec![
        "simulate",
        "--preset",
        "paper",
        "--t-end",
        "2.5",
        "--quiet",
        "--csv",
        csv.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = Command::new(env!("CARGO_BIN_EXE_dipc"))
        .args(&args)
        .output()
        .expect("run dipc");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut reader = csv::Reader::from_path(&csv).unwrap();
    let header: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_owned)
        .collect();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let num_cols = [
        "t", "x", "xdot", "th1", "th1dot", "th2", "th2dot", "u1", "u2", "E2",
    ]
    .map(col);
    let (mode, law) = (col("mode"), col("law"));
    let rows = reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            let v = num_cols.map(|i| r[i].parse::<f64>().unwrap());
            Row {
                t: v[0],
                state: State::from_array([v[1], v[2], v[3], v[4], v[5], v[6]]),
                u: [v[7], v[8]],
                e2: v[9],
                mode: r[mode].to_owned(),
                law: r[law].to_owned(),
            }
        })
        .collect();
    let metrics = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    (rows, metrics)
}

/// How far the inputs are from Case II's ẍ = −k2 ẋ, θ̈1 = −k3 θ̇1 (default
/// k2 = 1, k3 = 1000) in model `p`, relative to the size of the terms.
fn case2_residual(p: &Params, r: &Row) -> f64 {
    let (k2, k3) = (1.0, 1000.0);
    let t = Terms::new(p, &r.state);
    let q = t.accel(r.u[0], r.u[1]);
    let m = &t.ainv;
    let size = |i: usize| 1.0 + (m[i][0] * r.u[0]).abs() + (m[i][1] * r.u[1]).abs() + t.h[i].abs();
    ((q[0] + k2 * r.state.xd).abs() / size(0)).max((q[1] + k3 * r.state.th1d).abs() / size(1))
}

#[test]
fn believe_sets_the_controllers_model_and_the_run_follows_it() {
    let plant = Params::paper();
    // A uniformly denser link 2: m2 and I2 both ×1.2, so the believed E2
    // is 1.2 times the plant's at every state.
    let f = 1.2;
    let mut believed = plant;
    believed.m2 *= f;
    believed.i2 *= f;
    let (m2, i2) = (format!("m2={}", believed.m2), format!("I2={}", believed.i2));
    let (matched, matched_json) = simulate("matched", &[]);
    let (wrong, wrong_json) = simulate("believe", &["--believe", &m2, "--believe", &i2]);
    // The same controller model on its own plant: the plant is --param's.
    let (own, _) = simulate("own", &["--param", &m2, "--param", &i2]);

    // The controller's inputs: the Case II rows (hold, brake, final) hold
    // link 1 and the cart in the believed model, not in the plant's.
    let case2: Vec<&Row> = wrong.iter().filter(|r| r.law == "case2").collect();
    assert!(case2.len() > 100, "{} Case II rows", case2.len());
    let in_belief = case2
        .iter()
        .map(|r| case2_residual(&believed, r))
        .fold(0.0, f64::max);
    let in_plant = case2
        .iter()
        .map(|r| case2_residual(&plant, r))
        .fold(0.0, f64::max);
    assert!(in_belief < 1e-9, "believed model's residual {in_belief:e}");
    assert!(in_plant > 1e-3, "plant's residual {in_plant:e}");
    // With the plant matching the belief, the first inputs are the same:
    // the controller's model is all that --believe changes.
    assert_eq!(wrong[0].state, own[0].state);
    assert_eq!(wrong[0].u, own[0].u);
    assert_ne!(wrong[0].u, matched[0].u);

    // The CSV's E2 is the plant's; the controller's (JSON) is the belief's.
    for r in &wrong {
        let want = energy::e2(&plant, &r.state);
        assert!(
            (r.e2 - want).abs() <= 1e-12 * (1.0 + want.abs()),
            "t = {}",
            r.t
        );
    }
    let e2t = wrong_json["E2T"].as_f64().unwrap();
    assert!(
        (e2t - f * energy::e2_target(&plant)).abs() < 1e-12,
        "E2T {e2t}"
    );
    let e2t_matched = matched_json["E2T"].as_f64().unwrap();
    assert!((e2t_matched - energy::e2_target(&plant)).abs() < 1e-12);
    let maneuvers = wrong_json["maneuvers"].as_array().unwrap();
    assert!(!maneuvers.is_empty());
    for m in maneuvers {
        let t0 = m["t_start"].as_f64().unwrap();
        let row = wrong
            .iter()
            .find(|r| r.t == t0)
            .expect("a row at the switch");
        let believed_e2 = m["E2_before"].as_f64().unwrap();
        assert!(
            (believed_e2 - f * row.e2).abs() < 1e-9,
            "t = {t0}: controller's E2 {believed_e2} vs the plant's {} × {f}",
            row.e2
        );
    }

    // The run follows the belief: the held cart is held only in the
    // believed model, so on the real plant it drifts; matched, it stays put.
    let held = |rows: &[Row]| {
        rows.iter()
            .filter(|r| matches!(r.mode.as_str(), "hold" | "pump+" | "pump-" | "brake"))
            .map(|r| r.state.x.abs())
            .fold(0.0, f64::max)
    };
    assert!(
        held(&matched) < 1e-6,
        "matched: cart moved {}",
        held(&matched)
    );
    assert!(held(&own) < 1e-6, "own plant: cart moved {}", held(&own));
    assert!(
        held(&wrong) > 1e-5,
        "mismatched: cart moved only {}",
        held(&wrong)
    );
}
