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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Params;

    #[test]
    fn the_reference_is_a_quintic_rest_to_rest_to_the_nearest_upright() {
        let mut s = State::hanging();
        s.th1 = -2.0;
        let plan = RaisePlan::new(1.0, &s, 0.8);
        // −2 rad turns the short way to π/2 − 2π, not up to π/2.
        let goal = std::f64::consts::FRAC_PI_2 - std::f64::consts::TAU;
        assert!((plan.th1_goal - goal).abs() < 1e-15);
        assert_eq!(plan.t_end(), 1.8);
        let d = goal + 2.0;
        for (t, want) in [(0.5, [-2.0, 0.0, 0.0]), (1.0, [-2.0, 0.0, 0.0])]
            .into_iter()
            .chain([(1.8, [goal, 0.0, 0.0]), (2.5, [goal, 0.0, 0.0])])
            // Halfway: half the turn at its peak rate 15/8 d/T, no acceleration.
            .chain([(1.4, [-2.0 + 0.5 * d, 1.875 * d / 0.8, 0.0])])
        {
            let r = plan.reference(t);
            assert!(
                (0..3).all(|i| (r[i] - want[i]).abs() < 1e-12),
                "{t}: {r:?} against {want:?}"
            );
        }
        // Rate and acceleration are the angle's derivatives.
        let h = 1e-6;
        for t in [1.1, 1.25, 1.6, 1.75] {
            let [r0, r1, r2] = [t - h, t, t + h].map(|t| plan.reference(t));
            assert!(
                (r1[1] - (r2[0] - r0[0]) / (2.0 * h)).abs() < 1e-6,
                "rate at {t}"
            );
            assert!(
                (r1[2] - (r2[1] - r0[1]) / (2.0 * h)).abs() < 1e-5,
                "acceleration at {t}"
            );
        }
    }

    #[test]
    fn the_inputs_impose_the_tracking_and_homing_accelerations() {
        let p = Params::paper();
        let s = State::from_array([0.2, -0.3, 0.4, 1.5, 0.7, -2.0]);
        let plan = RaisePlan::new(0.0, &State::hanging(), 1.0);
        let t = 0.3;
        let terms = Terms::new(&p, &s);
        let u = plan.inputs(&terms, t, &s);
        let q = terms.accel(u[0], u[1]);
        let [r, rd, rdd] = plan.reference(t);
        let a1 = rdd + 24.0 * (rd - s.th1d) + 144.0 * (r - s.th1);
        let ax = -6.0 * s.xd - 9.0 * s.x;
        assert!(
            (q[0] - ax).abs() < 1e-9 && (q[1] - a1).abs() < 1e-9,
            "{q:?}"
        );
    }
}
