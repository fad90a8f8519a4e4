//! Friction compensation of the rig-ready controller (docs/rig.md §2): on a
//! cart with 1 N of Coulomb and 2 N·s/m of viscous friction, sampled at
//! 1 kHz, the catch settles the cart at the origin with the friction
//! believed as it is, and still does with it believed 50 % too low or too
//! high (the integral does the rest); without compensation it does not.

use dipc::control::{Belief, Realism};
use dipc::model::{Params, PARAM_FIELDS};
use dipc::sim::run::{run, Rows};
use dipc::sim::{Metrics, Preset, Scenario};

/// The paper's run on a cart with friction, at 1 kHz, for 20 s; `believe`
/// is (c0, b0) believed, `rig` the rig-ready rows.
fn scenario(believe: Option<(f64, f64)>, rig: Realism) -> Scenario {
    let mut s = Preset::Paper.scenario();
    s.params.c0 = 1.0;
    s.params.b0 = 2.0;
    s.t_end = 20.0;
    s.realism = Realism {
        control_rate: Some(1000.0),
        ..rig
    };
    if let Some((c0, b0)) = believe {
        let row = |n: &str| PARAM_FIELDS.iter().position(|f| f.name == n).unwrap();
        s.realism.believe[row("c0")] = Belief::Value(c0);
        s.realism.believe[row("b0")] = Belief::Value(b0);
    }
    s
}

/// The metrics and the final cart position (m) of a run that must not fail.
fn outcome(s: &Scenario) -> (Metrics, f64) {
    let mut sim = s.build().unwrap();
    let mut m = Metrics::new(s.peak_dt);
    run(&mut sim, s.t_end, &mut m, Rows::Steps, |_| {}).unwrap();
    assert!(dipc::control::Controller::failure(sim.controller()).is_none());
    (m, sim.state().x)
}

/// The rig-ready rows of docs/rig.md: discrete LQR, integral action, 60 %
/// of the believed friction fed forward (their defaults).
fn compensated() -> Realism {
    let on = |name: &str| {
        dipc::model::field::find(&dipc::control::REALISM_FIELDS, name)
            .unwrap()
            .default
    };
    Realism {
        dlqr: Some(on("dlqr")),
        integral: Some(on("integral")),
        friction_ff: Some(on("friction_ff")),
        ..Realism::default()
    }
}

#[test]
fn believed_friction_is_compensated_and_the_cart_settles_at_the_origin() {
    let (m, x) = outcome(&scenario(Some((1.0, 2.0)), compensated()));
    eprintln!(
        "believed = true: stable since {:?}, x(20 s) = {x:e}",
        m.stable_since
    );
    assert!(
        m.stable_since.is_some_and(|t| t < 5.0),
        "{:?}",
        m.stable_since
    );
    assert!(x.abs() < 1e-6, "x = {x}");
}

#[test]
fn friction_believed_fifty_percent_off_still_settles() {
    for (c0, b0) in [(0.5, 1.0), (1.5, 3.0)] {
        let (m, x) = outcome(&scenario(Some((c0, b0)), compensated()));
        eprintln!(
            "believed c0 = {c0}, b0 = {b0}: stable since {:?}, x(20 s) = {x:e}",
            m.stable_since
        );
        assert!(
            m.stable_since.is_some_and(|t| t < 5.0),
            "c0 = {c0}: {:?}",
            m.stable_since
        );
        assert!(x.abs() < 1e-4, "c0 = {c0}: x = {x}");
    }
    // Unknown friction (believed 0): the integral alone.
    let (m, x) = outcome(&scenario(None, compensated()));
    eprintln!(
        "unknown friction: stable since {:?}, x(20 s) = {x:e}",
        m.stable_since
    );
    assert!(m.stable_since.is_some() && x.abs() < 1e-4, "x = {x}");
}

#[test]
fn without_compensation_the_cart_does_not_settle() {
    // The paper's controller, friction unknown: caught, never settled.
    let (m, x) = outcome(&scenario(None, Realism::default()));
    assert!(
        m.t_lqr.is_some() && m.stable_since.is_none(),
        "{:?}",
        m.stable_since
    );
    assert!(x.abs() > 1e-2, "x = {x}");
    // Feed-forward without the integral, friction believed half of what it is.
    let ff = Realism {
        dlqr: Some(1.0),
        friction_ff: Some(1.0),
        ..Realism::default()
    };
    let (m, _) = outcome(&scenario(Some((0.5, 1.0)), ff));
    assert!(m.stable_since.is_none(), "{:?}", m.stable_since);
}

#[test]
fn the_friction_rows_leave_a_frictionless_run_to_the_discrete_lqr() {
    // With no friction believed, feed-forward adds nothing: the run equals
    // the one with the discrete LQR alone, bit for bit.
    let mut a = scenario(
        None,
        Realism {
            dlqr: Some(1.0),
            ..Realism::default()
        },
    );
    let mut b = scenario(
        None,
        Realism {
            dlqr: Some(1.0),
            friction_ff: Some(0.6),
            ..Realism::default()
        },
    );
    for s in [&mut a, &mut b] {
        s.params = Params::paper();
        s.t_end = 6.0;
    }
    let (ma, xa) = outcome(&a);
    let (mb, xb) = outcome(&b);
    assert_eq!(xa.to_bits(), xb.to_bits());
    assert_eq!(ma.stable_since, mb.stable_since);
}
