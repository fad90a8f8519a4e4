//! The seam between a swing-up method and everything that runs or shows it.
//! A method is one file that implements [`ChosenController`] and states a
//! [`ControllerSpec`] (its id, its modes with their captions and roles, its
//! own laws, its gain rows and rules, the realism rows it refuses, how to
//! build it and what of the build is costly), plus its module and one entry
//! in the list of `control/mod.rs` ([`ControllerKind::ALL`]): the CLI's
//! `--controller`, share links, sweeps, the app's method menu, its gain
//! sliders, the CSV's mode and law names, the views and the hand watch all
//! read the list, and none of them matches on a method's modes.

use super::{Controller, EventLog, Gains, Maneuver, ModeEvent};
use crate::model::{Params, State};

/// What a method is built from.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerInput {
    /// The model the controller believes (the plant's, unless mismatched).
    pub params: Params,
    /// Every gain; a method reads those it lists in [`ControllerSpec::gains`].
    pub gains: Gains,
    /// Where the run starts: a method may start in another mode.
    pub initial: State,
    /// Cart force and joint torque of the `constant` open loop (N, N·m).
    pub inputs: [f64; 2],
    /// The command sequence of the `inputs` open loop.
    pub commands: Option<std::sync::Arc<super::recorded::Commands>>,
    /// What the run makes realistic: a method that plans reads its limits,
    /// rail and sampling (the wrapper applies them whatever it reads).
    pub realism: super::Realism,
}

impl ControllerInput {
    /// The paper's model and default gains from `initial`: no open-loop
    /// inputs, no commands, nothing realistic (the start of most tests and
    /// of a bench's first try).
    pub fn paper(initial: State) -> ControllerInput {
        ControllerInput {
            params: Params::paper(),
            gains: Gains::default(),
            initial,
            inputs: [0.0; 2],
            commands: None,
            realism: super::Realism::default(),
        }
    }
}

/// Why a method could not be built (any method: its gains, its model,
/// its design, what it needs to run).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MethodError {
    /// A gain broke its rule.
    #[error(transparent)]
    Gains(#[from] super::GainError),
    /// The controller's model is not a valid parameter set.
    #[error(transparent)]
    Params(#[from] crate::model::ParamError),
    /// No LQR gain for this model and these weights.
    #[error("LQR design failed: {0}")]
    Lqr(#[from] super::LqrError),
    /// The `inputs` open loop without a command sequence to play.
    #[error("the recorded inputs need a command sequence (--inputs FILE)")]
    NoCommands,
    /// The method found nothing to run (a planner found no trajectory):
    /// why, in one line.
    #[error("{0}")]
    NoSolution(String),
}

/// What the app, the CLI and the metrics ask of a method while it runs.
pub trait ChosenController: Controller + Send + Sync + std::fmt::Debug {
    /// The gains in use.
    fn gains(&self) -> &Gains;
    /// New gains from now on, keeping the mode.
    fn set_gains(&mut self, gains: Gains) -> Result<(), MethodError>;
    /// The E2 the method pumps link 2 to (the E2 plot's target line), if it
    /// aims at one.
    fn e2_target(&self) -> Option<f64> {
        None
    }
    /// The total energy the method pumps the pendulum to (J), if it aims
    /// at one instead of link 2's (the cart-energy baseline's E*).
    fn total_energy_target(&self) -> Option<f64> {
        None
    }
    /// When the method's energy test was first met.
    fn t_energy_reached(&self) -> Option<f64> {
        None
    }
    /// What ends the current mode, in words.
    fn next_switch(&self) -> &'static str;
    /// The mode switches, if the method has modes.
    fn log(&self) -> Option<&EventLog> {
        None
    }
    /// The mode switches kept, oldest first (bounded).
    fn events(&self) -> &[ModeEvent] {
        self.log().map_or(&[], EventLog::events)
    }
    /// Ready for a real-time loop: every log's room taken and every part
    /// it designs lazily designed now, so that no step allocates (the C
    /// ABI's controllers). Default: nothing is allocated while it runs.
    fn realtime(&mut self) {}
    /// Rest-to-rest manoeuvres (impulse-momentum methods only).
    fn maneuvers(&self) -> &[Maneuver] {
        &[]
    }
    /// The k1 of eq. (21) its rest-to-rest manoeuvres of link 1 are made
    /// with, for a method that makes them and ends them by impulsive brakes
    /// (the views that explain eq. (17)–(22) ask this). Default: none.
    fn manoeuvre_gain(&self) -> Option<f64> {
        None
    }
    /// The method itself, for a test or a tool that knows its type.
    fn as_any(&self) -> &dyn std::any::Any;
    /// The noise (σ, m/s and rad/s) on the cart's and link 1's speeds the
    /// sensors read, as their data sheet gives it: rest tests look above
    /// it. Default: no rest tests.
    fn set_speed_noise(&mut self, _sigma: [f64; 2]) {}
    /// Starts over from (t, s), whatever the mode: after a hand let go.
    /// Default: carry on from the current mode.
    fn restart(&mut self, _t: f64, _s: &State) {}
    /// A copy behind a new box (a trait object cannot derive `Clone`).
    fn clone_box(&self) -> Box<dyn ChosenController>;
}

/// A folded group of gain sliders.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GainGroup {
    /// The group's heading.
    pub heading: &'static str,
    /// Open when the panel first shows.
    pub open: bool,
    /// Gain names (rows of the gain table), in slider order.
    pub names: &'static [&'static str],
}

/// A method's identity and how to build it.
#[derive(Debug)]
pub struct ControllerSpec {
    /// The CLI's `--controller` value, the link's `strategy`, the JSON's `controller`.
    pub id: &'static str,
    /// A few words naming it: the app's subtitle over the scene.
    pub title: &'static str,
    /// One line for `--help` and tooltips.
    pub help: &'static str,
    /// Its modes: names, captions, roles (each method's own table).
    pub modes: &'static [super::mode::ModeSpec],
    /// Its own laws, beside the common ones ([`super::Law`]).
    pub laws: &'static [super::LawSpec],
    /// The gains it reads, grouped as the app shows them: the first group
    /// is the method's own, later ones fold inside it (LQR weights, shared
    /// by every method, are shown apart).
    pub gains: &'static [GainGroup],
    /// It pumps link 2 to E2T and reads [`Gains::e2_target`].
    pub aims_at_e2: bool,
    /// The realism rows (their table names, `noise`, `believe`) it does not
    /// honour: a scenario with one of them on is refused by name. A method
    /// that does not redesign for the rig ([`super::Controller::design_for`])
    /// lists `dlqr`, `integral`, `friction_ff`, `balance_edge`.
    pub refuses: &'static [&'static str],
    /// Why it cannot step in a real-time loop (a step may plan for a
    /// second, allocating), if it cannot: the C ABI refuses it by this.
    pub not_realtime: Option<&'static str>,
    /// The costly part of its build, for a method that has one (a planner):
    /// the page runs it on a worker and hands the result back.
    pub prepare: Option<&'static Prepare>,
    /// Its own rules over its gains beyond "finite and positive"
    /// ([`Gains::validate_for`]).
    pub rules: fn(&Gains) -> Result<(), super::GainError>,
    /// Builds the method, or says which gain or parameter is invalid.
    pub build: fn(&ControllerInput) -> Result<Box<dyn ChosenController>, MethodError>,
}

/// The rig-ready rows that redesign a method: what one that does not
/// redesign refuses ([`ControllerSpec::refuses`]).
pub const REDESIGN_ROWS: [&str; 4] = ["dlqr", "integral", "friction_ff", "balance_edge"];

/// Computes a method's costly part for an input, reporting progress.
pub type PrepareFn = fn(&ControllerInput, &mut dyn FnMut(f64)) -> Result<Vec<f64>, MethodError>;

/// A method's costly preparation (a trajectory optimisation), apart from
/// its build so that it can run elsewhere (a web worker) with progress:
/// its result, plain numbers, is kept by the method's file, where
/// [`ControllerSpec::build`] finds it for the same input.
#[derive(Debug)]
pub struct Prepare {
    /// Computes the result for `input`, reporting progress in [0, 1].
    pub run: PrepareFn,
    /// Whether the result for `input` is at hand (build will be quick).
    pub ready: fn(&ControllerInput) -> bool,
    /// Keeps a result computed elsewhere for `input`.
    pub keep: fn(&ControllerInput, Vec<f64>),
}

/// A method, by its spec. Compares by id.
#[derive(Clone, Copy)]
pub struct ControllerKind(&'static ControllerSpec);

impl ControllerKind {
    /// The paper's impulse-momentum swing-up.
    pub const SWING_UP: ControllerKind = ControllerKind(&super::swing_up::METHOD);
    /// The cart-only energy-pumping baseline.
    pub const CART_ENERGY: ControllerKind = ControllerKind(&super::cart_energy::METHOD);
    /// No input (`none`).
    pub const PASSIVE: ControllerKind = ControllerKind(&super::open_loop::PASSIVE);
    /// Constant inputs (`constant`).
    pub const CONSTANT: ControllerKind = ControllerKind(&super::open_loop::CONSTANT);
    /// Recorded inputs played back (`inputs`).
    pub const RECORDED: ControllerKind = ControllerKind(&super::recorded::RECORDED);

    /// Every swing-up method: the app's menu, links, sweeps and basins
    /// (the list in `control/mod.rs`, beside the methods' modules).
    pub const ALL: [ControllerKind; super::METHODS.len()] = {
        let mut all = [Self::SWING_UP; super::METHODS.len()];
        let mut i = 0;
        while i < all.len() {
            all[i] = ControllerKind(super::METHODS[i]);
            i += 1;
        }
        all
    };
    /// The open loops `dipc simulate` also runs.
    pub const OPEN_LOOP: [ControllerKind; 3] = [Self::PASSIVE, Self::CONSTANT, Self::RECORDED];

    /// The method's spec.
    pub fn spec(self) -> &'static ControllerSpec {
        self.0
    }

    /// The method's id (`swing-up`, `cart-energy`, `none`, `constant`, `inputs`).
    pub fn as_str(self) -> &'static str {
        self.0.id
    }

    /// The swing-up method or open loop called `id`.
    pub fn parse(id: &str) -> Option<ControllerKind> {
        Self::ALL
            .into_iter()
            .chain(Self::OPEN_LOOP)
            .find(|s| s.as_str() == id)
    }

    /// Whether this is an open loop (no gains, no energy target).
    pub fn is_open_loop(self) -> bool {
        Self::OPEN_LOOP.contains(&self)
    }

    /// Builds the method for `input`.
    pub fn build(self, input: &ControllerInput) -> Result<Box<dyn ChosenController>, MethodError> {
        (self.0.build)(input)
    }
}

/// Sent by id (`swing-up`, …): what a web worker's message carries.
impl serde::Serialize for ControllerKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> serde::Deserialize<'de> for ControllerKind {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let id = <std::borrow::Cow<'de, str>>::deserialize(d)?;
        ControllerKind::parse(&id)
            .ok_or_else(|| serde::de::Error::custom(format!("no method `{id}`")))
    }
}

impl Default for ControllerKind {
    fn default() -> Self {
        Self::SWING_UP
    }
}

impl PartialEq for ControllerKind {
    fn eq(&self, other: &Self) -> bool {
        self.0.id == other.0.id
    }
}

impl Eq for ControllerKind {}

impl std::hash::Hash for ControllerKind {
    fn hash<H: std::hash::Hasher>(&self, h: &mut H) {
        self.0.id.hash(h);
    }
}

impl std::fmt::Debug for ControllerKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ControllerKind({})", self.0.id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_gain_is_a_gain_and_ids_are_unique() {
        let all: Vec<ControllerKind> = ControllerKind::ALL
            .into_iter()
            .chain(ControllerKind::OPEN_LOOP)
            .collect();
        for (i, s) in all.iter().enumerate() {
            assert_eq!(ControllerKind::parse(s.as_str()), Some(*s));
            assert!(all[..i].iter().all(|o| o.as_str() != s.as_str()));
            for g in s.spec().gains {
                for n in g.names {
                    assert!(Gains::field(n).is_ok(), "{}: {n}", s.as_str());
                }
            }
        }
    }

    /// A method travels by id (a worker's message, a saved scenario), is
    /// hashed and printed by it; an unknown id is refused by name.
    #[test]
    fn a_method_travels_by_its_id() {
        use std::hash::{BuildHasher, RandomState};
        let h = RandomState::new();
        let all: Vec<ControllerKind> = ControllerKind::ALL
            .into_iter()
            .chain(ControllerKind::OPEN_LOOP)
            .collect();
        for (i, k) in all.iter().enumerate() {
            let json = serde_json::to_string(k).unwrap();
            assert_eq!(json, format!("\"{}\"", k.as_str()));
            assert_eq!(serde_json::from_str::<ControllerKind>(&json).unwrap(), *k);
            assert_eq!(format!("{k:?}"), format!("ControllerKind({})", k.as_str()));
            assert!(all[..i].iter().all(|o| h.hash_one(o) != h.hash_one(k)));
        }
        let err = serde_json::from_str::<ControllerKind>("\"pid\"").unwrap_err();
        assert!(err.to_string().contains("no method `pid`"), "{err}");
    }
}
