//! Generalized momentum p = A(q) q̇ and its rate under known inputs, the
//! two quantities of a momentum observer (De Luca's residual): along any
//! motion ṗ = U − B − G + Ȧ q̇ + Q, so what p does beyond the known terms is
//! the external force Q, found without differentiating a velocity.

use super::Terms;

/// p = A(q) q̇ (N·s, N·m·s, N·m·s).
pub fn momentum(t: &Terms) -> [f64; 3] {
    let s = &t.state;
    let qd = [s.xd, s.th1d, s.th2d];
    std::array::from_fn(|i| t.a[i][0] * qd[0] + t.a[i][1] * qd[1] + t.a[i][2] * qd[2])
}

/// Ȧ q̇: how fast the mass matrix changes along the motion, times q̇.
fn a_dot_qd(t: &Terms) -> [f64; 3] {
    let (p, s, tr) = (&t.params, &t.state, &t.trig);
    let (w1, w2) = (s.th1d, s.th2d);
    let w12 = w1 + w2;
    let k = p.m2 * p.l1 * p.d2 * tr.s2 * w2;
    let a12 = -(p.m1 * p.d1 + p.m2 * p.l1) * tr.c1 * w1 - p.m2 * p.d2 * tr.c12 * w12;
    let a13 = -p.m2 * p.d2 * tr.c12 * w12;
    let (a22, a23) = (-2.0 * k, -k);
    [
        a12 * w1 + a13 * w2,
        a12 * s.xd + a22 * w1 + a23 * w2,
        a13 * s.xd + a23 * w1,
    ]
}

/// ṗ under the inputs `u` and no external force: U − B − G + Ȧ q̇.
pub fn momentum_rate(t: &Terms, u: [f64; 2]) -> [f64; 3] {
    let ad = a_dot_qd(t);
    let uu = [u[0], u[1], 0.0];
    std::array::from_fn(|i| uu[i] - t.b[i] - t.g[i] + ad[i])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{dynamics, kinematics, Params, State};

    /// ṗ by a central difference along the true motion (with an external
    /// force) equals momentum_rate + Q at random states.
    #[test]
    fn the_momentum_rate_plus_the_external_force_is_the_rate_of_p() {
        let p = Params::paper();
        let states = [
            [0.1, 0.5, 1.2, -2.0, 0.7, 3.0],
            [-0.3, -1.0, 2.4, 4.0, -2.5, -1.5],
            [0.0, 0.0, 1.57, 0.0, 0.0, 0.0],
        ];
        for a in states {
            let s = State::from_array(a);
            let u = [3.0, -1.5];
            let f = kinematics::generalized_force(&p, &s, kinematics::Body::Tip2, [2.0, -1.0]);
            let at = |s: &State| {
                let t = Terms::new(&p, s);
                (momentum(&t), dynamics::derivative(&t, u, f))
            };
            let h = 1e-6;
            let (_, ds) = at(&s);
            let step =
                |sign: f64| State::from_array(std::array::from_fn(|i| a[i] + sign * h * ds[i]));
            let (pp, _) = at(&step(1.0));
            let (pm, _) = at(&step(-1.0));
            let rate = momentum_rate(&Terms::new(&p, &s), u);
            for i in 0..3 {
                let fd = (pp[i] - pm[i]) / (2.0 * h);
                assert!(
                    (fd - rate[i] - f[i]).abs() < 1e-6 * (1.0 + fd.abs()),
                    "{a:?} [{i}]: {fd} vs {}",
                    rate[i] + f[i]
                );
            }
        }
    }
}
