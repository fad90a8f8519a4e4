//! Fuzzing every input path: parameter sets, gains, initial states, methods
//! and realism fed to validation, the controllers and the simulation.
//!
//! Two runners, each from a fixed, recorded seed:
//! - **rejections**: one field made invalid (0, negative, NaN, ±inf, d > l,
//!   α ≥ π/2, kv_margin ≤ 1, …) must be rejected with a message naming
//!   *that* field as a whole word; sets with fields pushed to extremes
//!   (1e±300, ×1e±6) that are rejected must name one of the pushed fields
//!   or what they broke (mass matrix, LQR); accepted ones run 0.2 s to the
//!   end or stop with a message. Nothing panics.
//! - **modes**: valid plants and gains around the paper's, from rest
//!   (any angles), from rest in the α window, near the upright and from
//!   random states, with and without realism, run for seconds — long
//!   enough for the raise and the pumping to finish. Every mode of the
//!   paper's supervisor (and of the baseline) must be visited in at least
//!   a share of the runs; other mode names (a controller may add some) are
//!   counted, not failed on. A valid nominal set is never rejected.
//!
//! `DIPC_FUZZ_CASES` sets the rejection runner's cases (default 4,000; the
//! mode runner gets a tenth); a long run:
//! `DIPC_FUZZ_CASES=200000 cargo test --release --test fuzz -- --nocapture`.
#![cfg(not(target_arch = "wasm32"))]

use std::collections::BTreeMap;
use std::f64::consts::{FRAC_PI_2, PI};

use dipc::control::{
    ControllerInput, ControllerKind, EnergyTarget, Gains, ModeId, NoiseSpec, Realism, Realistic,
    Supervisor,
};
use dipc::model::{Params, State};
use dipc::sim::run::{run, Rows};
use dipc::sim::{Metrics, SimError, Simulation};
use dipc::solver::Options;
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// A field a case can make invalid.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Slot {
    Param(&'static str),
    Gain(&'static str),
    /// u1_max, u2_max, rail_half, or σ (a noise component).
    Realism(&'static str),
    E2t,
    State(usize),
}

impl Slot {
    /// Every field there is; the gains come from [`Gains::NAMES`], so a
    /// new gain is fuzzed as soon as it is added.
    fn all() -> Vec<Slot> {
        let mut v: Vec<Slot> = Params::NAMES.iter().map(|n| Slot::Param(n)).collect();
        v.extend(Gains::NAMES.iter().map(|n| Slot::Gain(n)));
        v.extend(["u1_max", "u2_max", "rail_half", "σ"].map(Slot::Realism));
        v.push(Slot::E2t);
        v.extend((0..6).map(Slot::State));
        v
    }

    /// The word the rejection must contain.
    fn name(self) -> &'static str {
        match self {
            Slot::Param(n) | Slot::Gain(n) | Slot::Realism(n) => n,
            Slot::E2t => "E2T",
            Slot::State(_) => "state",
        }
    }

    /// Values that break this field's rule whatever the others are.
    fn invalid(self, c: &Case) -> Vec<f64> {
        let mut v = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        match self {
            Slot::Param(n) => {
                let typical = Params::paper().get(n).unwrap();
                // Below zero also for a parameter whose default is 0 (friction).
                v.push(-typical.abs().max(1e-3));
                // Gravity and friction may be switched off.
                if n != "g" && !dipc::model::FRICTION.contains(&n) {
                    v.push(0.0);
                }
                // A centre of mass beyond the end of its link.
                if n == "d1" {
                    v.push(1.5 * c.params.l1);
                }
                if n == "d2" {
                    v.push(1.5 * c.params.l2);
                }
            }
            Slot::Gain(n) => {
                let typical = Gains::default().get(n).unwrap();
                v.push(-typical.abs().max(1e-3));
                if !n.starts_with("q_") {
                    v.push(0.0);
                }
                if n == "alpha" {
                    v.extend([FRAC_PI_2, 2.0]);
                }
                if n == "kv_margin" {
                    v.extend([1.0, 0.5]);
                }
            }
            Slot::Realism(_) => v.extend([-1.0, 0.0]),
            Slot::E2t => v.extend([0.0, -0.5]),
            Slot::State(_) => {}
        }
        if self == Slot::Realism("σ") {
            v.retain(|x| *x != 0.0);
        }
        v
    }

    fn set(self, c: &mut Case, value: f64) {
        match self {
            Slot::Param(n) => c.params.set(n, value).unwrap(),
            Slot::Gain(n) => c.gains.set(n, value).unwrap(),
            Slot::Realism("u1_max") => c.realism.u1_max = Some(value),
            Slot::Realism("u2_max") => c.realism.u2_max = Some(value),
            Slot::Realism("rail_half") => c.realism.rail_half = Some(value),
            Slot::Realism(_) => {
                let mut sigma = [1e-4; 6];
                sigma[2] = value;
                c.realism.noise = Some(NoiseSpec { sigma, seed: 1 });
            }
            Slot::E2t => c.gains.e2_target = EnergyTarget::Custom(value),
            Slot::State(i) => {
                let mut a = c.state.to_array();
                a[i] = value;
                c.state = State::from_array(a);
            }
        }
    }
}

/// Where a run starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Start {
    /// At rest, both angles anywhere, the cart at or off the origin.
    Rest,
    /// At rest in the α window with the cart home (the paper's kind).
    Window,
    /// Within a few degrees and a little speed of the upright.
    NearUpright,
    /// Anything: angles anywhere, speeds of a few rad/s.
    Random,
}

#[derive(Clone, Debug)]
struct Case {
    params: Params,
    gains: Gains,
    state: State,
    start: Start,
    controller: ControllerKind,
    realism: Realism,
    /// The one field made invalid, and its value.
    fault: Option<(Slot, f64)>,
    /// Fields pushed to extreme (but not invalid-signed) values.
    stressed: Vec<&'static str>,
    t_end: f64,
}

/// The raw draw: proptest shrinks these numbers; [`build`] makes the case.
#[derive(Clone, Debug)]
struct Draw {
    class: Class,
    field: Index,
    bad: Index,
    stress_mask: u32,
    stress_kind: [u8; 8],
    u: [f64; 24],
    start: u8,
    s: [f64; 6],
    cart_energy: bool,
    realism: u8,
    seed: u64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Class {
    /// One field invalid.
    Fault,
    /// Some fields extreme.
    Stress,
    /// Everything valid, near the paper's values.
    Nominal,
}

fn draw(classes: &'static [Class]) -> impl Strategy<Value = Draw> {
    (
        prop::sample::select(classes),
        any::<Index>(),
        any::<Index>(),
        any::<u32>(),
        prop::array::uniform8(any::<u8>()),
        prop::array::uniform24(0.0..1.0f64),
        0..4u8,
        prop::array::uniform6(0.0..1.0f64),
        prop::bool::weighted(0.25),
        any::<u8>(),
        any::<u64>(),
    )
        .prop_map(
            |(
                class,
                field,
                bad,
                stress_mask,
                stress_kind,
                u,
                start,
                s,
                cart_energy,
                realism,
                seed,
            )| {
                Draw {
                    class,
                    field,
                    bad,
                    stress_mask,
                    stress_kind,
                    u,
                    start,
                    s,
                    cart_energy,
                    realism,
                    seed,
                }
            },
        )
}

/// `lo + (hi − lo)·u`.
fn lerp(u: f64, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * u
}

fn build(d: &Draw) -> Case {
    let u = &d.u;
    let paper = Params::paper();
    // Nominal: each parameter within ×/÷ 2 (lengths ×0.7–1.5) of the
    // paper's, centres of mass on their links: always a valid plant.
    let mut p = paper;
    p.m0 = paper.m0 * lerp(u[0], 0.5, 2.0);
    p.m1 = paper.m1 * lerp(u[1], 0.5, 2.0);
    p.m2 = paper.m2 * lerp(u[2], 0.5, 2.0);
    p.l1 = paper.l1 * lerp(u[3], 0.7, 1.5);
    p.l2 = paper.l2 * lerp(u[4], 0.7, 1.5);
    p.d1 = p.l1 * lerp(u[5], 0.3, 1.0);
    p.d2 = p.l2 * lerp(u[6], 0.3, 1.0);
    p.i1 = paper.i1 * lerp(u[7], 0.5, 2.0);
    p.i2 = paper.i2 * lerp(u[8], 0.5, 2.0);
    p.g = paper.g * lerp(u[9], 0.5, 1.5);
    let mut g = Gains {
        alpha: lerp(u[13], 0.1, 0.35),
        kv_margin: lerp(u[15], 1.05, 2.4),
        ..Gains::default()
    };
    g.k1 *= lerp(u[10], 0.5, 2.0);
    g.k2 *= lerp(u[11], 0.5, 2.0);
    g.k3 *= lerp(u[12], 0.5, 2.0);
    g.kd *= lerp(u[14], 0.5, 2.0);
    g.lqr.q[0] *= lerp(u[16], 0.5, 2.0);
    g.lqr.r[1] *= lerp(u[17], 0.5, 2.0);
    let s = &d.s;
    let angle = |v: f64| lerp(v, -PI, PI);
    let (start, state) = match d.start {
        0 => (
            Start::Rest,
            [
                if s[0] < 0.7 {
                    0.0
                } else {
                    lerp(s[1], -0.3, 0.3)
                },
                0.0,
                angle(s[2]),
                0.0,
                angle(s[4]),
                0.0,
            ],
        ),
        1 => (
            Start::Window,
            [
                0.0,
                0.0,
                FRAC_PI_2 + g.alpha * lerp(s[2], -0.9, 0.9),
                0.0,
                angle(s[4]),
                if s[5] < 0.5 {
                    0.0
                } else {
                    lerp(s[3], -3.0, 3.0)
                },
            ],
        ),
        2 => (
            Start::NearUpright,
            [
                lerp(s[0], -0.05, 0.05),
                lerp(s[1], -0.2, 0.2),
                FRAC_PI_2 + lerp(s[2], -0.1, 0.1),
                lerp(s[3], -0.3, 0.3),
                lerp(s[4], -0.1, 0.1),
                lerp(s[5], -0.3, 0.3),
            ],
        ),
        _ => (
            Start::Random,
            [
                lerp(s[0], -0.3, 0.3),
                lerp(s[1], -1.0, 1.0),
                angle(s[2]),
                lerp(s[3], -5.0, 5.0),
                angle(s[4]),
                lerp(s[5], -8.0, 8.0),
            ],
        ),
    };
    // Realism on one case in two: generous limits, a rail, small noise.
    let on = |bit: u8| d.realism & 0x80 != 0 && d.realism & (1 << bit) != 0;
    let realism = Realism {
        u1_max: on(0).then(|| lerp(u[18], 20.0, 500.0)),
        u2_max: on(1).then(|| lerp(u[19], 5.0, 200.0)),
        rail_half: on(2).then(|| lerp(u[20], 0.3, 3.0)),
        noise: on(3).then(|| NoiseSpec {
            sigma: [lerp(u[21], 1e-6, 1e-3); 6],
            seed: d.seed,
        }),
        ..Realism::default()
    };
    let mut c = Case {
        params: p,
        gains: g,
        state: State::from_array(state),
        start,
        controller: if d.cart_energy {
            ControllerKind::CART_ENERGY
        } else {
            ControllerKind::SWING_UP
        },
        realism,
        fault: None,
        stressed: Vec::new(),
        t_end: match start {
            Start::Window | Start::NearUpright => 4.0,
            Start::Rest | Start::Random => 7.0,
        },
    };
    match d.class {
        Class::Nominal => {}
        Class::Fault => {
            let slots = Slot::all();
            let slot = *d.field.get(&slots);
            let bad = *d.bad.get(&slot.invalid(&c));
            slot.set(&mut c, bad);
            c.fault = Some((slot, bad));
            c.t_end = 0.2;
        }
        Class::Stress => {
            // Parameters and the first gains: valid signs, extreme sizes.
            let names: Vec<(&'static str, bool)> = Params::NAMES
                .iter()
                .map(|n| (*n, true))
                .chain(Gains::NAMES.iter().map(|n| (*n, false)))
                .take(32)
                .collect();
            for (i, &(name, is_param)) in names.iter().enumerate() {
                if d.stress_mask & (1 << i) == 0 || d.stress_mask.count_ones() > 6 {
                    continue;
                }
                let typical = if is_param {
                    c.params.get(name).unwrap()
                } else {
                    c.gains.get(name).unwrap()
                };
                let k = d.stress_kind[i % 8];
                let v = match k % 5 {
                    0 => 1e300,
                    1 => 1e-300,
                    2 => typical * 1e6,
                    3 => typical * 1e-6,
                    _ => typical * 10f64.powf(lerp(f64::from(k) / 255.0, -3.0, 3.0)),
                };
                if is_param {
                    c.params.set(name, v).unwrap();
                } else {
                    c.gains.set(name, v).unwrap();
                }
                c.stressed.push(name);
            }
            c.t_end = 0.2;
        }
    }
    c
}

/// `word` occurs in `msg` with no letter, digit or `_` on either side:
/// "g" in "g must not be negative", not in "got".
fn names_word(msg: &str, word: &str) -> bool {
    let edge = |c: Option<char>| c.is_none_or(|c| !(c.is_alphanumeric() || c == '_'));
    msg.match_indices(word).any(|(i, _)| {
        edge(msg[..i].chars().next_back()) && edge(msg[i + word.len()..].chars().next())
    })
}

/// Whether `msg` names the field called `name`: by its key, or (as the
/// realism errors word it for people) by its realism table label.
fn names_field(msg: &str, name: &str) -> bool {
    names_word(msg, name)
        || dipc::model::field::find(&dipc::control::REALISM_FIELDS, name)
            .is_some_and(|f| names_word(msg, f.label))
}

/// What an extreme but valid-signed value can break beyond its own rule.
const DERIVED: [&str; 6] = [
    "mass matrix",
    "LQR",
    "Riccati",
    "linearisation",
    "E2T",
    "alpha",
];

/// The modes of the paper's supervisor, and the baseline's.
const SWING_UP_MODES: [&str; 9] = [
    "stop", "raise", "hold", "pump+", "pump-", "remove", "brake", "final", "lqr",
];
const CART_ENERGY_MODES: [&str; 2] = ["energy", "lqr"];

#[derive(Default, Debug)]
struct Tally {
    cases: usize,
    rejected: usize,
    ran: usize,
    stopped: usize,
    /// Stops by kind: divergence, solver (step budget, step size).
    diverged: usize,
    solver: usize,
    /// Runs (per method and start) that visited each mode.
    modes: BTreeMap<(&'static str, Start), BTreeMap<&'static str, usize>>,
    runs: BTreeMap<(&'static str, Start), usize>,
}

impl Tally {
    /// Runs of `method` (all starts) that visited `mode`, and all its runs.
    fn share(&self, method: &str, mode: &str) -> (usize, usize) {
        let visited = self
            .modes
            .iter()
            .filter(|((m, _), _)| *m == method)
            .map(|(_, v)| v.get(mode).copied().unwrap_or(0))
            .sum();
        let all = self
            .runs
            .iter()
            .filter(|((m, _), _)| *m == method)
            .map(|(_, n)| n)
            .sum();
        (visited, all)
    }
}

fn check(c: &Case, tally: &mut Tally) -> Result<(), TestCaseError> {
    tally.cases += 1;
    // A gain (or E2T) the method does not read is no fault of its run: each
    // method validates its own rows.
    let spec = c.controller.spec();
    let fault = c.fault.filter(|(slot, _)| match slot {
        Slot::Gain(n) => Gains::rows_of(spec).any(|r| r == *n),
        Slot::E2t => spec.aims_at_e2,
        _ => true,
    });
    let reject = |tally: &mut Tally, msg: String| {
        match (fault, c.stressed.is_empty()) {
            (Some((slot, value)), _) => prop_assert!(
                names_field(&msg, slot.name()),
                "{} = {value} was rejected without naming it: {msg}",
                slot.name()
            ),
            (None, false) => prop_assert!(
                c.stressed
                    .iter()
                    .chain(DERIVED.iter())
                    .any(|w| names_field(&msg, w)),
                "rejection names none of {:?}: {msg}",
                c.stressed
            ),
            (None, true) => prop_assert!(false, "a valid nominal case was rejected: {msg}"),
        }
        tally.rejected += 1;
        Ok(())
    };
    if let Err(e) = c.params.validate() {
        return reject(tally, e.to_string());
    }
    let input = ControllerInput {
        params: c.params,
        gains: c.gains,
        ..ControllerInput::paper(c.state)
    };
    let ctrl = match Supervisor::new(c.controller, &input) {
        Ok(s) => s,
        Err(e) => return reject(tally, e.to_string()),
    };
    let ctrl = match Realistic::new(ctrl, c.realism) {
        Ok(r) => r,
        Err(e) => return reject(tally, e.to_string()),
    };
    let opts = Options {
        max_steps: Some(if c.t_end > 1.0 { 40_000 } else { 2_000 }),
        ..Options::default()
    };
    let mut sim = match Simulation::new(c.params, ctrl, c.state, opts) {
        Ok(s) => s,
        Err(e) => return reject(tally, e.to_string()),
    };
    // Every invalid value above is rejected before a run starts.
    prop_assert!(fault.is_none(), "accepted an invalid {fault:?}");
    let mut m = Metrics::new(0.01);
    let mut visited: Vec<ModeId> = Vec::new();
    let result = run(&mut sim, c.t_end, &mut m, Rows::Steps, |s| {
        if !visited.contains(&s.mode) {
            visited.push(s.mode);
        }
    });
    match result {
        Ok(()) => {
            prop_assert!(sim.t() >= c.t_end && sim.state().is_finite());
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
    if c.fault.is_none() && c.stressed.is_empty() {
        let key = (c.controller.as_str(), c.start);
        *tally.runs.entry(key).or_default() += 1;
        let modes = tally.modes.entry(key).or_default();
        for mode in visited {
            *modes.entry(mode.as_str()).or_default() += 1;
        }
    }
    Ok(())
}

fn cases_from_env() -> u32 {
    std::env::var("DIPC_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(4_000)
}

/// Runs `cases` draws of `classes` from `seed` on a thread with room for
/// proptest's nested strategies (a debug build needs more than a test
/// thread's default stack).
fn fuzz(classes: &'static [Class], cases: u32, seed: u8) -> Tally {
    std::thread::Builder::new()
        .stack_size(64 << 20)
        .spawn(move || {
            let config = Config {
                cases,
                failure_persistence: None,
                ..Config::default()
            };
            let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]);
            let mut runner = TestRunner::new_with_rng(config, rng);
            let tally = std::cell::RefCell::new(Tally::default());
            runner
                .run(&draw(classes), |d| {
                    check(&build(&d), &mut tally.borrow_mut())
                })
                .unwrap();
            tally.into_inner()
        })
        .unwrap()
        .join()
        .unwrap()
}

#[test]
fn no_input_panics_and_every_rejection_names_its_field() {
    let cases = cases_from_env();
    let t = fuzz(&[Class::Fault, Class::Fault, Class::Stress], cases, 7);
    eprintln!(
        "fuzz (rejections): {cases} cases: {} rejected, {} ran to the end, {} stopped ({} diverged, {} solver limits)",
        t.rejected, t.ran, t.stopped, t.diverged, t.solver
    );
    assert_eq!(t.cases, cases as usize);
    assert_eq!(t.rejected + t.ran + t.stopped, cases as usize);
    // Both paths are exercised: validation and the run.
    assert!(
        t.ran + t.stopped > cases as usize / 10 && t.rejected > cases as usize / 2,
        "{t:?}"
    );
}

#[test]
fn the_fuzz_visits_every_mode() {
    let cases = (cases_from_env() / 10).max(1);
    let t = fuzz(&[Class::Nominal], cases, 8);
    eprintln!(
        "fuzz (modes): {cases} cases: {} ran to the end, {} stopped ({} diverged, {} solver limits)",
        t.ran, t.stopped, t.diverged, t.solver
    );
    for ((method, start), n) in &t.runs {
        let modes = &t.modes[&(*method, *start)];
        let shares: Vec<String> = modes
            .iter()
            .map(|(m, k)| format!("{m} {:.0}%", 100.0 * *k as f64 / *n as f64))
            .collect();
        eprintln!(
            "  {method} from {start:?} ({n} runs): {}",
            shares.join(", ")
        );
    }
    assert_eq!(t.rejected, 0, "valid nominal cases are accepted");
    assert_eq!(t.ran + t.stopped, cases as usize);
    // Too few cases make shares meaningless; the default has 400.
    if cases < 200 {
        return;
    }
    // Lower bounds from what each start must do, not from a run:
    // - raise: every start but the window's (¾ of the runs) is not
    //   settled in the window; a third of the runs at least;
    // - hold, brake, pump±: every swing-up pumps, in both directions over
    //   a few manoeuvres; half of the runs at least, a fifth per direction;
    // - final, lqr: the window starts alone (¼) are the paper's scenario
    //   on a nearby plant, which hands over within the 4 s run; a tenth.
    // - stop: the near-upright and the random starts (½) move, so each
    //   begins with a stop; two fifths of the runs at least;
    // - remove: the random starts (¼, |θ̇2| up to 8 rad/s) and the
    //   near-upright ones (¼, link 2 moving near the top) often carry more
    //   than E2T; a tenth of the runs at least.
    let bounds = [
        ("stop", 0.4),
        ("remove", 0.1),
        ("raise", 0.3),
        ("hold", 0.5),
        ("pump+", 0.2),
        ("pump-", 0.2),
        ("brake", 0.5),
        ("final", 0.1),
        ("lqr", 0.1),
    ];
    for (mode, min) in bounds {
        let (visited, all) = t.share("swing-up", mode);
        assert!(
            visited as f64 >= min * all as f64,
            "swing-up: {mode} in {visited} of {all} runs, want ≥ {:.0}%",
            100.0 * min
        );
    }
    // Every mode the swing-up has (held, the supervisor's, aside) is bound
    // above: a mode added to it, or dropped from the list, fails here.
    let names = |f: fn(&ModeId) -> bool| -> Vec<&'static str> {
        let mut v: Vec<_> = ModeId::all().filter(f).map(|m| m.as_str()).collect();
        v.sort_unstable();
        v
    };
    let sorted = |v: &[&'static str]| {
        let mut v = v.to_vec();
        v.sort_unstable();
        v
    };
    let swing_up = names(|m| m.method() == "swing-up");
    assert_eq!(swing_up, sorted(&SWING_UP_MODES));
    assert_eq!(swing_up, sorted(&bounds.map(|(m, _)| m)));
    // The baseline pumps from rest and from random states (half of its
    // runs), and catches at once near the upright (a quarter).
    let bounds = [("energy", 0.4), ("lqr", 0.15)];
    for (mode, min) in bounds {
        let (visited, all) = t.share("cart-energy", mode);
        assert!(
            visited as f64 >= min * all as f64,
            "cart-energy: {mode} in {visited} of {all} runs, want ≥ {:.0}%",
            100.0 * min
        );
    }
    let cart_energy = names(|m| m.method() == "cart-energy");
    assert_eq!(cart_energy, sorted(&CART_ENERGY_MODES));
    assert_eq!(cart_energy, sorted(&bounds.map(|(m, _)| m)));
}
