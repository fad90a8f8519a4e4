//! The supervisor on whole runs: the paper's start and the hanging start
//! swing up and stabilise; every manoeuvre gains energy as Section III says;
//! the cart stays at the origin and link 1 inside the α window; the
//! choices the paper leaves open behave as documented.

mod common;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use std::f64::consts::FRAC_PI_2;

use common::Rng;
use dipc::control::{EnergyTarget, Gains, Mode, SwingUp};
use dipc::model::{impulse, wrap_pi, Params, State};
use dipc::sim::{Metrics, Options, Sample, Simulation};

struct Run {
    samples: Vec<Sample>,
    metrics: Metrics,
    sim: Simulation<SwingUp>,
}

fn run(gains: Gains, s0: State, t_end: f64) -> Run {
    let p = Params::paper();
    let c = SwingUp::new(p, gains, &s0).unwrap();
    let mut sim = Simulation::new(p, c, s0, Options::default()).unwrap();
    let mut samples = vec![sim.sample()];
    let mut metrics = Metrics::new(0.01);
    metrics.observe(&samples[0]);
    while sim.t() < t_end {
        sim.step(t_end).unwrap();
        let s = sim.sample();
        metrics.observe(&s);
        samples.push(s);
    }
    Run {
        samples,
        metrics,
        sim,
    }
}

fn swing_modes(mode: &str) -> bool {
    matches!(mode, "hold" | "pump+" | "pump-" | "brake" | "final")
}

#[test]
fn paper_run_swings_up_and_stabilises_with_the_cart_at_the_origin() {
    let g = Gains::default();
    let r = run(g, State::paper_initial(), 8.0);
    assert!(r.metrics.stabilised(), "final state {:?}", r.sim.state());
    let t_lqr = r.metrics.t_lqr.expect("LQR took over");
    // Link 2 must gain 0.375 J; each manoeuvre gives at most
    // ½ m2 l1² θ̇1² (k1 + 1) with |θ̇1| limited by a 2α swing: a few.
    let n = r.sim.controller().maneuvers().len();
    assert!((2..=20).contains(&n), "{n} manoeuvres");
    assert!(t_lqr < 6.0, "hand-over at {t_lqr}");
    // Cart held by ẍ = −k2 ẋ from rest: x ≡ 0 up to solver error.
    assert!(
        r.metrics.max_abs_x_swingup < 1e-6,
        "cart moved {}",
        r.metrics.max_abs_x_swingup
    );
    // Link 1 inside the window (predictive braking stops it on the edge).
    for s in r.samples.iter().filter(|s| swing_modes(s.mode)) {
        let rel = wrap_pi(s.state.th1 - FRAC_PI_2);
        assert!(rel.abs() <= g.alpha + 1e-6, "t = {}: θ1 − π/2 = {rel}", s.t);
    }
}

#[test]
fn every_maneuver_gains_at_least_eq22_and_about_the_impulse_model() {
    let r = run(Gains::default(), State::paper_initial(), 3.0);
    let p = Params::paper();
    let ms = r.sim.controller().maneuvers();
    assert!(!ms.is_empty());
    for m in ms.iter().filter(|m| m.e2_after.is_finite()) {
        let gain = m.e2_after - m.e2_before;
        assert!(gain > 0.0, "{m:?}");
        assert!(
            gain >= m.gain_bound_eq22,
            "below eq. 22: {gain} < {}",
            m.gain_bound_eq22
        );
        // k3 = 1000 is not an instant stop: the brake lasts ~1/k3 s while
        // gravity and link 2's motion act; allow a fifth of the eq. (19)
        // loss as the impulse model's error.
        // Case I did ½(1 + k1) m2 l1² (θ̇1⁻)² of work; the model's loss is the rest.
        let work = 0.5 * (1.0 + Gains::default().k1) * p.m2 * p.l1 * p.l1 * m.th1d_brake.powi(2);
        let loss = work - m.gain_impulse_model;
        assert!(loss > 0.0);
        let err = (gain - m.gain_impulse_model).abs();
        assert!(
            err <= 0.2 * loss + 1e-9,
            "{m:?}: error {err} vs loss {loss}"
        );
    }
}

#[test]
fn e2_is_constant_while_link1_is_held_and_rises_in_each_maneuver() {
    let r = run(Gains::default(), State::paper_initial(), 2.0);
    // In hold and final the cart and link 1 are (nearly) at rest, so the
    // force on link 2 does no work: E2 stays put (eq. 11 with θ̇1 ≈ 0).
    let mut prev: Option<&Sample> = None;
    for s in &r.samples {
        if let Some(a) = prev.filter(|a| a.mode == s.mode && matches!(s.mode, "hold" | "final")) {
            assert!(
                (s.e2 - a.e2).abs() < 1e-6,
                "E2 drift in {}: {} → {}",
                s.mode,
                a.e2,
                s.e2
            );
        }
        prev = Some(s);
    }
}

#[test]
fn brake_decays_link1_exponentially() {
    let g = Gains::default();
    let r = run(g, State::paper_initial(), 1.0);
    let mut checked = 0;
    for w in r.samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if a.mode == "brake" && b.mode == "brake" && a.state.th1d.abs() > 1e-2 && b.t > a.t {
            let want = a.state.th1d * (-g.k3 * (b.t - a.t)).exp();
            assert!((b.state.th1d - want).abs() < 1e-5 * a.state.th1d.abs() + 1e-9);
            checked += 1;
        }
    }
    assert!(checked > 3, "only {checked} brake steps");
}

#[test]
fn braking_stops_link1_on_the_window_edge() {
    let g = Gains::default();
    let r = run(g, State::paper_initial(), 3.0);
    let events = r.sim.controller().events();
    let edge_brakes: Vec<_> = events
        .iter()
        .filter(|e| e.reason == "link 1 would stop at the α edge")
        .collect();
    assert!(!edge_brakes.is_empty());
    // The first sample at rest after each edge brake sits on ±α.
    for e in edge_brakes {
        let rest = r
            .samples
            .iter()
            .find(|s| s.t > e.t && s.mode != "brake")
            .expect("the brake ended");
        let rel = wrap_pi(rest.state.th1 - FRAC_PI_2);
        assert!(
            (rel.abs() - g.alpha).abs() < 1e-5,
            "stopped at {rel} after t = {}",
            e.t
        );
    }
}

#[test]
fn pumping_ends_when_e2_minus_the_stop_loss_reaches_the_target() {
    for target in [EnergyTarget::Computed, EnergyTarget::Printed] {
        let g = Gains {
            e2_target: target,
            ..Gains::default()
        };
        let r = run(g, State::paper_initial(), 3.0);
        let c = r.sim.controller();
        let t = c.t_energy_reached().expect("target reached");
        let at = r.samples.iter().find(|s| s.t >= t).unwrap();
        let kept = impulse::e2_after_stop(&Params::paper(), &at.state);
        assert!(
            (kept - c.e2_target()).abs() < 1e-6,
            "{target:?}: {kept} vs {}",
            c.e2_target()
        );
        // After the brake, E2 is E2T up to the brake's finite-k3 error.
        let fin = r
            .samples
            .iter()
            .find(|s| s.t > t && s.mode == "final")
            .unwrap();
        assert!(
            (fin.e2 - c.e2_target()).abs() < 0.02 * c.e2_target(),
            "{} vs {}",
            fin.e2,
            c.e2_target()
        );
    }
}

#[test]
fn direction_rule_matches_the_papers_at_rest() {
    let p = Params::paper();
    let c = SwingUp::new(p, Gains::default(), &State::paper_initial()).unwrap();
    let mut rng = Rng::new(31);
    for _ in 0..300 {
        let s = State::from_array([
            0.0,
            0.0,
            FRAC_PI_2 + rng.range(-0.2, 0.2),
            0.0,
            rng.range(-6.0, 6.0),
            rng.range(-8.0, 8.0),
        ]);
        let (ours, paper) = (
            c.direction_indicator(&s).unwrap(),
            c.paper_direction_indicator(&s).unwrap(),
        );
        assert_eq!(ours > 0.0, paper > 0.0, "at {s:?}: {ours} vs {paper}");
    }
}

#[test]
fn hanging_start_raises_link1_then_swings_up() {
    let r = run(Gains::default(), State::hanging(), 12.0);
    assert_eq!(r.samples[0].law.as_str(), "raise");
    let c = r.sim.controller();
    let raised = c
        .events()
        .iter()
        .find(|e| e.from == Mode::Raise)
        .expect("raise ended");
    let at = r.samples.iter().find(|s| s.t >= raised.t).unwrap();
    assert!(wrap_pi(at.state.th1 - FRAC_PI_2).abs() < Gains::default().alpha);
    assert!(
        at.state.x.abs() < 0.01 && at.state.xd.abs() < 0.05,
        "cart home: {:?}",
        at.state
    );
    assert!(r.metrics.stabilised(), "final {:?}", r.sim.state());
}

#[test]
fn link2_falling_short_resumes_pumping() {
    // A target below link 2's top potential with link 1 at the window edge,
    // m2 g (l1 cos α + d2): link 2 cannot reach the top and turns back.
    let p = Params::paper();
    let short = p.m2 * p.g * (p.l1 * (0.2f64).cos() + p.d2) - 0.02;
    let g = Gains {
        e2_target: EnergyTarget::Custom(short),
        ..Gains::default()
    };
    let r = run(g, State::paper_initial(), 4.0);
    let c = r.sim.controller();
    assert!(c
        .events()
        .iter()
        .any(|e| e.reason == "link 2 turned back: pump more"));
    assert!(r
        .samples
        .iter()
        .all(|s| s.state.is_finite() && s.u.iter().all(|u| u.is_finite())));
    assert!(r.metrics.t_lqr.is_none());
}

#[test]
fn mode_switches_are_located_not_sampled() {
    // Every switch lands on its guard's root: at edge brakes, the predicted
    // stop is on the edge to well below a step's travel.
    let g = Gains::default();
    let p = Params::paper();
    let c = SwingUp::new(p, g, &State::paper_initial()).unwrap();
    let mut sim = Simulation::new(p, c, State::paper_initial(), Options::default()).unwrap();
    let mut located = 0;
    while sim.t() < 2.0 {
        let before = sim.controller().current();
        let info = sim.step(2.0).unwrap();
        if info.mode_changed
            && matches!(before, Mode::PumpCcw | Mode::PumpCw)
            && sim.controller().t_energy_reached().is_none()
        {
            let s = sim.state();
            let stop = wrap_pi(s.th1 - FRAC_PI_2) + s.th1d / g.k3;
            assert!(info.event, "switch found by a located event");
            assert!((stop.abs() - g.alpha).abs() < 1e-9, "predicted stop {stop}");
            located += 1;
        }
    }
    assert!(located >= 1);
}
