//! The cart-energy baseline: it swings the paper's pendulum up with the cart
//! alone and hands over to LQR; its Lyapunov function never rises while it
//! pumps; a rail too short stops it with a message.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use dipc::control::{
    CartEnergy, ControllerInput, ControllerKind, EnergyMode, Gains, Realism, Realistic, Supervisor,
};
use dipc::model::{energy, Params, State};
use dipc::sim::run::{run, Rows};
use dipc::sim::{Metrics, Sample, SimError, Simulation};
use dipc::solver::Options;

fn baseline(realism: Realism, t_end: f64) -> (Result<(), SimError>, Vec<Sample>, Metrics) {
    let (p, s0) = (Params::paper(), State::paper_initial());
    let input = ControllerInput::paper(s0);
    let c = Supervisor::new(ControllerKind::CART_ENERGY, &input).unwrap();
    let mut sim = Simulation::new(
        p,
        Realistic::new(c, realism).unwrap(),
        s0,
        Options::default(),
    )
    .unwrap();
    let mut m = Metrics::new(0.01);
    let mut rows = Vec::new();
    let r = run(&mut sim, t_end, &mut m, Rows::Steps, |s| rows.push(*s));
    (r, rows, m)
}

#[test]
fn the_baseline_swings_up_and_stabilises_with_a_long_rail() {
    let rail = Realism {
        rail_half: Some(1.0),
        ..Realism::default()
    };
    let (r, rows, m) = baseline(rail, 25.0);
    r.unwrap();
    let t_lqr = m.t_lqr.expect("LQR took over");
    assert!(m.stabilised(), "stabilised by the end");
    // Cart only: no joint torque before the hand-over.
    assert!(rows
        .iter()
        .filter(|s| s.t < t_lqr)
        .all(|s| s.u[1] == 0.0 && s.mode == EnergyMode::Pump.id()));
    // At the hand-over the total energy is close to E*.
    let p = Params::paper();
    let at = rows.iter().find(|s| s.t >= t_lqr).unwrap();
    let e_star = energy::potential(&p, &State::upright());
    let span = e_star - energy::potential(&p, &State::hanging());
    assert!((energy::total(&p, &at.state) - e_star).abs() < 0.1 * span);
}

/// V = ½(E − E*)² + ½ kv ẋ² + ½ kx x² must not rise while pumping, up to
/// the solver's tolerance; an error in the law's sign or its ẍ term would
/// break this within a second.
#[test]
fn the_lyapunov_function_never_rises_while_pumping() {
    let p = Params::paper();
    let g = Gains::default();
    // The method behind ControllerKind::CART_ENERGY, built as its spec builds it.
    let c = CartEnergy::new(p, g, &State::paper_initial()).unwrap();
    let (kv, e_star) = (c.kv(), c.energy_target());
    let v = |s: &State| {
        let e = energy::total(&p, s) - e_star;
        0.5 * (e * e + kv * s.xd * s.xd + g.kx * s.x * s.x)
    };
    let (r, rows, _) = baseline(Realism::default(), 8.0);
    r.unwrap();
    let pumping: Vec<&Sample> = rows
        .iter()
        .take_while(|s| s.mode == EnergyMode::Pump.id())
        .collect();
    assert!(pumping.len() > 100);
    let v0 = v(&pumping[0].state);
    let mut prev = v0;
    for s in &pumping {
        let now = v(&s.state);
        assert!(
            now <= prev + 1e-7 * v0,
            "V rose at t = {}: {prev} -> {now}",
            s.t
        );
        prev = now;
    }
    assert!(prev < 0.5 * v0, "V fell: {v0} -> {prev}");
}

#[test]
fn a_short_rail_stops_the_baseline_with_a_message() {
    let short = Realism {
        rail_half: Some(0.002),
        ..Realism::default()
    };
    let (r, rows, m) = baseline(short, 25.0);
    match r {
        Err(SimError::Stopped(why)) => assert!(why.contains("end of the rail"), "{why}"),
        other => panic!("expected a stop at the rail, got {other:?}"),
    }
    assert!(m.t_lqr.is_none() && m.max_abs_x <= 0.002 + 1e-9);
    assert!(rows.last().unwrap().t < 25.0);
}
