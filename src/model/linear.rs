//! Linearisation about the upright equilibrium (θ1 = π/2, θ2 = 0, at rest).
//!
//! At rest the velocity terms B are quadratic and drop out, except
//! friction, so δq̈ = −A*⁻¹ (∂G/∂q) δq − A*⁻¹ F δq̇ + A*⁻¹ E u with
//! E = [I₂; 0] and F = diag(b0 + c0/V_C, b1, b2).

use nalgebra::{Matrix3, SMatrix};

use super::{dynamics, Params, Trig};

/// The 6-state model ṡ = A s + B u about the upright, in the state order
/// [x, ẋ, θ1, θ̇1, θ2, θ̇2] and inputs [u1, u2].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linear {
    /// State matrix: ∂ṡ/∂s at the upright, at rest.
    pub a: SMatrix<f64, 6, 6>,
    /// Input matrix: ∂ṡ/∂u for u = [u1 (N), u2 (N·m)].
    pub b: SMatrix<f64, 6, 2>,
}

/// The linearisation about the upright. `None` only if A* is singular, which
/// validated parameters rule out.
pub fn upright(p: &Params) -> Option<Linear> {
    let t = Trig::new(std::f64::consts::FRAC_PI_2, 0.0);
    let m = Matrix3::from_fn(|r, c| dynamics::mass_matrix(p, &t)[r][c]);
    let minv = m.try_inverse()?;
    // ∂G/∂q at the top (S1 = 1, C1 = 0, S12 = 1).
    let k2 = p.m2 * p.g * p.d2;
    let dg = Matrix3::new(
        0.0,
        0.0,
        0.0, //
        0.0,
        -((p.m1 * p.d1 + p.m2 * p.l1) * p.g + k2),
        -k2, //
        0.0,
        -k2,
        -k2,
    );
    let stiff = -minv * dg;
    let mut a = SMatrix::<f64, 6, 6>::zeros();
    let mut b = SMatrix::<f64, 6, 2>::zeros();
    for i in 0..3 {
        a[(2 * i, 2 * i + 1)] = 1.0;
        for j in 0..3 {
            a[(2 * i + 1, 2 * j)] = stiff[(i, j)];
        }
        // Friction is the one velocity term linear at rest: F = diag(b0 +
        // c0/V_C, b1, b2) (the tanh's slope at ẋ = 0 for Coulomb).
        let damping = [p.b0 + p.c0 / super::dynamics::COULOMB_SPEED, p.b1, p.b2];
        for (j, f) in damping.iter().enumerate().filter(|(_, f)| **f != 0.0) {
            a[(2 * i + 1, 2 * j + 1)] = -minv[(i, j)] * f;
        }
        for j in 0..2 {
            b[(2 * i + 1, j)] = minv[(i, j)];
        }
    }
    Some(Linear { a, b })
}
