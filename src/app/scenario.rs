//! What the user has chosen: parameters, gains, initial state, controller
//! and actuator realism. Validated before anything is simulated.

use crate::control::{EnergyTarget, Gains, Noise, Realism, Strategy, Supervisor};
use crate::model::{Params, State};

/// The starting points offered as presets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// Section VI: the paper's parameters, gains and start.
    Paper,
    /// As `Paper`, pumping to the printed E2T = 0.615087 J.
    PaperPrintedE2t,
    /// Both links hanging at rest: the full algorithm from the bottom.
    Hanging,
}

impl Preset {
    pub const ALL: [Preset; 3] = [Preset::Paper, Preset::PaperPrintedE2t, Preset::Hanging];

    pub fn label(self) -> &'static str {
        match self {
            Preset::Paper => "Paper (Section VI)",
            Preset::PaperPrintedE2t => "Paper, printed E2T",
            Preset::Hanging => "Hanging at rest",
        }
    }
}

/// Actuator and sensor realism as the UI edits it: each `Some` is a toggle
/// that is on, with its value. Off by default.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RealismChoice {
    /// |u1| limit (N).
    pub u1_max: Option<f64>,
    /// |u2| limit (N·m).
    pub u2_max: Option<f64>,
    /// Rail half-length (m).
    pub rail_half: Option<f64>,
    /// Noise σ on positions and angles (m, rad; velocities get 10×) and
    /// the seed.
    pub noise: Option<(f64, u64)>,
    /// Masses m0, m1, m2 the controller believes, as factors of the plant's.
    pub believe: Option<[f64; 3]>,
}

impl RealismChoice {
    pub fn realism(&self) -> Realism {
        Realism {
            u1_max: self.u1_max,
            u2_max: self.u2_max,
            rail_half: self.rail_half,
            noise: self
                .noise
                .map(|(s, seed)| Noise::new([s, 10.0 * s, s, 10.0 * s, s, 10.0 * s], seed)),
        }
    }

    /// The model the controller believes.
    pub fn believed(&self, plant: &Params) -> Params {
        let mut p = *plant;
        if let Some([f0, f1, f2]) = self.believe {
            p.m0 *= f0;
            p.m1 *= f1;
            p.m2 *= f2;
        }
        p
    }

    fn validate(&self) -> Result<(), String> {
        let limits = [
            ("u1 limit", self.u1_max),
            ("u2 limit", self.u2_max),
            ("rail half-length", self.rail_half),
        ];
        for (name, v) in limits {
            if let Some(v) = v.filter(|v| !(v.is_finite() && *v > 0.0)) {
                return Err(format!("{name} must be positive, got {v}"));
            }
        }
        if let Some((s, _)) = self.noise.filter(|(s, _)| !(s.is_finite() && *s >= 0.0)) {
            return Err(format!("noise σ must be finite and ≥ 0, got {s}"));
        }
        Ok(())
    }
}

/// A complete scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    pub strategy: Strategy,
    pub params: Params,
    pub gains: Gains,
    pub initial: State,
    pub realism: RealismChoice,
}

impl Scenario {
    pub fn preset(p: Preset) -> Self {
        let mut gains = Gains::default();
        if p == Preset::PaperPrintedE2t {
            gains.e2_target = EnergyTarget::Printed;
        }
        let initial = match p {
            Preset::Paper | Preset::PaperPrintedE2t => State::paper_initial(),
            Preset::Hanging => State::hanging(),
        };
        Self {
            strategy: Strategy::SwingUp,
            params: Params::paper(),
            gains,
            initial,
            realism: RealismChoice::default(),
        }
    }

    /// The controller for this scenario, or one message naming the field.
    pub fn controller(&self) -> Result<Supervisor, String> {
        if !self.initial.is_finite() {
            return Err("the initial state must be finite".into());
        }
        self.realism.validate()?;
        self.params.validate().map_err(|e| e.to_string())?;
        let believed = self.realism.believed(&self.params);
        Supervisor::new(self.strategy, believed, self.gains, &self.initial).map_err(|e| {
            if self.realism.believe.is_some() {
                format!("believed model: {e}")
            } else {
                e.to_string()
            }
        })
    }
}

impl Default for Scenario {
    fn default() -> Self {
        Self::preset(Preset::Paper)
    }
}
