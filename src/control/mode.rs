//! The mode a controller is in: each method keeps its own mode enum and
//! states each mode's name, caption and role in a table of its own file
//! ([`ModeSpec`]); [`ModeId`] points into it, so the simulation, the
//! metrics and the UI compare modes and ask their role without knowing any
//! method's modes.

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
    /// Following a planned swing-up (a trajectory found beforehand,
    /// tracked by feedback).
    Track,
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
/// One mode of one method, as its method's file states it: the name in
/// the CSV's `mode` column, the caption over the scene, and its role.
#[derive(Debug)]
pub struct ModeSpec {
    /// The method's id (`swing-up`, …; `supervisor` for the hand's mode).
    pub method: &'static str,
    /// The CSV's and the JSON's name (`pump+`, `lqr`, …).
    pub name: &'static str,
    /// What to watch in the mode, in one line.
    pub caption: &'static str,
    /// What the mode does.
    pub role: Role,
}

/// Any controller's current mode: a method's [`ModeSpec`]. Compared by
/// method and name, so the simulation, the metrics and the UI compare
/// modes without knowing any method's.
#[derive(Clone, Copy)]
pub struct ModeId(&'static ModeSpec);

/// The supervisor's own mode: a hand holds the pendulum.
static HELD: ModeSpec = ModeSpec {
    method: "supervisor",
    name: "held",
    caption: super::hand::HELD_CAPTION,
    role: Role::Held,
};

impl ModeId {
    /// A swing-up method noticed a hand and yields until it lets go.
    pub const HELD: ModeId = ModeId(&HELD);
    /// The unforced plant (`none`).
    pub const PASSIVE: ModeId = ModeId(&super::open_loop::PASSIVE_MODE);
    /// Constant inputs (`constant`).
    pub const CONSTANT: ModeId = ModeId(&super::open_loop::CONSTANT_MODE);
    /// Recorded inputs played back (`inputs`).
    pub const RECORDED: ModeId = ModeId(&super::recorded::MODE);

    /// The mode `spec` states.
    pub const fn of(spec: &'static ModeSpec) -> Self {
        Self(spec)
    }

    /// Every mode of every method, in the order names are looked up (the
    /// list of methods, then the hand's): a name two methods share
    /// (`lqr`) reads as the first's.
    pub fn all() -> impl Iterator<Item = ModeId> {
        super::ControllerKind::ALL
            .into_iter()
            .chain(super::ControllerKind::OPEN_LOOP)
            .flat_map(|k| k.spec().modes.iter().map(ModeId))
            .chain([Self::HELD])
    }

    /// The name in the CSV's `mode` column and the JSON's `final_mode`.
    pub fn as_str(self) -> &'static str {
        self.0.name
    }

    /// The id of the method whose mode this is.
    pub fn method(self) -> &'static str {
        self.0.method
    }

    /// The mode called `name`; a shared name (`lqr`) is the first
    /// method's (see [`ModeId::all`]).
    pub fn parse(name: &str) -> Option<Self> {
        Self::all().find(|m| m.as_str() == name)
    }

    /// Link 1 is being braked impulsively (eq. 19's energy loss).
    pub fn is_brake(self) -> bool {
        self.role() == Role::Brake
    }

    /// Its name is another method's mode's too (`lqr`).
    pub fn shared_name(self) -> bool {
        Self::all().any(|m| m != self && m.as_str() == self.as_str())
    }

    /// The mode of `like`'s method with this one's name, if it has one
    /// (else this one): what a shared name means in `like`'s run.
    pub fn of_method(self, like: ModeId) -> ModeId {
        Self::all()
            .find(|m| m.as_str() == self.as_str() && m.method() == like.method())
            .unwrap_or(self)
    }

    /// What the mode does (its method says).
    pub fn role(self) -> Role {
        self.0.role
    }

    /// It balances upright.
    pub fn balances(self) -> bool {
        self.role() == Role::Balance
    }

    /// What to watch in this mode, in one line (its method's words).
    pub fn caption(self) -> &'static str {
        self.0.caption
    }
}

impl PartialEq for ModeId {
    /// The same table row (the usual case: one pointer compare), or
    /// rows of one name in one method's tables.
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.0, other.0)
            || (self.0.method == other.0.method && self.0.name == other.0.name)
    }
}

impl Eq for ModeId {}

impl std::hash::Hash for ModeId {
    fn hash<H: std::hash::Hasher>(&self, h: &mut H) {
        self.0.method.hash(h);
        self.0.name.hash(h);
    }
}

impl std::fmt::Debug for ModeId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.0.method, self.0.name)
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

    use crate::control::{EnergyMode, Mode};

    #[test]
    fn names_read_back_a_shared_name_by_method() {
        for m in ModeId::all() {
            let back = ModeId::parse(m.as_str()).unwrap();
            if m.shared_name() {
                // The first method's mode of that name; its own by method.
                assert_eq!(back, Mode::Lqr.id());
                assert_eq!(back.of_method(m), m);
            } else {
                assert_eq!(back, m);
            }
        }
        assert!(EnergyMode::Lqr.id().shared_name());
        assert_eq!(ModeId::parse("pump"), None);
    }

    /// The questions views ask of a mode, against the CSV names the paper's
    /// modes carry (a contract): the brake alone is a brake, the pumps and
    /// the removal are the manoeuvres, only `lqr` balances; the caption is
    /// the mode's own line.
    #[test]
    fn a_modes_role_answers_the_views() {
        let swing = |name| ModeId::all().find(|m| m.method() == "swing-up" && m.as_str() == name);
        for m in ModeId::all() {
            let name = m.as_str();
            let paper = m.method() == "swing-up";
            assert_eq!(m.is_brake(), paper && name == "brake", "{m:?}");
            let manoeuvre = paper && ["pump+", "pump-", "remove"].contains(&name);
            assert_eq!(m.role().is_manoeuvre(), manoeuvre, "{m:?}");
            assert_eq!(m.balances(), name == "lqr", "{m:?}");
            assert!(
                m.caption().len() > 10 && !m.caption().contains("xyzzy"),
                "{m:?}"
            );
        }
        let brake = swing("brake").unwrap();
        assert!(brake.caption().contains("eq. 17") && brake.caption().contains("eq. 19"));
        assert_eq!(ModeId::HELD.caption(), super::super::hand::HELD_CAPTION);
        assert_ne!(swing("pump+").unwrap().caption(), brake.caption());
    }

    /// A mode is its method and name: a row of another table with both is
    /// the same mode (hashed alike, printed alike); the same name in another
    /// method is not.
    #[test]
    fn a_mode_is_its_method_and_name() {
        use std::hash::{BuildHasher, RandomState};
        let h = RandomState::new();
        let all: Vec<ModeId> = ModeId::all().collect();
        for (i, m) in all.iter().enumerate() {
            let twin = ModeId::of(Box::leak(Box::new(ModeSpec {
                method: m.method(),
                name: m.as_str(),
                caption: "",
                role: Role::OpenLoop,
            })));
            assert_eq!(*m, twin);
            assert_eq!(h.hash_one(m), h.hash_one(twin));
            assert_eq!(format!("{m:?}"), format!("{}/{}", m.method(), m.as_str()));
            assert_eq!(m.to_string(), m.as_str());
            for o in &all[..i] {
                assert_ne!(m, o);
                assert_ne!(h.hash_one(m), h.hash_one(o), "{m:?} {o:?}");
            }
        }
    }
}
