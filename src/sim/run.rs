//! The one run loop shared by the CLI, the sweep and the tests: steps to
//! `t_end`, feeds every distinct sample (step ends and both sides of each
//! switch) to the metrics, and emits rows — one per step and two at a
//! switch, or a uniform grid read from the dense output.

use crate::control::Controller;
use crate::model::State;

use super::{Metrics, Sample, SimError, Simulation};

/// Which rows `run` emits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rows {
    /// Every accepted step, plus the old law's row at each switch.
    Steps,
    /// A uniform grid of this spacing (s).
    Grid(f64),
}

/// Runs `sim` to `t_end`; `sink` receives the rows in time order.
pub fn run<C: Controller>(
    sim: &mut Simulation<C>,
    t_end: f64,
    metrics: &mut Metrics,
    rows: Rows,
    mut sink: impl FnMut(&Sample),
) -> Result<(), SimError> {
    let first = sim.sample();
    metrics.observe(&first);
    sink(&first);
    let mut next_k: u64 = 1;
    let mut grid: Vec<Sample> = Vec::new();
    while sim.t() < t_end {
        let mut before: Option<Sample> = None;
        grid.clear();
        let info = sim.step_observed(t_end, |sim, info| {
            metrics.observe_grid(sim, info);
            before = Some(sim.sample());
            if let Rows::Grid(dt) = rows {
                loop {
                    let t = next_k as f64 * dt;
                    if t > info.t * (1.0 + 1e-12) || t > t_end * (1.0 + 1e-12) {
                        break;
                    }
                    let s = State::from_array(info.dense.eval(t.min(info.t)));
                    grid.push(sim.sample_at(t, &s));
                    next_k += 1;
                }
            }
        })?;
        let after = sim.sample();
        if let Some(b) = before.filter(|_| info.mode_changed) {
            metrics.observe(&b);
            if rows == Rows::Steps {
                sink(&b);
            }
        }
        metrics.observe(&after);
        match rows {
            Rows::Steps => sink(&after),
            Rows::Grid(_) => grid.iter().for_each(&mut sink),
        }
        if let Some(why) = sim.controller().failure() {
            return Err(SimError::Stopped(why.to_owned()));
        }
    }
    Ok(())
}
