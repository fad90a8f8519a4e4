//! Cart viscous friction b0 (the parameter added as one table row plus its
//! physics): checked against the external-force path of the dynamics, by
//! the energy it dissipates, and in the linearisation the LQR uses.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use dipc::control::Passive;
use dipc::model::{dynamics, energy, linear, Params, State, Terms};
use dipc::sim::{Options, Simulation};

fn with_friction(b0: f64) -> Params {
    Params {
        b0,
        ..Params::paper()
    }
}

#[test]
fn friction_is_the_force_minus_b0_xdot_on_the_cart() {
    let (b0, u) = (3.5, [1.2, -0.4]);
    for s in [
        State::from_array([0.1, 0.8, 1.2, -2.0, 0.4, 3.0]),
        State::from_array([-0.3, -1.5, -0.7, 0.5, -2.5, -1.0]),
    ] {
        let got = dynamics::derivative(&Terms::new(&with_friction(b0), &s), u, [0.0; 3]);
        let push = [-b0 * s.xd, 0.0, 0.0];
        let want = dynamics::derivative(&Terms::new(&Params::paper(), &s), u, push);
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g - w).abs() <= 1e-12 * (1.0 + w.abs()),
                "{got:?} vs {want:?}"
            );
        }
    }
}

#[test]
fn a_passive_run_loses_energy_at_the_rate_b0_xdot_squared() {
    let p = with_friction(2.0);
    let s0 = State::from_array([0.0, 1.0, -1.2, 0.0, 0.3, 0.0]);
    // Short steps, so the trapezoidal rule measures each step's loss.
    let opts = Options {
        h_max: 2e-3,
        ..Options::default()
    };
    let mut sim = Simulation::new(p, Passive, s0, opts).unwrap();
    let (mut t, mut e) = (0.0, energy::total(&p, &s0));
    let mut xd2 = s0.xd * s0.xd;
    let mut checked = 0;
    while sim.t() < 3.0 {
        sim.step(3.0).unwrap();
        let s = *sim.state();
        let (t1, e1) = (sim.t(), energy::total(&p, &s));
        assert!(e1 <= e + 1e-9, "energy rose at t = {t1}: {e} → {e1}");
        // Trapezoidal loss over the step against the measured drop.
        let xd2_1 = s.xd * s.xd;
        let loss = 0.5 * p.b0 * (xd2 + xd2_1) * (t1 - t);
        if loss > 1e-6 {
            assert!(
                ((e - e1) - loss).abs() < 0.02 * loss,
                "t = {t1}: drop {} vs loss {loss}",
                e - e1
            );
            checked += 1;
        }
        (t, e, xd2) = (t1, e1, xd2_1);
    }
    assert!(checked > 50, "only {checked} steps checked");
    assert!(e < 0.9 * energy::total(&p, &s0));
}

#[test]
fn the_linearisation_has_the_friction_column_of_the_numerical_jacobian() {
    let p = with_friction(1.7);
    let lin = linear::upright(&p).unwrap();
    let up = State::upright().to_array();
    let h = 1e-6;
    for j in 0..6 {
        let (mut a, mut b) = (up, up);
        a[j] += h;
        b[j] -= h;
        let fa = dynamics::state_derivative(&p, &State::from_array(a), [0.0; 2]);
        let fb = dynamics::state_derivative(&p, &State::from_array(b), [0.0; 2]);
        for i in 0..6 {
            let num = (fa[i] - fb[i]) / (2.0 * h);
            assert!(
                (lin.a[(i, j)] - num).abs() < 1e-6 * (1.0 + num.abs()),
                "A[{i},{j}]: {} vs {num}",
                lin.a[(i, j)]
            );
        }
    }
    assert!(lin.a[(1, 1)] < 0.0, "the cart's own velocity damps it");
}

#[test]
fn negative_friction_is_rejected_by_name() {
    let e = with_friction(-0.1).validate().unwrap_err().to_string();
    assert!(e.starts_with("b0 must not be negative"), "{e}");
}
