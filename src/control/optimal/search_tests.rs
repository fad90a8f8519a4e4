//! The search's parts against what they must compute, worked out here:
//! the paper method's run against the simulator's own run of it, one
//! closed-loop RK4 step against a converged integration, tracking on and
//! off a plan, cutting and compressing on hand-made trajectories, the
//! first catch at each of its conditions; the first and the shortest plan
//! from the top (where each compression is a catch again: the whole
//! budget of solves spent) and from a short swing-up (where the cut
//! halves below the least), their progress and their refusals.

use std::f64::consts::FRAC_PI_2;

use super::super::fixtures::{problem, rising, rising_from};
use super::super::problem::PAPER_PEAKS;
use super::*;
use crate::control::ControllerKind;
use crate::model::wrap_pi;
use crate::sim::{outcome::observed, Preset};

/// Knots of 10 ms through the states `xs` (not a trajectory of the
/// model), the inputs zero.
fn through(xs: &[X]) -> Trajectory {
    Trajectory {
        h: 0.01,
        xs: xs.to_vec(),
        us: vec![[0.0; 2]; xs.len() - 1],
    }
}

/// The paper method's run is its run in the simulator (adaptive steps,
/// switches at their instants): the same start, LQR taking over within a
/// knot of the same instant, at nearly the same state, as link 2 comes
/// within the handover angle of the top; its knots about [`KNOT`] wide;
/// the averaged inputs replay most knots on the model.
#[test]
fn the_paper_run_is_the_simulators_run_of_the_paper_method() {
    let p = problem([Some(PAPER_PEAKS[0]), Some(PAPER_PEAKS[1])], None);
    let x0 = State::paper_initial().to_array();
    let run = paper_run(&p, &x0).expect("the paper catches");
    let mut scn = Preset::Paper.scenario();
    scn.controller = ControllerKind::SWING_UP;
    (scn.realism.u1_max, scn.realism.u2_max) = (Some(PAPER_PEAKS[0]), Some(PAPER_PEAKS[1]));
    scn.t_end = 2.0;
    assert_eq!((scn.initial.to_array(), scn.params), (x0, p.params));
    let mut caught = None;
    observed(&scn, |s| {
        if caught.is_none() && s.mode.balances() {
            caught = Some((s.t, s.state.to_array()));
        }
    });
    let (t, end) = caught.expect("the simulator's run catches");
    assert_eq!(run.xs[0], x0);
    assert!(
        (run.duration() - t).abs() < KNOT,
        "{} s, the simulator's {t} s",
        run.duration()
    );
    for i in 0..6 {
        let tol = if i % 2 == 0 { 0.01 } else { 0.2 };
        assert!(
            (run.end()[i] - end[i]).abs() < tol,
            "[{i}] {:?} {end:?}",
            run.end()
        );
    }
    let link2 = wrap_pi(run.end()[2] + run.end()[4] - FRAC_PI_2);
    assert!(
        link2.abs() <= p.gains.handover_angle,
        "link 2 {link2} off the top"
    );
    let n = run.us.len() as f64;
    assert!(run.h <= KNOT && run.h > KNOT * (n - 1.0) / n, "{}", run.h);
    let mut replay: Vec<f64> = (0..run.us.len())
        .map(|k| {
            let (a, b) = (run.xs[k], run.xs[k + 1]);
            let s = p.step(&a, &run.us[k], run.h);
            let off = (0..6).map(|i| (s[i] - b[i]).abs()).fold(0.0, f64::max);
            off / (0..6).map(|i| (b[i] - a[i]).abs()).fold(0.0, f64::max)
        })
        .collect();
    replay.sort_by(f64::total_cmp);
    assert!(
        replay[replay.len() / 2] < 0.01,
        "median {}",
        replay[replay.len() / 2]
    );
}

/// The paper's run is under the scenario's limits, not the plan's share:
/// at 20 N and 5 N·m whole knots saturate at the limits, none past them.
#[test]
fn the_paper_run_saturates_at_the_scenarios_limits() {
    let lim = [20.0, 5.0];
    let p = problem([Some(lim[0]), Some(lim[1])], None);
    let run = paper_run(&p, &State::paper_initial().to_array()).expect("the paper catches");
    for i in 0..2 {
        assert!(run.us.iter().all(|u| u[i].abs() <= lim[i]));
        let most = run.us.iter().map(|u| u[i].abs()).fold(0.0, f64::max);
        assert!(most > lim[i] * (1.0 - 1e-12), "input {i}: at most {most}");
    }
}

/// Refusals: the paper's method cannot start (its own words after the
/// planner's), or it does not catch within PAPER_HORIZON (limits too
/// small for it; a start that is not a state, at once).
#[test]
fn the_paper_run_refuses_with_its_reason() {
    let mut p = problem([None; 2], None);
    p.gains.k1 = -1.0;
    let x0 = State::paper_initial();
    let why = SwingUp::new(p.params, p.gains, &x0).expect_err("k1 < 0");
    let e = paper_run(&p, &x0.to_array()).expect_err("no start");
    assert_eq!(
        e,
        format!("the planner's first guess, the paper's method, cannot start: {why}")
    );
    let late = format!(
        "no trajectory: the paper's method, the planner's first guess, does not catch within {PAPER_HORIZON} s from here under these limits"
    );
    let tiny = problem([Some(0.01), Some(0.001)], None);
    assert_eq!(
        paper_run(&tiny, &State::hanging().to_array()).expect_err("no catch"),
        late
    );
    let nan = [f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0];
    assert_eq!(
        paper_run(&problem([None; 2], None), &nan).expect_err("not a state"),
        late
    );
}

/// One closed-loop step of [`PAPER_DT`] is classical RK4: the law read at
/// each stage's instant and state. Against RK4 on a thousand sub-steps of
/// a law ramping at 200 kN/s from the step's start and feeding back the
/// cart.
#[test]
fn a_closed_loop_step_is_rk4_of_the_law() {
    let p = problem([None; 2], None);
    let c = SwingUp::new(p.params, p.gains, &State::paper_initial()).expect("starts");
    let (t0, dt) = (0.3, PAPER_DT);
    let law =
        |_: &SwingUp, t: f64, s: &X| [2e5 * (t - t0) - 50.0 * s[0], -4e4 * (t - t0) + 10.0 * s[1]];
    let x0 = [0.05, 0.3, 1.0, -2.0, 0.5, 4.0];
    let got = rk4(&p, &c, t0, &x0, dt, &law);
    let f = |t: f64, s: &X| {
        crate::model::dynamics::state_derivative(&p.params, &State::from_array(*s), law(&c, t, s))
    };
    let n = 1000;
    let h = dt / f64::from(n);
    let mut s = x0;
    for k in 0..n {
        let t = t0 + f64::from(k) * h;
        let at = |k: &X, w: f64| -> X { std::array::from_fn(|i| s[i] + w * k[i]) };
        let k1 = f(t, &s);
        let k2 = f(t + h / 2.0, &at(&k1, h / 2.0));
        let k3 = f(t + h / 2.0, &at(&k2, h / 2.0));
        let k4 = f(t + h, &at(&k3, h));
        s = std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));
    }
    for i in 0..6 {
        assert!((got[i] - s[i]).abs() < 1e-7, "[{i}] {} {}", got[i], s[i]);
    }
}

/// The tracking weights are the balancing LQR's, on the diagonals.
#[test]
fn the_tracking_weights_are_the_balancing_lqrs() {
    let p = problem([None; 2], None);
    let (q, r) = weights(&p);
    for i in 0..6 {
        for j in 0..6 {
            assert_eq!(q[(i, j)], if i == j { p.gains.lqr.q[i] } else { 0.0 });
        }
    }
    for i in 0..2 {
        for j in 0..2 {
            assert_eq!(r[(i, j)], if i == j { p.gains.lqr.r[i] } else { 0.0 });
        }
    }
}

/// Tracking a trajectory of the model reproduces it; tracking a reference
/// that is not one (its inputs changed) feeds back u = u_k − K_k (x − x_k)
/// with time-varying LQR's gains, clamped, and ends nearer the reference
/// than its inputs played open loop.
#[test]
fn tracking_holds_the_model_to_a_reference() {
    let p = problem([Some(100.0), Some(20.0)], None);
    let pf = p.terminal_matrix();
    let x0 = [0.0, 0.0, FRAC_PI_2 + 0.05, 0.0, -0.08, 0.0];
    let mut us = vec![[2.0, -0.5]; 30];
    let xs = ilqr::rollout(&p, &x0, &mut us, 0.01);
    let model = Trajectory { h: 0.01, xs, us };
    let same = tracked(&p, &model, &pf);
    assert_eq!((same.xs, same.us), (model.xs.clone(), model.us.clone()));
    let mut reference = model.clone();
    for (k, u) in reference.us.iter_mut().enumerate() {
        (u[0], u[1]) = (u[0] + 150.0 * (k as f64 * 0.7).sin(), u[1] - 3.0);
    }
    let t = tracked(&p, &reference, &pf);
    let (q, r) = weights(&p);
    let gains = ilqr::tvlqr(&p, &reference, &q, &r, &pf);
    let mut x = x0;
    assert_eq!(gains.len(), 30);
    for (k, gain) in gains.iter().enumerate() {
        let e: X = std::array::from_fn(|i| x[i] - reference.xs[k][i]);
        let fb = |j: usize| (0..6).map(|i| gain[(j, i)] * e[i]).sum::<f64>();
        let u = ilqr::clamp(
            &p,
            &[reference.us[k][0] - fb(0), reference.us[k][1] - fb(1)],
        );
        assert!(
            (t.us[k][0] - u[0]).abs() < 1e-9 && (t.us[k][1] - u[1]).abs() < 1e-9,
            "{k}"
        );
        x = p.step(&x, &t.us[k], t.h);
        assert_eq!(t.xs[k + 1], x);
    }
    let mut open = reference.us.clone();
    let played = ilqr::rollout(&p, &x0, &mut open, 0.01);
    let off = |a: &X| {
        (0..6)
            .map(|i| (a[i] - reference.end()[i]).powi(2))
            .sum::<f64>()
    };
    assert!(off(t.end()) < 0.1 * off(played.last().expect("played")));
}

/// A trajectory's first share is its first knots, the share's count
/// rounded, at least one and at most all.
#[test]
fn a_share_of_a_trajectory_is_its_first_knots() {
    let xs: Vec<X> = (0..=10).map(|k| [k as f64; 6]).collect();
    let t = through(&xs);
    for (share, n) in [
        (0.34, 3),
        (0.35, 4),
        (0.0, 1),
        (0.04, 1),
        (1.0, 10),
        (2.0, 10),
    ] {
        let c = truncated(&t, share);
        assert_eq!((c.h, c.us.len(), &c.xs[..]), (t.h, n, &xs[..=n]), "{share}");
    }
}

/// The first plan's guesses: the whole run, then its first 4, 2 and 1 s,
/// only those shorter than the run (a run of exactly 2 s: the whole, then
/// its first second).
#[test]
fn the_first_guesses_are_the_run_then_its_shorter_beginnings() {
    for (knots, want) in [
        (500, vec![500, 400, 200, 100]),
        (200, vec![200, 100]),
        (90, vec![90]),
    ] {
        let xs: Vec<X> = (0..=knots).map(|k| [k as f64; 6]).collect();
        let t = through(&xs);
        let got: Vec<usize> = guesses(&t).map(|g| g.us.len()).collect();
        assert_eq!(got, want, "{} s", t.duration());
        for g in guesses(&t) {
            assert_eq!((g.h, &g.xs[..]), (t.h, &xs[..=g.us.len()]));
        }
    }
}

/// Played `ratio` times as fast: a straight-line motion is the same line
/// at `ratio` times the speed, on knots of at most [`KNOT`] over the
/// duration divided by `ratio`; each knot's input is the old one at its
/// middle's instant times ratio² (accelerations scale so).
#[test]
fn compressing_plays_a_trajectory_faster() {
    let (h, n, ratio) = (0.01, 10, 1.3);
    let (p0, v) = ([0.1, 1.0, -0.3], [0.5, -2.0, 3.0]);
    let at = |t: f64| -> X {
        [
            p0[0] + v[0] * t,
            v[0],
            p0[1] + v[1] * t,
            v[1],
            p0[2] + v[2] * t,
            v[2],
        ]
    };
    let t = Trajectory {
        h,
        xs: (0..=n).map(|k| at(k as f64 * h)).collect(),
        us: (0..n).map(|k| [k as f64, -2.0 * k as f64]).collect(),
    };
    let c = compressed(&t, ratio);
    let duration = n as f64 * h / ratio;
    assert!((c.duration() - duration).abs() < 1e-15);
    assert_eq!(c.us.len(), (duration / KNOT).ceil() as usize);
    assert!(c.h <= KNOT);
    for (k, x) in c.xs.iter().enumerate() {
        let old = at(k as f64 * c.h * ratio);
        for i in 0..6 {
            // The first knot is the start itself.
            let want = if i % 2 == 1 && k > 0 {
                old[i] * ratio
            } else {
                old[i]
            };
            assert!(
                (x[i] - want).abs() < 1e-12,
                "knot {k} [{i}]: {} {want}",
                x[i]
            );
        }
    }
    for (k, u) in c.us.iter().enumerate() {
        let i = ((k as f64 + 0.5) * c.h * ratio / h) as usize;
        assert_eq!(
            *u,
            [t.us[i][0] * ratio * ratio, t.us[i][1] * ratio * ratio],
            "{k}"
        );
    }
}

/// A plan ends at its first knot after the start in the catch test with
/// LQR settling from it (a catch LQR cannot settle does not count); none
/// past a state not finite or a cart past RAIL_HARD of the rail, none
/// without a catch.
#[test]
fn a_plan_ends_at_its_first_catch_that_settles() {
    let p = problem([None; 2], None);
    let (hang, top) = (State::hanging().to_array(), State::upright().to_array());
    let ends = |p: &Problem, xs: &[X]| to_first_catch(p, through(xs)).map(|t| t.us.len());
    assert_eq!(ends(&p, &[hang, hang, top, top]), Some(2));
    assert_eq!(ends(&p, &[top, top, top]), Some(1));
    assert_eq!(ends(&p, &[top, hang, top]), Some(2), "not at its start");
    assert_eq!(ends(&p, &[hang, hang]), None);
    let mut nan = hang;
    nan[1] = f64::NAN;
    assert_eq!(ends(&p, &[hang, nan, top]), None);
    let mut far = hang;
    far[0] = RAIL_HARD * p.rail * (1.0 + 1e-9);
    assert_eq!(ends(&p, &[hang, far, top]), None);
    far[0] = RAIL_HARD * p.rail * (1.0 - 1e-9);
    assert_eq!(ends(&p, &[hang, far, top]), Some(2));
    // Off the top inside the catch test: LQR settles it with the paper's
    // peaks, not without authority (the top itself is settled already).
    let mut off = top;
    (off[2], off[4]) = (FRAC_PI_2 + 0.05, -0.05);
    let none = problem([Some(0.0), Some(0.0)], None);
    assert!(p.catches(&off) && none.catches(&off));
    assert_eq!(ends(&p, &[hang, off, top]), Some(1));
    assert_eq!(ends(&none, &[hang, off, top]), Some(2));
}

/// The first plan from the top is the paper's run there optimised: from
/// the start, a rollout of its inputs on the paper run's knots, ending in
/// the catch test with LQR settling; the search goes on with the catch
/// bounded by the paper's own hand-over's cost to go.
#[test]
fn the_first_plan_from_the_top_ends_in_a_catch() {
    let p = problem([None; 2], None);
    let top = State::upright().to_array();
    let paper = paper_run(&p, &top).expect("the paper catches");
    let (t, bounded) = first_with(&p, &top, MAX_ITER).expect("a plan");
    assert_eq!(t.xs[0], top);
    assert_eq!(t.h, paper.h);
    assert!(t.duration() <= paper.duration());
    let mut us = t.us.clone();
    assert_eq!(ilqr::rollout(&p, &top, &mut us, t.h), t.xs);
    assert!(p.catches(t.end()) && p.settles(t.end()));
    assert_eq!(bounded.catch_cost, p.cost_to_go(paper.end()));
    assert_eq!(first(&p, &top).expect("a plan").us, t.us);
}

/// No plan: the optimisation reaches no catch (E2T out of reach: no state
/// is in the energy band), with the paper run's duration in the reason;
/// or the paper's run refuses, in its words.
#[test]
fn the_first_plan_refuses_with_its_reason() {
    let mut p = problem([None; 2], None);
    let top = State::upright().to_array();
    let paper = paper_run(&p, &top).expect("the paper catches");
    p.e2t *= 100.0;
    assert_eq!(
        first(&p, &top).expect_err("no catch"),
        format!(
            "no trajectory: from the paper method's own run ({:.3} s) or its beginnings the optimisation did not reach its catch test with LQR settling",
            paper.duration()
        )
    );
    let nan = [f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0];
    let p = problem([None; 2], None);
    assert_eq!(
        first(&p, &nan).expect_err("not a state"),
        paper_run(&p, &nan).expect_err("no")
    );
}

/// From the top every compression is a catch again, a truncation of a
/// single knot never shorter: each cut of FIRST_CUT takes two solves, so
/// the first plan and nine cuts spend the budget and a last truncation
/// fails. Progress hears each solve's share, climbing to one, then one;
/// the plan is (1 − FIRST_CUT)⁹ of the first, ending in a catch.
#[test]
fn the_shortest_plan_from_the_top_spends_the_budget() {
    let p = problem([None; 2], None);
    let top = State::upright().to_array();
    let first = first_with(&p, &top, 2 * MAX_ITER).expect("a plan").0;
    let mut heard = Vec::new();
    let best = shortest(&p, &top, &mut |v| heard.push(v)).expect("a plan");
    let want: Vec<f64> = (1..=MAX_SOLVES)
        .map(|k| k as f64 / MAX_SOLVES as f64)
        .chain([1.0])
        .collect();
    assert_eq!(heard, want);
    let cuts = (MAX_SOLVES - 2) / 2;
    let ratio = best.duration() / first.duration();
    assert!(
        (ratio - (1.0 - FIRST_CUT).powi(cuts as i32)).abs() < 1e-12,
        "{ratio}"
    );
    assert!(p.catches(best.end()) && p.settles(best.end()));
    assert_eq!(best.xs[0], top);
}

/// A refused search hears no progress and says why the first plan failed.
#[test]
fn a_refused_search_says_why() {
    let p = problem([None; 2], None);
    let nan = [f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut heard = Vec::new();
    let e = shortest(&p, &nan, &mut |v| heard.push(v)).expect_err("not a state");
    assert_eq!((e, heard), (first(&p, &nan).expect_err("no"), vec![]));
}

/// Where the plans stop shortening: the search ends once its cut, halved
/// at each failure, is under LEAST_CUT, before the budget of solves is
/// spent; progress hears each solve's share in turn, then one. The plan
/// is shorter than the first, a rollout of its inputs, ending in the catch
/// test with LQR settling.
#[test]
fn the_shortest_plan_of_a_short_swing_up_stops_at_the_least_cut() {
    let p = problem([None; 2], None);
    let x0 = rising(&p);
    let first = first_with(&p, &x0, 2 * MAX_ITER).expect("a plan").0;
    assert!(first.us.len() > 3, "a few knots: {}", first.us.len());
    let mut heard = Vec::new();
    let best = shortest(&p, &x0, &mut |v| heard.push(v)).expect("a plan");
    let (last, each) = heard.split_last().expect("heard");
    assert_eq!(*last, 1.0);
    assert!(each.len() < MAX_SOLVES, "stopped on the cut: {heard:?}");
    for (k, v) in each.iter().enumerate() {
        assert_eq!(*v, (k + 1) as f64 / MAX_SOLVES as f64);
    }
    assert!(best.duration() < first.duration());
    assert_eq!(best.xs[0], x0, "the plan starts where the pendulum is");
    let mut us = best.us.clone();
    assert_eq!(ilqr::rollout(&p, &best.xs[0], &mut us, best.h), best.xs);
    assert!(p.catches(best.end()) && p.settles(best.end()));
}

/// The search's first plan is optimised, not the paper's run alone: from
/// link 2 0.8 rad off the top, the paper's run tracked on the knots'
/// model (no iteration) ends in no catch that settles, and the search
/// still finds a plan, a rollout ending in one.
#[test]
fn the_search_optimises_a_first_plan_the_tracked_paper_run_misses() {
    let p = problem([None; 2], None);
    let x0 = rising_from(&p, -0.8);
    assert!(first_with(&p, &x0, 0).is_err(), "the tracked run catches");
    let best = shortest(&p, &x0, &mut |_| {}).expect("a plan");
    assert_eq!(best.xs[0], x0);
    let mut us = best.us.clone();
    assert_eq!(ilqr::rollout(&p, &x0, &mut us, best.h), best.xs);
    assert!(p.catches(best.end()) && p.settles(best.end()));
}
