//! The extended filter on the rig (issue 25 item 1, docs/rig.md §4): the
//! encoders' readings used for what they say shrink the quantisation limit
//! cycle of the steady-state filter, and the filter follows a push its
//! model does not know.

use dipc::control::{Mode, Realism, RealismError};
use dipc::sim::run::{run, Rows};
use dipc::sim::{Metrics, Perturbation, Preset, Sample, Scenario};

/// Every 1 ms sample of `scn` run to its end, with its metrics.
fn samples(scn: &Scenario) -> (Vec<Sample>, Metrics) {
    let mut sim = scn.build().unwrap();
    let mut m = Metrics::new(scn.peak_dt);
    let mut rows = Vec::new();
    run(&mut sim, scn.t_end, &mut m, Rows::Grid(1e-3), |s| {
        rows.push(*s)
    })
    .unwrap();
    (rows, m)
}

/// Largest |component i| of the distance from the top over samples in [a, b).
fn worst(rows: &[Sample], a: f64, b: f64, i: usize) -> f64 {
    rows.iter()
        .filter(|s| (a..b).contains(&s.t))
        .map(|s| s.state.upright_error()[i].abs())
        .fold(0.0, f64::max)
}

/// Largest |estimate error component i| over samples in [a, b).
fn worst_error(rows: &[Sample], a: f64, b: f64, i: usize) -> f64 {
    rows.iter()
        .filter(|s| (a..b).contains(&s.t))
        .map(|s| s.estimate_error.expect("an observer runs")[i].abs())
        .fold(0.0, f64::max)
}

#[test]
fn the_extended_filter_shrinks_the_rigs_limit_cycle() {
    // 30 s: the preset is stabilised from 18.7 s, so the last 5 s are
    // the balance itself, not the settling.
    let mut ekf = Preset::Rig.scenario();
    ekf.t_end = 30.0;
    assert!(
        ekf.realism.ekf.is_some(),
        "the rig preset runs the extended filter"
    );
    // The steady-state filter the preset ran before, at its own σ.
    let mut steady = ekf.clone();
    steady.realism.ekf = None;
    steady.realism.estimator = Some(0.03);

    let (e, me) = samples(&ekf);
    let (s, ms) = samples(&steady);
    assert_eq!((me.catches.len(), ms.catches.len()), (1, 1));
    let (we, ws) = (worst(&e, 25.0, 30.0, 5), worst(&s, 25.0, 30.0, 5));
    let count = std::f64::consts::TAU / 4096.0;
    eprintln!(
        "last 5 s |θ̇2|: extended {we:e}, steady {ws:e} rad/s; extended's |θ1 error| {:e} rad (a count {count:e})",
        worst_error(&e, 25.0, 30.0, 2)
    );
    assert!(we < ws / 3.0, "extended {we}, steady {ws}");
    // Within a count of the truth on both angles.
    assert!(worst_error(&e, 25.0, 30.0, 2) < count && worst_error(&e, 25.0, 30.0, 4) < count);
}

#[test]
fn the_extended_filter_follows_a_push_it_was_not_told_of() {
    let mut scn = Preset::Rig.scenario();
    scn.t_end = 25.0;
    scn.perturbations = vec![Perturbation::parse("push", "tip2:5:0.3").unwrap()];
    let (rows, m) = samples(&scn);
    // The push throws link 2 over and it spins; from 0.5 s after it the
    // estimate stays within a few counts of the truth (a model-trusting
    // filter without the innovation gate lost it for good and the run went
    // non-finite), and the swing-up catches it again.
    let err = worst_error(&rows, 5.5, 25.0, 4);
    eprintln!(
        "after the push: |θ2 error| ≤ {err:e} rad; catches {:?}",
        m.catches
    );
    assert!(err < 0.05, "{err}");
    assert!(m.catches.len() >= 2, "caught again: {:?}", m.catches);
    let last = rows.last().unwrap();
    assert_eq!(last.mode, Mode::Lqr.id());
}

#[test]
fn the_extended_filter_needs_the_observer() {
    let r = Realism {
        control_rate: Some(1000.0),
        ekf: Some(1.0),
        ..Realism::default()
    };
    let e = r.validate().unwrap_err();
    assert_eq!(e, RealismError::Needs("ekf", "estimator"));
    assert!(e.to_string().contains("state observer"), "{e}");
}
