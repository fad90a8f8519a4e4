//! Gain sweeps: a grid over two gains, parameters or initial-state
//! components of a [`Scenario`], each cell a full run through
//! [`super::run::run`] — the code path of `dipc simulate`, so a cell's
//! metrics equal a single run's exactly.

use super::run::{run, Rows};
use super::{Metrics, Scenario};

/// Why a sweep could not be set up.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// Not `NAME=FROM:TO:N`.
    #[error("axis `{0}`: expected NAME=FROM:TO:N")]
    Syntax(String),
    /// FROM, TO or N out of range.
    #[error("axis `{0}`: FROM, TO must be finite numbers and N an integer from 1 to 1000")]
    Range(String),
    /// NAME is nothing a scenario has.
    #[error(transparent)]
    Unknown(#[from] super::ScenarioError),
}

/// One axis of the grid: N values from FROM to TO inclusive.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Axis {
    /// A gain, parameter or initial-state name, as [`Scenario::set`] takes it.
    pub name: String,
    /// The first value.
    pub from: f64,
    /// The last value (reached when n > 1).
    pub to: f64,
    /// How many values, 1 to 1000.
    pub n: usize,
}

impl Axis {
    /// Parses `NAME=FROM:TO:N`; NAME is any gain (k1, k2, k3, alpha, …),
    /// parameter (m0 … I2, g, b0) or initial-state component (x0 … th2dot0).
    pub fn parse(s: &str) -> Result<Self, SweepError> {
        let syntax = || SweepError::Syntax(s.to_owned());
        let (name, spec) = s.split_once('=').ok_or_else(syntax)?;
        let parts: Vec<&str> = spec.split(':').collect();
        let [from, to, n] = parts[..] else {
            return Err(syntax());
        };
        let range = || SweepError::Range(s.to_owned());
        let (from, to) = (
            from.trim().parse::<f64>().map_err(|_| range())?,
            to.trim().parse::<f64>().map_err(|_| range())?,
        );
        let n = n.trim().parse::<usize>().map_err(|_| range())?;
        if !(from.is_finite() && to.is_finite()) || n == 0 || n > 1000 {
            return Err(range());
        }
        let name = name.trim().to_owned();
        Scenario::default().get(&name)?;
        Ok(Self { name, from, to, n })
    }

    /// The i-th of the n evenly spaced values; `from` when n = 1.
    pub fn value(&self, i: usize) -> f64 {
        if self.n == 1 {
            self.from
        } else {
            self.from + (self.to - self.from) * i as f64 / (self.n - 1) as f64
        }
    }
}

/// The result of one cell.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cell {
    /// The x axis's value here.
    pub x: f64,
    /// The y axis's value here.
    pub y: f64,
    /// `None` if the run could not start.
    pub metrics: Option<Metrics>,
    /// Manoeuvres the method logged (0 for methods without them).
    pub n_maneuvers: usize,
    /// When the method's energy test was first met (s).
    pub t_energy: Option<f64>,
    /// Why the cell did not run or stopped (invalid values, solver failure).
    pub error: Option<String>,
}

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
    /// Why the run did not start or stopped early.
    pub error: Option<String>,
}

/// Runs `scn` to its horizon through [`run`], as `dipc simulate` does.
pub fn outcome(scn: &Scenario) -> Outcome {
    let mut out = Outcome {
        metrics: None,
        n_maneuvers: 0,
        t_energy: None,
        e2_target: f64::NAN,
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
    if let Err(e) = run(&mut sim, scn.t_end, &mut m, Rows::Steps, |_| {}) {
        out.error = Some(e.to_string());
    }
    let method = sim.controller().inner.method();
    out.n_maneuvers = method.maneuvers().len();
    out.t_energy = method.t_energy_reached();
    out.e2_target = method.e2_target().unwrap_or(f64::NAN);
    out.metrics = Some(m);
    out
}

/// The scenario of the cell at grid indices (i, j): `base` with both axes
/// set.
pub fn cell_scenario(base: &Scenario, x: &Axis, i: usize, y: &Axis, j: usize) -> Scenario {
    let mut b = base.clone();
    // Axis::parse checked both names.
    let _ = b.set(&x.name, x.value(i));
    let _ = b.set(&y.name, y.value(j));
    b
}

impl Cell {
    /// The cell at axis values (x, y) that ran to `o`.
    pub fn new(x: f64, y: f64, o: Outcome) -> Cell {
        Cell {
            x,
            y,
            metrics: o.metrics,
            n_maneuvers: o.n_maneuvers,
            t_energy: o.t_energy,
            error: o.error,
        }
    }
}

/// Runs the cell at grid indices (i, j): `base` with both axes set.
pub fn cell(base: &Scenario, x: &Axis, i: usize, y: &Axis, j: usize) -> Cell {
    let o = outcome(&cell_scenario(base, x, i, y, j));
    Cell::new(x.value(i), y.value(j), o)
}
