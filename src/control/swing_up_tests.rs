//! SwingUp's own rules at their edges (issue 41), each against the value
//! the docs give it: the home box, the rest test, the energy ceilings and
//! targets, the room a manoeuvre needs, every mode's guards and switches,
//! the feed-forward and the LQR on an edge, the method's trait view.

use super::*;
use crate::control::{Design, EnergyTarget};

#[test]
fn the_cart_is_home_within_a_centimetre_and_five_centimetres_a_second() {
    let at = |x: f64, xd: f64| {
        let mut s = State::hanging();
        (s.x, s.xd) = (x, xd);
        cart_home_guard(&s)
    };
    assert!(at(0.0099, 0.0499) < 0.0 && at(-0.0099, -0.0499) < 0.0);
    assert!(at(0.0101, 0.0) > 0.0 && at(-0.0101, 0.0) > 0.0, "too far");
    assert!(at(0.0, 0.0501) > 0.0 && at(0.0, -0.0501) > 0.0, "too fast");
    assert_eq!(at(0.01, 0.0), 0.0);
    assert_eq!(at(0.0, 0.05), 0.0);
}

#[test]
fn away_from_the_top_the_window_and_targets_follow_link_1() {
    let p = Params::paper();
    let g = Gains::default();
    let mut c = SwingUp::new(p, g, &State::paper_initial()).unwrap();
    let e2t = c.e2_target();
    // E2 link 2 needs with link 1 resting at θ1: E2T less m2 g l1 (1 − sin θ1).
    assert_eq!(c.energy_target_at(FRAC_PI_2), e2t);
    let want = e2t - p.m2 * p.g * p.l1 * (1.0 - 0.3f64.sin());
    assert!((c.energy_target_at(0.3) - want).abs() < 1e-15);
    // Removal's band: above E2T at the top, below the target elsewhere.
    let m = g.remove_margin * e2t;
    assert_eq!(c.removal_band(), (m, 0.5 * m));
    assert_eq!(c.remove_k1(), -(1.0 + g.remove_gain));
    c.centre = 0.3;
    assert_eq!(c.removal_band(), (0.0, -0.5 * m));
    // Link 1 relative to the centre, wrapped; the excess over the target there.
    let mut s = State::hanging();
    s.th1 = 0.3 + 0.1 + std::f64::consts::TAU;
    assert!((c.rel(&s) - 0.1).abs() < 1e-12);
    let excess = c.excess(0.2, &s) - (0.2 - c.energy_target_at(s.th1));
    assert!(excess.abs() < 1e-15);
    // What a removal has left to take: E2 after an instant stop, over
    // the band's lower end.
    s.th1d = 2.0;
    let after = impulse::e2_after_stop(&p, &s);
    let left = after - c.energy_target_at(s.th1) + 0.5 * m;
    assert!((c.removal_left(&s) - left).abs() < 1e-15);
    assert_eq!(
        c.must_remove(&s),
        energy::e2(&p, &s) > c.energy_target_at(s.th1)
    );
}

#[test]
fn a_stop_is_done_under_both_thresholds_or_three_sigma_of_the_speed_noise() {
    let g = Gains::default();
    let mut c = SwingUp::new(Params::paper(), g, &State::paper_initial()).unwrap();
    let at = |c: &SwingUp, xd: f64, th1d: f64| {
        let mut s = State::paper_initial();
        (s.xd, s.th1d) = (xd, th1d);
        c.at_rest(&s)
    };
    let (cart, link) = (CART_REST, g.rest_speed);
    assert!(at(&c, cart, -link) && at(&c, -cart, link));
    assert!(!at(&c, 1.01 * cart, 0.0) && !at(&c, 0.0, 1.01 * link));
    // Noisy speeds: three σ if that is above the thresholds.
    let sigma = [0.01, 0.2];
    ChosenController::set_speed_noise(&mut c, sigma);
    assert_eq!(c.rest_thresholds(), [3.0 * 0.01, (3.0 * 0.2f64).max(link)]);
    assert!(at(&c, 0.029, 0.0) && !at(&c, 0.031, 0.0));
    ChosenController::set_speed_noise(&mut c, [1e-6, 1e-6]);
    assert_eq!(c.rest_thresholds(), [cart, link]);
}

#[test]
fn every_mode_says_what_ends_it() {
    let mut c = SwingUp::new(Params::paper(), Gains::default(), &State::paper_initial()).unwrap();
    let mut said = Vec::new();
    for (mode, words) in [
        (Mode::Stop, "brake"),
        (Mode::Raise, "cart home"),
        (Mode::Hold, "Case I"),
        (Mode::Remove, "eq. (19)"),
        (Mode::PumpCcw, "E2T"),
        (Mode::Brake, "at rest"),
        (Mode::Final, "link 2 nears the top"),
        (Mode::Lqr, "catch region"),
    ] {
        c.mode = mode;
        let next = c.next_switch();
        assert!(next.contains(words), "{mode:?}: {next}");
        said.push(next);
    }
    said.dedup();
    assert_eq!(said.len(), 8);
}

#[test]
fn new_gains_take_effect_from_now_on_and_bad_ones_are_refused() {
    let p = Params::paper();
    let s = State::paper_initial();
    let mut c = SwingUp::new(p, Gains::default(), &s).unwrap();
    let mut g = Gains {
        k1: 2.0,
        e2_target: EnergyTarget::Custom(0.5),
        ..Gains::default()
    };
    g.lqr.q[0] *= 10.0;
    c.set_gains(g).unwrap();
    assert_eq!(c.gains(), &g);
    assert_eq!(ChosenController::gains(&c), &g);
    assert_eq!(c.e2_target(), 0.5);
    let near = State::from_array([0.05, 0.0, FRAC_PI_2 + 0.02, 0.0, -0.01, 0.0]);
    let redesigned = Lqr::design(&p, &g.lqr).unwrap();
    assert_eq!(c.lqr().output(&near).u, redesigned.output(&near).u);
    // α outside (0, π/2): refused, and the gains in use stay.
    let bad = Gains {
        alpha: 2.0,
        ..Gains::default()
    };
    assert!(c.set_gains(bad).is_err());
    assert_eq!(c.gains(), &g);
}

#[test]
fn the_brake_is_judged_by_the_stop_link_1_would_reach_towards_its_own_edge() {
    // Under θ̈1 = −k3 θ̇1 link 1 travels θ̇1/k3 more; the edge it heads for is
    // θ̇1's sign above rest_speed, the manoeuvre's direction up to it.
    let g = Gains::default();
    let mut c = SwingUp::new(Params::paper(), g, &State::paper_initial()).unwrap();
    let mut s = State::paper_initial();
    s.th1 = FRAC_PI_2 + g.alpha;
    s.th1d = g.rest_speed;
    let stop = g.alpha + g.rest_speed / g.k3;
    assert!((c.predicted_stop(&s) - stop).abs() < 1e-12);
    c.mode = Mode::PumpCw;
    assert!(
        !c.stop_beyond_edge(&s),
        "at rest_speed: the manoeuvre's own edge"
    );
    s.th1d = 1.01 * g.rest_speed;
    assert!(c.stop_beyond_edge(&s), "above it: the edge θ̇1 heads for");
    c.mode = Mode::PumpCcw;
    s.th1d = g.rest_speed;
    assert!(c.stop_beyond_edge(&s));
    // A removal heads for the edge it chose.
    c.mode = Mode::Remove;
    c.remove_dir = -1.0;
    assert!(!c.stop_beyond_edge(&s));
    c.remove_dir = 1.0;
    assert!(c.stop_beyond_edge(&s));
}

#[test]
fn a_stop_brakes_the_cart_and_link_1_as_its_decay_rates_say() {
    // ẍ = −CART_STOP ẋ and θ̈1 = −k3 θ̇1, read back through the dynamics.
    let p = Params::paper();
    let g = Gains::default();
    let mut c = SwingUp::new(p, g, &State::paper_initial()).unwrap();
    c.mode = Mode::Stop;
    let s = State::from_array([0.1, 0.4, 1.2, -2.0, 0.3, 1.5]);
    let u = c.law(0.0, &s, None).u;
    let qdd = Terms::new(&p, &s).accel(u[0], u[1]);
    assert!((qdd[0] + CART_STOP * 0.4).abs() < 1e-9, "ẍ {}", qdd[0]);
    assert!((qdd[1] + g.k3 * -2.0).abs() < 1e-9, "θ̈1 {}", qdd[1]);
}

#[test]
fn the_friction_feed_forward_adds_its_share_of_coulomb_in_every_swing_mode() {
    // Fed forward, the Coulomb part leaves the laws' model and comes back
    // as f·c0·tanh(ẋ / FF_SPEED) on u1: against a plant without friction.
    let (f, c0) = (0.6, 1.0);
    let mut rough = Params::paper();
    rough.c0 = c0;
    let s0 = State::paper_initial();
    let mut fed = SwingUp::new(rough, Gains::default(), &s0).unwrap();
    fed.design_for(&RigDesign {
        friction_ff: Some(f),
        ..RigDesign::default()
    })
    .unwrap();
    // Designed again (a continue), the friction it moved out stays fed forward.
    fed.design_for(&RigDesign {
        friction_ff: Some(f),
        ..RigDesign::default()
    })
    .unwrap();
    let mut plain = SwingUp::new(Params::paper(), Gains::default(), &s0).unwrap();
    let s = State::from_array([0.1, 0.015, 1.5, -0.5, 0.3, 1.5]);
    for mode in [Mode::Stop, Mode::PumpCcw, Mode::Remove, Mode::Brake] {
        (fed.mode, plain.mode) = (mode, mode);
        let (a, b) = (fed.law(0.0, &s, None).u, plain.law(0.0, &s, None).u);
        let ff = f * c0 * (0.015 / FF_SPEED).tanh();
        assert!(
            (a[0] - b[0] - ff).abs() < 1e-12,
            "{mode:?}: {} against {ff}",
            a[0] - b[0]
        );
        assert!((a[1] - b[1]).abs() < 1e-12, "{mode:?}: u2");
    }
}

#[test]
fn on_the_encoders_edge_lqr_balances_about_the_edge_with_gravitys_share() {
    // Link 1 at π/2 + edge, link 2 upright (θ2 = −edge), link 1's gravity
    // torque (m1 d1 + m2 l1) g cos θ1 held by u2.
    let p = Params::paper();
    let edge = 0.002;
    let mut c = SwingUp::new(p, Gains::default(), &State::paper_initial()).unwrap();
    c.design_for(&RigDesign {
        edge,
        ..RigDesign::default()
    })
    .unwrap();
    c.mode = Mode::Lqr;
    let s = State::from_array([0.01, 0.0, FRAC_PI_2 + 0.004, 0.1, -0.003, 0.0]);
    let mut off = s;
    (off.th1, off.th2) = (s.th1 - edge, s.th2 + edge);
    let mut want = c.lqr().output(&off).u;
    let share = (p.m1 * p.d1 + p.m2 * p.l1) * p.g * (FRAC_PI_2 + edge).cos();
    want[1] += share;
    let got = c.balance(&s).u;
    assert!(
        (got[0] - want[0]).abs() < 1e-12 && (got[1] - want[1]).abs() < 1e-12,
        "{got:?} against {want:?}"
    );
    assert!(share < -1e-3, "gravity's share: {share}");
}

#[test]
fn the_energy_ceiling_is_the_target_or_the_restart_energy_plus_its_cap() {
    let p = Params::paper();
    let mut c = SwingUp::new(p, Gains::default(), &State::paper_initial()).unwrap();
    let e2t = c.e2_target();
    let mut s = State::paper_initial();
    s.th2d = 20.0;
    let e2 = energy::e2(&p, &s);
    assert!(e2 > e2t);
    c.restart_ceiling(&s);
    assert_eq!(c.e2_ceiling, e2 * (1.0 + ENERGY_CAP));
    c.restart_ceiling(&State::hanging());
    assert_eq!(c.e2_ceiling, e2t * (1.0 + ENERGY_CAP));
    // Pumps keep under the target's ceiling, every other mode under the restart's.
    c.restart_ceiling(&s);
    let low = State::paper_initial();
    let e2_low = energy::e2(&p, &low);
    for (mode, ceiling) in [
        (Mode::PumpCcw, e2t * (1.0 + ENERGY_CAP)),
        (Mode::PumpCw, e2t * (1.0 + ENERGY_CAP)),
        (Mode::Raise, e2 * (1.0 + ENERGY_CAP)),
    ] {
        c.mode = mode;
        assert!(
            (c.ceiling_guard(&low) - (ceiling - e2_low)).abs() < 1e-15,
            "{mode:?}"
        );
    }
}

#[test]
fn after_a_stop_it_holds_only_at_the_top_with_the_cart_home() {
    let g = Gains::default();
    let mut c = SwingUp::new(Params::paper(), g, &State::paper_initial()).unwrap();
    let at_top = |x: f64, xd: f64| {
        let mut s = State::paper_initial();
        (s.x, s.xd, s.th1) = (x, xd, FRAC_PI_2 + 0.5 * g.alpha);
        s
    };
    assert_eq!(c.after_stop(0.0, &at_top(0.0, 0.0)), Mode::Hold);
    assert_eq!(
        c.after_stop(0.0, &at_top(0.1, 0.0)),
        Mode::Raise,
        "cart away"
    );
    assert_eq!(
        c.after_stop(0.0, &at_top(0.0, 0.1)),
        Mode::Raise,
        "cart moving"
    );
    let mut off = at_top(0.0, 0.0);
    off.th1 = FRAC_PI_2 + 1.5 * g.alpha;
    assert_eq!(
        c.after_stop(0.0, &off),
        Mode::Raise,
        "link 1 outside the window"
    );
}

#[test]
fn lqr_keeps_its_catch_within_a_radian_and_half_e2t_of_e2t() {
    let p = Params::paper();
    let c = SwingUp::new(p, Gains::default(), &State::paper_initial()).unwrap();
    let e2t = c.e2_target();
    for th in [[0.2, -0.5], [-0.7, 0.1], [0.05, 0.02]] {
        let mut s = State::paper_initial();
        (s.th1, s.th2, s.th2d) = (FRAC_PI_2 + th[0], th[1], 3.0);
        let angle = 1.0 - th[0].abs().max((th[0] + th[1]).abs());
        let energy = 0.5 - (energy::e2(&p, &s) - e2t).abs() / e2t;
        let want = angle.min(energy);
        assert!(
            (c.lqr_margin(&s) - want).abs() < 1e-12,
            "{th:?}: {}",
            c.lqr_margin(&s)
        );
    }
}

#[test]
fn the_rail_lqr_hands_back_once_settled_where_the_designed_one_fits() {
    // Every upright error within 0.01, the designed LQR's predicted travel
    // within 80 % of the rail; the integral's force kept across the change.
    let p = Params::paper();
    let mut c = SwingUp::new(p, Gains::default(), &State::paper_initial()).unwrap();
    let rig = RigDesign {
        lqr: Design {
            period: Some(1e-3),
            integral: Some(1e5),
        },
        ..RigDesign::default()
    };
    c.design_for(&rig).unwrap();
    let settled = State::from_array([0.005, 0.0, FRAC_PI_2 + 0.005, -0.009, 0.0, 0.009]);
    let loose = State::from_array([0.005, 0.0, FRAC_PI_2 + 0.011, 0.0, 0.0, 0.0]);
    assert!(!c.leave_rail_lqr(&settled), "not on the rail LQR");
    c.design_rail_lqr();
    c.on_rail_lqr = true;
    assert!(!c.leave_rail_lqr(&loose) && c.on_rail_lqr, "not settled");
    c.z = 1e-4;
    let force = c.active_lqr().ki[0] * c.z;
    assert!(c.leave_rail_lqr(&settled) && !c.on_rail_lqr);
    assert!((c.lqr().ki[0] * c.z - force).abs() < 1e-12 * force.abs());
    assert!(force.abs() > 0.0);
    // A rail too short for the designed LQR's prediction: it stays.
    c.set_gains(Gains {
        catch_rail: 1e-3,
        ..Gains::default()
    })
    .unwrap();
    c.design_rail_lqr();
    c.on_rail_lqr = true;
    assert!(
        !c.leave_rail_lqr(&settled) && c.on_rail_lqr,
        "the rail is too short"
    );
}

#[test]
fn a_released_state_resumes_lqr_only_inside_the_swing_ups_own_catch() {
    let p = Params::paper();
    let g = Gains::default();
    let mut c = SwingUp::new(p, g, &State::paper_initial()).unwrap();
    // Link 1 within α, link 2 within handover_angle of the top, E2 in
    // LQR's band, the predicted travel within the rail.
    let inside = State::from_array([
        0.0,
        0.0,
        FRAC_PI_2 + 0.5 * g.alpha,
        0.0,
        -0.5 * g.alpha,
        0.0,
    ]);
    assert!(c.resumes_balance(&inside));
    let mut out = inside;
    out.th1 = FRAC_PI_2 + 1.1 * g.alpha;
    out.th2 = -1.1 * g.alpha;
    assert!(!c.resumes_balance(&out), "link 1 outside the window");
    let mut out = inside;
    out.th2 += 1.1 * g.handover_angle;
    assert!(!c.resumes_balance(&out), "link 2 off the top");
    // At rest upright, E2 is the computed E2T: out of LQR's band for a
    // target 2.2 times that.
    let mut far = SwingUp::new(
        p,
        Gains {
            e2_target: EnergyTarget::Custom(2.2 * c.e2_target()),
            ..g
        },
        &State::paper_initial(),
    )
    .unwrap();
    assert!(!far.resumes_balance(&inside), "E2 out of its band");
    let mut out = inside;
    out.x = 2.0 * g.catch_rail;
    assert!(!c.resumes_balance(&out), "beyond the rail");
}

#[test]
fn a_removal_stalled_at_an_edge_slides_the_window_down_only() {
    // At the outer edge (within ROOM of α) and pulled further out: the
    // window moves one α that way if that lowers link 1's pivot, else stays.
    let g = Gains::default();
    let a = g.alpha;
    let mut c = SwingUp::new(Params::paper(), g, &State::paper_initial()).unwrap();
    let centre = 0.3;
    let at = |rel: f64| {
        let mut s = State::hanging();
        s.th1 = centre + rel;
        s
    };
    // From 0.3 rad, down is towards θ1 − α (sin falls), up towards θ1 + α.
    for (rel, dir, want, what) in [
        (
            -a,
            -1.0,
            centre - a,
            "at the lower edge, pulled down: slides",
        ),
        (-0.96 * a, -1.0, centre - a, "within ROOM of the lower edge"),
        (-0.94 * a, -1.0, centre, "short of the lower edge"),
        (
            a,
            1.0,
            centre,
            "at the upper edge, pulled up: would raise the pivot",
        ),
        (a, -1.0, centre, "pulled away from the edge it is at"),
        (-0.5 * a, -1.0, centre, "inside the window"),
    ] {
        c.centre = centre;
        c.slide_down(&at(rel), dir);
        assert_eq!(c.centre, want, "{what}");
    }
    // Past the upright (2.5 rad) up is down: θ1 + α lowers the pivot.
    c.centre = 2.5;
    let mut s = State::hanging();
    s.th1 = 2.5 + a;
    c.slide_down(&s, 1.0);
    assert_eq!(c.centre, 2.5 + a, "past the upright, pulled on: slides");
    // "At the edge": within ROOM (5 %) of α.
    for (rel, want) in [(0.96 * a, 2.5 + a), (0.94 * a, 2.5)] {
        c.centre = 2.5;
        s.th1 = 2.5 + rel;
        c.slide_down(&s, 1.0);
        assert_eq!(c.centre, want, "at {rel} of α {a}");
    }
    // Removal is done once what it has left to take is not positive.
    let s = State::paper_initial();
    assert_eq!(c.removed_enough(&s), c.removal_left(&s) <= 0.0);
    let mut fast = s;
    fast.th2d = 20.0;
    assert!(!c.removed_enough(&fast) && c.removed_enough(&State::hanging()));
}

#[test]
fn hold_starts_a_manoeuvre_only_at_rest_with_room_in_case_is_direction() {
    let g = Gains::default();
    let p = Params::paper();
    let start_with = |th1: f64, th1d: f64, th2: f64| {
        let mut c = SwingUp::new(p, g, &State::paper_initial()).unwrap();
        c.mode = Mode::Hold;
        let mut s = State::paper_initial();
        (s.th1, s.th1d, s.th2) = (th1, th1d, th2);
        let switched = c.update_hold(0.0, &s);
        (switched, c.mode, c.direction_indicator(&s).unwrap())
    };
    let start = |th1: f64, th1d: f64| start_with(th1, th1d, State::paper_initial().th2);
    // The paper's start at rest: Case I's direction decides pump+ or pump−.
    let (switched, mode, dir) = start(FRAC_PI_2, 0.0);
    assert!(switched);
    assert_eq!(
        mode,
        if dir > 0.0 {
            Mode::PumpCcw
        } else {
            Mode::PumpCw
        }
    );
    let (switched, mode, _) = start(FRAC_PI_2, 2.0 * g.rest_speed);
    assert!(!switched && mode == Mode::Hold, "link 1 still moving");
    // Inside the window there is room either way.
    let mut dirs = Vec::new();
    for rel in [-0.5, 0.5] {
        for th2 in [-2.5, -1.5, -0.5, 0.5, 1.5, 2.5] {
            let (switched, mode, towards) = start_with(FRAC_PI_2 + rel * g.alpha, 0.0, th2);
            assert!(switched, "at {rel} α, θ2 {th2}: Case I {towards}");
            let want = if towards > 0.0 {
                Mode::PumpCcw
            } else {
                Mode::PumpCw
            };
            assert_eq!(mode, want, "at {rel} α, θ2 {th2}");
            dirs.push(towards.signum());
        }
    }
    assert!(
        dirs.contains(&1.0) && dirs.contains(&-1.0),
        "both ways: {dirs:?}"
    );
    // At either edge: a manoeuvre away from it starts, one into it waits.
    for side in [1.0, -1.0] {
        let (switched, _, towards) = start(FRAC_PI_2 + side * g.alpha, 0.0);
        assert_eq!(
            switched,
            towards.signum() != side,
            "edge {side}: Case I {towards}"
        );
    }
}

#[test]
fn a_removal_at_the_top_keeps_the_window_on_the_upright() {
    // E2 far above its target with link 1 at rest on either edge: the
    // removal starts or waits, but only away from the top does the window
    // slide.
    let g = Gains::default();
    for side in [1.0, -1.0] {
        let mut c = SwingUp::new(Params::paper(), g, &State::paper_initial()).unwrap();
        c.mode = Mode::Hold;
        let mut s = State::paper_initial();
        (s.th1, s.th2d) = (FRAC_PI_2 + side * g.alpha, 20.0);
        assert!(c.must_remove(&s));
        c.update_hold(0.0, &s);
        assert_eq!(c.centre, FRAC_PI_2, "edge {side}");
    }
}

#[test]
fn each_modes_guards_cross_zero_where_its_switch_is() {
    // The located switches: each guard is the documented quantity, signed
    // so that it falls through zero at the switch.
    let p = Params::paper();
    let g = Gains::default();
    let mut c = SwingUp::new(p, g, &State::paper_initial()).unwrap();
    let s = State::from_array([0.03, 0.03, FRAC_PI_2 + 0.1, -0.7, 0.4, 1.3]);
    let guards = |c: &mut SwingUp, mode: Mode, t: f64| {
        c.mode = mode;
        c.guards(t, &s)
    };
    let near = |a: f64, b: f64| (a - b).abs() < 1e-12;
    let [cart, link] = c.rest_thresholds();
    let got = guards(&mut c, Mode::Stop, 0.0);
    assert!(
        near(got[0], 0.7 - link) && near(got[1], 0.03 - cart),
        "stop {got:?}"
    );
    let got = guards(&mut c, Mode::Brake, 0.0);
    assert!(near(got[0], 0.7 - g.rest_speed), "brake {got:?}");
    let stop = c.predicted_stop(&s);
    let got = guards(&mut c, Mode::PumpCcw, 0.0);
    assert!(
        near(got[0], g.alpha - stop) && near(got[1], g.alpha + stop),
        "pump {got:?}"
    );
    assert!(
        near(got[2], -c.energy_margin(&s)) && near(got[3], c.ceiling_guard(&s)),
        "pump {got:?}"
    );
    let got = guards(&mut c, Mode::Remove, 0.0);
    assert!(
        near(got[2], c.removal_left(&s)) && near(got[3], REMOVE_SPEED - 0.7),
        "remove {got:?}"
    );
    let got = guards(&mut c, Mode::Hold, 0.0);
    assert!(
        near(got[0], c.hold_indicator(&s).unwrap_or(0.0)),
        "hold {got:?}"
    );
    let got = guards(&mut c, Mode::Lqr, 0.0);
    assert!(near(got[0], c.lqr_margin(&s)), "lqr {got:?}");
    c.final_dir = -1.0;
    let got = guards(&mut c, Mode::Final, 0.0);
    let tip = wrap_pi(s.th1 + s.th2 - FRAC_PI_2);
    assert!(
        near(got[0], tip.abs() - g.handover_angle) && near(got[1], -(-0.7 + 1.3)),
        "final {got:?}"
    );
    // The raise: its schedule, then the home box only once it is done.
    c.start_raise(1.0, &s);
    let end = c.raise.t_end();
    let got = guards(&mut c, Mode::Raise, end - 0.1);
    assert!(
        near(got[0], 0.1) && got[1] == 1.0 && near(got[2], c.ceiling_guard(&s)),
        "raise {got:?}"
    );
    let got = guards(&mut c, Mode::Raise, end + 0.1);
    assert!(
        near(got[1], cart_home_guard(&s)),
        "raise after its schedule {got:?}"
    );
}

#[test]
fn the_removal_brake_final_and_lqr_switches_go_where_the_rules_say() {
    let p = Params::paper();
    let g = Gains::default();
    let fresh = |mode: Mode| {
        let mut c = SwingUp::new(p, g, &State::paper_initial()).unwrap();
        c.mode = mode;
        c
    };
    let at = |th1: f64, th1d: f64, th2: f64, th2d: f64| {
        let mut s = State::paper_initial();
        (s.th1, s.th1d, s.th2, s.th2d) = (th1, th1d, th2, th2d);
        s
    };
    // A stop ends only once link 1 and the cart are at rest.
    let mut c = fresh(Mode::Stop);
    assert!(!c.update(0.0, &at(FRAC_PI_2, 0.5, 0.5, 0.0)) && c.mode == Mode::Stop);
    assert!(c.update(0.0, &at(FRAC_PI_2, 0.0, 0.5, 0.0)) && c.mode == Mode::Hold);
    // A raise that would lift E2 above its ceiling stops.
    let mut c = fresh(Mode::Raise);
    let high = at(0.3, 0.0, 0.5, 20.0);
    c.start_raise(0.0, &high);
    assert!(c.ceiling_guard(&high) < 0.0);
    assert!(c.update(0.1, &high) && c.mode == Mode::Stop);
    // A removal brakes at its 4 rad/s cap.
    let mut c = fresh(Mode::Remove);
    let capped = at(FRAC_PI_2, -REMOVE_SPEED, 0.5, 20.0);
    assert!(!c.removed_enough(&capped) && !c.stop_beyond_edge(&capped));
    assert!(c.update(0.0, &capped) && c.mode == Mode::Brake);
    // Braked to rest: final if pumped (towards θ̇1 + θ̇2's sign), else hold.
    for (pumped, th2d, mode, dir) in [
        (true, -2.0, Mode::Final, -1.0),
        (true, 2.0, Mode::Final, 1.0),
        (false, 2.0, Mode::Hold, 1.0),
    ] {
        let mut c = fresh(Mode::Brake);
        c.pumped = pumped;
        c.final_dir = 1.0;
        assert!(c.update(0.0, &at(FRAC_PI_2, 0.0, 0.5, th2d)));
        assert_eq!(
            (c.mode, c.final_dir),
            (mode, dir),
            "pumped {pumped}, θ̇2 {th2d}"
        );
    }
    assert!(!fresh(Mode::Brake).update(0.0, &at(FRAC_PI_2, 2.0 * g.rest_speed, 0.5, 2.0)));
    // Final: LQR once link 2 is near the top and the catch fits the rail
    // (the integral restarted); a stop to re-centre if it does not; hold
    // if link 2 turns back first.
    let top = at(FRAC_PI_2, 0.0, 0.5 * g.handover_angle, 0.1);
    let mut c = fresh(Mode::Final);
    c.z = 1.0;
    assert!(c.update(0.0, &top) && c.mode == Mode::Lqr && c.z == 0.0);
    let mut c = fresh(Mode::Final);
    c.gains.catch_rail = 1e-9;
    c.pumped = true;
    assert!(c.update(0.0, &top) && c.mode == Mode::Stop && c.recentre && !c.pumped);
    let mut c = fresh(Mode::Final);
    c.pumped = true;
    let back = at(FRAC_PI_2, 0.0, 2.0, -0.1);
    assert!(c.update(0.0, &back) && c.mode == Mode::Hold && !c.pumped);
    let on = at(FRAC_PI_2, 0.0, 2.0, 0.1);
    assert!(!fresh(Mode::Final).update(0.0, &on), "still rising");
    // LQR out of its catch region: a stop, the ceiling from here.
    let mut c = fresh(Mode::Lqr);
    let lost = at(FRAC_PI_2 + 1.2, 0.0, 0.0, 20.0);
    assert!(energy::e2(&p, &lost) > c.e2t);
    assert!(c.update(0.0, &lost) && c.mode == Mode::Stop);
    assert_eq!(
        c.e2_ceiling,
        energy::e2(&p, &lost).max(c.e2t) * (1.0 + ENERGY_CAP)
    );
}

#[test]
fn the_methods_trait_view_is_the_swing_ups_own() {
    let p = Params::paper();
    let mut c = SwingUp::new(p, Gains::default(), &State::paper_initial()).unwrap();
    let g = Gains {
        k1: 2.0,
        ..Gains::default()
    };
    ChosenController::set_gains(&mut c, g).unwrap();
    assert_eq!(c.gains(), &g);
    assert_eq!(ChosenController::e2_target(&c), Some(c.e2_target()));
    assert_eq!(ChosenController::manoeuvre_gain(&c), Some(2.0));
    c.t_energy = Some(1.5);
    assert_eq!(ChosenController::t_energy_reached(&c), Some(1.5));
    c.mode = Mode::Brake;
    assert_eq!(ChosenController::next_switch(&c), c.next_switch());
    c.switch(0.3, Mode::Hold, "a test");
    let log = ChosenController::log(&c).expect("a log");
    assert_eq!((log.count(), log.last().map(|e| e.t)), (1, Some(0.3)));
    c.start_maneuver(0.4, &State::paper_initial(), 1, false);
    let starts: Vec<f64> = ChosenController::maneuvers(&c)
        .iter()
        .map(|m| m.t_start)
        .collect();
    assert_eq!(starts, [0.4]);
    // Ready for real time: the manoeuvres' room taken, the rail LQR designed.
    assert!(c.rail_lqr.is_none());
    ChosenController::realtime(&mut c);
    assert!(c.maneuvers.capacity() >= ModeEvent::LOG && c.rail_lqr.is_some());
}

#[test]
fn the_first_4096_manoeuvres_are_kept() {
    let mut c = SwingUp::new(Params::paper(), Gains::default(), &State::paper_initial()).unwrap();
    let s = State::paper_initial();
    for k in 0..ModeEvent::LOG + 3 {
        c.start_maneuver(k as f64, &s, 1, false);
    }
    assert_eq!(c.maneuvers().len(), ModeEvent::LOG);
    assert_eq!(
        c.maneuvers().last().map(|m| m.t_start),
        Some((ModeEvent::LOG - 1) as f64)
    );
}

#[test]
fn away_from_the_top_hold_raises_link_1_once_there_is_nothing_to_remove() {
    let g = Gains::default();
    let mut c = SwingUp::new(Params::paper(), g, &State::paper_initial()).unwrap();
    c.mode = Mode::Hold;
    c.centre = 0.3;
    let mut s = State::hanging();
    s.th1 = 0.3;
    assert!(!c.must_remove(&s));
    assert!(c.update_hold(0.0, &s) && c.mode == Mode::Raise && c.at_top());
    // With energy to remove it does not raise.
    let mut c = SwingUp::new(Params::paper(), g, &State::paper_initial()).unwrap();
    (c.mode, c.centre) = (Mode::Hold, 0.3);
    s.th2d = 20.0;
    assert!(c.must_remove(&s));
    c.update_hold(0.0, &s);
    assert_ne!(c.mode, Mode::Raise);
}
