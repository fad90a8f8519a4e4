//! Actuator and sensor realism around any controller: input saturation, a
//! finite rail, measurement noise on the states the controller sees, and —
//! by building the inner controller with other parameters than the plant's
//! — model mismatch.
//!
//! Noise is band-limited and smooth in time (a sum of sinusoids with seeded
//! random frequencies and phases), so the right-hand side stays smooth for
//! the adaptive solver, and the same seed gives the same run bit for bit.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{Controller, ModeId, Output, MAX_GUARDS};
use crate::model::{Params, State, Terms, PARAM_FIELDS};

/// Sinusoids per noisy state component.
const TONES: usize = 12;
/// Frequency band of the noise (Hz).
const BAND: (f64, f64) = (2.0, 40.0);

/// What noise to add: its size and seed (the tones follow from the seed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseSpec {
    /// Standard deviation per state component [x, ẋ, θ1, θ̇1, θ2, θ̇2].
    pub sigma: [f64; 6],
    /// The same seed gives the same noise on every target.
    pub seed: u64,
}

/// Seeded, smooth measurement noise.
#[derive(Clone, Debug, PartialEq)]
pub struct Noise {
    /// Standard deviation per state component [x, ẋ, θ1, θ̇1, θ2, θ̇2].
    pub sigma: [f64; 6],
    /// The seed the tones were drawn from.
    pub seed: u64,
    /// (angular frequency rad/s, phase rad) per component and tone.
    tones: [[(f64, f64); TONES]; 6],
}

impl Noise {
    /// Draws the tones of `seed`.
    pub fn new(sigma: [f64; 6], seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut uniform = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let tones = std::array::from_fn(|_| {
            std::array::from_fn(|_| {
                let f = BAND.0 + (BAND.1 - BAND.0) * uniform();
                (std::f64::consts::TAU * f, std::f64::consts::TAU * uniform())
            })
        });
        Self { sigma, seed, tones }
    }

    /// The measured state at time t.
    pub fn apply(&self, t: f64, s: &State) -> State {
        // Each tone has variance ½; the sum of TONES has TONES/2.
        let norm = (2.0 / TONES as f64).sqrt();
        let mut a = s.to_array();
        for (i, v) in a.iter_mut().enumerate() {
            if self.sigma[i] != 0.0 {
                let n: f64 = self.tones[i]
                    .iter()
                    .map(|&(w, ph)| libm::sin(w * t + ph))
                    .sum();
                *v += self.sigma[i] * norm * n;
            }
        }
        State::from_array(a)
    }
}

/// What the controller believes one plant parameter to be.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Belief {
    /// The plant's value.
    #[default]
    Same,
    /// The plant's value times this factor (the app's mass sliders).
    Scale(f64),
    /// This value, whatever the plant's (the CLI's `--believe`).
    Value(f64),
}

/// What is made realistic. Every field off by default.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Realism {
    /// |u1| limit (N).
    pub u1_max: Option<f64>,
    /// |u2| limit (N·m).
    pub u2_max: Option<f64>,
    /// Half-length of the rail (m): the run fails when |x| reaches it.
    pub rail_half: Option<f64>,
    /// Measurement noise on the states the controller sees.
    pub noise: Option<NoiseSpec>,
    /// Model mismatch: per row of the parameter table, what the controller
    /// believes.
    pub believe: [Belief; PARAM_FIELDS.len()],
}

/// A rejected realism setting, naming the field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RealismError {
    /// A limit or the rail is not a positive finite number.
    #[error("{field} must be a positive finite number, got {value}")]
    NotPositive {
        /// `u1_max`, `u2_max` or `rail_half`.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A noise σ that is negative or not finite.
    #[error("noise σ must be finite and ≥ 0, got {0}")]
    Noise(f64),
}

impl Realism {
    /// The model the controller believes, given the plant's.
    pub fn believed(&self, plant: &Params) -> Params {
        let mut p = *plant;
        for (f, b) in PARAM_FIELDS.iter().zip(self.believe) {
            match b {
                Belief::Same => {}
                Belief::Scale(k) => (f.set)(&mut p, (f.get)(plant) * k),
                Belief::Value(v) => (f.set)(&mut p, v),
            }
        }
        p
    }

    /// Whether the controller's model differs from the plant by choice.
    pub fn mismatched(&self) -> bool {
        self.believe.iter().any(|b| *b != Belief::Same)
    }

    /// Checks limits and noise (the believed model is checked where it is
    /// built, as a parameter set).
    pub fn validate(&self) -> Result<(), RealismError> {
        for (field, v) in [
            ("u1_max", self.u1_max),
            ("u2_max", self.u2_max),
            ("rail_half", self.rail_half),
        ] {
            if let Some(value) = v.filter(|v| !(v.is_finite() && *v > 0.0)) {
                return Err(RealismError::NotPositive { field, value });
            }
        }
        let sigma = self.noise.as_ref().map_or(&[0.0; 6], |n| &n.sigma);
        if let Some(&s) = sigma.iter().find(|s| !(s.is_finite() && **s >= 0.0)) {
            return Err(RealismError::Noise(s));
        }
        Ok(())
    }
}

/// A controller seen through [`Realism`].
#[derive(Clone, Debug)]
pub struct Realistic<C> {
    /// The controller, which sees measured states.
    pub inner: C,
    /// What is made realistic.
    pub realism: Realism,
    /// The noise of `realism.noise`, its tones drawn once.
    noise: Option<Noise>,
    failure: Option<String>,
}

impl<C: Controller> Realistic<C> {
    /// Fails on a limit that is not positive or a σ that is not ≥ 0.
    pub fn new(inner: C, realism: Realism) -> Result<Self, RealismError> {
        realism.validate()?;
        Ok(Self {
            inner,
            realism,
            noise: realism.noise.map(|n| Noise::new(n.sigma, n.seed)),
            failure: None,
        })
    }

    fn measured(&self, t: f64, s: &State) -> State {
        match &self.noise {
            Some(n) => n.apply(t, s),
            None => *s,
        }
    }

    /// True if an input is at its limit at (t, s).
    pub fn saturated(&self, t: f64, s: &State) -> [bool; 2] {
        let u = self.inner.output(t, &self.measured(t, s)).u;
        let lim = [self.realism.u1_max, self.realism.u2_max];
        std::array::from_fn(|i| lim[i].is_some_and(|m| u[i].abs() >= m))
    }
}

impl<C: Controller> Realistic<C> {
    fn limited(&self, mut out: Output) -> Output {
        for (u, lim) in out
            .u
            .iter_mut()
            .zip([self.realism.u1_max, self.realism.u2_max])
        {
            if let Some(m) = lim {
                *u = u.clamp(-m, m);
            }
        }
        out
    }
}

impl<C: Controller> Controller for Realistic<C> {
    fn output(&self, t: f64, s: &State) -> Output {
        self.limited(self.inner.output(t, &self.measured(t, s)))
    }

    /// Without noise the controller sees the plant's state, so the plant's
    /// terms are passed on.
    fn output_given(&self, t: f64, s: &State, plant: &Terms) -> Output {
        match self.realism.noise {
            None => self.limited(self.inner.output_given(t, s, plant)),
            Some(_) => self.output(t, s),
        }
    }

    fn guards(&self, t: f64, s: &State) -> [f64; MAX_GUARDS] {
        let mut g = self.inner.guards(t, &self.measured(t, s));
        if let Some(r) = self.realism.rail_half {
            g[MAX_GUARDS - 1] = r - s.x.abs();
        }
        g
    }

    fn update(&mut self, t: f64, s: &State) -> bool {
        if let Some(r) = self.realism.rail_half.filter(|r| s.x.abs() >= *r) {
            self.failure.get_or_insert_with(|| {
                format!("the cart hit the end of the rail (|x| = {r} m) at t = {t:.4} s")
            });
            return false;
        }
        let m = self.measured(t, s);
        self.inner.update(t, &m)
    }

    fn mode(&self) -> ModeId {
        self.inner.mode()
    }

    fn failure(&self) -> Option<&str> {
        self.failure.as_deref().or(self.inner.failure())
    }
}
