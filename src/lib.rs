//! dipc — a double inverted pendulum on a cart (DIPC) and the impulse-momentum
//! swing-up controller of the seed paper, simulated in Rust for the CLI, the
//! native app and the browser (WebAssembly).
//!
//! Layers, one direction: [`model`] (the plant) ← [`control`] (laws) ←
//! [`sim`] (time) ← [`study`] (many runs), [`rig`] (a rig's log and its
//! identification) ← `app` (egui UI) → `render` (wgpu scene). The core
//! imports no UI crate and builds with `--no-default-features`.

#[warn(missing_docs)]
pub mod control;
// The C ABI (native only: a rig's loop links it; the web build has no use for it).
#[cfg(not(target_arch = "wasm32"))]
#[warn(missing_docs)]
pub mod ffi;
#[warn(missing_docs)]
pub mod model;
#[warn(missing_docs)]
pub mod rig;
#[warn(missing_docs)]
pub mod sim;
#[warn(missing_docs)]
pub mod solver;
#[warn(missing_docs)]
pub mod study;

#[cfg(feature = "app")]
pub mod app;
#[cfg(feature = "app")]
pub mod render;

/// The crate version, shown in the app and written into exported files.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
