//! The robustness scorecard (issue 15): a card is reproducible bit for bit
//! from its seed, each criterion's job sets its own knob (and only it), a
//! gentle level passes and an absurd one fails, a job's run is `dipc
//! simulate`'s, and the scores and the worst job follow from the results.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use dipc::control::{Belief, Realism};
use dipc::model::kinematics::Body;
use dipc::model::PARAM_FIELDS;
use dipc::sim::outcome;
use dipc::sim::{Perturbation, Preset, Scenario};
use dipc::study::robustness::{
    run_job, score, worst, Card, Criterion, Job, JobResult, Ladder, BASE_RATE, HOLD, MODEL_ROWS,
    PUSH_FROM, PUSH_RECOVER, RUNS,
};

/// A card of one level per criterion at `levels[i]` (in [`Criterion::ALL`]
/// order), `runs` runs each.
fn card(levels: [f64; 6], runs: usize, t_end: f64) -> Card {
    let mut c = Card::new(Preset::Paper.scenario(), 42);
    c.ladders = Criterion::ALL
        .into_iter()
        .zip(levels)
        .map(|(criterion, l)| Ladder {
            criterion,
            levels: vec![l],
        })
        .collect();
    c.runs = runs;
    c.t_end = t_end;
    c
}

fn run_all(c: &Card) -> Vec<(Job, JobResult)> {
    c.jobs()
        .into_iter()
        .map(|j| {
            let r = run_job(&j);
            (j, r)
        })
        .collect()
}

#[test]
fn names_are_the_contract() {
    let names = Criterion::ALL.map(Criterion::name);
    assert_eq!(
        names,
        [
            "model",
            "noise",
            "torque_noise",
            "torque_response",
            "delay",
            "perturbation"
        ]
    );
    for c in Criterion::ALL {
        assert_eq!(Criterion::parse(c.name()), Some(c));
        assert!(!c.help().is_empty());
        assert!(c.check(-1.0).is_err() && c.check(f64::NAN).is_err());
    }
    assert!(Criterion::Model.check(1.0).is_err() && Criterion::Delay.check(1.0).is_ok());
}

#[test]
fn the_card_is_reproducible_from_its_seed() {
    // A short horizon: what matters is that nothing random escapes the seed.
    let c = card([0.2, 1e-3, 1.0, 1e-3, 5e-4, 1.0], 1, 2.5);
    let (a, b) = (run_all(&c), run_all(&c));
    assert_eq!(a.len(), 6);
    for ((ja, ra), (jb, rb)) in a.iter().zip(&b) {
        assert_eq!(ja.scenario, jb.scenario);
        assert_eq!(ra, rb, "{:?} level {}", ja.criterion, ja.level);
    }
    // Another seed draws other runs.
    let other = Card {
        seed: 43,
        ..c.clone()
    };
    let (ja, jb) = (c.jobs(), other.jobs());
    for i in [0, 1, 2, 5] {
        assert!(
            ja[i].scenario != jb[i].scenario,
            "{:?} ignores the seed",
            ja[i].criterion
        );
    }
}

#[test]
fn jobs_cover_every_level_and_run() {
    let c = Card::new(Scenario::default(), 1);
    let jobs = c.jobs();
    let levels: usize = c.ladders.iter().map(|l| l.levels.len()).sum();
    assert_eq!(jobs.len(), levels * RUNS);
    assert_eq!(c.ladders.len(), 6);
    for l in &c.ladders {
        assert!((4..=6).contains(&l.levels.len()), "{:?}", l.criterion);
        assert!(l.levels.windows(2).all(|w| w[0] < w[1]), "gentle to hard");
        assert!(l.levels.iter().all(|&v| l.criterion.check(v).is_ok()));
    }
    let c3 = Card { runs: 3, ..c };
    assert_eq!(c3.jobs().len(), levels * 3);
    for j in c3.jobs() {
        assert_eq!(j.scenario.t_end, c3.t_end);
        assert!(j.run < 3);
    }
}

#[test]
fn each_criterion_sets_its_own_knob() {
    let levels = [0.3, 2e-3, 4.0, 5e-3, 1e-3, 0.5];
    let c = card(levels, 3, 10.0);
    let base = c.base.realism;
    let runs_of = |cr: Criterion| -> Vec<Job> {
        c.jobs().into_iter().filter(|j| j.criterion == cr).collect()
    };
    // Every knob off again, to compare the rest with the base.
    let rest = |r: &Realism| Realism {
        believe: base.believe,
        noise: None,
        u1_noise: None,
        u2_noise: None,
        control_rate: None,
        actuator_lag: None,
        delay: None,
        seed: base.seed,
        ..*r
    };
    for cr in Criterion::ALL {
        let jobs = runs_of(cr);
        assert_eq!(jobs.len(), 3);
        for j in &jobs {
            assert_eq!(rest(&j.scenario.realism), rest(&base), "{cr:?}");
            assert_eq!(j.scenario.params, c.base.params);
            assert_eq!(
                !j.scenario.perturbations.is_empty(),
                cr == Criterion::Perturbation
            );
        }
    }
    for j in runs_of(Criterion::Model) {
        for (f, b) in PARAM_FIELDS.iter().zip(j.scenario.realism.believe) {
            match b {
                Belief::Scale(k) if MODEL_ROWS.contains(&f.name) => {
                    assert!((0.7..=1.3).contains(&k) && k != 1.0, "{}: {k}", f.name)
                }
                b => assert!(
                    b == Belief::Nominal && !MODEL_ROWS.contains(&f.name),
                    "{}",
                    f.name
                ),
            }
        }
        let believed = j.scenario.realism.believed(&j.scenario.params);
        assert!(believed.validate().is_ok());
    }
    let noise: Vec<_> = runs_of(Criterion::Noise)
        .iter()
        .map(|j| j.scenario.realism.noise.unwrap())
        .collect();
    for n in &noise {
        assert_eq!(n.sigma, [2e-3, 2e-2, 2e-3, 2e-2, 2e-3, 2e-2]);
    }
    assert!(noise[0].seed != noise[1].seed && noise[1].seed != noise[2].seed);
    let tn = runs_of(Criterion::TorqueNoise);
    for j in &tn {
        let r = j.scenario.realism;
        assert_eq!((r.u1_noise, r.u2_noise), (Some(4.0), Some(0.4)));
    }
    assert!(tn[0].scenario.realism.seed != tn[1].scenario.realism.seed);
    for j in runs_of(Criterion::TorqueResponse) {
        let r = j.scenario.realism;
        assert_eq!(
            (r.control_rate, r.actuator_lag),
            (Some(BASE_RATE), Some(5e-3))
        );
    }
    for j in runs_of(Criterion::Delay) {
        let r = j.scenario.realism;
        assert_eq!((r.control_rate, r.delay), (Some(BASE_RATE), Some(1e-3)));
    }
    let pushes: Vec<(f64, f64)> = runs_of(Criterion::Perturbation)
        .iter()
        .map(|j| match j.scenario.perturbations[..] {
            [Perturbation::Push {
                body: Body::Cart,
                t,
                j,
            }] => (t, j),
            ref other => panic!("one push on the cart, got {other:?}"),
        })
        .collect();
    for &(t, j) in &pushes {
        assert_eq!(j.abs(), 0.5);
        assert!(t >= PUSH_FROM && t <= c.t_end - HOLD - PUSH_RECOVER);
    }
    assert!(pushes[0].0 != pushes[1].0 && pushes[1].0 != pushes[2].0);
}

#[test]
fn a_gentle_level_passes_and_an_absurd_one_fails() {
    let gentle = run_all(&card([1e-9; 6], 1, 4.0));
    for (j, r) in &gentle {
        assert!(r.success, "{:?} at 1e-9: {r:?}", j.criterion);
        assert!(r.hold_angle < 0.2 && r.error.is_none());
    }
    // The cheap absurd ones: a model off by up to 90 %, a 50 ms delay
    // (k3·τ = 50 ≫ π/2: the brake diverges), a 100 N·s kick, a 1 s lag.
    let mut c = card([0.9, 1e-9, 1e-9, 1.0, 0.05, 100.0], 1, 4.0);
    c.ladders.retain(|l| l.levels[0] > 1e-3);
    let absurd = run_all(&c);
    assert_eq!(absurd.len(), 4);
    for (j, r) in &absurd {
        assert!(!r.success, "{:?} passed: {r:?}", j.criterion);
    }
    let delay = &absurd
        .iter()
        .find(|(j, _)| j.criterion == Criterion::Delay)
        .unwrap()
        .1;
    assert!(
        delay.error.as_ref().is_some_and(|e| e.contains("diverged")),
        "{delay:?}"
    );
    assert_eq!(delay.hold_angle, f64::INFINITY);
}

#[test]
fn a_job_is_the_simulate_run_of_its_scenario_push_included() {
    let c = card([0.2, 1e-9, 1e-9, 1e-9, 1e-9, 2.0], 1, 4.0);
    let jobs = c.jobs();
    for job in [&jobs[0], &jobs[5]] {
        let r = run_job(job);
        let m = outcome(&job.scenario).metrics.unwrap();
        assert_eq!(
            (r.max_abs_x, r.max_abs_u1, r.max_abs_u2, r.t_catch),
            (m.max_abs_x, m.max_abs_u1, m.max_abs_u2, m.t_lqr),
            "{:?}",
            job.criterion
        );
    }
    // The push moved the cart more than the run without it.
    let mut quiet = jobs[5].scenario.clone();
    quiet.perturbations.clear();
    let pushed = outcome(&jobs[5].scenario).metrics.unwrap();
    assert!(pushed.max_abs_x > outcome(&quiet).metrics.unwrap().max_abs_x);
}

#[test]
fn scores_and_the_worst_job_follow_from_the_results() {
    let mut c = Card::new(Scenario::default(), 5);
    c.runs = 2;
    for l in &mut c.ladders {
        l.levels.truncate(4);
    }
    let ok = JobResult {
        success: true,
        error: None,
        t_catch: Some(1.6),
        max_abs_x: 0.1,
        max_abs_u1: 400.0,
        max_abs_u2: 10.0,
        hold_angle: 0.01,
        hold_xdot: 0.01,
        hold_rate: 0.01,
        final_angle: 0.0,
    };
    let fail = JobResult {
        success: false,
        ..ok.clone()
    };
    // Noise fails run 1 of level 2 and both of level 3 (score 5/8 = 0.625);
    // delay fails run 0 of level 3 only (7/8); the rest pass.
    let results: Vec<(Job, JobResult)> = c
        .jobs()
        .into_iter()
        .map(|j| {
            let bad = matches!(
                (j.criterion, j.level, j.run),
                (Criterion::Noise, 2, 1) | (Criterion::Noise, 3, _) | (Criterion::Delay, 3, 0)
            );
            let r = if bad { fail.clone() } else { ok.clone() };
            (j, r)
        })
        .collect();
    let (scores, total) = score(&c, &results);
    let by = |cr: Criterion| scores.iter().find(|s| s.criterion == cr).unwrap();
    assert_eq!(by(Criterion::Noise).fractions, [1.0, 1.0, 0.5, 0.0]);
    assert_eq!(by(Criterion::Noise).score, 0.625);
    assert_eq!(by(Criterion::Delay).score, 0.875);
    assert_eq!(by(Criterion::Model).score, 1.0);
    assert_eq!(by(Criterion::Model).levels, c.ladders[0].levels);
    assert!((total - (4.0 + 0.625 + 0.875) / 6.0).abs() < 1e-15);
    let w = worst(&results).unwrap();
    assert_eq!((w.criterion, w.level, w.run), (Criterion::Noise, 2, 1));
    // Partial results: levels without any are NaN and left out.
    let first: Vec<_> = results
        .iter()
        .filter(|(j, _)| j.level == 0)
        .cloned()
        .collect();
    let (partial, total) = score(&c, &first);
    assert!(partial[0].fractions[1].is_nan());
    assert_eq!((partial[0].score, total), (1.0, 1.0));
    let all_ok: Vec<_> = results
        .iter()
        .map(|(j, _)| (j.clone(), ok.clone()))
        .collect();
    assert!(worst(&all_ok).is_none());
}

/// Issue 23: strict isolation. Every field of a job's scenario other than
/// its criterion's own knob equals the base's (the horizon is the card's):
/// a criterion that also set another knob, or dropped one of the base's,
/// fails here. The base has knobs of its own on (limits, a rail, encoders'
/// filter) that no criterion may touch.
#[test]
fn a_job_differs_from_the_base_only_in_its_criterions_own_fields() {
    let mut base = Preset::Paper.scenario();
    base.realism.u1_max = Some(300.0);
    base.realism.u2_max = Some(50.0);
    base.realism.rail_half = Some(2.0);
    base.realism.seed = 9;
    let mut c = card([0.3, 2e-3, 4.0, 5e-3, 1e-3, 0.5], 3, 10.0);
    c.base = base.clone();
    let jobs = c.jobs();
    assert_eq!(jobs.len(), 6 * 3);
    for j in &jobs {
        assert_eq!(j.scenario.t_end, c.t_end);
        let mut s = j.scenario.clone();
        s.t_end = base.t_end;
        // Put the criterion's own fields back to the base's.
        let own: &[&str] = match j.criterion {
            Criterion::Model => {
                s.realism.believe = base.realism.believe;
                &["believe"]
            }
            Criterion::Noise => {
                s.realism.noise = base.realism.noise;
                &["noise"]
            }
            Criterion::TorqueNoise => {
                s.realism.u1_noise = base.realism.u1_noise;
                s.realism.u2_noise = base.realism.u2_noise;
                s.realism.seed = base.realism.seed;
                &["u1_noise", "u2_noise", "seed"]
            }
            Criterion::TorqueResponse => {
                s.realism.control_rate = base.realism.control_rate;
                s.realism.actuator_lag = base.realism.actuator_lag;
                &["control_rate", "actuator_lag"]
            }
            Criterion::Delay => {
                s.realism.control_rate = base.realism.control_rate;
                s.realism.delay = base.realism.delay;
                &["control_rate", "delay"]
            }
            Criterion::Perturbation => {
                s.perturbations.clone_from(&base.perturbations);
                &["perturbations"]
            }
        };
        assert_eq!(
            s, base,
            "{:?} (run {}) changed more than {own:?}",
            j.criterion, j.run
        );
        // And it did change its own knob.
        if j.criterion == Criterion::Perturbation {
            assert_ne!(j.scenario.perturbations, base.perturbations);
        } else {
            assert_ne!(j.scenario.realism, base.realism, "{:?}", j.criterion);
        }
    }
}
