//! The method's own part against what its docs promise: its modes, the
//! plans kept by what they are found from (the newest KEEP), the build
//! from a kept plan or a new one, the tracking law clamped to the
//! scenario's limits, the guards and breakpoints, LQR taking over where
//! the plan ends in the catch test, planning again off the plan or out of
//! the catch region (at most once a RETRY), new gains, the method's view.

use std::f64::consts::{FRAC_PI_2, TAU};
use std::sync::MutexGuard;

use super::fixtures::rising;
use super::ilqr::{rollout, Trajectory};
use super::*;
use crate::control::{Design, Realism};
use crate::model::energy;

/// The tests that keep plans take turns: the kept plans are the process's.
static TURN: Mutex<()> = Mutex::new(());

fn turn() -> MutexGuard<'static, ()> {
    TURN.lock().unwrap_or_else(|e| e.into_inner())
}

/// The paper's model and gains from `initial` under 100 N and 20 N·m.
fn input(initial: State) -> ControllerInput {
    let mut realism = Realism::default();
    (realism.u1_max, realism.u2_max) = (Some(100.0), Some(20.0));
    ControllerInput {
        realism,
        ..ControllerInput::paper(initial)
    }
}

/// Link 1 0.02 rad past the top, link 2 upright, at rest, the cart at `x`
/// (each test a start of its own: plans are kept by input).
fn near_top(x: f64) -> State {
    State::from_array([x, 0.0, FRAC_PI_2 + 0.02, 0.0, -0.02, 0.0])
}

/// Five knots of 20 ms from `i`'s start, small inputs: a plan of the
/// model, kept for `i`, and the method built from it.
fn built(i: &ControllerInput) -> Optimal {
    let p = problem(i).expect("a problem");
    let mut us = vec![[1.0, -0.1]; 5];
    let xs = rollout(&p, &i.initial.to_array(), &mut us, 0.02);
    let _t = turn();
    keep(Key::of(i), track::encode(&Trajectory { h: 0.02, xs, us }));
    Optimal::new(i).expect("built from the kept plan")
}

/// The last switch's instant, modes and reason.
fn last(c: &Optimal) -> (f64, ModeId, ModeId, &'static str) {
    let e = c.log().expect("a log").last().expect("a switch");
    (e.t, e.from, e.to, e.reason)
}

/// Two modes: tracking the plan, then LQR's balance (with LQR's caption).
#[test]
fn the_method_tracks_then_balances() {
    let (track, lqr) = (PlanMode::Track.id(), PlanMode::Lqr.id());
    assert_eq!(
        (track.as_str(), track.method(), track.balances()),
        ("track", ID, false)
    );
    assert_eq!(
        (lqr.as_str(), lqr.method(), lqr.balances()),
        ("lqr", ID, true)
    );
    assert_eq!(lqr.caption(), super::super::lqr::CAPTION);
}

/// A plan is kept by the model, the gains, the start, the limits and the
/// rail; by nothing else of the input (an open loop's inputs, sampling).
#[test]
fn a_plan_is_kept_by_what_it_is_found_from() {
    let i = input(near_top(0.0));
    let same = |change: &dyn Fn(&mut ControllerInput)| {
        let mut j = i.clone();
        change(&mut j);
        Key::of(&j) == Key::of(&i)
    };
    assert!(same(&|j| j.inputs = [1.0, 2.0]));
    assert!(same(&|j| j.realism.control_rate = Some(1000.0)));
    assert!(!same(&|j| j.params.m1 *= 1.01));
    assert!(!same(&|j| j.gains.alpha *= 1.01));
    assert!(!same(&|j| j.initial.x += 1e-9));
    assert!(!same(&|j| j.realism.u1_max = Some(101.0)));
    assert!(!same(&|j| j.realism.u2_max = Some(21.0)));
    assert!(!same(&|j| j.realism.rail_half = Some(0.4)));
}

/// The newest KEEP plans are kept: keeping one again replaces it and
/// makes it the newest; one more drops the oldest.
#[test]
fn the_newest_plans_are_kept() {
    let _t = turn();
    let keys: Vec<Key> = (0..=KEEP)
        .map(|k| Key::of(&input(near_top(0.3 + k as f64 * 1e-3))))
        .collect();
    for (k, key) in keys[..KEEP].iter().enumerate() {
        keep(key.clone(), vec![k as f64]);
    }
    for (k, key) in keys[..KEEP].iter().enumerate() {
        assert_eq!(kept(key).as_deref(), Some(&vec![k as f64]));
    }
    keep(keys[0].clone(), vec![-1.0]);
    keep(keys[KEEP].clone(), vec![-2.0]);
    assert_eq!(
        kept(&keys[0]).as_deref(),
        Some(&vec![-1.0]),
        "kept again: the newest"
    );
    assert!(kept(&keys[1]).is_none(), "the oldest dropped");
    assert!(keys[2..].iter().all(|k| kept(k).is_some()));
}

/// The problem is the input's model, gains, limits and rail with LQR on
/// them; a model or gains that are not valid are refused as such.
#[test]
fn the_problem_is_the_inputs_and_refuses_what_is_not_valid() {
    let mut i = input(near_top(0.0));
    i.realism.rail_half = Some(0.4);
    let p = problem(&i).expect("valid");
    let share = problem::PLAN_SHARE;
    assert_eq!((p.u_max, p.rail), ([100.0 * share, 20.0 * share], 0.4));
    assert_eq!(
        p.lqr,
        Lqr::design(&i.params, &i.gains.lqr).expect("designed")
    );
    let refused = |change: &dyn Fn(&mut ControllerInput)| {
        let mut j = i.clone();
        change(&mut j);
        problem(&j).err()
    };
    assert!(matches!(
        refused(&|j| j.params.m1 = -1.0),
        Some(MethodError::Params(_))
    ));
    assert!(matches!(
        refused(&|j| j.gains.k1 = -1.0),
        Some(MethodError::Gains(_))
    ));
}

/// Preparing finds the plan (its progress heard to the end) and keeps it;
/// a build then uses the kept plan as it is (one from a worker too), and
/// one without a kept plan finds and keeps it; kept numbers that are not
/// a plan, or a start with no plan, are refused with why.
#[test]
fn a_build_plans_once_and_keeps_the_plan() {
    let _t = turn();
    let i = input(State::upright());
    assert!(!(PREPARE.ready)(&i));
    let mut heard = Vec::new();
    let v = (PREPARE.run)(&i, &mut |f| heard.push(f)).expect("a plan");
    assert_eq!(heard.last(), Some(&1.0));
    assert!((PREPARE.ready)(&i));
    let p = problem(&i).expect("valid");
    let t = track::decode(&p, &i.initial.to_array(), &v).expect("a plan");
    assert!(p.catches(t.end()));
    let c = Optimal::new(&i).expect("built");
    assert_eq!(
        (&c.plan.traj.us, c.plan.t0, c.mode),
        (&t.us, 0.0, PlanMode::Track)
    );
    (PREPARE.keep)(&i, vec![0.02, 1.0, 2.0]);
    assert_eq!(Optimal::new(&i).expect("built").plan.traj.us, [[1.0, 2.0]]);
    (PREPARE.keep)(&i, vec![0.0]);
    let e = Optimal::new(&i).expect_err("not a plan");
    assert_eq!(
        e,
        MethodError::NoSolution("the kept plan is not a plan".into())
    );
    let mut other = i.clone();
    other.params.m1 *= 1.001;
    assert!(!(PREPARE.ready)(&other));
    assert_eq!(Optimal::new(&other).expect("planned").mode, PlanMode::Track);
    assert!((PREPARE.ready)(&other), "planned and kept");
    let mut nan = i.clone();
    nan.initial.x = f64::NAN;
    let why = search::shortest(&p, &nan.initial.to_array(), &mut |_| {}).expect_err("no plan");
    let e = (PREPARE.run)(&nan, &mut |_| {}).expect_err("no plan");
    assert_eq!(e, MethodError::NoSolution(why.clone()));
    assert_eq!(
        Optimal::new(&nan).expect_err("no plan"),
        MethodError::NoSolution(why)
    );
}

/// The tracking law's inputs are clamped to the scenario's limits (not
/// the plan's share of them): kept to a limit, cut just past it; on the
/// plan it is the plan's input, far off it the law at the limits; the
/// balancing mode's is LQR's.
#[test]
fn the_law_is_clamped_to_the_scenarios_limits() {
    let mut c = built(&input(near_top(0.01)));
    let close =
        |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12;
    assert!(close(c.clamp([100.0, -20.0]), [100.0, -20.0]));
    assert!(close(c.clamp([100.5, -20.5]), [100.0, -20.0]));
    assert!(close(c.clamp([-150.0, 5.0]), [-100.0, 5.0]));
    assert!(close(c.clamp([5.0, 25.0]), [5.0, 20.0]));
    let t = 1.5 * c.plan.traj.h;
    let on = State::from_array(c.plan.reference(t));
    let out = c.output(t, &on);
    assert_eq!((out.u, out.law), (c.plan.traj.us[1], Law::of(&TRACK_LAW)));
    let mut off = on;
    (off.x, off.th1, off.th1d) = (off.x + 1.0, off.th1 + 1.0, off.th1d + 10.0);
    let raw = c.plan.input(t, &off);
    assert!(raw[0].abs() > 100.0 || raw[1].abs() > 20.0, "{raw:?}");
    assert!(close(
        c.output(t, &off).u,
        [raw[0].clamp(-100.0, 100.0), raw[1].clamp(-20.0, 20.0)]
    ));
    c.mode = PlanMode::Lqr;
    assert_eq!(c.output(t, &off), c.problem.lqr.output(&off));
}

/// The guards: the time left of the plan while tracking; LQR's margin to
/// its catch region (the larger wrapped error of either link) while
/// balancing; the others never cross.
#[test]
fn the_guards_end_the_plan_and_mark_the_catch_region() {
    let mut c = built(&input(near_top(0.02)));
    let rest = [1.0; MAX_GUARDS - 1];
    let s = State::from_array([0.0, 0.0, FRAC_PI_2 + 0.3 + TAU, 0.0, -0.7, 0.0]);
    let g = c.guards(0.03, &s);
    assert!((g[0] - (c.plan.t_end() - 0.03)).abs() < 1e-15 && g[1..] == rest);
    c.mode = PlanMode::Lqr;
    let g = c.guards(0.03, &s);
    assert!(
        (g[0] - (CATCH - 0.7)).abs() < 1e-12 && g[1..] == rest,
        "{g:?}"
    );
    let s = State::from_array([0.0, 0.0, FRAC_PI_2 - 0.8 - TAU, 0.0, 0.1, 0.0]);
    assert!((c.guards(0.03, &s)[0] - (CATCH - 0.8)).abs() < 1e-12);
}

/// The next breakpoint is the plan's next knot after the last instant the
/// simulation showed (its start, its last update); none while balancing.
#[test]
fn breakpoints_are_the_plans_knots() {
    let mut c = built(&input(near_top(0.03)));
    let s = State::from_array(c.plan.reference(0.0));
    assert!((c.breakpoint() - 0.02).abs() < 1e-12);
    c.start(0.025, &s);
    assert!((c.breakpoint() - 0.04).abs() < 1e-12);
    assert!(!c.update(0.05, &s));
    assert!((c.breakpoint() - 0.06).abs() < 1e-12);
    c.mode = PlanMode::Lqr;
    assert_eq!(c.breakpoint(), f64::INFINITY);
}

/// While tracking nothing switches before the plan's end; at its end (to
/// within 1e-12 s) in the catch test LQR takes over, logged.
#[test]
fn at_the_plans_end_in_the_catch_test_lqr_takes_over() {
    let mut c = built(&input(near_top(0.04)));
    let top = State::upright();
    let end = c.plan.t_end();
    assert!(!c.update(end - 1e-9, &top));
    assert_eq!(c.mode(), PlanMode::Track.id());
    assert!(c.update(end - 5e-13, &top));
    assert_eq!(c.mode(), PlanMode::Lqr.id());
    let reason = "the plan ends in the catch test: LQR";
    assert_eq!(
        last(&c),
        (
            end - 5e-13,
            PlanMode::Track.id(),
            PlanMode::Lqr.id(),
            reason
        )
    );
}

/// At the plan's end off the catch test it plans again from there, even
/// if a try is due later (tracked from now, the next try a RETRY on); with
/// no plan from there, LQR.
#[test]
fn at_the_plans_end_off_the_catch_test_it_plans_again() {
    let mut c = built(&input(near_top(0.05)));
    let end = c.plan.t_end();
    let x = rising(&c.problem);
    assert!(!c.problem.catches(&x));
    c.retry_at = end + 10.0;
    assert!(c.update(end, &State::from_array(x)));
    assert_eq!(
        (c.mode, c.plan.t0, c.plan.traj.xs[0]),
        (PlanMode::Track, end, x)
    );
    let reason = "off the plan at its end: plan again from here";
    assert_eq!(
        last(&c),
        (end, PlanMode::Track.id(), PlanMode::Track.id(), reason)
    );
    assert_eq!(c.retry_at, end + RETRY);
    let end = c.plan.t_end();
    let nan = State::from_array([f64::NAN, 0.0, FRAC_PI_2, 0.0, 0.0, 0.0]);
    assert!(c.update(end, &nan));
    let reason = "off the plan at its end, and no plan from here: LQR";
    assert_eq!(
        last(&c),
        (end, PlanMode::Track.id(), PlanMode::Lqr.id(), reason)
    );
    assert_eq!(c.retry_at, end + RETRY);
}

/// Balancing, nothing happens inside the catch region; outside it a plan
/// from there is tried, at most once a RETRY.
#[test]
fn balancing_outside_the_catch_region_tries_a_plan_once_a_retry() {
    let mut c = built(&input(near_top(0.06)));
    c.mode = PlanMode::Lqr;
    assert!(!c.update(1.0, &State::upright()));
    assert_eq!(c.retry_at, f64::NEG_INFINITY);
    // Link 1 just past the region, the cart not a number: no plan there.
    let out = State::from_array([f64::NAN, 0.0, FRAC_PI_2 + 1.01 * CATCH, 0.0, 0.0, 0.0]);
    assert!(c.lqr_margin(&out) < 0.0);
    assert!(!c.update(2.0, &out));
    assert_eq!((c.mode, c.retry_at), (PlanMode::Lqr, 2.0 + RETRY));
    assert!(!c.update(2.0 + 0.5 * RETRY, &out));
    assert_eq!(c.retry_at, 2.0 + RETRY, "no try before the wait is over");
    assert!(!c.update(2.0 + RETRY, &out));
    assert_eq!(c.retry_at, 2.0 + 2.0 * RETRY);
    assert_eq!(c.log().expect("a log").count(), 0);
}

/// A hand lets go: in the catch test LQR balances (logged once); outside
/// it, a plan from there if one is found, else LQR (and within RETRY of a
/// try, no new one).
#[test]
fn a_hand_letting_go_hands_over_or_plans_again() {
    let mut c = built(&input(near_top(0.07)));
    let top = State::upright();
    c.restart(0.3, &top);
    let reason = "the hand let go inside the catch test";
    assert_eq!(
        last(&c),
        (0.3, PlanMode::Track.id(), PlanMode::Lqr.id(), reason)
    );
    let n = c.log().expect("a log").count();
    c.restart(0.4, &top);
    assert_eq!((c.log().expect("a log").count(), c.now), (n, 0.4));
    let x = rising(&c.problem);
    c.restart(0.5, &State::from_array(x));
    assert_eq!(
        (c.mode, c.plan.t0, c.plan.traj.xs[0], c.now),
        (PlanMode::Track, 0.5, x, 0.5)
    );
    let reason = "the hand let go: plan again from here";
    assert_eq!(
        last(&c),
        (0.5, PlanMode::Lqr.id(), PlanMode::Track.id(), reason)
    );
    c.restart(0.6, &State::from_array(x));
    assert_eq!((c.mode, c.plan.t0), (PlanMode::Lqr, 0.5));
    let reason = "the hand let go, and no plan from here: LQR";
    assert_eq!(
        last(&c),
        (0.6, PlanMode::Track.id(), PlanMode::Lqr.id(), reason),
        "every switch is logged"
    );
}

/// New gains: refused if not valid (nothing changed); else LQR designed
/// again as it was designed (continuous, or for the rig's period) and the
/// plan's feedback with the new weights.
#[test]
fn new_gains_redesign_lqr_and_the_feedback() {
    let i = input(near_top(0.08));
    let mut c = built(&i);
    let mut g = i.gains;
    g.k1 = -1.0;
    assert!(c.set_gains(g).is_err());
    assert_eq!(*c.gains(), i.gains);
    g = i.gains;
    g.lqr.q[0] *= 4.0;
    c.set_gains(g).expect("valid");
    assert_eq!(*c.gains(), g);
    assert_eq!(
        c.problem.lqr,
        Lqr::design(&i.params, &g.lqr).expect("designed")
    );
    let fresh = track::Tracked::new(&c.problem, c.plan.t0, c.plan.traj.clone());
    let mut s = State::from_array(c.plan.reference(0.03));
    s.th1 += 0.05;
    assert_eq!(c.plan.input(0.03, &s), fresh.input(0.03, &s));
    let rig = RigDesign {
        lqr: Design {
            period: Some(1e-3),
            integral: None,
        },
        ..RigDesign::default()
    };
    c.design_for(&rig).expect("designed");
    assert_eq!(
        c.problem.lqr,
        Lqr::design_for(&i.params, &g.lqr, &rig.lqr).expect("designed")
    );
    g.lqr.r[1] *= 2.0;
    c.set_gains(g).expect("valid");
    let sampled = Lqr::design_sampled(&i.params, &g.lqr, 1e-3, None).expect("designed");
    assert_eq!(c.problem.lqr, sampled);
    // A new E2T is the catch test's and the plot's.
    g.e2_target = crate::control::EnergyTarget::Custom(1.0);
    c.set_gains(g).expect("valid");
    assert_eq!((c.e2_target(), c.problem.e2t), (Some(1.0), 1.0));
}

/// The method's view: E2T (link 2's energy at rest upright), what ends
/// each mode, its log, itself behind the trait and in a copy.
#[test]
fn the_method_shows_its_target_switches_and_log() {
    let i = input(near_top(0.09));
    let mut c = built(&i);
    let top = energy::e2(&i.params, &State::upright());
    assert!((c.e2_target().expect("a target") - top).abs() < 1e-12);
    let tracking = "LQR takes over where the plan ends, in the paper's catch test";
    assert_eq!(c.next_switch(), tracking);
    assert!(c.log().expect("a log").events().is_empty());
    c.mode = PlanMode::Lqr;
    let balancing = "plans again from the current state if it leaves the catch region";
    assert_eq!(c.next_switch(), balancing);
    assert!(c.as_any().downcast_ref::<Optimal>().is_some());
    let copy = c.clone_box();
    let s = State::from_array([0.0, 0.1, FRAC_PI_2 + 0.1, 0.0, -0.1, 0.0]);
    assert_eq!(
        (copy.mode(), copy.output(0.1, &s)),
        (c.mode(), c.output(0.1, &s))
    );
    let _t = turn();
    keep(Key::of(&i), track::encode(&c.plan.traj));
    let built = (METHOD.build)(&i).expect("built from the kept plan");
    assert_eq!(built.mode(), PlanMode::Track.id());
}
