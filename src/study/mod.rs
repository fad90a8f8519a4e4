//! Studies: many runs of a [`crate::sim::Scenario`] and what they show — a
//! parameter sweep, a basin of attraction, the robustness scorecard and the
//! gain search — and the worker messages that run them elsewhere. Every run
//! goes through the one run loop of `dipc simulate` ([`crate::sim::run`]).

pub mod basin;
pub mod push_margin;
pub mod rng;
pub mod robustness;
pub mod sweep;
pub mod tune;
pub mod work;
