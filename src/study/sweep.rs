//! Gain sweeps: a grid over two gains, parameters or initial-state
//! components of a [`Scenario`], each cell a full run through
//! [`crate::sim::run::run`] — the code path of `dipc simulate`, so a cell's
//! metrics equal a single run's exactly.

use crate::sim::Scenario;
use crate::sim::{outcome, Outcome};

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
    Unknown(#[from] crate::sim::ScenarioError),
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

/// The result of one cell: where it is and what its run gave.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cell {
    /// The x axis's value here.
    pub x: f64,
    /// The y axis's value here.
    pub y: f64,
    /// The cell's run (the metric table's rows read it).
    pub outcome: Outcome,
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
    pub fn new(x: f64, y: f64, outcome: Outcome) -> Cell {
        Cell { x, y, outcome }
    }

    /// The sweep's verdict ([`Outcome::stabilised`]), in the CLI's column
    /// and the app's heat map alike.
    pub fn stabilised(&self) -> bool {
        self.outcome.stabilised()
    }
}

/// Runs the cell at grid indices (i, j): `base` with both axes set.
pub fn cell(base: &Scenario, x: &Axis, i: usize, y: &Axis, j: usize) -> Cell {
    let o = outcome(&cell_scenario(base, x, i, y, j));
    Cell::new(x.value(i), y.value(j), o)
}
