//! Time: the [`Simulation`] that couples plant and controller through a
//! [`crate::solver`] scheme, the run loop, its bounded [`Trace`], the
//! [`Scenario`] and its files (CSV, JSON, share links).

pub mod csv;
pub mod hand;
pub mod json;
pub mod metric_table;
pub mod metrics;
pub mod outcome;
pub mod perturb;
pub mod run;
mod scenario;
pub mod schedule;
pub mod share;
mod simulation;
mod trace;

pub use metrics::Metrics;
pub use outcome::{outcome, Outcome};
pub use perturb::Perturbation;
pub use scenario::{Preset, Run, Scenario, ScenarioError, PAPER_T_END};
pub use simulation::{SimError, Simulation, StepInfo, EDIT_GRID};
pub use trace::{Sample, Trace};
