//! The impulse predictions of Section III against simulation: braking link 1
//! hard (θ̈1 = −k3 θ̇1, cart held: ẍ = 0) for k3 = 1e3 … 1e5 must approach
//! eq. (17) for θ̇2⁺ and eq. (19) for ΔE2, with an error that falls as 1/k3
//! (the brake lasts ~1/k3 s, during which gravity and the cart act).

mod common;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use common::hard_stop;
use dipc::model::{energy, impulse, Params, State};

/// (|θ̇2 − eq. 17|, |ΔE2 − eq. 19|) after braking from `s0`.
fn brake_errors(s0: State, k3: f64) -> (f64, f64) {
    let p = Params::paper();
    let s1 = hard_stop(&p, &s0, k3);
    assert!(
        s1.th1d.abs() < 1e-12 * (1.0 + s0.th1d.abs()),
        "link 1 stopped: {}",
        s1.th1d
    );
    assert!(s1.xd.abs() < 1e-9, "cart held: ẋ = {}", s1.xd);
    let e_th = (s1.th2d - impulse::theta2d_after_stop(&p, &s0)).abs();
    let de = energy::e2(&p, &s1) - energy::e2(&p, &s0);
    let e_de = (de - impulse::stop_energy_change(&p, &s0)).abs();
    (e_th, e_de)
}

#[test]
fn hard_braking_approaches_eq17_and_eq19_as_one_over_k3() {
    let starts = [
        State::from_array([0.0, 0.0, 1.5, 2.0, 0.7, -1.0]),
        State::from_array([0.0, 0.0, 1.7, -3.0, -2.5, 4.0]),
        State::from_array([0.0, 0.0, 1.45, 1.2, -2.0 * std::f64::consts::PI / 3.0, 0.0]),
    ];
    for s0 in starts {
        let errs: Vec<(f64, f64)> = [1e3, 1e4, 1e5]
            .iter()
            .map(|&k| brake_errors(s0, k))
            .collect();
        let loss = impulse::stop_energy_change(&Params::paper(), &s0).abs();
        for w in errs.windows(2) {
            let (r_th, r_de) = (w[0].0 / w[1].0, w[0].1 / w[1].1);
            // First order in 1/k3: ten times the gain, a tenth of the error.
            assert!(
                (6.0..16.0).contains(&r_th),
                "{s0:?}: θ̇2 error ratio {r_th}, {errs:?}"
            );
            assert!(
                (6.0..16.0).contains(&r_de),
                "{s0:?}: ΔE2 error ratio {r_de}, {errs:?}"
            );
        }
        // At k3 = 1e5 the prediction is within 1% of the loss itself.
        assert!(errs[2].1 < 1e-2 * loss, "{s0:?}: {errs:?} vs loss {loss}");
    }
}
