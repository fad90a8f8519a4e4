//! Benchmark workloads, shared by the criterion benches (native) and the
//! wasm timing run (`tests/wasm_bench.rs`), so both measure the same code.

use dipc::control::Passive;
use dipc::model::{dynamics, Params, State};
use dipc::sim::Simulation;
use dipc::solver::{rk4, Options, Stats};

/// The passive plant for 5 s from the paper's initial state at rtol 1e-10.
pub fn passive_paper(t_end: f64, rtol: f64) -> (State, Stats) {
    let opts = Options {
        rtol,
        atol: rtol * 1e-2,
        ..Options::default()
    };
    let mut sim = Simulation::new(Params::paper(), Passive, State::paper_initial(), opts).unwrap();
    sim.run_until(t_end, |_, _| {}).unwrap();
    (*sim.state(), sim.stats())
}

/// The same with fixed-step RK4.
pub fn passive_paper_rk4(t_end: f64, h: f64) -> [f64; 6] {
    let p = Params::paper();
    let mut f =
        |_t: f64, y: &[f64; 6]| dynamics::state_derivative(&p, &State::from_array(*y), [0.0, 0.0]);
    rk4::integrate(
        &mut f,
        0.0,
        State::paper_initial().to_array(),
        t_end,
        (t_end / h).round() as usize,
    )
}

/// The paper's Section VI scenario, 6 s, swing-up + LQR (the LQR design is
/// part of the run, as in `dipc bench`).
pub fn paper_swing_up(t_end: f64) -> (State, Stats) {
    use dipc::control::{Gains, SwingUp};
    let (p, s0) = (Params::paper(), State::paper_initial());
    let c = SwingUp::new(p, Gains::default(), &s0).unwrap();
    let mut sim = Simulation::new(p, c, s0, Options::default()).unwrap();
    sim.run_until(t_end, |_, _| {}).unwrap();
    (*sim.state(), sim.stats())
}

/// A 60 s, 1 kHz rig log: `dipc excite`'s commands for the `rig` preset
/// played from hanging on a heavier bench (m0 1.43 kg, m2 0.08 kg, l1 0.4345 m, 1.5 N
/// and 3 N·s/m of cart friction), as `dipc simulate --rig-log` logs it.
pub fn rig_log_60s() -> dipc::rig::RigLog {
    use dipc::sim::Preset;
    let rig = Preset::Rig.scenario();
    let ex = dipc::rig::excite::excite(&rig, &Default::default()).expect("an excitation");
    let mut scn = ex.played(&rig);
    (scn.params.m0, scn.params.m2, scn.params.l1) = (1.43, 0.08, 0.4345);
    (scn.params.c0, scn.params.b0) = (1.5, 3.0);
    let mut sim = scn.build_recording(true).expect("a valid bench");
    while sim.t() < scn.t_end {
        sim.step(scn.t_end).expect("the bench runs");
    }
    let c = sim.controller();
    dipc::rig::RigLog::from_readings(c.readings(), c.reads_rates())
}

/// `dipc identify` of `log` with the rig's 1 ms delay known.
pub fn identify(log: &dipc::rig::RigLog) -> dipc::rig::Fit {
    let opts = dipc::rig::FitOptions {
        delay: Some(1e-3),
        ..Default::default()
    };
    dipc::rig::identify(log, &opts).expect("a fit")
}
