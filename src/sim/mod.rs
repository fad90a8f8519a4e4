//! Time: the integrators, the [`Simulation`] that couples plant and
//! controller, its bounded [`Trace`], and CSV output.

pub mod basin;
pub mod csv;
pub mod dop853;
pub mod dopri5;
pub mod json;
pub mod metrics;
pub mod perturb;
pub mod rk4;
pub mod robustness;
pub mod run;
mod scenario;
pub mod share;
mod simulation;
pub mod sweep;
mod trace;
pub mod tune;
pub mod work;

pub use dop853::Dop853;
pub use dopri5::{Dense, Method, Options, SolveError, Stats};
pub use metrics::Metrics;
pub use perturb::Perturbation;
pub use scenario::{Preset, Run, Scenario, ScenarioError, PAPER_T_END};
pub use simulation::{SimError, Simulation, StepInfo, EDIT_GRID};
pub use trace::{Sample, Trace};
