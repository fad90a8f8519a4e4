//! A rig's log, both ways (issue 38): what `--rig-log` records is what a
//! rig records (readings on the encoders' grids, commands within the
//! limits, never the true state), it reads back to the bit, other layouts
//! read through a column map, recording does not change the run, recorded
//! commands play back as an open loop, and every bad file is refused with
//! its line and column.

use std::sync::Arc;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use dipc::control::recorded::Commands;
use dipc::control::ControllerKind;
use dipc::rig::identify::{identify, FitOptions};
use dipc::rig::log::read_commands;
use dipc::rig::regressor::COMBOS;
use dipc::rig::{ColumnMap, RigLog};
use dipc::sim::{Preset, Scenario};

/// Runs `scn` recording; the log and the true states at the samples.
fn record(scn: &Scenario) -> (RigLog, Vec<dipc::sim::Sample>) {
    let mut sim = scn.build_recording(true).unwrap();
    let mut truth = Vec::new();
    while sim.t() < scn.t_end {
        sim.step(scn.t_end).unwrap();
        truth.push(sim.sample());
    }
    let c = sim.controller();
    (RigLog::from_readings(c.readings(), c.reads_rates()), truth)
}

fn rig(t_end: f64) -> Scenario {
    Scenario {
        t_end,
        ..Preset::Rig.scenario()
    }
}

#[test]
fn the_log_holds_readings_on_the_encoders_grids_and_the_commands_sent() {
    let scn = rig(2.0);
    let (log, truth) = record(&scn);
    assert_eq!(
        log.len(),
        2001,
        "one row per sample of 1 kHz over 2 s, both ends"
    );
    assert!(log.rates.is_none(), "encoders read positions only");
    let cell = std::f64::consts::TAU / 4096.0;
    for k in 0..log.len() {
        assert_eq!(log.t[k], k as f64 * 1e-3, "the rig's clock");
        for (v, res) in [
            (log.q[0][k], 2.3e-5),
            (log.q[1][k], cell),
            (log.q[2][k], cell),
        ] {
            assert!(
                ((v / res) - (v / res).round()).abs() < 1e-6,
                "row {k}: {v} off the grid"
            );
        }
        assert!(
            log.u[0][k].abs() <= 100.0 && log.u[1][k].abs() <= 20.0,
            "after the limits"
        );
    }
    // Not the true state: the steps' states differ from the readings.
    let off = truth
        .iter()
        .filter(|s| {
            let k = (s.t * 1e3).round() as usize;
            (s.t * 1e3 - k as f64).abs() < 1e-9 && k < log.len() && s.state.th1 != log.q[1][k]
        })
        .count();
    assert!(off > 100, "only {off} samples differ from the true angle");
}

#[test]
fn a_log_reads_back_to_the_bit_with_and_without_rates() {
    let mut paper = Scenario {
        t_end: 1.0,
        ..Preset::Paper.scenario()
    };
    paper.realism.control_rate = Some(1000.0);
    for scn in [rig(1.0), paper] {
        let (log, _) = record(&scn);
        let mut bytes = Vec::new();
        log.write(&mut bytes).unwrap();
        let back = RigLog::read(&bytes, &ColumnMap::default()).unwrap();
        assert_eq!(back, log);
        assert_eq!(back.rates.is_some(), scn.realism.enc_counts.is_none());
    }
}

#[test]
fn recording_does_not_change_the_run() {
    let scn = rig(3.0);
    let mut a = scn.build().unwrap();
    let mut b = scn.build_recording(true).unwrap();
    while a.t() < scn.t_end {
        a.step(scn.t_end).unwrap();
        b.step(scn.t_end).unwrap();
        assert_eq!(a.sample(), b.sample());
    }
    assert_eq!(b.controller().readings().len(), 3001);
}

#[test]
fn a_column_map_reads_units_signs_and_offsets() {
    let (log, _) = record(&rig(1.0));
    // The same log as a bench might write it: ms, mm, degrees from
    // hanging counted the other way, link 2 in counts, forces in N.
    let mut text = String::from("time_ms,cart_mm,q1_deg,q2_counts,force,torque,extra\n");
    for k in 0..log.len() {
        let q1 = -(log.q[1][k].to_degrees() + 90.0);
        let q2 = log.q[2][k] / (std::f64::consts::TAU / 4096.0);
        text += &format!(
            "{},{},{},{},{},{},7\n",
            log.t[k] * 1e3,
            log.q[0][k] * 1e3,
            q1,
            q2,
            log.u[0][k],
            log.u[1][k]
        );
    }
    let map = ColumnMap::parse(
        "t=time_ms:unit=ms,x=cart_mm:unit=mm,th1=q1_deg:unit=deg:sign=-1:offset=-90,th2=q2_counts:unit=counts/4096,u1=force,u2=torque",
    )
    .unwrap();
    let back = RigLog::read(text.as_bytes(), &map).unwrap();
    for k in 0..log.len() {
        assert!((back.t[k] - log.t[k]).abs() < 1e-12);
        for c in 0..3 {
            assert!((back.q[c][k] - log.q[c][k]).abs() < 1e-9, "{c} at {k}");
        }
        assert_eq!([back.u[0][k], back.u[1][k]], [log.u[0][k], log.u[1][k]]);
    }
}

#[test]
fn every_bad_log_is_refused_naming_its_line_and_column() {
    let good = "t,x,th1,th2,u1,u2\n0,0,-1.5,0,0,0\n0.001,0,-1.5,0,1,0\n0.002,0,-1.5,0,1,0\n";
    let map = ColumnMap::default();
    assert!(RigLog::read(good.as_bytes(), &map).is_ok());
    let cases = [
        ("", "line 1: the file is empty"),
        ("t,x,th1,th2,u1,u2\n", "line 1: no data rows"),
        (
            "t,x,th1,th2,u1,u2\n0,0,0,0,0,0\n",
            "line 2: only one data row",
        ),
        (
            "t,x,th1,u1,u2\n0,0,0,0,0\n1,0,0,0,0\n",
            "line 1: no column `th2`",
        ),
        (
            "t,x,th1,th2,u1,u2\n0,0,0,0,0,0\n0.001,0,abc,0,0,0\n",
            "line 3, column `th1`: not a number: `abc`",
        ),
        (
            "t,x,th1,th2,u1,u2\n0,0,0,0,0,0\n0.001,0,0,NaN,0,0\n",
            "line 3, column `th2`: NaN",
        ),
        (
            "t,x,th1,th2,u1,u2\n0,0,0,0,0,0\n0.001,0,0,0,,0\n",
            "line 3, column `u1`: empty",
        ),
        (
            "t,x,th1,th2,u1,u2\n0,0,0,0,0,0\n0.001,0,0,0,0,0\n0.0005,0,0,0,0,0\n",
            "line 4, column `t`: time 0.0005 does not come after 0.001",
        ),
        (
            "t,x,th1,th2,u1,u2\n0,0,0,0,0,0\n0.001,0,0,0,0,0\n0.002,0,0,0,0,0\n0.009,0,0,0,0,0\n",
            "line 5, column `t`: time jumps from 0.002 to 0.009",
        ),
        (
            "t,x,th1,th2,u1,u2\n0,0,0,0,0,0\n0.001,0,0,0,0\n",
            "line 3: 5 fields where the header has 6",
        ),
    ];
    for (text, says) in cases {
        let e = RigLog::read(text.as_bytes(), &map).unwrap_err().to_string();
        assert!(e.starts_with(says), "{text:?}: {e}");
        assert!(!e.contains('\n'), "one line: {e}");
    }
    let e = read_commands(b"t,u1\n0,1\n1,2\n").unwrap_err().to_string();
    assert!(e.starts_with("line 1: no column `u2`"), "{e}");
}

/// A command sequence of one row plays as the constant open loop does
/// (no realism around either), to the bit.
#[test]
fn recorded_inputs_play_as_an_open_loop() {
    let commands = read_commands(b"t,u1,u2\n0,1.5,-0.25\n3,1.5,-0.25\n").unwrap();
    let hanging = Preset::Hanging.scenario();
    let constant = Scenario {
        controller: ControllerKind::CONSTANT,
        inputs: [1.5, -0.25],
        t_end: 2.0,
        ..hanging.clone()
    };
    let played = Scenario {
        controller: ControllerKind::RECORDED,
        commands: Some(Arc::new(commands)),
        t_end: 2.0,
        ..hanging
    };
    let (mut a, mut b) = (constant.build().unwrap(), played.build().unwrap());
    while a.t() < 2.0 {
        a.step(2.0).unwrap();
        b.step(2.0).unwrap();
        assert_eq!((a.t(), a.state()), (b.t(), b.state()));
    }
    // Without commands the method is refused, not run with none.
    let bare = Scenario {
        controller: ControllerKind::RECORDED,
        ..Preset::Hanging.scenario()
    };
    assert!(bare
        .build()
        .err()
        .unwrap()
        .to_string()
        .contains("--inputs FILE"));
    assert!(Commands::new(vec![]).is_err());
}

/// A cart held by friction it cannot overcome tells nothing of its mass:
/// the fit says so instead of inventing M, while the links' combinations,
/// excited by the joint torque alone, are fitted.
#[test]
fn an_unexcited_combination_is_reported_as_such() {
    let nominal = Preset::Rig.scenario();
    let rows: Vec<[f64; 3]> = (0..=20_000)
        .map(|k| {
            let t = k as f64 * 1e-3;
            let u2 = 0.08 * ((2.1 * t).sin() + (5.3 * t).sin() + (11.9 * t).sin());
            [t, 0.0, u2]
        })
        .collect();
    let mut scn = Scenario {
        controller: ControllerKind::RECORDED,
        commands: Some(Arc::new(Commands::new(rows).unwrap())),
        t_end: 20.0,
        initial: dipc::model::State::hanging(),
        ..nominal
    };
    scn.params.c0 = 5.0;
    let (log, _) = record(&scn);
    assert!(
        log.q[0].iter().all(|x| x.abs() < 1e-3),
        "the cart stays put"
    );
    let fit = identify(
        &log,
        &FitOptions {
            delay: Some(1e-3),
            ..FitOptions::default()
        },
    )
    .unwrap();
    assert!(!fit.excited(0), "M: {:?}", fit.theta[0]);
    for (i, name) in COMBOS.iter().enumerate().skip(1) {
        assert!(fit.excited(i), "{name}: {:?}", fit.theta[i]);
    }
    let id = dipc::rig::model::model(&fit, &scn.params, &Default::default()).unwrap();
    assert_eq!(id.kept, vec![0], "M kept from the scenario");
    let m = |p: &dipc::model::Params| dipc::rig::regressor::Combos::of(p).0[0];
    assert!((m(&id.params) - m(&scn.params)).abs() < 1e-12);
}
