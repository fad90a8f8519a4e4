//! Integral action and the hand watch (issue 25 item 7, docs/rig.md §2):
//! while a hand holds the pendulum the cart integral does not move, and the
//! next catch starts it from zero.

use dipc::control::{Mode, ModeId};
use dipc::sim::run::{run, Rows};
use dipc::sim::{Metrics, Perturbation, Preset};

#[test]
fn the_cart_integral_does_not_wind_up_while_a_hand_holds() {
    let mut s = Preset::Paper.scenario();
    // Unknown Coulomb friction: the integral has work to do.
    s.params.c0 = 0.5;
    s.realism.control_rate = Some(1000.0);
    s.realism.integral = Some(1e5);
    s.t_end = 16.0;
    // Link 2's tip dragged 0.3 m aside for 3 s while LQR balances.
    s.perturbations = vec![Perturbation::parse("drag", "tip2:4:7:0.3:0.869").unwrap()];
    let mut sim = s.build().unwrap();
    let mut m = Metrics::new(s.peak_dt);
    let mut seen: Vec<(f64, ModeId, f64)> = Vec::new();
    run(&mut sim, s.t_end, &mut m, Rows::Steps, |_| {}).unwrap();
    // Re-run stepping by hand to read the integral along the way.
    let mut sim = s.build().unwrap();
    let mut t = 0.0;
    while t < s.t_end {
        t += 1e-3;
        while sim.t() < t - 1e-12 {
            sim.step(t).unwrap();
        }
        let sup = &sim.controller().inner;
        let su = sup
            .chosen()
            .as_any()
            .downcast_ref::<dipc::control::SwingUp>();
        let z = su.unwrap().cart_integral();
        seen.push((t, dipc::control::Controller::mode(sup), z));
    }
    let held: Vec<&(f64, ModeId, f64)> = seen.iter().filter(|r| r.1 == ModeId::HELD).collect();
    assert!(!held.is_empty(), "the drag was noticed");
    let z_held = held[0].2;
    assert!(held.iter().all(|r| r.2 == z_held), "z moved while held");
    let before = seen.iter().filter(|r| r.0 < 4.0 && r.1 == Mode::Lqr.id());
    assert!(
        before.clone().any(|r| r.2 != 0.0),
        "the integral ran before the hand"
    );
    // After the release: caught again, the integral from zero.
    let last_held = held.last().unwrap().0;
    let again = seen
        .iter()
        .find(|r| r.0 > last_held && r.1 == Mode::Lqr.id())
        .expect("caught again");
    eprintln!(
        "held {:.3}–{last_held:.3} s at z = {z_held:e}; caught again at {:.3} s, z = {:e}",
        held[0].0, again.0, again.2
    );
    // Reset at the catch: at most two samples of T·x since (|x| < 0.5 m).
    assert!(again.2.abs() < 1e-3 && again.2 != z_held, "{}", again.2);
    assert!(m.catches.len() >= 2, "{:?}", m.catches);
}
