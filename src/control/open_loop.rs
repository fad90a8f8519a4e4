//! Open-loop inputs: none at all, or constant.

use super::{Controller, Law, Output};
use crate::model::State;

/// The unforced plant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Passive;

impl Controller for Passive {
    fn output(&self, _t: f64, _s: &State) -> Output {
        Output {
            u: [0.0, 0.0],
            law: Law::None,
        }
    }

    fn mode(&self) -> &'static str {
        "none"
    }
}

/// Constant cart force and joint torque.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Constant {
    /// Cart force (N).
    pub u1: f64,
    /// Joint-1 torque (N·m).
    pub u2: f64,
}

impl Controller for Constant {
    fn output(&self, _t: f64, _s: &State) -> Output {
        Output {
            u: [self.u1, self.u2],
            law: Law::Constant,
        }
    }

    fn mode(&self) -> &'static str {
        "constant"
    }
}
