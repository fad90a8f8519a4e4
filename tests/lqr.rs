//! LQR: the Riccati residual is small, P is symmetric positive definite,
//! the gain is K = R⁻¹BᵀP, the law is u = −K e, and the closed loop is
//! stable, for the paper's plant and for random valid plants and weights.

mod common;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use common::Rng;
use dipc::control::{Lqr, LqrError, LqrWeights};
use dipc::model::{linear, Params, State};
use nalgebra::{SMatrix, SVector};

fn check(p: &Params, w: &LqrWeights) {
    let lqr = Lqr::design(p, w).unwrap();
    let lin = linear::upright(p).unwrap();
    let q = SMatrix::<f64, 6, 6>::from_diagonal(&SVector::<f64, 6>::from(w.q));
    let r = SMatrix::<f64, 2, 2>::from_diagonal(&SVector::<f64, 2>::from(w.r));
    let pm = lqr.p;
    let res = lin.a.transpose() * pm + pm * lin.a
        - pm * lin.b * r.try_inverse().unwrap() * lin.b.transpose() * pm
        + q;
    let scale = (lin.a.transpose() * pm).norm() + q.norm();
    assert!(
        res.norm() < 1e-9 * scale,
        "Riccati residual {:e} (scale {scale:e})",
        res.norm()
    );
    assert!((pm - pm.transpose()).norm() < 1e-9 * pm.norm());
    let sym = nalgebra::SymmetricEigen::new(pm);
    assert!(
        sym.eigenvalues.iter().all(|&l| l > 0.0),
        "P ≻ 0: {:?}",
        sym.eigenvalues
    );
    // The optimal gain of the Riccati solution: K = R⁻¹BᵀP.
    let k = r.try_inverse().unwrap() * lin.b.transpose() * pm;
    assert!(
        (lqr.k - k).norm() <= 1e-12 * k.norm(),
        "K = {} but R⁻¹BᵀP = {k}",
        lqr.k
    );
    let acl = lin.a - lin.b * lqr.k;
    let evs = acl.complex_eigenvalues();
    assert_eq!(evs.len(), 6);
    for ev in evs.iter() {
        assert!(ev.re < 0.0, "closed-loop eigenvalue {ev}");
    }
    // The law applies that gain to the deviation from the upright (angles
    // wrapped: a turn more is the same upright).
    let s = State::from_array([0.03, -0.1, 1.6 + std::f64::consts::TAU, 0.2, -0.04, 0.3]);
    let e = SVector::<f64, 6>::from([
        0.03,
        -0.1,
        1.6 - std::f64::consts::FRAC_PI_2,
        0.2,
        -0.04,
        0.3,
    ]);
    let want = -(k * e);
    let u = lqr.output(&s).u;
    for i in 0..2 {
        assert!(
            (u[i] - want[i]).abs() <= 1e-9 * (1.0 + want[i].abs()),
            "u{} = {} vs −Ke = {}",
            i + 1,
            u[i],
            want[i]
        );
    }
}

/// A valid plant anywhere in a wide physical range: every mass, length,
/// inertia and g drawn on its own, centres of mass on their links.
fn random_plant(rng: &mut Rng) -> Params {
    let paper = Params::paper();
    let mut p = paper;
    p.m0 = paper.m0 * 10f64.powf(rng.range(-1.0, 1.0));
    p.m1 = paper.m1 * 10f64.powf(rng.range(-1.0, 1.0));
    p.m2 = paper.m2 * 10f64.powf(rng.range(-1.0, 1.0));
    p.l1 = paper.l1 * 10f64.powf(rng.range(-0.7, 0.7));
    p.l2 = paper.l2 * 10f64.powf(rng.range(-0.7, 0.7));
    p.d1 = p.l1 * rng.range(0.1, 1.0);
    p.d2 = p.l2 * rng.range(0.1, 1.0);
    // About the inertia of a uniform rod of that mass and length, ×/÷ 3.
    p.i1 = p.m1 * p.l1 * p.l1 / 12.0 * 3f64.powf(rng.range(-1.0, 1.0));
    p.i2 = p.m2 * p.l2 * p.l2 / 12.0 * 3f64.powf(rng.range(-1.0, 1.0));
    p.g = rng.range(1.0, 25.0);
    p.validate().unwrap();
    p
}

#[test]
fn default_design_solves_the_riccati_equation_and_stabilises() {
    check(&Params::paper(), &LqrWeights::default());
}

#[test]
fn random_valid_plants_with_the_default_weights() {
    let mut rng = Rng::new(22);
    for _ in 0..50 {
        check(&random_plant(&mut rng), &LqrWeights::default());
    }
}

#[test]
fn random_weights_and_plants() {
    let mut rng = Rng::new(21);
    for _ in 0..30 {
        let p = random_plant(&mut rng);
        let w = LqrWeights {
            q: std::array::from_fn(|_| 10f64.powf(rng.range(-2.0, 3.0))),
            r: std::array::from_fn(|_| 10f64.powf(rng.range(-2.0, 1.0))),
        };
        check(&p, &w);
    }
}

#[test]
fn bad_weights_are_refused() {
    let p = Params::paper();
    for w in [
        LqrWeights {
            r: [0.0, 1.0],
            ..Default::default()
        },
        LqrWeights {
            q: [-1.0, 1.0, 1.0, 1.0, 1.0, 1.0],
            ..Default::default()
        },
        LqrWeights {
            r: [f64::NAN, 1.0],
            ..Default::default()
        },
    ] {
        assert_eq!(Lqr::design(&p, &w).unwrap_err(), LqrError::BadWeights);
    }
}
