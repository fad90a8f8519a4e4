//! Gains that change during a run: the app's "Continue from here" (a share
//! link's `continue=T:k1=2` items) replayed in one run, so the CLI runs what
//! the app showed. The app's continue re-simulates from a snapshot to
//! exactly T (a step ends there) and then sets the gains; here a step ends
//! at each T too, so both runs take the same steps, bit for bit.

use super::run::{Recorder, Rows};
use super::share::Resume;
use super::{Metrics, Run, Sample, SimError};

/// Runs `sim` to `t_end` as [`super::run::run`] does, with each resume's
/// gains from its instant on (in time order; those at or after `t_end` are
/// never reached). The rows are the same kinds; a gain change adds none
/// (the app's trace has none either).
pub fn run_scheduled(
    sim: &mut Run,
    t_end: f64,
    resumes: &[Resume],
    metrics: &mut Metrics,
    rows: Rows,
    mut sink: impl FnMut(&Sample),
) -> Result<(), SimError> {
    let mut rec = Recorder::new(rows);
    rec.start(sim, metrics, |s, _| sink(s));
    for stop in resumes
        .iter()
        .map(Some)
        .chain([None])
        // Not take_while: a change at or after t_end must not end the run
        // at the one before it (the final stretch to t_end is the None).
        .filter(|r| r.is_none_or(|r| r.t < t_end))
    {
        let until = stop.map_or(t_end, |r| r.t);
        while sim.t() < until {
            rec.step(sim, until, metrics, |s, _| sink(s))?;
        }
        if let Some(r) = stop {
            sim.modify_controller(|c| c.inner.set_gains(r.gains))
                .map_err(|e| SimError::Stopped(format!("the continue at {} s: {e}", r.t)))?;
        }
    }
    Ok(())
}
