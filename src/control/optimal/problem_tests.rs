//! The planning problem's parts, each against its definition worked out
//! here: the limits' shares, a knot's step against a converged
//! integration, the Jacobians against central differences, the goal's
//! turns, the costs against their sums and their derivatives against
//! differences, the catch and settle tests at each of their edges.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use super::super::fixtures::problem;
use super::*;

/// `x` one knot of `h` on, `u` held: RK4 on a thousand sub-steps (a
/// converged reference, whatever [`SUB_STEP`] is).
fn converged(p: &Problem, x: &X, u: &U, h: f64) -> X {
    let f = |s: &X| state_derivative(&p.params, &State::from_array(*s), *u);
    let n = 1000;
    let dt = h / f64::from(n);
    let at = |s: &X, k: &X, w: f64| -> X { std::array::from_fn(|i| s[i] + w * k[i]) };
    let mut s = *x;
    for _ in 0..n {
        let k1 = f(&s);
        let k2 = f(&at(&s, &k1, dt / 2.0));
        let k3 = f(&at(&s, &k2, dt / 2.0));
        let k4 = f(&at(&s, &k3, dt));
        s = std::array::from_fn(|i| s[i] + dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));
    }
    s
}

/// The paper's model without weight or friction: every state at rest is an
/// equilibrium and the cart coasts; with no authority left to LQR.
fn weightless() -> Problem {
    let mut p = problem([Some(0.0), Some(0.0)], None);
    (
        p.params.g,
        p.params.b0,
        p.params.c0,
        p.params.b1,
        p.params.b2,
    ) = (0.0, 0.0, 0.0, 0.0, 0.0);
    p
}

/// The plan gets [`PLAN_SHARE`] of each limit the scenario states and of
/// the paper's peaks where it states none, and keeps [`RAIL_SHARE`] of the
/// rail ([`DEFAULT_RAIL`] without one); E2T is link 2's energy at rest
/// upright; no bound on the catch's cost to go yet.
#[test]
fn the_plan_gets_a_share_of_each_limit_and_of_the_rail() {
    let p = problem([Some(100.0), None], Some(0.4));
    assert_eq!(p.u_max, [100.0 * PLAN_SHARE, PAPER_PEAKS[1] * PLAN_SHARE]);
    assert_eq!((p.rail, p.x_max), (0.4, 0.4 * RAIL_SHARE));
    let p = problem([None, Some(20.0)], None);
    assert_eq!(p.u_max, [PAPER_PEAKS[0] * PLAN_SHARE, 20.0 * PLAN_SHARE]);
    assert_eq!((p.rail, p.x_max), (DEFAULT_RAIL, DEFAULT_RAIL * RAIL_SHARE));
    let top = energy::e2(&p.params, &State::upright());
    assert!((p.e2t - top).abs() < 1e-12 * top, "{} {top}", p.e2t);
    assert_eq!(p.catch_cost, f64::INFINITY);
}

/// A knot's step is the model's motion within the 1e-6 [`SUB_STEP`]
/// promises at the paper run's speeds (its fastest knot: link 2 near
/// 10 rad/s), on the sub-step grid and off it.
#[test]
fn a_step_is_the_models_motion_within_a_micrometre() {
    let p = problem([None; 2], None);
    let (x, u) = ([-0.1, 0.3, 1.39, -2.6, -3.49, 9.7], [-18.0, 6.7]);
    for h in [0.01, 0.0123] {
        let (s, r) = (p.step(&x, &u, h), converged(&p, &x, &u, h));
        for i in 0..6 {
            assert!(
                (s[i] - r[i]).abs() < 1e-6,
                "h {h}, [{i}]: {} {}",
                s[i],
                r[i]
            );
        }
    }
}

/// A and B are the step's derivatives: against central differences, at a
/// state with components of every size (the cart at 0 too).
#[test]
fn the_jacobians_are_the_steps_derivatives() {
    let p = problem([Some(100.0), Some(20.0)], None);
    let (x, u, h) = ([0.0, 0.4, 1.2, -2.0, 0.3, 5.0], [30.0, -5.0], 0.01);
    let (a, b) = p.jacobians(&x, &u, h);
    let column = |dx: &X, du: &U, e: f64| -> X {
        let plus = p.step(
            &std::array::from_fn(|i| x[i] + dx[i]),
            &[u[0] + du[0], u[1] + du[1]],
            h,
        );
        let minus = p.step(
            &std::array::from_fn(|i| x[i] - dx[i]),
            &[u[0] - du[0], u[1] - du[1]],
            h,
        );
        std::array::from_fn(|i| (plus[i] - minus[i]) / (2.0 * e))
    };
    for j in 0..6 {
        let e = 1e-5;
        let mut dx = [0.0; 6];
        dx[j] = e;
        let c = column(&dx, &[0.0; 2], e);
        for i in 0..6 {
            let tol = 1e-5 * (1.0 + c[i].abs());
            assert!(
                (a[(i, j)] - c[i]).abs() < tol,
                "A[{i},{j}] {} {}",
                a[(i, j)],
                c[i]
            );
        }
    }
    for j in 0..2 {
        let e = 1e-3;
        let mut du = [0.0; 2];
        du[j] = e;
        let c = column(&[0.0; 6], &du, e);
        for i in 0..6 {
            let tol = 1e-6 * (1.0 + c[i].abs());
            assert!(
                (b[(i, j)] - c[i]).abs() < tol,
                "B[{i},{j}] {} {}",
                b[(i, j)],
                c[i]
            );
        }
    }
}

/// The goal is the upright whole turns of each link away, the nearest:
/// within half a turn of both angles (past half a turn, the next turn's),
/// at rest with the cart home.
#[test]
fn the_goal_is_the_upright_nearest_each_links_turns() {
    for k in [-2.0, 0.0, 3.0] {
        for (d, next) in [
            (0.0, 0.0),
            (3.0, 0.0),
            (-3.0, 0.0),
            (PI + 1e-6, 1.0),
            (-PI - 1e-6, -1.0),
        ] {
            let x = [0.3, -0.2, FRAC_PI_2 + TAU * k + d, 1.0, -TAU * k - d, -2.0];
            let g = Problem::goal_near(&x);
            let want1 = FRAC_PI_2 + TAU * (k + next);
            let want2 = -TAU * (k + next);
            assert!(
                (g[2] - want1).abs() < 1e-12 && (g[4] - want2).abs() < 1e-12,
                "{k} {d}: {g:?}"
            );
            assert!((x[2] - g[2]).abs() <= PI && (x[4] - g[4]).abs() <= PI);
            assert_eq!([g[0], g[1], g[3], g[5]], [0.0; 4]);
        }
    }
}

/// The running cost is EFFORT·Σ(u/u_max)², plus RAIL_WEIGHT·(overrun/rail)²
/// past x_max on either side; its gradient and diagonal Hessian are its
/// differences. At x_max the penalty has neither value, slope nor
/// curvature yet.
#[test]
fn the_running_cost_is_effort_and_the_overrun_with_their_derivatives() {
    let p = problem([Some(100.0), Some(20.0)], Some(0.4));
    let u = [0.5 * p.u_max[0], -0.25 * p.u_max[1]];
    let effort = EFFORT * (0.5f64.powi(2) + 0.25f64.powi(2));
    let l = |x: &X, u: &U| p.running(x, u).0;
    for (cart, overrun) in [(0.1, 0.0), (p.x_max + 0.05, 0.05), (-p.x_max - 0.02, 0.02)] {
        let x = [cart, 0.7, 1.0, -2.0, 0.5, 3.0];
        let (value, lx, lxx, lu, luu) = p.running(&x, &u);
        let want = effort + RAIL_WEIGHT * (overrun / p.rail).powi(2);
        assert!(
            (value - want).abs() <= 1e-12 * want,
            "{cart}: {value} {want}"
        );
        let close = |a: f64, b: f64, what: &str| {
            assert!(
                (a - b).abs() <= 1e-6 * (a.abs() + b.abs()) + 1e-9,
                "{cart} {what}: {a} {b}"
            );
        };
        for i in 0..6 {
            let e = 1e-4;
            let (mut xp, mut xm) = (x, x);
            xp[i] += e;
            xm[i] -= e;
            close(lx[i], (l(&xp, &u) - l(&xm, &u)) / (2.0 * e), "lx");
            close(
                lxx[i],
                (l(&xp, &u) - 2.0 * value + l(&xm, &u)) / (e * e),
                "lxx",
            );
        }
        for i in 0..2 {
            let e = 0.01 * p.u_max[i];
            let (mut up, mut um) = (u, u);
            up[i] += e;
            um[i] -= e;
            close(lu[i], (l(&x, &up) - l(&x, &um)) / (2.0 * e), "lu");
            close(
                luu[i],
                (l(&x, &up) - 2.0 * value + l(&x, &um)) / (e * e),
                "luu",
            );
        }
    }
    for cart in [p.x_max, -p.x_max] {
        let (value, lx, lxx, _, _) = p.running(&[cart, 0.0, 0.0, 0.0, 0.0, 0.0], &u);
        assert!((value - effort).abs() < 1e-15 && lx == [0.0; 6] && lxx == [0.0; 6]);
    }
}

/// The terminal weight is LQR's P scaled to a trace of 6·TERMINAL_WEIGHT
/// (TERMINAL_WEIGHT per state on average), entry by entry.
#[test]
fn the_terminal_weight_is_lqrs_cost_to_go_at_its_scale() {
    let p = problem([None; 2], None);
    let (pf, lqr) = (p.terminal_matrix(), p.lqr.p);
    assert!((pf.trace() - 6.0 * TERMINAL_WEIGHT).abs() < 1e-9 * TERMINAL_WEIGHT);
    let scale = pf.trace() / lqr.trace();
    for (a, b) in pf.iter().zip(lqr.iter()) {
        assert!((a - scale * b).abs() <= 1e-12 * scale * lqr.abs().max());
    }
}

/// LQR's cost to go is Σ e_i P_ij e_j of the upright error, whole turns of
/// either link not counted.
#[test]
fn the_cost_to_go_is_lqrs_quadratic_form_of_the_wrapped_error() {
    let p = problem([None; 2], None);
    let x = [
        0.05,
        -0.1,
        FRAC_PI_2 + 0.1 + TAU,
        0.3,
        0.05 - 2.0 * TAU,
        -0.4,
    ];
    let e = [0.05, -0.1, 0.1, 0.3, 0.05, -0.4];
    let mut want = 0.0;
    for i in 0..6 {
        for j in 0..6 {
            want += e[i] * p.lqr.p[(i, j)] * e[j];
        }
    }
    assert!(
        (p.cost_to_go(&x) - want).abs() < 1e-9 * want,
        "{} {want}",
        p.cost_to_go(&x)
    );
}

/// The catch test holds at each of its edges and fails just past it, each
/// edge set in turn about one state a turn of link 1 on: link 1 within α,
/// link 2 (its absolute angle) within the handover angle, E2 within
/// ENERGY_BAND of E2T either way, LQR's predicted travel within RAIL_USE
/// of catch_rail, the cost to go within the bound.
#[test]
fn the_catch_test_holds_to_each_edge_and_fails_past_it() {
    let base = problem([None; 2], None);
    // Link 1 0.05 rad past the top, link 2 0.02 rad past it.
    let x = [0.02, 0.0, FRAC_PI_2 + 0.05 + TAU, 0.0, -0.03, 0.0];
    assert!(base.catches(&x), "inside every edge");
    let with = |set: &dyn Fn(&mut Problem)| {
        let mut p = base.clone();
        set(&mut p);
        p.catches(&x)
    };
    let (on, past) = (1.0 + 1e-9, 1.0 - 1e-9);
    assert!(with(&|p| p.gains.alpha = 0.05 * on) && !with(&|p| p.gains.alpha = 0.05 * past));
    assert!(with(&|p| p.gains.handover_angle = 0.02 * on));
    assert!(!with(&|p| p.gains.handover_angle = 0.02 * past));
    let s = State::from_array(x);
    let e2 = energy::e2(&base.params, &s);
    // E2 at the band's top, then at its bottom.
    let top = e2 / (1.0 + ENERGY_BAND);
    assert!(with(&|p| p.e2t = top * on) && !with(&|p| p.e2t = top * past));
    let bottom = e2 / (1.0 - ENERGY_BAND);
    assert!(with(&|p| p.e2t = bottom / on) && !with(&|p| p.e2t = bottom / past));
    let rail = base.lqr.predicted_travel(&s) / RAIL_USE;
    assert!(with(&|p| p.gains.catch_rail = rail * on));
    assert!(!with(&|p| p.gains.catch_rail = rail * past));
    let cost = base.cost_to_go(&x);
    assert!(with(&|p| p.catch_cost = cost * on) && !with(&|p| p.catch_cost = cost * past));
}

/// Settled is every error under SETTLED: on a weightless pendulum LQR,
/// with no authority, cannot bring a state nearer, so one inside settles at
/// once and one with the cart just past it, at rest, never does.
#[test]
fn settled_is_every_error_under_its_bound() {
    let p = weightless();
    let d = 0.99 * SETTLED;
    assert!(p.settles(&[d, -d, FRAC_PI_2 + d, -d, d, -d]));
    let mut past = State::upright().to_array();
    past[0] = 1.01 * SETTLED;
    assert!(!p.settles(&past));
}

/// LQR gets SETTLE: a weightless cart coasting home under SETTLED reaches
/// the settled box in a tenth less than SETTLE and settles; from a
/// fifth further it does not.
#[test]
fn the_cart_has_settle_seconds_to_come_home() {
    let p = weightless();
    let v = 0.8 * SETTLED;
    for (time, settles) in [(0.9 * SETTLE, true), (1.1 * SETTLE, false)] {
        let mut x = State::upright().to_array();
        (x[0], x[1]) = (SETTLED + v * time, -v);
        assert_eq!(p.settles(&x), settles, "{time} s away");
    }
}

/// A state outside [`RAIL_SHARE`] of the rail does not settle, though the
/// same weightless cart coasting home from it would.
#[test]
fn the_cart_must_stay_inside_its_share_of_the_rail() {
    let v = 0.8 * SETTLED;
    let mut x = State::upright().to_array();
    (x[0], x[1]) = (SETTLED + v * 0.5 * SETTLE, -v);
    for (rail, settles) in [
        (x[0] / RAIL_SHARE * 1.001, true),
        (x[0] / RAIL_SHARE * 0.999, false),
    ] {
        let mut p = weightless();
        p.rail = rail;
        assert_eq!(p.settles(&x), settles, "rail {rail}");
    }
}

/// Link 2 just inside the catch region settles with the paper's peaks on a
/// long rail; just outside it does not, though LQR would bring it back.
#[test]
fn a_hand_over_starts_inside_the_catch_region() {
    let p = problem([None; 2], Some(100.0));
    for (err, settles) in [(CATCH * (1.0 - 1e-6), true), (CATCH * (1.0 + 1e-6), false)] {
        let mut x = State::upright().to_array();
        x[4] = err;
        assert_eq!(p.settles(&x), settles, "link 2 {err} rad off");
    }
}

/// The hand-over has the scenario's limits, not the plan's share: link 1
/// tilted 0.2 rad with link 2 upright needs about 94 % of 0.95 N and
/// 0.19 N·m to settle (found by bisection), so it settles under them and
/// not under PLAN_SHARE of them.
#[test]
fn the_hand_over_has_the_scenarios_limits() {
    let mut x = State::upright().to_array();
    (x[2], x[4]) = (FRAC_PI_2 + 0.2, -0.2);
    let under = |share: f64| {
        let p = problem([Some(0.95 * share), Some(0.19 * share)], None);
        p.settles(&x)
    };
    assert!(under(1.0));
    assert!(!under(PLAN_SHARE));
}
