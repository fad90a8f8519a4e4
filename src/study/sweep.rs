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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::State;

    #[test]
    fn an_axis_needs_finite_ends_and_one_to_a_thousand_values() {
        assert_eq!(
            Axis::parse(" k1 = 0.5:2:1000").unwrap(),
            Axis {
                name: "k1".into(),
                from: 0.5,
                to: 2.0,
                n: 1000
            }
        );
        for bad in [
            "k1=inf:1:5",
            "k1=0:NaN:5",
            "k1=-inf:inf:5",
            "k1=0:1:0",
            "k1=0:1:1001",
            "k1=0:1:-1",
            "k1=0:1:2.5",
        ] {
            assert_eq!(
                Axis::parse(bad),
                Err(SweepError::Range(bad.into())),
                "{bad}"
            );
        }
        for bad in ["k1", "k1=0:1", "k1=0:1:2:3"] {
            assert_eq!(
                Axis::parse(bad),
                Err(SweepError::Syntax(bad.into())),
                "{bad}"
            );
        }
        assert!(matches!(
            Axis::parse("k9=0:1:2"),
            Err(SweepError::Unknown(_))
        ));
        let a = Axis::parse("k1=1:2:5").unwrap();
        assert_eq!(
            (0..5).map(|i| a.value(i)).collect::<Vec<_>>(),
            [1.0, 1.25, 1.5, 1.75, 2.0]
        );
        assert_eq!(Axis::parse("k1=3:9:1").unwrap().value(0), 3.0);
    }

    /// A cell's verdict is its run's: a balance from near the top
    /// stabilises, a passive pendulum does not.
    #[test]
    fn a_cell_is_stabilised_as_its_run_is() {
        let mut scn = crate::sim::Preset::Paper.scenario();
        scn.initial = State::upright();
        scn.initial.th2 = 0.01;
        scn.t_end = 6.0;
        let x = Axis::parse("alpha=0.2:0.2:1").unwrap();
        let y = Axis::parse("th2_0=0.01:0.3:2").unwrap();
        let held = cell(&scn, &x, 0, &y, 0);
        assert!(held.stabilised() && held.outcome.stabilised());
        assert_eq!((held.x, held.y), (0.2, 0.01));
        scn.controller = crate::control::ControllerKind::PASSIVE;
        let fallen = cell(&scn, &x, 0, &y, 1);
        assert!(!fallen.stabilised());
        assert_eq!(fallen.y, 0.3);
    }
}
