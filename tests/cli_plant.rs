//! `--param`, `--gain` and the realism and solver flags mean the same on
//! every verb that runs scenarios: a sweep's cell with `--param m2=V` is
//! `simulate --param m2=V` at that cell, the scorecard takes them too, and
//! a bad value is refused naming the field (exit 2).
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::cli::{dipc, read_json, rows, tmp};

#[test]
fn a_sweep_cell_with_a_param_is_that_simulate_run() {
    let csv = tmp("plant_sweep.csv");
    let out = dipc(&[
        "sweep",
        "--x",
        "k1=1:2:2",
        "--y",
        "alpha=0.15:0.2:2",
        "--param",
        "m2=0.12",
        "--gain",
        "k2=1.5",
        "--threads",
        "1",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (header, cells) = rows(&csv);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let cell = cells
        .iter()
        .find(|r| r[col("k1")] == "2" && r[col("alpha")] == "0.2")
        .expect("the cell k1 = 2, alpha = 0.2");
    let json = tmp("plant_cell.json");
    let run = dipc(&[
        "simulate",
        "--param",
        "m2=0.12",
        "--gain",
        "k2=1.5,k1=2,alpha=0.2",
        "--quiet",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(run.status.success());
    let m = read_json(&json);
    assert_eq!(
        cell[col("max_abs_u1")].parse::<f64>().unwrap(),
        m["max_abs_u1"].as_f64().unwrap()
    );
    assert_eq!(m["scenario"]["params"]["m2"], 0.12);
    // Without the override the cell is another run.
    let plain = dipc(&[
        "sweep",
        "--x",
        "k1=1:2:2",
        "--y",
        "alpha=0.15:0.2:2",
        "--gain",
        "k2=1.5",
        "--threads",
        "1",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(plain.status.success());
    let (_, other) = rows(&csv);
    assert_ne!(other, cells, "--param changed nothing");
}

#[test]
fn the_scorecard_takes_them_and_bad_values_name_the_field() {
    let out = dipc(&[
        "robustness",
        "--gain",
        "k1=1.5",
        "--runs",
        "1",
        "--t-end",
        "3",
        "--threads",
        "1",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for verb in ["sweep", "robustness", "basin"] {
        let mut args = vec![verb, "--param", "m2=-1"];
        if verb == "sweep" {
            args.extend([
                "--x",
                "k1=1:2:2",
                "--y",
                "alpha=0.1:0.2:2",
                "--csv",
                "/dev/null",
            ]);
        }
        let out = dipc(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{verb}: {err}");
        assert!(err.contains("m2 must be positive"), "{verb}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{verb}: one line: {err}");
    }
}

#[test]
fn realism_and_solver_flags_reach_a_sweeps_cells() {
    let flags = [
        "--control-rate",
        "1000",
        "--delay",
        "0.0005",
        "--u1-max",
        "200",
        "--rtol",
        "1e-9",
    ];
    let csv = tmp("realism_sweep.csv");
    let mut sweep = vec![
        "sweep",
        "--x",
        "k1=1:2:2",
        "--y",
        "alpha=0.2:0.2:1",
        "--threads",
        "1",
    ];
    sweep.extend(flags);
    sweep.extend(["--csv", csv.to_str().unwrap()]);
    let out = dipc(&sweep);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (header, cells) = rows(&csv);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let cell = cells
        .iter()
        .find(|r| r[col("k1")] == "2")
        .expect("the cell k1 = 2");
    let json = tmp("realism_cell.json");
    let mut simulate = vec!["simulate", "--gain", "k1=2,alpha=0.2", "--quiet"];
    simulate.extend(flags);
    simulate.extend(["--json", json.to_str().unwrap()]);
    let run = dipc(&simulate);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let m = read_json(&json);
    assert_eq!(m["scenario"]["realism"]["control_rate"], 1000.0);
    assert_eq!(m["scenario"]["solver"]["rtol"], 1e-9);
    for key in ["max_abs_u1", "max_abs_x", "t_lqr"] {
        assert_eq!(
            cell[col(key)].parse::<f64>().ok(),
            m[key].as_f64(),
            "{key}: the sweep's cell is not simulate's run"
        );
    }
    assert!(
        m["max_abs_u1"].as_f64().unwrap() <= 200.0,
        "--u1-max did not reach the run"
    );
}
