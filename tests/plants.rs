//! The swing-up away from the paper's numbers: other pendulums and other
//! gains, each from rest, must swing up and stabilise with the properties
//! the method promises (cart held, link 1 in its window, energy rising
//! manoeuvre by manoeuvre). The cases are chosen from physics — a
//! geometrically similar pendulum at other scales, heavier links, weaker
//! gravity, a lighter cart, and the gains moved each way — not from runs.

mod common;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use std::f64::consts::FRAC_PI_2;

use common::assert_lqr_travel_bounded;
use dipc::control::{Gains, Mode, SwingUp};
use dipc::model::{wrap_pi, Params, State};
use dipc::sim::run::{run, Rows};
use dipc::sim::{Metrics, Simulation};
use dipc::solver::Options;

/// The paper's pendulum with every length ×λ and inertia ×λ² (masses
/// kept): the same pendulum at another scale, slower by √λ.
fn scaled(lambda: f64) -> Params {
    let mut p = Params::paper();
    for l in [&mut p.l1, &mut p.l2, &mut p.d1, &mut p.d2] {
        *l *= lambda;
    }
    p.i1 *= lambda * lambda;
    p.i2 *= lambda * lambda;
    p
}

/// Link `which` (1 or 2) made `f` times denser: mass and inertia ×f.
fn heavier(which: u8, f: f64) -> Params {
    let mut p = Params::paper();
    if which == 1 {
        p.m1 *= f;
        p.i1 *= f;
    } else {
        p.m2 *= f;
        p.i2 *= f;
    }
    p
}

/// Checks one scenario from `s0`; `t_end` allows for the slower dynamics.
fn swings_up(name: &str, p: Params, g: Gains, s0: State, t_end: f64) {
    p.validate().unwrap();
    let c = SwingUp::new(p, g, &s0).unwrap();
    let mut sim = Simulation::new(p, c, s0, Options::default()).unwrap();
    let mut m = Metrics::new(0.01);
    let mut rows = Vec::new();
    run(&mut sim, t_end, &mut m, Rows::Steps, |s| rows.push(*s))
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(
        m.stabilised(),
        "{name}: not stabilised in {t_end} s (hand-over {:?}), final {:?}",
        m.t_lqr,
        sim.state()
    );
    let t_lqr = m.t_lqr.unwrap();
    // From rest at the origin the cart is held: ẍ = −k2 ẋ keeps it there.
    assert!(
        m.max_abs_x_swingup < 1e-6,
        "{name}: cart moved {} m before the hand-over",
        m.max_abs_x_swingup
    );
    // Link 1 stays in its window while link 2 is pumped (the raise, if
    // any, comes first).
    let mut pumping = 0;
    for s in rows.iter().filter(|s| s.t < t_lqr) {
        if [Mode::PumpCcw, Mode::PumpCw, Mode::Brake, Mode::Final]
            .iter()
            .any(|m| m.id() == s.mode)
        {
            let rel = wrap_pi(s.state.th1 - FRAC_PI_2);
            assert!(
                rel.abs() <= g.alpha + 1e-6,
                "{name}: t = {}: θ1 − π/2 = {rel} outside ±{}",
                s.t,
                g.alpha
            );
            pumping += 1;
        }
    }
    assert!(pumping > 0, "{name}: no pumping seen");
    // Every finished manoeuvre of the pumping gains energy (Section III).
    let ms = sim.controller().maneuvers();
    let finished: Vec<_> = ms.iter().filter(|m| m.e2_after.is_finite()).collect();
    assert!(!finished.is_empty(), "{name}: no manoeuvre finished");
    for mv in finished {
        assert!(mv.e2_after > mv.e2_before, "{name}: {mv:?}");
    }
    // After each catch LQR keeps the cart within the bound its Lyapunov
    // function gives from the catch state.
    assert!(assert_lqr_travel_bounded(name, sim.controller(), &rows) >= 1);
}

fn paper_rest() -> State {
    State::paper_initial()
}

#[test]
fn other_pendulums_swing_up_from_rest() {
    let g = Gains::default();
    for (name, p, t_end) in [
        ("scaled ×1.5", scaled(1.5), 20.0),
        ("scaled ×0.7", scaled(0.7), 20.0),
        ("link 2 twice as heavy", heavier(2, 2.0), 20.0),
        ("link 1 twice as heavy", heavier(1, 2.0), 20.0),
        (
            "half the cart",
            {
                let mut p = Params::paper();
                p.m0 *= 0.5;
                p
            },
            20.0,
        ),
        (
            "Mars gravity",
            {
                let mut p = Params::paper();
                p.g = 3.71;
                p
            },
            30.0,
        ),
    ] {
        swings_up(name, p, g, paper_rest(), t_end);
    }
}

#[test]
fn other_gains_swing_up_from_rest() {
    let d = Gains::default();
    for (name, g) in [
        ("k1 = 2 (more per manoeuvre)", Gains { k1: 2.0, ..d }),
        ("k1 = 0.5 (less per manoeuvre)", Gains { k1: 0.5, ..d }),
        ("α = 0.3 (wider window)", Gains { alpha: 0.3, ..d }),
        ("α = 0.15 (narrower window)", Gains { alpha: 0.15, ..d }),
        ("k3 = 3000 (harder brake)", Gains { k3: 3000.0, ..d }),
        ("k2 = 3", Gains { k2: 3.0, ..d }),
    ] {
        swings_up(name, Params::paper(), g, paper_rest(), 20.0);
    }
}

#[test]
fn other_pendulums_swing_up_from_hanging() {
    // Raised first, then pumped: the whole sequence on other plants.
    for (name, p) in [
        ("scaled ×1.5, hanging", scaled(1.5)),
        ("link 2 twice as heavy, hanging", heavier(2, 2.0)),
    ] {
        swings_up(name, p, Gains::default(), State::hanging(), 30.0);
    }
}
