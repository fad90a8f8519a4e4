//! The wgpu scene, drawn inside egui through a paint callback. It knows
//! geometry (where the cart, joints and links are), never physics.

mod pipeline;
pub mod scene;

pub use pipeline::{SceneCallback, SceneRenderer};
pub use scene::{Overlay, Palette, Scene, Shape};
