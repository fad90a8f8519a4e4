//! LQR: the Riccati residual is small, P is symmetric positive definite and
//! the closed loop is stable, for the default and for random weights.

mod common;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use common::Rng;
use dipc::control::{Lqr, LqrError, LqrWeights};
use dipc::model::{linear, Params};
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
    let acl = lin.a - lin.b * lqr.k;
    for ev in acl.complex_eigenvalues().iter() {
        assert!(ev.re < 0.0, "closed-loop eigenvalue {ev}");
    }
}

#[test]
fn default_design_solves_the_riccati_equation_and_stabilises() {
    check(&Params::paper(), &LqrWeights::default());
}

#[test]
fn random_weights_and_plants() {
    let mut rng = Rng::new(21);
    for _ in 0..30 {
        let mut p = Params::paper();
        p.m0 *= rng.range(0.5, 2.0);
        p.m2 *= rng.range(0.5, 2.0);
        p.l1 *= rng.range(0.7, 1.5);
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
