//! Friction in the plant — the cart's viscous b0 and Coulomb c0 (a tanh
//! over COULOMB_SPEED) and the joints' viscous b1, b2 — checked against the
//! external-force path of the dynamics, by the energy it dissipates along a
//! passive run, and in the linearisation the LQR uses.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use dipc::control::Passive;
use dipc::model::{dynamics, energy, linear, Params, State, Terms, COULOMB_SPEED};
use dipc::sim::Simulation;
use dipc::solver::Options;

fn with_friction(b0: f64) -> Params {
    Params {
        b0,
        ..Params::paper()
    }
}

/// Every friction at once.
fn all_friction() -> Params {
    Params {
        b0: 1.5,
        c0: 0.4,
        b1: 0.004,
        b2: 0.002,
        ..Params::paper()
    }
}

/// The friction's generalized force at `s`: what the plant's B holds.
fn friction_force(p: &Params, s: &State) -> [f64; 3] {
    [
        -p.b0 * s.xd - p.c0 * (s.xd / COULOMB_SPEED).tanh(),
        -p.b1 * s.th1d,
        -p.b2 * s.th2d,
    ]
}

/// The power friction dissipates at `s` (W): −Q·q̇.
fn dissipated(p: &Params, s: &State) -> f64 {
    let f = friction_force(p, s);
    -(f[0] * s.xd + f[1] * s.th1d + f[2] * s.th2d)
}

#[test]
fn friction_is_its_generalized_force() {
    let (p, u) = (all_friction(), [1.2, -0.4]);
    for s in [
        State::from_array([0.1, 0.8, 1.2, -2.0, 0.4, 3.0]),
        State::from_array([-0.3, -1.5, -0.7, 0.5, -2.5, -1.0]),
        State::from_array([0.0, 0.004, 0.2, 0.1, 0.0, -0.3]),
    ] {
        let got = dynamics::derivative(&Terms::new(&p, &s), u, [0.0; 3]);
        let push = friction_force(&p, &s);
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
fn a_passive_run_loses_energy_at_the_rate_the_friction_law_predicts() {
    let p = all_friction();
    let s0 = State::from_array([0.0, 1.0, -1.2, 0.0, 0.3, 0.0]);
    // Short steps, so the trapezoidal rule measures each step's loss.
    let opts = Options {
        h_max: 2e-3,
        ..Options::default()
    };
    let mut sim = Simulation::new(p, Passive, s0, opts).unwrap();
    let (mut t, mut e) = (0.0, energy::total(&p, &s0));
    let mut rate = dissipated(&p, &s0);
    let mut checked = 0;
    while sim.t() < 3.0 {
        sim.step(3.0).unwrap();
        let s = *sim.state();
        let (t1, e1) = (sim.t(), energy::total(&p, &s));
        assert!(e1 <= e + 1e-9, "energy rose at t = {t1}: {e} → {e1}");
        // Trapezoidal loss over the step against the measured drop.
        let rate1 = dissipated(&p, &s);
        let loss = 0.5 * (rate + rate1) * (t1 - t);
        if loss > 1e-6 {
            assert!(
                ((e - e1) - loss).abs() < 0.02 * loss,
                "t = {t1}: drop {} vs loss {loss}",
                e - e1
            );
            checked += 1;
        }
        (t, e, rate) = (t1, e1, rate1);
    }
    assert!(checked > 50, "only {checked} steps checked");
    assert!(e < 0.9 * energy::total(&p, &s0));
}

#[test]
fn the_linearisation_has_the_friction_columns_of_the_numerical_jacobian() {
    let p = all_friction();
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
    assert!(
        lin.a[(5, 5)] != 0.0,
        "joint 2's friction is in the linear model"
    );
}

#[test]
fn negative_friction_is_rejected_by_name() {
    let e = with_friction(-0.1).validate().unwrap_err().to_string();
    assert!(e.starts_with("b0 must not be negative"), "{e}");
    let mut p = Params::paper();
    p.set("c0", -1.0).unwrap();
    assert!(p
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("c0 must not be negative"));
}

#[test]
fn the_controller_knows_no_friction_unless_it_believes_some() {
    let mut s = dipc::sim::Preset::Paper.scenario();
    s.params = all_friction();
    let nominal = s.realism.believed(&s.params);
    assert_eq!([nominal.b0, nominal.c0, nominal.b1, nominal.b2], [0.0; 4]);
    assert_eq!(nominal.m2, s.params.m2);
    let b0 = dipc::model::PARAM_FIELDS
        .iter()
        .position(|f| f.name == "b0")
        .unwrap();
    s.realism.believe[b0] = dipc::control::Belief::Value(1.5);
    assert_eq!(s.realism.believed(&s.params).b0, 1.5);
}
