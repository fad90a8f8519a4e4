//! Controllers behind one small trait: state and time in, `[u1, u2]` and the
//! law that produced them out. A controller with modes also reports a guard
//! whose sign change the integrator locates as an event, and switches its
//! mode only in [`Controller::update`], never inside a step.

mod ekf;
pub mod estimate;
mod event_log;
mod gains;
pub mod hand;
mod kind;
pub mod laws;
pub mod lqr;
mod mode;
mod open_loop;
pub mod predict;
mod raise;
mod realism;
pub mod recorded;
pub mod rig_loop;
#[cfg(test)]
mod rig_tests;
pub mod sampling;
mod supervisor;

// The swing-up methods: each one's file and its entry in [`METHODS`] (the
// app's menu, links, sweeps and basins read the list in this order).
mod cart_energy;
pub mod optimal;
mod swing_up;

/// Every swing-up method ([`ControllerKind::ALL`] reads it).
const METHODS: [&ControllerSpec; 3] = [&swing_up::METHOD, &cart_energy::METHOD, &optimal::METHOD];

pub use cart_energy::{CartEnergy, EnergyMode};
pub use event_log::{EventLog, ModeEvent};
pub use gains::{EnergyTarget, GainError, Gains, FIELDS as GAIN_FIELDS};
pub use kind::{
    ChosenController, ControllerInput, ControllerKind, ControllerSpec, GainGroup, MethodError,
    Prepare, REDESIGN_ROWS,
};
pub use lqr::{Design, Lqr, LqrError, LqrWeights};
pub use mode::{ModeId, ModeSpec, Role};
pub use open_loop::{Constant, Passive};
pub use raise::RaisePlan;
pub use realism::{
    noise_of, Belief, Noise, NoiseSpec, Reading, Realism, RealismError, Realistic,
    FIELDS as REALISM_FIELDS,
};
pub use supervisor::Supervisor;
pub use swing_up::{Maneuver, Mode, SwingUp, ENERGY_CAP};

use crate::model::{State, Terms};

/// One control law, as the file that computes it states it: its name in
/// the CSV's `law` column, and whether it balances upright (how the
/// metrics see a catch).
#[derive(Debug)]
pub struct LawSpec {
    /// The CSV's name.
    pub name: &'static str,
    /// It balances upright: a sample under it counts as caught.
    pub balances: bool,
}

/// The control law behind one sample's inputs (the CSV's `law` column): a
/// pointer to its [`LawSpec`]. The laws every method shares are here; a
/// method's own are its file's (e.g. [`SwingUp::CASE1`]), listed by its
/// [`ControllerSpec::laws`].
#[derive(Clone, Copy)]
pub struct Law(&'static LawSpec);

/// The laws every method may use.
static COMMON_LAWS: [LawSpec; 5] = [
    LawSpec {
        name: "none",
        balances: false,
    },
    LawSpec {
        name: "constant",
        balances: false,
    },
    LawSpec {
        name: "lqr",
        balances: true,
    },
    LawSpec {
        name: "held",
        balances: false,
    },
    LawSpec {
        name: "recorded",
        balances: false,
    },
];

impl Law {
    /// No input.
    pub const NONE: Law = Law(&COMMON_LAWS[0]);
    /// Constant inputs.
    pub const CONSTANT: Law = Law(&COMMON_LAWS[1]);
    /// Linear-quadratic regulator about the upright.
    pub const LQR: Law = Law(&COMMON_LAWS[2]);
    /// A hand holds the pendulum: cart and link 1 held softly, no pumping.
    pub const HELD: Law = Law(&COMMON_LAWS[3]);
    /// Recorded inputs played back (`--inputs FILE`).
    pub const RECORDED: Law = Law(&COMMON_LAWS[4]);

    /// The law `spec` states.
    pub const fn of(spec: &'static LawSpec) -> Self {
        Self(spec)
    }

    /// Every law, so the CSV's `law` column can be read back by name: the
    /// common ones, then each method's own.
    pub fn all() -> impl Iterator<Item = Law> {
        COMMON_LAWS.iter().map(Law).chain(
            ControllerKind::ALL
                .into_iter()
                .chain(ControllerKind::OPEN_LOOP)
                .flat_map(|k| k.spec().laws.iter().map(Law)),
        )
    }

    /// The name written in CSV files.
    pub fn as_str(self) -> &'static str {
        self.0.name
    }

    /// It balances upright.
    pub fn balances(self) -> bool {
        self.0.balances
    }
}

impl PartialEq for Law {
    /// The same table row (one pointer compare), or one name.
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.0, other.0) || self.0.name == other.0.name
    }
}

impl Eq for Law {}

impl std::hash::Hash for Law {
    fn hash<H: std::hash::Hasher>(&self, h: &mut H) {
        self.0.name.hash(h);
    }
}

impl std::fmt::Debug for Law {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.0.name)
    }
}

/// Inputs for one evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output {
    /// Cart force u1 (N) and joint-1 torque u2 (N·m).
    pub u: [f64; 2],
    /// Which law produced `u`: the CSV's `law` column, and how the metrics
    /// see LQR take over.
    pub law: Law,
}

/// What a sampled controller is told about its rig when it is built: the
/// rig-ready rows of the realism table (docs/rig.md). The default is the
/// paper's controller: nothing changes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RigDesign {
    /// How the balancing LQR is designed: for the sampled plant, with
    /// integral action on the cart position.
    pub lqr: Design,
    /// Fraction of the believed cart friction (b0·ẋ + c0·tanh(ẋ/V_C))
    /// fed forward while LQR balances; the LQR is then designed with the
    /// rest of it only.
    pub friction_ff: Option<f64>,
    /// The cart force's limit (N): the integrator does not wind up against it.
    pub u1_max: Option<f64>,
    /// The balance point's offset (rad): link 1 this far past the vertical
    /// (θ1 = π/2 + edge) and link 2 upright (θ2 = −edge); 0: the upright.
    pub edge: f64,
}

/// How many guard functions a controller may report; [`Realistic`] uses
/// the last slot for the rail's end.
pub const MAX_GUARDS: usize = 5;

/// A feedback law, evaluated at every integrator stage.
pub trait Controller {
    /// Inputs in the current mode. Pure: called many times per step.
    fn output(&self, t: f64, s: &State) -> Output;

    /// As [`Controller::output`], given the plant's [`Terms`] at `s`: a
    /// controller whose model is the plant's may use them instead of
    /// computing its own (the simulation calls this at every stage).
    fn output_given(&self, t: f64, s: &State, _plant: &Terms) -> Output {
        self.output(t, s)
    }

    /// Scalars whose sign changes end the current mode; the simulation
    /// locates the earliest root in a step and then calls
    /// [`Controller::update`]. Unused slots stay at 1. Default: none.
    fn guards(&self, _t: f64, _s: &State) -> [f64; MAX_GUARDS] {
        [1.0; MAX_GUARDS]
    }

    /// Called once by the simulation before the first step, at the
    /// initial instant: a sampled controller takes its first sample here.
    fn start(&mut self, _t: f64, _s: &State) {}

    /// The next instant at which the inputs change discontinuously (a
    /// sample, a delayed command taking effect): the simulation ends its
    /// steps there and restarts the solver. Default: never.
    fn breakpoint(&self) -> f64 {
        f64::INFINITY
    }

    /// Called after each accepted step and at each located event: switches
    /// the mode if due. Returns true if the mode changed (or, sampled, the
    /// inputs did), so the integrator restarts on the new right-hand side.
    fn update(&mut self, _t: f64, _s: &State) -> bool {
        false
    }

    /// The current mode (its name is the CSV's `mode` column).
    fn mode(&self) -> ModeId;

    /// Why the run must stop (e.g. the cart hit the end of the rail).
    fn failure(&self) -> Option<&str> {
        None
    }

    /// Redesigns for the rig (a sampled LQR, integral action, friction
    /// feed-forward), once, before the run. Default: nothing to redesign.
    fn design_for(&mut self, _rig: &RigDesign) -> Result<(), LqrError> {
        Ok(())
    }

    /// The plant model the controller believes, if it has one: what a
    /// predictor steps ([`predict`]). Default: none.
    fn model(&self) -> Option<crate::model::Params> {
        None
    }

    /// Its state estimate's error at `t` against the true state `truth`
    /// (estimate − true), if it runs on an observer: a diagnostic the
    /// simulation records, never an input of the controller. Default: none.
    fn estimate_error(&self, _t: f64, _truth: &State) -> Option<[f64; 6]> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_law_is_its_name() {
        use std::hash::{BuildHasher, RandomState};
        let laws: Vec<Law> = Law::all().collect();
        let h = RandomState::new();
        for (i, a) in laws.iter().enumerate() {
            for b in &laws[..i] {
                assert_ne!(a, b, "{} and {}", a.as_str(), b.as_str());
            }
            // A row of another table with the same name is the same law.
            let twin = Law::of(Box::leak(Box::new(LawSpec {
                name: a.as_str(),
                balances: a.balances(),
            })));
            assert_eq!(*a, twin);
            assert_eq!(h.hash_one(a), h.hash_one(twin));
            assert_eq!(format!("{a:?}"), a.as_str());
        }
        assert_ne!(h.hash_one(Law::LQR), h.hash_one(Law::NONE));
    }

    /// A controller that states only its inputs and mode (the open loops,
    /// the exciter) gets what the simulation reads as "nothing to watch":
    /// every guard slot at 1 (a slot at 0 or −1 would read as a root or a
    /// crossing), no breakpoint, no switch after a step (each would restart
    /// the solver), no failure, no believed model for a predictor, and no
    /// estimate error to record.
    #[test]
    fn the_defaults_ask_nothing_of_the_simulation() {
        struct Bare;
        impl Controller for Bare {
            fn output(&self, _t: f64, _s: &State) -> Output {
                Output {
                    u: [0.5, -0.25],
                    law: Law::CONSTANT,
                }
            }
            fn mode(&self) -> ModeId {
                ModeId::CONSTANT
            }
        }
        let mut c = Bare;
        let s = State::paper_initial();
        let p = crate::model::Params::paper();
        let terms = crate::model::Terms::new(&p, &s);
        assert_eq!(c.output_given(0.3, &s, &terms), c.output(0.3, &s));
        assert_eq!(c.guards(0.3, &s), [1.0; MAX_GUARDS]);
        c.start(0.0, &s);
        assert_eq!(c.breakpoint(), f64::INFINITY);
        assert!(!c.update(0.3, &s));
        assert_eq!(c.failure(), None);
        assert_eq!(c.design_for(&RigDesign::default()), Ok(()));
        assert!(c.model().is_none());
        assert!(c.estimate_error(0.3, &s).is_none());
    }
}
