//! A plant coupled to a controller, advanced by the adaptive solver with the
//! controller's mode switches located as events.

use crate::control::{Controller, Output};
use crate::model::{dynamics, energy, ParamError, Params, State};

use super::dopri5::{self, Dense, Dopri5, Options, SolveError};
use super::Sample;

/// Why a simulation could not start or go on.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("invalid parameters: {0}")]
    Params(#[from] ParamError),
    #[error("invalid initial state: every component must be finite")]
    InitialState,
    #[error(transparent)]
    Solver(#[from] SolveError),
}

/// What one call of [`Simulation::step`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInfo {
    /// The step's continuous extension; valid from `dense.t0` to the new time.
    pub dense: Dense<6>,
    /// The time reached (the step's end, or the located event).
    pub t: f64,
    /// A controller guard crossed inside the step and the step was cut there.
    pub event: bool,
    /// The controller switched mode at `t`.
    pub mode_changed: bool,
}

/// Plant + controller + solver. The controller is evaluated at every stage.
#[derive(Clone, Debug)]
pub struct Simulation<C: Controller> {
    params: Params,
    controller: C,
    solver: Dopri5<6>,
    state: State,
    /// Time resolution of located events (s).
    event_tol: f64,
}

impl<C: Controller> Simulation<C> {
    /// Validates parameters and state, then starts at t = 0.
    pub fn new(
        params: Params,
        controller: C,
        initial: State,
        opts: Options,
    ) -> Result<Self, SimError> {
        params.validate()?;
        if !initial.is_finite() {
            return Err(SimError::InitialState);
        }
        let solver = Dopri5::new(0.0, initial.to_array(), opts)?;
        Ok(Self {
            params,
            controller,
            solver,
            state: initial,
            event_tol: 1e-10,
        })
    }

    pub fn t(&self) -> f64 {
        self.solver.t()
    }

    pub fn state(&self) -> &State {
        &self.state
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn controller(&self) -> &C {
        &self.controller
    }

    pub fn stats(&self) -> dopri5::Stats {
        self.solver.stats
    }

    /// The controller's output at the current instant.
    pub fn output(&self) -> Output {
        self.controller.output(self.t(), &self.state)
    }

    /// A sample at the current instant.
    pub fn sample(&self) -> Sample {
        self.sample_at(self.t(), &self.state)
    }

    /// A sample of the current mode at (t, s), e.g. interpolated in a step.
    pub fn sample_at(&self, t: f64, s: &State) -> Sample {
        let out = self.controller.output(t, s);
        Sample {
            t,
            state: *s,
            u: out.u,
            e2: energy::e2(&self.params, s),
            mode: self.controller.mode(),
            law: out.law,
        }
    }

    /// One accepted step, ending no later than `t_stop`, cut short at a
    /// controller event.
    pub fn step(&mut self, t_stop: f64) -> Result<StepInfo, SimError> {
        let params = self.params;
        let ctrl = &self.controller;
        let mut rhs = |t: f64, y: &[f64; 6]| {
            let s = State::from_array(*y);
            dynamics::state_derivative(&params, &s, ctrl.output(t, &s).u)
        };
        let step = self.solver.step(&mut rhs, t_stop)?;
        let mut guard = |t: f64, y: &[f64; 6]| ctrl.guard(t, &State::from_array(*y));
        let ga = guard(step.t0, &step.y0);
        let gb = guard(step.t1, &step.y1);
        let (t, y, event) = if dopri5::crosses(ga, gb) {
            let (te, ye) = dopri5::locate(&step.dense, &mut guard, ga, gb, self.event_tol);
            (te, ye, true)
        } else {
            (step.t1, step.y1, false)
        };
        let state = State::from_array(y);
        if !state.is_finite() {
            return Err(SolveError::NonFinite { t }.into());
        }
        self.state = state;
        let mode_changed = self.controller.update(t, &state);
        if event || mode_changed {
            self.solver.restart(t, y);
        }
        Ok(StepInfo {
            dense: step.dense,
            t,
            event,
            mode_changed,
        })
    }

    /// Steps until `t_end` is reached exactly, calling `on_step` after each.
    pub fn run_until(
        &mut self,
        t_end: f64,
        mut on_step: impl FnMut(&Self, &StepInfo),
    ) -> Result<(), SimError> {
        while self.t() < t_end {
            let info = self.step(t_end)?;
            on_step(self, &info);
        }
        Ok(())
    }
}
