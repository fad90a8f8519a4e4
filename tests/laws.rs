//! The Case I / Case II laws: the 2×2 solve imposes its constraints, the
//! corrected printed closed forms agree with it, and singular cases are
//! refused instead of dividing by zero.

mod common;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use common::Rng;
use dipc::control::laws::{self, LawError};
use dipc::model::{Params, State, Terms};

fn random_state(rng: &mut Rng) -> State {
    State::from_array([
        rng.range(-0.5, 0.5),
        rng.range(-1.0, 1.0),
        std::f64::consts::FRAC_PI_2 + rng.range(-0.4, 0.4),
        rng.range(-6.0, 6.0),
        rng.range(-6.0, 6.0),
        rng.range(-10.0, 10.0),
    ])
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn case1_imposes_cart_decay_and_eq21() {
    let p = Params::paper();
    let mut rng = Rng::new(11);
    let mut checked = 0;
    for _ in 0..500 {
        let s = random_state(&mut rng);
        let (k1, k2) = (rng.range(0.2, 5.0), rng.range(0.2, 5.0));
        let t = Terms::new(&p, &s);
        let Ok(u) = laws::case1(&p, &t, &s, k1, k2) else {
            continue;
        };
        checked += 1;
        let qdd = t.accel(u[0], u[1]);
        assert!(
            close(qdd[0], -k2 * s.xd, 1e-9),
            "eq. 23: {} vs {}",
            qdd[0],
            -k2 * s.xd
        );
        let tr = &t.trig;
        let w = s.th1d + s.th2d;
        let lhs = p.d2 * (qdd[1] + qdd[2]) * tr.c2 - p.d2 * w * w * tr.s2 + p.g * tr.c1;
        assert!(
            close(lhs, k1 * p.l1 * qdd[1], 1e-9),
            "eq. 21: {lhs} vs {}",
            k1 * p.l1 * qdd[1]
        );
    }
    // Singular states are refused (and skipped here); they are rare.
    assert!(checked > 450, "only {checked} of 500 states checked");
}

#[test]
fn case2_imposes_exponential_braking() {
    let p = Params::paper();
    let mut rng = Rng::new(12);
    for _ in 0..500 {
        let s = random_state(&mut rng);
        let (k2, k3) = (rng.range(0.2, 5.0), rng.range(10.0, 1e5));
        let t = Terms::new(&p, &s);
        let u = laws::case2(&t, &s, k2, k3);
        let qdd = t.accel(u[0], u[1]);
        assert!(close(qdd[0], -k2 * s.xd, 1e-9));
        assert!(
            close(qdd[1], -k3 * s.th1d, 1e-9),
            "{} vs {}",
            qdd[1],
            -k3 * s.th1d
        );
    }
}

#[test]
fn corrected_closed_forms_equal_the_solve() {
    let p = Params::paper();
    let mut rng = Rng::new(13);
    let mut compared = 0;
    for _ in 0..500 {
        let s = random_state(&mut rng);
        let (k1, k2, k3) = (
            rng.range(0.2, 5.0),
            rng.range(0.2, 5.0),
            rng.range(10.0, 1e4),
        );
        let t = Terms::new(&p, &s);
        // The closed forms divide by a12⁻¹; keep away from its zeros.
        if t.ainv[0][1].abs() < 1e-3 * t.ainv[0][0].abs() {
            continue;
        }
        if let Ok(u) = laws::case1(&p, &t, &s, k1, k2) {
            let c = laws::case1_closed_form(&p, &t, &s, k1, k2);
            assert!(
                close(u[0], c[0], 1e-7) && close(u[1], c[1], 1e-7),
                "case I {u:?} vs {c:?}"
            );
            compared += 1;
        }
        let u = laws::case2(&t, &s, k2, k3);
        let c = laws::case2_closed_form(&t, &s, k2, k3);
        assert!(
            close(u[0], c[0], 1e-7) && close(u[1], c[1], 1e-7),
            "case II {u:?} vs {c:?}"
        );
    }
    assert!(compared > 400, "only {compared} states compared");
}

#[test]
fn printed_n4_with_a22_divider_disagrees() {
    // Erratum 4: N4 = −(a11⁻¹/a12⁻¹)[…], not −(a11⁻¹/a22⁻¹)[…].
    let p = Params::paper();
    let s = State::from_array([0.0, 0.1, 1.5, 1.0, 0.7, -2.0]);
    let (k1, k2) = (1.0, 1.0);
    let t = Terms::new(&p, &s);
    let a = |i: usize, j: usize| t.ainv[i - 1][j - 1];
    let (d2c2, k1l1) = (p.d2 * t.trig.c2, k1 * p.l1);
    let bracket = k1l1 * a(2, 2) - d2c2 * (a(2, 2) + a(2, 3));
    let n3 = k1l1 * a(1, 2) - d2c2 * (a(1, 2) + a(1, 3));
    let printed = n3 - a(1, 1) / a(2, 2) * bracket;
    let corrected = n3 - a(1, 1) / a(1, 2) * bracket;
    assert!(!close(printed, corrected, 1e-3), "{printed} vs {corrected}");
    let u = laws::case1(&p, &t, &s, k1, k2).unwrap();
    assert!(close(
        u[0],
        laws::case1_closed_form(&p, &t, &s, k1, k2)[0],
        1e-9
    ));
}

#[test]
fn singular_case1_is_refused_not_nan() {
    // det of the Case I system is linear in k1: pick the k1 that zeroes it.
    let p = Params::paper();
    let s = State::from_array([0.0, 0.0, 1.5, 0.3, 0.4, 0.2]);
    let t = Terms::new(&p, &s);
    let m = t.ainv;
    let d = p.d2 * t.trig.c2;
    let num = m[0][0] * (m[1][1] + m[2][1]) - m[0][1] * (m[1][0] + m[2][0]);
    let den = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let k1 = d * num / den / p.l1;
    match laws::case1(&p, &t, &s, k1, 1.0) {
        Err(LawError::Singular(rel)) => assert!(rel < 1e-9),
        Ok(u) => panic!("accepted a singular system: {u:?}"),
    }
    assert!(laws::case1(&p, &t, &s, k1 * 1.5, 1.0).is_ok());
}

#[test]
fn computed_torque_imposes_both_accelerations() {
    let p = Params::paper();
    let mut rng = Rng::new(14);
    for _ in 0..200 {
        let s = random_state(&mut rng);
        let (ax, a1) = (rng.range(-5.0, 5.0), rng.range(-50.0, 50.0));
        let t = Terms::new(&p, &s);
        let u = laws::computed_torque(&t, ax, a1);
        let qdd = t.accel(u[0], u[1]);
        assert!(close(qdd[0], ax, 1e-9) && close(qdd[1], a1, 1e-9));
    }
}
