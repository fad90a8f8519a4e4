//! The plant checked against an independent formulation: the Lagrangian
//! written from the geometry of Fig. 1, differentiated exactly with
//! hyper-dual numbers, so that the Euler–Lagrange residual
//! d/dt ∂L/∂q̇ − ∂L/∂q − U must vanish for the model's q̈ to rounding error.

// Matrix code reads best with explicit indices.
#![allow(clippy::needless_range_loop)]

mod common;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

use std::ops::{Add, Mul, Sub};

use common::Rng;
use dipc::model::{dynamics, energy, impulse, kinematics, linear, Params, State, Trig};

/// a + b·ε1 + c·ε2 + d·ε1ε2 with ε1² = ε2² = 0: exact first and mixed
/// second derivatives.
#[derive(Clone, Copy, Debug)]
struct Hd {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
}

impl Hd {
    fn sin(self) -> Self {
        let (s, c) = (self.a.sin(), self.a.cos());
        Self {
            a: s,
            b: c * self.b,
            c: c * self.c,
            d: c * self.d - s * self.b * self.c,
        }
    }
    fn cos(self) -> Self {
        let (s, c) = (self.a.sin(), self.a.cos());
        Self {
            a: c,
            b: -s * self.b,
            c: -s * self.c,
            d: -s * self.d - c * self.b * self.c,
        }
    }
}
impl Add for Hd {
    type Output = Hd;
    fn add(self, o: Hd) -> Hd {
        Hd {
            a: self.a + o.a,
            b: self.b + o.b,
            c: self.c + o.c,
            d: self.d + o.d,
        }
    }
}
impl Sub for Hd {
    type Output = Hd;
    fn sub(self, o: Hd) -> Hd {
        Hd {
            a: self.a - o.a,
            b: self.b - o.b,
            c: self.c - o.c,
            d: self.d - o.d,
        }
    }
}
impl Mul for Hd {
    type Output = Hd;
    fn mul(self, o: Hd) -> Hd {
        Hd {
            a: self.a * o.a,
            b: self.a * o.b + self.b * o.a,
            c: self.a * o.c + self.c * o.a,
            d: self.a * o.d + self.b * o.c + self.c * o.b + self.d * o.a,
        }
    }
}
impl Mul<Hd> for f64 {
    type Output = Hd;
    fn mul(self, o: Hd) -> Hd {
        Hd {
            a: self * o.a,
            b: self * o.b,
            c: self * o.c,
            d: self * o.d,
        }
    }
}

/// L = T − V from the positions of the cart, the two centres of mass and
/// the link rotations, written without reference to the model's matrices.
fn lagrangian(p: &Params, q: [Hd; 3], qd: [Hd; 3]) -> Hd {
    // x is cyclic: L depends on ẋ only.
    let [_, th1, th2] = q;
    let [xd, w1, w2] = qd;
    let a12 = th1 + th2;
    let w12 = w1 + w2;
    // Velocities by differentiating the positions by hand:
    // com1 = (x + d1 cos θ1, d1 sin θ1), com2 = (x + l1 cos θ1 + d2 cos θ12, l1 sin θ1 + d2 sin θ12).
    let v1x = xd - p.d1 * (th1.sin() * w1);
    let v1y = p.d1 * (th1.cos() * w1);
    let v2x = xd - p.l1 * (th1.sin() * w1) - p.d2 * (a12.sin() * w12);
    let v2y = p.l1 * (th1.cos() * w1) + p.d2 * (a12.cos() * w12);
    let t = 0.5 * p.m0 * (xd * xd)
        + 0.5 * p.m1 * (v1x * v1x + v1y * v1y)
        + 0.5 * p.i1 * (w1 * w1)
        + 0.5 * p.m2 * (v2x * v2x + v2y * v2y)
        + 0.5 * p.i2 * (w12 * w12);
    let y1 = p.d1 * th1.sin();
    let y2 = p.l1 * th1.sin() + p.d2 * a12.sin();
    let v = p.g * (p.m1 * y1 + p.m2 * y2);
    t - v
}

/// Evaluates L with seeds on two of the six variables (q then q̇).
fn l_seeded(p: &Params, s: &State, i: usize, j: Option<usize>) -> Hd {
    let vals = [s.x, s.th1, s.th2, s.xd, s.th1d, s.th2d];
    let v: Vec<Hd> = (0..6)
        .map(|k| Hd {
            a: vals[k],
            b: if k == i { 1.0 } else { 0.0 },
            c: if Some(k) == j { 1.0 } else { 0.0 },
            d: 0.0,
        })
        .collect();
    lagrangian(p, [v[0], v[1], v[2]], [v[3], v[4], v[5]])
}

/// Euler–Lagrange residual Σ_j ∂²L/∂q̇i∂q̇j q̈j + Σ_j ∂²L/∂q̇i∂qj q̇j − ∂L/∂qi − Ui.
fn el_residual(p: &Params, s: &State, qdd: [f64; 3], u: [f64; 3]) -> [f64; 3] {
    let qd = s.qd();
    std::array::from_fn(|i| {
        let mut r = 0.0;
        for j in 0..3 {
            r += l_seeded(p, s, 3 + i, Some(3 + j)).d * qdd[j];
            r += l_seeded(p, s, 3 + i, Some(j)).d * qd[j];
        }
        r - l_seeded(p, s, i, None).b - u[i]
    })
}

fn random_params(rng: &mut Rng) -> Params {
    let l1 = rng.range(0.1, 1.0);
    let l2 = rng.range(0.1, 1.0);
    // Every field drawn, in the order it always was; any other field (a
    // parameter the paper's model does not have) keeps the paper's value.
    let mut p = Params::paper();
    p.m0 = rng.range(0.2, 5.0);
    p.m1 = rng.range(0.05, 1.0);
    p.m2 = rng.range(0.05, 1.0);
    p.l1 = l1;
    p.l2 = l2;
    p.d1 = rng.range(0.05, 1.0) * l1;
    p.d2 = rng.range(0.05, 1.0) * l2;
    p.i1 = rng.range(1e-4, 1e-2);
    p.i2 = rng.range(1e-4, 1e-2);
    p.g = 9.81;
    p
}

fn random_state(rng: &mut Rng) -> State {
    State::from_array([
        rng.range(-1.0, 1.0),
        rng.range(-3.0, 3.0),
        rng.range(-7.0, 7.0),
        rng.range(-15.0, 15.0),
        rng.range(-7.0, 7.0),
        rng.range(-25.0, 25.0),
    ])
}

#[test]
fn forward_dynamics_satisfy_euler_lagrange_at_random_states() {
    let mut rng = Rng::new(1);
    let mut worst: f64 = 0.0;
    for case in 0..500 {
        let p = if case % 2 == 0 {
            Params::paper()
        } else {
            random_params(&mut rng)
        };
        let s = random_state(&mut rng);
        let u = [rng.range(-50.0, 50.0), rng.range(-10.0, 10.0)];
        let d = dynamics::state_derivative(&p, &s, u);
        let qdd = [d[1], d[3], d[5]];
        let r = el_residual(&p, &s, qdd, [u[0], u[1], 0.0]);
        // Scale: the largest generalised force term in the balance.
        let t = dynamics::Terms::new(&p, &s);
        let scale = 1.0
            + (0..3)
                .map(|i| t.b[i].abs() + t.g[i].abs() + u.get(i).copied().unwrap_or(0.0).abs())
                .fold(0.0, f64::max);
        for ri in r {
            worst = worst.max(ri.abs() / scale);
        }
    }
    // Exact derivatives: only rounding remains (a few hundred ulp at most).
    assert!(worst < 1e-12, "worst relative residual {worst:e}");
}

#[test]
fn printed_b1_would_fail_the_same_check() {
    // The paper's b1 has −m2 d2 C12 θ̇2²; the derivation gives (θ̇1 + θ̇2)².
    // Swapping it in must break Euler–Lagrange, or the check above is blind.
    let p = Params::paper();
    let s = State::from_array([0.0, 0.0, 1.2, 2.0, 0.4, -0.5]);
    let t = dynamics::Terms::new(&p, &s);
    let tr = Trig::new(s.th1, s.th2);
    let mut b = t.b;
    b[0] = -(p.m1 * p.d1 + p.m2 * p.l1) * tr.c1 * s.th1d * s.th1d
        - p.m2 * p.d2 * tr.c12 * s.th2d * s.th2d;
    let rhs: Vec<f64> = (0..3).map(|i| -(b[i] + t.g[i])).collect();
    let qdd: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| t.ainv[i][j] * rhs[j]).sum());
    let r = el_residual(&p, &s, qdd, [0.0; 3]);
    assert!(r.iter().any(|v| v.abs() > 1e-3), "{r:?}");
}

#[test]
fn mass_matrix_is_the_hessian_of_kinetic_energy() {
    let mut rng = Rng::new(2);
    for _ in 0..200 {
        let p = random_params(&mut rng);
        let s = random_state(&mut rng);
        let a = dynamics::mass_matrix(&p, &Trig::new(s.th1, s.th2));
        for i in 0..3 {
            for j in 0..3 {
                let h = l_seeded(&p, &s, 3 + i, Some(3 + j)).d;
                assert!(
                    (h - a[i][j]).abs() < 1e-13 * (1.0 + a[i][j].abs()),
                    "A[{i}][{j}]"
                );
            }
        }
        // And the energy functions agree with L's pieces: T − V = L.
        let l = l_seeded(&p, &s, 0, None).a;
        let tv = energy::kinetic(&p, &s) - energy::potential(&p, &s);
        assert!((l - tv).abs() < 1e-12 * (1.0 + l.abs()));
    }
}

#[test]
fn linearisation_matches_finite_difference_jacobian() {
    let mut rng = Rng::new(3);
    for case in 0..20 {
        let p = if case == 0 {
            Params::paper()
        } else {
            random_params(&mut rng)
        };
        let lin = linear::upright(&p).expect("regular at the top");
        let s0 = State::upright().to_array();
        let eps = 1e-6;
        for j in 0..6 {
            let mut sp = s0;
            let mut sm = s0;
            sp[j] += eps;
            sm[j] -= eps;
            let fp = dynamics::state_derivative(&p, &State::from_array(sp), [0.0, 0.0]);
            let fm = dynamics::state_derivative(&p, &State::from_array(sm), [0.0, 0.0]);
            for i in 0..6 {
                let fd = (fp[i] - fm[i]) / (2.0 * eps);
                assert!(
                    (fd - lin.a[(i, j)]).abs() < 1e-6 * (1.0 + fd.abs()),
                    "A[{i},{j}]"
                );
            }
        }
        for j in 0..2 {
            let mut u = [0.0, 0.0];
            u[j] = 1.0;
            let f1 = dynamics::state_derivative(&p, &State::upright(), u);
            for i in 0..6 {
                assert!((f1[i] - lin.b[(i, j)]).abs() < 1e-12, "B[{i},{j}]");
            }
        }
    }
}

#[test]
fn link2_energy_rate_is_the_power_of_the_joint_force() {
    // Ė2 = F_R · v_joint2 in general; with ẋ = 0 it is F l1 θ̇1 (eq. 11),
    // with F of eq. (7)/(8). Ė2 by central differences along the flow.
    let mut rng = Rng::new(4);
    for case in 0..100 {
        let p = Params::paper();
        let mut s = random_state(&mut rng);
        if case % 2 == 0 {
            s.xd = 0.0;
        }
        let u = [rng.range(-20.0, 20.0), rng.range(-5.0, 5.0)];
        let d = dynamics::state_derivative(&p, &s, u);
        let h = 1e-6;
        let step =
            |k: f64| State::from_array(std::array::from_fn(|i| s.to_array()[i] + k * h * d[i]));
        let e2_rate = (energy::e2(&p, &step(1.0)) - energy::e2(&p, &step(-1.0))) / (2.0 * h);
        let qdd = [d[1], d[3], d[5]];
        let t = Trig::new(s.th1, s.th2);
        // Force of link 1 on link 2 from Newton's law for link 2.
        let w12 = s.th1d + s.th2d;
        let ax = qdd[0]
            - p.l1 * (qdd[1] * t.s1 + s.th1d * s.th1d * t.c1)
            - p.d2 * ((qdd[1] + qdd[2]) * t.s12 + w12 * w12 * t.c12);
        let ay = p.l1 * (qdd[1] * t.c1 - s.th1d * s.th1d * t.s1)
            + p.d2 * ((qdd[1] + qdd[2]) * t.c12 - w12 * w12 * t.s12);
        let fr = [p.m2 * ax, p.m2 * (ay + p.g)];
        let vj = kinematics::joint2_velocity(&p, &s, &t);
        let power = fr[0] * vj[0] + fr[1] * vj[1];
        let tol = 1e-5 * (1.0 + power.abs());
        assert!((e2_rate - power).abs() < tol, "{e2_rate} vs {power}");
        // F is F_R's component along joint 2's direction of motion (−S1, C1).
        let f = impulse::link_force(&p, &s, &qdd);
        assert!((f - (-fr[0] * t.s1 + fr[1] * t.c1)).abs() < 1e-9 * (1.0 + f.abs()));
        if s.xd == 0.0 {
            let eq11 = f * p.l1 * s.th1d;
            assert!((e2_rate - eq11).abs() < tol, "eq. 11: {e2_rate} vs {eq11}");
        }
    }
}
