//! A hand on link 2 while LQR balances (issue 37): a hold of tip 2 is
//! balanced through (no stop, raise or pump while it holds, no growing
//! swing) and the balance goes on after the release; a hold noticed as a
//! hand ends in LQR again when the release leaves the state inside the
//! catch region; and the hand watch never fires without a hand, from
//! seeded random starts and on the rig preset (its sensors' noise).
#![cfg(not(target_arch = "wasm32"))]

use dipc::control::{Controller, Mode, ModeId};
use dipc::model::kinematics::Body;
use dipc::sim::metrics::near_upright;
use dipc::sim::{Perturbation, Preset, Scenario};
use dipc::study::basin::StartBox;

const LQR: ModeId = Mode::Lqr.id();

/// The modes of `scn`'s run from `from` on, with when each began.
fn modes_from(scn: &Scenario, from: f64) -> Vec<(f64, ModeId)> {
    let mut sim = scn.build().unwrap();
    let mut out: Vec<(f64, ModeId)> = Vec::new();
    sim.run_until(scn.t_end, |sim, _| {
        let m = sim.controller().mode();
        if sim.t() >= from && out.last().is_none_or(|l| l.1 != m) {
            out.push((sim.t(), m));
        }
    })
    .unwrap();
    out
}

#[test]
fn a_hold_of_tip_2_in_lqr_is_balanced_through_at_any_moment_of_the_catch() {
    // The paper run catches at 1.656 s and settles by about 5.2 s: holds
    // from just after the catch to well after it, 5 s each.
    for t0 in [1.7, 1.8, 2.0, 2.2, 2.5, 2.8, 3.0, 3.5, 4.0, 6.0] {
        let mut scn = Preset::Paper.scenario();
        scn.t_end = t0 + 15.0;
        scn.perturbations = vec![Perturbation::Hold {
            body: Body::Tip2,
            t0,
            t1: t0 + 5.0,
        }];
        let modes = modes_from(&scn, 1.7);
        assert!(
            modes.iter().all(|(_, m)| *m == LQR),
            "hold of tip 2 from {t0} s: {modes:?}"
        );
        let mut sim = scn.build().unwrap();
        sim.run_until(scn.t_end, |_, _| {}).unwrap();
        assert!(
            near_upright(sim.state()),
            "hold from {t0} s: not back upright 10 s after the release: {:?}",
            sim.state()
        );
    }
}

#[test]
fn a_hand_letting_go_inside_the_catch_region_hands_back_to_lqr_directly() {
    use dipc::control::{ChosenController, Gains, SwingUp};
    use dipc::model::{Params, State};
    let p = Params::paper();
    let g = Gains::default();
    let upright = |th1: f64, th2: f64, th2d: f64| {
        State::from_array([0.01, 0.0, std::f64::consts::FRAC_PI_2 + th1, 0.0, th2, th2d])
    };
    let released = |s: &State| {
        let mut c = SwingUp::new(p, g, &State::paper_initial()).unwrap();
        c.restart(5.0, s);
        c.current()
    };
    // Link 1 inside α, link 2 within the handover angle of the top.
    assert_eq!(released(&upright(0.05, -0.08, 0.2)), Mode::Lqr);
    // Link 2 beyond the handover angle, or link 1 outside α: start again.
    assert_eq!(released(&upright(0.0, 0.3, 0.0)), Mode::Stop);
    assert_eq!(released(&upright(0.25, -0.25, 0.0)), Mode::Stop);
    // Inside both, but a cart so far out the catch would overrun the rail.
    let mut far = upright(0.0, 0.05, 0.0);
    far.x = 0.45;
    assert_eq!(released(&far), Mode::Stop);
}

#[test]
fn no_hand_is_noticed_without_one_from_random_starts_and_on_the_rig() {
    let mut cases: Vec<Scenario> = StartBox::default()
        .starts(37, 24)
        .into_iter()
        .map(|s| {
            let mut scn = Preset::Paper.scenario();
            scn.initial = s;
            scn.t_end = 20.0;
            scn
        })
        .collect();
    for s in StartBox::default().starts(38, 4) {
        let mut scn = Preset::Rig.scenario();
        scn.initial = s;
        scn.t_end = 20.0;
        cases.push(scn);
    }
    for scn in &cases {
        let modes = modes_from(scn, 0.0);
        assert!(
            modes.iter().all(|(_, m)| *m != ModeId::HELD),
            "a hand noticed from {:?} without one: {modes:?}",
            scn.initial
        );
    }
}
