//! Actuator realism: saturation bounds the inputs the plant integrates,
//! noise is reproducible by seed, model mismatch is the controller's belief
//! (its E2 is the believed model's, the plant's is untouched), a short rail
//! stops the run clearly.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use std::cell::Cell;

use dipc::control::{
    Controller, Gains, Mode, ModeId, Noise, NoiseSpec, Output, Realism, Realistic, SwingUp,
    MAX_GUARDS,
};
use dipc::model::{energy, Params, State, Terms};
use dipc::sim::run::{run, Rows};
use dipc::sim::{Metrics, Preset, Sample, SimError, Simulation};
use dipc::solver::Options;

/// Passes everything through to `inner` and records what the simulation
/// integrates: the right-hand side calls `output_given` at every stage,
/// while the rows and metrics are read through `output`.
struct Spy<C> {
    inner: C,
    /// Largest |u1|, |u2| handed to the plant.
    peak: Cell<[f64; 2]>,
    /// Right-hand-side evaluations seen.
    calls: Cell<u64>,
    /// Largest difference between `output_given` and `output` at the same
    /// instant and state.
    paths_apart: Cell<f64>,
    /// The model the controller was given, with k2 and k3: each Case II
    /// input integrated is checked against ẍ = −k2 ẋ, θ̈1 = −k3 θ̇1 in
    /// that model and in the plant's.
    believed: Option<(Params, f64, f64)>,
    /// (evaluations checked, worst residual in the believed model, worst
    /// residual in the plant's).
    case2: Cell<(u64, f64, f64)>,
}

impl<C: Controller> Controller for Spy<C> {
    fn output(&self, t: f64, s: &State) -> Output {
        self.inner.output(t, s)
    }

    fn output_given(&self, t: f64, s: &State, plant: &Terms) -> Output {
        let out = self.inner.output_given(t, s, plant);
        let [a, b] = self.peak.get();
        self.peak
            .set([a.max(out.u[0].abs()), b.max(out.u[1].abs())]);
        self.calls.set(self.calls.get() + 1);
        let other = self.inner.output(t, s).u;
        let apart = (0..2)
            .map(|i| (out.u[i] - other[i]).abs() / (1.0 + other[i].abs()))
            .fold(self.paths_apart.get(), f64::max);
        self.paths_apart.set(apart);
        if let Some((model, k2, k3)) = self.believed.filter(|_| out.law == SwingUp::CASE2) {
            // Relative to the size of the terms summed, so that rounding in
            // the rejected trial stages of a step (far from any physical
            // state) does not count.
            let residual = |t: &Terms| {
                let q = t.accel(out.u[0], out.u[1]);
                let m = &t.ainv;
                let size = |i: usize| {
                    1.0 + (m[i][0] * out.u[0]).abs() + (m[i][1] * out.u[1]).abs() + t.h[i].abs()
                };
                let cart = (q[0] + k2 * s.xd).abs() / size(0);
                let link = (q[1] + k3 * s.th1d).abs() / size(1);
                cart.max(link)
            };
            let (n, b, p) = self.case2.get();
            self.case2.set((
                n + 1,
                b.max(residual(&Terms::new(&model, s))),
                p.max(residual(plant)),
            ));
        }
        out
    }

    fn guards(&self, t: f64, s: &State) -> [f64; MAX_GUARDS] {
        self.inner.guards(t, s)
    }

    fn update(&mut self, t: f64, s: &State) -> bool {
        self.inner.update(t, s)
    }

    fn mode(&self) -> ModeId {
        self.inner.mode()
    }

    fn failure(&self) -> Option<&str> {
        self.inner.failure()
    }
}

struct PaperRun {
    result: Result<(), SimError>,
    rows: Vec<Sample>,
    metrics: Metrics,
    sim: Simulation<Spy<Realistic<SwingUp>>>,
}

impl PaperRun {
    fn controller(&self) -> &SwingUp {
        &self.sim.controller().inner.inner
    }
}

/// The paper's scenario on the paper's plant, with the controller believing
/// `believed` and seen through `realism`.
fn paper_run(believed: Params, realism: Realism, t_end: f64) -> PaperRun {
    let s0 = State::paper_initial();
    let c = Realistic::new(
        SwingUp::new(believed, Gains::default(), &s0).unwrap(),
        realism,
    )
    .unwrap();
    let spy = Spy {
        inner: c,
        peak: Cell::new([0.0; 2]),
        calls: Cell::new(0),
        paths_apart: Cell::new(0.0),
        believed: Some((believed, Gains::default().k2, Gains::default().k3)),
        case2: Cell::new((0, 0.0, 0.0)),
    };
    let mut sim = Simulation::new(Params::paper(), spy, s0, Options::default()).unwrap();
    let mut metrics = Metrics::new(0.01);
    let mut rows = Vec::new();
    let result = run(&mut sim, t_end, &mut metrics, Rows::Steps, |s| {
        rows.push(*s)
    });
    PaperRun {
        result,
        rows,
        metrics,
        sim,
    }
}

#[test]
fn saturation_bounds_the_inputs_the_plant_integrates() {
    let (u1_max, u2_max) = (40.0, 15.0);
    let sigma = [1e-5, 1e-4, 1e-4, 1e-3, 1e-4, 1e-3];
    for noise in [None, Some(NoiseSpec { sigma, seed: 5 })] {
        let realism = Realism {
            u1_max: Some(u1_max),
            u2_max: Some(u2_max),
            noise,
            ..Realism::default()
        };
        let r = paper_run(Params::paper(), realism, 4.0);
        r.result.as_ref().unwrap();
        let spy = r.sim.controller();
        assert!(spy.calls.get() > 1000, "{} evaluations", spy.calls.get());
        // What the plant integrated: within the limits, and at them.
        let [p1, p2] = spy.peak.get();
        assert!(
            p1 <= u1_max && p2 <= u2_max,
            "noise {}: the plant integrated |u1| = {p1}, |u2| = {p2}",
            noise.is_some()
        );
        assert!(p1 == u1_max && p2 == u2_max, "limits reached: {p1} {p2}");
        // The rows report what was integrated.
        assert!(
            spy.paths_apart.get() < 1e-12,
            "output_given and output differ by {:e}",
            spy.paths_apart.get()
        );
        assert!(r
            .rows
            .iter()
            .all(|s| s.u[0].abs() <= u1_max && s.u[1].abs() <= u2_max));
        assert!(r.metrics.max_abs_u1 == u1_max || r.metrics.max_abs_u2 == u2_max);
    }
    // Unlimited, the same run peaks far higher (braking is impulsive), so
    // the limits above did act.
    let free = paper_run(Params::paper(), Realism::default(), 4.0);
    let [p1, p2] = free.sim.controller().peak.get();
    assert!(p1 > 100.0 && p2 > 50.0, "unlimited peaks {p1} {p2}");
    assert!(free.metrics.max_abs_u1 > 100.0 && free.metrics.max_abs_u2 > 50.0);
}

#[test]
fn noise_with_the_same_seed_reproduces_the_run() {
    let sigma = [1e-4, 1e-3, 1e-3, 1e-2, 1e-3, 1e-2];
    let go = |seed| {
        let realism = Realism {
            noise: Some(NoiseSpec { sigma, seed }),
            ..Realism::default()
        };
        paper_run(Params::paper(), realism, 2.0).rows
    };
    let (a, b, c) = (go(7), go(7), go(8));
    assert_eq!(a, b, "same seed, same run");
    assert_ne!(a, c, "another seed, another run");
    // The noise has the requested size.
    let n = Noise::new(sigma, 3);
    let s0 = State::default();
    let var: f64 = (0..2000)
        .map(|k| n.apply(k as f64 * 0.0137, &s0).th1d.powi(2))
        .sum::<f64>()
        / 2000.0;
    assert!(
        (var.sqrt() / sigma[3] - 1.0).abs() < 0.25,
        "rms {} vs σ {}",
        var.sqrt(),
        sigma[3]
    );
}

/// The row of the run at a switch time (the two rows there share t and state).
fn row_at(rows: &[Sample], t: f64) -> &Sample {
    rows.iter().find(|s| s.t == t).expect("a row at the switch")
}

#[test]
fn model_mismatch_is_the_controllers_belief_and_not_the_plants() {
    // A uniformly denser link 2 (m2 and I2 both ×1.2): every term of E2 is
    // proportional to m2 or I2, so the controller's E2 is 1.2 times the
    // plant's at every state — and so is the E2T it computes.
    let f = 1.2;
    let mut believed = Params::paper();
    believed.m2 *= f;
    believed.i2 *= f;
    let r = paper_run(believed, Realism::default(), 2.0);
    r.result.as_ref().unwrap();
    let plant = Params::paper();
    let c = r.controller();
    assert!((c.e2_target() - f * energy::e2_target(&plant)).abs() < 1e-12);
    // The rows' E2 is the plant's.
    for s in &r.rows {
        assert_eq!(s.e2, energy::e2(&plant, &s.state));
    }
    let mut compared = 0;
    for m in c.maneuvers() {
        let row = row_at(&r.rows, m.t_start);
        assert!(
            (m.e2_before - f * row.e2).abs() < 1e-12,
            "at t = {}: controller's E2 {} vs plant's {} × {f}",
            m.t_start,
            m.e2_before,
            row.e2
        );
        compared += 1;
    }
    for e in c.events().iter().filter(|e| e.from == Mode::Brake.id()) {
        let m = c
            .maneuvers()
            .iter()
            .rev()
            .find(|m| m.t_start < e.t)
            .unwrap();
        let row = row_at(&r.rows, e.t);
        assert!(
            (m.e2_after - f * row.e2).abs() < 1e-12,
            "at t = {}: {} vs {} × {f}",
            e.t,
            m.e2_after,
            row.e2
        );
        compared += 1;
    }
    assert!(compared >= 4, "{compared} comparisons");
    // The inputs the plant integrated are the believed model's: its Case II
    // constraints hold in that model, not in the plant's.
    let (n, in_belief, in_plant) = r.sim.controller().case2.get();
    assert!(n > 100, "{n} Case II evaluations");
    assert!(in_belief < 1e-12, "believed model's residual {in_belief:e}");
    assert!(in_plant > 1e-3, "plant's residual {in_plant:e}");

    // A wrong cart mass is invisible to E2 (the cart is not part of link
    // 2) and, from the paper's rest start, to the swing-up: its laws ask
    // for ẍ = −k2 ẋ = 0, and the force that holds the cart still does not
    // depend on the cart's mass. Only LQR, designed for that cart, differs.
    let mut heavy_cart = Params::paper();
    heavy_cart.m0 *= 1.5;
    let wrong = paper_run(heavy_cart, Realism::default(), 3.0);
    let right = paper_run(Params::paper(), Realism::default(), 3.0);
    let (cw, cr) = (wrong.controller(), right.controller());
    assert_eq!(cw.maneuvers().len(), cr.maneuvers().len());
    for (a, b) in cw.maneuvers().iter().zip(cr.maneuvers()) {
        assert!((a.e2_before - b.e2_before).abs() < 1e-9, "{a:?} vs {b:?}");
        assert!((a.t_start - b.t_start).abs() < 1e-9, "{a:?} vs {b:?}");
    }
    let (tw, tr) = (wrong.metrics.t_lqr.unwrap(), right.metrics.t_lqr.unwrap());
    assert!((tw - tr).abs() < 1e-9, "hand-over at {tw} vs {tr}");
    let gap = |a: &State, b: &State| {
        let (a, b) = (a.to_array(), b.to_array());
        (0..6).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
    };
    let at = |r: &PaperRun, t: f64| r.rows.iter().find(|s| s.t >= t).unwrap().state;
    assert!(gap(&at(&wrong, tw), &at(&right, tr)) < 1e-8);
    let after = gap(wrong.sim.state(), right.sim.state());
    assert!(
        after > 1e-4,
        "LQR for another cart changes the catch: {after}"
    );
}

#[test]
fn a_short_rail_stops_the_run_with_a_message() {
    // The paper run moves the cart ~0.08 m during stabilisation.
    let realism = Realism {
        rail_half: Some(0.03),
        ..Realism::default()
    };
    let r = paper_run(Params::paper(), realism, 6.0);
    let rows = r.rows;
    let msg = r.result.expect_err("the run stops").to_string();
    assert!(msg.contains("end of the rail"), "{msg}");
    let last = rows.last().unwrap();
    assert!(
        (last.state.x.abs() - 0.03).abs() < 1e-6,
        "stopped at the end: x = {}",
        last.state.x
    );
}

#[test]
fn realism_values_are_checked_and_named() {
    // Named by the realism table's labels, as the app shows them.
    let c = || SwingUp::new(Params::paper(), Gains::default(), &State::paper_initial()).unwrap();
    for (r, field) in [
        (
            Realism {
                u1_max: Some(f64::NAN),
                ..Realism::default()
            },
            "u1 limit",
        ),
        (
            Realism {
                u2_max: Some(0.0),
                ..Realism::default()
            },
            "u2 limit",
        ),
        (
            Realism {
                rail_half: Some(-1.0),
                ..Realism::default()
            },
            "rail half-length",
        ),
        (
            Realism {
                noise: Some(NoiseSpec {
                    sigma: [0.0, f64::INFINITY, 0.0, 0.0, 0.0, 0.0],
                    seed: 1,
                }),
                ..Realism::default()
            },
            "σ",
        ),
    ] {
        let e = Realistic::new(c(), r).unwrap_err();
        assert!(e.to_string().contains(field), "{e}");
    }
}

/// A stop under sensor noise ends: sensors whose speeds never read both
/// under the rest thresholds (1e-4 m/s, rest_speed) at once held the
/// controller braking for ever (the scorecard's noise levels 0.01 and 0.03
/// did); the rest test now looks above the noise the scenario declares.
#[test]
fn a_stop_under_sensor_noise_ends() {
    let first_exit = |sigma: Option<[f64; 6]>| {
        let mut s = Preset::Robust.scenario();
        s.initial = State::from_array([0.0, 0.5, 1.3, 3.0, 0.2, -1.0]);
        s.realism.noise = sigma.map(|sigma| NoiseSpec { sigma, seed: 3 });
        s.t_end = 1.0;
        let mut sim = s.build().unwrap();
        let mut m = Metrics::new(s.peak_dt);
        run(&mut sim, s.t_end, &mut m, Rows::Steps, |_| {}).unwrap();
        let sup = &sim.controller().inner;
        let ev = sup.chosen().events();
        // A moving start brakes first.
        ev.first()
            .filter(|e| e.from == Mode::Stop.id())
            .map(|e| e.t)
    };
    let clean = first_exit(None).expect("a noise-free stop ends");
    let noisy = first_exit(Some([0.03, 0.3, 0.03, 0.3, 0.03, 0.3])).expect("a noisy stop ends");
    assert!(
        clean < 0.2 && noisy < 0.2,
        "stops ended at {clean} s and {noisy} s"
    );
}
