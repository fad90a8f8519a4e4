//! Actuator realism: saturation bounds the inputs, noise is reproducible by
//! seed, model mismatch changes the run, a short rail stops it clearly.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use dipc::control::{Gains, Noise, Passive, Realism, Realistic, SwingUp};
use dipc::model::{energy, Params, State};
use dipc::sim::run::{run, Rows};
use dipc::sim::{Metrics, Options, Sample, SimError, Simulation};

fn paper_run(
    believed: Params,
    realism: Realism,
    t_end: f64,
) -> (Result<(), SimError>, Vec<Sample>, Metrics) {
    let s0 = State::paper_initial();
    let c = Realistic::new(
        SwingUp::new(believed, Gains::default(), &s0).unwrap(),
        realism,
    )
    .unwrap();
    let mut sim = Simulation::new(Params::paper(), c, s0, Options::default()).unwrap();
    let mut m = Metrics::new(0.01);
    let mut rows = Vec::new();
    let r = run(&mut sim, t_end, &mut m, Rows::Steps, |s| rows.push(*s));
    (r, rows, m)
}

#[test]
fn saturation_bounds_the_inputs() {
    let realism = Realism {
        u1_max: Some(40.0),
        u2_max: Some(15.0),
        ..Realism::default()
    };
    let (r, rows, m) = paper_run(Params::paper(), realism, 4.0);
    r.unwrap();
    assert!(rows
        .iter()
        .all(|s| s.u[0].abs() <= 40.0 && s.u[1].abs() <= 15.0));
    assert!(
        m.max_abs_u1 == 40.0 || m.max_abs_u2 == 15.0,
        "a limit was reached: {} {}",
        m.max_abs_u1,
        m.max_abs_u2
    );
    // The unlimited run peaks far higher (braking is impulsive).
    let (_, _, free) = paper_run(Params::paper(), Realism::default(), 4.0);
    assert!(free.max_abs_u1 > 100.0 && free.max_abs_u2 > 50.0);
}

#[test]
fn noise_with_the_same_seed_reproduces_the_run() {
    let sigma = [1e-4, 1e-3, 1e-3, 1e-2, 1e-3, 1e-2];
    let go = |seed| {
        let realism = Realism {
            noise: Some(Noise::new(sigma, seed)),
            ..Realism::default()
        };
        paper_run(Params::paper(), realism, 2.0).1
    };
    let (a, b, c) = (go(7), go(7), go(8));
    assert_eq!(a, b, "same seed, same run");
    assert_ne!(a, c, "another seed, another run");
    // The noise has the requested size.
    let n = Noise::new(sigma, 3);
    let s0 = State::default();
    let var: f64 = (0..2000)
        .map(|k| n.apply(k as f64 * 0.0137, &s0).th1d.powi(2))
        .sum::<f64>()
        / 2000.0;
    assert!(
        (var.sqrt() / sigma[3] - 1.0).abs() < 0.25,
        "rms {} vs σ {}",
        var.sqrt(),
        sigma[3]
    );
}

#[test]
fn model_mismatch_changes_the_run_but_not_the_plant() {
    let mut believed = Params::paper();
    believed.m2 *= 1.2;
    let (_, a, _) = paper_run(believed, Realism::default(), 2.0);
    let (_, b, _) = paper_run(Params::paper(), Realism::default(), 2.0);
    assert_ne!(a.last().unwrap().state, b.last().unwrap().state);
    // The plant itself is untouched: unforced, it conserves energy.
    let p = Params::paper();
    let s0 = State::from_array([0.0, 0.3, 1.0, 2.0, -0.5, 1.0]);
    let mut sim = Simulation::new(
        p,
        Passive,
        s0,
        Options {
            rtol: 1e-11,
            atol: 1e-12,
            ..Options::default()
        },
    )
    .unwrap();
    sim.run_until(3.0, |_, _| {}).unwrap();
    assert!((energy::total(&p, sim.state()) - energy::total(&p, &s0)).abs() < 1e-7);
}

#[test]
fn a_short_rail_stops_the_run_with_a_message() {
    // The paper run moves the cart ~0.08 m during stabilisation.
    let realism = Realism {
        rail_half: Some(0.03),
        ..Realism::default()
    };
    let (r, rows, _) = paper_run(Params::paper(), realism, 6.0);
    let msg = r.expect_err("the run stops").to_string();
    assert!(msg.contains("end of the rail"), "{msg}");
    let last = rows.last().unwrap();
    assert!(
        (last.state.x.abs() - 0.03).abs() < 1e-6,
        "stopped at the end: x = {}",
        last.state.x
    );
}

#[test]
fn realism_values_are_checked_and_named() {
    let c = || SwingUp::new(Params::paper(), Gains::default(), &State::paper_initial()).unwrap();
    for (r, field) in [
        (
            Realism {
                u1_max: Some(f64::NAN),
                ..Realism::default()
            },
            "u1_max",
        ),
        (
            Realism {
                u2_max: Some(0.0),
                ..Realism::default()
            },
            "u2_max",
        ),
        (
            Realism {
                rail_half: Some(-1.0),
                ..Realism::default()
            },
            "rail_half",
        ),
        (
            Realism {
                noise: Some(Noise::new([0.0, f64::INFINITY, 0.0, 0.0, 0.0, 0.0], 1)),
                ..Realism::default()
            },
            "σ",
        ),
    ] {
        let e = Realistic::new(c(), r).unwrap_err();
        assert!(e.to_string().contains(field), "{e}");
    }
}
