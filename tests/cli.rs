//! The CLI's contract: verbs, flags, CSV columns, one-line errors with exit 2.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use std::process::Output;

use common::cli::{dipc, read_json, rows, tmp};

#[test]
fn simulate_writes_the_documented_columns_one_row_per_step() {
    let csv = tmp("steps.csv");
    let out = dipc(&[
        "simulate",
        "--controller",
        "none",
        "--init",
        "0,0,1.45,0,-2.0943951023931953,0",
        "--t-end",
        "1",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (header, rows) = rows(&csv);
    assert_eq!(
        header.join(","),
        "t,x,xdot,th1,th1dot,th2,th2dot,u1,u2,E2,mode,law"
    );
    assert!(rows.len() > 20, "{} rows", rows.len());
    let t: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert_eq!(t[0], 0.0);
    assert_eq!(*t.last().unwrap(), 1.0);
    assert!(t.windows(2).all(|w| w[1] > w[0]), "time increases");
    assert!(rows
        .iter()
        .all(|r| r[10] == "none" && r[11] == "none" && r[7] == "0" && r[8] == "0"));
    assert_eq!(rows[0][3], "1.45");
}

#[test]
fn csv_dt_resamples_on_a_uniform_grid() {
    let csv = tmp("grid.csv");
    let out = dipc(&[
        "simulate",
        "--controller",
        "none",
        "--t-end",
        "2",
        "--csv-dt",
        "0.01",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (_, rows) = rows(&csv);
    assert_eq!(rows.len(), 201);
    for (k, r) in rows.iter().enumerate() {
        let t: f64 = r[0].parse().unwrap();
        assert!((t - k as f64 * 0.01).abs() < 1e-12, "row {k}: t = {t}");
    }
    // The resampled end agrees with the solver's own end state.
    let json = tmp("grid.json");
    let out = dipc(&[
        "simulate",
        "--controller",
        "none",
        "--t-end",
        "2",
        "--quiet",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let v = read_json(&json);
    let fin = &v["final_state"];
    let last: Vec<f64> = rows[200][1..7].iter().map(|v| v.parse().unwrap()).collect();
    for (key, b) in ["x", "xdot", "th1", "th1dot", "th2", "th2dot"]
        .iter()
        .zip(&last)
    {
        let a = fin[key].as_f64().unwrap();
        assert!((a - b).abs() < 1e-12 * (1.0 + a.abs()), "{key}: {a} vs {b}");
    }
}

#[test]
fn constant_force_pushes_the_cart() {
    let csv = tmp("push.csv");
    let out = dipc(&[
        "simulate",
        "--controller",
        "constant",
        "--u1",
        "2",
        "--u2",
        "0",
        "--init",
        "0,0,-1.5707963267948966,0,0,0",
        "--t-end",
        "0.5",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let (_, rows) = rows(&csv);
    let last = rows.last().unwrap();
    assert!(last[1].parse::<f64>().unwrap() > 0.0 && last[11] == "constant" && last[7] == "2");
}

fn assert_one_line_error(out: &Output, needle: &str) {
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(err.contains(needle), "{err}");
}

#[test]
fn bad_input_prints_one_line_and_exits_2() {
    assert_one_line_error(
        &dipc(&["simulate", "--param", "m3=1"]),
        "unknown parameter `m3`",
    );
    assert_one_line_error(
        &dipc(&["simulate", "--param", "d1=0.5"]),
        "d1 = 0.5 must not exceed l1",
    );
    assert_one_line_error(&dipc(&["simulate", "--param", "m1=abc"]), "not a number");
    assert_one_line_error(&dipc(&["simulate", "--init", "1,2,3"]), "expected 6");
    assert_one_line_error(
        &dipc(&["simulate", "--t-end", "-1"]),
        "--t-end must be positive",
    );
    assert_one_line_error(
        &dipc(&["simulate", "--rtol", "0"]),
        "--rtol must be positive",
    );
    assert_one_line_error(&dipc(&["simulate", "--controller", "magic"]), "magic");
    assert_one_line_error(&dipc(&["frobnicate"]), "frobnicate");
}

#[test]
fn swing_up_json_has_the_contract_keys_and_rows_on_both_sides_of_switches() {
    let (csv, json) = (tmp("paper.csv"), tmp("paper.json"));
    let out = dipc(&[
        "simulate",
        "--preset",
        "paper",
        "--controller",
        "swing-up",
        "--t-end",
        "3",
        "--csv",
        csv.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
        "--gain",
        "k1=1,k3=1000",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = read_json(&json);
    for key in [
        "E2T",
        "E2_initial",
        "t_E2_reaches_E2T",
        "t_lqr",
        "max_abs_u1",
        "max_abs_u2",
        "max_abs_u1_sampled_10ms",
        "max_abs_u2_sampled_10ms",
        "max_abs_x",
        "max_abs_x_swingup",
        "n_maneuvers",
        "maneuvers",
        "stabilised",
        "final_state",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let n = v["n_maneuvers"].as_u64().unwrap() as usize;
    assert_eq!(v["maneuvers"].as_array().unwrap().len(), n);
    assert!(v["max_abs_u2"].as_f64().unwrap() > v["max_abs_u2_sampled_10ms"].as_f64().unwrap());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("t_lqr") && stdout.contains("n_maneuvers"),
        "table on stdout"
    );
    // Each switch has two rows at the same instant: the old law, then the new.
    let (_, rows) = rows(&csv);
    let pairs = rows
        .windows(2)
        .filter(|w| w[0][0] == w[1][0] && w[0][10] != w[1][10])
        .count();
    assert!(pairs >= 2 * n, "{pairs} switch pairs for {n} manoeuvres");
    let laws: std::collections::BTreeSet<&str> = rows.iter().map(|r| r[11].as_str()).collect();
    assert!(
        laws.contains("case1") && laws.contains("case2") && laws.contains("lqr"),
        "{laws:?}"
    );
}

#[test]
fn hanging_preset_runs_the_raise_law() {
    let csv = tmp("hanging.csv");
    let out = dipc(&[
        "simulate",
        "--preset",
        "hanging",
        "--t-end",
        "2.5",
        "--quiet",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let (_, rows) = rows(&csv);
    assert_eq!(rows[0][11], "raise");
    assert!(rows.iter().any(|r| r[11] == "case2"));
}

#[test]
fn bench_prints_its_last_line() {
    let out = dipc(&["bench", "--preset", "paper", "--runs", "3"]);
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    let last = stdout.trim_end().lines().last().unwrap();
    assert!(
        last.starts_with("median_ms=") && last.contains(" min_ms=") && last.contains(" steps="),
        "{last}"
    );
}

#[test]
fn bad_gains_are_one_line_errors() {
    assert_one_line_error(&dipc(&["simulate", "--gain", "k9=1"]), "unknown gain `k9`");
    assert_one_line_error(
        &dipc(&["simulate", "--gain", "k3=-5"]),
        "k3 must be positive",
    );
    assert_one_line_error(
        &dipc(&["simulate", "--gain", "alpha=2"]),
        "alpha must lie in",
    );
    assert_one_line_error(
        &dipc(&["simulate", "--e2t", "lots"]),
        "expected computed, printed",
    );
}

/// Sweeps `x` × `y` with `controller`, then checks the cell whose first
/// axis reads `pick` against `dipc simulate --gain gain`.
fn sweep_cell_matches_simulate(controller: &str, x: &str, y: &str, pick: &str, gain: &str) {
    let (csv, json) = (
        tmp(&format!("cell-{controller}.csv")),
        tmp(&format!("cell-{controller}.json")),
    );
    let common = [
        "--preset",
        "paper",
        "--controller",
        controller,
        "--t-end",
        "10",
    ];
    let mut args = vec!["sweep", "--x", x, "--y", y, "--csv", csv.to_str().unwrap()];
    args.extend(common);
    let out = dipc(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    let last = stdout.trim_end().lines().last().unwrap();
    assert!(
        last.starts_with("cells=3 stabilised=") && last.contains(" wall_ms="),
        "{last}"
    );
    let (header, rows) = rows(&csv);
    assert_eq!(rows.len(), 3);
    let row = rows.iter().find(|r| r[0] == pick).expect("the picked cell");
    let mut args = vec![
        "simulate",
        "--gain",
        gain,
        "--quiet",
        "--json",
        json.to_str().unwrap(),
    ];
    args.extend(common);
    let out = dipc(&args);
    assert!(out.status.success());
    let v = read_json(&json);
    for key in [
        "t_lqr",
        "max_abs_u1",
        "max_abs_u2",
        "max_abs_u1_sampled_10ms",
        "max_abs_x",
        "n_maneuvers",
    ] {
        let col = header.iter().position(|h| h == key).unwrap();
        let cell: f64 = row[col].parse().unwrap();
        assert_eq!(
            cell,
            v[key].as_f64().unwrap(),
            "{controller} {key}: the same code path gives the same bits"
        );
    }
    assert_eq!(
        row[header.iter().position(|h| h == "stabilised").unwrap()],
        v["stabilised"].to_string()
    );
}

#[test]
fn a_sweep_cell_equals_a_single_run_with_the_same_gains() {
    sweep_cell_matches_simulate(
        "swing-up",
        "k1=0.7:1.3:3",
        "alpha=0.15:0.15:1",
        "1.3",
        "k1=1.3,alpha=0.15",
    );
}

#[test]
fn a_baseline_sweep_cell_equals_a_single_baseline_run() {
    sweep_cell_matches_simulate("cart-energy", "kd=20:40:3", "kx=1:1:1", "40", "kd=40,kx=1");
}

#[test]
fn the_baseline_stops_with_a_message_on_a_short_rail() {
    let json = tmp("ce-rail.json");
    let out = dipc(&[
        "simulate",
        "--controller",
        "cart-energy",
        "--rail",
        "0.002",
        "--quiet",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("end of the rail"), "{err}");
    let v = read_json(&json);
    assert_eq!(v["controller"], "cart-energy");
    assert!(v["max_abs_x"].as_f64().unwrap() <= 0.002 + 1e-9);
}

#[test]
fn bad_sweep_axes_are_one_line_errors() {
    let csv = tmp("bad.csv");
    let c = csv.to_str().unwrap();
    assert_one_line_error(
        &dipc(&["sweep", "--x", "k9=1:2:3", "--y", "k1=1:2:2", "--csv", c]),
        "neither a gain nor a parameter",
    );
    assert_one_line_error(
        &dipc(&["sweep", "--x", "k1=1:2", "--y", "k3=1:2:2", "--csv", c]),
        "expected NAME=FROM:TO:N",
    );
    assert_one_line_error(
        &dipc(&["sweep", "--x", "k1=1:2:0", "--y", "k3=1:2:2", "--csv", c]),
        "N an integer",
    );
    assert_one_line_error(
        &dipc(&["sweep", "--x", "k1=1:2:2", "--y", "k1=1:2:2", "--csv", c]),
        "the same name",
    );
}

#[test]
fn realism_flags_saturate_stop_at_the_rail_and_mismatch() {
    let json = tmp("sat.json");
    let out = dipc(&[
        "simulate",
        "--u1-max",
        "40",
        "--u2-max",
        "15",
        "--t-end",
        "3",
        "--quiet",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let v = read_json(&json);
    assert!(v["max_abs_u1"].as_f64().unwrap() <= 40.0 && v["max_abs_u2"].as_f64().unwrap() <= 15.0);
    // A rail too short for the stabilisation stops the run: exit 3, one
    // line, and the metrics up to that instant are still written.
    let out = dipc(&[
        "simulate",
        "--rail",
        "0.03",
        "--quiet",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.trim_end().lines().count() == 1 && err.contains("end of the rail"),
        "{err}"
    );
    let v = read_json(&json);
    assert!(v["failure"].as_str().unwrap().contains("rail") && v["t_end"].as_f64().unwrap() < 6.0);
    assert_one_line_error(
        &dipc(&["simulate", "--believe", "m2=-1"]),
        "--believe: m2 must be positive",
    );
    assert_one_line_error(
        &dipc(&["simulate", "--u1-max", "0"]),
        "--u1-max must be positive",
    );
}

#[test]
fn a_diverging_run_rolls_back_and_exits_3() {
    let json = tmp("diverge.json");
    let out = dipc(&[
        "simulate",
        "--controller",
        "constant",
        "--u1",
        "1e9",
        "--t-end",
        "10",
        "--quiet",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("diverged") && err.contains("exceeds") && err.contains("rolled back"),
        "{err}"
    );
    let v = read_json(&json);
    // The last good state is reported, within the bound.
    let fs = &v["final_state"];
    for k in ["x", "xdot", "th1dot", "th2dot"] {
        let x = fs[k].as_f64().unwrap();
        assert!(x.is_finite() && x.abs() <= 1e4, "{k} = {x}");
    }
}

#[test]
fn a_step_budget_stops_a_stiff_run_with_exit_3() {
    let out = dipc(&[
        "simulate",
        "--gain",
        "k3=1e9",
        "--max-steps",
        "2000",
        "--quiet",
    ]);
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("gave up after 2000 steps"), "{err}");
}

/// Issue 23: each bad flag value's one-line error names its flag (a
/// `KEY=VALUE` flag's may name the key instead: `--param m1=-1` says m1).
#[test]
fn each_bad_flag_value_names_its_flag() {
    let csv = tmp("names.csv");
    let c = csv.to_str().unwrap();
    let sweep = ["sweep", "--x", "k1=1:2:2", "--y", "k3=1:2:2", "--csv", c];
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["simulate", "--t-end", "-1"], "--t-end"),
        (vec!["simulate", "--csv-dt", "0", "--csv", c], "--csv-dt"),
        (vec!["simulate", "--init", "1,2"], "--init"),
        (vec!["simulate", "--u1-max", "-5"], "--u1-max"),
        (vec!["simulate", "--u2-max", "0"], "--u2-max"),
        (vec!["simulate", "--control-rate", "0"], "--control-rate"),
        (vec!["simulate", "--delay", "0.01"], "--delay"),
        (
            vec!["simulate", "--control-rate", "1000", "--delay", "-1"],
            "--delay",
        ),
        (
            vec!["simulate", "--control-rate", "1000", "--actuator-lag", "-1"],
            "--actuator-lag",
        ),
        (
            vec!["simulate", "--control-rate", "1000", "--enc-counts", "0"],
            "--enc-counts",
        ),
        (vec!["simulate", "--u1-noise", "-1"], "--u1-noise"),
        (vec!["simulate", "--noise", "-1"], "--noise"),
        (vec!["simulate", "--e2t", "abc"], "--e2t"),
        (vec!["simulate", "--preset", "nope"], "--preset"),
        (vec!["simulate", "--controller", "nope"], "--controller"),
        (vec!["simulate", "--gain", "k9=1"], "--gain"),
        (vec!["simulate", "--gain", "k1=abc"], "--gain"),
        (vec!["simulate", "--param", "m1=-1"], "m1"),
        (vec!["simulate", "--believe", "m1=-1"], "--believe"),
        ([&sweep[..], &["--t-end", "0"]].concat(), "--t-end"),
        (vec!["basin", "--starts", "0"], "--starts"),
        (vec!["basin", "--t-end=-1"], "--t-end"),
        (vec!["robustness", "--runs", "0"], "--runs"),
        (vec!["robustness", "--t-end", "0"], "--t-end"),
        (vec!["tune", "--budget", "0"], "--budget"),
        (vec!["tune", "--free", "k9"], "--free"),
    ];
    for (args, flag) in &cases {
        let out = dipc(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.contains(flag),
            "{args:?}: the error names no {flag}: {err}"
        );
    }
}

/// Bad values whose errors did not name their flag (found while writing the
/// test above): each names it now.
#[test]
fn bad_values_that_once_did_not_name_their_flag_now_do() {
    let csv = tmp("names2.csv");
    let c = csv.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        // was "E2T must be positive, got -1"
        (vec!["simulate", "--e2t", "-1"], "--e2t"),
        // was "tolerances must be positive … (rtol = 0, atol = …)"
        (vec!["simulate", "--rtol", "0"], "--rtol"),
        // was "unexpected argument '-1' found": basin took no negative numbers
        (vec!["basin", "--t-end", "-1"], "--t-end"),
        // was "axis `k1=1:2`: expected NAME=FROM:TO:N"
        (
            vec!["sweep", "--x", "k1=1:2", "--y", "k3=1:2:2", "--csv", c],
            "--x",
        ),
    ];
    let mut missing = Vec::new();
    for (args, flag) in &cases {
        let out = dipc(args);
        let err = String::from_utf8_lossy(&out.stderr);
        if out.status.code() != Some(2) || !err.contains(flag) {
            missing.push(format!("{args:?}: {}", err.trim_end()));
        }
    }
    assert!(missing.is_empty(), "{missing:#?}");
}
