//! A plan's tracking against its formulas worked out here: the knot and
//! the straight line between knots on a binary-exact grid, the law at a
//! state off the plan (whole turns not counted), the next knot at and
//! just before one, the gains' weights, the plan as numbers and back.

use std::f64::consts::{FRAC_PI_2, TAU};

use super::super::fixtures::problem;
use super::*;

/// Knots of 1/8 s from 1/2 s (exact in binary).
const H: f64 = 0.125;
const T0: f64 = 0.5;

/// Three knots from near the top under 100 N and 20 N·m, rolled out.
fn plan(p: &Problem) -> Trajectory {
    let x0 = [0.01, 0.0, FRAC_PI_2 + 0.03, 0.0, -0.04, 0.0];
    let mut us = vec![[1.0, -0.2], [-2.0, 0.1], [0.5, 0.3]];
    let xs = ilqr::rollout(p, &x0, &mut us, H);
    Trajectory { h: H, xs, us }
}

/// The time-varying LQR of `t` with the balancing LQR's weights and its
/// cost to go at the end.
fn lqr_gains(p: &Problem, t: &Trajectory) -> Vec<SMatrix<f64, 2, 6>> {
    let q = SMatrix::<f64, 6, 6>::from_diagonal(&SVector::from(p.gains.lqr.q));
    let r = SMatrix::<f64, 2, 2>::from_diagonal(&SVector::from(p.gains.lqr.r));
    ilqr::tvlqr(p, t, &q, &r, &p.lqr.p)
}

/// The feedback is time-varying LQR with the balancing LQR's weights,
/// ending in its cost to go; new weights, new gains along the same plan.
#[test]
fn the_feedback_is_time_varying_lqr_with_the_balancing_weights() {
    let mut p = problem([Some(100.0), Some(20.0)], None);
    let tr = Tracked::new(&p, T0, plan(&p));
    assert_eq!(tr.gains, lqr_gains(&p, &tr.traj));
    assert_eq!((tr.t0, tr.t_end()), (T0, T0 + 3.0 * H));
    p.gains.lqr.q[0] *= 10.0;
    p.lqr = crate::control::Lqr::design(&p.params, &p.gains.lqr).expect("designed");
    let mut again = tr.clone();
    again.redesign(&p);
    assert_eq!(again.gains, lqr_gains(&p, &tr.traj));
    assert_ne!(again.gains, tr.gains);
    assert_eq!(
        (again.t0, &again.traj.xs, &again.traj.us),
        (T0, &tr.traj.xs, &tr.traj.us)
    );
}

/// The knot holding t and how far into it: the first before the plan
/// starts, the last (at its end) once it has ended.
#[test]
fn the_knot_holding_an_instant() {
    let p = problem([Some(100.0), Some(20.0)], None);
    let tr = Tracked::new(&p, T0, plan(&p));
    for (t, want) in [
        (T0 - H, (0, 0.0)),
        (T0, (0, 0.0)),
        (T0 + 1.25 * H, (1, 0.25)),
        (T0 + 2.0 * H, (2, 0.0)),
        (T0 + 3.0 * H, (2, 1.0)),
        (T0 + 5.0 * H, (2, 1.0)),
    ] {
        assert_eq!(tr.knot(t), want, "{t}");
    }
}

/// The reference runs on a straight line between the knots' states: the
/// first state before the plan, the last after it.
#[test]
fn the_reference_is_the_straight_line_between_knots() {
    let p = problem([Some(100.0), Some(20.0)], None);
    let tr = Tracked::new(&p, T0, plan(&p));
    let xs = &tr.traj.xs;
    let between: X = std::array::from_fn(|i| 0.75 * xs[1][i] + 0.25 * xs[2][i]);
    let r = tr.reference(T0 + 1.25 * H);
    for i in 0..6 {
        assert!(
            (r[i] - between[i]).abs() < 1e-15,
            "[{i}] {} {}",
            r[i],
            between[i]
        );
    }
    assert_eq!(tr.reference(T0 + 2.0 * H), xs[2]);
    assert_eq!(tr.reference(T0 - H), xs[0]);
    assert_eq!(tr.reference(T0 + 7.0 * H), xs[3]);
}

/// The law at a state off the plan: the knot's input less its gain times
/// the error from the reference, each link's whole turns not counted; on
/// the plan, the knot's input.
#[test]
fn the_law_feeds_back_the_error_from_the_reference() {
    let p = problem([Some(100.0), Some(20.0)], None);
    let tr = Tracked::new(&p, T0, plan(&p));
    let t = T0 + 1.25 * H;
    let r = tr.reference(t);
    let e = [0.01, -0.02, 0.03, 0.1, -0.05, 0.2];
    let mut x: X = std::array::from_fn(|i| r[i] + e[i]);
    (x[2], x[4]) = (x[2] + TAU, x[4] - 2.0 * TAU);
    let u = tr.input(t, &State::from_array(x));
    let k = &tr.gains[1];
    for i in 0..2 {
        let fb: f64 = (0..6).map(|j| k[(i, j)] * e[j]).sum();
        let want = tr.traj.us[1][i] - fb;
        assert!(
            (u[i] - want).abs() < 1e-9 * (1.0 + want.abs()),
            "[{i}] {} {want}",
            u[i]
        );
    }
    assert!(k[(0, 2)] != 0.0 && k[(1, 4)] != 0.0);
    let on = tr.input(T0 + 2.5 * H, &State::from_array(tr.reference(T0 + 2.5 * H)));
    assert_eq!(on, tr.traj.us[2]);
}

/// The next knot is the first strictly after t: from inside a knot, its
/// end; at a knot, the one after; within 1e-12 s before one, the one after
/// that (the step lands on it).
#[test]
fn the_next_knot_is_the_first_after_now() {
    let p = problem([Some(100.0), Some(20.0)], None);
    let tr = Tracked::new(&p, T0, plan(&p));
    assert_eq!(tr.next_knot(T0), T0 + H);
    assert_eq!(tr.next_knot(T0 + 0.5 * H), T0 + H);
    assert_eq!(tr.next_knot(T0 + H), T0 + 2.0 * H);
    assert_eq!(tr.next_knot(T0 + 2.0 * H - 5e-13), T0 + 3.0 * H);
    assert_eq!(tr.next_knot(T0 + 2.0 * H - 1e-9), T0 + 2.0 * H);
}

/// A plan as numbers is its knot width, then each knot's two inputs; read
/// back from the same start on the same model it is the same trajectory,
/// inputs past the limits clamped.
#[test]
fn a_plan_is_its_knot_width_and_inputs() {
    let p = problem([Some(100.0), Some(20.0)], None);
    let t = plan(&p);
    assert_eq!(encode(&t), [H, 1.0, -0.2, -2.0, 0.1, 0.5, 0.3]);
    let back = decode(&p, &t.xs[0], &encode(&t)).expect("a plan");
    assert_eq!((back.h, &back.xs, &back.us), (H, &t.xs, &t.us));
    let wild = decode(&p, &t.xs[0], &[H, 500.0, 0.0, 0.0, -50.0]).expect("a plan");
    assert_eq!(wild.us, [[p.u_max[0], 0.0], [0.0, -p.u_max[1]]]);
    let mut us = wild.us.clone();
    assert_eq!(wild.xs, ilqr::rollout(&p, &t.xs[0], &mut us, H));
}

/// Numbers that are not a plan: none, no inputs, an odd count, a knot
/// width not positive or not finite, an input not finite.
#[test]
fn numbers_that_are_not_a_plan_are_refused() {
    let p = problem([None; 2], None);
    let x0 = State::upright().to_array();
    for v in [
        &[][..],
        &[H],
        &[H, 1.0],
        &[H, 1.0, 2.0, 3.0],
        &[0.0, 1.0, 2.0],
        &[-H, 1.0, 2.0],
        &[f64::NAN, 1.0, 2.0],
        &[f64::INFINITY, 1.0, 2.0],
        &[H, f64::NAN, 2.0],
        &[H, 1.0, f64::NEG_INFINITY],
    ] {
        assert!(decode(&p, &x0, v).is_none(), "{v:?}");
    }
    assert!(decode(&p, &x0, &[1e-300, 1.0, 2.0]).is_some());
}
