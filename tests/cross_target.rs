//! The same run gives the same bits natively and in wasm: all trigonometry
//! and powers in the core go through `libm`, and no fused multiply-adds are
//! emitted, so a shared link reproduces a run in every browser and the CLI.
//!
//! Both targets compare against one committed fingerprint of a 6 s passive
//! run from the paper's initial state. When the solver changes on purpose,
//! refresh it natively: `DIPC_UPDATE_GOLDEN=1 cargo test --test cross_target`.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use dipc::control::Passive;
use dipc::model::{Params, State};
use dipc::sim::{Options, Simulation};

const GOLDEN: &str = include_str!("data/passive_6s.golden");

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
