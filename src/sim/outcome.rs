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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{Law, ModeId};

    /// Metrics of a run resting upright from 0 to `t_last`.
    fn upright_until(t_last: f64) -> Metrics {
        let mut m = Metrics::new(0.01);
        for k in 0..=(t_last / 0.01).round() as usize {
            m.observe(&Sample {
                t: k as f64 * 0.01,
                state: State::upright(),
                u: [0.0; 2],
                e2: 0.0,
                mode: ModeId::PASSIVE,
                law: Law::LQR,
                estimate_error: None,
            });
        }
        m
    }

    #[test]
    fn a_run_is_stabilised_if_its_metrics_say_so_and_it_had_no_error() {
        let ok = Outcome {
            metrics: Some(upright_until(1.0)),
            n_maneuvers: 0,
            t_energy: None,
            e2_target: 0.6,
            end: Some(State::upright()),
            error: None,
        };
        assert!(ok.stabilised());
        let stopped = Outcome {
            error: Some("the cart reached the end of the rail".into()),
            ..ok.clone()
        };
        assert!(!stopped.stabilised());
        // Upright for less than SETTLED_FOR.
        let short = Outcome {
            metrics: Some(upright_until(0.4)),
            ..ok
        };
        assert!(!short.stabilised());
        assert!(!Outcome::failed("no such method".into()).stabilised());
    }
}
