//! Recovery from any state (docs/design.md §5): seeded random starts from
//! the recovery box never drive E2 above its ceiling, a spinning link 2 is
//! slowed before link 1 is raised, removal manoeuvres only take energy out,
//! a push during LQR is re-caught and every catch is reported, and the
//! cart stays on a ±0.5 m rail in most runs.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use dipc::control::{Gains, Mode, SwingUp, ENERGY_CAP};
use dipc::model::{energy, Params, State};
use dipc::sim::run::{run, Rows};
use dipc::sim::{Metrics, Sample, Simulation};
use dipc::solver::Options;
use dipc::study::basin::StartBox;

/// Starts of the property test; `DIPC_RECOVERY_STARTS` runs more. In the
/// browser a test may not block the page for 20 s (the test runner's
/// webdriver gives up), so the wasm run takes a tenth of the starts.
fn starts() -> usize {
    let default = if cfg!(target_arch = "wasm32") {
        100
    } else {
        1000
    };
    std::env::var("DIPC_RECOVERY_STARTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

struct Run {
    samples: Vec<Sample>,
    metrics: Metrics,
    sim: Simulation<SwingUp>,
}

fn simulate(s0: State, t_end: f64) -> Run {
    let p = Params::paper();
    let c = SwingUp::new(p, Gains::default(), &s0).unwrap();
    let mut sim = Simulation::new(p, c, s0, Options::default()).unwrap();
    let mut metrics = Metrics::new(0.01);
    let mut samples = Vec::new();
    run(&mut sim, t_end, &mut metrics, Rows::Steps, |s| {
        samples.push(*s)
    })
    .unwrap();
    Run {
        samples,
        metrics,
        sim,
    }
}

/// The ceiling the issue states: max(E2 when the swing-up (re)starts, E2T)
/// raised by the supervisor's own cap, plus 1 % for the transient of the
/// stop that a capped raise ends in (the cart's brake exchanges a little
/// energy with link 2). Returns the first sample above it, if any.
fn first_above_ceiling(samples: &[Sample], e2t: f64) -> Option<(f64, f64, f64)> {
    let mut reference = samples[0].e2.max(e2t);
    let mut prev_mode = samples[0].mode;
    for s in samples {
        if s.mode == Mode::Stop.id() && prev_mode == Mode::Lqr.id() {
            reference = reference.max(s.e2);
        }
        prev_mode = s.mode;
        let ceiling = reference * (1.0 + ENERGY_CAP + 0.01);
        if s.mode != Mode::Lqr.id() && s.e2 > ceiling {
            return Some((s.t, s.e2, ceiling));
        }
    }
    None
}

#[test]
fn no_start_in_the_box_drives_e2_above_its_ceiling() {
    let p = Params::paper();
    let e2t = energy::e2_target(&p);
    let n = starts();
    let mut visited_remove = 0;
    for (i, s0) in StartBox::default().starts(7, n).into_iter().enumerate() {
        let r = simulate(s0, 6.0);
        if let Some((t, e2, ceiling)) = first_above_ceiling(&r.samples, e2t) {
            panic!("start {i} {s0:?}: E2 = {e2} J > {ceiling} J at t = {t}");
        }
        if r.samples.iter().any(|s| s.mode == Mode::Remove.id()) {
            visited_remove += 1;
        }
    }
    // The box holds link-2 speeds up to 40 rad/s: most starts need removal.
    assert!(visited_remove * 2 > n, "removal in {visited_remove} of {n}");
}

#[test]
fn a_removal_manoeuvre_never_adds_energy() {
    // Along Case I with k1 = −(1 + remove_gain), E2 − ½ m2 (1 + k1) l1² θ̇1²
    // is constant with the cart held: E2 never exceeds its value at the
    // manoeuvre's start (up to the cart's residual motion).
    let mut checked = 0;
    let n = if cfg!(target_arch = "wasm32") { 20 } else { 60 };
    for s0 in StartBox::default().starts(11, n) {
        let r = simulate(s0, 4.0);
        let mut start_e2 = None;
        for s in &r.samples {
            match (s.mode == Mode::Remove.id(), start_e2) {
                (true, None) => start_e2 = Some(s.e2),
                (true, Some(e0)) => {
                    // 1e-4 J: the cart's residual speed (< 0.1 mm/s, braked
                    // at 100/s) against link 2's joint force.
                    assert!(s.e2 <= e0 + 1e-4, "t = {}: E2 {} after {}", s.t, s.e2, e0);
                    checked += 1;
                }
                _ => start_e2 = None,
            }
        }
    }
    assert!(checked > 8 * n, "only {checked} removal samples checked");
}

// The starts as the issue typed them (1.5708 for π/2).
#[allow(clippy::approx_constant)]
#[test]
fn the_issues_cli_starts_now_stabilise_without_kilonewtons_in_the_raise() {
    let mut raised_samples = 0;
    for init in [
        [0.0, 0.0, 1.5708, 0.0, 0.0, 15.0],
        [0.0, 0.0, 1.5708, 0.0, 0.0, 30.0],
        [0.0, 0.0, 1.0, 3.0, 0.0, 25.0],
    ] {
        let r = simulate(State::from_array(init), 20.0);
        assert!(
            r.metrics.stabilised(),
            "{init:?}: final {:?}",
            r.sim.state()
        );
        assert!(
            r.metrics.max_e2 < 10.0,
            "{init:?}: max E2 {}",
            r.metrics.max_e2
        );
        // The peaks the name promises (issue 23): the raise (link 1 turned
        // to the upright by computed torque, the cart driven home) stays
        // far below a kilonewton, and every other mode of the recovery
        // (stop, removal, brake, catch) below one: the run's peaks as the
        // metrics report them too.
        let peak = |f: &dyn Fn(&Sample) -> bool| {
            r.samples
                .iter()
                .filter(|s| f(s))
                .map(|s| s.u[0].abs().max(s.u[1].abs()))
                .fold(0.0, f64::max)
        };
        raised_samples += r.samples.iter().filter(|s| s.law == SwingUp::RAISE).count();
        let raise_peak = peak(&|s| s.law == SwingUp::RAISE);
        // As in the spinning-link test below: a raise begun only once link
        // 2's energy is removed needs tens of newtons at most.
        assert!(raise_peak < 100.0, "{init:?}: raise peak {raise_peak}");
        let all_peak = peak(&|_| true);
        assert!(all_peak < 1000.0, "{init:?}: peak {all_peak}");
        assert!(
            r.metrics.max_abs_u1 < 1000.0 && r.metrics.max_abs_u2 < 1000.0,
            "{init:?}: metrics' peaks {} N, {} N·m",
            r.metrics.max_abs_u1,
            r.metrics.max_abs_u2
        );
    }
    // The third start (link 1 at 1 rad, 0.57 rad from the upright) raises.
    assert!(raised_samples > 10, "{raised_samples} raise samples");
}

/// Long runs: native only (a browser test may not block the page for 20 s).
#[cfg(not(target_arch = "wasm32"))]
mod long_runs {
    use std::f64::consts::FRAC_PI_2;

    use super::*;
    use dipc::control::{Controller, ControllerInput, ControllerKind, Supervisor};
    use dipc::model::kinematics::Body;
    use dipc::sim::Perturbation;

    #[test]
    fn a_spinning_link2_is_slowed_then_caught_from_any_link1_angle() {
        let p = Params::paper();
        for w in [15.0, 25.0, 40.0, -40.0] {
            for th1 in [-FRAC_PI_2, 0.0, 1.0, FRAC_PI_2, 2.5] {
                let s0 = State::from_array([0.0, 0.0, th1, 0.0, 0.0, w]);
                let r = simulate(s0, 30.0);
                assert!(
                    r.metrics.stabilised(),
                    "ω2 = {w}, θ1 = {th1}: not stabilised, final {:?}",
                    r.sim.state()
                );
                // No raise while link 2 still spins fast: its speed about the
                // pivot is bounded by the energy the raise may carry up.
                let raise_peak = r
                    .samples
                    .iter()
                    .filter(|s| s.law == SwingUp::RAISE)
                    .map(|s| s.u[0].abs().max(s.u[1].abs()))
                    .fold(0.0, f64::max);
                assert!(
                    raise_peak < 100.0,
                    "ω2 = {w}, θ1 = {th1}: raise peak {raise_peak}"
                );
                let e2_0 = energy::e2(&p, &s0);
                assert!(
                    r.metrics.max_e2 <= e2_0.max(energy::e2_target(&p)) * (1.0 + ENERGY_CAP) + 1e-3
                );
            }
        }
    }

    #[test]
    fn a_push_during_lqr_is_recaught_and_every_catch_is_reported() {
        let p = Params::paper();
        let s0 = State::paper_initial();
        let c = SwingUp::new(p, Gains::default(), &s0).unwrap();
        let mut sim = Simulation::new(p, c, s0, Options::default()).unwrap();
        let mut metrics = Metrics::new(0.01);
        let mut modes_after_push = Vec::new();
        run(&mut sim, 6.0, &mut metrics, Rows::Steps, |_| {}).unwrap();
        assert_eq!(metrics.catches.len(), 1, "one catch before the push");
        // A hard shove of link 2 at its tip (1.2 N·s: 24 N for 0.05 s)
        // throws it out of the catch region.
        let t0 = sim.next_edit_time();
        sim.add_perturbation(Perturbation::Push {
            body: Body::Tip2,
            t: t0,
            j: 1.2,
        })
        .unwrap();
        run(&mut sim, 40.0, &mut metrics, Rows::Steps, |s| {
            modes_after_push.push(s.mode)
        })
        .unwrap();
        assert!(
            modes_after_push.contains(&Mode::Stop.id()),
            "left LQR after the push"
        );
        assert!(metrics.catches.len() >= 2, "catches {:?}", metrics.catches);
        assert_eq!(metrics.t_lqr, Some(metrics.catches[0]));
        assert!(metrics.catches.windows(2).all(|w| w[0] < w[1]));
        assert!(metrics.stabilised(), "final {:?}", sim.state());
        assert_eq!(sim.controller().current().id().as_str(), "lqr");
    }

    #[test]
    fn most_random_starts_keep_the_cart_on_a_half_metre_rail() {
        let p = Params::paper();
        let (mut inside, n) = (0, 100);
        for s0 in StartBox::default().starts(3, n) {
            let input = ControllerInput::paper(s0);
            let su = Supervisor::new(ControllerKind::SWING_UP, &input).unwrap();
            let mut sim = Simulation::new(p, su, s0, Options::default()).unwrap();
            let mut m = Metrics::new(0.01);
            run(&mut sim, 12.0, &mut m, Rows::Steps, |_| {}).unwrap();
            if m.max_abs_x <= 0.5 {
                inside += 1;
            }
            assert!(sim.controller().failure().is_none());
        }
        assert!(inside >= 90, "{inside} of {n} within ±0.5 m");
    }

    #[test]
    fn a_drag_during_lqr_is_absorbed_without_kilonewtons() {
        // What a teacher does: pull link 2's tip (or joint 2) sideways for
        // a moment while LQR balances. The old controller answered with
        // 19–23 kN and a link 2 still spinning 12 s later.
        use dipc::model::kinematics::points;
        let p = Params::paper();
        let s0 = State::paper_initial();
        let mut checked = 0;
        for f in [[-20.0, 0.0], [20.0, -10.0], [10.0, 10.0], [-5.0, 0.0]] {
            for dur in [0.2, 0.5, 1.0] {
                for body in [Body::Tip2, Body::Joint2] {
                    let c = SwingUp::new(p, Gains::default(), &s0).unwrap();
                    let mut sim = Simulation::new(p, c, s0, Options::default()).unwrap();
                    sim.run_until(6.0, |_, _| {}).unwrap();
                    // The hand's spring pulls with f at first (at most 20 N).
                    let at = body.at(&points(&p, sim.state()));
                    let t0 = sim.next_edit_time();
                    let k = dipc::sim::perturb::DRAG_SPRING;
                    sim.add_perturbation(Perturbation::Drag {
                        body,
                        t0,
                        t1: t0 + dur,
                        x: at[0] + f[0] / k,
                        y: at[1] + f[1] / k,
                    })
                    .unwrap();
                    let mut peak = 0.0f64;
                    while sim.t() < 36.0 {
                        sim.step(36.0).unwrap();
                        peak = peak.max(sim.output().u[0].abs());
                    }
                    let e = sim.state().upright_error();
                    assert!(
                        e.iter().all(|v| v.abs() < 1e-2),
                        "{f:?} for {dur} s on {body:?}: final {e:?}"
                    );
                    assert!(
                        peak < 1000.0,
                        "{f:?} for {dur} s on {body:?}: |u1| {peak} N"
                    );
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, 24);
    }
}
