//! One run of a [`Scenario`] to its horizon, summarised: what every study
//! (sweep cell, basin start, scorecard job, tune trial) reads of a run.

use super::run::{run, Rows};
use super::{Metrics, Sample, Scenario};
use crate::control::Supervisor;
use crate::model::State;

/// What one run of a [`Scenario`] gave.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Outcome {
    /// `None` if the run could not start.
    pub metrics: Option<Metrics>,
    /// Manoeuvres the method logged (0 for methods without them).
    pub n_maneuvers: usize,
    /// When the method's energy test was first met (s).
    pub t_energy: Option<f64>,
    /// E2T of the run (NaN for the baseline).
    pub e2_target: f64,
    /// The state where the run ended (`None` if it could not start).
    pub end: Option<State>,
    /// Why the run did not start or stopped early.
    pub error: Option<String>,
}

/// Runs `scn` to its horizon through [`run`], as `dipc simulate` does.
pub fn outcome(scn: &Scenario) -> Outcome {
    observed(scn, |_| {})
}

/// [`outcome`], showing `watch` every step's sample as well.
pub fn observed(scn: &Scenario, mut watch: impl FnMut(&Sample)) -> Outcome {
    let mut sim = match scn.build() {
        Ok(s) => s,
        Err(e) => return Outcome::failed(e.to_string()),
    };
    let mut m = Metrics::new(scn.peak_dt);
    let result = run(&mut sim, scn.t_end, &mut m, Rows::Steps, |s| watch(s));
    let end = *sim.state();
    Outcome::of(
        &sim.controller().inner,
        m,
        end,
        result.err().map(|e| e.to_string()),
    )
}

impl Outcome {
    /// Stabilised ([`Metrics::stabilised`]) and without an error: the
    /// verdict of a study's run (a sweep cell, a basin start).
    pub fn stabilised(&self) -> bool {
        self.error.is_none() && self.metrics.as_ref().is_some_and(Metrics::stabilised)
    }

    /// A run that did not happen, and why.
    pub fn failed(why: String) -> Outcome {
        Outcome {
            metrics: None,
            n_maneuvers: 0,
            t_energy: None,
            e2_target: f64::NAN,
            end: None,
            error: Some(why),
        }
    }

    /// What a run so far gave: its metrics, what its controller logged, the
    /// state it is in and why it stopped, if it did.
    pub fn of(c: &Supervisor, metrics: Metrics, end: State, error: Option<String>) -> Outcome {
        let chosen = c.chosen();
        Outcome {
            metrics: Some(metrics),
            n_maneuvers: chosen.maneuvers().len(),
            t_energy: chosen.t_energy_reached(),
            e2_target: chosen.e2_target().unwrap_or(f64::NAN),
            end: Some(end),
            error,
        }
    }
}
