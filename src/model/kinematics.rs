//! Positions and velocities of the points of the DIPC, from the geometry of
//! Fig. 1: the cart pivot at (x, 0), link 1 along θ1, link 2 along θ1 + θ2.

use super::{Params, State, Trig};

/// World positions (m) of the points a drawing or a perturbation needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Points {
    /// Cart pivot (joint 1).
    pub cart: [f64; 2],
    /// Link 1's centre of mass.
    pub com1: [f64; 2],
    /// Joint 2, the end of link 1.
    pub joint2: [f64; 2],
    /// Link 2's centre of mass.
    pub com2: [f64; 2],
    /// Link 2's free end.
    pub tip2: [f64; 2],
}

pub fn points(p: &Params, s: &State) -> Points {
    let t = Trig::new(s.th1, s.th2);
    let joint2 = [s.x + p.l1 * t.c1, p.l1 * t.s1];
    Points {
        cart: [s.x, 0.0],
        com1: [s.x + p.d1 * t.c1, p.d1 * t.s1],
        joint2,
        com2: [joint2[0] + p.d2 * t.c12, joint2[1] + p.d2 * t.s12],
        tip2: [joint2[0] + p.l2 * t.c12, joint2[1] + p.l2 * t.s12],
    }
}

/// Velocity of link 2's centre of mass, eq. (10).
#[inline]
pub fn com2_velocity(p: &Params, s: &State, t: &Trig) -> [f64; 2] {
    let w12 = s.th1d + s.th2d;
    [
        s.xd - p.l1 * s.th1d * t.s1 - w12 * p.d2 * t.s12,
        p.l1 * s.th1d * t.c1 + w12 * p.d2 * t.c12,
    ]
}

/// Velocity of joint 2.
#[inline]
pub fn joint2_velocity(p: &Params, s: &State, t: &Trig) -> [f64; 2] {
    [s.xd - p.l1 * s.th1d * t.s1, p.l1 * s.th1d * t.c1]
}
