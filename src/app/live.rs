//! The running simulation as the UI sees it. Simulated time advances by
//! frame time × speed; the core's integrator takes its own steps (never cut
//! at frame boundaries) and the displayed state is read from the dense
//! output, so the frame rate never changes the result.

use crate::control::{Controller, Realistic, Supervisor};
use crate::model::State;
use crate::sim::run::{Recorder, Rows};
use crate::sim::{Dense, Metrics, Options, Simulation, Trace};

use super::scenario::Scenario;

/// At most this many samples are kept: 60 s at the recording interval, plus
/// the switch instants.
pub const TRACE_CAPACITY: usize = 40_000;
/// Step-end samples closer than this (s) are not all recorded.
const RECORD_DT: f64 = 0.002;
/// Integrator steps allowed per frame before the view time is held back.
const STEP_BUDGET: usize = 20_000;
/// |state component| beyond which a run counts as diverged (m, rad, …/s).
const DIVERGED: f64 = 1e4;

pub struct Live {
    sim: Simulation<Realistic<Supervisor>>,
    trace: Trace,
    metrics: Metrics,
    recorder: Recorder,
    /// The instant shown (≤ the simulation's own time).
    t_view: f64,
    view: State,
    last: Option<Dense<6>>,
    next_record: f64,
    /// Why the run stopped, if it did.
    pub failure: Option<String>,
}

impl Live {
    pub fn new(scn: &Scenario) -> Result<Self, String> {
        let c = Realistic::new(scn.controller()?, scn.realism.realism());
        let sim = Simulation::new(scn.params, c, scn.initial, Options::default())
            .map_err(|e| e.to_string())?;
        let mut trace = Trace::with_capacity(TRACE_CAPACITY);
        let mut metrics = Metrics::new(0.01);
        let mut recorder = Recorder::new(Rows::Steps);
        recorder.start(&sim, &mut metrics, |s, _| trace.push(*s));
        Ok(Self {
            sim,
            trace,
            metrics,
            recorder,
            t_view: 0.0,
            view: scn.initial,
            last: None,
            next_record: RECORD_DT,
            failure: None,
        })
    }

    pub fn t(&self) -> f64 {
        self.t_view
    }

    pub fn state(&self) -> &State {
        &self.view
    }

    pub fn trace(&self) -> &Trace {
        &self.trace
    }

    pub fn metrics(&self) -> &Metrics {
        &self.metrics
    }

    pub fn controller(&self) -> &Supervisor {
        &self.sim.controller().inner
    }

    /// The plant's parameters.
    pub fn params(&self) -> &crate::model::Params {
        self.sim.params()
    }

    /// E2T: the swing-up's target, or m2·g·(l1 + d2) of the plant for the
    /// baseline (a reference line for both).
    pub fn e2_target(&self) -> f64 {
        self.controller()
            .e2_target()
            .unwrap_or_else(|| crate::model::energy::e2_target(self.sim.params()))
    }

    /// Which inputs sit at their limits at the displayed instant.
    pub fn saturated(&self) -> [bool; 2] {
        self.sim.controller().saturated(self.t_view, &self.view)
    }

    /// The inputs at the displayed instant.
    pub fn inputs(&self) -> [f64; 2] {
        self.sim.controller().output(self.t_view, &self.view).u
    }

    /// Advances the view by `dt` seconds of simulated time.
    pub fn advance(&mut self, dt: f64) {
        if self.failure.is_some() || dt.is_nan() || dt <= 0.0 {
            return;
        }
        let target = self.t_view + dt;
        let mut steps = 0;
        while self.sim.t() < target && steps < STEP_BUDGET {
            if let Err(e) = self.step_once() {
                self.failure = Some(format!("stopped at t = {:.4} s: {e}", self.sim.t()));
                break;
            }
            steps += 1;
        }
        self.t_view = target.min(self.sim.t());
        self.view = match self.last {
            Some(d) if self.t_view >= d.t0 && self.t_view < self.sim.t() => {
                State::from_array(d.eval(self.t_view))
            }
            _ => *self.sim.state(),
        };
    }

    /// One integrator step (the "single step" control).
    pub fn step(&mut self) {
        if self.failure.is_none() {
            if let Err(e) = self.step_once() {
                self.failure = Some(format!("stopped at t = {:.4} s: {e}", self.sim.t()));
            }
        }
        self.t_view = self.sim.t();
        self.view = *self.sim.state();
    }

    fn step_once(&mut self) -> Result<(), crate::sim::SimError> {
        let (trace, next_record) = (&mut self.trace, &mut self.next_record);
        let info = self.recorder.step(
            &mut self.sim,
            f64::INFINITY,
            &mut self.metrics,
            |s, switch| {
                // Both sides of a switch are kept; otherwise one sample per RECORD_DT.
                if switch || s.t >= *next_record {
                    trace.push(*s);
                    *next_record = s.t + RECORD_DT;
                }
            },
        )?;
        self.last = Some(info.dense);
        if self
            .sim
            .state()
            .to_array()
            .iter()
            .any(|v| v.abs() > DIVERGED)
        {
            return Err(crate::sim::SimError::Stopped(format!(
                "the state left its physical bounds (a component beyond {DIVERGED:e})"
            )));
        }
        Ok(())
    }
}
