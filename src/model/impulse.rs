//! The link force F and the impulse-momentum predictions of Section III.
//!
//! Departure from the print: eq. (7) has d2·(θ̇1 + θ̇2)·C2 where the
//! derivation gives d2·(θ̈1 + θ̈2)·C2 (docs/design.md §3 item 3); eq. (8) is right.
//! Eq. (22) is only a lower bound; [`maneuver_gain`] is the impulse model's
//! value (item 5).

use super::{Params, State, Trig};

/// Link 2's inertia about joint 2, I2 + m2·d2².
#[inline]
fn j2(p: &Params) -> f64 {
    p.i2 + p.m2 * p.d2 * p.d2
}

/// F, eq. (7) corrected: the component of the force of link 1 on link 2,
/// at joint 2, along joint 2's direction of motion (−S1, C1). `qdd` is
/// (ẍ, θ̈1, θ̈2). With ẍ = 0 this is eq. (8).
pub fn link_force(p: &Params, s: &State, qdd: &[f64; 3]) -> f64 {
    let t = Trig::new(s.th1, s.th2);
    let w12 = s.th1d + s.th2d;
    p.m2 * (-qdd[0] * t.s1 + p.l1 * qdd[1] + p.g * t.c1 + p.d2 * (qdd[1] + qdd[2]) * t.c2
        - p.d2 * w12 * w12 * t.s2)
}

/// θ̇2⁺, eq. (17): link 2's relative angular velocity just after link 1 is
/// stopped instantly (cart held), from angular momentum about joint 2.
pub fn theta2d_after_stop(p: &Params, s: &State) -> f64 {
    let c2 = libm::cos(s.th2);
    s.th2d + (1.0 + p.m2 * p.l1 * p.d2 * c2 / j2(p)) * s.th1d
}

/// ΔE2 of stopping link 1 instantly, eq. (19). Never positive; this is the
/// energy a brake would lose now.
pub fn stop_energy_change(p: &Params, s: &State) -> f64 {
    let c2 = libm::cos(s.th2);
    0.5 * p.m2 * p.l1 * p.l1 * (p.m2 * p.d2 * p.d2 * c2 * c2 / j2(p) - 1.0) * s.th1d * s.th1d
}

/// Net ΔE2 of a Case I rest-to-rest maneuver reaching θ̇1⁻ before an
/// instant stop, by the impulse model: ½ m2 l1² (θ̇1⁻)² (k1 + m2 d2² C2² / J2),
/// with C2 taken at the stop.
pub fn maneuver_gain(p: &Params, s: &State, k1: f64) -> f64 {
    let c2 = libm::cos(s.th2);
    0.5 * p.m2 * p.l1 * p.l1 * s.th1d * s.th1d * (k1 + p.m2 * p.d2 * p.d2 * c2 * c2 / j2(p))
}

/// The paper's eq. (22): the lower bound ½ k1 m2 l1² (θ̇1⁻)².
pub fn maneuver_gain_bound(p: &Params, s: &State, k1: f64) -> f64 {
    0.5 * k1 * p.m2 * p.l1 * p.l1 * s.th1d * s.th1d
}

/// E2 after an instant stop of link 1 from state `s`: E2 − |ΔE2|, the test
/// quantity of Section III ("(a) minus (b)").
pub fn e2_after_stop(p: &Params, s: &State) -> f64 {
    super::energy::e2(p, s) + stop_energy_change(p, s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stopping_never_gains_energy() {
        let p = Params::paper();
        for i in 0..100 {
            let s = State::from_array([0.0, 0.0, 1.5, 0.1 * i as f64 - 5.0, 0.13 * i as f64, 2.0]);
            assert!(stop_energy_change(&p, &s) <= 0.0);
            assert!(maneuver_gain(&p, &s, 1.0) >= maneuver_gain_bound(&p, &s, 1.0));
        }
    }

    #[test]
    fn stop_loss_matches_kinetic_energies_before_and_after() {
        // Eq. (18) evaluated directly from the velocities, against eq. (19).
        let p = Params::paper();
        let s = State::from_array([0.0, 0.0, 1.4, 2.3, -0.7, -1.1]);
        let t = Trig::new(s.th1, s.th2);
        let [vx, vy] = super::super::kinematics::com2_velocity(&p, &s, &t);
        let w = s.th1d + s.th2d;
        let before = 0.5 * p.i2 * w * w + 0.5 * p.m2 * (vx * vx + vy * vy);
        let after = 0.5 * j2(&p) * theta2d_after_stop(&p, &s).powi(2);
        assert!((after - before - stop_energy_change(&p, &s)).abs() < 1e-14);
    }
}
