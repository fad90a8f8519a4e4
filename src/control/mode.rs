//! The mode a controller is in, typed: each method keeps its own mode enum
//! and [`ModeId`] puts them behind one type, so the simulation, the metrics
//! and the UI compare enums. Names exist only for the CSV, JSON and UI.

use super::{EnergyMode, Mode};

/// Any controller's current mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModeId {
    /// The unforced plant (`none`).
    Passive,
    /// Constant inputs (`constant`).
    Constant,
    /// Recorded inputs played back (`inputs`).
    Recorded,
    /// A mode of the impulse-momentum swing-up.
    SwingUp(Mode),
    /// A mode of the cart-energy baseline.
    CartEnergy(EnergyMode),
    /// A swing-up method noticed a hand and yields until it lets go.
    Held,
}

impl ModeId {
    /// Every mode, in the order names are looked up: a name two methods
    /// share (`lqr`) reads as the first.
    pub const ALL: [ModeId; 15] = [
        ModeId::Passive,
        ModeId::Constant,
        ModeId::Recorded,
        ModeId::SwingUp(Mode::Stop),
        ModeId::SwingUp(Mode::Raise),
        ModeId::SwingUp(Mode::Hold),
        ModeId::SwingUp(Mode::PumpCcw),
        ModeId::SwingUp(Mode::PumpCw),
        ModeId::SwingUp(Mode::Remove),
        ModeId::SwingUp(Mode::Brake),
        ModeId::SwingUp(Mode::Final),
        ModeId::SwingUp(Mode::Lqr),
        ModeId::CartEnergy(EnergyMode::Pump),
        ModeId::CartEnergy(EnergyMode::Lqr),
        ModeId::Held,
    ];

    /// The name in the CSV's `mode` column and the JSON's `final_mode`.
    pub fn as_str(self) -> &'static str {
        match self {
            ModeId::Passive => "none",
            ModeId::Constant => "constant",
            ModeId::Recorded => "inputs",
            ModeId::SwingUp(m) => m.as_str(),
            ModeId::CartEnergy(m) => m.as_str(),
            ModeId::Held => "held",
        }
    }

    /// The mode called `name`; `lqr` is the swing-up's (see [`ModeId::ALL`]).
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.as_str() == name)
    }

    /// Link 1 is being braked impulsively (eq. 19's energy loss).
    pub fn is_brake(self) -> bool {
        self == ModeId::SwingUp(Mode::Brake)
    }
}

impl std::fmt::Display for ModeId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back_except_the_shared_lqr() {
        for m in ModeId::ALL {
            let back = ModeId::parse(m.as_str()).unwrap();
            if m != ModeId::CartEnergy(EnergyMode::Lqr) {
                assert_eq!(back, m);
            } else {
                assert_eq!(back, ModeId::SwingUp(Mode::Lqr));
            }
        }
        assert_eq!(ModeId::parse("pump"), None);
    }
}
