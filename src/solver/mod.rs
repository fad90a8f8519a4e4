//! The integrators: the adaptive Dormand–Prince pairs (DOPRI5, DOP853) that
//! every run uses, and fixed-step RK4 as an independent check. They know
//! nothing of pendulums: a state of N numbers and its derivative.

pub mod dop853;
pub mod dopri5;
pub mod kit;
pub mod rk4;

pub use dop853::Dop853;
pub use dopri5::Dopri5;
pub use kit::{crosses, locate, Dense, Options, Scheme, SolveError, Stats, Step};
