//! `study::work`, the messages of the browser's worker pool: a request
//! survives its bytes bit for bit (NaN, infinities and all), a worker's
//! answer equals the run made in place, and a gain search's parts run
//! separately and in any order merge to the sequential search. Runs natively
//! and in headless Chromium (where the workers run it).

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use dipc::control::{ControllerKind, NoiseSpec};
use dipc::sim::outcome;
use dipc::sim::{Preset, Scenario};
use dipc::study::robustness::{run_job, Card};
use dipc::study::sweep::{cell_scenario, Axis};
use dipc::study::tune::{self, Limits, Objective, Tune, STARTS};
use dipc::study::work::{answer, decode, encode, handle, Reply, Request};

/// A worker's round trip: the request's bytes in, the reply decoded.
fn via_worker(req: &Request) -> Reply {
    let (id, reply) = decode::<Result<Reply, String>>(&answer(&encode(7, req))).unwrap();
    assert_eq!(id, 7, "the reply carries its request's id");
    reply.unwrap()
}

/// The bytes of a value: equal bytes, equal bits (PartialEq fails on NaN).
fn bits<T: serde::Serialize>(v: &T) -> Vec<u8> {
    encode(0, v)
}

/// The paper's pendulum with every kind of field set: the cart-energy
/// baseline (its E2T is NaN), noise, a rate, limits off (NaN) and on.
fn odd_scenario() -> Scenario {
    let mut s = Preset::Paper.scenario();
    s.controller = ControllerKind::CART_ENERGY;
    s.t_end = 1.0;
    s.realism.noise = Some(NoiseSpec {
        sigma: [1e-3, f64::NAN, 2e-3, 0.0, f64::INFINITY, 1e-300],
        seed: u64::MAX,
    });
    s.realism.control_rate = Some(1000.0);
    s.realism.u1_max = Some(40.0);
    s
}

#[test]
fn a_request_survives_its_bytes_bit_for_bit() {
    let req = Request::Outcomes(vec![odd_scenario(), Preset::Hanging.scenario()]);
    let bytes = encode(3, &req);
    let (id, back) = decode::<Request>(&bytes).unwrap();
    assert_eq!(id, 3);
    assert_eq!(encode(3, &back), bytes);
    let Request::Outcomes(s) = back else {
        panic!("another request")
    };
    assert_eq!(s[0].controller, ControllerKind::CART_ENERGY);
    assert!(s[0].realism.noise.unwrap().sigma[1].is_nan());
    assert_eq!(s[0].realism.noise.unwrap().sigma[4], f64::INFINITY);
}

#[test]
fn a_worker_answers_as_the_run_made_in_place() {
    let base = Scenario {
        t_end: 2.0,
        ..Preset::Paper.scenario()
    };
    let (x, y) = (
        Axis::parse("k1=0.5:2:3").unwrap(),
        Axis::parse("alpha=0.08:0.3:2").unwrap(),
    );
    let cells: Vec<Scenario> = (0..6)
        .map(|k| cell_scenario(&base, &x, k % 3, &y, k / 3))
        .chain([odd_scenario()])
        .collect();
    let Reply::Outcomes(got) = via_worker(&Request::Outcomes(cells.clone())) else {
        panic!("another reply")
    };
    let here: Vec<_> = cells.iter().map(outcome).collect();
    assert_eq!(bits(&got), bits(&here));
    assert!(got[0].metrics.is_some() && got.len() == 7);

    let mut card = Card::new(base, 5);
    card.runs = 1;
    card.t_end = 2.0;
    let jobs: Vec<_> = card.jobs().into_iter().step_by(7).collect();
    let Reply::Jobs(got) = via_worker(&Request::Jobs(jobs.clone())) else {
        panic!("another reply")
    };
    let here: Vec<_> = jobs.iter().map(run_job).collect();
    assert_eq!(bits(&got), bits(&here));
    assert_eq!(
        via_worker(&Request::Jobs(jobs.clone())),
        handle(&Request::Jobs(jobs))
    );
}

#[test]
fn search_parts_run_apart_in_any_order_merge_to_the_sequential_search() {
    let t = Tune {
        base: Scenario {
            t_end: 6.0,
            ..Preset::Paper.scenario()
        },
        free: vec!["k1", "alpha"],
        limits: Limits {
            u1: Some(100.0),
            u2: None,
            x: Some(0.4),
        },
        objective: Objective::TLqr,
        budget: 30,
        seed: 3,
    };
    let whole = t.run(|_, _| {}).unwrap();
    let Reply::TuneStart(Ok(start)) = via_worker(&Request::TuneStart(Box::new(t.clone()))) else {
        panic!("no start")
    };
    assert_eq!(bits(&start), bits(&whole.start));
    // The parts as workers would finish them: last first.
    let mut parts = vec![None; STARTS];
    for k in (0..STARTS).rev() {
        let req = Request::TunePart {
            tune: Box::new(t.clone()),
            start: Box::new(start.clone()),
            k,
        };
        let Reply::TunePart(Ok(p)) = via_worker(&req) else {
            panic!("part {k} failed")
        };
        parts[k] = Some(p);
    }
    let parts: Vec<_> = parts.into_iter().flatten().collect();
    let merged = tune::merge(start, &parts);
    assert_eq!(bits(&merged.best), bits(&whole.best));
    assert_eq!(merged.evaluations, whole.evaluations);
    assert!(whole.evaluations <= 30 && whole.evaluations > STARTS);
}

#[test]
fn bad_messages_are_answered_with_a_reason() {
    let (id, reply) = decode::<Result<Reply, String>>(&answer(&[0xff, 0xff, 0x07])).unwrap();
    assert_eq!(id, u64::MAX);
    assert!(reply.unwrap_err().contains("malformed"));
    let mut t = Tune {
        base: Preset::Paper.scenario(),
        free: vec!["k1"],
        limits: Limits::default(),
        objective: Objective::TLqr,
        budget: 10,
        seed: 0,
    };
    t.limits.x = Some(-1.0);
    let Reply::TuneStart(Err(why)) = via_worker(&Request::TuneStart(Box::new(t))) else {
        panic!("a bad limit was accepted")
    };
    assert!(why.contains("max_x"), "{why}");
}

/// Issue 23: on a non-square grid (3 × 5) every cell's result is the run of
/// that cell's own (x, y) — built here by hand from the axes, not through
/// `cell_scenario` — both through a worker's bytes (requests of a few cells
/// answered out of order, each reply in its request's order) and in place
/// (`sweep::cell`, as `dipc sweep` runs it).
#[test]
fn each_cell_of_a_non_square_grid_is_the_run_of_its_own_x_and_y() {
    let base = Scenario {
        t_end: 1.5,
        ..Preset::Paper.scenario()
    };
    let (x, y) = (
        Axis::parse("x0=-0.2:0.2:3").unwrap(),
        Axis::parse("xdot0=-0.1:0.3:5").unwrap(),
    );
    let (nx, ny) = (3, 5);
    let total = nx * ny;
    // Cell k is (k % nx, k / nx): x runs fastest, as the app and the CLI lay
    // the grid out.
    let by_hand = |i: usize, j: usize| {
        // FROM + (TO − FROM)·i/(N − 1), in Axis::value's order of operations.
        let xv = -0.2 + (0.2 - -0.2) * i as f64 / 2.0;
        let yv = -0.1 + (0.3 - -0.1) * j as f64 / 4.0;
        let mut s = base.clone();
        s.set("x0", xv).unwrap();
        s.set("xdot0", yv).unwrap();
        (xv, yv, s)
    };
    let expected: Vec<_> = (0..total)
        .map(|k| {
            let (xv, yv, s) = by_hand(k % nx, k / nx);
            (xv, yv, outcome(&s))
        })
        .collect();
    // A mix-up must show: no two cells ran alike.
    for a in 0..total {
        for b in a + 1..total {
            assert_ne!(
                bits(&expected[a].2),
                bits(&expected[b].2),
                "cells {a} and {b} ran alike"
            );
        }
    }
    for k in 0..total {
        let (i, j) = (k % nx, k / nx);
        let s = cell_scenario(&base, &x, i, &y, j);
        let (xv, yv, _) = by_hand(i, j);
        assert!((s.get("x0").unwrap() - xv).abs() < 1e-12, "cell ({i}, {j})");
        assert!(
            (s.get("xdot0").unwrap() - yv).abs() < 1e-12,
            "cell ({i}, {j})"
        );
    }

    // Through a worker: four cells per request, the replies booked by id
    // as they come back, last request first.
    let chunks: Vec<(u64, usize, usize)> = (0..total)
        .step_by(4)
        .enumerate()
        .map(|(n, first)| (100 + n as u64, first, 4.min(total - first)))
        .collect();
    let mut got: Vec<Option<dipc::sim::Outcome>> = vec![None; total];
    for &(id, first, count) in chunks.iter().rev() {
        let scenarios = (first..first + count)
            .map(|k| cell_scenario(&base, &x, k % nx, &y, k / nx))
            .collect();
        let (back, reply) =
            decode::<Result<Reply, String>>(&answer(&encode(id, &Request::Outcomes(scenarios))))
                .unwrap();
        let Reply::Outcomes(o) = reply.unwrap() else {
            panic!("another reply")
        };
        let &(_, first, count) = chunks.iter().find(|c| c.0 == back).unwrap();
        assert_eq!(o.len(), count);
        for (n, o) in o.into_iter().enumerate() {
            got[first + n] = Some(o);
        }
    }
    for (k, (g, e)) in got.iter().zip(&expected).enumerate() {
        assert_eq!(
            bits(g.as_ref().unwrap()),
            bits(&e.2),
            "worker, cell ({}, {})",
            k % nx,
            k / nx
        );
    }

    // In place.
    for (k, (xv, yv, o)) in expected.iter().enumerate() {
        let (i, j) = (k % nx, k / nx);
        let c = dipc::study::sweep::cell(&base, &x, i, &y, j);
        assert!(
            (c.x - xv).abs() < 1e-12 && (c.y - yv).abs() < 1e-12,
            "cell ({i}, {j})"
        );
        assert_eq!(
            bits(&c.outcome.metrics),
            bits(&o.metrics),
            "in place, cell ({i}, {j})"
        );
        assert_eq!(
            (c.outcome.n_maneuvers, c.outcome.t_energy, &c.outcome.error),
            (o.n_maneuvers, o.t_energy, &o.error)
        );
    }
}
