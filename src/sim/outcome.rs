//! One run of a [`Scenario`] to its horizon, summarised: what every study
//! (sweep cell, basin start, scorecard job, tune trial) reads of a run.

use super::run::{run, Rows};
use super::{Metrics, Sample, Scenario};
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
    /// The actuators' work, ∫ |u1·ẋ| + |u2·θ̇1| dt by the trapezoid over
    /// the steps (J); NaN if the run could not start.
    pub work: f64,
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
    let mut out = Outcome {
        metrics: None,
        n_maneuvers: 0,
        t_energy: None,
        e2_target: f64::NAN,
        work: f64::NAN,
        end: None,
        error: None,
    };
    let mut sim = match scn.build() {
        Ok(s) => s,
        Err(e) => {
            out.error = Some(e.to_string());
            return out;
        }
    };
    let mut m = Metrics::new(scn.peak_dt);
    let (mut work, mut last) = (0.0, None::<(f64, f64)>);
    let result = run(&mut sim, scn.t_end, &mut m, Rows::Steps, |s| {
        let power = (s.u[0] * s.state.xd).abs() + (s.u[1] * s.state.th1d).abs();
        if let Some((t0, p0)) = last {
            work += 0.5 * (p0 + power) * (s.t - t0);
        }
        last = Some((s.t, power));
        watch(s);
    });
    out.error = result.err().map(|e| e.to_string());
    let method = sim.controller().inner.chosen();
    out.n_maneuvers = method.maneuvers().len();
    out.t_energy = method.t_energy_reached();
    out.e2_target = method.e2_target().unwrap_or(f64::NAN);
    out.work = work;
    out.end = Some(*sim.state());
    out.metrics = Some(m);
    out
}
