//! The metric the sweep's heat map shows: a row of the core's metric
//! table, so its name, unit and value are the CLI's.

use crate::sim::metric_table::{named, MetricRow};
use crate::study::sweep::Cell;

/// The metric the heat map shows: a row of the metric table.
#[derive(Clone, Copy, Debug)]
pub struct Metric(&'static MetricRow);

/// The rows offered, in menu order (the first is the default).
const OFFERED: [&str; 8] = [
    "t_lqr",
    "t_stab",
    "max_abs_u1",
    "max_abs_u2",
    "max_abs_x",
    "n_maneuvers",
    "energy",
    "max_E2",
];

impl PartialEq for Metric {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.0, other.0)
    }
}

impl Default for Metric {
    fn default() -> Self {
        Metric(named(OFFERED[0]))
    }
}

impl Metric {
    /// Every metric the menu offers.
    pub fn all() -> impl Iterator<Item = Metric> {
        OFFERED.into_iter().map(|k| Metric(named(k)))
    }

    /// "name (unit)", from the table.
    pub fn label(self) -> String {
        let name = crate::app::panels::metric_name(self.0);
        if self.0.unit.is_empty() {
            name.to_owned()
        } else {
            format!("{name} ({})", self.0.unit)
        }
    }

    /// Its unit, for the colour bar.
    pub fn unit(self) -> &'static str {
        self.0.unit
    }

    /// The value of a cell; `None` if it failed or never got there.
    pub fn of(self, c: &Cell) -> Option<f64> {
        if c.outcome.error.is_some() {
            return None;
        }
        (self.0.get)(&c.outcome)
    }
}
