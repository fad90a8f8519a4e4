//! The supervisor's own part (issue 41): the hand watch's observer as the
//! method's samples feed it (its step response, the held inputs of a
//! sampled loop, its anchoring while velocities settle), what the method is
//! told and shows while a hand holds and after it lets go, and the method's
//! view through it. The plant here is the model itself, stepped by RK4 with
//! the inputs held over each sample and an external force added: a hand
//! the supervisor never reads, only infers.

use super::*;
use crate::control::hand::{OFF_TIME, ON_TIME};
use crate::control::Gains;
use crate::model::dynamics::derivative;

fn input(s0: State) -> ControllerInput {
    ControllerInput::paper(s0)
}

/// A swing-up from hanging at rest, told it runs sampled (zero-order hold)
/// with velocities settled after `settle` s.
fn sampled(settle: f64) -> Supervisor {
    let mut sup = Supervisor::new(ControllerKind::SWING_UP, &input(State::hanging())).unwrap();
    sup.set_rig([None; 2], true, 0.0, [0.0; 2], settle);
    sup
}

/// The plant over one sample of `dt` s from `s`: the inputs `u` held, the
/// external force `d` on.
fn step(s: State, u: [f64; 2], d: [f64; 3], dt: f64) -> State {
    let p = Params::paper();
    let f = |s: [f64; 6]| derivative(&Terms::new(&p, &State::from_array(s)), u, d);
    let y = s.to_array();
    let add = |k: [f64; 6], h: f64| std::array::from_fn(|i| y[i] + h * k[i]);
    let k1 = f(y);
    let k2 = f(add(k1, dt / 2.0));
    let k3 = f(add(k2, dt / 2.0));
    let k4 = f(add(k3, dt));
    State::from_array(std::array::from_fn(|i| {
        y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    }))
}

/// Runs from hanging at rest, sampled every `dt` s to `t_end`, with the
/// cart pushed by `push(t)` N over the sample from t; `look` sees each
/// sample's time, state and inputs after its update.
fn run(
    sup: &mut Supervisor,
    dt: f64,
    t_end: f64,
    push: impl Fn(f64) -> f64,
    mut look: impl FnMut(f64, [f64; 2], &Supervisor),
) {
    let p = Params::paper();
    let mut s = State::hanging();
    sup.start(0.0, &s);
    for k in 0..=(t_end / dt).round() as usize {
        let t = k as f64 * dt;
        if k > 0 {
            sup.update(t, &s);
        }
        let u = sup.output_given(t, &s, &Terms::new(&p, &s)).u;
        look(t, u, sup);
        s = step(s, u, [push(t), 0.0, 0.0], dt);
    }
}

#[test]
fn the_estimate_follows_a_push_with_the_observers_time_constant() {
    // 3 N on the cart from 0.2 s: after 1/K_O = 50 ms the estimate reads
    // 1 − 1/e of it (the sampled filter at 1 ms: (1 − K_O·h)^50, 0.6 % off).
    let dt = 1e-3;
    let mut sup = sampled(0.0);
    let (mut at_zero, mut at_tau) = (None, None);
    let push = |t: f64| if t >= 0.2 - 1e-9 { 3.0 } else { 0.0 };
    run(&mut sup, dt, 0.25, push, |t, _, sup| {
        let r = sup.hand_estimate().unwrap();
        if (t - 0.2).abs() < 1e-9 {
            at_zero = Some(r);
        }
        if (t - 0.25).abs() < 1e-9 {
            at_tau = Some(r);
        }
    });
    let (r0, r) = (at_zero.unwrap(), at_tau.unwrap());
    assert!(r0.iter().all(|v| v.abs() < 0.01), "before the push: {r0:?}");
    let want = 3.0 * (1.0 - (-1.0f64).exp());
    assert!((r[0] - want).abs() < 0.02 * want, "{r:?} against {want}");
    assert!(r[1].abs() < 0.01 && r[2].abs() < 0.01, "{r:?}");
    // An open loop has no watch.
    let open = Supervisor::new(ControllerKind::PASSIVE, &input(State::hanging())).unwrap();
    assert_eq!(open.hand_estimate(), None);
}

#[test]
fn a_sampled_loop_is_read_with_its_inputs_held() {
    // The swing-up's inputs change from one 10 ms sample to the next by
    // over 0.1 N (0.15 N measured); read as held, they explain the motion
    // and the estimate stays at the integration's error (2e-4 N measured),
    // where reading them as changing along the sample would be off by half
    // a step's change.
    let mut sup = sampled(0.0);
    let (mut worst, mut swing) = (0.0f64, 0.0f64);
    let mut last_u: Option<[f64; 2]> = None;
    run(
        &mut sup,
        0.01,
        2.0,
        |_| 0.0,
        |_, u, sup| {
            let r = sup.hand_estimate().unwrap();
            worst = worst.max(hand_force(&Params::paper(), r));
            if let Some(last) = last_u.replace(u) {
                swing = swing
                    .max((u[0] - last[0]).abs())
                    .max((u[1] - last[1]).abs());
            }
        },
    );
    assert!(swing > 0.1, "the inputs barely change: {swing} N");
    assert!(worst < 1e-3, "no hand, yet {worst} N");
}

#[test]
fn the_observer_is_anchored_until_the_velocities_settle() {
    // Settled after 4 samples of 1/64 s (exact in binary): the estimate is
    // zero at every update before, under a push from the start, and reads
    // the push at the fourth.
    let dt = 1.0 / 64.0;
    let mut sup = sampled(4.0 * dt);
    let mut seen = Vec::new();
    run(
        &mut sup,
        dt,
        6.0 * dt,
        |_| 3.0,
        |t, _, sup| {
            seen.push((t, sup.hand_estimate().unwrap()[0]));
        },
    );
    // seen[k] is at k/64 s.
    for &(t, r) in &seen[..4] {
        assert_eq!(r, 0.0, "at {t} s, settling");
    }
    assert!(seen[4].1 > 0.3, "at the settle time: {:?}", seen[4]);
}

#[test]
fn a_hand_sets_the_method_aside_and_it_starts_again_once_let_go() {
    // 10 N on the cart from 0.5 s to 1.0 s while the swing-up pumps.
    let dt = 1e-3;
    let mut sup = sampled(0.0);
    let (mut noticed, mut let_go) = (None::<f64>, None::<f64>);
    let push = |t: f64| if (0.5..1.0).contains(&t) { 10.0 } else { 0.0 };
    run(&mut sup, dt, 2.0, push, |t, _, sup| {
        if sup.held() {
            noticed.get_or_insert(t);
            assert_eq!(sup.mode(), ModeId::HELD);
            assert!(sup.next_switch().starts_with("a hand holds it"));
            assert!(sup.reason().starts_with("a hand was noticed"));
            assert_eq!(sup.guards(t, &State::hanging()), [1.0; MAX_GUARDS]);
            assert_eq!(sup.breakpoint(), f64::INFINITY);
        } else {
            if noticed.is_some() {
                let_go.get_or_insert(t);
            }
            assert_ne!(sup.mode(), ModeId::HELD);
            assert_eq!(sup.next_switch(), sup.chosen().next_switch());
            let last = sup.chosen().log().and_then(|l| l.last());
            assert_eq!(
                sup.reason(),
                last.map_or("the first mode, chosen from the scenario's start", |e| e
                    .reason)
            );
        }
    });
    let (on, off) = (noticed.expect("a hand noticed"), let_go.expect("let go"));
    assert!(
        (0.5 + ON_TIME..0.6 + ON_TIME).contains(&on),
        "noticed at {on}"
    );
    assert!(
        (1.0..1.0 + 2.0 * OFF_TIME + 0.2).contains(&off),
        "let go at {off}"
    );
    // The method started again when the hand let go, not when it came.
    let events = sup.chosen().log().unwrap().events();
    let again: Vec<f64> = events
        .iter()
        .filter(|e| e.reason.starts_with("the hand let go"))
        .map(|e| e.t)
        .collect();
    assert_eq!(again.len(), 1, "{events:?}");
    assert!(
        (off - dt..=off).contains(&again[0]),
        "{again:?}, let go at {off}"
    );
}

#[test]
fn the_method_kind_and_gains_are_the_methods() {
    let s0 = State::hanging();
    let cart = Supervisor::new(ControllerKind::CART_ENERGY, &input(s0)).unwrap();
    assert_eq!(cart.kind(), ControllerKind::CART_ENERGY);
    let mut sup = Supervisor::new(ControllerKind::SWING_UP, &input(s0)).unwrap();
    assert_eq!(sup.kind(), ControllerKind::SWING_UP);
    let g = Gains {
        k1: 2.5,
        ..Gains::default()
    };
    sup.set_gains(g).unwrap();
    assert_eq!(sup.chosen().gains().k1, 2.5);
    let bad = Gains {
        k1: -1.0,
        ..Gains::default()
    };
    assert!(sup.set_gains(bad).is_err());
    // The model it believes, not the nominal one; an open loop has none.
    let mut believed = input(s0);
    believed.params.m2 *= 1.1;
    let sup = Supervisor::new(ControllerKind::SWING_UP, &believed).unwrap();
    assert_eq!(sup.model(), Some(believed.params));
    let open = Supervisor::new(ControllerKind::PASSIVE, &believed).unwrap();
    assert_eq!(open.model(), None);
}

#[test]
fn an_update_says_when_the_methods_law_changed() {
    // Every switch of the method's mode is reported by the update that
    // made it (the solver ends its step there), with no hand about.
    let p = Params::paper();
    let mut sup = sampled(0.0);
    let mut s = State::hanging();
    sup.start(0.0, &s);
    let mut switches = 0;
    for k in 1..=3000 {
        let t = k as f64 * 1e-3;
        let before = sup.mode();
        let changed = sup.update(t, &s);
        if sup.mode() != before {
            assert!(
                changed,
                "{before:?} to {:?} at {t} s unreported",
                sup.mode()
            );
            switches += 1;
        }
        let u = sup.output_given(t, &s, &Terms::new(&p, &s)).u;
        s = step(s, u, [0.0; 3], 1e-3);
    }
    assert!(switches >= 3, "only {switches} switches in 3 s");
}
