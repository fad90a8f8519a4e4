//! Step 2 of Section V, which the paper skips by its choice of initial
//! state: bring link 1 from anywhere into the α window at rest and the cart
//! to the origin. Link 1 tracks a quintic rest-to-rest trajectory to the
//! upright by computed torque while the cart is driven to x = 0 by a PD law;
//! link 2 stays passive.

use super::laws;
use crate::model::{wrap_pi, State, Terms};

/// Tracking bandwidth of link 1 about its reference (rad/s).
const OMEGA_LINK: f64 = 12.0;
/// Bandwidth of the cart's return to the origin (rad/s).
const OMEGA_CART: f64 = 3.0;

/// A planned raise from θ1(t0) to the upright (the nearest one, turning the
/// short way) in `duration` seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RaisePlan {
    /// When the raise starts (s).
    pub t0: f64,
    /// How long the reference takes (s): the gain `raise_time`.
    pub duration: f64,
    /// θ1 at `t0` (rad).
    pub th1_start: f64,
    /// The upright nearest `th1_start`, π/2 + 2πk (rad), so link 1 turns at
    /// most half a turn.
    pub th1_goal: f64,
}

impl RaisePlan {
    /// The plan from `s` at `t0`, to the nearest upright the short way.
    pub fn new(t0: f64, s: &State, duration: f64) -> Self {
        let goal = s.th1 + wrap_pi(std::f64::consts::FRAC_PI_2 - s.th1);
        Self {
            t0,
            duration,
            th1_start: s.th1,
            th1_goal: goal,
        }
    }

    /// When the reference reaches the goal (s); the swing-up's raise then
    /// waits for the cart to be home.
    pub fn t_end(&self) -> f64 {
        self.t0 + self.duration
    }

    /// Reference angle, rate and acceleration at t (quintic 10τ³−15τ⁴+6τ⁵,
    /// zero rate and acceleration at both ends).
    pub fn reference(&self, t: f64) -> [f64; 3] {
        let tau = ((t - self.t0) / self.duration).clamp(0.0, 1.0);
        let d = self.th1_goal - self.th1_start;
        let (t2, t3) = (tau * tau, tau * tau * tau);
        let pos = 10.0 * t3 - 15.0 * t3 * tau + 6.0 * t3 * t2;
        let vel = (30.0 * t2 - 60.0 * t3 + 30.0 * t2 * t2) / self.duration;
        let acc = (60.0 * tau - 180.0 * t2 + 120.0 * t3) / (self.duration * self.duration);
        [self.th1_start + d * pos, d * vel, d * acc]
    }

    /// Inputs that make link 1 follow the reference and the cart return
    /// home, from the model's terms at `s`.
    pub fn inputs(&self, terms: &Terms, t: f64, s: &State) -> [f64; 2] {
        let [r, rd, rdd] = self.reference(t);
        let a1 = rdd + 2.0 * OMEGA_LINK * (rd - s.th1d) + OMEGA_LINK * OMEGA_LINK * (r - s.th1);
        let ax = -2.0 * OMEGA_CART * s.xd - OMEGA_CART * OMEGA_CART * s.x;
        laws::computed_torque(terms, ax, a1)
    }
}
