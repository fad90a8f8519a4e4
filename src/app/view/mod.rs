//! The central area and what it draws: the title and the caption, the
//! scene (its camera, the hand's gesture, the wgpu hand-off) and the
//! plots; and how long the frames take.

pub mod caption;
mod central;
pub mod frame_stats;
mod plots;
mod scene;

pub use central::{CentralView, Layout};
