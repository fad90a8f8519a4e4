//! The metric the sweep's heat map shows, and how it reads a cell.

use crate::study::sweep::Cell;

/// The metric the heat map shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    SwingUpTime,
    PeakU1,
    PeakU2,
    CartTravel,
    Maneuvers,
}

impl Metric {
    pub const ALL: [Metric; 5] = [
        Metric::SwingUpTime,
        Metric::PeakU1,
        Metric::PeakU2,
        Metric::CartTravel,
        Metric::Maneuvers,
    ];

    pub fn label(self) -> &'static str {
        match self {
            Metric::SwingUpTime => "swing-up time (s)",
            Metric::PeakU1 => "peak |u1| (N)",
            Metric::PeakU2 => "peak |u2| (N·m)",
            Metric::CartTravel => "max cart travel (m)",
            Metric::Maneuvers => "manoeuvres",
        }
    }

    /// The value of a cell; `None` if it failed or never handed over.
    pub fn of(self, c: &Cell) -> Option<f64> {
        let m = c.metrics.as_ref().filter(|_| c.error.is_none())?;
        match self {
            Metric::SwingUpTime => m.t_lqr,
            Metric::PeakU1 => Some(m.max_abs_u1),
            Metric::PeakU2 => Some(m.max_abs_u2),
            Metric::CartTravel => Some(m.max_abs_x),
            Metric::Maneuvers => Some(c.n_maneuvers as f64),
        }
    }
}
