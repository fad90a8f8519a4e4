//! A plan and its tracking: the planned trajectory, the time-varying LQR
//! gains along it, and the law u = u_k − K_k (x − x_ref(t)) with x_ref
//! between knots on a straight line.

use nalgebra::{SMatrix, SVector};

use super::ilqr::{self, Trajectory};
use super::problem::{Problem, U, X};
use super::search;
use crate::model::{wrap_pi, State};

/// A planned swing-up from its start instant.
#[derive(Clone, Debug)]
pub struct Tracked {
    /// When the plan starts (s of the run).
    pub t0: f64,
    /// The plan.
    pub traj: Trajectory,
    /// The feedback gain at each knot.
    gains: Vec<SMatrix<f64, 2, 6>>,
}

impl Tracked {
    /// `traj` from `t0`, its gains designed on `p` with the LQR weights.
    pub fn new(p: &Problem, t0: f64, traj: Trajectory) -> Self {
        let (q, r) = search::weights(p);
        let gains = ilqr::tvlqr(p, &traj, &q, &r, &p.lqr.p);
        Self { t0, traj, gains }
    }

    /// The gains again, for new LQR weights.
    pub fn redesign(&mut self, p: &Problem) {
        *self = Self::new(p, self.t0, self.traj.clone());
    }

    /// When the plan ends (s of the run).
    pub fn t_end(&self) -> f64 {
        self.t0 + self.traj.duration()
    }

    /// The knot holding `t`.
    fn knot(&self, t: f64) -> (usize, f64) {
        let f = ((t - self.t0) / self.traj.h).max(0.0);
        let k = (f.floor() as usize).min(self.traj.us.len() - 1);
        (k, (f - k as f64).min(1.0))
    }

    /// The plan's state at `t`.
    pub fn reference(&self, t: f64) -> X {
        let (k, w) = self.knot(t);
        let (a, b) = (self.traj.xs[k], self.traj.xs[k + 1]);
        std::array::from_fn(|i| a[i] + w * (b[i] - a[i]))
    }

    /// The tracking law at (t, s), before the limits.
    pub fn input(&self, t: f64, s: &State) -> U {
        let (k, _) = self.knot(t);
        let r = self.reference(t);
        let x = s.to_array();
        let mut e: X = std::array::from_fn(|i| x[i] - r[i]);
        e[2] = wrap_pi(e[2]);
        e[4] = wrap_pi(e[4]);
        let du = self.gains[k] * SVector::<f64, 6>::from(e);
        let u = self.traj.us[k];
        [u[0] - du[0], u[1] - du[1]]
    }

    /// The next knot after `t`, where the feed-forward jumps.
    pub fn next_knot(&self, t: f64) -> f64 {
        let (k, _) = self.knot(t);
        let next = self.t0 + (k + 1) as f64 * self.traj.h;
        if next > t + 1e-12 {
            next
        } else {
            next + self.traj.h
        }
    }
}

/// The plan as plain numbers: the knot width, then each knot's u1, u2
/// (the states follow from the start by the same rollout).
pub fn encode(t: &Trajectory) -> Vec<f64> {
    std::iter::once(t.h)
        .chain(t.us.iter().flat_map(|u| u.iter().copied()))
        .collect()
}

/// The plan of [`encode`] rolled out from `x0` on `p`; `None` for numbers
/// that are not a plan.
pub fn decode(p: &Problem, x0: &X, v: &[f64]) -> Option<Trajectory> {
    let (&h, rest) = v.split_first()?;
    if !(h.is_finite() && h > 0.0) || rest.is_empty() || rest.len() % 2 != 0 {
        return None;
    }
    if !rest.iter().all(|u| u.is_finite()) {
        return None;
    }
    let mut us: Vec<U> = rest.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
    let xs = ilqr::rollout(p, x0, &mut us, h);
    Some(Trajectory { h, xs, us })
}

#[cfg(test)]
#[path = "track_tests.rs"]
mod tests;
