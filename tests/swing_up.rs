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

use common::{assert_lqr_travel_bounded, hard_stop, Rng};
use dipc::control::lqr::{PREDICT_DT, PREDICT_HORIZON};
use dipc::control::{Controller, EnergyTarget, Gains, Lqr, Mode, ModeId, Output, SwingUp};
use dipc::model::{energy, wrap_pi, Params, State};
use dipc::sim::{Metrics, Sample, Simulation};
use dipc::solver::Options;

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

fn swing_modes(mode: ModeId) -> bool {
    [
        Mode::Hold,
        Mode::PumpCcw,
        Mode::PumpCw,
        Mode::Brake,
        Mode::Final,
    ]
    .iter()
    .any(|m| m.id() == mode)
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
    // Every switch is counted, and all are kept below the log's 4096.
    let c = r.sim.controller();
    assert_eq!(c.event_count(), c.events().len() as u64);
    assert!(
        c.event_count() > n as u64,
        "a stop and a switch per manoeuvre"
    );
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
    let mut checked = 0;
    for m in ms.iter().filter(|m| m.e2_after.is_finite()) {
        checked += 1;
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
    // Link 2 must gain 0.375 J from the paper's start; with |θ̇1| limited
    // by a swing of at most 2α, no single manoeuvre gives that much.
    assert!(checked >= 2, "only {checked} finished manoeuvres checked");
}

#[test]
fn e2_is_constant_while_link1_is_held_and_rises_in_each_maneuver() {
    let r = run(Gains::default(), State::paper_initial(), 2.0);
    // In hold and final the cart and link 1 are (nearly) at rest, so the
    // force on link 2 does no work: E2 stays put (eq. 11 with θ̇1 ≈ 0).
    let mut prev: Option<&Sample> = None;
    let (mut hold, mut fin) = (0, 0);
    for s in &r.samples {
        if let Some(a) = prev
            .filter(|a| a.mode == s.mode && [Mode::Hold.id(), Mode::Final.id()].contains(&s.mode))
        {
            *if s.mode == Mode::Hold.id() {
                &mut hold
            } else {
                &mut fin
            } += 1;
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
    // Holds between manoeuvres and the final swing of link 2 (~0.5 s)
    // both span many steps.
    assert!(
        hold >= 10 && fin >= 10,
        "compared {hold} hold and {fin} final steps"
    );
    // Each manoeuvre raises E2: the held levels climb, hold after hold.
    let mut levels: Vec<f64> = Vec::new();
    let mut prev_mode = None;
    for s in &r.samples {
        if [Mode::Hold.id(), Mode::Final.id()].contains(&s.mode) && Some(s.mode) != prev_mode {
            levels.push(s.e2);
        }
        prev_mode = Some(s.mode);
    }
    assert!(levels.len() >= 3, "held levels {levels:?}");
    assert!(
        levels.windows(2).all(|w| w[1] > w[0]),
        "E2 did not rise in every manoeuvre: {levels:?}"
    );
}

#[test]
fn brake_decays_link1_exponentially() {
    let g = Gains::default();
    let r = run(g, State::paper_initial(), 1.0);
    let mut checked = 0;
    for w in r.samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if a.mode == Mode::Brake.id()
            && b.mode == Mode::Brake.id()
            && a.state.th1d.abs() > 1e-2
            && b.t > a.t
        {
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
    assert!(edge_brakes.len() >= 2, "{} edge brakes", edge_brakes.len());
    // Where the controller's own brake and hold left link 1 when the next
    // manoeuvre (or the final swing) starts: on ±α. Link 1 is then at rest
    // to |θ̇1| ≤ rest_speed; what it may still travel under the hold's
    // θ̈1 = −k3 θ̇1 is |θ̇1|/k3 at most.
    for e in &edge_brakes {
        let next = r
            .samples
            .iter()
            .find(|s| {
                s.t > e.t
                    && [Mode::PumpCcw.id(), Mode::PumpCw.id(), Mode::Final.id()].contains(&s.mode)
            })
            .expect("the next manoeuvre started");
        let rel = wrap_pi(next.state.th1 - FRAC_PI_2);
        let tol = 1e-8 + next.state.th1d.abs() / g.k3;
        assert!(
            (rel.abs() - g.alpha).abs() < tol,
            "at rest at {rel}, {:e} off the edge, after the brake at t = {}",
            rel.abs() - g.alpha,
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
        // What link 2 keeps if link 1 is stopped there, measured without
        // the impulse model: the oracle brake simulated at k3 = 1e4 and
        // 1e5, whose error falls as 1/k3 (tests/impulse.rs), extrapolated
        // to the instant stop.
        let p = Params::paper();
        let kept = |k3: f64| energy::e2(&p, &hard_stop(&p, &at.state, k3));
        let (e4, e5) = (kept(1e4), kept(1e5));
        let instant = e5 + (e5 - e4) / 9.0;
        assert!(
            (instant - c.e2_target()).abs() < 1e-6 * c.e2_target(),
            "{target:?}: an instant stop keeps {instant} J (k3 = 1e4: {e4}, 1e5: {e5}), E2T = {}",
            c.e2_target()
        );
        // After the brake, E2 is E2T up to the brake's finite-k3 error.
        let fin = r
            .samples
            .iter()
            .find(|s| s.t > t && s.mode == Mode::Final.id())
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
        .find(|e| e.from == Mode::Raise.id())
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
fn the_raise_hands_over_only_with_the_cart_home() {
    // A short raise from away from home or moving ends its schedule with
    // the cart elsewhere: it goes on until the cart is within 1 cm and
    // 5 cm/s, then holds.
    let gains = Gains {
        raise_time: 1.0,
        ..Gains::default()
    };
    for (x, xd) in [(0.3, 0.0), (0.0, 0.8), (-0.2, 0.4)] {
        let mut s0 = State::hanging();
        (s0.x, s0.xd) = (x, xd);
        let r = run(gains, s0, 6.0);
        let events = r.sim.controller().events();
        let held = events
            .iter()
            .filter(|e| e.from == Mode::Raise.id() && e.to == Mode::Hold.id());
        let mut count = 0;
        for e in held {
            count += 1;
            let at = r.samples.iter().find(|s| s.t >= e.t).unwrap().state;
            assert!(
                at.x.abs() <= 0.01 + 1e-6 && at.xd.abs() <= 0.05 + 1e-6,
                "from x = {x}, ẋ = {xd}: held at {} with the cart at {at:?}",
                e.t
            );
        }
        assert!(count > 0, "from x = {x}, ẋ = {xd}: never held: {events:?}");
    }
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
            assert!(info.event, "switch found by a located event");
            // Where link 1 comes to rest from the switch under the brake's
            // θ̈1 = −k3 θ̇1, simulated by the oracle brake (no formula).
            let rest = hard_stop(&p, sim.state(), g.k3);
            let stop = wrap_pi(rest.th1 - FRAC_PI_2);
            assert!(
                (stop.abs() - g.alpha).abs() < 1e-9,
                "link 1 rests at {stop}, {:e} off the edge",
                stop.abs() - g.alpha
            );
            located += 1;
        }
    }
    // Four manoeuvres in the paper's run, three ending at an edge.
    assert!(located >= 2, "{located} edge brakes located");
}

#[test]
fn cart_travel_is_bounded_during_the_raise_and_after_the_hand_over() {
    let g = Gains::default();
    let offset = 0.3;
    for (name, s0) in [
        ("paper", State::paper_initial()),
        ("hanging", State::hanging()),
        ("hanging, cart off centre", {
            let mut s = State::hanging();
            s.x = offset;
            s
        }),
    ] {
        let r = run(g, s0, 12.0);
        let c = r.sim.controller();
        let t_lqr = r
            .metrics
            .t_lqr
            .unwrap_or_else(|| panic!("{name}: no hand-over"));
        let before: Vec<&Sample> = r.samples.iter().filter(|s| s.t < t_lqr).collect();
        if s0.x == 0.0 {
            // From rest at the origin every law before LQR imposes a cart
            // acceleration that vanishes at rest at the origin (ẍ = −k2 ẋ,
            // or the raise's return home): the cart never moves.
            let moved = before.iter().map(|s| s.state.x.abs()).fold(0.0, f64::max);
            assert!(
                moved < 1e-6,
                "{name}: cart moved {moved} m before the hand-over"
            );
        } else {
            // From rest off centre, the raise returns the cart home without
            // overshoot: never farther out than the start, never across
            // the origin by more than the home tolerance, and home at the
            // end of the raise.
            let raise: Vec<&&Sample> = before
                .iter()
                .filter(|s| s.mode == Mode::Raise.id())
                .collect();
            assert!(raise.len() > 10, "{name}: {} raise samples", raise.len());
            for s in &raise {
                assert!(
                    s.state.x <= offset + 1e-9 && s.state.x >= -0.01,
                    "{name}: t = {}: x = {} during the raise",
                    s.t,
                    s.state.x
                );
            }
            let end = before
                .iter()
                .find(|s| s.t > raise.last().unwrap().t)
                .unwrap();
            assert!(
                end.state.x.abs() < 0.01,
                "{name}: cart at {} after the raise",
                end.state.x
            );
        }
        // After each catch, LQR keeps the cart inside the ellipsoid bound
        // of its Lyapunov function (with room for the nonlinearity), and
        // for the paper's pendulum inside a ±0.5 m rail.
        assert!(assert_lqr_travel_bounded(name, c, &r.samples) >= 1);
        let worst = r
            .samples
            .iter()
            .filter(|s| s.t >= t_lqr)
            .map(|s| s.state.x.abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 0.5,
            "{name}: the cart travelled {worst} m after the hand-over"
        );
        assert!(r.metrics.stabilised(), "{name}: final {:?}", r.sim.state());
    }
}

/// u = −K e of one LQR, alone: the plant the prediction linearises.
#[derive(Clone, Debug)]
struct Alone(Lqr);

impl Controller for Alone {
    fn output(&self, _t: f64, s: &State) -> Output {
        self.0.output(s)
    }

    fn mode(&self) -> ModeId {
        Mode::Lqr.id()
    }
}

/// The upright plus a small error.
fn near_upright(e: [f64; 6]) -> State {
    let u = State::upright().to_array();
    State::from_array(std::array::from_fn(|i| u[i] + e[i]))
}

#[test]
fn predicted_travel_is_the_closed_loops_largest_cart_excursion() {
    let p = Params::paper();
    let lqr = Lqr::design(&p, &Gains::default().lqr).unwrap();
    assert_eq!(lqr.predicted_travel(&State::upright()), 0.0);
    // The cart at the origin: all the travel is the catch's doing.
    let e = [0.0, -1e-3, 3e-3, 1e-2, -2e-3, -2e-2];
    let travel = lqr.predicted_travel(&near_upright(e));
    assert!(travel >= e[0].abs());
    // The closed loop is linear: twice the error, twice the travel.
    let twice = lqr.predicted_travel(&near_upright(e.map(|v| 2.0 * v)));
    assert!(
        (twice - 2.0 * travel).abs() < 1e-9 * travel,
        "{twice} vs 2·{travel}"
    );
    // The nonlinear plant under the same law, read on the prediction's
    // grid over its horizon: this small an error moves it as the linear
    // model says (to 1 %).
    let s0 = near_upright(e);
    let mut sim = Simulation::new(p, Alone(lqr), s0, Options::default()).unwrap();
    let mut m = Metrics::new(0.01);
    let mut peak = 0.0f64;
    dipc::sim::run::run(
        &mut sim,
        PREDICT_HORIZON,
        &mut m,
        dipc::sim::run::Rows::Grid(PREDICT_DT),
        |r| peak = peak.max(r.state.x.abs()),
    )
    .unwrap();
    assert!(
        (peak - travel).abs() < 0.01 * travel,
        "simulated {peak} m, predicted {travel} m"
    );
    assert!(travel > 1e-4, "{travel} m");
}

/// The designed LQR and the rail-shaped one a catch may switch to (100×
/// the weight on x, as the module doc of `swing_up` says).
fn catch_lqrs(gains: &Gains) -> (Lqr, Lqr) {
    let p = Params::paper();
    let designed = Lqr::design(&p, &gains.lqr).unwrap();
    let mut w = gains.lqr;
    w.q[0] *= 100.0;
    (designed, Lqr::design(&p, &w).unwrap())
}

/// A run from `s0` with `gains`, stepped until the first hand-over
/// decision: entering LQR, or leaving final otherwise (a re-centre).
fn to_first_catch(gains: Gains, s0: State) -> Simulation<SwingUp> {
    let p = Params::paper();
    let c = SwingUp::new(p, gains, &s0).unwrap();
    let mut sim = Simulation::new(p, c, s0, Options::default()).unwrap();
    let mut was_final = false;
    while sim.t() < 10.0 {
        sim.step(10.0).unwrap();
        let m = sim.controller().current();
        if m == Mode::Lqr || (was_final && m != Mode::Final) {
            return sim;
        }
        was_final = m == Mode::Final;
    }
    panic!("no hand-over decision by 10 s");
}

fn assert_output(got: [f64; 2], want: [f64; 2], what: &str) {
    assert!(
        (got[0] - want[0]).abs() < 1e-9 && (got[1] - want[1]).abs() < 1e-9,
        "{what}: u {got:?}, expected {want:?}"
    );
}

#[test]
fn a_catch_takes_the_designed_lqr_within_80_percent_of_the_rail_else_the_rail_lqr() {
    let gains = |catch_rail| Gains {
        catch_rail,
        ..Gains::default()
    };
    let (designed, rail) = catch_lqrs(&Gains::default());
    // The paper's catch with a long rail: the designed LQR.
    let wide = to_first_catch(gains(2.0), State::paper_initial());
    let s = *wide.state();
    assert_eq!(wide.controller().current(), Mode::Lqr);
    assert_output(wide.output().u, designed.output(&s).u, "2 m rail");
    let (d, r) = (designed.predicted_travel(&s), rail.predicted_travel(&s));
    assert!(r < d, "the rail LQR keeps the cart nearer: {r} vs {d}");
    // catch_rail plays no part before the catch: the same decision state
    // whatever the rail, so the rail decides which LQR catches.
    for (k, want, what) in [
        (1.01, &designed, "the designed LQR's travel within 80 %"),
        (0.99, &rail, "the designed LQR's travel just past 80 %"),
    ] {
        let cr = d / 0.8 * k;
        assert!(r <= 0.8 * cr && cr >= 0.05);
        let sim = to_first_catch(gains(cr), State::paper_initial());
        assert_eq!((sim.t(), *sim.state()), (wide.t(), s), "{what}");
        assert_eq!(sim.controller().current(), Mode::Lqr, "{what}");
        assert_output(sim.output().u, want.output(&s).u, what);
    }
    assert!(
        (designed.output(&s).u[1] - rail.output(&s).u[1]).abs() > 0.1,
        "the two LQRs must differ here for the check to mean anything"
    );
    // Caught by the rail LQR, the run stays on the rail and balances.
    let cr = d / 0.8 * 0.99;
    let r = run(gains(cr), State::paper_initial(), 12.0);
    assert!(r.metrics.stabilised());
    let lqr_x = r
        .samples
        .iter()
        .filter(|s| s.mode == Mode::Lqr.id())
        .map(|s| s.state.x.abs())
        .fold(0.0, f64::max);
    assert!(lqr_x <= cr, "|x| {lqr_x} m in LQR on a {cr} m rail");
}

#[test]
fn a_catch_neither_lqr_keeps_on_the_rail_re_centres_link_1_first() {
    // Link 1 held 0.57 rad off the upright (α = 0.6): at the first
    // hand-over both LQRs would run the cart past 80 % of a 5 cm rail.
    let gains = Gains {
        catch_rail: 0.05,
        alpha: 0.6,
        ..Gains::default()
    };
    let s0 = State {
        th1: 1.0,
        ..State::paper_initial()
    };
    let (designed, rail) = catch_lqrs(&gains);
    let sim = to_first_catch(gains, s0);
    let (t, s) = (sim.t(), *sim.state());
    let limit = 0.8 * gains.catch_rail;
    assert!(designed.predicted_travel(&s) > limit && rail.predicted_travel(&s) > limit);
    assert_eq!(sim.controller().current(), Mode::Stop);
    let last = sim.controller().events().last().unwrap();
    assert!(last.reason.contains("re-centre"), "{last:?}");
    // With a 20 cm rail the same decision is a catch.
    let roomy = to_first_catch(
        Gains {
            catch_rail: 0.2,
            ..gains
        },
        s0,
    );
    assert_eq!((roomy.t(), *roomy.state()), (sim.t(), s));
    assert_eq!(roomy.controller().current(), Mode::Lqr);
    // The re-centred run: a raise puts link 1 upright, and the later catch
    // fits the rail.
    let r = run(gains, s0, 20.0);
    assert!(r.metrics.stabilised(), "final {:?}", r.sim.state());
    let after = |m: Mode| r.samples.iter().position(|x| x.t > t && x.mode == m.id());
    let (raise, catch) = (after(Mode::Raise).unwrap(), after(Mode::Lqr).unwrap());
    assert!(raise < catch);
    let c = r.samples[catch].state;
    assert!(designed.predicted_travel(&c).min(rail.predicted_travel(&c)) <= limit);
}
