//! The run-away count and level (issue 23): `runaway_level` is
//! 2·max(E2 at the start, E2T) + 0.1 J, a run is a run-away exactly when its
//! largest E2 passes that level (a baseline without an E2T measures from its
//! start alone), the swing-up's own runs are none, and an open loop that
//! pumps link 2 is one.
#![cfg(not(target_arch = "wasm32"))]

use dipc::control::ControllerKind;
use dipc::model::State;
use dipc::sim::Outcome;
use dipc::sim::{Metrics, Preset, Scenario};
use dipc::study::basin::{run_from, runaway_level, BasinRun, StartBox};

/// A finished run whose largest E2 was `max_e2`.
fn run_with(e2_start: f64, e2_target: f64, max_e2: Option<f64>) -> BasinRun {
    BasinRun {
        start: State::paper_initial(),
        e2_start,
        outcome: Outcome {
            metrics: max_e2.map(|e| {
                let mut m = Metrics::new(0.01);
                m.max_e2 = e;
                m
            }),
            n_maneuvers: 0,
            t_energy: None,
            e2_target,
            end: None,
            error: None,
        },
        balanced: false,
    }
}

#[test]
fn the_level_doubles_the_larger_of_the_start_and_the_target_plus_a_tenth() {
    for (start, target) in [(0.3, 0.6), (0.6, 0.3), (0.0, 0.615), (2.0, 2.0)] {
        let level = runaway_level(start, target);
        let want = 2.0 * f64::max(start, target) + 0.1;
        assert!((level - want).abs() < 1e-12, "{start}, {target}: {level}");
        assert!(level > start && level > target);
    }
    // A baseline has no E2T (NaN): the start alone sets the level.
    assert!((runaway_level(0.4, f64::NAN) - 0.9).abs() < 1e-12);
}

#[test]
fn a_run_is_a_runaway_exactly_when_its_largest_e2_passes_the_level() {
    for (start, target) in [(0.3, 0.6), (1.5, 0.6), (0.2, f64::NAN)] {
        let level = runaway_level(start, target);
        assert!(!run_with(start, target, Some(level * (1.0 - 1e-9))).runaway());
        assert!(!run_with(start, target, Some(level)).runaway());
        assert!(run_with(start, target, Some(level * (1.0 + 1e-9))).runaway());
        // A run that could not start measured nothing.
        assert!(!run_with(start, target, None).runaway());
    }
}

#[test]
fn the_swing_up_never_runs_away_and_a_pumping_open_loop_does() {
    let base = Scenario {
        t_end: 8.0,
        ..Preset::Paper.scenario()
    };
    let starts = StartBox::default().starts(3, 12);
    for s in &starts {
        let r = run_from(&base, *s);
        let m = r.outcome.metrics.as_ref().unwrap();
        assert!(!r.runaway(), "{s:?}: max E2 {} J", m.max_e2);
    }
    // A constant 3 N·m on joint 1 from hanging spins link 1 up and throws
    // link 2 around: E2 climbs far past twice its start.
    let pump = Scenario {
        controller: ControllerKind::CONSTANT,
        inputs: [0.0, 3.0],
        t_end: 4.0,
        ..Preset::Hanging.scenario()
    };
    let r = run_from(&pump, State::hanging());
    let m = r.outcome.metrics.as_ref().unwrap();
    assert!(r.outcome.e2_target.is_nan());
    assert!(
        m.max_e2 > runaway_level(r.e2_start, f64::NAN),
        "max E2 {} J from {} J",
        m.max_e2,
        r.e2_start
    );
    assert!(r.runaway());
}

#[test]
fn a_start_that_stabilises_is_balanced_and_one_that_falls_is_neither() {
    let base = Scenario {
        t_end: 8.0,
        ..Preset::Paper.scenario()
    };
    let good = run_from(&base, State::paper_initial());
    assert!(
        good.stabilised() && good.balanced,
        "{:?}",
        good.outcome.error
    );
    let fall = run_from(
        &Scenario {
            controller: ControllerKind::PASSIVE,
            ..base.clone()
        },
        State::paper_initial(),
    );
    assert!(!fall.stabilised() && !fall.balanced);
    // Balanced is judged at the horizon: a run cut before its window is not.
    let short = run_from(&Scenario { t_end: 1.0, ..base }, State::paper_initial());
    assert!(!short.balanced, "no catch by 1 s, yet balanced");
}
