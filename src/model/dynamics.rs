//! Equations of motion A(q) q̈ + B(q, q̇) + G(q) = U, eq. (1)–(4).
//!
//! Departures from the printed equations (verified against the Lagrangian in
//! `tests/lagrangian.rs`): b1 uses (θ̇1 + θ̇2)² in its link-2 term, not θ̇2²
//! (docs/design.md §3 item 1). Everything is fixed-size 3×3 algebra with no
//! allocation, because this runs at every integrator stage.

use super::{ParamError, Params, State, Trig};

/// Mass matrix A(q), eq. (3)–(4). Symmetric positive definite.
#[inline]
pub fn mass_matrix(p: &Params, t: &Trig) -> [[f64; 3]; 3] {
    let j2 = p.i2 + p.m2 * p.d2 * p.d2;
    let a11 = p.m0 + p.m1 + p.m2;
    let a12 = -((p.m1 * p.d1 + p.m2 * p.l1) * t.s1 + p.m2 * p.d2 * t.s12);
    let a13 = -p.m2 * p.d2 * t.s12;
    let a22 = p.i1 + p.m1 * p.d1 * p.d1 + j2 + p.m2 * p.l1 * p.l1 + 2.0 * p.m2 * p.l1 * p.d2 * t.c2;
    let a23 = j2 + p.m2 * p.l1 * p.d2 * t.c2;
    [[a11, a12, a13], [a12, a22, a23], [a13, a23, j2]]
}

/// Coriolis and centrifugal terms B(q, q̇), eq. (4) with b1 corrected.
#[inline]
pub fn coriolis(p: &Params, t: &Trig, qd: &[f64; 3]) -> [f64; 3] {
    let (w1, w2) = (qd[1], qd[2]);
    let w12 = w1 + w2;
    let k = p.m2 * p.l1 * p.d2 * t.s2;
    [
        -(p.m1 * p.d1 + p.m2 * p.l1) * t.c1 * w1 * w1 - p.m2 * p.d2 * t.c12 * w12 * w12,
        -k * (2.0 * w1 + w2) * w2,
        k * w1 * w1,
    ]
}

/// Gravity terms G(q), eq. (4).
#[inline]
pub fn gravity(p: &Params, t: &Trig) -> [f64; 3] {
    let g3 = p.m2 * p.g * p.d2 * t.c12;
    [0.0, (p.m1 * p.d1 + p.m2 * p.l1) * p.g * t.c1 + g3, g3]
}

/// Speed (m/s) over which the cart's Coulomb friction turns from −c0 to
/// +c0 (a tanh): smooth for the adaptive solver, and within 1 % of ±c0
/// above 2.6 cm/s.
pub const COULOMB_SPEED: f64 = 0.01;

/// Friction joins the velocity terms B: b0·ẋ + c0·tanh(ẋ/V_C) on the cart,
/// b1·θ̇1 and b2·θ̇2 on the joints. A friction that is zero adds nothing at
/// all (not even the sign of a zero), so frictionless runs keep their bits.
#[inline]
fn add_friction(p: &Params, s: &State, b: &mut [f64; 3]) {
    if p.b0 != 0.0 {
        b[0] += p.b0 * s.xd;
    }
    if p.c0 != 0.0 {
        b[0] += p.c0 * libm::tanh(s.xd / COULOMB_SPEED);
    }
    if p.b1 != 0.0 {
        b[1] += p.b1 * s.th1d;
    }
    if p.b2 != 0.0 {
        b[2] += p.b2 * s.th2d;
    }
}

/// Determinant of a 3×3 matrix, eq. (26).
#[inline]
pub fn det3(a: &[[f64; 3]; 3]) -> f64 {
    a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
        - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
        + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
}

impl Params {
    /// Checks every rule; the first one broken is returned.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.validate_fields()?;
        // Positive masses and inertias make A(q) positive definite in exact
        // arithmetic; guard the floating-point case of wildly disparate values
        // by the worst determinant over θ2 relative to the product of diagonals.
        let worst = [
            0.0,
            std::f64::consts::FRAC_PI_4,
            std::f64::consts::FRAC_PI_2,
        ]
        .iter()
        .flat_map(|&th1| [0.0, 1.0, 2.0, 3.0].map(move |th2| (th1, th2)))
        .map(|(th1, th2)| {
            let a = mass_matrix(self, &Trig::new(th1, th2));
            let det = det3(&a);
            det / (a[0][0] * a[1][1] * a[2][2])
        })
        .fold(f64::INFINITY, f64::min);
        if worst.is_nan() || worst <= 1e-12 {
            return Err(ParamError::NotPositiveDefinite(worst));
        }
        Ok(())
    }
}

/// Everything the plant and the controllers need at one state: A, A⁻¹, B, G
/// and h = −A⁻¹(B + G) of eq. (27)–(28), so that q̈ = A⁻¹ U + h. B also
/// holds the cart's viscous friction b0·ẋ (not in the paper). It keeps
/// the parameters and state it was computed for, so a controller with the
/// plant's model can reuse the plant's instead of recomputing it.
#[derive(Clone, Copy, Debug)]
pub struct Terms<'p> {
    /// The parameters these terms are for ([`Terms::is_for`] compares them).
    /// Borrowed: a copy would be a 112-byte `memory.copy` at every
    /// integrator stage, which V8 runs as a call (about 3× the cost of the
    /// inline moves it replaces; 2–3.5 % of a run in wasm).
    pub params: &'p Params,
    /// The state they were computed at.
    pub state: State,
    /// Sines and cosines of `state`, reused by the laws.
    pub trig: Trig,
    /// Mass matrix A(q), eq. (3)–(4).
    pub a: [[f64; 3]; 3],
    /// A⁻¹ (symmetric): the paper's a_ij⁻¹ of eq. (25).
    pub ainv: [[f64; 3]; 3],
    /// det A, eq. (26): the divisor of the adjugate (positive for validated
    /// parameters).
    pub det: f64,
    /// B(q, q̇), eq. (4) with b1 corrected, plus the cart friction b0·ẋ in `b[0]`.
    pub b: [f64; 3],
    /// Gravity terms G(q), eq. (4).
    pub g: [f64; 3],
    /// h = −A⁻¹(B + G): q̈ with no input, the offset every law's constraint
    /// row subtracts.
    pub h: [f64; 3],
}

impl<'p> Terms<'p> {
    /// The terms of `p` at `s`: computed once per integrator stage and handed
    /// to the controller, which would otherwise repeat the 3×3 algebra.
    #[inline]
    pub fn new(p: &'p Params, s: &State) -> Self {
        let trig = Trig::new(s.th1, s.th2);
        let a = mass_matrix(p, &trig);
        let mut b = coriolis(p, &trig, &s.qd());
        add_friction(p, s, &mut b);
        let g = gravity(p, &trig);
        // Symmetric adjugate, eq. (25).
        let c00 = a[1][1] * a[2][2] - a[1][2] * a[1][2];
        let c01 = -(a[0][1] * a[2][2] - a[0][2] * a[1][2]);
        let c02 = a[0][1] * a[1][2] - a[0][2] * a[1][1];
        let c11 = a[0][0] * a[2][2] - a[0][2] * a[0][2];
        let c12 = -(a[0][0] * a[1][2] - a[0][1] * a[0][2]);
        let c22 = a[0][0] * a[1][1] - a[0][1] * a[0][1];
        let det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
        let r = 1.0 / det;
        let ainv = [
            [c00 * r, c01 * r, c02 * r],
            [c01 * r, c11 * r, c12 * r],
            [c02 * r, c12 * r, c22 * r],
        ];
        let bg = [b[0] + g[0], b[1] + g[1], b[2] + g[2]];
        let h = [
            -(ainv[0][0] * bg[0] + ainv[0][1] * bg[1] + ainv[0][2] * bg[2]),
            -(ainv[1][0] * bg[0] + ainv[1][1] * bg[1] + ainv[1][2] * bg[2]),
            -(ainv[2][0] * bg[0] + ainv[2][1] * bg[1] + ainv[2][2] * bg[2]),
        ];
        Self {
            params: p,
            state: *s,
            trig,
            a,
            ainv,
            det,
            b,
            g,
            h,
        }
    }

    /// True if these are the terms of `p` at `s` (bit for bit).
    #[inline]
    pub fn is_for(&self, p: &Params, s: &State) -> bool {
        self.state == *s && (std::ptr::eq(self.params, p) || *self.params == *p)
    }

    /// q̈ for inputs U = (u1, u2, 0), eq. (27).
    #[inline]
    pub fn accel(&self, u1: f64, u2: f64) -> [f64; 3] {
        let m = &self.ainv;
        [
            m[0][0] * u1 + m[0][1] * u2 + self.h[0],
            m[1][0] * u1 + m[1][1] * u2 + self.h[1],
            m[2][0] * u1 + m[2][1] * u2 + self.h[2],
        ]
    }
}

/// ṡ from the terms at `t.state`, inputs `u` and external generalized
/// forces `d` (N on x, N·m on θ1 and θ2: a push or a drag by the user).
#[inline]
pub fn derivative(t: &Terms, u: [f64; 2], d: [f64; 3]) -> [f64; 6] {
    let s = &t.state;
    if d == [0.0; 3] {
        let q = t.accel(u[0], u[1]);
        return [s.xd, q[0], s.th1d, q[1], s.th2d, q[2]];
    }
    let mut q = t.accel(u[0] + d[0], u[1] + d[1]);
    if d[2] != 0.0 {
        let m = &t.ainv;
        q = [
            q[0] + m[0][2] * d[2],
            q[1] + m[1][2] * d[2],
            q[2] + m[2][2] * d[2],
        ];
    }
    [s.xd, q[0], s.th1d, q[1], s.th2d, q[2]]
}

/// Forward dynamics: ṡ for state `s` and inputs (u1 cart force N, u2 joint-1
/// torque N·m).
#[inline]
pub fn state_derivative(p: &Params, s: &State, u: [f64; 2]) -> [f64; 6] {
    derivative(&Terms::new(p, s), u, [0.0; 3])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_times_matrix_is_identity() {
        let p = Params::paper();
        for i in 0..50 {
            let s = State::from_array([0.1, 0.2, 0.3 * i as f64, 1.0, -0.2 * i as f64, -2.0]);
            let t = Terms::new(&p, &s);
            for r in 0..3 {
                for c in 0..3 {
                    let v: f64 = (0..3).map(|k| t.a[r][k] * t.ainv[k][c]).sum();
                    let want = if r == c { 1.0 } else { 0.0 };
                    assert!((v - want).abs() < 1e-12, "({r},{c}) = {v}");
                }
            }
            assert!((t.det - det3(&t.a)).abs() < 1e-12 * t.det.abs());
        }
    }

    #[test]
    fn equilibria_are_at_rest_without_input() {
        let p = Params::paper();
        for s in [State::upright(), State::hanging()] {
            let d = state_derivative(&p, &s, [0.0, 0.0]);
            assert!(d.iter().all(|v| v.abs() < 1e-12), "{d:?}");
        }
    }
}
