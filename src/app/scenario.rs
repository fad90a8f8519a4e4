//! The app edits a copy of the core's [`Scenario`]. What the UI adds are
//! one-knob forms of two realism settings: noise as one σ (velocities get
//! ten times it) and model mismatch as factors on the three masses. Share
//! links write them in those forms.

use crate::control::{Belief, NoiseSpec, Realism};

/// Noise of σ on positions and angles, ten times it on velocities.
pub use crate::control::noise_of as noise;
pub use crate::sim::{Preset, Scenario};

/// Rows of the parameter table the mismatch factors scale: m0, m1, m2.
const MASSES: std::ops::Range<usize> = 0..3;

/// The one-knob σ of `n` (its position σ).
pub fn noise_sigma(n: &NoiseSpec) -> f64 {
    n.sigma[0]
}

/// The believed masses as factors of the plant's (1 where unchanged), or
/// `None` when the controller believes the plant.
pub fn mass_factors(r: &Realism) -> Option<[f64; 3]> {
    r.mismatched().then(|| {
        std::array::from_fn(|i| match r.believe[MASSES.start + i] {
            Belief::Scale(f) => f,
            _ => 1.0,
        })
    })
}

/// Sets (or, with `None`, clears) the believed masses as factors.
pub fn set_mass_factors(r: &mut Realism, factors: Option<[f64; 3]>) {
    r.believe = [Belief::Nominal; crate::model::PARAM_FIELDS.len()];
    if let Some(f) = factors {
        for (b, f) in r.believe[MASSES].iter_mut().zip(f) {
            *b = Belief::Scale(f);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_knob_forms_read_back() {
        let n = noise(2e-3, 9);
        assert_eq!((noise_sigma(&n), n.sigma[3], n.seed), (2e-3, 2e-2, 9));
        let mut r = Realism::default();
        assert_eq!(mass_factors(&r), None);
        set_mass_factors(&mut r, Some([1.0, 0.5, 2.0]));
        assert_eq!(mass_factors(&r), Some([1.0, 0.5, 2.0]));
        let p = r.believed(&crate::model::Params::paper());
        assert_eq!((p.m1, p.m2), (0.1, 0.2));
        set_mass_factors(&mut r, None);
        assert!(!r.mismatched());
    }
}
