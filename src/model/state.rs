//! The 6-state vector s = [x, ẋ, θ1, θ̇1, θ2, θ̇2] in SI units.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use super::field::{self, Field};
use crate::field;

/// The initial state's components as sweep axes and sliders. Defaults are
/// the paper's eq. (34) start ([`State::paper_initial`]).
#[rustfmt::skip]
pub const FIELDS: [Field<State>; 6] = [
    field!(State, "x0", "x at start", "m", (-1.0, 1.0), Linear, 0.0, "cart position", |s| s.x),
    field!(State, "xdot0", "x rate at start", "m/s", (-3.0, 3.0), Linear, 0.0, "cart velocity", |s| s.xd),
    field!(State, "th1_0", "θ1 at start", "rad", (-TAU, TAU), Linear, 1.45, "link 1 angle from +X (π/2 is up)", |s| s.th1),
    field!(State, "th1dot0", "θ1 rate at start", "rad/s", (-10.0, 10.0), Linear, 0.0, "link 1 angular velocity", |s| s.th1d),
    field!(State, "th2_0", "θ2 at start", "rad", (-TAU, TAU), Linear, -2.0 * PI / 3.0, "link 2 angle relative to link 1", |s| s.th2),
    field!(State, "th2dot0", "θ2 rate at start", "rad/s", (-20.0, 20.0), Linear, 0.0, "link 2 relative angular velocity", |s| s.th2d),
];

/// Cart position and velocity, link angles and angular velocities.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct State {
    /// Cart position (m).
    pub x: f64,
    /// Cart velocity (m/s).
    pub xd: f64,
    /// Link 1 absolute angle from +X, counter-clockwise (rad).
    pub th1: f64,
    /// Link 1 angular velocity (rad/s).
    pub th1d: f64,
    /// Link 2 angle relative to link 1 (rad).
    pub th2: f64,
    /// Link 2 relative angular velocity (rad/s).
    pub th2d: f64,
}

impl State {
    /// Names of the initial state's components (sweep axes), in state order.
    pub const NAMES: [&'static str; 6] = field::names(&FIELDS);

    /// The initial state of the paper's Section VI, eq. (34): every [`FIELDS`] default.
    pub fn paper_initial() -> Self {
        field::defaults(Self::default(), &FIELDS)
    }

    /// Both links hanging at rest below the cart.
    pub fn hanging() -> Self {
        Self::from_array([0.0, 0.0, -FRAC_PI_2, 0.0, 0.0, 0.0])
    }

    /// The upright equilibrium.
    pub fn upright() -> Self {
        Self::from_array([0.0, 0.0, FRAC_PI_2, 0.0, 0.0, 0.0])
    }

    /// From [x, ẋ, θ1, θ̇1, θ2, θ̇2], the integrator's and the CSV's order.
    pub fn from_array(a: [f64; 6]) -> Self {
        Self {
            x: a[0],
            xd: a[1],
            th1: a[2],
            th1d: a[3],
            th2: a[4],
            th2d: a[5],
        }
    }

    /// As [x, ẋ, θ1, θ̇1, θ2, θ̇2], the integrator's state vector.
    pub fn to_array(self) -> [f64; 6] {
        [self.x, self.xd, self.th1, self.th1d, self.th2, self.th2d]
    }

    /// Generalised coordinates q = (x, θ1, θ2).
    pub fn q(&self) -> [f64; 3] {
        [self.x, self.th1, self.th2]
    }

    /// Generalised velocities q̇.
    pub fn qd(&self) -> [f64; 3] {
        [self.xd, self.th1d, self.th2d]
    }

    /// The deviation from the upright, angles wrapped into (−π, π]: the
    /// error LQR acts on and the stabilisation test reads.
    pub fn upright_error(&self) -> [f64; 6] {
        [
            self.x,
            self.xd,
            super::wrap_pi(self.th1 - FRAC_PI_2),
            self.th1d,
            super::wrap_pi(self.th2),
            self.th2d,
        ]
    }

    /// No NaN or infinity: a simulation refuses to start from anything else.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }
}
