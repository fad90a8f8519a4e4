//! A rig in the loop: its log in ([`log`], through a [`columns`] map), its
//! model out ([`identify`]: least squares on the equations of motion, which
//! are linear in six combinations of masses, lengths and inertias and in
//! the friction rows), checked by replaying its commands on the model
//! ([`replay`]), and an excitation to play on the bench ([`excite`]).
//! docs/rig.md ("identify your rig") states the method and its assumptions.

pub mod columns;
pub mod excite;
pub mod filter;
pub mod identify;
pub mod log;
pub mod model;
pub mod regressor;
pub mod replay;

pub use columns::ColumnMap;
pub use identify::{identify, Fit, FitOptions};
pub use log::{LogError, RigLog};
pub use regressor::{Combos, COMBOS};
