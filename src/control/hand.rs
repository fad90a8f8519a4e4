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
//! force it implies stays above [`ON_FORCE`] (or the rig's noise floor) for
//! [`ON_TIME`] ([`ON_TIME_LQR`] while LQR balances: LQR answers a push
//! itself, and a push's estimate decays with 1/K_O = 50 ms); it is off again
//! once it stays below [`OFF_FORCE`] for [`OFF_TIME`].

use crate::model::dynamics::mass_matrix;
use crate::model::momentum::{momentum, momentum_rate};
use crate::model::{Params, State, Terms, Trig};

/// What to watch while a hand holds the pendulum.
pub const HELD_CAPTION: &str =
    "held: a hand holds the pendulum; the controller yields (no pumping) until it lets go";

/// The noise floor (N) of a rig whose inputs carry noise of σ (N, N·m) and
/// whose sensors see velocities with noise of σ (m/s, rad/s): what the
/// estimate reads without a hand, about three σ of each.
pub fn noise_floor(p: &Params, input_sigma: [f64; 2], velocity_sigma: [f64; 3]) -> f64 {
    let inputs = input_sigma[0].max(input_sigma[1] / p.l1);
    // r = K_O·(A q̇ − …): velocity noise enters through the mass matrix's
    // diagonal, taken where it is largest (link 2 in line with link 1).
    let a = mass_matrix(p, &Trig::new(0.0, 0.0));
    let levers = [1.0, p.l1, p.l2];
    let sensors = (0..3)
        .map(|i| BANDWIDTH * a[i][i] * velocity_sigma[i] / levers[i])
        .fold(0.0, f64::max);
    3.0 * (inputs + sensors)
}

/// The observer's bandwidth K_O (1/s): the estimate follows a step of
/// force with a 50 ms time constant.
pub const BANDWIDTH: f64 = 20.0;
/// A hand is suspected above this force (N) at a body point, and …
pub const ON_FORCE: f64 = 1.5;
/// … confirmed once the suspicion lasted this long (s): a push of the size
/// LQR absorbs (≤ 0.5 N·s over 50 ms) passes before it.
pub const ON_TIME: f64 = 0.12;
/// While LQR balances, a hand must push this long (s): a push of 8 N·s
/// on the cart (160 N over 50 ms) reads above 1.5 N for about 0.26 s.
pub const ON_TIME_LQR: f64 = 0.5;
/// The hand is gone once the force stays below this (N) …
pub const OFF_FORCE: f64 = 0.6;
/// … for this long (s).
pub const OFF_TIME: f64 = 0.25;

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
    /// What the rig's own noise reads as (N): thresholds sit above it.
    pub floor: f64,
}

impl Watch {
    /// Takes the force at `t` (`patient`: wait [`ON_TIME_LQR`] before
    /// deciding on a hand); true if the decision changed.
    pub fn update(&mut self, t: f64, force: f64, patient: bool) -> bool {
        let crossing = if self.held {
            force < OFF_FORCE + self.floor
        } else {
            force > ON_FORCE + self.floor
        };
        if !crossing {
            self.since = None;
            return false;
        }
        let since = *self.since.get_or_insert(t);
        let wait = match (self.held, patient) {
            (true, _) => OFF_TIME,
            (false, true) => ON_TIME_LQR,
            (false, false) => ON_TIME,
        };
        if t - since >= wait {
            self.held = !self.held;
            self.since = None;
            return true;
        }
        false
    }
}

/// What the controller does while a hand holds the pendulum: it stops
/// fighting. Cart and link 1 are held by springs and dampers towards where
/// they were when the hand was noticed, and nothing else: a passive law
/// (no model, no gravity compensation, link 2 not fed back), so the energy
/// of plant, springs and hand can only fall while the hand holds still —
/// link 2 cannot be pumped — and the hand can move the cart and link 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Yield {
    /// Where the cart is held (m).
    pub x: f64,
    /// Where link 1 is held (rad).
    pub th1: f64,
}

/// The cart's spring (N/m) and damper (N·s/m): about 4 rad/s with the
/// whole pendulum on it, critically damped; the hand's 30 N/m moves it.
const CART_SPRING: [f64; 2] = [20.0, 10.0];
/// Link 1's spring (N·m/rad) and damper (N·m·s/rad): gravity's 1.2 N·m at
/// most sags it by 0.06 rad.
const LINK1_SPRING: [f64; 2] = [20.0, 1.5];

impl Yield {
    /// Holds where `s` is.
    pub fn at(s: &State) -> Self {
        Self { x: s.x, th1: s.th1 }
    }

    /// The inputs at `s`.
    pub fn inputs(&self, s: &State) -> [f64; 2] {
        let [kx, dx] = CART_SPRING;
        let [k1, d1] = LINK1_SPRING;
        [
            -kx * (s.x - self.x) - dx * s.xd,
            -k1 * crate::model::wrap_pi(s.th1 - self.th1) - d1 * s.th1d,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yielding_is_two_springs_and_dampers_and_the_force_a_lever_rule() {
        // The cart on 20 N/m and 10 N·s/m, link 1 on 20 N·m/rad and 1.5
        // N·m·s/rad, towards where they were; link 2 not fed back.
        let y = Yield::at(&State::from_array([0.1, 0.0, 1.0, 0.0, 0.3, 0.0]));
        let s = State::from_array([
            0.15,
            -0.2,
            1.0 - 0.04 + std::f64::consts::TAU,
            0.5,
            -2.0,
            7.0,
        ]);
        let u = y.inputs(&s);
        let want = [-20.0 * 0.05 - 10.0 * -0.2, -20.0 * -0.04 - 1.5 * 0.5];
        assert!(
            (u[0] - want[0]).abs() < 1e-12 && (u[1] - want[1]).abs() < 1e-12,
            "{u:?} against {want:?}"
        );
        // The force at a body point: the cart's, or a joint's torque over its lever.
        let p = Params::paper();
        assert_eq!(hand_force(&p, [-2.0, 0.0, 0.0]), 2.0);
        assert!((hand_force(&p, [0.1, 3.0 * p.l1, 0.0]) - 3.0).abs() < 1e-12);
        assert!((hand_force(&p, [0.1, 0.0, -4.0 * p.l2]) - 4.0).abs() < 1e-12);
    }

    #[test]
    fn the_noise_floor_is_three_sigma_of_each_channel_through_its_inertia() {
        // Each channel alone: an input's σ over its lever, or K_O times a
        // velocity's σ times the momentum a unit of that velocity carries
        // (link 2 riding in line on link 1, where that is largest), over
        // its lever; three of that.
        let p = Params::paper();
        let k = BANDWIDTH;
        let j2 = p.i2 + p.m2 * p.d2 * p.d2;
        let link1 = p.i1 + p.m1 * p.d1 * p.d1 + j2 + p.m2 * (p.l1 * p.l1 + 2.0 * p.l1 * p.d2);
        let cases = [
            ([0.2, 0.0], [0.0; 3], 0.2),
            ([0.0, 0.05], [0.0; 3], 0.05 / p.l1),
            ([0.0; 2], [0.01, 0.0, 0.0], k * (p.m0 + p.m1 + p.m2) * 0.01),
            ([0.0; 2], [0.0, 0.02, 0.0], k * link1 * 0.02 / p.l1),
            ([0.0; 2], [0.0, 0.0, 0.03], k * j2 * 0.03 / p.l2),
        ];
        for (inputs, velocities, one) in cases {
            let got = noise_floor(&p, inputs, velocities);
            assert!(
                (got - 3.0 * one).abs() < 1e-12 * one.max(1.0),
                "{inputs:?} {velocities:?}: {got} against {}",
                3.0 * one
            );
        }
        // The largest input and the largest sensor channel, added.
        let both = noise_floor(&p, [0.2, 0.05], [0.01, 0.0, 0.03]);
        let want = 3.0
            * (0.2f64.max(0.05 / p.l1)
                + (k * (p.m0 + p.m1 + p.m2) * 0.01).max(k * j2 * 0.03 / p.l2));
        assert!((both - want).abs() < 1e-12, "{both} against {want}");
    }

    #[test]
    fn the_watch_counts_a_threshold_itself_as_not_crossed() {
        // Exactly at 1.5 N: no suspicion; exactly at 0.6 N while held: not gone.
        let mut w = Watch::default();
        assert!(!w.update(0.0, ON_FORCE, false) && !w.update(1.0, ON_FORCE, false));
        assert!(!w.held);
        let mut w = Watch {
            held: true,
            ..Watch::default()
        };
        assert!(!w.update(0.0, OFF_FORCE, false) && !w.update(1.0, OFF_FORCE, false));
        assert!(w.held);
        // Held on a rig whose noise reads 10 N: gone below 10.6 N, not 9.4 N.
        let mut w = Watch {
            held: true,
            floor: 10.0,
            ..Watch::default()
        };
        assert!(!w.update(0.0, 10.3, false));
        assert!(w.update(OFF_TIME, 10.3, false) && !w.held);
    }

    #[test]
    fn the_watch_needs_time_on_both_sides() {
        let mut w = Watch::default();
        assert!(!w.update(0.0, 5.0, false));
        assert!(!w.update(0.1, 5.0, false));
        assert!(!w.update(0.11, 0.0, false), "a short pulse is not a hand");
        assert!(!w.update(0.25, 5.0, true));
        assert!(!w.update(0.25 + ON_TIME, 5.0, true), "LQR waits longer");
        assert!(w.update(0.25 + ON_TIME_LQR, 5.0, true) && w.held);
        assert!(!w.update(1.0, 1.0, false), "between the thresholds: held");
        assert!(!w.update(1.5, 0.1, false));
        assert!(w.update(1.5 + OFF_TIME, 0.1, false) && !w.held);
        // Above the rig's noise floor only.
        let mut w = Watch {
            floor: 10.0,
            ..Watch::default()
        };
        assert!(!w.update(0.0, 5.0, false) && !w.update(1.0, 5.0, false));
    }
}
