//! Share links: encode → decode gives the same scenario for random valid
//! scenarios (perturbations, a ghost, continues and lesson mode included); malformed fragments never panic and
//! always yield a valid scenario plus a message. The property tests run from a fixed, recorded
//! seed (as tests/fuzz.rs does), so a failure reproduces run after run.
#![cfg(not(target_arch = "wasm32"))]

use dipc::control::{ControllerKind, EnergyTarget, Realism};
use dipc::model::kinematics::Body;
use dipc::model::State;
use dipc::sim::share::{self as app_scenario, decode, encode, set_mass_factors, Shared, VERSION};
use dipc::sim::{Perturbation, Scenario};
use proptest::prelude::*;
use proptest::test_runner::{RngAlgorithm, RngSeed};

/// A scenario with a ghost (another method, k1, m0 and its own
/// perturbations), continues (later instants, other k1 and α) and lesson
/// mode, built on [`base`].
fn scenario() -> impl Strategy<Value = Shared> {
    let push = (0.0..10.0f64, -1.0..1.0f64).prop_map(|(t, j)| Perturbation::Push {
        body: Body::Tip2,
        t,
        j,
    });
    let ghost = prop::option::of((
        any::<bool>(),
        0.05..10.0f64,
        0.05..5.0f64,
        prop::collection::vec(push, 0..2),
    ));
    let resumes = prop::collection::vec((0.0..3.0f64, 0.05..10.0f64, 0.02..1.2f64), 0..3);
    (base(), ghost, resumes, any::<bool>()).prop_map(|(mut s, ghost, resumes, lesson)| {
        s.ghost = ghost.map(|(ce, k1, m0, perturbations)| {
            let mut g = Scenario {
                perturbations,
                ..s.scenario.clone()
            };
            if ce {
                g.controller = ControllerKind::CART_ENERGY;
            }
            (g.gains.k1, g.params.m0) = (k1, m0);
            g
        });
        let (mut t, mut gains) = (0.0, s.scenario.gains);
        for (dt, k1, alpha) in resumes {
            t += dt;
            (gains.k1, gains.alpha) = (k1, alpha);
            s.resumes.push(app_scenario::Resume { t, gains });
        }
        s.lesson = lesson;
        s
    })
}

/// The scenario and speed alone.
fn base() -> impl Strategy<Value = Shared> {
    let masses = (0.05..5.0f64, 0.01..2.0f64, 0.01..2.0f64);
    let gains = (
        0.05..10.0f64,
        0.1..20.0f64,
        10.0..1e5f64,
        0.02..1.2f64,
        0.1..500.0f64,
    );
    let state = prop::array::uniform6(-3.0..3.0f64);
    let realism = (
        prop::option::of(0.5..500.0f64),
        prop::option::of(0.1..200.0f64),
        prop::option::of(0.01..5.0f64),
        prop::option::of((1e-6..0.1f64, any::<u64>())),
        prop::option::of(prop::array::uniform3(0.2..5.0f64)),
        // The rig: a control rate, and with it a delay, a lag and encoders.
        prop::option::of((
            50.0..1e5f64,
            prop::option::of(1e-5..0.05f64),
            prop::option::of(1e-5..0.05f64),
            prop::option::of(64.0..1e6f64),
        )),
        (prop::option::of(1e-3..50.0f64), any::<u64>()),
    );
    // (kind, body, start, duration, x or J, y, open): an open drag or hold
    // ends at ∞.
    let perturbation = (
        0..3usize,
        0..3usize,
        0.0..10.0f64,
        1e-3..5.0f64,
        -1.0..1.0f64,
        -1.0..1.0f64,
        any::<bool>(),
    )
        .prop_map(|(kind, body, t0, dt, x, y, open)| {
            let body = Body::ALL[body];
            let t1 = if open { f64::INFINITY } else { t0 + dt };
            match kind {
                0 => Perturbation::Push { body, t: t0, j: x },
                1 => Perturbation::Drag { body, t0, t1, x, y },
                _ => Perturbation::Hold { body, t0, t1 },
            }
        });
    let perturbations = prop::collection::vec(perturbation, 0..5);
    let e2t = prop_oneof![
        Just(EnergyTarget::Computed),
        Just(EnergyTarget::Printed),
        (0.1..2.0f64).prop_map(EnergyTarget::Custom)
    ];
    (
        masses,
        gains,
        state,
        realism,
        e2t,
        any::<bool>(),
        0.05..4.0f64,
        perturbations,
    )
        .prop_map(
            |(
                (m0, m1, m2),
                (k1, k2, k3, alpha, kd),
                st,
                (u1, u2, rail, noise, believe, rig, (u1_noise, seed)),
                e2t,
                ce,
                speed,
                perturbations,
            )| {
                let mut scn = Scenario {
                    controller: if ce {
                        ControllerKind::CART_ENERGY
                    } else {
                        ControllerKind::SWING_UP
                    },
                    ..Scenario::default()
                };
                (scn.params.m0, scn.params.m1, scn.params.m2) = (m0, m1, m2);
                (
                    scn.gains.k1,
                    scn.gains.k2,
                    scn.gains.k3,
                    scn.gains.alpha,
                    scn.gains.kd,
                ) = (k1, k2, k3, alpha, kd);
                scn.gains.e2_target = e2t;
                scn.initial = State::from_array(st);
                scn.realism = Realism {
                    u1_max: u1,
                    u2_max: u2,
                    rail_half: rail,
                    noise: noise.map(|(s, seed)| app_scenario::noise(s, seed)),
                    control_rate: rig.map(|r| r.0),
                    delay: rig.and_then(|r| r.1),
                    actuator_lag: rig.and_then(|r| r.2),
                    enc_counts: rig.and_then(|r| r.3),
                    u1_noise,
                    seed,
                    ..Realism::default()
                };
                set_mass_factors(&mut scn.realism, believe);
                scn.perturbations = perturbations;
                Shared {
                    scenario: scn,
                    speed,
                    ..Shared::default()
                }
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 300,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(0x5EED_0017),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn a_link_round_trips_exactly(s in scenario()) {
        prop_assume!(s.scenario.supervisor().is_ok());
        prop_assume!(s.ghost.as_ref().is_none_or(|g| g.supervisor().is_ok()));
        prop_assume!(s.resumes.iter().all(|r| Scenario { gains: r.gains, ..s.scenario.clone() }.supervisor().is_ok()));
        let (back, messages) = decode(&encode(&s), Shared::default());
        prop_assert!(messages.is_empty(), "{:?}", messages);
        prop_assert_eq!(back, s);
    }

    #[test]
    fn random_bytes_never_panic_and_give_a_valid_scenario(bytes in prop::collection::vec(any::<u8>(), 0..200)) {
        let text = String::from_utf8_lossy(&bytes);
        for fragment in [format!("#{text}"), format!("#{VERSION}&{text}")] {
            let (s, _) = decode(&fragment, Shared::default());
            prop_assert!(s.scenario.supervisor().is_ok());
        }
    }
}

/// 1,000 malformed fragments built from a valid one: truncated, wrong
/// version, values out of range, keys garbled.
#[test]
fn malformed_fragments_fall_back_with_a_message() {
    let mut with_perturbations = Shared::default();
    with_perturbations.scenario.perturbations = ["push tip2:1:0.05", "drag cart:2:inf:0.2:0"]
        .map(|p| p.split_once(' ').unwrap())
        .map(|(k, v)| Perturbation::parse(k, v).unwrap())
        .to_vec();
    let good = encode(&with_perturbations);
    let mut cases: Vec<String> = Vec::new();
    for cut in 1..good.len() {
        cases.push(good[..cut].to_owned());
    }
    for v in ["v0", "v2", "", "V1", "v1.0", "x"] {
        cases.push(good.replacen(VERSION, v, 1));
    }
    let bad_values = [
        "nan", "inf", "-inf", "-1", "0", "1e400", "1e300", "-1e300", "1e-300", "", "abc", "-0",
        " 1",
    ];
    for item in good.trim_start_matches('#').split('&').skip(1) {
        let key = item.split_once('=').unwrap().0;
        for v in bad_values {
            cases.push(good.replacen(item, &format!("{key}={v}"), 1));
        }
        cases.push(good.replacen(item, key, 1));
        cases.push(good.replacen(item, &format!("{key}x={v}", v = "1"), 1));
    }
    assert!(cases.len() >= 1000, "{} cases", cases.len());
    let mut with_message = 0;
    for c in &cases {
        let (s, messages) = decode(c, Shared::default());
        assert!(s.scenario.supervisor().is_ok(), "{c}");
        with_message += usize::from(!messages.is_empty());
    }
    // Most corruptions are reported; the rest are still valid values (a cut
    // inside a number such as 1.1 → 1., or 0 where a weight may be 0).
    assert!(
        with_message * 4 > cases.len() * 3,
        "{with_message} of {}",
        cases.len()
    );
}

#[test]
fn a_wrong_version_loads_defaults_and_says_so() {
    let mut s = Shared::default();
    s.scenario.gains.k1 = 2.5;
    let link = encode(&s).replacen(VERSION, "v9", 1);
    let (back, messages) = decode(&link, Shared::default());
    assert_eq!(back, Shared::default());
    assert!(messages[0].contains("v9"), "{messages:?}");
}

#[test]
fn an_invalid_combination_loads_defaults_and_names_the_field() {
    let mut s = Shared::default();
    s.scenario.params.d1 = 2.0 * s.scenario.params.l1;
    let (back, messages) = decode(&encode(&s), Shared::default());
    assert_eq!(back, Shared::default());
    assert!(messages.iter().any(|m| m.contains("d1")), "{messages:?}");
}
