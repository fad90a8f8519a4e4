//! `study::tune`: the search finds gains that stabilise the paper's pendulum
//! within limits its default gains break, spends no more runs than its
//! budget, and is deterministic.

use dipc::sim::{Preset, Scenario};
use dipc::study::robustness::{run_job, score, Card};
use dipc::study::tune::{gains_arg, Limits, Objective, Tune, TuneError, CARD_SEED};

fn base() -> Scenario {
    Scenario {
        t_end: 10.0,
        ..Preset::Paper.scenario()
    }
}

fn tune(budget: usize) -> Tune {
    Tune {
        base: base(),
        free: vec!["k1", "k2", "k3", "alpha"],
        limits: Limits {
            u1: Some(30.0),
            u2: Some(10.0),
            x: Some(0.3),
        },
        objective: Objective::TLqr,
        budget,
        seed: 1,
    }
}

#[test]
fn tuned_gains_meet_limits_the_paper_gains_break() {
    let t = tune(400);
    let mut calls = 0;
    let r = t.run(|n, _| calls = n).unwrap();
    assert!(!r.start.feasible, "the paper's gains already meet 30 N");
    assert!(
        r.best.feasible,
        "no feasible gains in 400 runs: {:?}",
        r.best.cost
    );
    assert!(r.evaluations <= 400 && calls == r.evaluations);
    // Re-run from the printed gains alone, as `dipc simulate --gain` would.
    let mut scn = base();
    for item in gains_arg(&t.free, &r.best.gains).split(',') {
        let (k, v) = item.split_once('=').unwrap();
        scn.gains.set(k, v.parse().unwrap()).unwrap();
    }
    assert_eq!(
        scn.gains, r.best.gains,
        "the gains string reads back exactly"
    );
    let again = t.trial(scn.gains);
    let m = again.metrics.unwrap();
    assert!(again.feasible && m.stabilised());
    assert!(
        m.max_abs_u1 <= 30.0 && m.max_abs_u2 <= 10.0 && m.max_abs_x <= 0.3,
        "{m:?}"
    );
}

#[test]
fn the_search_is_deterministic_and_keeps_its_budget() {
    let a = tune(40).run(|_, _| {}).unwrap();
    let b = tune(40).run(|_, _| {}).unwrap();
    assert_eq!(a.best.gains, b.best.gains);
    assert_eq!(a.evaluations, b.evaluations);
    assert!(a.evaluations <= 40);
}

#[test]
fn bad_searches_are_refused_by_name() {
    let mut t = tune(10);
    t.free = vec!["k9"];
    assert_eq!(t.validate(), Err(TuneError::Unknown("k9".into())));
    t.free = vec![];
    assert_eq!(t.validate(), Err(TuneError::NoFree));
    let mut t = tune(10);
    t.limits.u1 = Some(-1.0);
    assert_eq!(t.validate(), Err(TuneError::Limit("max_u1")));
}

#[test]
fn a_search_sliced_into_frames_makes_the_same_runs() {
    // The app runs a few runs per frame: the slicing must not change the
    // search.
    let whole = tune(40).run(|_, _| {}).unwrap();
    let mut s = dipc::study::tune::Search::new(tune(40)).unwrap();
    while s.step(7).unwrap() {}
    let sliced = s.finish();
    assert_eq!(sliced.best.gains, whole.best.gains);
    assert_eq!(sliced.evaluations, whole.evaluations);
}

#[test]
fn the_robustness_objective_scores_the_trial_gains_on_the_default_card() {
    let t = Tune {
        base: Preset::Paper.scenario(),
        limits: Limits::default(),
        objective: Objective::Robustness,
        ..tune(1)
    };
    // k3 = 300 scores 0.711 on the default card, the paper's gains 0.722:
    // an objective that scored the base's gains would be caught.
    let mut g = t.base.gains;
    g.set("k3", 300.0).unwrap();
    let trial = t.trial(g);
    let card = Card::new(
        Scenario {
            gains: g,
            ..t.base.clone()
        },
        CARD_SEED,
    );
    let results: Vec<_> = card
        .jobs()
        .into_iter()
        .map(|j| {
            let r = run_job(&j);
            (j, r)
        })
        .collect();
    let (_, total) = score(&card, &results);
    assert!(trial.feasible, "the nominal run with k3 = 300 stabilises");
    assert_eq!(trial.cost, 1.0 - total);
    assert_eq!(Objective::Robustness.name(), "robustness");
}
