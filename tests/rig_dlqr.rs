//! The discrete-time LQR of the rig-ready controller (docs/rig.md §1): at a
//! slow control rate the continuous design, held by a zero-order hold, is
//! unstable where the design for the sampled plant is not; at a fast rate
//! the two agree; the Riccati solution satisfies its equation.

use dipc::control::lqr::{dare, zoh};
use dipc::control::{Lqr, LqrWeights};
use dipc::model::{linear, Params};
use nalgebra::{DMatrix, SMatrix};

type M6 = SMatrix<f64, 6, 6>;

/// The largest |eigenvalue| of a square matrix.
fn spectral_radius(m: &DMatrix<f64>) -> f64 {
    m.clone()
        .complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max)
}

/// The sampled closed loop A_d − B_d K of gain `k` at period `t`.
fn sampled_loop(p: &Params, k: &SMatrix<f64, 2, 6>, t: f64) -> DMatrix<f64> {
    let lin = linear::upright(p).unwrap();
    let (ad, bd) = zoh(&lin.a, &lin.b, t);
    let m: M6 = ad - bd * k;
    DMatrix::from_fn(6, 6, |i, j| m[(i, j)])
}

#[test]
fn at_a_slow_rate_only_the_discrete_design_stabilises_the_sampled_plant() {
    let p = Params::paper();
    let w = LqrWeights::default();
    let continuous = Lqr::design(&p, &w).unwrap();
    // 50 Hz: the slowest the control_rate row offers (at 60 Hz both are
    // stable, ρ = 0.984 and 0.982).
    {
        let rate = 50.0;
        let t = 1.0 / rate;
        let discrete = Lqr::design_sampled(&p, &w, t, None).unwrap();
        let rho_c = spectral_radius(&sampled_loop(&p, &continuous.k, t));
        let rho_d = spectral_radius(&sampled_loop(&p, &discrete.k, t));
        eprintln!("{rate} Hz: continuous ρ = {rho_c}, discrete ρ = {rho_d}");
        assert!(
            rho_c > 1.0,
            "{rate} Hz: the continuous gain held is unstable, ρ = {rho_c}"
        );
        assert!(
            rho_d < 1.0,
            "{rate} Hz: the discrete design is stable, ρ = {rho_d}"
        );
    }
}

#[test]
fn at_a_fast_rate_the_discrete_gain_tends_to_the_continuous_one() {
    let p = Params::paper();
    let w = LqrWeights::default();
    let kc = Lqr::design(&p, &w).unwrap().k;
    let mut last = f64::INFINITY;
    for rate in [1e3, 1e4, 1e5] {
        let kd = Lqr::design_sampled(&p, &w, 1.0 / rate, None).unwrap().k;
        let rel = (kd - kc).abs().max() / kc.abs().max();
        eprintln!("{rate} Hz: max |K_d − K_c| / max |K_c| = {rel:e}");
        // The difference is O(T): ten times the rate, a tenth of it.
        assert!(rel < last / 5.0, "{rate} Hz: {rel} after {last}");
        last = rel;
    }
    assert!(last < 1e-3, "{last}");
}

#[test]
fn the_riccati_solution_solves_its_equation() {
    let p = Params::paper();
    let lin = linear::upright(&p).unwrap();
    let (ad, bd) = zoh(&lin.a, &lin.b, 1e-3);
    let a = DMatrix::from_fn(6, 6, |i, j| ad[(i, j)]);
    let b = DMatrix::from_fn(6, 2, |i, j| bd[(i, j)]);
    let w = LqrWeights::default();
    let q = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&w.q));
    let r = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&w.r));
    let x = dare(&a, &b, &q, &r).unwrap();
    let bt_x = b.transpose() * &x;
    let gain = (&r + &bt_x * &b).try_inverse().unwrap() * &bt_x * &a;
    let residual = a.transpose() * &x * &a - a.transpose() * &x * &b * &gain + &q - &x;
    let rel = residual.abs().max() / x.abs().max();
    assert!(rel < 1e-9, "relative residual {rel:e}");
    // B_d against a fine Riemann sum of e^{Aτ} B over [0, T].
    let (ad_half, _) = zoh(&lin.a, &lin.b, 5e-4);
    assert!(
        (ad_half * ad_half - ad).abs().max() < 1e-12,
        "e^{{AT}} = (e^{{AT/2}})²"
    );
    let n = 2000;
    let h = 1e-3 / n as f64;
    let mut sum = SMatrix::<f64, 6, 2>::zeros();
    for i in 0..n {
        let (e, _) = zoh(&lin.a, &lin.b, (i as f64 + 0.5) * h);
        sum += e * lin.b * h;
    }
    assert!(
        (sum - bd).abs().max() < 1e-9 * bd.abs().max().max(1.0),
        "{}",
        (sum - bd).abs().max()
    );
}

#[test]
fn integral_action_keeps_the_sampled_loop_stable_and_pulls_towards_the_origin() {
    let p = Params::paper();
    let w = LqrWeights::default();
    let t = 1e-3;
    let lqr = Lqr::design_sampled(&p, &w, t, Some(1000.0)).unwrap();
    assert!(lqr.ki[0] != 0.0);
    let lin = linear::upright(&p).unwrap();
    let (ad, bd) = zoh(&lin.a, &lin.b, t);
    // The augmented loop [e; z]: z ← z + T·x.
    let mut m = DMatrix::<f64>::zeros(7, 7);
    let cl = ad - bd * lqr.k;
    for i in 0..6 {
        for j in 0..6 {
            m[(i, j)] = cl[(i, j)];
        }
        m[(i, 6)] = -(bd[(i, 0)] * lqr.ki[0] + bd[(i, 1)] * lqr.ki[1]);
    }
    m[(6, 0)] = t;
    m[(6, 6)] = 1.0;
    let rho = spectral_radius(&m);
    assert!(rho < 1.0, "ρ = {rho}");
    // Without the integrator's feedback, the same z is a pure integrator.
    let mut open = m.clone();
    for i in 0..6 {
        open[(i, 6)] = 0.0;
    }
    assert!(spectral_radius(&open) >= 1.0 - 1e-12);
}
