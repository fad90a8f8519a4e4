//! The plant alone: parameters, state, the equations of motion (eq. 1–4 of
//! the paper, with the corrections listed in docs/design.md §3), energies, the
//! link force, the impulse predictions and the linearisation about the top.
//!
//! Conventions: θ1 is link 1's absolute angle from +X, counter-clockwise;
//! θ2 is link 2's angle relative to link 1. The upright is θ1 = π/2, θ2 = 0.

pub mod dynamics;
pub mod energy;
pub mod field;
pub mod impulse;
pub mod kinematics;
pub mod linear;
pub mod momentum;
mod params;
mod state;
mod trig;

pub use dynamics::{Terms, COULOMB_SPEED};
pub use field::{Field, Scale};
pub use params::{ParamError, Params, FIELDS as PARAM_FIELDS, FRICTION};
pub use state::{State, FIELDS as STATE_FIELDS};
pub use trig::{wrap_pi, Trig};
