//! External generalized forces in the equations of motion (a drag or a push
//! by the user): A(q) q̈ + B + G = U + d. Checked by what a force does, not
//! by how the code adds it: A·Δq̈ = d, the power balance dE/dt = U·q̇ + d·q̇
//! at random states, and over a whole run the work of a constant force,
//! ΔE = d·Δq exactly.

mod common;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use common::Rng;
use dipc::control::Passive;
use dipc::model::kinematics::{points, Body};
use dipc::model::{dynamics, energy, Params, State, Terms, Trig};
use dipc::sim::perturb::{DRAG_MAX, DRAG_SPRING, PUSH_TIME};
use dipc::sim::{Perturbation, Simulation};
use dipc::solver::Options;

fn random_state(rng: &mut Rng) -> State {
    State::from_array([
        rng.range(-0.5, 0.5),
        rng.range(-2.0, 2.0),
        rng.range(-3.2, 3.2),
        rng.range(-6.0, 6.0),
        rng.range(-3.2, 3.2),
        rng.range(-8.0, 8.0),
    ])
}

/// A force on one generalized coordinate, or on all three.
fn random_force(rng: &mut Rng, which: usize) -> [f64; 3] {
    let mut d = [0.0; 3];
    for (i, v) in d.iter_mut().enumerate() {
        if which == 3 || which == i {
            *v = rng.range(-5.0, 5.0);
        }
    }
    d
}

#[test]
fn a_force_changes_the_accelerations_by_the_inverse_mass_matrix() {
    // A (q̈(d) − q̈(0)) = d, with A from the mass matrix itself.
    let p = Params::paper();
    let mut rng = Rng::new(41);
    let mut checked = [0usize; 4];
    for case in 0..400 {
        let s = random_state(&mut rng);
        let u = [rng.range(-20.0, 20.0), rng.range(-5.0, 5.0)];
        let which = case % 4;
        let d = random_force(&mut rng, which);
        let t = Terms::new(&p, &s);
        let (with, without) = (
            dynamics::derivative(&t, u, d),
            dynamics::derivative(&t, u, [0.0; 3]),
        );
        // Velocities are the state's, whatever the force.
        for i in [0, 2, 4] {
            assert_eq!(with[i], without[i]);
        }
        let dq = [
            with[1] - without[1],
            with[3] - without[3],
            with[5] - without[5],
        ];
        let a = dynamics::mass_matrix(&p, &Trig::new(s.th1, s.th2));
        for r in 0..3 {
            let f: f64 = (0..3).map(|c| a[r][c] * dq[c]).sum();
            assert!(
                (f - d[r]).abs() < 1e-9 * (1.0 + d[r].abs()),
                "row {r}: A Δq̈ = {f}, d = {d:?} at {s:?}"
            );
        }
        checked[which] += 1;
    }
    assert_eq!(checked, [100; 4], "each coordinate and all three");
}

#[test]
fn power_of_inputs_and_force_is_the_rate_of_total_energy() {
    // dE/dt = u1 ẋ + u2 θ̇1 + d·q̇, with dE/dt by central differences of
    // the total energy along the flow. A wrong sign or size of d shows.
    let p = Params::paper();
    let mut rng = Rng::new(42);
    let mut checked = 0;
    for case in 0..400 {
        let s = random_state(&mut rng);
        let u = if case % 2 == 0 {
            [0.0, 0.0]
        } else {
            [rng.range(-20.0, 20.0), rng.range(-5.0, 5.0)]
        };
        let d = random_force(&mut rng, case % 4);
        let f = dynamics::derivative(&Terms::new(&p, &s), u, d);
        let h = 1e-6;
        let at = |k: f64| {
            let a = s.to_array();
            State::from_array(std::array::from_fn(|i| a[i] + k * h * f[i]))
        };
        let rate = (energy::total(&p, &at(1.0)) - energy::total(&p, &at(-1.0))) / (2.0 * h);
        let power = u[0] * s.xd + u[1] * s.th1d + d[0] * s.xd + d[1] * s.th1d + d[2] * s.th2d;
        let force_power = d[0] * s.xd + d[1] * s.th1d + d[2] * s.th2d;
        let tol = 1e-6 * (1.0 + power.abs() + energy::kinetic(&p, &s));
        assert!(
            (rate - power).abs() < tol,
            "dE/dt = {rate} vs power {power} (the force's {force_power}), d = {d:?}, u = {u:?}"
        );
        checked += 1;
    }
    assert_eq!(checked, 400);
}

#[test]
fn a_push_on_the_cart_does_work_f_dot_delta_x() {
    // Passive plant, a push on the cart: a constant force J/0.05 s on x for
    // 0.05 s, so the energy gained is exactly that force times the cart's
    // displacement over the push; afterwards energy is conserved again.
    let p = Params::paper();
    let opts = Options {
        rtol: 1e-11,
        atol: 1e-12,
        ..Options::default()
    };
    let s0 = State::from_array([0.0, 0.2, 1.2, 0.5, -0.8, -1.0]);
    for j in [0.1, -0.1, 0.5] {
        let push = Perturbation::Push {
            body: Body::Cart,
            t: 0.3,
            j,
        };
        let mut sim = Simulation::with_perturbations(p, Passive, s0, opts, vec![push]).unwrap();
        sim.run_until(0.3, |_, _| {}).unwrap();
        let (a, e_a) = (*sim.state(), energy::total(&p, sim.state()));
        sim.run_until(0.3 + PUSH_TIME, |_, _| {}).unwrap();
        let b = *sim.state();
        let work = j / PUSH_TIME * (b.x - a.x);
        let gain = energy::total(&p, &b) - e_a;
        assert!(work.abs() > 1e-4, "J = {j} must do measurable work: {work}");
        assert!(
            (gain - work).abs() < 1e-7 * (1.0 + work.abs()),
            "J = {j}: ΔE = {gain} vs F·Δx = {work}"
        );
        sim.run_until(1.5, |_, _| {}).unwrap();
        assert!((energy::total(&p, sim.state()) - energy::total(&p, &b)).abs() < 1e-7);
    }
}

/// The hand's spring potential at stretch `d` (m): quadratic up to the
/// force limit, linear beyond (the force is capped at DRAG_MAX).
fn spring_energy(d: f64) -> f64 {
    let d_max = DRAG_MAX / DRAG_SPRING;
    if d <= d_max {
        0.5 * DRAG_SPRING * d * d
    } else {
        0.5 * DRAG_SPRING * d_max * d_max + DRAG_MAX * (d - d_max)
    }
}

#[test]
fn a_hand_on_the_passive_plant_conserves_energy_plus_its_spring() {
    // A drag towards a fixed point is a conservative spring (capped force,
    // linear potential beyond the cap): the plant's energy plus the
    // spring's is constant, however the solver steps, which a force held
    // constant over a frame would break.
    let p = Params::paper();
    let opts = Options {
        rtol: 1e-11,
        atol: 1e-12,
        ..Options::default()
    };
    let mut rng = Rng::new(17);
    let mut stretched = 0.0f64;
    for _ in 0..6 {
        let s0 = State::from_array([
            rng.range(-0.2, 0.2),
            rng.range(-1.0, 1.0),
            rng.range(0.5, 2.5),
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
        ]);
        for body in [Body::Cart, Body::Joint2, Body::Tip2] {
            let target = [rng.range(-0.5, 0.5), rng.range(-0.5, 0.5)];
            let drag = Perturbation::Drag {
                body,
                t0: 0.0,
                t1: 2.0,
                x: target[0],
                y: target[1],
            };
            let mut sim = Simulation::with_perturbations(p, Passive, s0, opts, vec![drag]).unwrap();
            let total = |s: &State| {
                let q = body.at(&points(&p, s));
                // The cart's rail takes the vertical pull: only x stretches.
                let d = if body == Body::Cart {
                    (target[0] - q[0]).abs()
                } else {
                    (target[0] - q[0]).hypot(target[1] - q[1])
                };
                energy::total(&p, s) + spring_energy(d)
            };
            let e0 = total(&s0);
            let mut worst = 0.0f64;
            sim.run_until(1.5, |sim, _| {
                worst = worst.max((total(sim.state()) - e0).abs());
                let q = body.at(&points(&p, sim.state()));
                stretched = stretched.max((target[0] - q[0]).hypot(target[1] - q[1]));
            })
            .unwrap();
            assert!(
                worst < 1e-6 * (1.0 + e0.abs()),
                "{body:?}: drift {worst:e} J"
            );
        }
    }
    assert!(stretched > DRAG_MAX / DRAG_SPRING, "the cap was reached");
}
