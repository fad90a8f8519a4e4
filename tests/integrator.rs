//! The solvers: energy conservation of the passive plant, measured orders of
//! convergence, and event location.

mod common;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use dipc::control::Passive;
use dipc::model::{dynamics, energy, Params, State};
use dipc::sim::Simulation;
use dipc::solver::rk4;
use dipc::solver::{self, Dopri5, Options};

fn passive_rhs(p: Params) -> impl FnMut(f64, &[f64; 6]) -> [f64; 6] {
    move |_t, y| dynamics::state_derivative(&p, &State::from_array(*y), [0.0, 0.0])
}

#[test]
fn passive_energy_is_conserved_over_ten_seconds() {
    let p = Params::paper();
    let starts = [
        State::paper_initial(),
        State::from_array([0.0, 0.0, -1.0, 0.0, 2.5, 0.0]),
        // Large velocities: links spinning several turns per second.
        State::from_array([0.0, 1.5, 0.3, 12.0, -1.0, -20.0]),
        State::from_array([0.2, -2.0, 2.0, -8.0, 0.5, 25.0]),
    ];
    let opts = Options {
        rtol: 1e-11,
        atol: 1e-12,
        ..Options::default()
    };
    for s0 in starts {
        let e0 = energy::total(&p, &s0);
        let mut sim = Simulation::new(p, Passive, s0, opts).unwrap();
        let mut drift: f64 = 0.0;
        sim.run_until(10.0, |sim, _| {
            drift = drift.max((energy::total(&p, sim.state()) - e0).abs());
        })
        .unwrap();
        // Local error per step ≲ rtol·|y|; over ~1e4 steps the drift of a
        // non-symplectic method grows about linearly: 1e-11 × 1e4 × scale.
        let scale = 1.0 + e0.abs() + energy::kinetic(&p, &s0);
        assert!(
            drift < 1e-6 * scale,
            "start {s0:?}: drift {drift:e} J (scale {scale})"
        );
    }
}

/// A swing of moderate amplitude. (The paper's start, a violent fall of
/// link 2, reaches the asymptotic regime only at much smaller steps: there
/// the h⁵ term of RK4 still dominates at h = 1/800 s.)
fn order_start() -> [f64; 6] {
    [0.0, 0.0, -1.2, 0.0, 0.4, 0.0]
}

/// The state at t = 1 s from [`order_start`], solved at a tight tolerance.
fn reference() -> [f64; 6] {
    let p = Params::paper();
    let opts = Options {
        rtol: 1e-14,
        atol: 1e-15,
        ..Options::default()
    };
    let mut s = Dopri5::new(0.0, order_start(), opts).unwrap();
    let mut f = passive_rhs(p);
    while s.t() < 1.0 {
        s.step(&mut f, 1.0).unwrap();
    }
    *s.y()
}

fn max_abs_diff(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn dist(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Least-squares slope of log(error) against log(h).
fn order(hs: &[f64], errs: &[f64]) -> f64 {
    let xs: Vec<f64> = hs.iter().map(|h| h.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let num: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    num / den
}

#[test]
fn rk4_converges_at_fourth_order() {
    let p = Params::paper();
    let want = reference();
    let ns = [200usize, 400, 800, 1600];
    let hs: Vec<f64> = ns.iter().map(|&n| 1.0 / n as f64).collect();
    let errs: Vec<f64> = ns
        .iter()
        .map(|&n| {
            dist(
                &rk4::integrate(&mut passive_rhs(p), 0.0, order_start(), 1.0, n),
                &want,
            )
        })
        .collect();
    let k = order(&hs, &errs);
    assert!(
        (3.8..4.2).contains(&k),
        "measured order {k}, errors {errs:?}"
    );
}

#[test]
fn dopri5_converges_at_fifth_order_with_fixed_steps() {
    // Loose tolerances with h_max = h: every step is accepted at exactly h,
    // which isolates the method's order from the step-size controller.
    let p = Params::paper();
    let want = reference();
    let ns = [50usize, 100, 200, 400];
    // Slope over the finest three: the coarsest is pre-asymptotic.
    let hs: Vec<f64> = ns.iter().map(|&n| 1.0 / n as f64).collect();
    let errs: Vec<f64> = hs
        .iter()
        .map(|&h| {
            let opts = Options {
                rtol: 1e3,
                atol: 1e3,
                h_max: h,
                ..Options::default()
            };
            let mut s = Dopri5::new(0.0, order_start(), opts).unwrap();
            let mut f = passive_rhs(p);
            while s.t() < 1.0 - 1e-12 {
                s.step(&mut f, 1.0).unwrap();
            }
            dist(s.y(), &want)
        })
        .collect();
    let k = order(&hs[1..], &errs[1..]);
    assert!(
        (4.7..5.3).contains(&k),
        "measured order {k}, errors {errs:?}"
    );
}

#[test]
fn adaptive_error_follows_the_tolerance() {
    let p = Params::paper();
    let want = reference();
    let mut last = f64::INFINITY;
    for rtol in [1e-6, 1e-8, 1e-10] {
        let opts = Options {
            rtol,
            atol: rtol * 1e-2,
            ..Options::default()
        };
        let mut s = Dopri5::new(0.0, order_start(), opts).unwrap();
        let mut f = passive_rhs(p);
        while s.t() < 1.0 {
            s.step(&mut f, 1.0).unwrap();
        }
        let err = dist(s.y(), &want);
        assert!(err < 1e3 * rtol, "rtol {rtol:e}: error {err:e}");
        assert!(err < last, "error must shrink with the tolerance");
        last = err;
    }
}

#[test]
fn dense_output_matches_the_steps_it_interpolates() {
    let p = Params::paper();
    let opts = Options {
        rtol: 1e-10,
        atol: 1e-12,
        ..Options::default()
    };
    let mut s = Dopri5::new(0.0, State::paper_initial().to_array(), opts).unwrap();
    let mut f = passive_rhs(p);
    let mut worst: f64 = 0.0;
    while s.t() < 1.0 {
        let step = s.step(&mut f, 1.0).unwrap();
        assert_eq!(step.dense.eval(step.t0), step.y0);
        let end = step.dense.eval(step.t1);
        for (a, b) in end.iter().zip(&step.y1) {
            assert!((a - b).abs() <= 1e-14 * (1.0 + b.abs()), "{a} vs {b}");
        }
        // Mid-step: compare against a fresh tight solve from the step start.
        let tm = 0.5 * (step.t0 + step.t1);
        let mut r = Dopri5::new(
            step.t0,
            step.y0,
            Options {
                rtol: 1e-13,
                atol: 1e-14,
                ..opts
            },
        )
        .unwrap();
        while r.t() < tm {
            r.step(&mut f, tm).unwrap();
        }
        worst = worst.max(max_abs_diff(&step.dense.eval(tm), r.y()));
    }
    assert!(worst < 1e-7, "dense output error {worst:e}");
}

#[test]
fn event_location_finds_a_known_crossing() {
    // y'' = −y from y = 1 at rest crosses zero at t = π/2 exactly. Two
    // errors add up in the located time: the solver's (its dense output's
    // root is not exactly π/2) and the locator's (its bracket around the
    // dense output's root). Each is checked on its own, so that tol = 1e-12
    // asks for more than tol = 1e-8.
    let opts = Options {
        rtol: 1e-12,
        atol: 1e-14,
        ..Options::default()
    };
    let start = Dopri5::new(0.0, [1.0, 0.0], opts).unwrap();
    let mut f = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
    let mut g = |_t: f64, y: &[f64; 2]| y[0];
    let mut checked = 0;
    for tol in [1e-4, 1e-8, 1e-12] {
        let mut s = start.clone();
        let (step, found) = loop {
            let step = s.step(&mut f, 3.0).unwrap();
            let (ga, gb) = (g(step.t0, &step.y0), g(step.t1, &step.y1));
            if solver::crosses(ga, gb) {
                break (step, solver::locate(&step.dense, &mut g, ga, gb, tol));
            }
        };
        let (t, y) = found;
        // The dense output's own root, by bisection to the last bits.
        let (mut a, mut b) = (step.t0, step.t1);
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if m <= a || m >= b {
                break;
            }
            if step.dense.eval(m)[0] > 0.0 {
                a = m;
            } else {
                b = m;
            }
        }
        let root = b;
        // Locator: just after the root (y already ≤ 0), within tol of it.
        assert!(y[0] <= 0.0, "tol {tol:e}: y = {}", y[0]);
        assert!(
            t >= a && t - root <= tol + 4.0 * f64::EPSILON * root,
            "tol {tol:e}: located {t}, dense root {root}, off by {:e}",
            t - root
        );
        // Solver: the dense output's root is π/2 to the solver's accuracy.
        let solver_err = (root - std::f64::consts::FRAC_PI_2).abs();
        assert!(solver_err < 1e-10, "dense root off π/2 by {solver_err:e}");
        checked += 1;
    }
    assert_eq!(checked, 3);
    // Locating reads the step's dense output only: a solver that located
    // an event goes on exactly as one that did not.
    let (mut with, mut without) = (start.clone(), start.clone());
    let mut located = 0;
    while with.t() < 3.0 {
        let step = with.step(&mut f, 3.0).unwrap();
        let (ga, gb) = (g(step.t0, &step.y0), g(step.t1, &step.y1));
        if solver::crosses(ga, gb) {
            solver::locate(&step.dense, &mut g, ga, gb, 1e-12);
            located += 1;
        }
        without.step(&mut f, 3.0).unwrap();
        assert_eq!((with.t(), with.y()), (without.t(), without.y()));
    }
    assert_eq!(located, 1, "one crossing in [0, 3]");
}

#[test]
fn bad_tolerances_are_rejected() {
    for (rtol, atol) in [
        (0.0, 1e-9),
        (-1.0, 1e-9),
        (f64::NAN, 1e-9),
        (1e-6, f64::INFINITY),
    ] {
        let opts = Options {
            rtol,
            atol,
            ..Options::default()
        };
        assert!(Dopri5::new(0.0, [0.0; 6], opts).is_err());
    }
}
