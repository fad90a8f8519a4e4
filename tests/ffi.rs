//! The C ABI from Rust (issue 40): a scenario's controller, created from
//! its JSON text and fed the readings a simulated rig logged, sends the
//! commands the simulation sent, to the last bit; every bad call is a
//! return code and a message. The C and Python harnesses (tests/ffi/)
//! do the same through the built library in .ci/test.
#![cfg(not(target_arch = "wasm32"))]

use std::ffi::CString;

use dipc::ffi::{
    dipc_create, dipc_free, dipc_last_error, dipc_mode, dipc_period, dipc_readings, dipc_reset,
    dipc_step, dipc_step_counts, Status,
};
use dipc::rig::RigLog;
use dipc::sim::{json, Perturbation, Preset, Scenario};

/// The scenario as `dipc simulate --json` writes it.
fn json_of(scn: &Scenario) -> CString {
    let mut top = serde_json::Map::new();
    top.insert("scenario".into(), json::scenario(scn).into());
    CString::new(serde_json::Value::Object(top).to_string()).unwrap()
}

/// Runs `scn` logging what the rig records.
fn logged(scn: &Scenario) -> RigLog {
    logged_with_reason(scn).0
}

/// As [`logged`], with why the run's last mode was entered.
fn logged_with_reason(scn: &Scenario) -> (RigLog, &'static str) {
    let mut sim = scn.build_recording(true).unwrap();
    while sim.t() < scn.t_end {
        sim.step(scn.t_end).unwrap();
    }
    let c = sim.controller();
    // The method's own last switch (none of the four runs ends held).
    assert!(!c.inner.held());
    let why = c.inner.chosen().events().last().unwrap().reason;
    (RigLog::from_readings(c.readings(), c.reads_rates()), why)
}

fn last_error() -> String {
    let mut buf = [0u8; 1024];
    // SAFETY: a buffer of its length.
    let n = unsafe { dipc_last_error(buf.as_mut_ptr().cast(), buf.len()) };
    String::from_utf8_lossy(&buf[..n.min(buf.len() - 1)]).into_owned()
}

fn create(json: &CString) -> u64 {
    let mut h = 0;
    // SAFETY: a NUL-terminated string and a handle's place.
    let rc = unsafe { dipc_create(json.as_ptr(), &mut h) };
    assert_eq!(rc, Status::Ok as i32, "{}", last_error());
    h
}

/// A step's status and commands.
fn step(h: u64, t: f64, readings: &[f64]) -> (i32, [f64; 2]) {
    let mut u = [f64::NAN; 2];
    // SAFETY: `readings.len()` doubles in, two out.
    let rc = unsafe { dipc_step(h, t, readings.as_ptr(), readings.len(), u.as_mut_ptr()) };
    (rc, u)
}

/// The readings of sample `k` of `log`, in the ABI's order.
fn readings(log: &RigLog, k: usize) -> Vec<f64> {
    let mut r = vec![log.q[0][k], log.q[1][k], log.q[2][k]];
    if let Some(rates) = &log.rates {
        r.extend([rates[0][k], rates[1][k], rates[2][k]]);
    }
    r
}

fn mode(h: u64) -> (String, String) {
    let (mut m, mut r) = ([0u8; 64], [0u8; 256]);
    // SAFETY: buffers of their lengths.
    let rc = unsafe {
        dipc_mode(
            h,
            m.as_mut_ptr().cast(),
            m.len(),
            r.as_mut_ptr().cast(),
            r.len(),
        )
    };
    assert_eq!(rc, 0, "{}", last_error());
    let text = |b: &[u8]| {
        let n = b.iter().position(|c| *c == 0).unwrap();
        String::from_utf8(b[..n].to_vec()).unwrap()
    };
    (text(&m), text(&r))
}

/// Replays `log` through a controller of `scn`: the modes it went
/// through, or the first sample whose commands differ from the log's.
fn replay(scn: &Scenario, log: &RigLog) -> Result<(Vec<String>, String), String> {
    let h = create(&json_of(scn));
    let mut n = 0;
    // SAFETY: a place for the count.
    assert_eq!(unsafe { dipc_readings(h, &mut n) }, 0);
    assert_eq!(n, if log.rates.is_some() { 6 } else { 3 });
    let mut period = 0.0;
    // SAFETY: a place for the period.
    assert_eq!(unsafe { dipc_period(h, &mut period) }, 0);
    assert_eq!(period, 1.0 / scn.realism.control_rate.unwrap());
    let mut modes: Vec<String> = Vec::new();
    let mut reason = String::new();
    let mut differs = None;
    for k in 0..log.len() {
        let (rc, u) = step(h, log.t[k], &readings(log, k));
        assert_eq!(rc, 0, "sample {k}: {}", last_error());
        let want = [log.u[0][k], log.u[1][k]];
        if u.map(f64::to_bits) != want.map(f64::to_bits) {
            differs = Some(format!(
                "sample {k} at t = {} s: sent {want:?}, the ABI {u:?}",
                log.t[k]
            ));
            break;
        }
        let (m, why) = mode(h);
        if modes.last() != Some(&m) {
            modes.push(m);
        }
        reason = why;
    }
    assert_eq!(dipc_free(h), 0);
    differs.map_or(Ok((modes, reason)), Err)
}

#[test]
fn the_abi_sends_what_the_simulation_sent_on_the_four_runs() {
    let mut paper = Preset::Paper.scenario();
    paper.realism.control_rate = Some(1000.0);
    let mut held = Preset::Rig.scenario();
    held.t_end = 5.0;
    held.perturbations = vec![Perturbation::parse("hold", "joint2:0.5:2.5").unwrap()];
    for (name, scn) in [
        ("paper at 1 kHz", paper),
        ("rig", Preset::Rig.scenario()),
        ("robust", Preset::Robust.scenario()),
        ("rig, joint 2 held", held),
    ] {
        let (log, why) = logged_with_reason(&scn);
        assert!(log.len() > 1000, "{name}: {} samples", log.len());
        let (modes, reason) = replay(&scn, &log).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(reason, why, "{name}: the reason of the last mode");
        assert!(modes.iter().any(|m| m == "lqr"), "{name}: {modes:?}");
        // The comparison sees a gain one part in 10¹² off.
        let mut off = scn.clone();
        off.gains.k2 *= 1.0 + 1e-12;
        assert!(
            replay(&off, &log).is_err(),
            "{name}: k2 off, the same commands"
        );
        if name.contains("held") {
            assert!(modes.iter().any(|m| m == "held"), "{name}: {modes:?}");
        }
    }
}

#[test]
fn encoder_counts_are_the_positions_they_stand_for() {
    let mut scn = Preset::Rig.scenario();
    scn.t_end = 2.0;
    let log = logged(&scn);
    let json = json_of(&scn);
    let (by_position, by_count) = (create(&json), create(&json));
    let res = scn.realism.rig().unwrap().encoders.unwrap().resolution();
    for k in 0..log.len() {
        let r = readings(&log, k);
        let counts: [i64; 3] = std::array::from_fn(|i| (r[i] / res[i]).round() as i64);
        let mut u = [0.0; 2];
        // SAFETY: three counts in, two commands out.
        let rc = unsafe { dipc_step_counts(by_count, log.t[k], counts.as_ptr(), u.as_mut_ptr()) };
        assert_eq!(rc, 0, "{}", last_error());
        let (rc, want) = step(by_position, log.t[k], &r);
        assert_eq!(rc, 0);
        assert_eq!(u.map(f64::to_bits), want.map(f64::to_bits), "sample {k}");
    }
    // Without encoders on every axis there are no counts: none (robust),
    // or joint encoders without a cart encoder.
    let mut joints_only = Preset::Rig.scenario();
    joints_only.realism.enc_cart = None;
    for scn in [Preset::Robust.scenario(), joints_only] {
        let h = create(&json_of(&scn));
        let mut u = [0.0; 2];
        // SAFETY: as above.
        let rc = unsafe { dipc_step_counts(h, 0.0, [0i64; 3].as_ptr(), u.as_mut_ptr()) };
        assert_eq!(rc, Status::BadArgument as i32);
        assert!(last_error().contains("encoders"), "{}", last_error());
        assert_eq!(dipc_free(h), 0);
    }
    for h in [by_position, by_count] {
        assert_eq!(dipc_free(h), 0);
    }
}

#[test]
fn a_bad_scenario_is_a_code_and_a_message() {
    let cases: [(&str, &str); 4] = [
        ("not json", "not valid JSON"),
        ("{}", "not a scenario"),
        // Continuous: no rig runs that.
        (r#"{"method": "swing-up"}"#, "control rate"),
        (
            r#"{"method": "optimal", "realism": {"control_rate": 1000}}"#,
            "real-time loop",
        ),
    ];
    for (text, says) in cases {
        let mut h = 7;
        let text = CString::new(text).unwrap();
        // SAFETY: a NUL-terminated string and a handle's place.
        let rc = unsafe { dipc_create(text.as_ptr(), &mut h) };
        assert_eq!(rc, Status::BadScenario as i32, "{text:?}");
        assert_eq!(h, 7, "nothing written on failure");
        assert!(last_error().contains(says), "{text:?}: {}", last_error());
    }
    // SAFETY: null is refused before it is read.
    let rc = unsafe { dipc_create(std::ptr::null(), &mut 0) };
    assert_eq!(rc, Status::BadArgument as i32);
}

#[test]
fn a_bad_reading_is_a_code_and_a_message_and_changes_nothing() {
    let mut scn = Preset::Rig.scenario();
    scn.t_end = 0.05;
    let log = logged(&scn);
    let h = create(&json_of(&scn));
    let reference = create(&json_of(&scn));
    let mut nan = readings(&log, 0);
    nan[1] = f64::NAN;
    assert_eq!(step(h, 0.0, &nan).0, Status::BadReading as i32);
    assert!(last_error().contains("th1"), "{}", last_error());
    assert_eq!(
        step(h, f64::INFINITY, &readings(&log, 0)).0,
        Status::BadReading as i32
    );
    assert_eq!(step(h, 0.0, &[0.0; 6]).0, Status::BadArgument as i32);
    assert!(last_error().contains("3 readings"), "{}", last_error());
    // The refused calls left the controller as it was.
    for k in 0..log.len() {
        let r = readings(&log, k);
        let (a, b) = (step(h, log.t[k], &r), step(reference, log.t[k], &r));
        assert_eq!((a.0, a.1.map(f64::to_bits)), (0, b.1.map(f64::to_bits)));
    }
    // The same time again, or an earlier one.
    let last = log.len() - 1;
    assert_eq!(
        step(h, log.t[last], &readings(&log, last)).0,
        Status::BadReading as i32
    );
    assert!(
        last_error().contains("after the last sample"),
        "{}",
        last_error()
    );
    // Reset: as created.
    assert_eq!(dipc_reset(h), 0);
    let fresh = create(&json_of(&scn));
    let r = readings(&log, 0);
    assert_eq!(
        step(h, 0.0, &r).1.map(f64::to_bits),
        step(fresh, 0.0, &r).1.map(f64::to_bits)
    );
    for h in [h, reference, fresh] {
        assert_eq!(dipc_free(h), 0);
    }
}

#[test]
fn a_handle_before_create_or_after_free_is_refused() {
    let r = [0.0, std::f64::consts::FRAC_PI_2, 0.0];
    for never in [0, 1, 12345, u64::MAX] {
        assert_eq!(
            step(never, 0.0, &r).0,
            Status::BadHandle as i32,
            "{never:#x}"
        );
        assert!(last_error().contains("names no controller"));
        assert_eq!(dipc_free(never), Status::BadHandle as i32);
    }
    let json = json_of(&Preset::Rig.scenario());
    let h = create(&json);
    assert_eq!(step(h, 0.0, &r).0, 0);
    assert_eq!(dipc_free(h), 0);
    assert_eq!(step(h, 0.001, &r).0, Status::BadHandle as i32);
    assert_eq!(dipc_free(h), Status::BadHandle as i32, "freed twice");
    assert_eq!(dipc_reset(h), Status::BadHandle as i32);
    // The slot is used again under a new generation: the old handle stays refused.
    let again = create(&json);
    assert_ne!(again, h);
    assert_eq!(step(h, 0.0, &r).0, Status::BadHandle as i32);
    assert_eq!(step(again, 0.0, &r).0, 0);
    // Freeing the stale handle frees nothing, whichever slot it was.
    assert_eq!(dipc_free(h), Status::BadHandle as i32);
    assert_eq!(step(again, 0.001, &r).0, 0);
    assert_eq!(dipc_free(again), 0);
}
