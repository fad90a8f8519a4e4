//! The optimiser's parts against what they must compute, worked out here:
//! the box QP's optimum and its free inputs, the backward pass against
//! the batch optimum of a small linear-quadratic problem (one Newton step
//! on its true cost, exact for a quadratic), the forward pass's law, the
//! solver's stationary point and its stopping rules, time-varying LQR
//! against the discrete Riccati equation's fixed point.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{DMatrix, DVector};

use super::super::fixtures::problem;
use super::*;
use crate::control::lqr::dare;
use crate::model::{linear, State};

type M2 = SMatrix<f64, 2, 2>;

/// The gradient and Hessian of `f` at 0 in `n` variables by central
/// differences of `s`: exact for a quadratic, up to rounding.
fn derivatives(n: usize, f: &dyn Fn(&[f64]) -> f64, s: f64) -> (DVector<f64>, DMatrix<f64>) {
    let at = |d: &[(usize, f64)]| {
        let mut z = vec![0.0; n];
        for &(i, v) in d {
            z[i] += v;
        }
        f(&z)
    };
    let g = DVector::from_fn(n, |i, _| (at(&[(i, s)]) - at(&[(i, -s)])) / (2.0 * s));
    let h = DMatrix::from_fn(n, n, |i, j| {
        let (pp, pm) = (at(&[(i, s), (j, s)]), at(&[(i, s), (j, -s)]));
        let (mp, mm) = (at(&[(i, -s), (j, s)]), at(&[(i, -s), (j, -s)]));
        (pp - pm - mp + mm) / (4.0 * s * s)
    });
    (g, h)
}

/// The minimiser of the quadratic `f` in `n` variables: one Newton step
/// from 0.
fn newton(n: usize, f: &dyn Fn(&[f64]) -> f64) -> Vec<f64> {
    let (g, h) = derivatives(n, f, 1.0);
    let z = h.lu().solve(&g).expect("a minimum");
    z.iter().map(|v| -v).collect()
}

/// A linear-quadratic problem: the upright's linearisation Euler-stepped
/// at 10 ms as every knot's (A, B); a rail 50 m long, the cart 0.5 m past
/// its 40 m on `side` (the rail's penalty one quadratic there); LQR's P
/// on the error from the upright above the cart. The model is odd about
/// the upright: the other side's optimum is the mirror image.
struct Lq {
    p: Problem,
    lin: Lin,
    t: Trajectory,
    goal: X,
    pf: M6,
}

impl Lq {
    fn new(us: &[U], limits: [Option<f64>; 2], side: f64) -> Self {
        let p = problem(limits, Some(50.0));
        let h = 0.01;
        let up = linear::upright(&p.params).expect("the upright's linearisation");
        let (a, b) = (M6::identity() + up.a * h, up.b * h);
        let lin = Lin {
            a: vec![a; us.len()],
            b: vec![b; us.len()],
        };
        let dev = [40.5, 0.02, 0.02, -0.04, -0.04, 0.06];
        let x0 = std::array::from_fn(|i| side * dev[i] + if i == 2 { FRAC_PI_2 } else { 0.0 });
        let mut goal = State::upright().to_array();
        goal[0] = x0[0];
        let xs = roll(&lin, &x0, us);
        Self {
            pf: p.lqr.p,
            t: Trajectory {
                h,
                xs,
                us: us.to_vec(),
            },
            p,
            lin,
            goal,
        }
    }

    /// The true cost of the inputs moved by `du` (two a knot) from the start
    /// moved by `dx0`.
    fn cost(&self, dx0: &X, du: &[f64]) -> f64 {
        let us: Vec<U> = (self.t.us.iter().enumerate())
            .map(|(k, u)| [u[0] + du[2 * k], u[1] + du[2 * k + 1]])
            .collect();
        let x0 = std::array::from_fn(|i| self.t.xs[0][i] + dx0[i]);
        let t = Trajectory {
            h: self.t.h,
            xs: roll(&self.lin, &x0, &us),
            us,
        };
        cost(&self.p, &t, &self.goal, &self.pf)
    }
}

/// `us` from `x0` on the linear model of `lin` about the upright.
fn roll(lin: &Lin, x0: &X, us: &[U]) -> Vec<X> {
    let top = col(&State::upright().to_array());
    let mut xs = vec![*x0];
    for (k, u) in us.iter().enumerate() {
        let e = col(&xs[k]) - top;
        let next = top + lin.a[k] * e + lin.b[k] * SVector::<f64, 2>::from(*u);
        xs.push(std::array::from_fn(|i| next[i]));
    }
    xs
}

/// A few knots from near the top, at rest, inputs zero: a rollout.
fn near_top(p: &Problem, n: usize) -> Trajectory {
    let h = 0.01;
    let x0 = [0.02, 0.0, FRAC_PI_2 + 0.05, 0.0, -0.08, 0.1];
    let mut us = vec![[0.0; 2]; n];
    let xs = rollout(p, &x0, &mut us, h);
    Trajectory { h, xs, us }
}

/// A trajectory lasts its knots' widths and ends at its last state.
#[test]
fn a_trajectory_lasts_its_knots_and_ends_at_its_last_state() {
    let t = Trajectory {
        h: 0.02,
        xs: vec![[0.0; 6], [1.0; 6], [2.0; 6], [3.0; 6]],
        us: vec![[0.0; 2]; 3],
    };
    assert!((t.duration() - 0.06).abs() < 1e-15);
    assert_eq!(t.end(), &[3.0; 6]);
}

/// Each input is clamped to its own limit: kept up to it, cut just past it.
#[test]
fn clamping_keeps_each_input_inside_its_own_limit() {
    let p = problem([Some(100.0), Some(20.0)], None);
    let m = p.u_max;
    assert_eq!(clamp(&p, &m), m);
    assert_eq!(clamp(&p, &[-m[0], -m[1]]), [-m[0], -m[1]]);
    assert_eq!(clamp(&p, &[m[0] * 1.001, -m[1] * 1.001]), [m[0], -m[1]]);
    assert_eq!(clamp(&p, &[50.0, 50.0]), [50.0, m[1]]);
    assert_eq!(clamp(&p, &[-50.0, -50.0]), [-50.0, -m[1]]);
}

/// A rollout keeps its inputs clamped and steps the model with them.
#[test]
fn a_rollout_steps_the_model_with_its_inputs_clamped() {
    let p = problem([Some(100.0), Some(20.0)], None);
    let (h, x0) = (0.01, [0.0, 0.0, FRAC_PI_2 + 0.1, 0.0, 0.0, 0.0]);
    let mut us = vec![[500.0, 1.0], [-10.0, -30.0]];
    let xs = rollout(&p, &x0, &mut us, h);
    assert_eq!(us, vec![[p.u_max[0], 1.0], [-10.0, -p.u_max[1]]]);
    let x1 = p.step(&x0, &[p.u_max[0], 1.0], h);
    assert_eq!(xs, vec![x0, x1, p.step(&x1, &[-10.0, -p.u_max[1]], h)]);
}

/// A trajectory's cost is its running cost times the knot width at each
/// knot's start and input, plus the terminal error's quadratic form.
#[test]
fn the_cost_is_the_running_cost_over_the_knots_and_the_terminal_form() {
    let p = problem([Some(100.0), Some(20.0)], None);
    let t = Trajectory {
        h: 0.02,
        xs: vec![[0.1; 6], [p.x_max + 0.1, 0.0, 1.0, 0.0, 0.0, 0.0], [0.3; 6]],
        us: vec![[10.0, -2.0], [-40.0, 5.0]],
    };
    let goal = [0.0, 0.0, FRAC_PI_2, 0.0, 0.0, 0.0];
    let pf = M6::from_fn(|i, j| if i == j { 2.0 + i as f64 } else { 0.1 });
    let mut want = 0.0;
    for k in 0..2 {
        want += p.running(&t.xs[k], &t.us[k]).0 * t.h;
    }
    let e: X = std::array::from_fn(|i| t.xs[2][i] - goal[i]);
    for i in 0..6 {
        for j in 0..6 {
            want += e[i] * pf[(i, j)] * e[j];
        }
    }
    assert!((cost(&p, &t, &goal, &pf) - want).abs() < 1e-12 * want);
}

#[test]
fn box_qp_is_the_optimum_of_a_grid() {
    let h = SMatrix::<f64, 2, 2>::new(2.0, 0.9, 0.9, 1.0);
    for (g, lo, hi) in [
        ([1.0, -3.0], [-1.0, -1.0], [1.0, 1.0]),
        ([-5.0, 5.0], [-1.0, -0.5], [2.0, 0.5]),
        ([0.1, 0.1], [-1.0, -1.0], [1.0, 1.0]),
    ] {
        let gv = SVector::<f64, 2>::from(g);
        let (d, _) = box_qp(&h, &gv, &lo, &hi);
        let f = |a: f64, b: f64| {
            let v = SVector::<f64, 2>::new(a, b);
            0.5 * (v.transpose() * h * v)[0] + (gv.transpose() * v)[0]
        };
        let best = f(d[0], d[1]);
        for i in 0..=100 {
            for j in 0..=100 {
                let a = lo[0] + (hi[0] - lo[0]) * i as f64 / 100.0;
                let b = lo[1] + (hi[1] - lo[1]) * j as f64 / 100.0;
                assert!(f(a, b) >= best - 1e-9, "{g:?}: {a},{b} beats {d:?}");
            }
        }
    }
}

/// Over random convex problems and boxes, the box QP's answer meets the
/// KKT conditions (necessary and sufficient for a convex QP): the
/// gradient is 0 on a free input and points out of the box on a bound.
#[test]
fn box_qp_meets_kkt_on_random_problems() {
    let mut r = crate::study::rng::Uniform::new(41);
    let mut u = |a: f64, b: f64| a + (b - a) * r.draw();
    for case in 0..500 {
        let a = M2::new(u(-2.0, 2.0), u(-2.0, 2.0), u(-2.0, 2.0), u(-2.0, 2.0));
        let h = a * a.transpose() + M2::identity() * u(0.01, 1.0);
        let g = SVector::<f64, 2>::new(u(-5.0, 5.0), u(-5.0, 5.0));
        let (lo, hi) = (
            [u(-2.0, -0.01), u(-2.0, -0.01)],
            [u(0.01, 2.0), u(0.01, 2.0)],
        );
        let (d, free) = box_qp(&h, &g, &lo, &hi);
        let grad = h * SVector::<f64, 2>::from(d) + g;
        let tol = 1e-9 * (1.0 + grad.amax());
        for i in 0..2 {
            assert!(
                d[i] >= lo[i] - 1e-12 && d[i] <= hi[i] + 1e-12,
                "{case}: {d:?}"
            );
            let at_lo = (d[i] - lo[i]).abs() < 1e-12;
            let at_hi = (d[i] - hi[i]).abs() < 1e-12;
            let ok = if at_lo {
                grad[i] >= -tol
            } else if at_hi {
                grad[i] <= tol
            } else {
                grad[i].abs() <= tol
            };
            assert!(
                ok,
                "case {case}, input {i}: d {d:?}, gradient {grad:?}, box {lo:?} {hi:?}"
            );
            assert_eq!(free[i], !(at_lo || at_hi), "case {case}, input {i}");
        }
    }
}

/// The box QP's optimum and which inputs it leaves free: −H⁻¹g inside the
/// box (by Cramer's rule), free both; one bound active, the other input
/// its 1-D optimum there; a corner, neither free. Each bound's multiplier
/// has the sign KKT asks (the gradient pushes out of the box).
#[test]
fn box_qp_frees_the_inputs_off_their_bounds() {
    let h = M2::new(2.0, 0.9, 0.9, 1.0);
    let det = 2.0 * 1.0 - 0.9 * 0.9;
    let (lo, hi) = ([-1.0, -1.0], [1.0, 1.0]);
    let g = SVector::<f64, 2>::new(0.1, 0.1);
    let (d, free) = box_qp(&h, &g, &lo, &hi);
    let inside = [
        -(1.0 * 0.1 - 0.9 * 0.1) / det,
        -(2.0 * 0.1 - 0.9 * 0.1) / det,
    ];
    assert!((d[0] - inside[0]).abs() < 1e-15 && (d[1] - inside[1]).abs() < 1e-15);
    assert_eq!(free, [true, true]);
    let grad = |g: &SVector<f64, 2>, d: &U| h * SVector::<f64, 2>::from(*d) + g;
    // Input 1 at its lower bound, input 0 its optimum given that.
    let g = SVector::<f64, 2>::new(2.5, 2.25);
    let (d, free) = box_qp(&h, &g, &lo, &hi);
    assert_eq!(d[1], -1.0);
    assert!((d[0] - (-(2.5 + 0.9 * d[1]) / 2.0)).abs() < 1e-15, "{d:?}");
    assert!(grad(&g, &d)[1] > 0.0);
    assert_eq!(free, [true, false]);
    // The same with the inputs' roles swapped.
    let hs = M2::new(1.0, 0.9, 0.9, 2.0);
    let g = SVector::<f64, 2>::new(2.25, 2.5);
    let (d, free) = box_qp(&hs, &g, &lo, &hi);
    assert_eq!((d[0], free), (-1.0, [false, true]));
    // A corner: input 0 at its upper bound, input 1 at its lower.
    let g = SVector::<f64, 2>::new(-5.0, 5.0);
    let (d, free) = box_qp(&h, &g, &[-1.0, -0.5], &[2.0, 0.5]);
    assert_eq!((d, free), ([2.0, -0.5], [false, false]));
    let gd = grad(&g, &d);
    assert!(gd[0] < 0.0 && gd[1] > 0.0);
}

/// The backward pass solves a linear-quadratic problem: its steps along
/// its own feedback are the batch optimum of the three knots' six inputs
/// (inside the box), and its expected change is the cost's change.
#[test]
fn a_backward_pass_is_the_optimum_of_a_linear_quadratic_problem() {
    let lq = Lq::new(&[[2.0, 0.2], [-1.0, 0.1], [0.5, -0.1]], [None; 2], 1.0);
    let step = backward(&lq.p, &lq.t, &lq.lin, &lq.goal, &lq.pf, 0.0).expect("positive definite");
    let (a, b) = (lq.lin.a[0], lq.lin.b[0]);
    let mut dx = SVector::<f64, 6>::zeros();
    let mut mine = Vec::new();
    for k in 0..3 {
        let du = SVector::<f64, 2>::from(step.k[k]) + step.gain[k] * dx;
        mine.extend([du[0], du[1]]);
        dx = a * dx + b * du;
    }
    let best = newton(6, &|du| lq.cost(&[0.0; 6], du));
    for k in 0..3 {
        for i in 0..2 {
            let u = lq.t.us[k][i] + best[2 * k + i];
            assert!(
                u.abs() < lq.p.u_max[i],
                "the optimum inside the box: {best:?}"
            );
        }
    }
    for (m, b) in mine.iter().zip(&best) {
        assert!((m - b).abs() < 1e-6 * (1.0 + b.abs()), "{mine:?}\n{best:?}");
    }
    let change = lq.cost(&[0.0; 6], &best) - lq.cost(&[0.0; 6], &[0.0; 6]);
    assert!(change < 0.0);
    let expected = step.dv[0] + step.dv[1];
    assert!(
        (expected - change).abs() < 1e-6 * change.abs(),
        "{expected} {change}"
    );
}

/// An input at its limit gets no feedback; the free one's feedback is how
/// its optimum (the other held at its bound) moves with the start: by
/// differences of that 1-D optimum. A terminal weight ten times LQR's asks
/// the cart force past its limit, on either side (the bound is the limit
/// less the input already there).
#[test]
fn a_saturated_input_gets_no_feedback() {
    for side in [1.0, -1.0] {
        let mut lq = Lq::new(&[[side, 0.0]], [Some(2.0), None], side);
        lq.pf *= 10.0;
        let step =
            backward(&lq.p, &lq.t, &lq.lin, &lq.goal, &lq.pf, 0.0).expect("positive definite");
        let free = newton(2, &|du| lq.cost(&[0.0; 6], du));
        let bound = side * (lq.p.u_max[0] - 1.0);
        assert!(
            free[0] * side > bound * side,
            "{side}: input 0 wants past its limit: {free:?}"
        );
        assert_eq!(step.k[0][0], bound, "{side}");
        let optimum = |dx0: &X| newton(1, &|d| lq.cost(dx0, &[bound, d[0]]))[0];
        let at = optimum(&[0.0; 6]);
        assert!(
            (step.k[0][1] - at).abs() < 1e-6 * at.abs(),
            "{side}: {:?} {at}",
            step.k[0]
        );
        assert!(step.k[0][1].abs() < lq.p.u_max[1]);
        // KKT: the cost falls past the bound.
        let (g, _) = derivatives(
            2,
            &|du| lq.cost(&[0.0; 6], &[bound + du[0], at + du[1]]),
            1e-3,
        );
        assert!(g[0] * side < 0.0, "{side}: {g}");
        assert_eq!(
            step.gain[0].row(0).iter().copied().collect::<Vec<_>>(),
            [0.0; 6]
        );
        for j in 0..6 {
            let mut dx0 = [0.0; 6];
            dx0[j] = 1e-3;
            let moved = (optimum(&dx0) - at) / 1e-3;
            let gain = step.gain[0][(1, j)];
            assert!(
                (gain - moved).abs() < 1e-6 * (1.0 + moved.abs()),
                "{side} [{j}]: {gain} {moved}"
            );
        }
    }
}

/// Regularisation: Q_uu + μI must be positive definite (the true cost's
/// Hessian in the inputs is Q_uu: refused just below −its least
/// eigenvalue, a step just above), and a large μ makes the step the
/// gradient's, −∇J/μ.
#[test]
fn regularisation_bounds_the_step() {
    let lq = Lq::new(&[[0.0, 0.0]], [None; 2], 1.0);
    let (g, h) = derivatives(2, &|du| lq.cost(&[0.0; 6], du), 1.0);
    let least = h.symmetric_eigenvalues().min();
    let pass = |mu: f64| backward(&lq.p, &lq.t, &lq.lin, &lq.goal, &lq.pf, mu);
    assert!(pass(-least * 1.001).is_none() && pass(-least * 0.999).is_some());
    let mu = 1e6 * h.norm();
    let k = pass(mu).expect("positive definite").k[0];
    for i in 0..2 {
        assert!((k[i] * mu + g[i]).abs() < 1e-5 * g[i].abs(), "{k:?} {g}");
    }
}

/// The damping's schedule at its edges: tenfold on a refusal, from 10⁻⁶
/// at least, going on at μ = 10¹⁰ exactly and giving up past it; a
/// quarter on a step taken, down to 10⁻⁹/u_max² of the wider limit (the
/// inputs' least weight) and no lower.
#[test]
fn the_damping_grows_on_refusals_and_shrinks_on_steps_to_its_floor() {
    let mut p = problem([None; 2], None);
    p.u_max = [40.0, 8.0];
    let mut d = Damping::new(&p);
    let floor = 1e-9 / (40.0 * 40.0);
    assert_eq!(d.mu, 1e-6);
    assert!((d.floor - floor).abs() < 1e-15 * floor, "{}", d.floor);
    let mut after = |mu: f64, refused: bool| {
        d.mu = mu;
        let going = if refused {
            d.refused()
        } else {
            d.accepted();
            true
        };
        (d.mu, going)
    };
    assert_eq!(after(1e-9, true), (1e-6, true));
    assert_eq!(after(0.5, true), (5.0, true));
    assert_eq!(after(1e9, true), (1e10, true));
    assert_eq!(after(1e10, true), (1e11, false));
    assert_eq!(after(10.0, false), (2.5, true));
    assert_eq!(after(8.0 * floor, false).0, 2.0 * floor);
    assert_eq!(after(2.0 * floor, false).0, floor);
    assert_eq!(after(floor, false).0, floor);
}

/// The forward pass steps the model from the start with the last inputs,
/// the feed-forward scaled by the line search's α, the feedback on the
/// distance from the last states, clamped.
#[test]
fn a_forward_pass_steps_the_model_with_its_law() {
    let p = problem([Some(100.0), Some(20.0)], None);
    let t = near_top(&p, 3);
    let gain = SMatrix::<f64, 2, 6>::from_fn(|i, j| (i + 1) as f64 * (j as f64 - 2.5));
    let step = Step {
        k: vec![[4.0, -2.0], [200.0, 1.0], [-3.0, 30.0]],
        gain: vec![gain; 3],
        dv: [0.0; 2],
    };
    let alpha = 0.5;
    let f = forward(&p, &t, &step, alpha);
    let mut x = t.xs[0];
    assert_eq!(f.xs[0], x);
    for i in 0..3 {
        let dx: X = std::array::from_fn(|j| x[j] - t.xs[i][j]);
        let fb = |r: usize| (0..6).map(|j| gain[(r, j)] * dx[j]).sum::<f64>();
        let u = [
            (t.us[i][0] + alpha * step.k[i][0] + fb(0)).clamp(-p.u_max[0], p.u_max[0]),
            (t.us[i][1] + alpha * step.k[i][1] + fb(1)).clamp(-p.u_max[1], p.u_max[1]),
        ];
        assert!((f.us[i][0] - u[0]).abs() < 1e-12 && (f.us[i][1] - u[1]).abs() < 1e-12);
        x = p.step(&x, &f.us[i], t.h);
        assert_eq!(f.xs[i + 1], x);
    }
    assert_eq!(f.us[1][0], p.u_max[0], "the feed-forward past the limit");
    assert!(f.us[2][1].abs() < p.u_max[1]);
    assert_eq!(f.h, t.h);
}

/// The solver's trajectory is a rollout of its inputs, cheaper than the
/// first guess, and stationary: the cost's gradient in the inputs, by
/// differences through the model, is a millionth of the first guess's
/// (LQR's P as the terminal weight: the optimum inside the limits).
#[test]
fn the_solver_reaches_a_stationary_point_of_the_cost() {
    let p = problem([None; 2], None);
    let init = near_top(&p, 4);
    let goal = Problem::goal_near(init.end());
    let pf = p.lqr.p;
    let total = |t: &Trajectory, du: &[f64]| {
        let mut us: Vec<U> = t.us.clone();
        for (k, u) in us.iter_mut().enumerate() {
            (u[0], u[1]) = (u[0] + du[2 * k], u[1] + du[2 * k + 1]);
        }
        let xs = rollout(&p, &t.xs[0], &mut us, t.h);
        cost(&p, &Trajectory { h: t.h, xs, us }, &goal, &pf)
    };
    let gradient = |t: &Trajectory| derivatives(8, &|du| total(t, du), 1e-3).0;
    let s = solve(&p, init.clone(), &goal, &pf, 30, 1e-12);
    let mut us = s.us.clone();
    assert_eq!(rollout(&p, &s.xs[0], &mut us, s.h), s.xs);
    assert!(s
        .us
        .iter()
        .all(|u| u[0].abs() < p.u_max[0] && u[1].abs() < p.u_max[1]));
    assert!(total(&s, &[0.0; 8]) < total(&init, &[0.0; 8]));
    let (g0, g) = (gradient(&init).norm(), gradient(&s).norm());
    assert!(g < 1e-6 * g0, "|∇J| {g}, at the first guess {g0}");
}

/// The solver stops after `max_iter` iterations (none: the first guess
/// back), and after the first accepted one that gains less than `tol` of
/// the cost (a huge tol: the first iteration's trajectory).
#[test]
fn the_solver_stops_at_its_iterations_or_its_tolerance() {
    let p = problem([None; 2], None);
    let init = near_top(&p, 4);
    let goal = Problem::goal_near(init.end());
    let pf = p.terminal_matrix();
    let run = |iterations: usize, tol: f64| solve(&p, init.clone(), &goal, &pf, iterations, tol);
    let none = run(0, 0.0);
    assert_eq!((none.xs, none.us), (init.xs.clone(), init.us.clone()));
    let (one, two) = (run(1, 0.0), run(2, 0.0));
    assert!(cost(&p, &two, &goal, &pf) < cost(&p, &one, &goal, &pf));
    assert!(cost(&p, &one, &goal, &pf) < cost(&p, &init, &goal, &pf));
    let loose = run(100, 1e9);
    assert_eq!((loose.xs, loose.us), (one.xs, one.us));
}

/// Along the upright with the discrete Riccati equation's solution as the
/// terminal weight, time-varying LQR's recursion stays at that fixed
/// point: every knot's gain is the discrete LQR gain (R h + BᵀPB)⁻¹BᵀPA
/// of the step's Jacobians, with the weights Q h and R h.
#[test]
fn tvlqr_along_the_upright_is_the_discrete_lqr() {
    let p = problem([None; 2], None);
    let (h, top) = (0.01, State::upright().to_array());
    let t = Trajectory {
        h,
        xs: vec![top; 6],
        us: vec![[0.0; 2]; 5],
    };
    let (a, b) = p.jacobians(&top, &[0.0; 2], h);
    let q = M6::from_diagonal(&SVector::from(p.gains.lqr.q));
    let r = M2::from_diagonal(&SVector::from(p.gains.lqr.r));
    let dyn_ = |m: &[f64], rows: usize| DMatrix::from_column_slice(rows, m.len() / rows, m);
    let s = dare(
        &dyn_(a.as_slice(), 6),
        &dyn_(b.as_slice(), 6),
        &dyn_((q * h).as_slice(), 6),
        &dyn_((r * h).as_slice(), 2),
    )
    .expect("the discrete Riccati equation's solution");
    let s = M6::from_column_slice(s.as_slice());
    let bs = b.transpose() * s;
    let want = (r * h + bs * b).try_inverse().expect("invertible") * bs * a;
    let gains = tvlqr(&p, &t, &q, &r, &s);
    assert_eq!(gains.len(), 5);
    for k in gains {
        assert!((k - want).norm() < 1e-8 * want.norm(), "{k} {want}");
    }
}

/// Knots of no width give no authority: no gain (not a singular inverse's
/// NaN).
#[test]
fn tvlqr_without_authority_has_no_gain() {
    let p = problem([None; 2], None);
    let mut t = near_top(&p, 2);
    t.h = 0.0;
    let (q, r) = (M6::identity(), M2::identity());
    for k in tvlqr(&p, &t, &q, &r, &p.lqr.p) {
        assert_eq!(k, SMatrix::<f64, 2, 6>::zeros());
    }
}

/// Far from the optimum (link 1 0.05 rad and link 2 0.1 rad off, 20
/// knots, a cost of 1.8·10⁵), where full steps overshoot and the
/// regularisation must grow and shrink: no iteration of the first 15
/// raises the cost, and within 40 the terminal error is gone (a cost under 10⁻⁴; the optimum is
/// 3.2·10⁻⁵, reached at iteration 28); from farther, it gets past refused
/// steps.
#[test]
fn the_solver_descends_and_converges_from_far() {
    let p = problem([Some(100.0), Some(20.0)], None);
    let h = 0.02;
    let x0 = [0.0, 0.0, FRAC_PI_2 + 0.05, 0.0, -0.1, 0.0];
    let mut us = vec![[0.0; 2]; 20];
    let xs = rollout(&p, &x0, &mut us, h);
    let init = Trajectory { h, xs, us };
    let goal = Problem::goal_near(init.end());
    let pf = p.terminal_matrix();
    let run = |k: usize| cost(&p, &solve(&p, init.clone(), &goal, &pf, k, 0.0), &goal, &pf);
    let costs: Vec<f64> = (0..=15).map(run).collect();
    assert!(costs[0] > 1e5, "{}", costs[0]);
    for (k, w) in costs.windows(2).enumerate() {
        assert!(
            w[1] <= w[0],
            "iteration {} raised the cost: {} to {}",
            k + 1,
            w[0],
            w[1]
        );
    }
    // With a tolerance, it stops at the first iteration that gains less
    // than that share of the cost it reaches (found here from the costs).
    for tol in [0.1, 0.2] {
        let k = (1..costs.len())
            .find(|&k| costs[k - 1] - costs[k] < tol * costs[k])
            .expect("a small gain within 15 iterations");
        let stopped = solve(&p, init.clone(), &goal, &pf, 100, tol);
        assert_eq!(
            cost(&p, &stopped, &goal, &pf),
            costs[k],
            "tol {tol}: iteration {k}"
        );
    }
    let last = run(40);
    assert!(last < 1e-4, "{last:.3e} after 40 iterations");
    // Farther (0.2 and 0.3 rad, 30 knots: 4.6·10⁶), steps are refused and
    // μ must grow past them: 7.9·10⁵ after 8 iterations, 5.8·10⁴ after 40.
    let x0 = [0.0, 0.0, FRAC_PI_2 + 0.2, 0.0, -0.3, 0.0];
    let mut us = vec![[0.0; 2]; 30];
    let xs = rollout(&p, &x0, &mut us, h);
    let far = Trajectory { h, xs, us };
    let goal = Problem::goal_near(far.end());
    let c = cost(&p, &solve(&p, far, &goal, &pf, 40, 0.0), &goal, &pf);
    assert!(c < 1e5, "{c:.3e} after 40 iterations");
}
