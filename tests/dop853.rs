//! DOP853: its measured orders (8 for the steps, 7 for the dense output),
//! the Kepler problem to 1e-11 after a period, event location on its dense output,
//! agreement with DOPRI5 at tight tolerances, and energy drift.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use dipc::control::{Controller, ModeId, Output, Passive, MAX_GUARDS};
use dipc::model::{dynamics, energy, Params, State};
use dipc::sim::Simulation;
use dipc::solver::{self, Dop853, Dopri5, Options, Scheme};

/// Eccentricity of the test orbit: periapsis at r = 0.9. At 0.5 the step
/// sizes that keep the error above rounding (h ≥ 0.026) are not yet in the
/// asymptotic range (the measured order is 7.1 there, 7.9 at e = 0.1).
const ECC: f64 = 0.1;

/// The Kepler problem (μ = 1): (x, y, ẋ, ẏ).
fn kepler(_t: f64, q: &[f64; 4]) -> [f64; 4] {
    let r2 = q[0] * q[0] + q[1] * q[1];
    let r3 = r2 * r2.sqrt();
    [q[2], q[3], -q[0] / r3, -q[1] / r3]
}

/// The exact orbit with a = 1, eccentricity [`ECC`], at periapsis at t = 0
/// (period 2π): Kepler's equation E − e·sin E = t, solved by Newton.
fn kepler_exact(t: f64) -> [f64; 4] {
    let e = ECC;
    let mut ea = t;
    for _ in 0..50 {
        let d = (ea - e * ea.sin() - t) / (1.0 - e * ea.cos());
        ea -= d;
        if d.abs() < 1e-16 {
            break;
        }
    }
    let (s, c) = ea.sin_cos();
    let b = (1.0 - e * e).sqrt();
    let w = 1.0 - e * c;
    [c - e, b * s, -s / w, b * c / w]
}

fn max_abs_diff<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Least-squares slope of log(error) against log(x).
fn slope(xs: &[f64], errs: &[f64]) -> f64 {
    let xs: Vec<f64> = xs.iter().map(|h| h.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let num: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    num / den
}

/// A solver at (t0, y0) whose every step is exactly `h` (until one is
/// shortened to land on a `t_stop`): tolerances so loose that every step is
/// accepted, `h_max = h`, and the step size grown to `h_max` by a few
/// throw-away steps before restarting at (t0, y0) (restart keeps it).
fn fixed_steps<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
    t0: f64,
    y0: [f64; N],
    h: f64,
) -> Dop853<N> {
    let opts = Options {
        rtol: 1e3,
        atol: 1e3,
        h_max: h,
        ..Options::default()
    };
    let mut s = Dop853::new(t0, y0, opts).unwrap();
    // From the first step (≤ 1e-4 here) the step grows ×6 per step.
    for _ in 0..12 {
        s.step(f, f64::INFINITY).unwrap();
    }
    s.restart(t0, y0);
    s
}

#[test]
fn converges_at_eighth_order_with_fixed_steps() {
    // One period of the Kepler orbit, exact solution known.
    let t_end = 2.0 * std::f64::consts::PI;
    let want = kepler_exact(t_end);
    let ns = [20usize, 30, 40, 60, 80];
    let hs: Vec<f64> = ns.iter().map(|&n| t_end / n as f64).collect();
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let mut f = kepler;
            let mut s = fixed_steps(&mut f, 0.0, kepler_exact(0.0), h);
            let mut steps = 0;
            while s.t() < t_end {
                let step = s.step(&mut f, t_end).unwrap();
                assert!((step.t1 - step.t0 - h).abs() < 1e-12 * h);
                steps += 1;
            }
            assert!(steps + 1 >= (t_end / h) as usize, "{steps} steps of {h}");
            max_abs_diff(s.y(), &want)
        })
        .collect();
    let k = slope(&hs, &errs);
    println!("fixed steps: h {hs:?}\n  errors {errs:?}\n  order {k:.2}");
    assert!(
        (7.5..8.5).contains(&k),
        "measured order {k}, errors {errs:?}"
    );
}

#[test]
fn kepler_orbit_to_1e_11_and_error_per_work_at_eighth_order() {
    // Adaptive: the error after one period against the work done. An
    // order-p method needs ~err^(−1/p) steps: log(err) against
    // log(evaluations) falls with slope −p.
    let t_end = 2.0 * std::f64::consts::PI;
    let want = kepler_exact(t_end);
    let (mut evals, mut errs) = (vec![], vec![]);
    for rtol in [1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13] {
        // No step cap: the default 0.05 s (made for the pendulum) would
        // decide every step of this slower orbit.
        let opts = Options {
            rtol,
            atol: rtol,
            h_max: 10.0,
            ..Options::default()
        };
        let mut s = Dop853::new(0.0, kepler_exact(0.0), opts).unwrap();
        let mut f = kepler;
        while s.t() < t_end {
            s.step(&mut f, t_end).unwrap();
        }
        let err = max_abs_diff(s.y(), &want);
        println!(
            "rtol {rtol:e}: error {err:e}, {} steps, {} rejected, {} evaluations",
            s.stats.accepted, s.stats.rejected, s.stats.evaluations
        );
        evals.push(s.stats.evaluations as f64);
        errs.push(err);
    }
    let k = -slope(&evals, &errs);
    println!("error per evaluation: order {k:.2}");
    assert!((7.0..9.5).contains(&k), "order {k}: {evals:?} {errs:?}");
    // The tolerance is per step: after a whole period the error may be a
    // few tens of rtol (20× measured), not orders more.
    let tight = errs[errs.len() - 1];
    assert!(tight < 1e-11, "rtol 1e-13: error {tight:e}");
}

#[test]
fn dense_output_is_seventh_order_between_steps() {
    // One step of length h from the exact state at periapsis. The step's
    // end has local error O(h⁹) (order 8); the interpolant inside, O(h⁸)
    // (order 7). Measured at several θ, the worst taken.
    let hs = [0.4, 0.3, 0.2, 0.15, 0.1];
    let (mut inner, mut ends) = (vec![], vec![]);
    for &h in &hs {
        let mut f = kepler;
        let mut s = fixed_steps(&mut f, 0.0, kepler_exact(0.0), h);
        let step = s.step(&mut f, f64::INFINITY).unwrap();
        assert_eq!(step.dense.order(), 7);
        assert_eq!(step.dense.eval(step.t0), step.y0);
        let worst = [0.1, 0.3, 0.5, 0.7, 0.9]
            .iter()
            .map(|th| {
                let t = th * h;
                max_abs_diff(&step.dense.eval(t), &kepler_exact(t))
            })
            .fold(0.0, f64::max);
        inner.push(worst);
        ends.push(max_abs_diff(&step.y1, &kepler_exact(step.t1)));
        // Continuous at the end: the interpolant lands on the step.
        let end = step.dense.eval(step.t1);
        for (a, b) in end.iter().zip(&step.y1) {
            assert!((a - b).abs() <= 1e-14 * (1.0 + b.abs()), "{a} vs {b}");
        }
    }
    let (ki, ke) = (slope(&hs, &inner), slope(&hs, &ends));
    println!("dense: h {hs:?}\n  inside {inner:?} slope {ki:.2}\n  ends {ends:?} slope {ke:.2}");
    // Local error h^(p+1): 8 for the 7th-order interpolant, 9 at the end.
    assert!(
        (7.5..8.7).contains(&ki),
        "interpolant slope {ki}: {inner:?}"
    );
    assert!((8.5..9.7).contains(&ke), "end slope {ke}: {ends:?}");
}

#[test]
fn dense_output_matches_tight_solves_mid_step() {
    // The pendulum from the paper's start at an everyday tolerance: mid
    // step, the interpolant agrees with a tight solve from the step start.
    let p = Params::paper();
    let mut f = passive_rhs(p);
    let opts = Options {
        rtol: 1e-10,
        atol: 1e-12,
        ..Options::default()
    };
    let mut s = Dop853::new(0.0, State::paper_initial().to_array(), opts).unwrap();
    let mut worst: f64 = 0.0;
    while s.t() < 1.0 {
        let step = s.step(&mut f, 1.0).unwrap();
        let tm = 0.5 * (step.t0 + step.t1);
        let tight = Options {
            rtol: 1e-14,
            atol: 1e-15,
            ..opts
        };
        let mut r = Dop853::new(step.t0, step.y0, tight).unwrap();
        while r.t() < tm {
            r.step(&mut f, tm).unwrap();
        }
        worst = worst.max(max_abs_diff(&step.dense.eval(tm), r.y()));
    }
    println!("pendulum dense output mid-step: worst {worst:e}");
    assert!(worst < 1e-8, "dense output error {worst:e}");
}

#[test]
fn event_location_finds_a_known_crossing() {
    // y'' = −y from y = 1 at rest crosses zero at t = π/2 exactly.
    let opts = Options {
        rtol: 1e-12,
        atol: 1e-14,
        ..Options::default()
    };
    let mut s = Dop853::new(0.0, [1.0, 0.0], opts).unwrap();
    let mut f = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
    let mut g = |_t: f64, y: &[f64; 2]| y[0];
    let mut found = vec![];
    while s.t() < 3.0 {
        let step = s.step(&mut f, 3.0).unwrap();
        let (ga, gb) = (g(step.t0, &step.y0), g(step.t1, &step.y1));
        if solver::crosses(ga, gb) {
            found.push(solver::locate(&step.dense, &mut g, ga, gb, 1e-13));
        }
    }
    assert_eq!(found.len(), 1, "one crossing in [0, 3]");
    let (t, y) = found[0];
    let off = (t - std::f64::consts::FRAC_PI_2).abs();
    println!("harmonic crossing: off π/2 by {off:e}, y = {:e}", y[0]);
    assert!(off < 1e-10, "located {t}, off π/2 by {off:e}");
    assert!(y[0] <= 0.0 && y[0] > -1e-10);
}

/// The passive plant with one guard, θ̇1: an event at every turning point
/// of link 1 (the mode never changes; the simulation restarts the solver
/// at each).
#[derive(Clone, Debug)]
struct TurningPoints;

impl Controller for TurningPoints {
    fn output(&self, t: f64, s: &State) -> Output {
        Passive.output(t, s)
    }
    fn guards(&self, _t: f64, s: &State) -> [f64; MAX_GUARDS] {
        let mut g = [1.0; MAX_GUARDS];
        g[0] = s.to_array()[3];
        g
    }
    fn mode(&self) -> ModeId {
        ModeId::PASSIVE
    }
}

fn turning_points(scheme: Scheme, rtol: f64) -> Vec<f64> {
    let opts = Options {
        rtol,
        atol: rtol * 1e-2,
        scheme,
        ..Options::default()
    };
    let start = State::from_array([0.0, 0.0, -1.2, 0.0, 0.4, 0.0]);
    let mut sim = Simulation::new(Params::paper(), TurningPoints, start, opts).unwrap();
    let mut events = vec![];
    sim.run_until(3.0, |sim, info| {
        assert_eq!(
            info.dense.order(),
            if scheme == Scheme::Dop853 { 7 } else { 4 }
        );
        if info.event {
            events.push(sim.t());
        }
    })
    .unwrap();
    events
}

#[test]
fn simulation_locates_guard_crossings_with_dop853() {
    // The same guard crossings through Simulation::step_observed with
    // either solver, at a tight tolerance: they agree to 1e-10 s.
    let a = turning_points(Scheme::Dop853, 1e-13);
    let b = turning_points(Scheme::Dopri5, 1e-13);
    assert!(a.len() >= 3, "turning points {a:?}");
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    println!("turning points {a:?}: DOP853 vs DOPRI5 within {worst:e} s");
    assert!(worst < 1e-10, "{a:?} vs {b:?}");
}

fn passive_rhs(p: Params) -> impl FnMut(f64, &[f64; 6]) -> [f64; 6] {
    move |_t, y| dynamics::state_derivative(&p, &State::from_array(*y), [0.0, 0.0])
}

fn passive_run(scheme: Scheme, rtol: f64, t_end: f64) -> (State, dipc::solver::Stats, f64) {
    let p = Params::paper();
    let s0 = State::paper_initial();
    let e0 = energy::total(&p, &s0);
    let opts = Options {
        rtol,
        atol: rtol * 1e-2,
        scheme,
        ..Options::default()
    };
    let mut sim = Simulation::new(p, Passive, s0, opts).unwrap();
    let mut drift: f64 = 0.0;
    sim.run_until(t_end, |sim, _| {
        drift = drift.max((energy::total(&p, sim.state()) - e0).abs());
    })
    .unwrap();
    (*sim.state(), sim.stats(), drift)
}

#[test]
fn passive_pendulum_agrees_with_dopri5_at_tight_tolerance() {
    // The paper's start, 5 s passive (a violent fall of link 2): both
    // solvers at rtol 1e-13 land on the same state.
    let (a, sa, _) = passive_run(Scheme::Dop853, 1e-13, 5.0);
    let (b, sb, _) = passive_run(Scheme::Dopri5, 1e-13, 5.0);
    let diff = max_abs_diff(&a.to_array(), &b.to_array());
    println!(
        "passive 5 s at 1e-13: differ by {diff:e}; DOP853 {} steps {} evaluations, DOPRI5 {} steps {} evaluations",
        sa.accepted, sa.evaluations, sb.accepted, sb.evaluations
    );
    assert!(diff < 1e-9, "DOP853 vs DOPRI5: {diff:e}");
    // The point of the method: far fewer evaluations at this tolerance.
    assert!(sa.evaluations * 2 < sb.evaluations, "{sa:?} vs {sb:?}");
}

#[test]
fn passive_energy_drift_is_small() {
    // The passive plant conserves energy; the drift over 10 s follows the
    // tolerance (a non-symplectic method's drift grows with time).
    let mut last = f64::INFINITY;
    for rtol in [1e-9, 1e-11, 1e-13] {
        let (_, stats, drift) = passive_run(Scheme::Dop853, rtol, 10.0);
        println!(
            "energy drift at rtol {rtol:e}: {drift:e} J ({} steps)",
            stats.accepted
        );
        assert!(drift < 1e4 * rtol, "rtol {rtol:e}: drift {drift:e} J");
        assert!(drift < last, "drift must shrink with the tolerance");
        last = drift;
    }
}

#[test]
fn bad_tolerances_are_rejected_and_limits_hold() {
    for (rtol, atol) in [(0.0, 1e-9), (f64::NAN, 1e-9), (1e-6, f64::INFINITY)] {
        let opts = Options {
            rtol,
            atol,
            ..Options::default()
        };
        assert!(Dop853::new(0.0, [0.0; 6], opts).is_err());
    }
    // The step budget stops the solver as it stops DOPRI5.
    let opts = Options {
        rtol: 1e-13,
        atol: 1e-15,
        max_steps: Some(5),
        ..Options::default()
    };
    let mut s = Dop853::new(0.0, kepler_exact(0.0), opts).unwrap();
    let mut f = kepler;
    let err = loop {
        if let Err(e) = s.step(&mut f, 10.0) {
            break e;
        }
    };
    assert!(matches!(
        err,
        solver::SolveError::TooManySteps { max: 5, .. }
    ));
    // A stage that turns non-finite is retried smaller, then reported.
    let mut blow = |_t: f64, y: &[f64; 1]| [1.0 / (1.0 - y[0])];
    let mut s = Dop853::new(0.0, [0.0], Options::default()).unwrap();
    let r = (0..10_000).find_map(|_| s.step(&mut blow, 10.0).err());
    assert!(r.is_some(), "y' = 1/(1 − y) blows up at t = 0.5");
}

#[test]
fn default_scheme_is_dopri5() {
    assert_eq!(Options::default().scheme, Scheme::Dopri5);
    let p = Params::paper();
    let mut sim = Simulation::new(p, Passive, State::paper_initial(), Options::default()).unwrap();
    let info = sim.step(1.0).unwrap();
    assert_eq!(info.dense.order(), 4);
    // And the Simulation's default steps are Dopri5's, bit for bit.
    let mut d = Dopri5::new(0.0, State::paper_initial().to_array(), Options::default()).unwrap();
    let step = d.step(&mut passive_rhs(p), 1.0).unwrap();
    assert_eq!(step.y1, sim.state().to_array());
}
