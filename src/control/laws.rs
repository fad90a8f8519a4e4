//! The paper's input laws as two linear constraints on (u1, u2), solved as a
//! 2×2 system. With q̈ = A⁻¹U + h (eq. 27), each constraint on (ẍ, θ̈1, θ̈2)
//! is a row c·u = r.
//!
//! - Case I (eq. 29–30): ẍ = −k2 ẋ (eq. 23) and eq. (21),
//!   d2(θ̈1+θ̈2)C2 − d2(θ̇1+θ̇2)²S2 + gC1 = k1 l1 θ̈1.
//! - Case II (eq. 32–33): ẍ = −k2 ẋ and θ̈1 = −k3 θ̇1 (eq. 31).
//!
//! The printed closed forms are kept for the tests that check them against
//! the solve; eq. (29)'s N4 divides by a12⁻¹, not a22⁻¹ (docs/design.md §3 item 4).

use crate::model::{Params, State, Terms};

/// Why a law could not be evaluated.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum LawError {
    /// Case I's two rows are nearly dependent (the value is the relative
    /// determinant); the swing-up holds with Case II instead.
    #[error("the Case I constraints are (nearly) dependent here (relative determinant {0:e}); holding instead")]
    Singular(f64),
}

/// Relative size below which a 2×2 system counts as singular.
const SINGULAR: f64 = 1e-9;

/// Solves [c00 c01; c10 c11] u = r, refusing nearly dependent rows.
fn solve2(c: [[f64; 2]; 2], r: [f64; 2]) -> Result<[f64; 2], LawError> {
    let det = c[0][0] * c[1][1] - c[0][1] * c[1][0];
    let scale = (c[0][0].abs() + c[0][1].abs()) * (c[1][0].abs() + c[1][1].abs());
    let rel = if scale > 0.0 { det.abs() / scale } else { 0.0 };
    if rel.is_nan() || rel <= SINGULAR || !det.is_finite() {
        return Err(LawError::Singular(rel));
    }
    Ok([
        (r[0] * c[1][1] - c[0][1] * r[1]) / det,
        (c[0][0] * r[1] - c[1][0] * r[0]) / det,
    ])
}

/// Row of the cart constraint ẍ = −k2 ẋ.
fn cart_row(t: &Terms, s: &State, k2: f64) -> ([f64; 2], f64) {
    ([t.ainv[0][0], t.ainv[0][1]], -k2 * s.xd - t.h[0])
}

/// Case I inputs (u1b, u2c): cart braked and held, link 1 driven so that
/// eq. (21) holds.
pub fn case1(p: &Params, t: &Terms, s: &State, k1: f64, k2: f64) -> Result<[f64; 2], LawError> {
    let m = &t.ainv;
    let tr = &t.trig;
    let dc = p.d2 * tr.c2;
    let kl = k1 * p.l1;
    let w12 = s.th1d + s.th2d;
    let row = [
        dc * (m[1][0] + m[2][0]) - kl * m[1][0],
        dc * (m[1][1] + m[2][1]) - kl * m[1][1],
    ];
    let rhs = p.d2 * w12 * w12 * tr.s2 - p.g * tr.c1 - dc * (t.h[1] + t.h[2]) + kl * t.h[1];
    let (cart, cart_rhs) = cart_row(t, s, k2);
    solve2([cart, row], [cart_rhs, rhs])
}

/// Case II inputs (u1b, u2b): cart and link 1 braked exponentially. The
/// system is the upper-left block of A⁻¹, positive definite: never singular.
pub fn case2(t: &Terms, s: &State, k2: f64, k3: f64) -> [f64; 2] {
    let m = &t.ainv;
    let (cart, cart_rhs) = cart_row(t, s, k2);
    let row = [m[1][0], m[1][1]];
    let rhs = -k3 * s.th1d - t.h[1];
    solve2([cart, row], [cart_rhs, rhs]).unwrap_or([0.0, 0.0])
}

/// Computed torque: imposes ẍ = ax and θ̈1 = a1 exactly (cart and link 1
/// fully actuated, link 2 passive). Used by the raise step.
pub fn computed_torque(t: &Terms, ax: f64, a1: f64) -> [f64; 2] {
    let m = &t.ainv;
    solve2(
        [[m[0][0], m[0][1]], [m[1][0], m[1][1]]],
        [ax - t.h[0], a1 - t.h[1]],
    )
    .unwrap_or([0.0, 0.0])
}

/// The printed closed forms, eq. (29)–(30) with N4 corrected, in the paper's
/// 1-based notation (a_ij⁻¹ = `ainv[i−1][j−1]`, h_i = `h[i−1]`).
pub fn case1_closed_form(p: &Params, t: &Terms, s: &State, k1: f64, k2: f64) -> [f64; 2] {
    let a = |i: usize, j: usize| t.ainv[i - 1][j - 1];
    let h = |i: usize| t.h[i - 1];
    let tr = &t.trig;
    let (d2c2, k1l1) = (p.d2 * tr.c2, k1 * p.l1);
    let w12 = s.th1d + s.th2d;
    let bracket = k1l1 * a(2, 2) - d2c2 * (a(2, 2) + a(2, 3));
    let n1 = d2c2 * (h(2) + h(3)) - p.d2 * w12 * w12 * tr.s2 + p.g * tr.c1 - k1l1 * h(2);
    let n2 = bracket * (k2 * s.xd + h(1)) / a(1, 2);
    let n3 = k1l1 * a(1, 2) - d2c2 * (a(1, 2) + a(1, 3));
    let n4 = -a(1, 1) / a(1, 2) * bracket;
    let u1 = (n1 + n2) / (n3 + n4);
    let u2 = -(k2 * s.xd + h(1) + a(1, 1) * u1) / a(1, 2);
    [u1, u2]
}

/// The printed closed forms of eq. (32)–(33).
pub fn case2_closed_form(t: &Terms, s: &State, k2: f64, k3: f64) -> [f64; 2] {
    let a = |i: usize, j: usize| t.ainv[i - 1][j - 1];
    let h = |i: usize| t.h[i - 1];
    let u1 = (-a(1, 2) * (k3 * s.th1d + h(2)) + a(2, 2) * (k2 * s.xd + h(1)))
        / (a(1, 2) * a(1, 2) - a(1, 1) * a(2, 2));
    let u2 = -(k2 * s.xd + h(1) + a(1, 1) * u1) / a(1, 2);
    [u1, u2]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [1 2; 2 4+ε]: det ε against the rows' sizes 3·(6 + ε).
    fn near(eps: f64) -> Result<[f64; 2], LawError> {
        solve2([[1.0, 2.0], [2.0, 4.0 + eps]], [1.0, 2.0])
    }

    #[test]
    fn the_solve_refuses_rows_dependent_to_one_part_in_a_billion() {
        let rel = |eps: f64| eps / (3.0 * (6.0 + eps));
        // Solution (1, 0) at any ε; refused once |det| / scale ≤ 1e-9.
        for eps in [1e-6, 1.01e-9 * 18.0] {
            let u = near(eps).unwrap();
            assert!((u[0] - 1.0).abs() < 1e-6 && u[1].abs() < 1e-6, "{u:?}");
        }
        for eps in [0.99e-9 * 18.0, 1e-12] {
            match near(eps) {
                Err(LawError::Singular(r)) => {
                    assert!(
                        (r - rel(eps)).abs() < 1e-3 * rel(eps),
                        "{r} against {}",
                        rel(eps)
                    )
                }
                other => panic!("ε {eps}: {other:?}"),
            }
        }
        // A zero row, a NaN: refused, never divided by.
        assert!(solve2([[0.0, 0.0], [1.0, 1.0]], [1.0, 1.0]).is_err());
        assert!(solve2([[f64::NAN, 1.0], [1.0, 1.0]], [1.0, 1.0]).is_err());
    }
}
