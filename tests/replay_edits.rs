//! A run whose perturbations are edited while it runs (the app's hand:
//! drag segments appended with an open end, ended when the pointer moves
//! on) replays from its final list bit for bit (docs/design.md §11): every
//! recorded sample, the final state and the metrics are equal with `==`.
//!
//! The edits are made by the app's own recorder (`sim::hand::Hand`, which
//! `Live::drag` calls): a segment from the next edit instant, open
//! (T1 = ∞), ended there when the target moved, or changed in place (or
//! dropped on release) while it has not begun. The live run steps as the
//! app does, with no stop (`f64::INFINITY`), frame after frame.

use dipc::model::kinematics::Body;
use dipc::sim::hand::{DragEdit, Hand};
use dipc::sim::run::{self, Recorder, Rows};
use dipc::sim::{Metrics, Perturbation, Preset, Sample, Scenario};
use dipc::solver::{Options, Scheme};

/// A gesture: where the pointer is at simulated time t (None: not held).
type Pointer = dyn Fn(f64) -> Option<[f64; 2]>;

/// The live run: frames of `frame` s of simulated time, each stepping
/// (with no stop) until the simulation reaches the frame's instant, then
/// the pointer's target (on the app's 1 mm grid) given to the hand. Ends
/// on the first step end at or after the release's end. Returns the rows,
/// the metrics, the final list, the end and how many segments were
/// changed in place.
fn live(
    scn: &Scenario,
    body: Body,
    pointer: &Pointer,
    frame: f64,
) -> (Vec<Sample>, Metrics, Vec<Perturbation>, f64, usize) {
    let mut sim = scn.build().unwrap();
    let mut metrics = Metrics::new(scn.peak_dt);
    let mut rec = Recorder::new(Rows::Steps);
    let mut rows = Vec::new();
    rec.start(&sim, &mut metrics, |s, _| rows.push(*s));
    let mut hand = Hand::default();
    let mut in_place = 0;
    for k in 1.. {
        let view = k as f64 * frame;
        while sim.t() < view {
            rec.step(&mut sim, f64::INFINITY, &mut metrics, |s, _| rows.push(*s))
                .unwrap();
        }
        match pointer(view) {
            Some(target) => {
                let target = target.map(|v| (v * 1e3).round() / 1e3);
                let edit = hand.drag(&mut sim, body, Some(target)).unwrap();
                in_place += usize::from(edit == DragEdit::InPlace);
            }
            None if hand.holding() => {
                hand.drag(&mut sim, body, None).unwrap();
                break;
            }
            None => {}
        }
    }
    let end = sim.perturbations().last().unwrap().span().1;
    assert!(end.is_finite(), "released");
    while sim.t() < end {
        rec.step(&mut sim, f64::INFINITY, &mut metrics, |s, _| rows.push(*s))
            .unwrap();
    }
    assert_eq!(sim.t(), end, "the last step lands on the release");
    (rows, metrics, sim.perturbations().to_vec(), end, in_place)
}

/// The scenario with `list` from the start, run as the CLI runs it, to
/// `t_end`.
fn replay(scn: &Scenario, list: &[Perturbation], t_end: f64) -> (Vec<Sample>, Metrics) {
    let scn = Scenario {
        perturbations: list.to_vec(),
        ..scn.clone()
    };
    let mut sim = scn.build().unwrap();
    let mut metrics = Metrics::new(scn.peak_dt);
    let mut rows = Vec::new();
    run::run(&mut sim, t_end, &mut metrics, Rows::Steps, |s| {
        rows.push(*s)
    })
    .unwrap();
    (rows, metrics)
}

/// A pointer held from `t0` to `t1`, moving from `a` to `b` at a constant
/// speed.
fn slide(t0: f64, t1: f64, a: [f64; 2], b: [f64; 2]) -> Box<Pointer> {
    Box::new(move |t| {
        (t >= t0 && t < t1).then(|| {
            let f = (t - t0) / (t1 - t0);
            [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
        })
    })
}

/// The first difference between the live run of the gesture and its
/// replay, if any; else the number of segments recorded and of those
/// changed in place.
fn check(
    scn: &Scenario,
    body: Body,
    pointer: &Pointer,
    frame: f64,
) -> Result<(usize, usize), String> {
    let (rows, metrics, list, end, in_place) = live(scn, body, pointer, frame);
    let segments = list.len();
    assert!(segments >= 2, "{list:?}");
    let (want, want_metrics) = replay(scn, &list, end);
    if let Some(i) = rows.iter().zip(&want).position(|(a, b)| a != b) {
        return Err(format!(
            "row {i} of {segments} segments: t = {} live, {} replayed",
            rows[i].t, want[i].t
        ));
    }
    if rows.len() != want.len() {
        return Err(format!("{} rows live, {} replayed", rows.len(), want.len()));
    }
    if metrics != want_metrics {
        return Err(format!(
            "metrics {metrics:?} live, {want_metrics:?} replayed"
        ));
    }
    Ok((segments, in_place))
}

#[test]
fn a_run_with_drags_edited_live_replays_its_list_bit_for_bit() {
    let paper = Preset::Paper.scenario();
    let dop853 = Scenario {
        solver: Options {
            scheme: Scheme::Dop853,
            ..paper.solver
        },
        ..paper.clone()
    };
    // Cart drags during the swing-up and drags of link 2 after the catch;
    // slow ones (a segment per mm: many short segments, their ends falling
    // anywhere in a step) to fast ones, at several frame rates (frames
    // shorter than a step change a segment that has not begun).
    let cases: Vec<(&str, &Scenario, Body, Box<Pointer>, f64)> = vec![
        (
            "slow cart, 60 fps",
            &paper,
            Body::Cart,
            slide(0.7, 2.9, [0.0, 0.0], [0.06, 0.0]),
            1.0 / 60.0,
        ),
        (
            "crawling cart, 144 fps",
            &paper,
            Body::Cart,
            slide(0.4, 3.4, [0.0, 0.0], [0.02, 0.0]),
            1.0 / 144.0,
        ),
        (
            "cart, 3 fps",
            &paper,
            Body::Cart,
            slide(1.0, 4.0, [0.0, 0.0], [0.2, 0.0]),
            1.0 / 3.0,
        ),
        (
            "fast cart, 60 fps",
            &paper,
            Body::Cart,
            slide(0.5, 1.5, [0.0, 0.0], [0.3, 0.0]),
            1.0 / 60.0,
        ),
        (
            "slow tip 2, 30 fps",
            &paper,
            Body::Tip2,
            slide(4.3, 5.8, [0.0, 0.86], [0.05, 0.84]),
            1.0 / 30.0,
        ),
        (
            "joint 2, 1 kHz frames",
            &paper,
            Body::Joint2,
            slide(2.0, 2.6, [0.1, 0.3], [0.12, 0.3]),
            1e-3,
        ),
        (
            "fast joint 2, 10 kHz frames",
            &paper,
            Body::Joint2,
            slide(2.0, 2.3, [0.1, 0.3], [0.4, 0.3]),
            1e-4,
        ),
        (
            "slow cart, DOP853",
            &dop853,
            Body::Cart,
            slide(0.7, 2.9, [0.0, 0.0], [0.06, 0.0]),
            1.0 / 60.0,
        ),
    ];
    let (mut segments, mut in_place) = (0, 0);
    let mut failed = Vec::new();
    for (name, scn, body, pointer, frame) in &cases {
        match check(scn, *body, pointer, *frame) {
            Ok((n, k)) => {
                segments += n;
                in_place += k;
            }
            Err(e) => failed.push(format!("{name}: {e}")),
        }
    }
    assert!(
        failed.is_empty(),
        "the live run is not its replay:\n{}",
        failed.join("\n")
    );
    assert!(segments > 200, "{segments} segments");
    assert!(in_place > 0, "no segment was changed before it began");
}
