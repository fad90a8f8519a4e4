//! The app edits a copy of the core's [`Scenario`]. What the UI adds are
//! one-knob forms of two realism settings: noise as one σ (velocities get
//! ten times it) and model mismatch as factors on the three masses. Share
//! links write them in those forms; both live in the core's
//! [`crate::sim::share`], with the link codec.

pub use crate::sim::share::{mass_factors, noise, noise_sigma, set_mass_factors};
pub use crate::sim::{Preset, Scenario};

#[cfg(test)]
mod tests {
    use super::super::consts;
    use crate::sim::share;

    #[test]
    fn the_links_speeds_are_the_apps() {
        assert_eq!(share::SPEED_RANGE, consts::SPEED_RANGE);
        assert_eq!(share::DEFAULT_SPEED, consts::DEFAULT_SPEED);
    }
}
