//! The mode a controller is in, typed: each method keeps its own mode enum
//! and [`ModeId`] puts them behind one type, so the simulation, the metrics
//! and the UI compare enums. Names exist only for the CSV, JSON and UI.

use super::{EnergyMode, Mode};

/// What a mode does, in words every view and the hand watch share: they
/// ask the mode's role, never which method's mode it is, so a method's
/// modes are its own file's business.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Role {
    /// No feedback: an open loop's inputs.
    OpenLoop,
    /// Getting ready: raising or holding link 1 before a manoeuvre.
    Prepare,
    /// A rest-to-rest manoeuvre of link 1 that pumps energy into link 2.
    Pump,
    /// A manoeuvre that takes energy out of link 2.
    Removal,
    /// An impulsive brake of link 1 (eq. 17, 19).
    Brake,
    /// Link 2's final swing to the top.
    Final,
    /// Pumping without manoeuvres (the cart-energy baseline).
    Pumping,
    /// Balancing upright (a catch).
    Balance,
    /// Braking where it is to catch again after losing the balance.
    Recatch,
    /// A hand holds the pendulum; the method yields.
    Held,
}

impl Role {
    /// A rest-to-rest manoeuvre of link 1: a pump or a removal.
    pub fn is_manoeuvre(self) -> bool {
        matches!(self, Role::Pump | Role::Removal)
    }
}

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
        self.role() == Role::Brake
    }

    /// Its name is another method's mode's too (`lqr`).
    pub fn shared_name(self) -> bool {
        Self::ALL
            .iter()
            .any(|m| *m != self && m.as_str() == self.as_str())
    }

    /// The mode of `like`'s method with this one's name, if it has one
    /// (else this one): what a shared name means in `like`'s run.
    pub fn of_method(self, like: ModeId) -> ModeId {
        Self::ALL
            .into_iter()
            .find(|m| m.as_str() == self.as_str() && m.same_method(like))
            .unwrap_or(self)
    }

    /// Whether both modes are one method's.
    fn same_method(self, other: ModeId) -> bool {
        std::mem::discriminant(&self) == std::mem::discriminant(&other)
    }

    /// What the mode does (its method says).
    pub fn role(self) -> Role {
        match self {
            ModeId::Passive | ModeId::Constant | ModeId::Recorded => Role::OpenLoop,
            ModeId::SwingUp(m) => m.role(),
            ModeId::CartEnergy(m) => m.role(),
            ModeId::Held => Role::Held,
        }
    }

    /// It balances upright.
    pub fn balances(self) -> bool {
        self.role() == Role::Balance
    }

    /// What to watch in this mode, in one line (its method's words).
    pub fn caption(self) -> &'static str {
        match self {
            ModeId::Passive => super::open_loop::PASSIVE_CAPTION,
            ModeId::Constant => super::open_loop::CONSTANT_CAPTION,
            ModeId::Recorded => super::recorded::CAPTION,
            ModeId::SwingUp(m) => m.caption(),
            ModeId::CartEnergy(m) => m.caption(),
            ModeId::Held => super::hand::HELD_CAPTION,
        }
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
