//! The numbers the UI's parts share, in one place, so the speed slider, a
//! share link and the start-up options agree on the speed range, and the
//! plots and their options on the window.

use std::ops::RangeInclusive;

/// Playback speeds (simulated seconds per wall-clock second) the slider,
/// a share link and the start-up options accept.
pub const SPEED_RANGE: RangeInclusive<f64> = 0.05..=4.0;
/// The playback speed at start and after Defaults.
pub const DEFAULT_SPEED: f64 = 0.5;
/// The plots' rolling window (s) unless they show the whole run.
pub const PLOT_WINDOW: f64 = 10.0;
/// Below this width (points) the layout is the narrow one: panels become
/// drawers over the scene, the top bar is compact.
pub const NARROW: f32 = 800.0;
/// Half-length of the drawn rail (m) when the rail is not finite.
pub const RAIL_HALF: f64 = 0.6;
/// Frames in the CPU-time median.
pub const FRAME_STATS: usize = 120;
