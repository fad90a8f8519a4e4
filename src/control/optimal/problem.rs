//! The optimal control problem the planner solves: the believed model
//! stepped between knots (the inputs held, as a sampled controller holds
//! them), the limits and the rail, the cost, and the paper's catch test
//! the trajectory must end in.

use std::f64::consts::{FRAC_PI_2, TAU};

use nalgebra::{SMatrix, SVector};

use crate::control::{Gains, Lqr};
use crate::model::dynamics::state_derivative;
use crate::model::{energy, wrap_pi, Params, State};

/// A state as the planner holds it: [x, ẋ, θ1, θ̇1, θ2, θ̇2].
pub type X = [f64; 6];
/// Inputs [u1, u2] (N, N·m).
pub type U = [f64; 2];
/// 6×6.
pub type M6 = SMatrix<f64, 6, 6>;
/// 6×2.
pub type M62 = SMatrix<f64, 6, 2>;

/// The share of each limit the plan may use: the rest is the tracking
/// feedback's, which has no authority where the plan already saturates.
pub const PLAN_SHARE: f64 = 0.9;
/// The share of the rail's half-length the plan's cart keeps inside (the
/// tracking and the catch travel on).
pub const RAIL_SHARE: f64 = 0.8;
/// The rail the plan respects where the scenario has none (m).
pub const DEFAULT_RAIL: f64 = 0.5;
/// Longest integration step inside a knot (s): RK4 at the speeds of a
/// swing-up at the paper's peaks stays within 1e-6 of the adaptive solver.
const SUB_STEP: f64 = 2.5e-3;
/// LQR's catch region (rad off the top, either link) and energy band (of
/// E2T): the swing-up's own, which a catch must stay inside.
pub const CATCH: f64 = 1.0;
const ENERGY_BAND: f64 = 0.5;
/// Fraction of catch_rail a catch's predicted travel may use (the
/// swing-up's own rule).
const RAIL_USE: f64 = 0.8;

/// The limits and the believed model, and the cost's weights.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The model the controller believes.
    pub params: Params,
    /// |u| the plan may use: [`PLAN_SHARE`] of the scenario's limits.
    pub u_max: U,
    /// |x| the plan keeps inside (m).
    pub x_max: f64,
    /// The rail's half-length the run fails at (m).
    pub rail: f64,
    /// The gains: the catch test's α, handover angle and catch rail, and
    /// the LQR weights.
    pub gains: Gains,
    /// The balancing LQR that takes over.
    pub lqr: Lqr,
    /// E2T of the catch test's energy band (J).
    pub e2t: f64,
    /// The largest LQR cost to go eᵀPe a catch may hand over: that of the
    /// paper method's own hand-over, so that no catch is harder for LQR
    /// than the paper's (its catch test holds link 1 still; this one
    /// does not, and would otherwise pass states spinning link 1).
    pub catch_cost: f64,
}

impl Problem {
    /// Every limit the scenario states; the paper's peaks where it has none
    /// (444.6 N, 165.5 N·m: what the paper's own run needs), and
    /// [`DEFAULT_RAIL`].
    pub fn new(
        params: Params,
        gains: Gains,
        limits: [Option<f64>; 2],
        rail: Option<f64>,
        lqr: Lqr,
    ) -> Self {
        let u_max = [
            limits[0].unwrap_or(PAPER_PEAKS[0]) * PLAN_SHARE,
            limits[1].unwrap_or(PAPER_PEAKS[1]) * PLAN_SHARE,
        ];
        let rail = rail.unwrap_or(DEFAULT_RAIL);
        Self {
            e2t: gains.e2_target.value(&params),
            params,
            u_max,
            x_max: RAIL_SHARE * rail,
            rail,
            gains,
            lqr,
            catch_cost: f64::INFINITY,
        }
    }

    /// The state after `h` with `u` held: RK4 in equal sub-steps of at most
    /// [`SUB_STEP`].
    pub fn step(&self, x: &X, u: &U, h: f64) -> X {
        let n = (h / SUB_STEP).ceil().max(1.0);
        let dt = h / n;
        let mut s = *x;
        let f = |s: &X| state_derivative(&self.params, &State::from_array(*s), *u);
        for _ in 0..n as usize {
            let k1 = f(&s);
            let k2 = f(&add(&s, &k1, 0.5 * dt));
            let k3 = f(&add(&s, &k2, 0.5 * dt));
            let k4 = f(&add(&s, &k3, dt));
            for i in 0..6 {
                s[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        s
    }

    /// The step's Jacobians (A, B) at (x, u) by forward differences.
    pub fn jacobians(&self, x: &X, u: &U, h: f64) -> (M6, M62) {
        let next = &self.step(x, u, h);
        let mut a = M6::zeros();
        let mut b = M62::zeros();
        for j in 0..6 {
            let e = 1e-6 * x[j].abs().max(1.0);
            let mut xp = *x;
            xp[j] += e;
            let f = self.step(&xp, u, h);
            for i in 0..6 {
                a[(i, j)] = (f[i] - next[i]) / e;
            }
        }
        for j in 0..2 {
            let e = 1e-5 * self.u_max[j].max(1.0);
            let mut up = *u;
            up[j] += e;
            let f = self.step(x, &up, h);
            for i in 0..6 {
                b[(i, j)] = (f[i] - next[i]) / e;
            }
        }
        (a, b)
    }

    /// The upright nearest `x`'s turns of both links: the goal the plan
    /// ends at.
    pub fn goal_near(x: &X) -> X {
        let th1 = FRAC_PI_2 + TAU * ((x[2] - FRAC_PI_2) / TAU).round();
        let th2 = TAU * (x[4] / TAU).round();
        [0.0, 0.0, th1, 0.0, th2, 0.0]
    }

    /// The running cost's value, gradient and (diagonal) Hessian at (x, u):
    /// effort plus the rail's penalty, per second.
    pub fn running(&self, x: &X, u: &U) -> (f64, [f64; 6], [f64; 6], U, U) {
        let mut lx = [0.0; 6];
        let mut lxx = [0.0; 6];
        let (mut lu, mut luu) = ([0.0; 2], [0.0; 2]);
        let mut l = 0.0;
        for i in 0..2 {
            let w = EFFORT / (self.u_max[i] * self.u_max[i]);
            l += w * u[i] * u[i];
            lu[i] = 2.0 * w * u[i];
            luu[i] = 2.0 * w;
        }
        let over = x[0].abs() - self.x_max;
        if over > 0.0 {
            let w = RAIL_WEIGHT / (self.rail * self.rail);
            l += w * over * over;
            lx[0] = 2.0 * w * over * x[0].signum();
            lxx[0] = 2.0 * w;
        }
        (l, lx, lxx, lu, luu)
    }

    /// The terminal cost's weight matrix: LQR's cost to go, scaled so that
    /// an error of 0.01 on every state costs about [`TERMINAL_WEIGHT`]·1e-4.
    pub fn terminal_matrix(&self) -> M6 {
        let p = self.lqr.p;
        p * (TERMINAL_WEIGHT / p.trace().max(1e-12) * 6.0)
    }

    /// LQR's cost to go eᵀPe at `x` (angles wrapped).
    pub fn cost_to_go(&self, x: &X) -> f64 {
        let e = nalgebra::SVector::<f64, 6>::from(State::from_array(*x).upright_error());
        (e.transpose() * self.lqr.p * e)[0]
    }

    /// The paper's catch test at `x` (the swing-up's hand-over from its
    /// final swing): link 1 within α of the top, link 2 within the
    /// handover angle, E2 within LQR's band of E2T, and LQR's predicted cart
    /// travel within 80 % of catch_rail; and no harder for LQR than the
    /// paper's own hand-over ([`Problem::catch_cost`]).
    pub fn catches(&self, x: &X) -> bool {
        let s = State::from_array(*x);
        let g = &self.gains;
        let link1 = wrap_pi(s.th1 - FRAC_PI_2).abs();
        let link2 = wrap_pi(s.th1 + s.th2 - FRAC_PI_2).abs();
        let e2 = energy::e2(&self.params, &s);
        link1 <= g.alpha
            && link2 <= g.handover_angle
            && (e2 - self.e2t).abs() <= ENERGY_BAND * self.e2t
            && self.lqr.predicted_travel(&s) <= RAIL_USE * g.catch_rail
            && self.cost_to_go(x) <= self.catch_cost
    }

    /// Whether the balancing LQR, under the limits (the scenario's, not the
    /// plan's share), brings `x` to rest upright on this model within
    /// [`SETTLE`] s without leaving its catch region or [`RAIL_SHARE`] of
    /// the rail: the hand-over a plan must end in.
    pub fn settles(&self, x: &X) -> bool {
        let lim = self.u_max.map(|u| u / PLAN_SHARE);
        let dt = 2e-3;
        let mut s = *x;
        for _ in 0..(SETTLE / dt) as usize {
            let st = State::from_array(s);
            let e = st.upright_error();
            if !s.iter().all(|v| v.is_finite())
                || e[2].abs().max(e[4].abs()) > CATCH
                || s[0].abs() > self.rail * RAIL_SHARE
            {
                return false;
            }
            // Deep inside, where the limits no longer bind: settled.
            if e.iter().all(|v| v.abs() < SETTLED) {
                return true;
            }
            let out = self.lqr.output(&st);
            let u = [
                out.u[0].clamp(-lim[0], lim[0]),
                out.u[1].clamp(-lim[1], lim[1]),
            ];
            s = self.step(&s, &u, dt);
        }
        false
    }
}

/// The paper's own run's peaks (Section VI: 444.6 N, 165.5 N·m): the limits
/// a scenario without limits is planned under.
pub const PAPER_PEAKS: U = [444.6, 165.5];
/// Weight of the effort Σ h·(u/u_max)² against the terminal error.
const EFFORT: f64 = 1.0;
/// Weight of the rail's penalty (per m² of overrun over the rail's square).
const RAIL_WEIGHT: f64 = 1e5;
/// Weight of the terminal error.
const TERMINAL_WEIGHT: f64 = 1e5;
/// How long the hand-over's LQR gets to settle (s), and how close (every
/// state, m, m/s, rad, rad/s).
const SETTLE: f64 = 8.0;
const SETTLED: f64 = 0.005;

fn add(s: &X, k: &X, dt: f64) -> X {
    std::array::from_fn(|i| s[i] + dt * k[i])
}

/// `x` as a column.
pub fn col(x: &X) -> SVector<f64, 6> {
    SVector::from(*x)
}

#[cfg(test)]
#[path = "problem_tests.rs"]
mod tests;
