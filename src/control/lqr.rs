//! Linear-quadratic regulator about the upright. The gain comes from the
//! continuous algebraic Riccati equation AᵀP + PA − PBR⁻¹BᵀP + Q = 0,
//! solved in pure Rust (LAPACK is not available in wasm): the matrix sign
//! function of the Hamiltonian gives P, then Newton–Kleinman steps polish it
//! to the rounding level.

use nalgebra::{DMatrix, SMatrix, SVector};

use super::{Law, Output};
use crate::model::{linear, Params, State};

type M6 = SMatrix<f64, 6, 6>;
type M12 = SMatrix<f64, 12, 12>;

/// Diagonal LQR weights: Q on (x, ẋ, θ1, θ̇1, θ2, θ̇2), R on (u1, u2).
/// Defaults are the gain table's `q_*` and `r_*` rows.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LqrWeights {
    /// Diagonal of Q on the upright error (x, ẋ, θ1, θ̇1, θ2, θ̇2), each ≥ 0.
    pub q: [f64; 6],
    /// Diagonal of R on (u1, u2), each > 0: the gain needs R⁻¹.
    pub r: [f64; 2],
}

impl Default for LqrWeights {
    fn default() -> Self {
        super::Gains::default().lqr
    }
}

/// Why no gain could be computed.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum LqrError {
    /// A weight is NaN or infinite, a Q entry negative or an R entry ≤ 0.
    #[error("LQR weights must be finite, Q ≥ 0 and R > 0")]
    BadWeights,
    /// A* is singular at the upright: no linear model to design on
    /// (validated parameters rule this out).
    #[error("the linearisation about the upright is singular")]
    NoLinearisation,
    /// The sign iteration or a linear solve failed, or P is not finite.
    #[error("the Riccati solve did not converge (the pair (A, B) may not be stabilisable)")]
    NoConvergence,
}

/// The Riccati solution and the resulting gain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lqr {
    /// Feedback gain: u = −K e.
    pub k: SMatrix<f64, 2, 6>,
    /// The stabilising Riccati solution P.
    pub p: M6,
    /// The linear closed loop's transition over [`PREDICT_DT`],
    /// exp((A − BK)·PREDICT_DT): predicts where a catch takes the cart.
    phi: M6,
}

/// Time step (s) of the catch prediction: [`Lqr`] keeps the closed loop's
/// transition over one such step.
pub const PREDICT_DT: f64 = 0.02;
/// Horizon (s) of the catch prediction: how far ahead
/// [`Lqr::predicted_travel`] looks for the cart's largest excursion.
pub const PREDICT_HORIZON: f64 = 6.0;

/// exp(M) by a Taylor series after scaling by 2⁻⁸, then squaring: plain
/// arithmetic only, so the result is the same on every target.
fn expm(m: &M6) -> M6 {
    const SQUARINGS: i32 = 8;
    let a = m / f64::from(1 << SQUARINGS);
    let mut term = M6::identity();
    let mut sum = M6::identity();
    for k in 1..=12 {
        term = term * a / f64::from(k);
        sum += term;
    }
    for _ in 0..SQUARINGS {
        sum = sum * sum;
    }
    sum
}

/// Solves the CARE for (A, B, Q, R); `None` if the sign iteration or a
/// linear solve fails.
pub fn care(a: &M6, b: &SMatrix<f64, 6, 2>, q: &M6, r: &SMatrix<f64, 2, 2>) -> Option<M6> {
    let rinv = r.try_inverse()?;
    let g = b * rinv * b.transpose();
    let mut h = M12::zeros();
    h.view_mut((0, 0), (6, 6)).copy_from(a);
    h.view_mut((0, 6), (6, 6)).copy_from(&(-g));
    h.view_mut((6, 0), (6, 6)).copy_from(&(-q));
    h.view_mut((6, 6), (6, 6)).copy_from(&(-a.transpose()));
    // Newton iteration for sign(H) with determinant scaling.
    let mut z = h;
    let mut converged = false;
    for _ in 0..100 {
        let det = z.determinant().abs();
        if !(det.is_finite() && det > 0.0) {
            return None;
        }
        let c = libm::pow(det, -1.0 / 12.0);
        let zi = z.try_inverse()?;
        let next = (z * c + zi / c) * 0.5;
        let delta = (next - z).abs().sum();
        z = next;
        if delta <= 1e-13 * z.abs().sum() {
            converged = true;
            break;
        }
    }
    if !converged {
        return None;
    }
    // [W12; W22 + I] P = −[W11 + I; W21], in the least-squares sense.
    let mut m = SMatrix::<f64, 12, 6>::zeros();
    let mut n = SMatrix::<f64, 12, 6>::zeros();
    m.view_mut((0, 0), (6, 6))
        .copy_from(&z.fixed_view::<6, 6>(0, 6));
    m.view_mut((6, 0), (6, 6))
        .copy_from(&(z.fixed_view::<6, 6>(6, 6) + M6::identity()));
    n.view_mut((0, 0), (6, 6))
        .copy_from(&(z.fixed_view::<6, 6>(0, 0) + M6::identity()));
    n.view_mut((6, 0), (6, 6))
        .copy_from(&z.fixed_view::<6, 6>(6, 0));
    let mtm = m.transpose() * m;
    let mut p = -(mtm.try_inverse()? * m.transpose() * n);
    p = (p + p.transpose()) * 0.5;
    // Newton–Kleinman refinement: each step solves a Lyapunov equation.
    for _ in 0..3 {
        let k = rinv * b.transpose() * p;
        let acl = a - b * k;
        let rhs = -(q + k.transpose() * r * k);
        p = lyapunov(&acl, &rhs)?;
        p = (p + p.transpose()) * 0.5;
    }
    Some(p)
}

/// Solves Xᵀ P + P X = S for P by the Kronecker form (36×36 LU).
fn lyapunov(x: &M6, s: &M6) -> Option<M6> {
    let mut big = DMatrix::<f64>::zeros(36, 36);
    // vec(XᵀP + PX) = (I ⊗ Xᵀ + Xᵀ ⊗ I) vec(P), column-major vec.
    for i in 0..6 {
        for j in 0..6 {
            for k in 0..6 {
                // (XᵀP)_{ij} = Σ_k X_{ki} P_{kj}
                big[(i + 6 * j, k + 6 * j)] += x[(k, i)];
                // (PX)_{ij} = Σ_k P_{ik} X_{kj}
                big[(i + 6 * j, i + 6 * k)] += x[(k, j)];
            }
        }
    }
    let rhs = DMatrix::from_column_slice(36, 1, s.as_slice());
    let sol = big.lu().solve(&rhs)?;
    Some(M6::from_column_slice(sol.as_slice()))
}

impl Lqr {
    /// The LQR about the upright for `params` with diagonal `weights`.
    pub fn design(params: &Params, weights: &LqrWeights) -> Result<Self, LqrError> {
        let finite = weights.q.iter().chain(&weights.r).all(|v| v.is_finite());
        if !finite || weights.q.iter().any(|&v| v < 0.0) || weights.r.iter().any(|&v| v <= 0.0) {
            return Err(LqrError::BadWeights);
        }
        let lin = linear::upright(params).ok_or(LqrError::NoLinearisation)?;
        let q = M6::from_diagonal(&SVector::<f64, 6>::from(weights.q));
        let r = SMatrix::<f64, 2, 2>::from_diagonal(&SVector::<f64, 2>::from(weights.r));
        let p = care(&lin.a, &lin.b, &q, &r).ok_or(LqrError::NoConvergence)?;
        if !p.iter().all(|v| v.is_finite()) {
            return Err(LqrError::NoConvergence);
        }
        let k = r.try_inverse().ok_or(LqrError::BadWeights)? * lin.b.transpose() * p;
        let phi = expm(&((lin.a - lin.b * k) * PREDICT_DT));
        Ok(Self { k, p, phi })
    }

    /// The largest |x| (m) the linearised closed loop reaches from `s` over
    /// [`PREDICT_HORIZON`]: how far the cart travels if LQR catches now.
    pub fn predicted_travel(&self, s: &State) -> f64 {
        let mut e = SVector::<f64, 6>::from(s.upright_error());
        let mut peak = e[0].abs();
        for _ in 0..(PREDICT_HORIZON / PREDICT_DT) as usize {
            e = self.phi * e;
            peak = peak.max(e[0].abs());
        }
        peak
    }

    /// u = −K e, e the upright error of `s` with angles wrapped (a full turn
    /// off counts as upright).
    pub fn output(&self, s: &State) -> Output {
        let u = -(self.k * SVector::<f64, 6>::from(s.upright_error()));
        Output {
            u: [u[0], u[1]],
            law: Law::Lqr,
        }
    }
}
