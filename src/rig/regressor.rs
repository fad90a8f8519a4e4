//! The equations of motion as linear in their parameters. With joint 2
//! passive, A(q)q̈ + B(q, q̇) + G(q) + friction = (u1, u2, 0) (eq. 1–4,
//! src/model/dynamics.rs) depends on the masses, lengths and inertias only
//! through six combinations, and on the friction rows directly:
//!
//! | combination | is | appears in |
//! |---|---|---|
//! | `M`  | m0 + m1 + m2 | a11 |
//! | `P1` | m1·d1 + m2·l1 | a12, B1, G2 |
//! | `P2` | m2·d2 | a12, a13, B1, G2, G3 |
//! | `J1` | I1 + m1·d1² + m2·l1² | a22 |
//! | `J2` | I2 + m2·d2² | a22, a23, a33 |
//! | `P3` | m2·l1·d2 | a22, a23, B2, B3 |
//!
//! so each sample gives three equations Y·θ = (u1, u2, 0) in
//! θ = (M, P1, P2, J1, J2, P3, b0, c0, b1, b2), here in Lagrange's form
//! ([`lagrange`]) so that only positions and rates are needed.

use crate::model::dynamics::COULOMB_SPEED;
use crate::model::{ParamError, Params};

/// The six combinations' names, in θ's order.
pub const COMBOS: [&str; 6] = ["M", "P1", "P2", "J1", "J2", "P3"];
/// What each combination is, for tables.
pub const COMBO_MEANING: [&str; 6] = [
    "m0+m1+m2",
    "m1·d1+m2·l1",
    "m2·d2",
    "I1+m1·d1²+m2·l1²",
    "I2+m2·d2²",
    "m2·l1·d2",
];
/// Their units.
pub const COMBO_UNITS: [&str; 6] = ["kg", "kg·m", "kg·m", "kg·m²", "kg·m²", "kg·m²"];
/// θ's friction rows, after the combinations (rows of the parameter table).
pub const FRICTION: [&str; 4] = ["b0", "c0", "b1", "b2"];
/// Parameters in θ.
pub const THETA: usize = 10;

/// The six combinations of a parameter set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Combos(pub [f64; 6]);

impl Combos {
    /// The combinations of `p`.
    pub fn of(p: &Params) -> Self {
        Self([
            p.m0 + p.m1 + p.m2,
            p.m1 * p.d1 + p.m2 * p.l1,
            p.m2 * p.d2,
            p.i1 + p.m1 * p.d1 * p.d1 + p.m2 * p.l1 * p.l1,
            p.i2 + p.m2 * p.d2 * p.d2,
            p.m2 * p.l1 * p.d2,
        ])
    }

    /// θ of `p`: its combinations, then its friction rows.
    pub fn theta(p: &Params) -> [f64; THETA] {
        let c = Self::of(p).0;
        [c[0], c[1], c[2], c[3], c[4], c[5], p.b0, p.c0, p.b1, p.b2]
    }

    /// The parameter set with these combinations, given m2 and one of m1
    /// or d1 (`fix`), and `base`'s l2, g and friction: l1 = P3/P2,
    /// d2 = P2/m2, I2 = J2 − m2·d2², m1·d1 = P1 − m2·l1, I1 = J1 − m1·d1² −
    /// m2·l1², m0 = M − m1 − m2. An unphysical result is refused by name.
    pub fn params(&self, base: &Params, m2: f64, fix: Fix) -> Result<Params, ParamError> {
        let [m, p1, p2, j1, j2, p3] = self.0;
        let mut p = *base;
        p.m2 = m2;
        p.l1 = p3 / p2;
        p.d2 = p2 / m2;
        p.i2 = j2 - m2 * p.d2 * p.d2;
        let m1d1 = p1 - m2 * p.l1;
        (p.m1, p.d1) = match fix {
            Fix::M1(m1) => (m1, m1d1 / m1),
            Fix::D1(d1) => (m1d1 / d1, d1),
        };
        p.i1 = j1 - p.m1 * p.d1 * p.d1 - m2 * p.l1 * p.l1;
        p.m0 = m - p.m1 - m2;
        p.validate()?;
        Ok(p)
    }
}

/// The one of m1, d1 a user measures (with a scale or a ruler).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fix {
    /// Link 1's mass (kg).
    M1(f64),
    /// Pivot to link 1's centre of mass (m).
    D1(f64),
}

/// The state at one sample: positions and rates (no accelerations).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// (x, θ1, θ2).
    pub q: [f64; 3],
    /// Their rates.
    pub qd: [f64; 3],
}

/// The equations in Lagrange's form, d/dt ∂L/∂q̇ − ∂L/∂q + friction = u,
/// split so that no acceleration is needed: per equation and parameter,
/// the generalised momentum's coefficient `m` (∂L/∂q̇ = A(q)q̇ = m·θ) and
/// the rest `n` (−∂T/∂q + ∂V/∂q and the friction). Then
/// d/dt(m·θ) + n·θ = u; filtered, the derivative falls on the filter.
pub fn lagrange(s: &Motion, g: f64) -> ([[f64; THETA]; 3], [[f64; THETA]; 3]) {
    let [_, th1, th2] = s.q;
    let [xd, w1, w2] = s.qd;
    let (s1, c1) = th1.sin_cos();
    let (s12, c12) = (th1 + th2).sin_cos();
    let (s2, c2) = th2.sin_cos();
    let w12 = w1 + w2;
    let m = [
        [xd, -s1 * w1, -s12 * w12, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [
            0.0,
            -s1 * xd,
            -s12 * xd,
            w1,
            w12,
            c2 * (2.0 * w1 + w2),
            0.0,
            0.0,
            0.0,
            0.0,
        ],
        [0.0, 0.0, -s12 * xd, 0.0, w12, c2 * w1, 0.0, 0.0, 0.0, 0.0],
    ];
    let link2 = c12 * xd * w12 + g * c12;
    let n = [
        [
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            xd,
            (xd / COULOMB_SPEED).tanh(),
            0.0,
            0.0,
        ],
        [
            0.0,
            c1 * xd * w1 + g * c1,
            link2,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            w1,
            0.0,
        ],
        [
            0.0,
            0.0,
            link2,
            0.0,
            0.0,
            s2 * w1 * (w1 + w2),
            0.0,
            0.0,
            0.0,
            w2,
        ],
    ];
    (m, n)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::model::{dynamics, State};

    /// m·θ is the momentum A(q)q̇, and d/dt(m·θ) + n·θ is the input along
    /// a trajectory of the model (the derivative by central differences of
    /// a fine RK4 run): the regressor is the model, rewritten.
    #[test]
    fn lagrange_form_is_the_equations_of_motion() {
        let mut p = Params::paper();
        (p.b0, p.c0, p.b1, p.b2) = (2.0, 1.0, 0.003, 0.002);
        let theta = Combos::theta(&p);
        let dot = |r: &[f64; THETA]| r.iter().zip(&theta).map(|(a, b)| a * b).sum::<f64>();
        let u = [3.0, -0.4];
        let h = 1e-5;
        let f = |s: &State| dynamics::state_derivative(&p, s, u);
        let step = |s: &State| {
            let y = s.to_array();
            let k1 = f(s);
            let k2 = f(&State::from_array(std::array::from_fn(|i| {
                y[i] + 0.5 * h * k1[i]
            })));
            let k3 = f(&State::from_array(std::array::from_fn(|i| {
                y[i] + 0.5 * h * k2[i]
            })));
            let k4 = f(&State::from_array(std::array::from_fn(|i| {
                y[i] + h * k3[i]
            })));
            State::from_array(std::array::from_fn(|i| {
                y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            }))
        };
        let motion = |s: &State| Motion {
            q: [s.x, s.th1, s.th2],
            qd: [s.xd, s.th1d, s.th2d],
        };
        let mut s = State::from_array([0.1, 0.5, 0.3, 2.0, -1.0, 4.0]);
        for k in 0..2000 {
            let (before, here) = (s, step(&s));
            let after = step(&here);
            s = here;
            if k % 200 != 0 {
                continue;
            }
            let (m, n) = lagrange(&motion(&here), p.g);
            let a = dynamics::mass_matrix(&p, &crate::model::Trig::new(here.th1, here.th2));
            let qd = [here.xd, here.th1d, here.th2d];
            let (mb, _) = lagrange(&motion(&before), p.g);
            let (ma, _) = lagrange(&motion(&after), p.g);
            for e in 0..3 {
                let momentum: f64 = (0..3).map(|j| a[e][j] * qd[j]).sum();
                assert!((dot(&m[e]) - momentum).abs() < 1e-12, "row {e}: momentum");
                let lhs = (dot(&ma[e]) - dot(&mb[e])) / (2.0 * h) + dot(&n[e]);
                let want = [u[0], u[1], 0.0][e];
                assert!((lhs - want).abs() < 1e-5, "k {k} row {e}: {lhs} vs {want}");
            }
        }
    }

    #[test]
    fn params_from_combos_round_trip_and_refuse_the_unphysical() {
        let p = Params::paper();
        let back = Combos::of(&p).params(&p, p.m2, Fix::D1(p.d1)).unwrap();
        for name in Params::NAMES {
            let (a, b) = (p.get(name).unwrap(), back.get(name).unwrap());
            assert!(
                (a - b).abs() <= 1e-12 * a.abs().max(1e-9),
                "{name}: {a} vs {b}"
            );
        }
        let by_m1 = Combos::of(&p).params(&p, p.m2, Fix::M1(p.m1)).unwrap();
        assert!((by_m1.d1 - p.d1).abs() < 1e-12);
        // A J2 below m2·d2² leaves I2 negative.
        let mut c = Combos::of(&p);
        c.0[4] = 0.5 * p.m2 * p.d2 * p.d2;
        let e = c.params(&p, p.m2, Fix::D1(p.d1)).unwrap_err();
        assert_eq!(e.field(), Some("I2"), "{e}");
    }

    /// A parameter set with every value different (a swapped m1/m2, d1/d2
    /// or I1/I2 shows), and friction in every row.
    pub(crate) fn uneven() -> Params {
        Params {
            m0: 1.3,
            m1: 0.27,
            m2: 0.11,
            l1: 0.41,
            l2: 0.53,
            d1: 0.23,
            d2: 0.19,
            i1: 0.0031,
            i2: 0.0017,
            g: 9.7,
            b0: 2.1,
            c0: 0.7,
            b1: 0.004,
            b2: 0.0025,
        }
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1e-3)
    }

    /// The six combinations, worked by hand for [`uneven`].
    #[test]
    fn combos_of_are_the_six_formulas() {
        let c = Combos::of(&uneven()).0;
        // M = 1.3 + 0.27 + 0.11; P1 = 0.27·0.23 + 0.11·0.41; P2 = 0.11·0.19;
        // J1 = 0.0031 + 0.27·0.23² + 0.11·0.41²; J2 = 0.0017 + 0.11·0.19²;
        // P3 = 0.11·0.41·0.19.
        let want = [1.68, 0.1072, 0.0209, 0.035874, 0.005671, 0.008569];
        for (i, (a, b)) in c.iter().zip(&want).enumerate() {
            assert!(close(*a, *b), "{}: {a} vs {b}", COMBOS[i]);
        }
    }

    /// θ is the combinations, then b0, c0, b1, b2.
    #[test]
    fn theta_is_the_combos_then_the_friction_rows() {
        let p = uneven();
        let t = Combos::theta(&p);
        assert_eq!(t[..6], Combos::of(&p).0);
        assert_eq!(t[6..], [2.1, 0.7, 0.004, 0.0025]);
    }

    /// Combinations that are no parameter set's in particular, over a base
    /// whose every row differs from the answer: each formula of `params`'
    /// doc, worked by hand, with M1 or D1 fixed; l2, g and friction are the
    /// base's.
    #[test]
    fn params_follow_each_formula_with_m1_or_d1_fixed() {
        let c = Combos([1.9, 0.12, 0.025, 0.045, 0.007, 0.0105]);
        let base = uneven();
        let m2 = 0.125;
        // l1 = P3/P2, d2 = P2/m2, I2 = J2 − m2·d2², m1·d1 = P1 − m2·l1.
        let (l1, d2, i2, m1d1) = (0.42, 0.2, 0.002, 0.0675);
        // (m1, d1, I1 = J1 − m1·d1² − m2·l1², m0 = M − m1 − m2) per fix.
        let cases = [
            (
                Fix::M1(0.25),
                0.25,
                0.27,
                0.045 - 0.25 * 0.0729 - 0.125 * 0.1764,
                1.525,
            ),
            (
                Fix::D1(0.3),
                0.225,
                0.3,
                0.045 - 0.225 * 0.09 - 0.125 * 0.1764,
                1.55,
            ),
        ];
        for (fix, m1, d1, i1, m0) in cases {
            let p = c.params(&base, m2, fix).unwrap();
            let want = Params {
                m0,
                m1,
                m2,
                l1,
                d1,
                d2,
                i1,
                i2,
                ..base
            };
            assert!(close(m1 * d1, m1d1));
            for name in Params::NAMES {
                let (a, b) = (p.get(name).unwrap(), want.get(name).unwrap());
                assert!(close(a, b), "{fix:?} {name}: {a} vs {b}");
            }
        }
    }

    /// An unphysical result is refused, naming the field it breaks.
    #[test]
    fn params_refuse_the_unphysical_by_field() {
        let base = uneven();
        let good = Combos([1.9, 0.12, 0.025, 0.045, 0.007, 0.0105]);
        let with = |i: usize, v: f64| {
            let mut c = good;
            c.0[i] = v;
            c
        };
        let cases = [
            // M below m1 + m2: m0 < 0.
            (with(0, 0.3), Fix::M1(0.25), "m0"),
            // P1 below m2·l1: m1·d1 < 0.
            (with(1, 0.05), Fix::D1(0.3), "m1"),
            (with(1, 0.05), Fix::M1(0.25), "d1"),
            // P3 < 0: l1 < 0.
            (with(5, -0.0105), Fix::D1(0.3), "l1"),
            // J1 too small: I1 < 0.
            (with(3, 0.04), Fix::M1(0.25), "I1"),
            // J2 below m2·d2²: I2 < 0.
            (with(4, 0.004), Fix::D1(0.3), "I2"),
            // m1 = 0.15: d1 = 0.45 beyond l1 = 0.42 (J1 raised to keep I1 > 0).
            (with(3, 0.08), Fix::M1(0.15), "d1"),
            // d2 = 0.64 beyond l2 = 0.53, l1 and I2 kept (P3, J2 to match).
            (
                Combos([1.9, 0.12, 0.08, 0.045, 0.0532, 0.0336]),
                Fix::D1(0.3),
                "d2",
            ),
        ];
        for (c, fix, field) in cases {
            let e = c.params(&base, 0.125, fix).unwrap_err();
            assert_eq!(e.field(), Some(field), "{c:?} {fix:?}: {e}");
        }
        good.params(&base, 0.125, Fix::D1(0.3)).unwrap();
    }

    /// The friction columns: b0 by ẋ, c0 by tanh(ẋ / COULOMB_SPEED), b1 by
    /// θ̇1, b2 by θ̇2, each in its own equation of n only; ẋ inside the
    /// smoothing (tanh not saturated) and negative (the sign shows).
    #[test]
    fn lagrange_friction_columns_are_the_rates() {
        let s = Motion {
            q: [0.2, 0.6, -0.3],
            qd: [-0.004, -0.7, 1.9],
        };
        let (m, n) = lagrange(&s, 9.7);
        let e = (-2.0f64 * 0.4).exp();
        let coulomb = (e - 1.0) / (e + 1.0);
        let want = [
            [-0.004, coulomb, 0.0, 0.0],
            [0.0, 0.0, -0.7, 0.0],
            [0.0, 0.0, 0.0, 1.9],
        ];
        for row in 0..3 {
            for j in 0..4 {
                assert!(
                    (n[row][6 + j] - want[row][j]).abs() < 1e-14,
                    "n[{row}][{}] = {}",
                    FRICTION[j],
                    n[row][6 + j]
                );
                assert_eq!(m[row][6 + j], 0.0, "m[{row}][{}]", FRICTION[j]);
            }
        }
    }

    /// L = T − V of the cart and the two links from their centres of mass
    /// (θ1 from the rail, θ2 relative to link 1, heights d·sin).
    fn lagrangian(p: &Params, q: [f64; 3], qd: [f64; 3]) -> f64 {
        let [_, th1, th2] = q;
        let [xd, w1, w2] = qd;
        let w12 = w1 + w2;
        // Velocities of link 1's and link 2's centres of mass.
        let v1 = [xd - p.d1 * th1.sin() * w1, p.d1 * th1.cos() * w1];
        let v2 = [
            xd - p.l1 * th1.sin() * w1 - p.d2 * (th1 + th2).sin() * w12,
            p.l1 * th1.cos() * w1 + p.d2 * (th1 + th2).cos() * w12,
        ];
        let sq = |v: [f64; 2]| v[0] * v[0] + v[1] * v[1];
        let t = 0.5 * p.m0 * xd * xd
            + 0.5 * p.m1 * sq(v1)
            + 0.5 * p.i1 * w1 * w1
            + 0.5 * p.m2 * sq(v2)
            + 0.5 * p.i2 * w12 * w12;
        let v =
            p.g * (p.m1 * p.d1 * th1.sin() + p.m2 * (p.l1 * th1.sin() + p.d2 * (th1 + th2).sin()));
        t - v
    }

    /// The same L in the combinations' form, linear in c = (M, …, P3).
    fn lagrangian_of_combos(c: &[f64; 6], g: f64, q: [f64; 3], qd: [f64; 3]) -> f64 {
        let [m, p1, p2, j1, j2, p3] = *c;
        let [_, th1, th2] = q;
        let [xd, w1, w2] = qd;
        let w12 = w1 + w2;
        0.5 * m * xd * xd - p1 * th1.sin() * xd * w1 - p2 * (th1 + th2).sin() * xd * w12
            + 0.5 * j1 * w1 * w1
            + 0.5 * j2 * w12 * w12
            + p3 * th2.cos() * w1 * w12
            - g * (p1 * th1.sin() + p2 * (th1 + th2).sin())
    }

    /// Each of the 30 entries of m and n at one state: with θ the i-th unit
    /// vector L is L_i, and m[e][i] = ∂L_i/∂q̇_e, n[e][i] = −∂L_i/∂q_e (by
    /// central differences); the friction columns are not in L (m's are
    /// zero, n's are pinned above). The combinations' form of L is checked
    /// against the one written from the centres of mass first.
    #[test]
    fn lagrange_entries_are_the_derivatives_of_the_lagrangian() {
        let p = uneven();
        let (q, qd) = ([0.3, 0.7, -0.4], [1.3, -0.9, 2.1]);
        for (q, qd) in [(q, qd), ([-0.5, 2.4, 1.1], [-0.6, 3.0, 0.4])] {
            let direct = lagrangian(&p, q, qd);
            let combos = lagrangian_of_combos(&Combos::of(&p).0, p.g, q, qd);
            assert!((direct - combos).abs() < 1e-13, "{direct} vs {combos}");
        }

        let (m, n) = lagrange(&Motion { q, qd }, p.g);
        let h = 1e-6;
        let nudge = |v: [f64; 3], e: usize, by: f64| {
            let mut v = v;
            v[e] += by;
            v
        };
        for i in 0..THETA {
            let mut unit = [0.0; 6];
            if i < 6 {
                unit[i] = 1.0;
            }
            let l = |q: [f64; 3], qd: [f64; 3]| lagrangian_of_combos(&unit, p.g, q, qd);
            for e in 0..3 {
                let dqd = (l(q, nudge(qd, e, h)) - l(q, nudge(qd, e, -h))) / (2.0 * h);
                assert!(
                    (m[e][i] - dqd).abs() < 1e-8,
                    "m[{e}][{i}] = {} vs {dqd}",
                    m[e][i]
                );
                if i < 6 {
                    let dq = (l(nudge(q, e, h), qd) - l(nudge(q, e, -h), qd)) / (2.0 * h);
                    assert!(
                        (n[e][i] + dq).abs() < 1e-8,
                        "n[{e}][{i}] = {} vs {}",
                        n[e][i],
                        -dq
                    );
                }
            }
        }
    }
}
