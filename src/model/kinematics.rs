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

/// Where each point of the mechanism is at `s`: what the app draws and where
/// a drag grabs.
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

/// A point of the mechanism a force can act on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Body {
    /// The cart itself: only a force's horizontal part acts (the rail takes
    /// the rest).
    Cart,
    /// The end of link 1 (joint 2).
    Joint2,
    /// The free end of link 2.
    Tip2,
}

impl Body {
    /// Every body, in the order a grab tries them.
    pub const ALL: [Body; 3] = [Body::Cart, Body::Joint2, Body::Tip2];

    /// The name the CLI and links use (`cart`, `joint2`, `tip2`).
    pub fn as_str(self) -> &'static str {
        match self {
            Body::Cart => "cart",
            Body::Joint2 => "joint2",
            Body::Tip2 => "tip2",
        }
    }

    /// The body called `name`.
    pub fn parse(name: &str) -> Option<Body> {
        Self::ALL.into_iter().find(|b| b.as_str() == name)
    }

    /// Where this body is among `pts`.
    pub fn at(self, pts: &Points) -> [f64; 2] {
        match self {
            Body::Cart => pts.cart,
            Body::Joint2 => pts.joint2,
            Body::Tip2 => pts.tip2,
        }
    }
}

/// Generalized forces (N on x, N·m on θ1 and θ2) of a force `f` (N, world
/// frame) at `body`: Jᵀ f with J the point's Jacobian ∂(x, y)/∂(x, θ1, θ2).
/// The cart runs on its rail, so only f's horizontal part moves it.
pub fn generalized_force(p: &Params, s: &State, body: Body, f: [f64; 2]) -> [f64; 3] {
    let t = Trig::new(s.th1, s.th2);
    let (r1, r2) = match body {
        Body::Cart => return [f[0], 0.0, 0.0],
        Body::Joint2 => (p.l1, 0.0),
        Body::Tip2 => (p.l1, p.l2),
    };
    // ∂/∂θ1 = (−r1 S1 − r2 S12, r1 C1 + r2 C12), ∂/∂θ2 = (−r2 S12, r2 C12).
    [
        f[0],
        f[0] * (-r1 * t.s1 - r2 * t.s12) + f[1] * (r1 * t.c1 + r2 * t.c12),
        f[0] * (-r2 * t.s12) + f[1] * (r2 * t.c12),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Jᵀf is the power identity: f · v_point = Q · q̇ for any q̇.
    #[test]
    fn generalized_force_does_the_same_work_as_the_force() {
        let p = Params::paper();
        let s = State::from_array([0.2, 0.7, 0.9, -1.3, -2.1, 2.4]);
        let f = [1.7, -0.6];
        let h = 1e-7;
        let moved = State::from_array([
            s.x + h * s.xd,
            0.0,
            s.th1 + h * s.th1d,
            0.0,
            s.th2 + h * s.th2d,
            0.0,
        ]);
        for (body, pick) in [
            (
                Body::Joint2,
                (|q: &Points| q.joint2) as fn(&Points) -> [f64; 2],
            ),
            (Body::Tip2, |q: &Points| q.tip2),
        ] {
            let (a, b) = (pick(&points(&p, &s)), pick(&points(&p, &moved)));
            let v = [(b[0] - a[0]) / h, (b[1] - a[1]) / h];
            let q = generalized_force(&p, &s, body, f);
            let power = q[0] * s.xd + q[1] * s.th1d + q[2] * s.th2d;
            assert!(
                (power - (f[0] * v[0] + f[1] * v[1])).abs() < 1e-5,
                "{body:?}"
            );
        }
    }
}
