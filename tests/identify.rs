//! Identification recovers a plant it was not given (issue 38): seeded
//! random benches (masses ±30 %, lengths and the centres of mass ±10 %,
//! inertias with them, cart friction c0 0.5–3 N and b0 1–4 N·s/m), logged
//! as the `rig` preset logs them (1 kHz, 4096-count encoders, the cart
//! encoder, 1 ms delay), from `excite`'s commands (designed on the nominal
//! rig, not the bench) and, separately, from a swing-up. Every combination
//! within 2 %, b0 and c0 within 10 % (from a swing-up, unless the fit says
//! the log did not pin the cart's down). More benches: DIPC_BENCH_CASES=N;
//! every error printed: DIPC_BENCH_PRINT=1.

use dipc::model::Params;
use dipc::rig::excite::{excite, ExciteOptions};
use dipc::rig::identify::{identify, FitOptions};
use dipc::rig::regressor::{Combos, COMBOS};
use dipc::rig::RigLog;
use dipc::sim::{Preset, Scenario};
use proptest::prelude::*;

/// The rig's log of `scn` run to its horizon.
fn log_of(scn: &Scenario) -> RigLog {
    let mut sim = scn.build_recording(true).unwrap();
    while sim.t() < scn.t_end {
        if sim.step(scn.t_end).is_err() {
            break;
        }
    }
    let c = sim.controller();
    RigLog::from_readings(c.readings(), c.reads_rates())
}

fn bench(f: [f64; 8]) -> Params {
    let mut p = Preset::Rig.scenario().params;
    let (m0, m1, m2) = (f[0], f[1], f[2]);
    let (l1, d1, d2) = (f[3], f[4], f[5]);
    p.m0 *= m0;
    p.m1 *= m1;
    p.m2 *= m2;
    p.l1 *= l1;
    p.d1 *= d1 * l1;
    p.d2 *= d2;
    p.l2 *= d2;
    p.i1 *= m1 * l1 * l1;
    p.i2 *= m2 * d2 * d2;
    (p.c0, p.b0) = (f[6], f[7]);
    p.validate().unwrap();
    p
}

/// The fit of `log` with the rig's known delay against `truth`: every
/// combination within 2 % and b0, c0 within 10 %, except (with `honest`)
/// where the fit itself says the log does not pin the value down (its
/// relative 95 % interval over 10 %); `strict` combinations must be
/// excited and within 2 % whatever.
fn check(log: &RigLog, truth: &Params, what: &str, strict: &[usize], honest: bool) {
    let opts = FitOptions {
        delay: Some(1e-3),
        ..FitOptions::default()
    };
    let fit = identify(log, &opts).unwrap();
    let want = Combos::theta(truth);
    let tolerance = |i: usize| if i < COMBOS.len() { 0.02 } else { 0.1 };
    // The combinations, then b0 and c0.
    for (i, want) in want.iter().enumerate().take(8) {
        let err = (fit.theta[i].value - want) / want;
        let flagged = honest && !strict.contains(&i) && fit.theta[i].relative() > 0.1;
        if std::env::var("DIPC_BENCH_PRINT").is_ok() {
            println!(
                "{what} {i}: {:+.2} % ± {:.2} %",
                100.0 * err,
                100.0 * fit.theta[i].relative()
            );
        }
        assert!(
            err.abs() < tolerance(i) || flagged,
            "{what}: θ[{i}] {} vs {} ({:+.2} %, ± {:.2} %)",
            fit.theta[i].value,
            want,
            100.0 * err,
            100.0 * fit.theta[i].relative()
        );
    }
}

/// The benches' seed: fixed, so a run is repeatable (DIPC_BENCH_SEED=N for others).
fn seed() -> proptest::test_runner::RngSeed {
    let n = std::env::var("DIPC_BENCH_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(38);
    proptest::test_runner::RngSeed::Fixed(n)
}

fn cases() -> u32 {
    std::env::var("DIPC_BENCH_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(4)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, max_shrink_iters: 0, rng_seed: seed(), ..ProptestConfig::default() })]
    #[test]
    fn identify_recovers_a_bench_it_was_not_given(
        m in prop::array::uniform3(0.7f64..1.3),
        l in prop::array::uniform3(0.9f64..1.1),
        c0 in 0.5f64..3.0,
        b0 in 1.0f64..4.0,
    ) {
        let truth = bench([m[0], m[1], m[2], l[0], l[1], l[2], c0, b0]);
        let nominal = Preset::Rig.scenario();
        let ex = excite(&nominal, &ExciteOptions { duration: 30.0, ..ExciteOptions::default() }).unwrap();
        let played = Scenario { params: truth, ..ex.played(&nominal) };
        // The excitation moves the cart: everything, strictly. Played on a
        // bench it was not designed on (its PD live), the cart stays on a
        // 0.5 m rail.
        let log = log_of(&played);
        let travel = log.q[0].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if std::env::var("DIPC_BENCH_PRINT").is_ok() {
            println!("excitation: max |x| {travel:.4} m");
        }
        prop_assert!(travel < 0.5, "the cart went {travel} m");
        check(&log, &truth, "excitation", &[0, 1, 2, 3, 4, 5, 6, 7], false);
        // A swing-up holds the cart at the origin: its mass and friction
        // are pinned down only when it moved; the links' combinations always.
        let swing = Scenario { params: truth, t_end: 10.0, ..nominal };
        check(&log_of(&swing), &truth, "swing-up", &[1, 2, 3, 4, 5], true);
    }
}

/// `--fit-delay`: the delay between command and actuator, found on its
/// quarter-sample grid from an excitation's log (3.5 ms, not a whole
/// number of samples, where the preset has 1 ms).
#[test]
fn the_delay_is_fitted_from_an_excitation() {
    let nominal = Preset::Rig.scenario();
    let ex = excite(
        &nominal,
        &ExciteOptions {
            duration: 20.0,
            ..ExciteOptions::default()
        },
    )
    .unwrap();
    let mut played = ex.played(&nominal);
    played.realism.delay = Some(3.5e-3);
    let fit = identify(
        &log_of(&played),
        &FitOptions {
            delay: None,
            ..FitOptions::default()
        },
    )
    .unwrap();
    assert!(fit.delay_fitted);
    assert!(
        (fit.delay - 3.5e-3).abs() <= 0.5 * fit.delay_step,
        "{} s",
        fit.delay
    );
}
