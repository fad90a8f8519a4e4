//! Box-constrained iterative LQR (the control-limited DDP of Tassa, Mansard
//! and Todorov, ICRA 2014, with the Gauss–Newton dynamics of iLQR): the
//! backward pass solves a box QP for each knot's input step (two inputs:
//! exactly, by its active sets) and keeps feedback only on the inputs
//! off their limits; the forward pass rolls the model out with that
//! feedback, a line search on the step, and Levenberg–Marquardt
//! regularisation on Q_uu.

use nalgebra::{SMatrix, SVector};

use super::problem::{col, Problem, M6, M62, U, X};

/// A trajectory: N knots of width `h`, states at the N + 1 knot instants.
#[derive(Clone, Debug)]
pub struct Trajectory {
    /// Knot width (s).
    pub h: f64,
    /// States at t = k·h, k = 0..=N.
    pub xs: Vec<X>,
    /// Inputs held over [k·h, (k + 1)·h).
    pub us: Vec<U>,
}

impl Trajectory {
    /// The duration N·h (s).
    pub fn duration(&self) -> f64 {
        self.h * self.us.len() as f64
    }

    /// The last state.
    pub fn end(&self) -> &X {
        self.xs.last().expect("a trajectory has its start")
    }
}

/// Per-knot linearisation.
struct Lin {
    a: Vec<M6>,
    b: Vec<M62>,
}

/// The rollout of `us` from `x0`, inputs clamped to the problem's limits.
pub fn rollout(p: &Problem, x0: &X, us: &mut [U], h: f64) -> Vec<X> {
    let mut xs = Vec::with_capacity(us.len() + 1);
    xs.push(*x0);
    for u in us.iter_mut() {
        *u = clamp(p, u);
        let next = p.step(xs.last().expect("pushed"), u, h);
        xs.push(next);
    }
    xs
}

/// Inputs inside the plan's limits.
pub fn clamp(p: &Problem, u: &U) -> U {
    [
        u[0].clamp(-p.u_max[0], p.u_max[0]),
        u[1].clamp(-p.u_max[1], p.u_max[1]),
    ]
}

fn linearise(p: &Problem, t: &Trajectory) -> Lin {
    let (a, b) = (0..t.us.len())
        .map(|k| p.jacobians(&t.xs[k], &t.us[k], t.h))
        .unzip();
    Lin { a, b }
}

/// The cost of `t` towards `goal`.
fn cost(p: &Problem, t: &Trajectory, goal: &X, pf: &M6) -> f64 {
    let run: f64 =
        t.xs.iter()
            .zip(&t.us)
            .map(|(x, u)| p.running(x, u).0 * t.h)
            .sum();
    let e = col(t.end()) - col(goal);
    run + (e.transpose() * pf * e)[0]
}

/// min ½ δᵀHδ + gᵀδ over lo ≤ δ ≤ hi (H positive definite): the best of
/// the interior solution and each edge's own 1-D minimum, clamped. Returns
/// δ and which inputs are free (off a bound).
pub fn box_qp(h: &SMatrix<f64, 2, 2>, g: &SVector<f64, 2>, lo: &U, hi: &U) -> (U, [bool; 2]) {
    let f = |d: &U| {
        let v = SVector::<f64, 2>::from(*d);
        0.5 * (v.transpose() * h * v)[0] + (g.transpose() * v)[0]
    };
    let inside = |d: &U| (0..2).all(|i| d[i] >= lo[i] - 1e-12 && d[i] <= hi[i] + 1e-12);
    let mut best: Option<(f64, U)> = None;
    let mut offer = |d: U| {
        if inside(&d) {
            let v = f(&d);
            if best.is_none_or(|(b, _)| v < b) {
                best = Some((v, d));
            }
        }
    };
    if let Some(inv) = h.try_inverse() {
        let d = -(inv * g);
        offer([d[0], d[1]]);
    }
    for i in 0..2 {
        let j = 1 - i;
        for bound in [lo[i], hi[i]] {
            let mut d = [0.0; 2];
            d[i] = bound;
            d[j] = (-(g[j] + h[(j, i)] * bound) / h[(j, j)]).clamp(lo[j], hi[j]);
            offer(d);
        }
    }
    let d = best.map_or([0.0; 2], |(_, d)| d);
    let free = std::array::from_fn(|i| d[i] > lo[i] + 1e-9 && d[i] < hi[i] - 1e-9);
    (d, free)
}

/// Feed-forward steps and feedback gains of one backward pass, and the
/// expected cost change's two terms.
struct Step {
    k: Vec<U>,
    gain: Vec<SMatrix<f64, 2, 6>>,
    dv: [f64; 2],
}

fn backward(p: &Problem, t: &Trajectory, lin: &Lin, goal: &X, pf: &M6, mu: f64) -> Option<Step> {
    let n = t.us.len();
    let mut vx = 2.0 * pf * (col(t.end()) - col(goal));
    let mut vxx = 2.0 * pf;
    let mut k = vec![[0.0; 2]; n];
    let mut gain = vec![SMatrix::<f64, 2, 6>::zeros(); n];
    let mut dv = [0.0; 2];
    for i in (0..n).rev() {
        let (a, b) = (&lin.a[i], &lin.b[i]);
        let (_, lx, lxx, lu, luu) = p.running(&t.xs[i], &t.us[i]);
        let qx = SVector::<f64, 6>::from(lx) * t.h + a.transpose() * vx;
        let qu = SVector::<f64, 2>::from(lu) * t.h + b.transpose() * vx;
        let qxx = M6::from_diagonal(&SVector::from(lxx)) * t.h + a.transpose() * vxx * a;
        let quu = SMatrix::<f64, 2, 2>::from_diagonal(&SVector::from(luu)) * t.h
            + b.transpose() * vxx * b;
        let qux = b.transpose() * vxx * a;
        let quu_reg = quu + SMatrix::<f64, 2, 2>::identity() * mu;
        // Not positive definite: more regularisation (the caller's).
        quu_reg.cholesky()?;
        let u = &t.us[i];
        let lo = [-p.u_max[0] - u[0], -p.u_max[1] - u[1]];
        let hi = [p.u_max[0] - u[0], p.u_max[1] - u[1]];
        let (d, free) = box_qp(&quu_reg, &qu, &lo, &hi);
        let mut kk = SMatrix::<f64, 2, 6>::zeros();
        match free {
            [true, true] => kk = -(quu_reg.try_inverse()? * qux),
            [true, false] | [false, true] => {
                let j = usize::from(free[1]);
                let row = -qux.row(j) / quu_reg[(j, j)];
                kk.set_row(j, &row);
            }
            [false, false] => {}
        }
        let dk = SVector::<f64, 2>::from(d);
        dv[0] += (dk.transpose() * qu)[0];
        dv[1] += 0.5 * (dk.transpose() * quu * dk)[0];
        vx = qx + kk.transpose() * quu * dk + kk.transpose() * qu + qux.transpose() * dk;
        vxx = qxx + kk.transpose() * quu * kk + kk.transpose() * qux + qux.transpose() * kk;
        vxx = 0.5 * (vxx + vxx.transpose());
        k[i] = d;
        gain[i] = kk;
    }
    Some(Step { k, gain, dv })
}

fn forward(p: &Problem, t: &Trajectory, step: &Step, alpha: f64) -> Trajectory {
    let mut xs = Vec::with_capacity(t.xs.len());
    let mut us = Vec::with_capacity(t.us.len());
    xs.push(t.xs[0]);
    for i in 0..t.us.len() {
        let x = xs[i];
        let dx = col(&x) - col(&t.xs[i]);
        let du = step.gain[i] * dx;
        let u = clamp(
            p,
            &[
                t.us[i][0] + alpha * step.k[i][0] + du[0],
                t.us[i][1] + alpha * step.k[i][1] + du[1],
            ],
        );
        us.push(u);
        xs.push(p.step(&x, &u, t.h));
    }
    Trajectory { h: t.h, xs, us }
}

/// Optimises `init` (a rollout from its first state) towards `goal` with
/// the terminal weight `pf`: at most `max_iter` iterations, stopping when
/// an iteration improves the cost by less than `tol` of it.
pub fn solve(
    p: &Problem,
    init: Trajectory,
    goal: &X,
    pf: &M6,
    max_iter: usize,
    tol: f64,
) -> Trajectory {
    let mut t = init;
    let mut j = cost(p, &t, goal, pf);
    let mut damping = Damping::new(p);
    let mut iterations = 0;
    while iterations < max_iter {
        iterations += 1;
        let lin = linearise(p, &t);
        let Some(step) = backward(p, &t, &lin, goal, pf, damping.mu) else {
            if !damping.refused() {
                break;
            }
            continue;
        };
        let mut accepted = None;
        for alpha in [1.0, 0.5, 0.25, 0.1, 0.03, 0.01] {
            let cand = forward(p, &t, &step, alpha);
            let jc = cost(p, &cand, goal, pf);
            let expected = -(alpha * step.dv[0] + alpha * alpha * step.dv[1]);
            if jc.is_finite() && jc < j && (expected <= 0.0 || (j - jc) > 1e-4 * expected) {
                accepted = Some((cand, jc));
                break;
            }
        }
        match accepted {
            Some((cand, jc)) => {
                let gain = j - jc;
                t = cand;
                j = jc;
                damping.accepted();
                if gain < tol * j.abs().max(1e-12) {
                    break;
                }
            }
            None => {
                if !damping.refused() {
                    break;
                }
            }
        }
    }
    t
}

/// The Levenberg–Marquardt μ added to Q_uu: grown tenfold (from at least
/// 10⁻⁶) when a pass or its step is refused, quartered when a step is
/// taken, but not below a floor of 10⁻⁹ of the inputs' least weight
/// 1/u_max² (Q_uu's own scale).
struct Damping {
    mu: f64,
    floor: f64,
}

impl Damping {
    /// The first μ, 10⁻⁶, and the floor for the problem's limits.
    fn new(p: &Problem) -> Self {
        let scale = p.u_max.map(|u| 1.0 / (u * u));
        Damping {
            mu: 1e-6,
            floor: 1e-9 * scale[0].min(scale[1]),
        }
    }

    /// After a refusal: whether to go on, not once μ is past 10¹⁰ (Q_uu
    /// then all but ignored, a step would be nil).
    fn refused(&mut self) -> bool {
        self.mu = (self.mu * 10.0).max(1e-6);
        self.mu <= 1e10
    }

    /// After a step taken.
    fn accepted(&mut self) {
        self.mu = (self.mu / 4.0).max(self.floor);
    }
}

/// Time-varying LQR gains along `t` for the cost Σ h·(δxᵀQδx + δuᵀRδu) +
/// δx_Nᵀ·pf·δx_N: u = u_k − K_k (x − x_k). Inputs at their limits keep
/// their gain (the saturation clips them).
pub fn tvlqr(
    p: &Problem,
    t: &Trajectory,
    q: &M6,
    r: &SMatrix<f64, 2, 2>,
    pf: &M6,
) -> Vec<SMatrix<f64, 2, 6>> {
    let lin = linearise(p, t);
    let n = t.us.len();
    let mut s = *pf;
    let mut gains = vec![SMatrix::<f64, 2, 6>::zeros(); n];
    for i in (0..n).rev() {
        let (a, b) = (&lin.a[i], &lin.b[i]);
        let bs = b.transpose() * s;
        let k = (r * t.h + bs * b)
            .try_inverse()
            .map_or_else(SMatrix::<f64, 2, 6>::zeros, |inv| inv * bs * a);
        let acl = a - b * k;
        s = q * t.h + k.transpose() * r * t.h * k + acl.transpose() * s * acl;
        s = 0.5 * (s + s.transpose());
        gains[i] = k;
    }
    gains
}

#[cfg(test)]
#[path = "ilqr_tests.rs"]
mod tests;
