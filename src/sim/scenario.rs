//! A whole run in one value: plant, method and gains, realism, initial
//! state, horizon and solver options. The CLI parses its flags into one,
//! the sweep and the basin vary one, the app edits a copy, and links and
//! exports serialize one. It is validated once, with errors that name the
//! field, and builds the [`Simulation`].

use crate::control::recorded::Commands;
use crate::control::rig_loop::Firmware;
use crate::control::{
    ControllerInput, ControllerKind, EnergyTarget, GainError, Gains, MethodError, Realism,
    RealismError, Realistic, Supervisor, REALISM_FIELDS,
};
use crate::model::{ParamError, Params, State, STATE_FIELDS};

use super::{Perturbation, SimError, Simulation};
use crate::solver::{Options, SolveError};

/// A scenario's simulation: any method, seen through its realism.
pub type Run = Simulation<Realistic<Supervisor>>;

/// Everything one run needs.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Scenario {
    /// Which method drives the plant.
    pub controller: ControllerKind,
    /// The plant.
    pub params: Params,
    /// Every method's gains (each reads its own).
    pub gains: Gains,
    /// Saturation, rail, noise and model mismatch.
    pub realism: Realism,
    /// The state at t = 0.
    pub initial: State,
    /// Cart force and joint torque of the `constant` open loop (N, N·m).
    pub inputs: [f64; 2],
    /// The command sequence the `inputs` open loop plays (`--inputs FILE`).
    #[serde(default)]
    pub commands: Option<std::sync::Arc<Commands>>,
    /// The horizon (s).
    pub t_end: f64,
    /// The adaptive solver's tolerances and limits.
    pub solver: Options,
    /// Grid spacing (s) of the "sampled" input peaks in the metrics.
    pub peak_dt: f64,
    /// What a hand (or a test) does to the plant: pushes, drags, holds.
    /// The controller is not told.
    pub perturbations: Vec<Perturbation>,
}

/// The paper's horizon (s): every preset's, and the CLI's default `--t-end`.
pub const PAPER_T_END: f64 = 6.0;

/// The starting points offered by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Preset {
    /// Section VI: the paper's parameters, gains and eq. (34) start.
    Paper,
    /// As `Paper`, pumping to the printed E2T = 0.615087 J.
    PaperPrintedE2t,
    /// Both links hanging at rest: the full algorithm from the bottom.
    Hanging,
    /// The bench of issue 25 (1 kHz, 4096-count joint encoders, a
    /// 2.3e-5 m cart encoder, 1 ms delay, 1 N + 2 N·s/m cart friction,
    /// 100 N / 20 N·m) with the rig-ready controller on (docs/rig.md).
    Rig,
    /// The paper's pendulum with the rig-ready controller sampled at the
    /// scorecard's 5 kHz (delay prediction) and gains tuned for the
    /// scorecard (`dipc tune --objective robustness`, docs/rig.md §6).
    Robust,
}

impl Preset {
    /// Every preset, in menu order.
    pub const ALL: [Preset; 5] = [
        Preset::Paper,
        Preset::PaperPrintedE2t,
        Preset::Hanging,
        Preset::Rig,
        Preset::Robust,
    ];

    /// The CLI's `--preset` value.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::PaperPrintedE2t => "paper-printed-e2t",
            Preset::Hanging => "hanging",
            Preset::Rig => "rig",
            Preset::Robust => "robust",
        }
    }

    /// The app's button.
    pub fn label(self) -> &'static str {
        match self {
            Preset::Paper => "Paper (Section VI)",
            Preset::PaperPrintedE2t => "Paper, printed E2T",
            Preset::Hanging => "Hanging at rest",
            Preset::Rig => "Bench rig, rig-ready controller",
            Preset::Robust => "Paper plant, tuned for the scorecard",
        }
    }

    /// One line for `--help`.
    pub fn help(self) -> &'static str {
        match self {
            Preset::Paper => "Section VI: the paper's parameters, gains and eq. (34) start",
            Preset::PaperPrintedE2t => "as `paper`, aiming at the printed E2T = 0.615087 J",
            Preset::Hanging => "the paper's pendulum with both links hanging at rest: runs step 2",
            Preset::Rig => "1 kHz, 4096-count encoders, 1 ms delay, cart friction, 100 N / 20 N·m, with the rig-ready controller (docs/rig.md)",
            Preset::Robust => "the paper's pendulum, sampled at 5 kHz with 2 ms delay prediction and gains tuned for the robustness scorecard (docs/rig.md)",
        }
    }

    /// The preset called `name`.
    pub fn parse(name: &str) -> Option<Preset> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }

    /// Its scenario: the swing-up over 6 s with the default solver; no
    /// realism but for the rig-ready presets' (`rig`, `robust`).
    pub fn scenario(self) -> Scenario {
        let mut gains = Gains::default();
        if self == Preset::PaperPrintedE2t {
            gains.e2_target = EnergyTarget::Printed;
        }
        let initial = match self {
            Preset::Paper | Preset::PaperPrintedE2t | Preset::Rig | Preset::Robust => {
                State::paper_initial()
            }
            Preset::Hanging => State::hanging(),
        };
        if self == Preset::Rig {
            return rig_scenario(gains);
        }
        if self == Preset::Robust {
            // k2, k3 found by `dipc tune --objective robustness --control-rate
            // 5000 --predict-delay 0.002 --gain k3=595 --budget 48`; then a
            // scan of the scorecard over R and the hand-over angle: a cart
            // force weighted a tenth holds the 8 N·s push, a hand-over at
            // 0.25 rad catches under sensor noise (docs/rig.md §6).
            (gains.k2, gains.k3) = (1.235274050605642, 595.0000000000002);
            gains.lqr.r[0] = 0.1;
            // Measured with link 1's rate weighted 1 (the default before
            // issue 37 raised it to 10): docs/rig.md's figures hold.
            gains.lqr.q[3] = 1.0;
            gains.handover_angle = 0.25;
        }
        let realism = match self {
            Preset::Robust => Realism {
                control_rate: Some(5000.0),
                predict_delay: Some(2e-3),
                ..Realism::default()
            },
            _ => Realism::default(),
        };
        Scenario {
            controller: ControllerKind::SWING_UP,
            params: Params::paper(),
            gains,
            realism,
            initial,
            inputs: [0.0; 2],
            commands: None,
            t_end: PAPER_T_END,
            solver: Options::default(),
            peak_dt: 0.01,
            perturbations: Vec::new(),
        }
    }
}

/// The `rig` preset: the bench of issue 25 and the rig-ready controller
/// (docs/rig.md, where each value is explained and measured).
fn rig_scenario(mut gains: Gains) -> Scenario {
    let mut params = Params::paper();
    (params.c0, params.b0) = (1.0, 2.0);
    // A quantised rest test and a brake the observer's noise does not
    // excite (docs/rig.md §5).
    gains.rest_speed = 0.05;
    gains.k3 = 300.0;
    // A joint torque a hundred times as expensive: LQR's moves back from a
    // count's error are slow enough to stay inside the 1e-2 box (§5).
    gains.lqr.r[1] = 100.0;
    // Measured with link 1's rate weighted 1 (the default before issue 37
    // raised it to 10); this preset balances through a held tip 2 as it is.
    gains.lqr.q[3] = 1.0;
    let mut realism = Realism {
        control_rate: Some(1000.0),
        enc_counts: Some(4096.0),
        enc_cart: Some(2.3e-5),
        delay: Some(1e-3),
        u1_max: Some(100.0),
        u2_max: Some(20.0),
        dlqr: Some(1.0),
        integral: Some(1e5),
        friction_ff: Some(0.6),
        predict_delay: Some(1e-3),
        estimator: Some(1e-4),
        ekf: Some(1.0),
        balance_edge: Some(1.0),
        ..Realism::default()
    };
    // The bench identification: the friction as it is.
    for (f, b) in crate::model::PARAM_FIELDS
        .iter()
        .zip(realism.believe.iter_mut())
    {
        match f.name {
            "c0" => *b = crate::control::Belief::Value(1.0),
            "b0" => *b = crate::control::Belief::Value(2.0),
            _ => {}
        }
    }
    Scenario {
        params,
        gains,
        realism,
        ..Preset::Paper.scenario()
    }
}

/// Why a scenario cannot run, naming the field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// A name that is no parameter, gain or initial-state component.
    #[error("`{0}` is neither a gain nor a parameter, nor a realism knob, nor an initial-state component ({states})", states = State::NAMES.join(", "))]
    Unknown(String),
    /// A plant parameter.
    #[error(transparent)]
    Params(#[from] ParamError),
    /// A gain.
    #[error(transparent)]
    Gains(#[from] GainError),
    /// A limit, the rail or the noise.
    #[error(transparent)]
    Realism(#[from] RealismError),
    /// The model the controller believes.
    #[error("believed model: {0}")]
    Believed(ParamError),
    /// An initial-state component.
    #[error("{field} must be a finite number, got {value}")]
    Initial {
        /// The component's sweep name (`x0`, …).
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A constant input.
    #[error("{field} must be a finite number, got {value}")]
    Input {
        /// `u1` or `u2`.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// The horizon or the peak grid.
    #[error("{field} must be positive, got {value}")]
    NotPositive {
        /// `t_end` or `peak_dt`.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// The solver options.
    #[error(transparent)]
    Solver(#[from] SolveError),
    /// The method could not be designed (e.g. the LQR).
    #[error(transparent)]
    Controller(MethodError),
    /// A perturbation that cannot run, as `--KIND VALUE: reason`.
    #[error("{0}")]
    Perturbation(String),
    /// A rig's controller is sampled (the C ABI's).
    #[error("a rig's controller is sampled: switch on the control rate (`control_rate`, Hz)")]
    NotSampled,
    /// A method that cannot step in a real-time loop (the C ABI's).
    #[error("{method} cannot run in a real-time loop: {why}")]
    NotRealtime {
        /// The method's id.
        method: &'static str,
        /// Why, in its own words.
        why: &'static str,
    },
    /// A realism row the method does not honour.
    #[error("{method} does not honour the realism row `{row}` (remove it, or choose a method that does: {others})", others = honouring(row))]
    NotHonoured {
        /// The method's id.
        method: &'static str,
        /// The row it refuses.
        row: &'static str,
    },
}

/// The methods that honour the realism row `row`, for a refusal's words.
fn honouring(row: &str) -> String {
    let ids: Vec<&str> = ControllerKind::ALL
        .iter()
        .filter(|k| !k.spec().refuses.contains(&row))
        .map(|k| k.as_str())
        .collect();
    ids.join(", ")
}

impl ScenarioError {
    /// The field the error is about, by its table name (`m1`, `k3`,
    /// `u1_max`, `th2_0`, `t_end`, …); `perturbations` for a perturbation,
    /// `solver` for the solver's options, `believe` for the believed
    /// model; `None` where no one field is to
    /// blame (an unknown name, the mass matrix, the LQR's design). The app
    /// puts a reason under the control it is about by this, not by its text.
    pub fn field(&self) -> Option<&'static str> {
        match self {
            ScenarioError::Unknown(_)
            | ScenarioError::Controller(_)
            | ScenarioError::NotRealtime { .. } => None,
            ScenarioError::NotSampled => Some("control_rate"),
            ScenarioError::Params(p) => p.field(),
            // The mismatch, not the plant's row, makes the believed model bad.
            ScenarioError::Believed(_) => Some("believe"),
            ScenarioError::Gains(g) => g.field(),
            ScenarioError::Realism(r) => Some(r.field()),
            ScenarioError::Initial { field, .. }
            | ScenarioError::Input { field, .. }
            | ScenarioError::NotPositive { field, .. } => Some(field),
            ScenarioError::Solver(_) => Some("solver"),
            ScenarioError::Perturbation(_) => Some("perturbations"),
            ScenarioError::NotHonoured { row, .. } => Some(row),
        }
    }
}

impl Default for Scenario {
    fn default() -> Self {
        Preset::Paper.scenario()
    }
}

impl Scenario {
    /// The parameter, gain, realism knob (NaN while off) or initial-state
    /// component called `name`.
    pub fn get(&self, name: &str) -> Result<f64, ScenarioError> {
        if let Some(f) = STATE_FIELDS.iter().find(|f| f.name == name) {
            return Ok((f.get)(&self.initial));
        }
        if let Some(f) = REALISM_FIELDS.iter().find(|f| f.name == name) {
            return Ok((f.get)(&self.realism));
        }
        self.gains
            .get(name)
            .or_else(|_| self.params.get(name).map_err(|_| ()))
            .map_err(|()| ScenarioError::Unknown(name.to_owned()))
    }

    /// Sets the parameter, gain, realism knob (switching it on) or
    /// initial-state component `name` (a sweep axis); validate afterwards.
    pub fn set(&mut self, name: &str, v: f64) -> Result<(), ScenarioError> {
        if let Some(f) = STATE_FIELDS.iter().find(|f| f.name == name) {
            (f.set)(&mut self.initial, v);
            return Ok(());
        }
        if let Some(f) = REALISM_FIELDS.iter().find(|f| f.name == name) {
            (f.set)(&mut self.realism, v);
            return Ok(());
        }
        if self.gains.set(name, v).is_ok() || self.params.set(name, v).is_ok() {
            return Ok(());
        }
        Err(ScenarioError::Unknown(name.to_owned()))
    }

    /// Checks every field except the method's own design (see
    /// [`Scenario::build`]); the first rule broken is returned.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.params.validate()?;
        for (f, value) in STATE_FIELDS.iter().zip(self.initial.to_array()) {
            if !value.is_finite() {
                return Err(ScenarioError::Initial {
                    field: f.name,
                    value,
                });
            }
        }
        for (field, value) in [("u1", self.inputs[0]), ("u2", self.inputs[1])] {
            if !value.is_finite() {
                return Err(ScenarioError::Input { field, value });
            }
        }
        for (field, value) in [("t_end", self.t_end), ("peak_dt", self.peak_dt)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ScenarioError::NotPositive { field, value });
            }
        }
        self.solver.validate()?;
        for p in &self.perturbations {
            let (kind, value) = p.to_string().split_once(' ').map_or_else(
                || (String::new(), String::new()),
                |(k, v)| (k.to_owned(), v.to_owned()),
            );
            p.validate()
                .map_err(|why| ScenarioError::Perturbation(format!("--{kind} {value}: {why}")))?;
        }
        self.realism.validate()?;
        // A method names the rows it does not honour; an open loop has no
        // controller to redesign and refuses none (the rig preset's
        // excitation plays with them on).
        let spec = self.controller.spec();
        if let Some(row) = self.realism.rows_on().find(|r| spec.refuses.contains(r)) {
            return Err(ScenarioError::NotHonoured {
                method: spec.id,
                row,
            });
        }
        if !self.controller.is_open_loop() {
            self.gains
                .validate_for(self.controller.spec(), &self.params)?;
        }
        self.realism
            .believed(&self.params)
            .validate()
            .map_err(ScenarioError::Believed)
    }

    /// What the method is built from: the believed model, the gains, the
    /// start, the inputs and the realism (a costly method's
    /// [`crate::control::Prepare`] takes the same).
    pub fn controller_input(&self) -> ControllerInput {
        ControllerInput {
            params: self.realism.believed(&self.params),
            gains: self.gains,
            initial: self.initial,
            inputs: self.inputs,
            commands: self.commands.clone(),
            realism: self.realism,
        }
    }

    /// Whether building this scenario would run its method's costly part
    /// ([`crate::control::Prepare`]) here: it is valid, its method has
    /// one, and its result is not kept.
    pub fn costly(&self) -> bool {
        let Some(prepare) = self.controller.spec().prepare else {
            return false;
        };
        self.validate().is_ok() && !(prepare.ready)(&self.controller_input())
    }

    /// Checks that the scenario can run, as its build would, without
    /// running a costly part here: a link's or a file's check must not
    /// plan a swing-up for seconds (the page plans on a worker).
    pub fn check(&self) -> Result<(), ScenarioError> {
        if self.costly() {
            self.validate()
        } else {
            self.supervisor().map(drop)
        }
    }

    /// The method, built on the believed model.
    pub fn supervisor(&self) -> Result<Supervisor, ScenarioError> {
        self.validate()?;
        let input = self.controller_input();
        let mut sup = Supervisor::new(self.controller, &input).map_err(|e| match e {
            MethodError::Params(p) => ScenarioError::Believed(p),
            MethodError::Gains(g) => ScenarioError::Gains(g),
            other => ScenarioError::Controller(other),
        })?;
        let r = &self.realism;
        let v = r
            .noise
            .map_or([0.0; 3], |n| [n.sigma[1], n.sigma[3], n.sigma[5]]);
        let inputs = [r.u1_noise.unwrap_or(0.0), r.u2_noise.unwrap_or(0.0)];
        let floor = crate::control::hand::noise_floor(&input.params, inputs, v);
        let settle = r.rig().map_or(0.0, |rig| rig.settle());
        sup.set_rig(
            [r.u1_max, r.u2_max],
            r.control_rate.is_some(),
            floor,
            [v[0], v[1]],
            settle,
        );
        Ok(sup)
    }

    /// The controller alone, as a rig runs it (the C ABI's): the method
    /// and its sampled loop built as [`Scenario::build`] builds them,
    /// ready for real time. Refuses a scenario that is not sampled and a
    /// method that cannot step in real time.
    pub fn firmware(&self) -> Result<Firmware, ScenarioError> {
        let spec = self.controller.spec();
        if let Some(why) = spec.not_realtime {
            return Err(ScenarioError::NotRealtime {
                method: spec.id,
                why,
            });
        }
        Firmware::new(self.supervisor()?, &self.realism)?.ok_or(ScenarioError::NotSampled)
    }

    /// The simulation at t = 0, ready to run to [`Scenario::t_end`].
    pub fn build(&self) -> Result<Run, ScenarioError> {
        self.build_recording(false)
    }

    /// As [`Scenario::build`]; with `record`, the controller keeps what a
    /// rig logs at every sample from the first ([`Realistic::readings`]).
    pub fn build_recording(&self, record: bool) -> Result<Run, ScenarioError> {
        let mut c = Realistic::new(self.supervisor()?, self.realism)?;
        if record {
            c.record_readings();
        }
        Simulation::with_perturbations(
            self.params,
            c,
            self.initial,
            self.solver,
            self.perturbations.clone(),
        )
        .map_err(|e| match e {
            SimError::Params(p) => ScenarioError::Params(p),
            SimError::Solver(s) => ScenarioError::Solver(s),
            // validate() has checked the state: nothing else can fail here.
            other => unreachable!("a validated scenario failed to start: {other}"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_found_by_name_and_are_what_their_help_says() {
        for (i, p) in Preset::ALL.into_iter().enumerate() {
            assert_eq!(Preset::parse(p.name()), Some(p));
            for o in &Preset::ALL[..i] {
                assert!(o.name() != p.name() && o.label() != p.label() && o.help() != p.help());
            }
            let scn = p.scenario();
            let printed = p == Preset::PaperPrintedE2t;
            assert_eq!(
                scn.gains.e2_target == EnergyTarget::Printed,
                printed,
                "{p:?}"
            );
            let hanging = p == Preset::Hanging;
            assert_eq!(scn.initial == State::hanging(), hanging, "{p:?}");
            assert_eq!(scn.initial == State::paper_initial(), !hanging, "{p:?}");
            scn.validate().unwrap();
        }
        assert_eq!(Preset::parse("Paper"), None);
        // The CLI's --preset values (a contract: scripts name them).
        let names = Preset::ALL.map(Preset::name);
        assert_eq!(
            names,
            ["paper", "paper-printed-e2t", "hanging", "rig", "robust"]
        );
        let paper = Preset::Paper.scenario();
        assert!(paper.realism == Realism::default() && paper.gains == Gains::default());
        // "gains tuned for the robustness scorecard"
        assert_ne!(Preset::Robust.scenario().gains, Gains::default());
        // "sampled at 5 kHz with 2 ms delay prediction"
        let r = Preset::Robust.scenario().realism;
        assert_eq!(
            (r.control_rate, r.predict_delay),
            (Some(5000.0), Some(2e-3))
        );
        // "1 kHz, 4096-count encoders, 1 ms delay, cart friction, 100 N /
        // 20 N·m" and a 2.3e-5 m cart encoder
        let rig = Preset::Rig.scenario();
        let r = rig.realism;
        assert_eq!(
            (r.control_rate, r.enc_counts, r.delay),
            (Some(1000.0), Some(4096.0), Some(1e-3))
        );
        assert_eq!(
            (r.u1_max, r.u2_max, r.enc_cart),
            (Some(100.0), Some(20.0), Some(2.3e-5))
        );
        assert!(rig.params.c0 > 0.0 && rig.params.b0 > 0.0);
        // "with the rig-ready controller on (docs/rig.md)"
        let rig_ready = [
            r.dlqr,
            r.integral,
            r.friction_ff,
            r.predict_delay,
            r.estimator,
            r.ekf,
            r.balance_edge,
        ];
        assert!(rig_ready.iter().all(Option::is_some));
    }

    #[test]
    fn a_method_refuses_the_rows_it_lists_by_name() {
        let mut scn = Preset::Rig.scenario();
        scn.controller = ControllerKind::CART_ENERGY;
        let e = scn.validate().unwrap_err();
        assert_eq!(e.field(), Some("dlqr"));
        assert!(
            e.to_string()
                .contains("choose a method that does: swing-up"),
            "{e}"
        );
        for row in crate::control::REDESIGN_ROWS {
            assert!(scn.realism.clear(row));
        }
        scn.validate().unwrap();
        Preset::Rig.scenario().validate().unwrap();
    }

    #[test]
    fn gains_are_checked_for_a_method_and_not_for_an_open_loop() {
        let mut scn = Preset::Paper.scenario();
        scn.gains.k1 = -1.0;
        assert_eq!(scn.validate().unwrap_err().field(), Some("k1"));
        scn.gains.lqr.r[0] = 0.0;
        scn.controller = ControllerKind::PASSIVE;
        scn.validate().unwrap();
        // Nothing costly to build: no method of the paper's has a planner.
        assert!(!Preset::Paper.scenario().costly());
    }

    #[test]
    fn a_planner_is_costly_to_build_when_valid_and_nothing_is_kept() {
        let planner = ControllerKind::ALL
            .into_iter()
            .find(|k| k.spec().prepare.is_some());
        let mut scn = Preset::Paper.scenario();
        scn.controller = planner.expect("a method with a costly part");
        // A start no other test plans from (the plans are kept per input).
        scn.initial.x = 0.0123456789;
        assert!(scn.costly());
        scn.gains.k1 = -1.0;
        assert!(!scn.costly(), "invalid: nothing to plan");
        assert_eq!(scn.check().unwrap_err().field(), Some("k1"));
        let mut paper = Preset::Paper.scenario();
        paper.check().unwrap();
        paper.params.m1 = -1.0;
        assert_eq!(paper.check().unwrap_err().field(), Some("m1"));
    }

    #[test]
    fn errors_name_the_field() {
        let cases: [(&str, f64, &str); 5] = [
            ("m1", -1.0, "m1 must be positive"),
            ("k3", 0.0, "k3 must be positive"),
            ("th2_0", f64::NAN, "th2_0 must be a finite number"),
            ("alpha", 2.0, "alpha must lie in"),
            ("q_x", -1.0, "q_x must be positive"),
        ];
        for (name, v, msg) in cases {
            let mut s = Scenario::default();
            s.set(name, v).unwrap();
            let e = s.build().err().unwrap();
            assert_eq!(e.field(), Some(name), "{e}");
            assert!(e.to_string().starts_with(msg), "{name}={v}: {e}");
        }
        let mut s = Scenario::default();
        s.set("delay", 1e-3).unwrap();
        assert_eq!(s.validate().unwrap_err().field(), Some("delay"));
        s = Scenario::default();
        s.params.d1 = 0.5;
        assert_eq!(s.validate().unwrap_err().field(), Some("d1"));
        let mut s = Scenario {
            t_end: 0.0,
            ..Scenario::default()
        };
        assert!(s.validate().unwrap_err().to_string().starts_with("t_end"));
        assert!(matches!(
            s.set("k9", 1.0),
            Err(ScenarioError::Unknown(n)) if n == "k9"
        ));
    }

    #[test]
    fn a_believed_model_is_checked_as_a_model() {
        let mut s = Scenario::default();
        s.realism.believe[2] = crate::control::Belief::Scale(-1.0);
        let e = s.build().err().unwrap().to_string();
        assert!(e.starts_with("believed model: m2 must be positive"), "{e}");
    }

    #[test]
    fn get_reads_what_set_wrote_for_every_kind_of_name() {
        let mut s = Scenario::default();
        for (name, v) in [("m2", 0.12), ("k1", 1.5), ("th1dot0", 2.0), ("q_th2", 7.0)] {
            s.set(name, v).unwrap();
            assert_eq!(s.get(name).unwrap(), v);
        }
        assert!(s.get("xdot0").is_ok() && s.get("speed").is_err());
    }
}
