//! Noticing a hand from the controller's own measurements: a generalized
//! momentum observer (De Luca and Mattone, 2003) on the controller's model.
//! Along any motion ṗ = U − B − G + Ȧ q̇ + Q with p = A(q) q̇, so
//!
//! r = K_O · (p(t) − p(t₀) − ∫ (U − B − G + Ȧ q̇ + r) dt)
//!
//! obeys ṙ = K_O (Q − r): a first-order estimate of the external force Q,
//! from the measured state and the inputs sent, with no acceleration and
//! no knowledge of the perturbation. It is integrated between the
//! controller's updates (the ends of the solver's steps, or the samples of a
//! sampled controller) by the trapezoidal rule on the side of each update
//! where the inputs were: the inputs are smooth within a step and jump only
//! at a mode switch, which ends a step.
//!
//! The watch turns the estimate into a decision: a hand is on when the
//! force it implies stays above [`ON_FORCE`] for [`ON_TIME`]; it is off
//! again once it stays below [`OFF_FORCE`] for [`OFF_TIME`].

use crate::model::momentum::{momentum, momentum_rate};
use crate::model::{Params, State, Terms};

/// The observer's bandwidth K_O (1/s): the estimate follows a step of
/// force with a 50 ms time constant.
pub const BANDWIDTH: f64 = 20.0;
/// A hand is suspected above this force (N) at a body point, and …
pub const ON_FORCE: f64 = 1.5;
/// … confirmed once the suspicion lasted this long (s): a push of the size
/// LQR absorbs (≤ 0.5 N·s over 50 ms) passes before it.
pub const ON_TIME: f64 = 0.12;
/// The hand is gone once the force stays below this (N) …
pub const OFF_FORCE: f64 = 0.6;
/// … for this long (s).
pub const OFF_TIME: f64 = 0.4;

/// The momentum observer's running state.
#[derive(Clone, Debug, PartialEq)]
pub struct Observer {
    /// p at the first update.
    p0: [f64; 3],
    /// ∫ (known rate + r) dt since then.
    integral: [f64; 3],
    /// The estimate of the external generalized force (N, N·m, N·m).
    r: [f64; 3],
    /// Time, known rate and inputs in force from the last update on.
    last: Option<(f64, [f64; 3], [f64; 2])>,
}

impl Default for Observer {
    fn default() -> Self {
        Self {
            p0: [0.0; 3],
            integral: [0.0; 3],
            r: [0.0; 3],
            last: None,
        }
    }
}

impl Observer {
    /// The external generalized force estimated now (N, N·m, N·m).
    pub fn estimate(&self) -> [f64; 3] {
        self.r
    }

    /// Advances to (t, s): `before` are the inputs that drove the motion up
    /// to t (`None`: those recorded at the last update, held since).
    pub fn advance(&mut self, terms: &Terms, t: f64, before: Option<[f64; 2]>) {
        let p = momentum(terms);
        let Some((t0, rate0, held)) = self.last else {
            self.p0 = p;
            return;
        };
        let rate1 = momentum_rate(terms, before.unwrap_or(held));
        let h = t - t0;
        for i in 0..3 {
            self.integral[i] += 0.5 * h * (rate0[i] + rate1[i]) + h * self.r[i];
            self.r[i] = BANDWIDTH * (p[i] - self.p0[i] - self.integral[i]);
        }
    }

    /// Records the inputs in force from (t, s) on, `after` any switch at t.
    pub fn inputs_from(&mut self, terms: &Terms, t: f64, after: [f64; 2]) {
        self.last = Some((t, momentum_rate(terms, after), after));
    }
}

/// The force (N) at a body point that would explain the estimate `r`: the
/// largest of the cart's |r_x| and the joints' torques over their levers.
pub fn hand_force(p: &Params, r: [f64; 3]) -> f64 {
    r[0].abs().max(r[1].abs() / p.l1).max(r[2].abs() / p.l2)
}

/// Whether a hand is on, with hysteresis in force and time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Watch {
    /// A hand is on.
    pub held: bool,
    /// Since when the force is on the other side of its threshold.
    since: Option<f64>,
}

impl Watch {
    /// Takes the force at `t`; true if the decision changed.
    pub fn update(&mut self, t: f64, force: f64) -> bool {
        let crossing = if self.held {
            force < OFF_FORCE
        } else {
            force > ON_FORCE
        };
        if !crossing {
            self.since = None;
            return false;
        }
        let since = *self.since.get_or_insert(t);
        let wait = if self.held { OFF_TIME } else { ON_TIME };
        if t - since >= wait {
            self.held = !self.held;
            self.since = None;
            return true;
        }
        false
    }
}

/// What the controller does while a hand holds the pendulum: it stops
/// fighting. Cart and link 1 are held softly where they were when the hand
/// was noticed (a critically damped second-order pull, computed torque on
/// the model), so the hand can move them; link 2 is left to the hand.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Yield {
    /// Where the cart and link 1 are held (m, rad).
    pub x: f64,
    /// Link 1's held angle (rad).
    pub th1: f64,
}

/// Natural frequency (rad/s) of the soft hold on the cart and on link 1.
const YIELD_OMEGA: f64 = 4.0;

impl Yield {
    /// Holds where `s` is.
    pub fn at(s: &State) -> Self {
        Self { x: s.x, th1: s.th1 }
    }

    /// The inputs of the soft hold at `s`.
    pub fn inputs(&self, terms: &Terms, s: &State) -> [f64; 2] {
        let (w, z) = (YIELD_OMEGA, 2.0 * YIELD_OMEGA);
        let ax = -w * w * (s.x - self.x) - z * s.xd;
        let a1 = -w * w * crate::model::wrap_pi(s.th1 - self.th1) - z * s.th1d;
        super::laws::computed_torque(terms, ax, a1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_watch_needs_time_on_both_sides() {
        let mut w = Watch::default();
        assert!(!w.update(0.0, 5.0));
        assert!(!w.update(0.1, 5.0));
        assert!(!w.update(0.11, 0.0), "a short pulse is not a hand");
        assert!(!w.update(0.2, 5.0));
        assert!(w.update(0.2 + ON_TIME, 5.0) && w.held);
        assert!(!w.update(1.0, 1.0), "between the thresholds: still held");
        assert!(!w.update(1.1, 0.1));
        assert!(w.update(1.1 + OFF_TIME, 0.1) && !w.held);
    }
}
