//! The rig-ready parts' defining equations, each against a computation of
//! its own (issue 41): what whole runs with loose outcomes would absorb.

use std::f64::consts::FRAC_PI_2;

use super::hand::{hand_force, Observer, Watch};
use super::{ChosenController, Controller, Design, Gains, Lqr, RigDesign, SwingUp};
use crate::model::{dynamics, Params, State, Terms};

/// The swing-up balancing (restarted inside the catch region) with the
/// rig-ready design `rig` on a model with cart friction (b0, c0).
fn balancing(rig: RigDesign, friction: (f64, f64), s: &State) -> SwingUp {
    let mut p = Params::paper();
    (p.b0, p.c0) = friction;
    let mut c = SwingUp::new(p, Gains::default(), &State::paper_initial()).unwrap();
    c.design_for(&rig).unwrap();
    c.restart(0.0, s);
    assert_eq!(c.mode().as_str(), "lqr", "caught at {s:?}");
    c
}

fn near_top(x: f64, xd: f64) -> State {
    State::from_array([x, xd, FRAC_PI_2 + 0.01, -0.02, -0.015, 0.03])
}

#[test]
fn friction_feed_forward_is_its_fraction_of_the_believed_friction_term_by_term() {
    let (b0, c0, f) = (2.0, 1.0, 0.6);
    let rig = RigDesign {
        friction_ff: Some(f),
        ..RigDesign::default()
    };
    for xd in [0.0, 0.004, -0.03, 0.25] {
        let s = near_top(0.01, xd);
        let c = balancing(rig, (b0, c0), &s);
        // The LQR on the model with the rest of the friction only.
        let mut rest = Params::paper();
        (rest.b0, rest.c0) = (b0 * (1.0 - f), c0 * (1.0 - f));
        let lqr = Lqr::design(&rest, &Gains::default().lqr).unwrap();
        assert!(
            (c.lqr().k - lqr.k).abs().max() < 1e-12,
            "designed on b0·(1−f), c0·(1−f)"
        );
        let u = c.output(0.0, &s).u;
        let lqr_u = lqr.output(&s).u;
        let viscous = f * b0 * xd;
        // Coulomb fed forward through a boundary layer of 2 cm/s.
        let coulomb = f * c0 * (xd / 0.02).tanh();
        assert!(
            (u[0] - (lqr_u[0] + viscous + coulomb)).abs() < 1e-12,
            "ẋ = {xd}: u1 {} against {} + {viscous} + {coulomb}",
            u[0],
            lqr_u[0]
        );
        assert!(
            (u[1] - lqr_u[1]).abs() < 1e-12,
            "nothing fed forward on the joint"
        );
    }
}

#[test]
fn the_cart_integral_stays_within_its_force_bound_at_every_sample_and_does_not_wind_up() {
    let period = 1e-3;
    let rig = RigDesign {
        lqr: Design {
            period: Some(period),
            integral: Some(1e5),
        },
        ..RigDesign::default()
    };
    // Held 5 cm off the origin (a push the integral alone would answer
    // with ever more force): z grows by T·x a sample until ki·z reaches 5 N.
    let s = near_top(0.05, 0.0);
    let mut c = balancing(rig, (0.0, 0.0), &s);
    let ki = c.lqr().ki[0];
    assert!(ki.abs() > 0.0);
    let mut reached = false;
    for k in 1..20_000 {
        c.update(k as f64 * period, &s);
        let force = (ki * c.cart_integral()).abs();
        assert!(
            force <= 5.0 * (1.0 + 1e-12),
            "sample {k}: the integral's force {force} N"
        );
        if k == 2 {
            assert!(
                (c.cart_integral() - period * 0.05).abs() < 1e-15,
                "z ← z + T·x"
            );
        }
        reached |= force >= 5.0 * (1.0 - 1e-12);
    }
    assert!(reached, "the bound is reached");
    // Saturated and pushing further: z does not move; saturated but the
    // integral pulling back: it does. On both sides of the origin (moving
    // fast enough towards it, the state's own terms turn u1 round).
    let saturated = RigDesign {
        u1_max: Some(1e-3),
        ..rig
    };
    for x in [0.05, -0.05] {
        let pushes = |s: &State| {
            let c = balancing(rig, (0.0, 0.0), s);
            (-ki * period * s.x) * c.output(0.0, s).u[0] > 0.0
        };
        let states: Vec<State> = (-40..=40).map(|k| near_top(x, 0.05 * k as f64)).collect();
        let further = states.iter().find(|s| pushes(s)).expect("pushing further");
        let back = states.iter().find(|s| !pushes(s)).expect("pulling back");
        for (s, moves) in [(further, false), (back, true)] {
            let mut c = balancing(saturated, (0.0, 0.0), s);
            for k in 1..=3 {
                c.update(k as f64 * period, s);
            }
            let want = if moves { 2.0 * period * x } else { 0.0 };
            assert!(
                (c.cart_integral() - want).abs() < 1e-12,
                "x = {x}, ẋ = {}: z {} against {want}",
                s.xd,
                c.cart_integral()
            );
        }
    }
}

/// One RK4 step of the plant under inputs `u` and an external force `d`.
fn rk4(p: &Params, s: &State, u: [f64; 2], d: [f64; 3], h: f64) -> State {
    let f = |y: [f64; 6]| dynamics::derivative(&Terms::new(p, &State::from_array(y)), u, d);
    let add = |a: [f64; 6], b: [f64; 6], w: f64| std::array::from_fn(|i| a[i] + w * b[i]);
    let y = s.to_array();
    let k1 = f(y);
    let k2 = f(add(y, k1, h / 2.0));
    let k3 = f(add(y, k2, h / 2.0));
    let k4 = f(add(y, k3, h));
    State::from_array(std::array::from_fn(|i| {
        y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    }))
}

/// The observer updated every `rate` RK4 steps of `h` along the plant's
/// motion from `s` under `u` and `d`, for `steps` steps; `check` sees each
/// update's time and estimate.
fn observe(
    s: State,
    (u, d): ([f64; 2], [f64; 3]),
    (h, rate, steps): (f64, usize, usize),
    mut check: impl FnMut(f64, [f64; 3]),
) -> Observer {
    let p = Params::paper();
    let mut s = s;
    let mut obs = Observer::default();
    let at = |obs: &mut Observer, t: f64, s: &State| {
        let terms = Terms::new(&p, s);
        obs.advance(&terms, t, Some(u));
        obs.inputs_from(&terms, t, u);
    };
    at(&mut obs, 0.0, &s);
    for k in 1..=steps {
        s = rk4(&p, &s, u, d, h);
        if k % rate == 0 {
            let t = k as f64 * h;
            at(&mut obs, t, &s);
            check(t, obs.estimate());
        }
    }
    obs
}

#[test]
fn the_momentum_observer_follows_a_constant_force_with_its_bandwidth() {
    let p = Params::paper();
    let force = 3.0;
    // The documented 50 ms time constant (1 / BANDWIDTH).
    let tau: f64 = 0.05;
    // The plant under a constant force on the cart and no inputs (RK4 at
    // 0.1 ms), the observer updated at 1 kHz on its states.
    let (h, rate) = (1e-4, 10);
    let steps = (2.0 * tau / h).round() as usize;
    let obs = observe(
        State::hanging(),
        ([0.0; 2], [force, 0.0, 0.0]),
        (h, rate, steps),
        |t, r| {
            let want = force * (1.0 - (-t / tau).exp());
            assert!(
                (r[0] - want).abs() < 0.01 * force,
                "t = {t}: r_x {} against {want}",
                r[0]
            );
            assert!(
                r[1].abs() < 0.01 * force && r[2].abs() < 0.01 * force,
                "nothing on the joints: {r:?}"
            );
        },
    );
    assert!(
        (hand_force(&p, obs.estimate()) - force * (1.0 - (-2.0f64).exp())).abs() < 0.01 * force
    );
}

#[test]
fn the_momentum_observer_reads_nothing_along_a_free_motion_under_inputs() {
    // Moving fast, pushed by the inputs, nothing external: the momentum it
    // starts with and every known term of its rate (inputs, Coriolis,
    // gravity, Ȧq̇) must cancel, or the estimate reads them as a hand.
    let s = State::from_array([0.1, 0.8, 2.0, -3.0, 0.7, 5.0]);
    observe(s, ([4.0, -0.3], [0.0; 3]), (1e-4, 10, 3000), |t, r| {
        assert!(
            r.iter().all(|v| v.abs() < 0.01),
            "t = {t}: {r:?} read on a free motion"
        );
    });
}

#[test]
fn the_watch_keeps_its_documented_thresholds_and_times() {
    // A hand: above 1.5 N for 0.12 s (0.5 s while LQR balances); gone:
    // below 0.6 N for 0.25 s. Just inside and just outside each.
    let held_after = |force: f64, lasting: f64, patient: bool| {
        let mut w = Watch::default();
        let mut t = 0.0;
        while t <= lasting + 1e-9 {
            w.update(t, force, patient);
            t += 1e-3;
        }
        w.held
    };
    assert!(!held_after(1.49, 2.0, false), "below 1.5 N: never");
    assert!(!held_after(1.51, 0.118, false) && held_after(1.51, 0.122, false));
    assert!(!held_after(1.51, 0.498, true) && held_after(1.51, 0.502, true));
    let released_after = |force: f64, lasting: f64| {
        let mut w = Watch::default();
        let mut t = 0.0;
        while !w.held {
            w.update(t, 10.0, false);
            t += 1e-3;
        }
        let start = t;
        while t <= start + lasting + 1e-9 {
            w.update(t, force, false);
            t += 1e-3;
        }
        !w.held
    };
    assert!(!released_after(0.61, 2.0), "above 0.6 N: still held");
    assert!(!released_after(0.59, 0.248) && released_after(0.59, 0.252));
}
