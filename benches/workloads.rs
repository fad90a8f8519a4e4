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
