//! `study::tune`'s parts pinned one by one: the cost's terms, the
//! coordinates, the first simplex, the budget's split, the memo, the merge.
//! Short runs (the paper's swing-up catches at 1.66 s), so these are fast;
//! tests/tune.rs runs whole searches.

use super::*;
use crate::sim::Preset;

/// The paper's preset, to `t_end`.
fn base(t_end: f64) -> Scenario {
    Scenario {
        t_end,
        ..Preset::Paper.scenario()
    }
}

fn tune(budget: usize) -> Tune {
    Tune {
        base: base(6.0),
        free: vec!["k1", "alpha", "q_x"],
        limits: Limits::default(),
        objective: Objective::TLqr,
        budget,
        seed: 7,
    }
}

fn row(name: &str) -> &'static Field<Gains> {
    Gains::field(name).unwrap()
}

#[test]
fn objectives_are_their_metrics_rows() {
    let keys: Vec<&str> = Objective::ALL.iter().map(|o| o.name()).collect();
    assert_eq!(
        keys,
        ["t_lqr", "t_stab", "energy", "max_abs_u1", "robustness"]
    );
    assert_eq!(Objective::default(), Objective::TLqr);
    for o in Objective::ALL {
        let help = o.help();
        match o.metric() {
            Some(m) => assert_eq!(help, m.titled()),
            None => assert!(help.contains("robustness scorecard"), "{help}"),
        }
    }
}

#[test]
fn each_limit_must_be_positive_and_finite() {
    let t = tune(10);
    assert_eq!(t.validate(), Ok(()));
    for (name, set) in [
        (
            "max_u1",
            (|l: &mut Limits, v| l.u1 = v) as fn(&mut Limits, Option<f64>),
        ),
        ("max_u2", |l, v| l.u2 = v),
        ("max_x", |l, v| l.x = v),
    ] {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let mut t = tune(10);
            set(&mut t.limits, Some(bad));
            assert_eq!(t.validate(), Err(TuneError::Limit(name)), "{name} = {bad}");
        }
        let mut t = tune(10);
        set(&mut t.limits, Some(1e-6));
        assert_eq!(t.validate(), Ok(()), "{name} small but positive");
    }
    let mut t = tune(10);
    t.free.push("k9");
    assert_eq!(t.validate(), Err(TuneError::Unknown("k9".into())));
    let mut t = tune(10);
    t.base.t_end = -1.0;
    assert!(matches!(t.validate(), Err(TuneError::Base(_))));
    assert!(matches!(t.start(), Err(TuneError::Base(_))));
}

#[test]
fn coordinates_are_logs_on_log_rows_and_clamped_on_the_way_back() {
    let (k1, alpha, q_x) = (row("k1"), row("alpha"), row("q_x"));
    assert_eq!(to_coordinate(k1, 2.0), libm::log(2.0));
    assert_eq!(to_coordinate(alpha, 0.3), 0.3);
    // A zero weight has a finite coordinate (the smallest positive's log).
    assert_eq!(to_coordinate(q_x, 0.0), libm::log(f64::MIN_POSITIVE));
    assert!((from_coordinate(k1, libm::log(2.0)) - 2.0).abs() < 1e-15);
    assert_eq!(from_coordinate(k1, 100.0), k1.range.1);
    assert_eq!(from_coordinate(k1, -100.0), k1.range.0);
    assert_eq!(from_coordinate(alpha, 0.3), 0.3);
    assert_eq!(from_coordinate(alpha, 5.0), alpha.range.1);
    assert_eq!(from_coordinate(alpha, -5.0), alpha.range.0);
    // q_x's range starts at 0: its log row stops at 1e-9, above zero.
    assert_eq!(from_coordinate(q_x, -100.0), 1e-9);
    assert_eq!(from_coordinate(q_x, 20.0), q_x.range.1);
}

#[test]
fn gains_at_sets_the_free_gains_only() {
    let t = tune(10);
    let g = t.gains_at(&[libm::log(2.0), 0.3, libm::log(5.0)]);
    assert!((g.k1 - 2.0).abs() < 1e-15);
    assert_eq!(g.alpha, 0.3);
    assert!((g.lqr.q[0] - 5.0).abs() < 1e-14);
    let mut rest = g;
    (rest.k1, rest.alpha, rest.lqr.q[0]) =
        (t.base.gains.k1, t.base.gains.alpha, t.base.gains.lqr.q[0]);
    assert_eq!(rest, t.base.gains);
    // A shorter point sets the first gains only.
    let g = t.gains_at(&[libm::log(2.0)]);
    assert_eq!(
        (g.alpha, g.lqr.q[0]),
        (t.base.gains.alpha, t.base.gains.lqr.q[0])
    );
}

#[test]
fn a_trial_costs_its_objective_plus_each_overshoot() {
    let t = tune(10);
    let free = t.trial(t.base.gains);
    let m = free.metrics.clone().unwrap();
    assert!(free.feasible && m.stabilised());
    assert_eq!(free.cost, m.t_lqr.unwrap());
    assert_eq!(free.energy, m.work);
    // Each limit at ⅘ of its peak: a quarter over, 25 added to the cost.
    for (k, limits) in [
        Limits {
            u1: Some(0.8 * m.max_abs_u1),
            ..Limits::default()
        },
        Limits {
            u2: Some(0.8 * m.max_abs_u2),
            ..Limits::default()
        },
        Limits {
            x: Some(0.8 * m.max_abs_x),
            ..Limits::default()
        },
    ]
    .into_iter()
    .enumerate()
    {
        let tight = Tune {
            limits,
            ..t.clone()
        };
        let r = tight.trial(t.base.gains);
        assert!(!r.feasible, "limit {k}");
        assert!(
            (r.cost - free.cost - 25.0).abs() < 1e-9,
            "limit {k}: {}",
            r.cost
        );
    }
    // All three over: the penalties add up.
    let all = Tune {
        limits: Limits {
            u1: Some(0.5 * m.max_abs_u1),
            u2: Some(0.8 * m.max_abs_u2),
            x: Some(0.8 * m.max_abs_x),
        },
        ..t.clone()
    };
    assert!((all.trial(t.base.gains).cost - free.cost - 150.0).abs() < 1e-9);
    // A limit the run keeps costs nothing.
    let loose = Tune {
        limits: Limits {
            u1: Some(2.0 * m.max_abs_u1),
            u2: Some(m.max_abs_u2),
            x: Some(2.0 * m.max_abs_x),
        },
        ..t.clone()
    };
    let r = loose.trial(t.base.gains);
    assert!(r.feasible);
    assert_eq!(r.cost, free.cost);
}

#[test]
fn the_other_objectives_cost_their_metric() {
    let t = tune(10);
    let m = t.trial(t.base.gains).metrics.unwrap();
    for (objective, value) in [
        (Objective::TStab, m.stable_since.unwrap()),
        (Objective::Energy, m.work),
        (Objective::PeakU1, m.max_abs_u1),
    ] {
        let r = Tune {
            objective,
            ..t.clone()
        }
        .trial(t.base.gains);
        assert_eq!(r.cost, value, "{objective:?}");
    }
}

#[test]
fn a_run_that_does_not_stabilise_costs_the_horizon_and_more() {
    // Stopped at 1 s, before the catch: t_lqr never reached.
    let t = Tune {
        base: base(1.0),
        ..tune(10)
    };
    let r = t.trial(t.base.gains);
    let m = r.metrics.clone().unwrap();
    assert!(m.t_lqr.is_none() && !r.feasible);
    assert_eq!(r.cost, 1.0 + UNSTABLE);
    // One that cannot start has no metrics and an infinite cost.
    let mut g = t.base.gains;
    g.alpha = f64::NAN;
    let r = t.trial(g);
    assert!(r.metrics.is_none() && !r.feasible && r.energy.is_nan());
    assert_eq!(r.cost, f64::INFINITY);
}

#[test]
fn the_first_simplex_steps_each_gain_once_by_its_rows_scale() {
    let t = tune(10);
    let rows = t.rows().unwrap();
    let from = vec![0.1, 0.2, 0.3];
    let mut rng = Uniform::new(11);
    let mut twin = rng.clone();
    let s = t.simplex(&rows, &from, &mut rng);
    assert_eq!(s.len(), 4);
    assert_eq!(s[0], from);
    let lengths = [
        std::f64::consts::LN_2,
        0.1 * (row("alpha").range.1 - row("alpha").range.0),
        std::f64::consts::LN_2,
    ];
    for (i, len) in lengths.into_iter().enumerate() {
        let sign = twin.sign();
        let draw = twin.draw();
        let step = s[i + 1][i] - from[i];
        assert!(
            (step - sign * (0.5 + 0.5 * draw) * len).abs() < 1e-15,
            "gain {i}"
        );
        assert!(step.abs() >= 0.5 * len && step.abs() <= len, "gain {i}");
        for j in (0..3).filter(|&j| j != i) {
            assert_eq!(s[i + 1][j], from[j]);
        }
    }
    // Both signs among many draws.
    let mut rng = Uniform::new(3);
    let signs: Vec<f64> = (0..20)
        .map(|_| t.simplex(&rows, &from, &mut rng)[1][0] - from[0])
        .map(f64::signum)
        .collect();
    assert!(signs.contains(&1.0) && signs.contains(&-1.0));
}

#[test]
fn the_budget_is_split_between_the_parts_after_the_start() {
    let start = Trial {
        gains: Gains::default(),
        cost: 1.0,
        feasible: true,
        metrics: None,
        energy: 0.0,
    };
    for (budget, limits) in [
        (11, [3, 3, 2, 2]),
        (9, [2, 2, 2, 2]),
        (14, [4, 3, 3, 3]),
        (1, [0; 4]),
    ] {
        let got: Vec<usize> = (0..STARTS)
            .map(|k| {
                Part::new(tune(budget), &start, k)
                    .unwrap()
                    .book
                    .borrow()
                    .limit
            })
            .collect();
        assert_eq!(got, limits, "budget {budget}");
    }
    // Part k's draws are seeded with seed ^ k·stride: part 0's is the seed.
    let mut p0 = Part::new(tune(9), &start, 0).unwrap();
    let mut p1 = Part::new(tune(9), &start, 1).unwrap();
    assert_eq!(p0.rng.draw(), Uniform::new(7).draw());
    assert_eq!(p1.rng.draw(), Uniform::new(7 ^ SEED_STRIDE).draw());
    // A part starts at the base's coordinates, its start's cost booked.
    let g = tune(9).base.gains;
    let point = vec![libm::log(g.k1), g.alpha, libm::log(g.lqr.q[0])];
    assert_eq!(p0.start_point, point);
    assert_eq!(p0.from, point);
    let key: Vec<u64> = point.iter().map(|v| v.to_bits()).collect();
    assert_eq!(p0.book.borrow().memo.get(&key), Some(&1.0));
}

#[test]
fn a_point_is_run_once_and_none_past_the_limit() {
    let t = tune(10);
    let start = t.start().unwrap();
    let part = Part::new(t.clone(), &start, 0).unwrap();
    part.book.borrow_mut().limit = 2;
    let cost = Cost {
        tune: &t,
        book: &part.book,
    };
    // The start's point is booked: no run.
    assert_eq!(cost.cost(&part.start_point).unwrap(), start.cost);
    assert_eq!(part.book.borrow().evaluations, 0);
    let p = vec![libm::log(1.5), 0.25, libm::log(10.0)];
    let c = cost.cost(&p).unwrap();
    assert_eq!(c, t.trial(t.gains_at(&p)).cost);
    assert_eq!(cost.cost(&p).unwrap(), c);
    assert_eq!(part.book.borrow().evaluations, 1);
    // The best so far is the better of the two.
    assert_eq!(part.book.borrow().best.cost, c.min(start.cost));
    let q = vec![libm::log(0.7), 0.15, libm::log(10.0)];
    cost.cost(&q).unwrap();
    assert_eq!(part.book.borrow().evaluations, 2);
    // The limit reached: the best cost, without a run.
    let best = part.book.borrow().best.cost;
    let r = vec![libm::log(0.9), 0.2, libm::log(30.0)];
    assert_eq!(cost.cost(&r).unwrap(), best);
    assert_eq!(part.book.borrow().evaluations, 2);
}

#[test]
fn a_part_ends_at_its_limit_or_when_idle() {
    let t = tune(10);
    let start = t.start().unwrap();
    let mut part = Part::new(t.clone(), &start, 0).unwrap();
    part.book.borrow_mut().limit = 0;
    assert!(part.iterate().unwrap());
    let mut part = Part::new(t.clone(), &start, 0).unwrap();
    part.idle = MAX_IDLE;
    assert!(part.iterate().unwrap());
    part.idle = MAX_IDLE - 1;
    assert!(!part.iterate().unwrap(), "one short of idle: it iterates");
    // Its first iteration ran the simplex's other points: three runs.
    assert_eq!(part.result().evaluations, 3);
    assert_eq!(part.idle, 0, "a run made: no longer idle");
}

/// An iteration whose every point is already booked makes no run and counts
/// as idle, one more each time: a second part on the same seed, given the
/// first one's book, walks the same simplex without a run.
#[test]
fn iterations_that_run_nothing_count_as_idle() {
    let t = tune(200);
    let start = t.start().unwrap();
    let mut first = Part::new(t.clone(), &start, 0).unwrap();
    for _ in 0..3 {
        assert!(!first.iterate().unwrap());
    }
    assert!(first.result().evaluations > 3);
    let mut again = Part::new(t, &start, 0).unwrap();
    again.book.borrow_mut().memo = first.book.borrow().memo.clone();
    for n in 1..=3 {
        assert!(!again.iterate().unwrap());
        assert_eq!(again.idle, n);
    }
    assert_eq!(again.result().evaluations, 0);
}

#[test]
fn merge_keeps_the_first_least_cost_and_counts_every_run() {
    let trial = |cost: f64, k1: f64| Trial {
        gains: Gains {
            k1,
            ..Gains::default()
        },
        cost,
        feasible: true,
        metrics: None,
        energy: 0.0,
    };
    let parts = [
        PartResult {
            best: trial(3.0, 1.0),
            evaluations: 4,
        },
        PartResult {
            best: trial(2.0, 2.0),
            evaluations: 5,
        },
        PartResult {
            best: trial(2.0, 3.0),
            evaluations: 6,
        },
    ];
    let m = merge(trial(5.0, 0.5), &parts);
    assert_eq!(m.best.gains.k1, 2.0);
    assert_eq!(m.start.gains.k1, 0.5);
    assert_eq!(m.evaluations, 16);
    // The start wins a tie with a part.
    let m = merge(trial(2.0, 0.5), &parts);
    assert_eq!(m.best.gains.k1, 0.5);
    assert_eq!(merge(trial(1.0, 0.5), &[]).evaluations, 1);
}

#[test]
fn a_search_counts_its_runs_and_reports_its_best() {
    let budget = 9;
    let mut s = Search::new(tune(budget)).unwrap();
    assert_eq!(s.evaluations(), 1);
    assert_eq!(s.best(), s.start);
    let mut seen = vec![s.evaluations()];
    let mut best = s.best().cost;
    while s.step(1).unwrap() {
        let b = s.best();
        assert!(b.cost <= best, "the best never gets worse");
        best = b.cost;
        seen.push(s.evaluations());
    }
    assert!(seen.windows(2).all(|w| w[0] < w[1]), "{seen:?}");
    assert!(s.part.is_none() && s.done.len() == STARTS);
    let n = s.evaluations();
    assert!(n <= budget, "{n} runs");
    assert!(!s.step(1).unwrap(), "nothing left to run");
    let done = s.finish();
    assert_eq!(done.evaluations, n);
    assert!(done.best.cost <= done.start.cost);
}

#[test]
fn the_running_parts_best_counts_before_it_ends() {
    let t = tune(40);
    let mut s = Search::new(t).unwrap();
    let part = s.part.as_mut().unwrap();
    let better = Trial {
        cost: s.start.cost - 0.5,
        ..s.start.clone()
    };
    part.book.borrow_mut().best = better.clone();
    part.book.borrow_mut().evaluations = 2;
    assert_eq!(s.best(), better);
    assert_eq!(s.evaluations(), 3);
    let worse = Trial {
        cost: s.start.cost + 0.5,
        ..s.start.clone()
    };
    s.part.as_mut().unwrap().book.borrow_mut().best = worse;
    assert_eq!(s.best(), s.start);
}

#[test]
fn run_reports_progress_from_the_start_to_the_end() {
    let mut calls = Vec::new();
    let r = tune(9).run(|n, best| calls.push((n, best.cost))).unwrap();
    assert_eq!(calls.first().unwrap().0, 1);
    assert_eq!(calls.last().unwrap().0, r.evaluations);
    assert_eq!(calls.last().unwrap().1, r.best.cost);
    assert!(calls.len() >= 3);
}

#[test]
fn gain_names_read_back_as_the_tables_and_the_arg_prints_them() {
    let t = tune(10);
    let json = serde_json::to_string(&t).unwrap();
    let back: Tune = serde_json::from_str(&json).unwrap();
    assert_eq!(back, t);
    let bad = json.replace("\"free\":[\"k1\",\"alpha\"", "\"free\":[\"k1\",\"beta\"");
    let err = serde_json::from_str::<Tune>(&bad).unwrap_err().to_string();
    assert!(err.contains("beta"), "{err}");
    let g = Gains {
        k1: 1.5,
        alpha: 0.25,
        ..Gains::default()
    };
    assert_eq!(gains_arg(&["k1", "alpha"], &g), "k1=1.5,alpha=0.25");
    assert_eq!(gains_arg(&["k9"], &g), "k9=NaN");
}

/// A part run to its end books its least cost as its best (every run's
/// cost is in its memo), and the parts run on their own merge to the
/// search run in sequence; the search's best at the end is the merge's.
#[test]
fn parts_run_alone_merge_to_the_search() {
    let t = tune(21);
    let start = t.start().unwrap();
    let mut part = Part::new(t.clone(), &start, 1).unwrap();
    while !part.iterate().unwrap() {}
    let least = part
        .book
        .borrow()
        .memo
        .values()
        .copied()
        .fold(f64::INFINITY, f64::min);
    assert_eq!(part.result().best.cost, least);
    assert!(
        least < start.cost,
        "the part found nothing better: {least} {}",
        start.cost
    );
    let parts: Vec<PartResult> = (0..STARTS).map(|k| t.part(&start, k).unwrap()).collect();
    assert_eq!(parts[1], part.result());
    let mut s = Search::new(t.clone()).unwrap();
    while s.step(1).unwrap() {}
    assert_eq!(s.best(), merge(start.clone(), &parts).best);
    assert_eq!(s.finish(), merge(start, &parts));
}
