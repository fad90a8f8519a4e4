//! Any method behind one type, so the CLI, the sweep and the app run and
//! report every method through the same code.

use super::{Controller, Method, MethodInput, ModeId, Output, Strategy, SwingUpError, MAX_GUARDS};
use crate::model::{State, Terms};

/// A running method and which one it is.
#[derive(Debug)]
pub struct Supervisor {
    strategy: Strategy,
    method: Box<dyn Method>,
}

impl Clone for Supervisor {
    fn clone(&self) -> Self {
        Self {
            strategy: self.strategy,
            method: self.method.clone_box(),
        }
    }
}

impl Supervisor {
    /// Builds `strategy` for `input` (validating its gains and model).
    pub fn new(strategy: Strategy, input: &MethodInput) -> Result<Self, SwingUpError> {
        Ok(Self {
            strategy,
            method: strategy.build(input)?,
        })
    }

    /// Which method runs.
    pub fn strategy(&self) -> Strategy {
        self.strategy
    }

    /// The method itself: gains, energy target, events, next switch.
    pub fn method(&self) -> &dyn Method {
        self.method.as_ref()
    }

    /// New gains from now on, keeping the mode.
    pub fn set_gains(&mut self, gains: super::Gains) -> Result<(), SwingUpError> {
        self.method.set_gains(gains)
    }
}

impl Controller for Supervisor {
    fn output(&self, t: f64, s: &State) -> Output {
        self.method.output(t, s)
    }

    fn output_given(&self, t: f64, s: &State, plant: &Terms) -> Output {
        self.method.output_given(t, s, plant)
    }

    fn guards(&self, t: f64, s: &State) -> [f64; MAX_GUARDS] {
        self.method.guards(t, s)
    }

    fn start(&mut self, t: f64, s: &State) {
        self.method.start(t, s);
    }

    fn breakpoint(&self) -> f64 {
        self.method.breakpoint()
    }

    fn update(&mut self, t: f64, s: &State) -> bool {
        self.method.update(t, s)
    }

    fn mode(&self) -> ModeId {
        self.method.mode()
    }

    fn failure(&self) -> Option<&str> {
        self.method.failure()
    }
}
