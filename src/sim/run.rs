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
                    // The step ends no later than t_stop: past its end is past both.
                    if t > info.t * (1.0 + 1e-12) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{Preset, Scenario};

    fn paper(t_end: f64) -> Scenario {
        Scenario {
            t_end,
            ..Preset::Paper.scenario()
        }
    }

    /// The rows of a run of `scn` to its horizon, with their switch flags.
    fn rows(scn: &Scenario, rows: Rows) -> Vec<(Sample, bool)> {
        let mut sim = scn.build().unwrap();
        let mut m = Metrics::new(scn.peak_dt);
        let mut out = Vec::new();
        let mut rec = Recorder::new(rows);
        rec.start(&sim, &mut m, |s, sw| out.push((*s, sw)));
        while sim.t() < scn.t_end {
            rec.step(&mut sim, scn.t_end, &mut m, |s, sw| out.push((*s, sw)))
                .unwrap();
        }
        out
    }

    #[test]
    fn the_first_row_is_the_start_and_the_metrics_see_it() {
        let scn = paper(1.0);
        let sim = scn.build().unwrap();
        let mut m = Metrics::new(scn.peak_dt);
        let mut out = Vec::new();
        Recorder::new(Rows::Steps).start(&sim, &mut m, |s, sw| out.push((*s, sw)));
        assert_eq!(out.len(), 1);
        assert!(!out[0].1);
        assert_eq!((out[0].0.t, out[0].0.state), (0.0, scn.initial));
        assert_eq!(m.max_e2, out[0].0.e2);
        assert!(m.max_e2 > 0.0);
    }

    #[test]
    fn a_grid_row_is_the_state_at_its_instant() {
        // Every 10 ms to 0.5 s, none twice, none past the horizon; each the
        // state a run stopped exactly there reaches (the dense output
        // against the solver's own step, to its tolerance).
        let dt = 0.01;
        let scn = paper(0.5);
        let grid = rows(&scn, Rows::Grid(dt));
        assert_eq!(grid.len(), 51);
        let mut sim = scn.build().unwrap();
        for (k, (row, switch)) in grid.iter().enumerate() {
            assert!(!switch);
            let t = k as f64 * dt;
            assert!((row.t - t).abs() < 1e-12, "row {k} at {}", row.t);
            while sim.t() < t {
                sim.step(t).unwrap();
            }
            let (a, b) = (row.state.to_array(), sim.state().to_array());
            let off = (0..6).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max);
            assert!(off < 1e-6, "at {t} s: {a:?} against {b:?}");
        }
    }

    #[test]
    fn a_switch_is_two_rows_at_its_instant_on_steps_and_none_on_a_grid() {
        let scn = paper(2.0);
        let steps = rows(&scn, Rows::Steps);
        let flagged: Vec<&(Sample, bool)> = steps.iter().filter(|r| r.1).collect();
        assert!(
            flagged.len() >= 2 && flagged.len().is_multiple_of(2),
            "{}",
            flagged.len()
        );
        for pair in flagged.chunks(2) {
            let (before, after) = (&pair[0].0, &pair[1].0);
            assert_eq!(before.t, after.t);
            assert_ne!(before.mode, after.mode, "at {} s", before.t);
        }
        let grid = rows(&scn, Rows::Grid(0.01));
        assert!(grid.iter().all(|r| !r.1));
    }
}
