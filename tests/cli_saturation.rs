//! `simulate --u1-max/--u2-max` limits the inputs the plant integrates, not
//! only the ones it reports: the accelerations in the CSV's trajectory
//! (finite differences of the velocities) must be the model's under the
//! reported, clamped inputs. An unclamped brake (hundreds of N against a
//! 40 N limit) would show as accelerations hundreds of m/s² off.
#![cfg(not(target_arch = "wasm32"))]

use std::process::Command;

use dipc::model::{Params, State, Terms};

#[test]
fn the_plant_integrates_the_saturated_inputs_the_csv_reports() {
    let dir = std::env::temp_dir().join(format!("dipc-sat-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("sat.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_dipc"))
        .args([
            "simulate", "--u1-max", "40", "--u2-max", "15", "--t-end", "3", "--quiet",
        ])
        .arg("--csv")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut r = csv::Reader::from_path(&csv).unwrap();
    let rows: Vec<Vec<String>> = r
        .records()
        .map(|rec| rec.unwrap().iter().map(str::to_owned).collect())
        .collect();
    let num = |row: &[String], i: usize| row[i].parse::<f64>().unwrap();
    let p = Params::paper();
    let accel = |row: &[String]| {
        let s = State::from_array(std::array::from_fn(|i| num(row, i + 1)));
        let t = Terms::new(&p, &s);
        (t.accel(num(row, 7), num(row, 8)), [s.xd, s.th1d, s.th2d])
    };
    let (mut checked, mut at_limit) = (0, 0);
    for w in rows.windows(2) {
        let dt = num(&w[1], 0) - num(&w[0], 0);
        // Same law on both rows (a switch writes two rows at one instant).
        if dt < 1e-6 || w[0][11] != w[1][11] {
            continue;
        }
        let (a0, v0) = accel(&w[0]);
        let (a1, v1) = accel(&w[1]);
        for k in 0..3 {
            let fd = (v1[k] - v0[k]) / dt;
            let mid = 0.5 * (a0[k] + a1[k]);
            let tol = 0.05 * (a0[k].abs() + a1[k].abs()) + 0.5;
            assert!(
                (fd - mid).abs() <= tol,
                "t = {}: q̈{k} from the trajectory {fd} vs the model's {mid} under the CSV's inputs",
                w[0][0]
            );
        }
        checked += 1;
        if num(&w[0], 7).abs() >= 40.0 - 1e-9 || num(&w[0], 8).abs() >= 15.0 - 1e-9 {
            at_limit += 1;
        }
    }
    assert!(checked > 500, "only {checked} steps checked");
    assert!(
        at_limit > 5,
        "the limits were reached on {at_limit} steps only"
    );
}
