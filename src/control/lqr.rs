//! Linear-quadratic regulator about the upright. The gain comes from the
//! continuous algebraic Riccati equation AᵀP + PA − PBR⁻¹BᵀP + Q = 0,
//! solved in pure Rust (LAPACK is not available in wasm): the matrix sign
//! function of the Hamiltonian gives P, then Newton–Kleinman steps polish it
//! to the rounding level.

use nalgebra::{DMatrix, SMatrix, SVector};

use super::{Law, Output};
use crate::model::{linear, Params, State};

/// Every method balances with the LQR: the caption of its balancing mode.
pub const CAPTION: &str = "LQR: balancing upright (drag a body or Push to disturb it)";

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
    /// exp((A − BK)·PREDICT_DT): predicts where a catch takes the cart
    /// (for a sampled design, (A_d − B_d K)ⁿ with n·T ≈ PREDICT_DT).
    phi: M6,
    /// Gain on the cart's integrated position ∫x dt (N and N·m per m·s):
    /// u = −K e − ki·z. Zero without integral action.
    pub ki: [f64; 2],
    /// The sample period the gain was designed for (zero-order hold);
    /// `None`: designed for the continuous plant.
    pub period: Option<f64>,
}

/// What the balancing LQR is designed for: the continuous plant (the
/// paper), or the plant sampled at `period` behind a zero-order hold,
/// optionally with integral action on the cart position.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Design {
    /// Sample period T (s) of a discrete design; `None`: continuous.
    pub period: Option<f64>,
    /// Weight on z = ∫x dt in the discrete design's Q (needs `period`).
    pub integral: Option<f64>,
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

/// The zero-order-hold discretisation of ṡ = A s + B u over T: A_d = e^{AT},
/// B_d = ∫₀ᵀ e^{Aτ} dτ B, both read off exp([[A, B], [0, 0]]·T) (plain
/// arithmetic: the same on every target).
pub fn zoh(a: &M6, b: &SMatrix<f64, 6, 2>, period: f64) -> (M6, SMatrix<f64, 6, 2>) {
    let mut m = DMatrix::<f64>::zeros(8, 8);
    for i in 0..6 {
        for j in 0..6 {
            m[(i, j)] = a[(i, j)] * period;
        }
        m[(i, 6)] = b[(i, 0)] * period;
        m[(i, 7)] = b[(i, 1)] * period;
    }
    let e = expm_dyn(&m);
    (
        M6::from_fn(|i, j| e[(i, j)]),
        SMatrix::<f64, 6, 2>::from_fn(|i, j| e[(i, 6 + j)]),
    )
}

/// exp(M) for any square M: scaled by 2⁻ˢ until its norm is below ½,
/// a Taylor series to 16 terms, then s squarings.
fn expm_dyn(m: &DMatrix<f64>) -> DMatrix<f64> {
    let norm = m.abs().row_sum().max();
    let mut squarings = 0;
    let mut scale = 1.0;
    while norm * scale > 0.5 && squarings < 60 {
        scale *= 0.5;
        squarings += 1;
    }
    let a = m * scale;
    let n = m.nrows();
    let mut term = DMatrix::<f64>::identity(n, n);
    let mut sum = term.clone();
    for k in 1..=16 {
        term = term * &a / f64::from(k);
        sum += &term;
    }
    for _ in 0..squarings {
        sum = &sum * &sum;
    }
    sum
}

/// Solves the discrete algebraic Riccati equation
/// P = AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA + Q by the structure-preserving doubling
/// algorithm (Chu, Fan and Lin): A_{k+1} = A_k W⁻¹ A_k, G_{k+1} = G_k +
/// A_k W⁻¹ G_k A_kᵀ, H_{k+1} = H_k + A_kᵀ H_k W⁻¹ A_k with W = I + G_k H_k,
/// from A₀ = A, G₀ = BR⁻¹Bᵀ, H₀ = Q; H_k converges quadratically to P for a
/// stabilisable (A, B) and detectable (Q, A). `None` if a solve fails or it
/// does not converge in 60 doublings.
pub fn dare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    let id = DMatrix::<f64>::identity(n, n);
    let mut ak = a.clone();
    let mut gk = b * r.clone().try_inverse()? * b.transpose();
    let mut hk = q.clone();
    for _ in 0..60 {
        let w = (&id + &gk * &hk).lu();
        let wa = w.solve(&ak)?;
        let wg = w.solve(&gk)?;
        let h_next = &hk + ak.transpose() * &hk * &wa;
        let g_next = &gk + &ak * wg * ak.transpose();
        let a_next = &ak * wa;
        let delta = (&h_next - &hk).abs().sum();
        hk = (&h_next + h_next.transpose()) * 0.5;
        gk = (&g_next + g_next.transpose()) * 0.5;
        ak = a_next;
        if !hk.iter().all(|v| v.is_finite()) {
            return None;
        }
        if delta <= 1e-13 * hk.abs().sum() {
            return Some(hk);
        }
    }
    None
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

/// Weights no design can use: not finite, a state's negative (zero leaves
/// it free), an input's not positive (R must be invertible).
fn check_weights(weights: &LqrWeights) -> Result<(), LqrError> {
    let finite = weights.q.iter().chain(&weights.r).all(|v| v.is_finite());
    if !finite || weights.q.iter().any(|&v| v < 0.0) || weights.r.iter().any(|&v| v <= 0.0) {
        return Err(LqrError::BadWeights);
    }
    Ok(())
}

impl Lqr {
    /// The LQR for `params` and `weights` as `design` says: continuous
    /// ([`Lqr::design`]) or sampled ([`Lqr::design_sampled`]).
    pub fn design_for(
        params: &Params,
        weights: &LqrWeights,
        design: &Design,
    ) -> Result<Self, LqrError> {
        match design.period {
            None => Self::design(params, weights),
            Some(t) => Self::design_sampled(params, weights, t, design.integral),
        }
    }

    /// The LQR for the plant sampled every `period` seconds behind a
    /// zero-order hold: the exact discretisation (A_d, B_d) of the
    /// linearisation about the upright, and the gain of the discrete
    /// algebraic Riccati equation P = A_dᵀPA_d − A_dᵀPB_d(R + B_dᵀPB_d)⁻¹B_dᵀPA_d + Q.
    /// With `integral` the state is augmented with z = ∫x dt (z ← z + T·x
    /// per sample) weighted by it in Q, and [`Lqr::ki`] is its gain.
    pub fn design_sampled(
        params: &Params,
        weights: &LqrWeights,
        period: f64,
        integral: Option<f64>,
    ) -> Result<Self, LqrError> {
        check_weights(weights)?;
        if !(period.is_finite() && period > 0.0)
            || integral.is_some_and(|w| !(w.is_finite() && w > 0.0))
        {
            return Err(LqrError::BadWeights);
        }
        let lin = linear::upright(params).ok_or(LqrError::NoLinearisation)?;
        let (ad, bd) = zoh(&lin.a, &lin.b, period);
        let n = if integral.is_some() { 7 } else { 6 };
        let mut a = DMatrix::<f64>::zeros(n, n);
        let mut b = DMatrix::<f64>::zeros(n, 2);
        let mut q = DMatrix::<f64>::zeros(n, n);
        for i in 0..6 {
            for j in 0..6 {
                a[(i, j)] = ad[(i, j)];
            }
            b[(i, 0)] = bd[(i, 0)];
            b[(i, 1)] = bd[(i, 1)];
            q[(i, i)] = weights.q[i];
        }
        if let Some(w) = integral {
            a[(6, 0)] = period;
            a[(6, 6)] = 1.0;
            q[(6, 6)] = w;
        }
        let r = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&weights.r));
        let p = dare(&a, &b, &q, &r).ok_or(LqrError::NoConvergence)?;
        let gain = (&r + b.transpose() * &p * &b)
            .try_inverse()
            .ok_or(LqrError::NoConvergence)?
            * b.transpose()
            * &p
            * &a;
        if !gain.iter().chain(p.iter()).all(|v| v.is_finite()) {
            return Err(LqrError::NoConvergence);
        }
        let k = SMatrix::<f64, 2, 6>::from_fn(|i, j| gain[(i, j)]);
        let ki = if n == 7 {
            [gain[(0, 6)], gain[(1, 6)]]
        } else {
            [0.0; 2]
        };
        let step = ad - bd * k;
        let mut phi = M6::identity();
        for _ in 0..libm::round(PREDICT_DT / period).max(1.0) as usize {
            phi = step * phi;
        }
        Ok(Self {
            k,
            p: M6::from_fn(|i, j| p[(i, j)]),
            phi,
            ki,
            period: Some(period),
        })
    }

    /// The LQR about the upright for `params` with diagonal `weights`.
    pub fn design(params: &Params, weights: &LqrWeights) -> Result<Self, LqrError> {
        check_weights(weights)?;
        let lin = linear::upright(params).ok_or(LqrError::NoLinearisation)?;
        let q = M6::from_diagonal(&SVector::<f64, 6>::from(weights.q));
        let r = SMatrix::<f64, 2, 2>::from_diagonal(&SVector::<f64, 2>::from(weights.r));
        let p = care(&lin.a, &lin.b, &q, &r).ok_or(LqrError::NoConvergence)?;
        if !p.iter().all(|v| v.is_finite()) {
            return Err(LqrError::NoConvergence);
        }
        let k = r.try_inverse().ok_or(LqrError::BadWeights)? * lin.b.transpose() * p;
        let phi = expm(&((lin.a - lin.b * k) * PREDICT_DT));
        Ok(Self {
            k,
            p,
            phi,
            ki: [0.0; 2],
            period: None,
        })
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

    /// u = −K e − ki·z: with the integrated cart position z (m·s).
    pub fn output_integral(&self, s: &State, z: f64) -> Output {
        let mut out = self.output(s);
        out.u[0] -= self.ki[0] * z;
        out.u[1] -= self.ki[1] * z;
        out
    }

    /// u = −K e, e the upright error of `s` with angles wrapped (a full turn
    /// off counts as upright).
    pub fn output(&self, s: &State) -> Output {
        let u = -(self.k * SVector::<f64, 6>::from(s.upright_error()));
        Output {
            u: [u[0], u[1]],
            law: Law::LQR,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    /// e^{AT} and ∫₀ᵀ e^{Aτ} dτ B by RK4 on Φ' = AΦ, Γ' = ΦB (not the
    /// series of [`zoh`]).
    fn rk4_zoh(a: &M6, b: &SMatrix<f64, 6, 2>, period: f64) -> (M6, SMatrix<f64, 6, 2>) {
        let n = 4000;
        let h = period / f64::from(n);
        let (mut phi, mut gam) = (M6::identity(), SMatrix::<f64, 6, 2>::zeros());
        let f = |phi: &M6| (a * phi, phi * b);
        for _ in 0..n {
            let (k1, l1) = f(&phi);
            let (k2, l2) = f(&(phi + k1 * (h / 2.0)));
            let (k3, l3) = f(&(phi + k2 * (h / 2.0)));
            let (k4, l4) = f(&(phi + k3 * h));
            phi += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            gam += (l1 + l2 * 2.0 + l3 * 2.0 + l4) * (h / 6.0);
        }
        (phi, gam)
    }

    /// The discrete LQR gain by the Riccati recursion run to its fixed
    /// point (not the doubling of [`dare`]).
    fn recursion_gain(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
    ) -> DMatrix<f64> {
        let mut p = q.clone();
        for _ in 0..200_000 {
            let s = (r + b.transpose() * &p * b).try_inverse().unwrap();
            let next =
                q + a.transpose() * &p * a - a.transpose() * &p * b * s * b.transpose() * &p * a;
            let done = (&next - &p).abs().max() <= 1e-13 * next.abs().max();
            p = next;
            if done {
                break;
            }
        }
        (r + b.transpose() * &p * b).try_inverse().unwrap() * b.transpose() * &p * a
    }

    #[test]
    fn the_sampled_gain_is_the_discrete_riccati_gain_of_the_exact_discretisation() {
        let params = Params::paper();
        let w = LqrWeights::default();
        let lin = linear::upright(&params).unwrap();
        for (period, integral) in [(0.01, None), (0.01, Some(1e5)), (0.002, Some(1e3))] {
            let lqr = Lqr::design_sampled(&params, &w, period, integral).unwrap();
            let (ad, bd) = rk4_zoh(&lin.a, &lin.b, period);
            let n = if integral.is_some() { 7 } else { 6 };
            let mut a = DMatrix::<f64>::zeros(n, n);
            let mut b = DMatrix::<f64>::zeros(n, 2);
            let mut q = DMatrix::<f64>::zeros(n, n);
            for i in 0..6 {
                for j in 0..6 {
                    a[(i, j)] = ad[(i, j)];
                }
                b[(i, 0)] = bd[(i, 0)];
                b[(i, 1)] = bd[(i, 1)];
                q[(i, i)] = w.q[i];
            }
            if let Some(wz) = integral {
                // z ← z + T·x per sample.
                (a[(6, 0)], a[(6, 6)], q[(6, 6)]) = (period, 1.0, wz);
            }
            let r = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&w.r));
            let want = recursion_gain(&a, &b, &q, &r);
            let scale = want.abs().max();
            for i in 0..2 {
                for j in 0..6 {
                    let d = (lqr.k[(i, j)] - want[(i, j)]).abs();
                    assert!(
                        d <= 1e-7 * scale,
                        "T = {period}: K[{i},{j}] {} against {}",
                        lqr.k[(i, j)],
                        want[(i, j)]
                    );
                }
                let ki = if n == 7 { want[(i, 6)] } else { 0.0 };
                assert!(
                    (lqr.ki[i] - ki).abs() <= 1e-7 * scale,
                    "T = {period}: ki[{i}] {} against {ki}",
                    lqr.ki[i]
                );
            }
            // u = −K e − ki·z.
            let s = State::from_array([0.1, -0.2, FRAC_PI_2 + 0.05, 0.3, -0.04, 0.5]);
            let (u, uz) = (lqr.output(&s).u, lqr.output_integral(&s, 0.3).u);
            for i in 0..2 {
                let want = u[i] - lqr.ki[i] * 0.3;
                assert!(
                    (uz[i] - want).abs() <= 1e-12 * want.abs().max(1.0),
                    "T = {period}: u{} with z: {} against {want}",
                    i + 1,
                    uz[i]
                );
            }
            // The catch prediction steps the sampled closed loop.
            let step = ad - bd * lqr.k;
            let mut phi = M6::identity();
            for _ in 0..(PREDICT_DT / period).round() as usize {
                phi = step * phi;
            }
            assert!(
                (lqr.phi - phi).abs().max() <= 1e-9,
                "T = {period}: the prediction's transition"
            );
        }
    }

    #[test]
    fn weights_periods_and_integral_weights_outside_their_domain_are_refused() {
        let p = Params::paper();
        let with = |i: usize, v: f64| {
            let mut w = LqrWeights::default();
            if i < 6 {
                w.q[i] = v;
            } else {
                w.r[i - 6] = v;
            }
            w
        };
        let sampled = |w: &LqrWeights, period: f64, integral: Option<f64>| {
            Lqr::design_sampled(&p, w, period, integral).map(drop)
        };
        // A state's weight may be zero; an input's may not.
        for w in [with(3, 0.0), LqrWeights::default()] {
            assert!(Lqr::design(&p, &w).is_ok() && sampled(&w, 0.01, None).is_ok());
        }
        let bad = [
            with(1, -1e-3),
            with(0, f64::NAN),
            with(7, 0.0),
            with(6, -1.0),
            with(6, f64::INFINITY),
        ];
        for w in bad {
            assert_eq!(
                Lqr::design(&p, &w).unwrap_err(),
                LqrError::BadWeights,
                "{w:?}"
            );
            assert_eq!(sampled(&w, 0.01, None), Err(LqrError::BadWeights), "{w:?}");
        }
        let w = LqrWeights::default();
        for period in [0.0, -0.01, f64::NAN, f64::INFINITY] {
            assert_eq!(
                sampled(&w, period, None),
                Err(LqrError::BadWeights),
                "T = {period}"
            );
        }
        for wz in [0.0, -1.0, f64::NAN] {
            assert_eq!(
                sampled(&w, 0.01, Some(wz)),
                Err(LqrError::BadWeights),
                "wz = {wz}"
            );
        }
        assert!(sampled(&w, 0.01, Some(1e3)).is_ok());
    }

    #[test]
    fn the_zero_order_hold_is_the_flow_over_short_and_long_periods() {
        // Long periods make the series scale and square; short ones not.
        let lin = linear::upright(&Params::paper()).unwrap();
        for period in [0.001, 0.3, 2.0] {
            let (ad, bd) = zoh(&lin.a, &lin.b, period);
            let (want_a, want_b) = rk4_zoh(&lin.a, &lin.b, period);
            let err_a = (ad - want_a).abs().max() / want_a.abs().max();
            let err_b = (bd - want_b).abs().max() / want_b.abs().max();
            assert!(
                err_a < 1e-9 && err_b < 1e-9,
                "T = {period}: A_d off by {err_a:e}, B_d by {err_b:e}"
            );
        }
    }

    #[test]
    fn the_continuous_gain_is_r_inverse_b_transpose_p_of_the_care() {
        let params = Params::paper();
        let w = LqrWeights::default();
        let lin = linear::upright(&params).unwrap();
        let lqr = Lqr::design(&params, &w).unwrap();
        let q = M6::from_diagonal(&SVector::<f64, 6>::from(w.q));
        let r = SMatrix::<f64, 2, 2>::from_diagonal(&SVector::<f64, 2>::from(w.r));
        let p = lqr.p;
        let residual = lin.a.transpose() * p + p * lin.a
            - p * lin.b * r.try_inverse().unwrap() * lin.b.transpose() * p
            + q;
        assert!(
            residual.abs().max() <= 1e-8 * p.abs().max(),
            "CARE residual {}",
            residual.abs().max()
        );
        let k = r.try_inverse().unwrap() * lin.b.transpose() * p;
        assert!((lqr.k - k).abs().max() <= 1e-12 * k.abs().max());
        // Stabilising: the closed loop's eigenvalues in the left half-plane.
        let acl = lin.a - lin.b * lqr.k;
        assert!(acl.complex_eigenvalues().iter().all(|e| e.re < 0.0));
        // u = −K e on the wrapped upright error.
        let s = State::from_array([
            0.1,
            -0.2,
            std::f64::consts::FRAC_PI_2 + 0.05 + std::f64::consts::TAU,
            0.3,
            -0.04,
            0.5,
        ]);
        let e = SVector::<f64, 6>::from([0.1, -0.2, 0.05, 0.3, -0.04, 0.5]);
        let u = -(lqr.k * e);
        let out = lqr.output(&s).u;
        assert!(
            (out[0] - u[0]).abs() < 1e-12 && (out[1] - u[1]).abs() < 1e-12,
            "{out:?} against {u:?}"
        );
        let with_z = lqr.output_integral(&s, 0.0).u;
        assert_eq!(with_z, out, "no integral gain without integral action");
        // The catch prediction: the closed loop's flow over 20 ms, stepped
        // over 6 s, the cart's largest excursion on that grid.
        let flow = rk4_zoh(&acl, &SMatrix::<f64, 6, 2>::zeros(), PREDICT_DT).0;
        assert!(
            (lqr.phi - flow).abs().max() <= 1e-9,
            "the prediction's transition"
        );
        let mut e = SVector::<f64, 6>::from([0.1, -0.2, 0.05, 0.3, -0.04, 0.5]);
        let mut peak = 0.1f64;
        for _ in 0..300 {
            e = flow * e;
            peak = peak.max(e[0].abs());
        }
        let travel = lqr.predicted_travel(&s);
        assert!(
            peak > 0.1 && (travel - peak).abs() <= 1e-9,
            "{travel} against {peak}"
        );
    }
}
