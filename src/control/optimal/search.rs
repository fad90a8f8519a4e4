//! The shortest swing-up the planner finds: the paper method's own run
//! from the start gives the first trajectory and its duration; each next
//! duration is shorter, its first guess the last trajectory compressed in
//! time and tracked by time-varying LQR, then optimised (box-constrained
//! iLQR); a duration counts only if its trajectory ends in the paper's
//! catch test with the balancing LQR settling from there. Minimum time to
//! the search's resolution; among trajectories of that duration, the least
//! Σ h·(u/u_max)².

use nalgebra::SMatrix;

use super::ilqr::{self, Trajectory};
use super::problem::{col, Problem, M6, U, X};
use crate::control::{Controller, SwingUp};
use crate::model::State;

/// Knot width the search aims at (s): the inputs are held this long.
pub const KNOT: f64 = 0.01;
/// Step of the paper method's own run (s): its brake θ̈1 = −k3·θ̇1 at
/// k3 = 1000 needs RK4 steps well under 2.8/k3.
const PAPER_DT: f64 = 2.5e-4;
/// The paper method's run may take this long to catch (s).
const PAPER_HORIZON: f64 = 30.0;
/// Solves at most, and iterations per solve.
const MAX_SOLVES: usize = 20;
const MAX_ITER: usize = 60;
/// First shortening (fraction of the duration), and the least one tried.
const FIRST_CUT: f64 = 0.15;
const LEAST_CUT: f64 = 0.02;
/// The beginnings of the paper's run tried (s) when the whole run is
/// not optimised into a catch.
const SHORTER: [f64; 3] = [4.0, 2.0, 1.0];
/// The hard bound on the plan's cart (fraction of the rail) beside the
/// cost's soft one at [`super::problem::RAIL_SHARE`].
const RAIL_HARD: f64 = 0.9;

/// Why no trajectory was found, in one line.
pub type Refusal = String;

/// The paper method's own run from `x0` until its LQR takes over: its
/// states at the knots and its inputs averaged over each knot.
pub fn paper_run(p: &Problem, x0: &X) -> Result<Trajectory, Refusal> {
    let s0 = State::from_array(*x0);
    let mut c = SwingUp::new(p.params, p.gains, &s0)
        .map_err(|e| format!("the planner's first guess, the paper's method, cannot start: {e}"))?;
    let lim = p.u_max.map(|u| u / super::problem::PLAN_SHARE);
    let input = |c: &SwingUp, t: f64, s: &X| {
        let u = c.output(t, &State::from_array(*s)).u;
        [u[0].clamp(-lim[0], lim[0]), u[1].clamp(-lim[1], lim[1])]
    };
    let mut t = 0.0;
    let mut s = *x0;
    c.start(t, &s0);
    let mut fine: Vec<(X, U)> = Vec::new();
    while !c.mode().balances() {
        if t > PAPER_HORIZON || !s.iter().all(|v| v.is_finite()) {
            return Err(format!(
                "no trajectory: the paper's method, the planner's first guess, does not catch within {PAPER_HORIZON} s from here under these limits"
            ));
        }
        let u = input(&c, t, &s);
        fine.push((s, u));
        s = rk4(p, &c, t, &s, PAPER_DT, &input);
        t += PAPER_DT;
        c.update(t, &State::from_array(s));
    }
    fine.push((s, [0.0; 2]));
    let n = ((t / KNOT).ceil() as usize).max(1);
    let h = t / n as f64;
    let at = |k: usize| ((k as f64 * h / PAPER_DT).round() as usize).min(fine.len() - 1);
    let xs = (0..=n).map(|k| fine[at(k)].0).collect();
    let us = (0..n)
        .map(|k| {
            let (a, b) = (at(k), at(k + 1).max(at(k) + 1).min(fine.len()));
            let m = (b - a) as f64;
            let sum = fine[a..b]
                .iter()
                .fold([0.0; 2], |acc, (_, u)| [acc[0] + u[0], acc[1] + u[1]]);
            [sum[0] / m, sum[1] / m]
        })
        .collect();
    Ok(Trajectory { h, xs, us })
}

/// One RK4 step of the closed loop of the paper's method.
fn rk4(
    p: &Problem,
    c: &SwingUp,
    t: f64,
    s: &X,
    dt: f64,
    input: &dyn Fn(&SwingUp, f64, &X) -> U,
) -> X {
    let f = |t: f64, s: &X| {
        crate::model::dynamics::state_derivative(&p.params, &State::from_array(*s), input(c, t, s))
    };
    let k1 = f(t, s);
    let k2 = f(
        t + 0.5 * dt,
        &std::array::from_fn(|i| s[i] + 0.5 * dt * k1[i]),
    );
    let k3 = f(
        t + 0.5 * dt,
        &std::array::from_fn(|i| s[i] + 0.5 * dt * k2[i]),
    );
    let k4 = f(t + dt, &std::array::from_fn(|i| s[i] + dt * k3[i]));
    std::array::from_fn(|i| s[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// A reference (maybe not a solution of the model) tracked from its first
/// state by time-varying LQR on the model: a trajectory of the model near
/// it, inputs within the limits.
pub fn tracked(p: &Problem, reference: &Trajectory, pf: &M6) -> Trajectory {
    let (q, r) = weights(p);
    let gains = ilqr::tvlqr(p, reference, &q, &r, pf);
    let mut xs = vec![reference.xs[0]];
    let mut us = Vec::with_capacity(reference.us.len());
    for (k, g) in gains.iter().enumerate() {
        let x = xs[k];
        let du = g * (col(&x) - col(&reference.xs[k]));
        let u = ilqr::clamp(p, &[reference.us[k][0] - du[0], reference.us[k][1] - du[1]]);
        us.push(u);
        xs.push(p.step(&x, &u, reference.h));
    }
    Trajectory {
        h: reference.h,
        xs,
        us,
    }
}

/// The tracking weights: the balancing LQR's.
pub fn weights(p: &Problem) -> (M6, SMatrix<f64, 2, 2>) {
    let w = &p.gains.lqr;
    (
        M6::from_diagonal(&nalgebra::SVector::from(w.q)),
        SMatrix::<f64, 2, 2>::from_diagonal(&nalgebra::SVector::from(w.r)),
    )
}

/// The first `share` of `t`'s duration, on knots of about [`KNOT`] (its
/// own knots, rounded): a trajectory of the model that ends short.
fn truncated(t: &Trajectory, share: f64) -> Trajectory {
    let n = ((t.us.len() as f64 * share).round() as usize).clamp(1, t.us.len());
    Trajectory {
        h: t.h,
        xs: t.xs[..=n].to_vec(),
        us: t.us[..n].to_vec(),
    }
}

/// `t` played `ratio` times as fast, on knots of about [`KNOT`]: its
/// velocities `ratio` times higher, but for the first knot's, which is
/// where the pendulum is (a faster plan starts from the same state; a
/// moving start's scaled velocities would be another start).
fn compressed(t: &Trajectory, ratio: f64) -> Trajectory {
    let duration = t.duration() / ratio;
    let n = ((duration / KNOT).ceil() as usize).max(1);
    let h = duration / n as f64;
    let old = |time: f64| (time / t.h).clamp(0.0, t.us.len() as f64);
    let xs = (0..=n)
        .map(|k| {
            let f = old(k as f64 * h * ratio);
            let (i, w) = (f.floor() as usize, f.fract());
            let (a, b) = (t.xs[i], t.xs[(i + 1).min(t.us.len())]);
            let mut x: X = std::array::from_fn(|j| a[j] + w * (b[j] - a[j]));
            if k > 0 {
                for v in [1, 3, 5] {
                    x[v] *= ratio;
                }
            }
            x
        })
        .collect();
    let us = (0..n)
        .map(|k| {
            let i = (old((k as f64 + 0.5) * h * ratio) as usize).min(t.us.len() - 1);
            t.us[i].map(|u| u * ratio * ratio)
        })
        .collect();
    Trajectory { h, xs, us }
}

/// `t` up to its first knot in the catch test with LQR settling from
/// there (the cart inside the rail so far); `None` if no knot is.
fn to_first_catch(p: &Problem, t: Trajectory) -> Option<Trajectory> {
    let mut k = 0;
    loop {
        let x = t.xs.get(k)?;
        if !(x.iter().all(|v| v.is_finite()) && x[0].abs() <= RAIL_HARD * p.rail) {
            return None;
        }
        if k > 0 && p.catches(x) && p.settles(x) {
            return Some(truncated(&t, k as f64 / t.us.len() as f64));
        }
        k += 1;
    }
}

/// The first trajectory from `x0`: the paper method's own run, tracked on
/// the model and optimised at its duration ([`MAX_ITER`] iterations, a
/// quick plan again from a run's state); or why there is none.
pub fn first(p: &Problem, x0: &X) -> Result<Trajectory, Refusal> {
    Ok(first_with(p, x0, MAX_ITER)?.0)
}

/// [`first`], and the problem with the catch bounded by the paper's
/// hand-over ([`Problem::catch_cost`]) that the search goes on with.
fn first_with(p: &Problem, x0: &X, iterations: usize) -> Result<(Trajectory, Problem), Refusal> {
    let pf = p.terminal_matrix();
    let paper = paper_run(p, x0)?;
    let mut p = p.clone();
    p.catch_cost = p.cost_to_go(paper.end());
    let p = &p;
    let tracked = tracked(p, &paper, &pf);
    for guess in guesses(&tracked) {
        let goal = Problem::goal_near(guess.end());
        let solved = ilqr::solve(p, guess, &goal, &pf, iterations, 1e-6);
        if let Some(t) = to_first_catch(p, solved) {
            return Ok((t, p.clone()));
        }
    }
    Err(format!(
        "no trajectory: from the paper method's own run ({:.3} s) or its beginnings the optimisation did not reach its catch test with LQR settling",
        paper.duration()
    ))
}

/// The first guesses in turn: the whole tracked run; a long one (many
/// manoeuvres under tight limits) may be too long a horizon to optimise,
/// so then its first [`SHORTER`] seconds, those shorter than the run.
fn guesses(tracked: &Trajectory) -> impl Iterator<Item = Trajectory> + '_ {
    let whole = tracked.duration();
    std::iter::once(tracked.clone()).chain(
        SHORTER
            .iter()
            .filter(move |&&d| d < whole)
            .map(move |&d| truncated(tracked, d / whole)),
    )
}

/// The shortest trajectory found from `x0`, or why there is none;
/// `progress` hears the share of the search done.
pub fn shortest(p: &Problem, x0: &X, progress: &mut dyn FnMut(f64)) -> Result<Trajectory, Refusal> {
    let pf = p.terminal_matrix();
    let (mut best, p) = first_with(p, x0, 2 * MAX_ITER)?;
    let p = &p;
    progress(1.0 / MAX_SOLVES as f64);
    let mut cut = FIRST_CUT;
    let mut solves = 1;
    while solves < MAX_SOLVES && cut >= LEAST_CUT {
        // The last plan's beginning (a trajectory of the model), then the
        // last plan played faster and tracked: the first that ends in the
        // catch test counts.
        let mut found = None;
        for guess in [
            truncated(&best, 1.0 - cut),
            tracked(p, &compressed(&best, 1.0 / (1.0 - cut)), &pf),
        ] {
            solves += 1;
            progress(solves as f64 / MAX_SOLVES as f64);
            let goal = Problem::goal_near(guess.end());
            let s = ilqr::solve(p, guess, &goal, &pf, MAX_ITER, 1e-6);
            if let Some(s) = to_first_catch(p, s).filter(|s| s.duration() < best.duration()) {
                found = Some(s);
                break;
            }
            if solves >= MAX_SOLVES {
                break;
            }
        }
        match found {
            Some(t) => best = t,
            None => cut /= 2.0,
        }
    }
    progress(1.0);
    Ok(best)
}

#[cfg(test)]
#[path = "search_tests.rs"]
mod tests;
