//! The sampled rig (issue 15): a zero-order hold between samples, the
//! continuous limit at a fast rate, a pure delay as a shift in time, the
//! k3·T limit of the impulsive brake, and encoders reading on their grid.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use std::cell::RefCell;

use dipc::control::{Controller, Law, ModeId, Output, Realism, Realistic, REALISM_FIELDS};
use dipc::model::State;
use dipc::sim::run::{run, Rows};
use dipc::sim::{Metrics, Preset, Sample, Scenario};

/// The paper's scenario with the controller sampled at `rate` (Hz).
fn sampled(rate: f64) -> Scenario {
    let mut s = Preset::Paper.scenario();
    s.realism.control_rate = Some(rate);
    s
}

/// Every row of a run of `scn` (`rows` of them), its metrics, and whether
/// it ran to the end (a diverging run stops early).
fn run_rows(scn: &Scenario, kind: Rows) -> (Vec<Sample>, Metrics, bool) {
    let mut sim = scn.build().unwrap();
    let mut m = Metrics::new(scn.peak_dt);
    let mut out = Vec::new();
    let ok = run(&mut sim, scn.t_end, &mut m, kind, |s| out.push(*s)).is_ok();
    (out, m, ok)
}

/// A run's rows at every step and its metrics; it must not diverge.
fn rows(scn: &Scenario) -> (Vec<Sample>, Metrics) {
    let (r, m, ok) = run_rows(scn, Rows::Steps);
    assert!(ok, "the run diverged");
    (r, m)
}

#[test]
fn between_two_samples_the_inputs_do_not_change() {
    let rate = 1000.0;
    // A grid ten times finer than the samples, read through the dense
    // output as `--csv-dt` does.
    let (rows, _, ok) = run_rows(&sampled(rate), Rows::Grid(1e-4));
    assert!(ok);
    let mut pairs = 0;
    for w in rows.windows(2) {
        // Rows at one sample instant are its two sides; skip those pairs.
        if w[1].t == w[0].t {
            continue;
        }
        // A grid row at a sample instant is read just before the sample
        // (the old side), so holds are the intervals (t_k, t_k+1].
        let k = |t: f64| (t * rate - 1e-6).ceil();
        if k(w[0].t) == k(w[1].t) {
            assert_eq!(w[0].u, w[1].u, "u changed inside a hold at t = {}", w[1].t);
            pairs += 1;
        }
    }
    assert!(pairs > 30_000, "only {pairs} pairs inside holds");
    // And it does change from sample to sample.
    let changes = rows.windows(2).filter(|w| w[0].u != w[1].u).count();
    assert!(changes > 1000, "{changes} changes");
}

#[test]
fn at_20_khz_the_hand_over_is_within_50_ms_of_the_continuous_run() {
    let (_, cont) = rows(&Preset::Paper.scenario());
    let (_, fast) = rows(&sampled(20_000.0));
    let (a, b) = (cont.t_lqr.unwrap(), fast.t_lqr.unwrap());
    assert!((a - b).abs() < 0.05, "continuous {a} s, 20 kHz {b} s");
    assert!(fast.stabilised());
}

#[test]
fn the_brake_fails_when_k3_times_t_reaches_2() {
    // θ̇1 ← (1 − k3·T)·θ̇1 per sample: deadbeat at k3·T = 1, unstable past 2.
    let k3 = Preset::Paper.scenario().gains.k3;
    let (_, at_one) = rows(&sampled(k3));
    let (_, past_two, ran) = run_rows(&sampled(k3 / 2.5), Rows::Steps);
    assert!(at_one.stabilised(), "k3·T = 1");
    assert!(
        !(ran && past_two.stabilised()),
        "k3·T = 2.5 swung up anyway"
    );
}

/// Inputs that are a known function of time only.
#[derive(Clone, Debug)]
struct Wave;

impl Controller for Wave {
    fn output(&self, t: f64, _s: &State) -> Output {
        Output {
            u: [libm::sin(7.0 * t), libm::cos(3.0 * t)],
            law: Law::CONSTANT,
        }
    }

    fn mode(&self) -> ModeId {
        ModeId::CONSTANT
    }
}

/// The applied input of `wave` through `realism` at `probe` instants,
/// stepping its breakpoints as the simulation would.
fn applied(realism: Realism, probe: &[f64]) -> Vec<[f64; 2]> {
    let mut c = Realistic::new(Wave, realism).unwrap();
    let s = State::hanging();
    c.start(0.0, &s);
    probe
        .iter()
        .map(|&t| {
            while c.breakpoint() <= t {
                let b = c.breakpoint();
                c.update(b, &s);
            }
            c.output(t, &s).u
        })
        .collect()
}

#[test]
fn a_pure_delay_shifts_the_inputs_by_the_delay() {
    let rate = 2000.0;
    let delay = 0.0037;
    let rig = Realism {
        control_rate: Some(rate),
        ..Realism::default()
    };
    // Probe between breakpoints: a quarter period past a delayed sample.
    let probe: Vec<f64> = (0..400).map(|i| delay + (i as f64 + 0.25) / rate).collect();
    let shifted: Vec<f64> = probe.iter().map(|t| t - delay).collect();
    let late = applied(
        Realism {
            delay: Some(delay),
            ..rig
        },
        &probe,
    );
    let now = applied(rig, &shifted);
    assert_eq!(late, now);
    // Before the first command arrives the actuators are at rest.
    assert_eq!(
        applied(
            Realism {
                delay: Some(delay),
                ..rig
            },
            &[0.5 * delay]
        ),
        [[0.0, 0.0]]
    );
    // The held value is the command at the sample.
    assert_eq!(now[0], Wave.output(0.0, &State::hanging()).u);
}

#[test]
fn an_actuator_lag_is_first_order_within_a_hold() {
    let (rate, lag) = (100.0, 0.004);
    let rig = Realism {
        control_rate: Some(rate),
        actuator_lag: Some(lag),
        ..Realism::default()
    };
    // From rest towards the first command u(0) = (0, 1): 1 − e^{−t/τ}.
    let t = [0.001, 0.004, 0.009];
    for (u, t) in applied(rig, &t).iter().zip(t) {
        let want = 1.0 - (-t / lag).exp();
        assert!((u[1] - want).abs() < 1e-12, "t = {t}: {} vs {want}", u[1]);
        assert_eq!(u[0], 0.0);
    }
}

/// Records every state the controller is shown.
#[derive(Debug, Default)]
struct Seen(RefCell<Vec<State>>);

impl Clone for Seen {
    fn clone(&self) -> Self {
        Seen(RefCell::new(self.0.borrow().clone()))
    }
}

impl Controller for Seen {
    fn output(&self, _t: f64, s: &State) -> Output {
        self.0.borrow_mut().push(*s);
        Output {
            u: [0.0; 2],
            law: Law::NONE,
        }
    }

    fn mode(&self) -> ModeId {
        ModeId::PASSIVE
    }
}

#[test]
fn encoders_read_angles_and_the_cart_on_their_grids() {
    let (counts, cart) = (2048.0, 2e-5);
    let realism = Realism {
        control_rate: Some(500.0),
        enc_counts: Some(counts),
        enc_cart: Some(cart),
        ..Realism::default()
    };
    let c = Realistic::new(Seen::default(), realism).unwrap();
    let start = State::from_array([0.0123, 0.3, 1.0, 0.5, -0.4, 2.0]);
    let mut sim = dipc::sim::Simulation::new(
        dipc::model::Params::paper(),
        c,
        start,
        dipc::solver::Options::default(),
    )
    .unwrap();
    sim.run_until(0.5, |_, _| {}).unwrap();
    let seen = sim.controller().inner.0.borrow().clone();
    assert!(seen.len() >= 250, "{} samples", seen.len());
    let on = |v: f64, res: f64| ((v / res) - (v / res).round()).abs() < 1e-6;
    let angle = std::f64::consts::TAU / counts;
    for s in &seen {
        assert!(
            on(s.th1, angle) && on(s.th2, angle) && on(s.x, cart),
            "{s:?}"
        );
    }
    // The velocities are estimates from the grid: zero at the first
    // sample (nothing to difference yet), moving afterwards.
    assert_eq!([seen[0].xd, seen[0].th1d, seen[0].th2d], [0.0; 3]);
    assert!(seen.iter().any(|s| s.th1d != 0.0));
}

#[test]
fn delays_lags_and_encoders_need_a_control_rate_and_say_so() {
    for (name, v) in [
        ("delay", 1e-3),
        ("actuator_lag", 1e-3),
        ("enc_counts", 4096.0),
    ] {
        let mut s = Preset::Paper.scenario();
        s.set(name, v).unwrap();
        let e = s.validate().unwrap_err().to_string();
        // Worded with the table's labels ("actuator lag", "control rate").
        let label = |n: &str| dipc::model::field::find(&REALISM_FIELDS, n).unwrap().label;
        assert!(
            e.starts_with(&format!(
                "{} needs a sampled controller: switch on the {}",
                label(name),
                label("control_rate")
            )),
            "{e}"
        );
        s.set("control_rate", 1000.0).unwrap();
        s.validate().unwrap();
    }
}

/// The paper's scenario sampled so that k3·T = `k3t`, run for 10 s.
fn at_k3t(k3t: f64) -> (Metrics, bool) {
    let base = Preset::Paper.scenario();
    let mut s = sampled(base.gains.k3 / k3t);
    s.t_end = 10.0;
    let (_, m, ran) = run_rows(&s, Rows::Steps);
    (m, ran)
}

/// Issue 23: the limit itself. θ̇1 ← (1 − k3·T)·θ̇1 per sample is an
/// oscillating but shrinking map at k3·T = 1.9 (|1 − 1.9| = 0.9) and a
/// growing one at 2.1 (|1 − 2.1| = 1.1): with the paper's k3 = 1000 1/s,
/// 526 Hz swings up and 476 Hz does not (docs/design.md §7).
#[test]
fn the_brake_holds_at_k3_t_1_9_and_fails_at_2_1() {
    let (below, ran) = at_k3t(1.9);
    assert!(ran && below.stabilised(), "k3·T = 1.9 did not swing up");
    let (above, ran) = at_k3t(2.1);
    assert!(!(ran && above.stabilised()), "k3·T = 2.1 swung up anyway");
}

/// Issue 23: a delay through [`Scenario::build`] and the simulation, not a
/// test rig: inputs that depend on time only (the `constant` open loop,
/// from rest hanging down) reach the plant `delay` later, and until then
/// the actuators are at rest, so the plant stays where it is. The delayed
/// run is the undelayed one shifted by the delay (within the solver's
/// tolerance: the runs take different steps).
#[test]
fn a_delayed_simulation_is_the_undelayed_one_shifted_in_time() {
    let mut now = Preset::Hanging.scenario();
    now.controller = dipc::control::ControllerKind::CONSTANT;
    now.inputs = [3.0, 0.4];
    now.t_end = 2.0;
    now.realism.control_rate = Some(1000.0);
    // 5.3 samples: each command takes effect between two samples.
    let delay = 0.0053;
    let mut late = now.clone();
    late.realism.delay = Some(delay);
    let dt = 1e-4;
    let shift = 53;
    let (a, _, ok_a) = run_rows(&now, Rows::Grid(dt));
    let (b, _, ok_b) = run_rows(&late, Rows::Grid(dt));
    assert!(ok_a && ok_b);
    // The state on the grid: the first row at each grid instant.
    let on_grid = |rows: &[Sample]| {
        let mut g: Vec<Option<State>> = vec![None; (now.t_end / dt).round() as usize + 1];
        for r in rows {
            let k = (r.t / dt).round() as usize;
            if (r.t - k as f64 * dt).abs() < 1e-9 && g[k].is_none() {
                g[k] = Some(r.state);
            }
        }
        g
    };
    let (ga, gb) = (on_grid(&a), on_grid(&b));
    let rest = State::hanging().to_array();
    for s in gb.iter().take(shift + 1) {
        let s = s.unwrap().to_array();
        for (v, r) in s.iter().zip(rest) {
            assert!(
                (v - r).abs() < 1e-12,
                "moved before the first command: {s:?}"
            );
        }
    }
    // The inputs did move the plant (a shift of nothing would pass).
    let end = ga[ga.len() - 1 - shift].unwrap().to_array();
    assert!(end[0].abs() > 0.1, "the cart barely moved: {end:?}");
    let mut compared = 0;
    for k in 0..ga.len() - shift {
        let (x, y) = (ga[k].unwrap().to_array(), gb[k + shift].unwrap().to_array());
        for (i, (p, q)) in x.iter().zip(y).enumerate() {
            assert!(
                (p - q).abs() < 1e-6 * (1.0 + p.abs()),
                "t = {}: component {i} undelayed {p}, delayed {q}",
                k as f64 * dt
            );
        }
        compared += 1;
    }
    assert!(compared > 19_000);
    // The delayed run's inputs: zero before the delay, the constant after.
    for r in &b {
        if r.t < delay - 1e-9 {
            assert_eq!(r.u, [0.0, 0.0], "t = {}", r.t);
        } else if r.t > delay + 1e-9 {
            assert_eq!(r.u, now.inputs, "t = {}", r.t);
        }
    }
}
