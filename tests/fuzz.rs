//! Fuzzing every input path: random parameter sets, gains (0, negative,
//! huge, NaN, ±inf among them), initial states, methods and realism fed to
//! validation, the controllers and the simulation. Nothing may panic; a
//! rejection is a typed error whose message names what is wrong; an
//! accepted set runs to the end or stops with a message.
//!
//! `DIPC_FUZZ_CASES` sets the number of cases (default 10,000, seeded by
//! proptest's default deterministic runner in CI); a long run:
//! `DIPC_FUZZ_CASES=200000 cargo test --release --test fuzz`.
#![cfg(not(target_arch = "wasm32"))]

use dipc::control::{Gains, Noise, Realism, Realistic, Strategy as Method, Supervisor};
use dipc::model::{Params, State};
use dipc::sim::run::{run, Rows};
use dipc::sim::{Metrics, Options, SimError, Simulation};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// A value near `typical`, or (about one time in twenty) an awkward one.
fn value(typical: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        200 => (0.5..2.0f64).prop_map(move |f| f * typical),
        1 => Just(0.0),
        1 => Just(-typical),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(1e-300),
        1 => Just(typical * 1e6),
        2 => (1e-3..1e3f64).prop_map(move |f| f * typical),
    ]
}

#[derive(Clone, Debug)]
struct Case {
    params: Params,
    gains: Gains,
    state: State,
    method: Method,
    realism: Realism,
}

fn case() -> impl Strategy<Value = Case> {
    let p = Params::paper();
    let g = Gains::default();
    let params = (
        value(p.m0),
        value(p.m1),
        value(p.m2),
        value(p.l1),
        value(p.d1),
        value(p.d2),
        value(p.i1),
        value(p.i2),
        value(p.g),
    );
    let gains = (
        value(g.k1),
        value(g.k2),
        value(g.k3),
        value(g.alpha),
        value(g.kd),
        value(g.kv_margin),
        value(g.lqr.q[0]),
        value(g.lqr.r[1]),
    );
    let state = prop::array::uniform6(value(1.0));
    let realism = (
        prop::option::of(value(40.0)),
        prop::option::of(value(0.5)),
        prop::option::of((value(1e-3), any::<u64>())),
    );
    (params, gains, state, any::<bool>(), realism).prop_map(
        |((m0, m1, m2, l1, d1, d2, i1, i2, grav), gs, st, ce, (u1, rail, noise))| {
            let mut p = Params::paper();
            (p.m0, p.m1, p.m2, p.l1, p.d1, p.d2, p.i1, p.i2, p.g) =
                (m0, m1, m2, l1, d1, d2, i1, i2, grav);
            let mut g = Gains::default();
            (
                g.k1,
                g.k2,
                g.k3,
                g.alpha,
                g.kd,
                g.kv_margin,
                g.lqr.q[0],
                g.lqr.r[1],
            ) = gs;
            Case {
                params: p,
                gains: g,
                state: State::from_array(st),
                method: if ce {
                    Method::CartEnergy
                } else {
                    Method::SwingUp
                },
                realism: Realism {
                    u1_max: u1,
                    u2_max: None,
                    rail_half: rail,
                    noise: noise.map(|(s, seed)| Noise::new([s; 6], seed)),
                },
            }
        },
    )
}

/// Words one of which a rejection's message must contain.
fn names_something(msg: &str) -> bool {
    let extra = [
        "E2T",
        "LQR",
        "Riccati",
        "linearisation",
        "mass matrix",
        "state",
        "σ",
        "alpha",
    ];
    Params::NAMES
        .iter()
        .chain(Gains::NAMES.iter())
        .chain(extra.iter())
        .any(|n| msg.contains(n))
}

/// What happened to one case (for the summary).
#[derive(Default, Debug)]
struct Tally {
    rejected: usize,
    ran: usize,
    stopped: usize,
    /// Stops by kind: divergence, solver (step budget, step size), other.
    diverged: usize,
    solver: usize,
}

fn check(c: &Case, tally: &mut Tally) -> Result<(), TestCaseError> {
    let reject = |tally: &mut Tally, msg: String| {
        prop_assert!(
            !msg.is_empty() && names_something(&msg),
            "unhelpful rejection: {msg}"
        );
        tally.rejected += 1;
        Ok(())
    };
    if let Err(e) = c.params.validate() {
        return reject(tally, e.to_string());
    }
    let ctrl = match Supervisor::new(c.method, c.params, c.gains, &c.state) {
        Ok(s) => s,
        Err(e) => return reject(tally, e.to_string()),
    };
    let opts = Options {
        max_steps: Some(300),
        ..Options::default()
    };
    let ctrl = match Realistic::new(ctrl, c.realism.clone()) {
        Ok(r) => r,
        Err(e) => return reject(tally, e.to_string()),
    };
    let mut sim = match Simulation::new(c.params, ctrl, c.state, opts) {
        Ok(s) => s,
        Err(e) => return reject(tally, e.to_string()),
    };
    let mut m = Metrics::new(0.01);
    match run(&mut sim, 0.1, &mut m, Rows::Steps, |_| {}) {
        Ok(()) => {
            prop_assert!(sim.t() >= 0.1 && sim.state().is_finite());
            tally.ran += 1;
        }
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(!msg.is_empty());
            prop_assert!(
                matches!(
                    e,
                    SimError::Diverged { .. } | SimError::Solver(_) | SimError::Stopped(_)
                ),
                "{msg}"
            );
            // Whatever stopped it, the state kept is a good one.
            prop_assert!(sim.state().is_finite(), "{msg}");
            tally.stopped += 1;
            match e {
                SimError::Diverged { .. } => tally.diverged += 1,
                SimError::Solver(_) => tally.solver += 1,
                _ => {}
            }
        }
    }
    Ok(())
}

#[test]
fn no_input_panics_and_every_rejection_names_its_field() {
    // proptest's nested strategies need more stack than a test thread's
    // default in a debug build.
    std::thread::Builder::new()
        .stack_size(64 << 20)
        .spawn(fuzz)
        .unwrap()
        .join()
        .unwrap();
}

fn fuzz() {
    let cases: u32 = std::env::var("DIPC_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000);
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let tally = std::cell::RefCell::new(Tally::default());
    runner
        .run(&case(), |c| check(&c, &mut tally.borrow_mut()))
        .unwrap();
    let t = tally.into_inner();
    eprintln!("fuzz: {cases} cases: {t:?}");
    assert_eq!(t.rejected + t.ran + t.stopped, cases as usize);
    // Both paths are exercised, not just validation.
    assert!(
        t.ran > cases as usize / 20 && t.rejected > cases as usize / 20,
        "{t:?}"
    );
}
