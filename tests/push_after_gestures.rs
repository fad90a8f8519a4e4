//! A push LQR rejects, whatever came before (issue 37): after any sequence
//! of drags, holds and pushes, once the run rests balanced again, a
//! 0.05 N·s push on tip 2 is answered by the balance alone (no stop, no
//! re-swing) and the run is back in the stabilised box. And the recorded
//! page session of the issue (drags of the cart and of tip 2, re-catches,
//! then the push at 111.028 s) keeps LQR through its push.
#![cfg(not(target_arch = "wasm32"))]

use dipc::control::{Controller, Mode};
use dipc::model::kinematics::Body;
use dipc::sim::share;
use dipc::sim::{Perturbation, Preset, Scenario};
use dipc::study::push_margin::{refusal, rest};
use dipc::study::rng::Uniform;

/// The push a class gives a balancing pendulum (N·s).
const PUSH: f64 = 0.05;
/// When the gestures are over, the run has this long to rest again (s).
const REST_WITHIN: f64 = 60.0;

#[test]
fn the_recorded_session_keeps_lqr_through_its_push() {
    let link = include_str!("data/push-after-gestures.link");
    let (shared, notes) = share::decode(link.trim(), share::Shared::default());
    assert!(notes.is_empty(), "{notes:?}");
    let mut scn = shared.scenario;
    scn.t_end = 124.0;
    let push = scn
        .perturbations
        .iter()
        .find_map(|p| match p {
            Perturbation::Push { t, .. } => Some(*t),
            _ => None,
        })
        .expect("the link's push");
    let mut sim = scn.build().unwrap();
    sim.run_until(push, |_, _| {}).unwrap();
    let lqr = Mode::Lqr.id();
    assert_eq!(sim.controller().mode(), lqr, "balancing at the push");
    while sim.t() < scn.t_end {
        sim.step(scn.t_end).unwrap();
        assert_eq!(
            sim.controller().mode(),
            lqr,
            "the push at {push} s: left LQR at {} s",
            sim.t()
        );
    }
}

/// A random gesture starting at `t` (s): a drag of several segments, a
/// hold or a push, on a random body.
fn gesture(rng: &mut Uniform, t: f64) -> Vec<Perturbation> {
    let body = Body::ALL[(rng.draw() * 3.0) as usize % 3];
    match (rng.draw() * 3.0) as usize {
        0 => {
            // A drag as the app records one: consecutive segments, the
            // target walking by steps (slow or fast).
            let segments = 1 + (rng.draw() * 12.0) as usize;
            let (mut x, mut y) = (0.4 * rng.sign() * rng.draw(), 0.5 + 0.4 * rng.draw());
            let (dx, dy) = (
                0.05 * rng.sign() * rng.draw(),
                0.05 * rng.sign() * rng.draw(),
            );
            let mut t0 = t;
            (0..segments)
                .map(|_| {
                    let t1 = t0 + 0.02 + 0.4 * rng.draw();
                    let p = Perturbation::Drag { body, t0, t1, x, y };
                    (t0, x, y) = (t1, x + dx, y + dy);
                    p
                })
                .collect()
        }
        1 => vec![Perturbation::Hold {
            body,
            t0: t,
            t1: t + 0.5 + 4.0 * rng.draw(),
        }],
        _ => vec![Perturbation::Push {
            body,
            t,
            j: rng.sign() * 0.5 * rng.draw(),
        }],
    }
}

#[test]
fn after_any_gestures_a_push_at_rest_is_answered_by_lqr_alone() {
    let cases: u64 = std::env::var("DIPC_GESTURE_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(16);
    let lqr = Mode::Lqr.id();
    let mut failures = Vec::new();
    let mut reswung = 0;
    for seed in 0..cases {
        let mut rng = Uniform::new(9000 + seed);
        let mut scn: Scenario = Preset::Paper.scenario();
        // Two to five gestures in the first 40 s, in any phase.
        let mut t = 0.5 + 3.0 * rng.draw();
        for _ in 0..2 + (rng.draw() * 4.0) as usize {
            let g = gesture(&mut rng, t);
            let end = g.iter().map(|p| p.span().1).fold(t, f64::max);
            scn.perturbations.extend(g);
            t = end + 0.2 + 8.0 * rng.draw();
        }
        let mut sim = scn.build().unwrap();
        let last = scn
            .perturbations
            .iter()
            .map(|p| p.span().1)
            .fold(0.0, f64::max);
        let mut left_lqr = false;
        sim.run_until(last, |sim, _| {
            left_lqr |= sim.t() > 2.0 && sim.controller().mode() != lqr;
        })
        .unwrap();
        reswung += usize::from(left_lqr);
        let at = match rest(&mut sim, last + REST_WITHIN) {
            Ok(at) => at,
            Err(e) => {
                failures.push(format!("seed {seed}: {e}"));
                continue;
            }
        };
        if sim.controller().mode() != lqr {
            failures.push(format!(
                "seed {seed}: resting in {}",
                sim.controller().mode()
            ));
            continue;
        }
        if let Some(why) = refusal(&sim, Body::Tip2, PUSH) {
            failures.push(format!(
                "seed {seed}: the {PUSH} N·s push at {at:.3} s after {:?}: {why}",
                scn.perturbations
            ));
        }
    }
    println!("{cases} gesture sequences, {reswung} of them knocked out of LQR during the gestures");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(
        reswung * 2 >= cases as usize,
        "only {reswung} of {cases} sequences left LQR: the gestures test little"
    );
}
