//! Either swing-up strategy behind one type, so the CLI, the sweep and the
//! app run and report both through the same code.

use super::{CartEnergy, Controller, Gains, Maneuver, Output, SwingUp, SwingUpError, MAX_GUARDS};
use crate::model::{Params, State, Terms};

/// Which swing-up runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Strategy {
    /// The paper's impulse-momentum method (both inputs).
    #[default]
    SwingUp,
    /// The cart-only energy-pumping baseline (u2 = 0 until LQR).
    CartEnergy,
}

impl Strategy {
    pub const ALL: [Strategy; 2] = [Strategy::SwingUp, Strategy::CartEnergy];

    /// The CLI's `--controller` value.
    pub fn as_str(self) -> &'static str {
        match self {
            Strategy::SwingUp => "swing-up",
            Strategy::CartEnergy => "cart-energy",
        }
    }
}

/// A running swing-up of either strategy.
#[derive(Clone, Debug)]
pub enum Supervisor {
    SwingUp(SwingUp),
    CartEnergy(CartEnergy),
}

impl Supervisor {
    pub fn new(
        strategy: Strategy,
        params: Params,
        gains: Gains,
        s0: &State,
    ) -> Result<Self, SwingUpError> {
        Ok(match strategy {
            Strategy::SwingUp => Supervisor::SwingUp(SwingUp::new(params, gains, s0)?),
            Strategy::CartEnergy => Supervisor::CartEnergy(CartEnergy::new(params, gains, s0)?),
        })
    }

    pub fn strategy(&self) -> Strategy {
        match self {
            Supervisor::SwingUp(_) => Strategy::SwingUp,
            Supervisor::CartEnergy(_) => Strategy::CartEnergy,
        }
    }

    pub fn gains(&self) -> &Gains {
        match self {
            Supervisor::SwingUp(c) => c.gains(),
            Supervisor::CartEnergy(c) => c.gains(),
        }
    }

    /// New gains from now on, keeping the mode.
    pub fn set_gains(&mut self, gains: Gains) -> Result<(), SwingUpError> {
        match self {
            Supervisor::SwingUp(c) => c.set_gains(gains),
            Supervisor::CartEnergy(c) => c.set_gains(gains),
        }
    }

    /// The impulse-momentum supervisor, if that is what runs.
    pub fn swing_up(&self) -> Option<&SwingUp> {
        match self {
            Supervisor::SwingUp(c) => Some(c),
            Supervisor::CartEnergy(_) => None,
        }
    }

    /// Rest-to-rest manoeuvres (none for the baseline).
    pub fn maneuvers(&self) -> &[Maneuver] {
        self.swing_up().map_or(&[], |c| c.maneuvers())
    }

    /// When the energy test was first met: E2 − |ΔE2| ≥ E2T for the
    /// swing-up, the total energy within 1 % of E* for the baseline.
    pub fn t_energy_reached(&self) -> Option<f64> {
        match self {
            Supervisor::SwingUp(c) => c.t_energy_reached(),
            Supervisor::CartEnergy(c) => c.t_energy_reached(),
        }
    }

    /// E2T of the swing-up (the E2 plot's target line); `None` for the
    /// baseline, which aims at the total energy E* instead.
    pub fn e2_target(&self) -> Option<f64> {
        self.swing_up().map(|c| c.e2_target())
    }

    /// Mode switches so far.
    pub fn switch_count(&self) -> u64 {
        match self {
            Supervisor::SwingUp(c) => c.event_count(),
            Supervisor::CartEnergy(c) => c.switch_count(),
        }
    }

    /// What ends the current mode, in words.
    pub fn next_switch(&self) -> &'static str {
        match self {
            Supervisor::SwingUp(c) => c.next_switch(),
            Supervisor::CartEnergy(c) => c.next_switch(),
        }
    }

    fn inner(&self) -> &dyn Controller {
        match self {
            Supervisor::SwingUp(c) => c,
            Supervisor::CartEnergy(c) => c,
        }
    }
}

impl Controller for Supervisor {
    fn output(&self, t: f64, s: &State) -> Output {
        self.inner().output(t, s)
    }

    fn output_given(&self, t: f64, s: &State, plant: &Terms) -> Output {
        self.inner().output_given(t, s, plant)
    }

    fn guards(&self, t: f64, s: &State) -> [f64; MAX_GUARDS] {
        self.inner().guards(t, s)
    }

    fn update(&mut self, t: f64, s: &State) -> bool {
        match self {
            Supervisor::SwingUp(c) => c.update(t, s),
            Supervisor::CartEnergy(c) => c.update(t, s),
        }
    }

    fn mode(&self) -> &'static str {
        self.inner().mode()
    }

    fn failure(&self) -> Option<&str> {
        self.inner().failure()
    }
}
