//! What the user has chosen: parameters, gains, initial state. Validated
//! before anything is simulated.

use crate::control::{EnergyTarget, Gains, SwingUp};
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

/// A complete scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    pub params: Params,
    pub gains: Gains,
    pub initial: State,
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
            params: Params::paper(),
            gains,
            initial,
        }
    }

    /// Every check the core makes, as one message naming the field.
    pub fn validate(&self) -> Result<(), String> {
        if !self.initial.is_finite() {
            return Err("the initial state must be finite".into());
        }
        SwingUp::new(self.params, self.gains, &self.initial)
            .map(|_| ())
            .map_err(|e| e.to_string())
    }
}

impl Default for Scenario {
    fn default() -> Self {
        Self::preset(Preset::Paper)
    }
}
