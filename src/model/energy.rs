//! Energies: link 2's total energy E2 (eq. 9–10), its target E2T, and the
//! whole system's kinetic + potential energy. Potential energy is zero at
//! the rail's height.

use super::{kinematics, Params, State, Trig};

/// The paper's printed E2T (J). It equals 0.1·9.81·0.627, not m2·g·(l1 + d2)
/// = 0.619992 J for the printed parameters (docs/design.md §3 item 6); offered as
/// an option, not used by default.
pub const E2T_PRINTED: f64 = 0.615087;

/// E2, eq. (9): link 2's kinetic energy plus its potential energy.
pub fn e2(p: &Params, s: &State) -> f64 {
    let t = Trig::new(s.th1, s.th2);
    let [vx, vy] = kinematics::com2_velocity(p, s, &t);
    let w = s.th1d + s.th2d;
    0.5 * p.i2 * w * w
        + 0.5 * p.m2 * (vx * vx + vy * vy)
        + p.m2 * p.g * (p.l1 * t.s1 + p.d2 * t.s12)
}

/// E2T: link 2's potential energy at the upright, m2·g·(l1 + d2).
pub fn e2_target(p: &Params) -> f64 {
    p.m2 * p.g * (p.l1 + p.d2)
}

/// Kinetic energy ½ q̇ᵀ A(q) q̇ of the whole system.
pub fn kinetic(p: &Params, s: &State) -> f64 {
    let a = super::dynamics::mass_matrix(p, &Trig::new(s.th1, s.th2));
    let qd = s.qd();
    let mut t = 0.0;
    for r in 0..3 {
        for c in 0..3 {
            t += qd[r] * a[r][c] * qd[c];
        }
    }
    0.5 * t
}

/// Potential energy of both links.
pub fn potential(p: &Params, s: &State) -> f64 {
    let t = Trig::new(s.th1, s.th2);
    p.g * ((p.m1 * p.d1 + p.m2 * p.l1) * t.s1 + p.m2 * p.d2 * t.s12)
}

/// Total mechanical energy; conserved when no input acts.
pub fn total(p: &Params, s: &State) -> f64 {
    kinetic(p, s) + potential(p, s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn e2_at_upright_rest_is_the_target() {
        let p = Params::paper();
        assert!((e2(&p, &State::upright()) - e2_target(&p)).abs() < 1e-15);
        assert!((e2_target(&p) - 0.619992).abs() < 5e-7);
    }

    #[test]
    fn potential_is_lowest_hanging_and_highest_upright() {
        let p = Params::paper();
        let top = potential(&p, &State::upright());
        let bottom = potential(&p, &State::hanging());
        assert!((top + bottom).abs() < 1e-12 && top > 0.0);
    }
}
