//! The `optimal` method (issue 39): a planned swing-up under the limits,
//! tracked, handed to LQR; compared with the paper's method run under the
//! same limits, from the paper's start and from hanging.

mod common;

use common::Rng;
use dipc::control::ControllerKind;
use dipc::sim::{outcome, Outcome, Preset, Scenario, ScenarioError};

/// The limit sets of the issue: the paper's own peaks, 200 N / 50 N·m, the
/// rig's 100 N / 20 N·m.
const LIMITS: [[f64; 2]; 3] = [[444.6, 165.5], [200.0, 50.0], [100.0, 20.0]];

fn optimal() -> ControllerKind {
    ControllerKind::parse("optimal").expect("listed")
}

fn scenario(preset: Preset, controller: ControllerKind, lim: [f64; 2]) -> Scenario {
    let mut s = preset.scenario();
    s.controller = controller;
    s.realism.u1_max = Some(lim[0]);
    s.realism.u2_max = Some(lim[1]);
    s.t_end = 10.0;
    s
}

/// The run's time to the catch, after checking that it balanced at the
/// end with every sample inside the limits and the planner's ±0.5 m.
fn caught(o: &Outcome, lim: [f64; 2], what: &str) -> f64 {
    assert_eq!(o.error, None, "{what}");
    assert!(
        o.stabilised(),
        "{what}: not stabilised, ended at {:?}",
        o.end
    );
    let m = o.metrics.as_ref().expect("ran");
    assert!(
        m.max_abs_u1 <= lim[0] * (1.0 + 1e-12),
        "{what}: |u1| {}",
        m.max_abs_u1
    );
    assert!(
        m.max_abs_u2 <= lim[1] * (1.0 + 1e-12),
        "{what}: |u2| {}",
        m.max_abs_u2
    );
    assert!(m.max_abs_x < 0.5, "{what}: |x| {}", m.max_abs_x);
    m.t_lqr.expect("caught")
}

/// From `preset`'s start under each limit set: balanced, inside the limits
/// and the rail, sooner than the paper's method under the same limits.
fn faster_than_the_paper(preset: Preset) {
    for lim in LIMITS {
        let what = format!("{} at {lim:?}", preset.name());
        let paper = outcome(&scenario(preset, ControllerKind::SWING_UP, lim));
        let t_paper = paper
            .metrics
            .as_ref()
            .and_then(|m| m.t_lqr)
            .expect("the paper catches");
        let t = caught(&outcome(&scenario(preset, optimal(), lim)), lim, &what);
        assert!(t < t_paper, "{what}: {t} s, the paper's method {t_paper} s");
    }
}

#[test]
fn from_the_paper_start_faster_than_the_paper_under_each_limit_set() {
    faster_than_the_paper(Preset::Paper);
}

#[test]
fn from_hanging_faster_than_the_paper_under_each_limit_set() {
    faster_than_the_paper(Preset::Hanging);
}

#[test]
fn tracks_on_a_sampled_delayed_estimate() {
    let lim = LIMITS[2];
    let mut s = scenario(Preset::Paper, optimal(), lim);
    s.realism.control_rate = Some(1000.0);
    s.realism.delay = Some(1e-3);
    s.realism.enc_counts = Some(4096.0);
    s.realism.enc_cart = Some(2.3e-5);
    s.realism.estimator = Some(30.0);
    let o = outcome(&s);
    assert_eq!(o.error, None);
    let m = o.metrics.as_ref().expect("ran");
    assert!(m.t_lqr.is_some() && m.max_abs_x < 0.5 && m.max_abs_u1 <= lim[0]);
    // The encoders' cells leave a small limit cycle, not a fall.
    let e = o.end.expect("ran").upright_error();
    assert!(e.iter().all(|v| v.abs() < 0.1), "{e:?}");
}

#[test]
fn refuses_the_rows_it_does_not_honour_by_name() {
    let mut s = scenario(Preset::Paper, optimal(), LIMITS[0]);
    s.realism.control_rate = Some(1000.0);
    s.realism.actuator_lag = Some(1e-3);
    match s.validate() {
        Err(e @ ScenarioError::NotHonoured { .. }) => {
            assert_eq!(e.field(), Some("actuator_lag"));
            assert!(e.to_string().contains("optimal does not honour"), "{e}");
        }
        other => panic!("{other:?}"),
    }
}

/// A plant, limits and a start drawn from `seed`: masses and lengths within
/// ±30 % of the paper's, limits from a tenth of the paper's peaks to them,
/// a start anywhere with both links at rest.
fn drawn(seed: u64) -> Scenario {
    let mut rng = Rng::new(seed);
    let mut s = Preset::Paper.scenario();
    s.controller = optimal();
    for name in ["m0", "m1", "m2", "l1", "l2"] {
        let v = s.params.get(name).expect("a row") * rng.range(0.7, 1.3);
        s.params.set(name, v).expect("positive");
    }
    // The links' centres and inertias follow their lengths and masses.
    s.params.d1 = 0.79 * s.params.l1;
    s.params.d2 = 0.5 * s.params.l2;
    s.params.i1 = s.params.m1 * s.params.l1 * s.params.l1 / 12.0;
    s.params.i2 = s.params.m2 * s.params.l2 * s.params.l2 / 12.0;
    s.realism.u1_max = Some(444.6 * rng.range(0.1, 1.0));
    s.realism.u2_max = Some(165.5 * rng.range(0.1, 1.0));
    s.initial.th1 = rng.range(-std::f64::consts::PI, std::f64::consts::PI);
    s.initial.th2 = rng.range(-std::f64::consts::PI, std::f64::consts::PI);
    s.t_end = 12.0;
    s
}

/// Cases of the fuzz (`DIPC_OPTIMAL_CASES` for more; each plans once).
fn cases() -> u64 {
    std::env::var("DIPC_OPTIMAL_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3)
}

#[test]
fn a_fuzz_of_plants_limits_and_starts_plans_or_refuses_plainly() {
    for seed in 0..cases() {
        let s = drawn(seed);
        let what = format!("seed {seed}: {:?} {:?}", s.params, s.initial);
        let mut samples = Vec::new();
        let o = dipc::sim::outcome::observed(&s, |x| samples.push(*x));
        match &o.error {
            Some(e) => assert!(e.starts_with("no trajectory"), "{what}: {e}"),
            None => {
                let lim = [s.realism.u1_max.unwrap(), s.realism.u2_max.unwrap()];
                let m = o.metrics.as_ref().expect("ran");
                assert!(
                    m.max_abs_u1 <= lim[0] * (1.0 + 1e-12)
                        && m.max_abs_u2 <= lim[1] * (1.0 + 1e-12),
                    "{what}"
                );
                assert!(samples.iter().all(|x| x.state.is_finite()), "{what}: NaN");
                assert!(m.max_abs_x < 0.5, "{what}: |x| {}", m.max_abs_x);
                // Once caught, balancing at the end (settling may take
                // longer than the run; a slow plan may still be tracked).
                if m.t_lqr.is_some() {
                    let e = o.end.expect("ran").upright_error();
                    assert!(
                        e[2..].iter().all(|v| v.abs() < 0.05),
                        "{what}: ended at {e:?}"
                    );
                }
            }
        }
        eprintln!("seed {seed}: {}", o.error.as_deref().unwrap_or("caught"));
    }
}

#[test]
fn a_hold_of_tip_2_while_it_balances_is_balanced_through_as_the_swing_ups_is() {
    use dipc::control::Controller;
    use dipc::model::kinematics::Body;
    use dipc::sim::Perturbation;
    // It catches in 0.14 s from the paper's start (paper-reproduction.md):
    // holds of 5 s from 1 s, 2 s and 3 s; one plan (kept) for them all.
    for t0 in [1.0, 2.0, 3.0] {
        let mut scn = scenario(Preset::Paper, optimal(), LIMITS[0]);
        scn.t_end = t0 + 12.0;
        scn.perturbations = vec![Perturbation::Hold {
            body: Body::Tip2,
            t0,
            t1: t0 + 5.0,
        }];
        let mut sim = scn.build().unwrap();
        let mut modes = Vec::new();
        sim.run_until(scn.t_end, |sim, _| {
            let m = sim.controller().mode();
            if sim.t() >= 0.5 && modes.last() != Some(&m) {
                modes.push(m);
            }
        })
        .unwrap();
        assert!(
            modes.iter().all(|m| m.balances()),
            "hold from {t0} s: {modes:?}"
        );
        assert!(
            dipc::sim::metrics::near_upright(sim.state()),
            "hold from {t0} s: {:?}",
            sim.state()
        );
    }
}

#[test]
fn a_link_naming_it_is_read_without_planning() {
    use dipc::sim::share;
    // Limits no other test plans under: nothing of this input is kept yet.
    let link = "#v1&strategy=optimal&u1_max=123.25&u2_max=31.5&ghost=on&ghost.strategy=optimal";
    let (shared, messages) = share::decode(link, share::Shared::default());
    assert!(messages.is_empty(), "{messages:?}");
    assert_eq!(shared.scenario.controller, optimal());
    let prepare = optimal().spec().prepare.expect("optimal prepares");
    assert!(
        !(prepare.ready)(&shared.scenario.controller_input()),
        "the link's check planned"
    );
    assert!(shared.scenario.costly());
    shared.scenario.check().unwrap();
}

#[test]
fn the_cli_names_a_refused_row_and_switches_a_presets_rows_off() {
    let dipc = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_dipc"))
            .args([
                "simulate",
                "--preset",
                "rig",
                "--controller",
                "optimal",
                "--t-end",
                "0.01",
                "--quiet",
            ])
            .args(args)
            .output()
            .expect("runs");
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (code, err) = dipc(&[]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("does not honour the realism row `integral`"),
        "{err}"
    );
    let (code, err) = dipc(&["--without", "nope"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("no realism row `nope`"), "{err}");
    // The rows it refuses off: the next refused one is named, then none.
    let (code, err) = dipc(&["--without", "integral"]);
    assert!(code == Some(2) && err.contains("`friction_ff`"), "{err}");
}
