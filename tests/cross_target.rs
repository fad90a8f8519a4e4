//! The same run gives the same bits natively and in wasm: all trigonometry
//! and powers in the core go through `libm`, and no fused multiply-adds are
//! emitted, so a shared link reproduces a run in every browser and the CLI.
//!
//! Both targets compare against one committed fingerprint of a 6 s passive
//! run from the paper's initial state. When the solver changes on purpose,
//! refresh it natively: `DIPC_UPDATE_GOLDEN=1 cargo test --test cross_target`.
//! The same holds for the paper's swing-up scenario and its metrics.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use dipc::control::{Gains, Passive, SwingUp};
use dipc::model::{Params, State};
use dipc::sim::{Metrics, Simulation};
use dipc::solver::Options;

const GOLDEN: &str = include_str!("data/passive_6s.golden");
const GOLDEN_SWING_UP: &str = include_str!("data/paper_swing_up_6s.golden");

fn hex(v: f64) -> String {
    format!("{:016x}", v.to_bits())
}

/// Steps taken and the final state's bits, one line.
fn fingerprint() -> String {
    let mut sim = Simulation::new(
        Params::paper(),
        Passive,
        State::paper_initial(),
        Options::default(),
    )
    .unwrap();
    sim.run_until(6.0, |_, _| {}).unwrap();
    let bits: Vec<String> = sim
        .state()
        .to_array()
        .iter()
        .map(|v| format!("{:016x}", v.to_bits()))
        .collect();
    format!("steps={} state={}", sim.stats().accepted, bits.join(","))
}

#[test]
fn six_second_run_is_bit_identical_to_the_committed_fingerprint() {
    let got = fingerprint();
    #[cfg(not(target_arch = "wasm32"))]
    if std::env::var_os("DIPC_UPDATE_GOLDEN").is_some() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/passive_6s.golden");
        std::fs::write(path, format!("{got}\n")).unwrap();
        return;
    }
    assert_eq!(
        got,
        GOLDEN.trim(),
        "this target's run differs from the fingerprint"
    );
}

/// The paper's swing-up: steps, manoeuvres, hand-over time, true peaks and
/// the final state, as bits.
fn swing_up_fingerprint() -> String {
    let (p, s0) = (Params::paper(), State::paper_initial());
    let c = SwingUp::new(p, Gains::default(), &s0).unwrap();
    let mut sim = Simulation::new(p, c, s0, Options::default()).unwrap();
    let mut m = Metrics::new(0.01);
    m.observe(&sim.sample());
    while sim.t() < 6.0 {
        sim.step(6.0).unwrap();
        m.observe(&sim.sample());
    }
    let bits: Vec<String> = sim.state().to_array().iter().map(|v| hex(*v)).collect();
    format!(
        "steps={} maneuvers={} t_lqr={} peak_u1={} peak_u2={} state={}",
        sim.stats().accepted,
        sim.controller().maneuvers().len(),
        hex(m.t_lqr.unwrap_or(f64::NAN)),
        hex(m.max_abs_u1),
        hex(m.max_abs_u2),
        bits.join(",")
    )
}

#[test]
fn paper_swing_up_metrics_are_bit_identical_to_the_committed_fingerprint() {
    let got = swing_up_fingerprint();
    #[cfg(not(target_arch = "wasm32"))]
    if std::env::var_os("DIPC_UPDATE_GOLDEN").is_some() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/paper_swing_up_6s.golden"
        );
        std::fs::write(path, format!("{got}\n")).unwrap();
        return;
    }
    assert_eq!(
        got,
        GOLDEN_SWING_UP.trim(),
        "this target's run differs from the fingerprint"
    );
}
