//! Safe under a person's hand (issue 22): seeded random holds, drags and
//! pushes, on every body, started in every phase of the paper's and the
//! hanging preset's runs (pump, brake, final, catch, LQR, the raise), with
//! ideal and with saturated actuators. The controller is never told: it
//! notices the hand itself (docs/design.md §11). Every case must keep
//! - max E2 ≤ 10 J, peak |u1| ≤ 1 kN and |u2| ≤ 400 N·m (ideal actuators),
//! - no run-away after the release (E2 within the basin's run-away level
//!   of where the release left it),
//! - be caught again for good within 10 s of the release (the last LQR
//!   catch, still balancing at the horizon), and stabilised by the horizon
//!   (within `metrics::STABLE_TOL` of the upright, 5 s later: LQR brings
//!   the cart home in 3–4 s).
//!
//! `DIPC_HAND_CASES` sets the number of cases (default 48); the worst case
//! of each bound is printed with its seed:
//! `DIPC_HAND_CASES=400 cargo test --release --test hand -- --nocapture`.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::Rng;
use dipc::model::kinematics::{points, Body};
use dipc::sim::run::{run, Rows};
use dipc::sim::{Metrics, Perturbation, Preset, Scenario};
use dipc::study::basin::runaway_level;

/// The bounds of the issue.
const MAX_E2: f64 = 10.0;
const MAX_U1: f64 = 1000.0;
const MAX_U2: f64 = 400.0;
/// Caught again within this long after the release (s).
const RECATCH: f64 = 10.0;
/// The horizon after the release (s): the catch, and time to settle.
const HORIZON: f64 = RECATCH + 5.0;

/// The unperturbed run's modes as intervals [t0, t1), to start a hand in
/// a chosen phase.
fn phases(scn: &Scenario) -> Vec<(String, f64, f64)> {
    let mut sim = scn.build().unwrap();
    let mut out: Vec<(String, f64, f64)> = Vec::new();
    let mut m = Metrics::new(scn.peak_dt);
    run(&mut sim, scn.t_end, &mut m, Rows::Steps, |s| {
        let name = s.mode.as_str().to_owned();
        match out.last_mut() {
            Some(last) if last.0 == name => last.2 = s.t,
            _ => out.push((name, s.t, s.t)),
        }
    })
    .unwrap();
    out.retain(|p| p.2 - p.1 > 0.02);
    out
}

/// Where `body` is at `t` in the unperturbed run (a perturbation starting
/// at t leaves the run before t unchanged).
fn body_at(scn: &Scenario, body: Body, t: f64) -> [f64; 2] {
    let mut sim = scn.build().unwrap();
    sim.run_until(t, |_, _| {}).unwrap();
    body.at(&points(&scn.params, sim.state()))
}

/// One case: what it did and how the run went.
struct Case {
    seed: u64,
    what: String,
    max_e2: f64,
    max_u: [f64; 2],
    runaway: bool,
    /// The last catch, after the release (s), if LQR balances at the end.
    recaught: Option<f64>,
    /// Stabilised (the metrics' sense) since, after the release (s).
    settled: Option<f64>,
    held_seen: bool,
}

fn case(seed: u64) -> Case {
    let mut rng = Rng::new(seed);
    let preset = if rng.range(0.0, 1.0) < 0.7 {
        Preset::Paper
    } else {
        Preset::Hanging
    };
    let mut base = preset.scenario();
    base.t_end = 14.0;
    let saturated = rng.range(0.0, 1.0) < 0.3;
    if saturated {
        base.realism.u1_max = Some(200.0);
        base.realism.u2_max = Some(50.0);
    }
    let body = Body::ALL[(rng.range(0.0, 3.0) as usize).min(2)];
    let ph = phases(&base);
    let (mode, a, b) = ph[(rng.range(0.0, ph.len() as f64) as usize).min(ph.len() - 1)].clone();
    let t0 = ((a + (b - a) * rng.range(0.0, 1.0)) * 1e3).round() / 1e3;
    let kind = rng.range(0.0, 3.0);
    let p = if kind < 1.5 {
        let dur = rng.range(1.0, 10.0).round();
        Perturbation::Hold {
            body,
            t0,
            t1: t0 + dur,
        }
    } else if kind < 2.4 {
        let at = body_at(&base, body, t0);
        let side = if rng.range(0.0, 1.0) < 0.5 { -0.3 } else { 0.3 };
        Perturbation::Drag {
            body,
            t0,
            t1: t0 + rng.range(0.5, 3.0).round(),
            x: at[0] + side,
            y: at[1],
        }
    } else {
        // Pushes up to 0.5 N·s while LQR balances (after the first catch).
        let lqr = ph.iter().find(|p| p.0 == "lqr").map_or(b, |p| p.1);
        Perturbation::Push {
            body,
            t: ((lqr + rng.range(0.1, 3.0)) * 1e3).round() / 1e3,
            j: rng.range(-0.5, 0.5),
        }
    };
    let release = p.span().1;
    let scn = Scenario {
        t_end: release + HORIZON,
        perturbations: vec![p],
        ..base
    };
    let what = format!(
        "{} {p} in {mode}{}",
        preset.name(),
        if saturated { ", saturated" } else { "" }
    );
    let mut sim = scn.build().unwrap();
    let mut m = Metrics::new(scn.peak_dt);
    let (mut e2_release, mut after, mut held_seen) = (None, 0.0f64, false);
    let result = run(&mut sim, scn.t_end, &mut m, Rows::Steps, |s| {
        held_seen |= s.mode.as_str() == "held";
        if s.t >= release {
            e2_release.get_or_insert(s.e2);
            after = after.max(s.e2);
        }
    });
    assert!(result.is_ok(), "{what} (seed {seed}): {result:?}");
    let target = sim.controller().inner.chosen().e2_target().unwrap_or(0.62);
    let runaway = after > runaway_level(e2_release.unwrap_or(0.0), target);
    let balancing = sim.sample().law == dipc::control::Law::LQR;
    let recaught = m
        .catches
        .last()
        .filter(|_| balancing)
        .map(|t| (t - release).max(0.0));
    Case {
        seed,
        what,
        max_e2: m.max_e2,
        max_u: [m.max_abs_u1, m.max_abs_u2],
        runaway,
        recaught,
        settled: m.stable_since.map(|t| (t - release).max(0.0)),
        held_seen,
    }
}

#[test]
fn holds_drags_and_pushes_at_any_phase_stay_within_the_bounds() {
    let n: u64 = std::env::var("DIPC_HAND_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(48);
    let cases: Vec<Case> = (0..n).map(|i| case(1000 + i)).collect();
    let worst = |key: &dyn Fn(&Case) -> f64| {
        cases
            .iter()
            .max_by(|a, b| key(a).total_cmp(&key(b)))
            .expect("cases")
    };
    let e2 = worst(&|c| c.max_e2);
    let u1 = worst(&|c| c.max_u[0]);
    let u2 = worst(&|c| c.max_u[1]);
    let late = worst(&|c| c.recaught.unwrap_or(f64::INFINITY));
    let slow = worst(&|c| c.settled.unwrap_or(f64::INFINITY));
    println!(
        "worst max E2 {:.3} J: seed {} ({})",
        e2.max_e2, e2.seed, e2.what
    );
    println!(
        "worst |u1| {:.0} N: seed {} ({})",
        u1.max_u[0], u1.seed, u1.what
    );
    println!(
        "worst |u2| {:.0} N·m: seed {} ({})",
        u2.max_u[1], u2.seed, u2.what
    );
    println!(
        "latest re-catch {:?} s after the release: seed {} ({})",
        late.recaught, late.seed, late.what
    );
    if std::env::var("DIPC_HAND_VERBOSE").is_ok() {
        for c in &cases {
            println!(
                "seed {} E2 {:.2} u {:.0}/{:.0} caught {:?} settled {:?} held {} runaway {}: {}",
                c.seed,
                c.max_e2,
                c.max_u[0],
                c.max_u[1],
                c.recaught,
                c.settled,
                c.held_seen,
                c.runaway,
                c.what
            );
        }
    }
    println!(
        "latest settling {:?} s after the release: seed {} ({})",
        slow.settled, slow.seed, slow.what
    );
    let held = cases.iter().filter(|c| c.held_seen).count();
    println!("{held} of {n} cases noticed the hand (mode held)");
    let mut failures = Vec::new();
    for c in &cases {
        let mut why = Vec::new();
        if c.max_e2 > MAX_E2 {
            why.push(format!("max E2 {:.2} J", c.max_e2));
        }
        if c.max_u[0] > MAX_U1 || c.max_u[1] > MAX_U2 {
            why.push(format!("peaks {:.0} N, {:.0} N·m", c.max_u[0], c.max_u[1]));
        }
        if c.runaway {
            why.push("a run-away after the release".into());
        }
        if c.recaught.is_none_or(|t| t > RECATCH) {
            why.push(format!("caught {:?} s after the release", c.recaught));
        }
        if c.settled.is_none() {
            why.push("not stabilised at the horizon".into());
        }
        if !why.is_empty() {
            failures.push(format!("seed {} ({}): {}", c.seed, c.what, why.join(", ")));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(held > 0, "no case noticed a hand: the watch never fires");
}
