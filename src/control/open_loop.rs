//! Open-loop inputs: none at all, or constant; also as methods, so that
//! `dipc simulate --controller none|constant` runs through the same seam.

use super::mode::{ModeSpec, Role};
use super::{
    ChosenController, Controller, ControllerSpec, Gains, Law, MethodError, ModeId, Output,
};
use crate::model::State;

/// The unforced plant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Passive;

impl Controller for Passive {
    fn output(&self, _t: f64, _s: &State) -> Output {
        Output {
            u: [0.0, 0.0],
            law: Law::NONE,
        }
    }

    fn mode(&self) -> ModeId {
        ModeId::PASSIVE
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
            law: Law::CONSTANT,
        }
    }

    fn mode(&self) -> ModeId {
        ModeId::CONSTANT
    }
}

/// An open loop with the gains it was given (it reads none of them).
#[derive(Clone, Debug)]
pub struct OpenLoop<C> {
    inner: C,
    gains: Gains,
    /// What changes its inputs, in words.
    next: &'static str,
}

impl<C> OpenLoop<C> {
    /// `inner` as a method, keeping `gains`; `next` says what changes the
    /// inputs.
    pub(super) fn new(inner: C, gains: Gains, next: &'static str) -> Self {
        Self { inner, gains, next }
    }
}

impl<C: Controller> Controller for OpenLoop<C> {
    fn output(&self, t: f64, s: &State) -> Output {
        self.inner.output(t, s)
    }

    fn start(&mut self, t: f64, s: &State) {
        self.inner.start(t, s);
    }

    fn breakpoint(&self) -> f64 {
        self.inner.breakpoint()
    }

    fn update(&mut self, t: f64, s: &State) -> bool {
        self.inner.update(t, s)
    }

    fn mode(&self) -> ModeId {
        self.inner.mode()
    }
}

impl<C: Controller + Clone + Send + Sync + std::fmt::Debug + 'static> ChosenController
    for OpenLoop<C>
{
    fn gains(&self) -> &Gains {
        &self.gains
    }
    fn set_gains(&mut self, gains: Gains) -> Result<(), MethodError> {
        self.gains = gains;
        Ok(())
    }
    fn next_switch(&self) -> &'static str {
        self.next
    }
    fn clone_box(&self) -> Box<dyn ChosenController> {
        Box::new(self.clone())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// The passive plant's one mode.
pub static PASSIVE_MODE: ModeSpec = ModeSpec {
    method: "none",
    name: "none",
    caption: "no input: the pendulum swings freely",
    role: Role::OpenLoop,
};
/// Constant inputs' one mode.
pub static CONSTANT_MODE: ModeSpec = ModeSpec {
    method: "constant",
    name: "constant",
    caption: "constant inputs: the cart force and joint torque never change",
    role: Role::OpenLoop,
};

/// What ends a constant open loop's inputs: nothing.
const NEVER: &str = "nothing: the inputs never change";

/// No input, as a method (`none`).
pub const PASSIVE: ControllerSpec = ControllerSpec {
    id: "none",
    modes: std::slice::from_ref(&PASSIVE_MODE),
    laws: &[],
    title: "no input",
    help: "no input: the passive plant",
    gains: &[],
    aims_at_e2: false,
    refuses: &[],
    not_realtime: None,
    prepare: None,
    rules: |_| Ok(()),
    build: |i| Ok(Box::new(OpenLoop::new(Passive, i.gains, NEVER))),
};

/// Constant inputs, as a method (`constant`).
pub const CONSTANT: ControllerSpec = ControllerSpec {
    id: "constant",
    modes: std::slice::from_ref(&CONSTANT_MODE),
    laws: &[],
    title: "constant inputs",
    help: "constant inputs --u1 and --u2",
    gains: &[],
    aims_at_e2: false,
    refuses: &[],
    not_realtime: None,
    prepare: None,
    rules: |_| Ok(()),
    build: |i| {
        let [u1, u2] = i.inputs;
        Ok(Box::new(OpenLoop::new(Constant { u1, u2 }, i.gains, NEVER)))
    },
};

#[cfg(test)]
mod tests {
    use super::super::{ControllerInput, ControllerKind};
    use super::*;

    /// The open loops as methods: their inputs, one mode, and what a method
    /// that aims at nothing and switches nothing shows (no target line on
    /// the E2 or energy plot, no manoeuvres, no log); new gains are kept but
    /// never read.
    #[test]
    fn an_open_loop_aims_at_nothing_and_keeps_its_inputs() {
        let input = ControllerInput {
            inputs: [1.5, -0.2],
            ..ControllerInput::paper(State::paper_initial())
        };
        let s = State::hanging();
        for (kind, u, mode) in [
            (ControllerKind::PASSIVE, [0.0, 0.0], ModeId::PASSIVE),
            (ControllerKind::CONSTANT, [1.5, -0.2], ModeId::CONSTANT),
        ] {
            let mut c = kind.build(&input).unwrap();
            assert_eq!(c.output(0.7, &s).u, u, "{}", kind.as_str());
            assert_eq!(c.mode(), mode);
            assert_eq!(c.next_switch(), NEVER);
            assert_eq!(c.e2_target(), None);
            assert_eq!(c.total_energy_target(), None);
            assert_eq!(c.t_energy_reached(), None);
            assert!(c.log().is_none() && c.events().is_empty());
            assert!(c.maneuvers().is_empty() && c.manoeuvre_gain().is_none());
            c.realtime();
            c.set_speed_noise([0.1, 0.1]);
            c.restart(1.0, &s);
            c.start(0.0, &s);
            assert!(!c.update(0.7, &s) && c.breakpoint() == f64::INFINITY);
            assert_eq!(
                c.output(0.7, &s).u,
                u,
                "{}: nothing changes it",
                kind.as_str()
            );
            let g = Gains {
                k1: 7.0,
                ..Gains::default()
            };
            c.set_gains(g).unwrap();
            assert_eq!(c.gains(), &g);
            assert_eq!(c.clone_box().gains(), &g);
        }
    }
}
