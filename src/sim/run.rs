//! The one run loop shared by the CLI, the sweep, the app and the tests:
//! each step feeds every distinct sample (step ends and both sides of each
//! switch) to the metrics and emits rows — one per step and two at a
//! switch, or a uniform grid read from the dense output.

use crate::control::Controller;
use crate::model::State;

use super::{Metrics, Sample, SimError, Simulation, StepInfo};

/// Which rows a [`Recorder`] emits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rows {
    /// Every accepted step, plus the old law's row at each switch.
    Steps,
    /// A uniform grid of this spacing (s).
    Grid(f64),
}

/// Steps a simulation and records it; keeps the grid position between steps.
#[derive(Clone, Debug)]
pub struct Recorder {
    rows: Rows,
    next_k: u64,
    grid: Vec<Sample>,
}

impl Recorder {
    /// A recorder of `rows`; a grid's first row after t = 0 is at t = dt (the
    /// row at t = 0 is [`Recorder::start`]'s).
    pub fn new(rows: Rows) -> Self {
        Self {
            rows,
            next_k: 1,
            grid: Vec::new(),
        }
    }

    /// Records the initial instant.
    pub fn start<C: Controller>(
        &mut self,
        sim: &Simulation<C>,
        metrics: &mut Metrics,
        mut sink: impl FnMut(&Sample, bool),
    ) {
        let first = sim.sample();
        metrics.observe(&first);
        sink(&first, false);
    }

    /// One step ending no later than `t_stop`. `sink` gets the rows in time
    /// order, with `true` for the two rows of a mode switch. Fails if the
    /// controller asks the run to stop.
    pub fn step<C: Controller>(
        &mut self,
        sim: &mut Simulation<C>,
        t_stop: f64,
        metrics: &mut Metrics,
        mut sink: impl FnMut(&Sample, bool),
    ) -> Result<StepInfo, SimError> {
        let mut before: Option<Sample> = None;
        let (rows, next_k, grid) = (self.rows, &mut self.next_k, &mut self.grid);
        grid.clear();
        let info = sim.step_observed(t_stop, |sim, info| {
            metrics.observe_grid(sim, info);
            before = Some(sim.sample());
            if let Rows::Grid(dt) = rows {
                loop {
                    let t = *next_k as f64 * dt;
                    if t > info.t * (1.0 + 1e-12) || t > t_stop * (1.0 + 1e-12) {
                        break;
                    }
                    let s = State::from_array(info.dense.eval(t.min(info.t)));
                    grid.push(sim.sample_at(t, &s));
                    *next_k += 1;
                }
            }
        })?;
        let after = sim.sample();
        if let Some(b) = before.filter(|_| info.mode_changed) {
            metrics.observe(&b);
            if rows == Rows::Steps {
                sink(&b, true);
            }
        }
        metrics.observe(&after);
        match rows {
            Rows::Steps => sink(&after, info.mode_changed),
            Rows::Grid(_) => grid.iter().for_each(|s| sink(s, false)),
        }
        if let Some(why) = sim.controller().failure() {
            return Err(SimError::Stopped(why.to_owned()));
        }
        Ok(info)
    }
}

/// Runs `sim` to `t_end`; `sink` receives the rows in time order.
pub fn run<C: Controller>(
    sim: &mut Simulation<C>,
    t_end: f64,
    metrics: &mut Metrics,
    rows: Rows,
    mut sink: impl FnMut(&Sample),
) -> Result<(), SimError> {
    let mut rec = Recorder::new(rows);
    rec.start(sim, metrics, |s, _| sink(s));
    while sim.t() < t_end {
        rec.step(sim, t_end, metrics, |s, _| sink(s))?;
    }
    Ok(())
}
