//! `optimal`: the swing-up found by trajectory optimisation under the
//! scenario's limits, beside the paper's method. From the start state the
//! planner ([`search`]) finds the shortest trajectory of the believed model
//! that ends in the paper's own catch test with the balancing LQR settling
//! from there (|u1| ≤ u1_max, |u2| ≤ u2_max with 10 % left to the
//! feedback, the cart inside 80 % of the rail, ±0.5 m without one),
//! warm-started from the paper method's own run and optimised by
//! box-constrained iLQR ([`ilqr`]); time-varying LQR along it holds the
//! run to the plan ([`track`]), and the balancing LQR takes over at its
//! end. A hand that lets go, or a balance lost, plans again from there
//! (the first trajectory found, not the shortest: it must be quick).
//!
//! The optimisation is the costly part of the build ([`Prepare`]): the page
//! runs it on a worker; its result is kept here, by input, for the build.

#[cfg(test)]
mod fixtures;
mod ilqr;
mod problem;
mod search;
mod track;

use std::sync::{Arc, Mutex};

use super::mode::{ModeSpec, Role};
use super::{
    ChosenController, Controller, ControllerInput, ControllerSpec, EventLog, GainGroup, Gains, Law,
    LawSpec, Lqr, LqrError, MethodError, ModeId, Output, Prepare, RigDesign, MAX_GUARDS,
};
use crate::model::{Params, State};
use problem::{Problem, CATCH};
use track::Tracked;

/// The method's id.
const ID: &str = "optimal";

/// The method's modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanMode {
    /// Following the plan.
    Track,
    /// LQR about the upright.
    Lqr,
}

static MODES: [ModeSpec; 2] = [
    ModeSpec {
        method: ID,
        name: "track",
        caption:
            "trajectory optimisation: the shortest swing-up the planner found under the limits, \
                  held to by time-varying LQR until it ends in the paper's catch test",
        role: Role::Track,
    },
    ModeSpec {
        method: ID,
        name: "lqr",
        caption: super::lqr::CAPTION,
        role: Role::Balance,
    },
];

impl PlanMode {
    /// The mode as every view and the CSV know it.
    pub const fn id(self) -> ModeId {
        ModeId::of(&MODES[self as usize])
    }
}

/// The tracking law: the plan's input and its feedback.
static TRACK_LAW: LawSpec = LawSpec {
    name: "optimal",
    balances: false,
};

/// After a plan from here failed, the next try waits this long (s).
const RETRY: f64 = 1.0;

/// What the plan is found from: the believed model, the gains, the start,
/// the limits and the rail.
#[derive(Clone, Debug, PartialEq)]
struct Key {
    params: Params,
    gains: Gains,
    initial: State,
    limits: [Option<f64>; 2],
    rail: Option<f64>,
}

impl Key {
    fn of(i: &ControllerInput) -> Self {
        Self {
            params: i.params,
            gains: i.gains,
            initial: i.initial,
            limits: [i.realism.u1_max, i.realism.u2_max],
            rail: i.realism.rail_half,
        }
    }
}

/// Plans kept, newest last (the live run, its ghost, a few edits back).
static KEPT: Mutex<Vec<(Key, Arc<Vec<f64>>)>> = Mutex::new(Vec::new());
const KEEP: usize = 8;

fn kept(key: &Key) -> Option<Arc<Vec<f64>>> {
    let kept = KEPT.lock().unwrap_or_else(|e| e.into_inner());
    kept.iter().find(|(k, _)| k == key).map(|(_, v)| v.clone())
}

fn keep(key: Key, plan: Vec<f64>) {
    let mut kept = KEPT.lock().unwrap_or_else(|e| e.into_inner());
    kept.retain(|(k, _)| *k != key);
    if kept.len() >= KEEP {
        kept.remove(0);
    }
    kept.push((key, Arc::new(plan)));
}

fn problem(i: &ControllerInput) -> Result<Problem, MethodError> {
    i.params.validate()?;
    i.gains.validate_for(&METHOD, &i.params)?;
    let lqr = Lqr::design(&i.params, &i.gains.lqr)?;
    let r = &i.realism;
    Ok(Problem::new(
        i.params,
        i.gains,
        [r.u1_max, r.u2_max],
        r.rail_half,
        lqr,
    ))
}

fn plan(i: &ControllerInput, progress: &mut dyn FnMut(f64)) -> Result<Vec<f64>, MethodError> {
    let p = problem(i)?;
    let t =
        search::shortest(&p, &i.initial.to_array(), progress).map_err(MethodError::NoSolution)?;
    Ok(track::encode(&t))
}

static PREPARE: Prepare = Prepare {
    run: |i, progress| {
        let v = plan(i, progress)?;
        keep(Key::of(i), v.clone());
        Ok(v)
    },
    ready: |i| kept(&Key::of(i)).is_some(),
    keep: |i, v| keep(Key::of(i), v),
};

/// The planned swing-up with its tracking and the LQR hand-over.
#[derive(Clone, Debug)]
pub struct Optimal {
    problem: Problem,
    /// The plan being tracked (the last one, once LQR balances).
    plan: Tracked,
    mode: PlanMode,
    events: EventLog,
    /// No plan before this instant (one from here failed).
    retry_at: f64,
    /// The last instant the simulation showed (for the next knot).
    now: f64,
}

impl Optimal {
    /// The plan for `i` (kept, or found now) and its tracking.
    pub fn new(i: &ControllerInput) -> Result<Self, MethodError> {
        let p = problem(i)?;
        let key = Key::of(i);
        let v = match kept(&key) {
            Some(v) => v,
            None => {
                let v = plan(i, &mut |_| {})?;
                keep(key, v.clone());
                Arc::new(v)
            }
        };
        let x0 = i.initial.to_array();
        let traj = track::decode(&p, &x0, &v)
            .ok_or_else(|| MethodError::NoSolution("the kept plan is not a plan".into()))?;
        let plan = Tracked::new(&p, 0.0, traj);
        Ok(Self {
            problem: p,
            plan,
            mode: PlanMode::Track,
            events: EventLog::default(),
            retry_at: f64::NEG_INFINITY,
            now: 0.0,
        })
    }

    fn switch(&mut self, t: f64, to: PlanMode, reason: &'static str) -> bool {
        self.events.keep(t, self.mode.id(), to.id(), reason);
        self.mode = to;
        true
    }

    /// A plan from (t, s), quickly (the first trajectory found); tracks it
    /// if there is one, else balances and tries again [`RETRY`] s later.
    fn replan(&mut self, t: f64, s: &State, reason: &'static str) -> bool {
        if t < self.retry_at {
            return false;
        }
        let x = s.to_array();
        self.retry_at = t + RETRY;
        match search::first(&self.problem, &x) {
            Ok(traj) => {
                self.plan = Tracked::new(&self.problem, t, traj);
                self.switch(t, PlanMode::Track, reason)
            }
            // Balance meanwhile; the next try after RETRY.
            Err(_) => false,
        }
    }

    fn clamp(&self, u: [f64; 2]) -> [f64; 2] {
        let lim = self.problem.u_max.map(|m| m / problem::PLAN_SHARE);
        [u[0].clamp(-lim[0], lim[0]), u[1].clamp(-lim[1], lim[1])]
    }

    /// How far LQR is from its catch region: negative once outside.
    fn lqr_margin(&self, s: &State) -> f64 {
        let e = s.upright_error();
        CATCH - e[2].abs().max(e[4].abs())
    }
}

impl Controller for Optimal {
    fn output(&self, t: f64, s: &State) -> Output {
        match self.mode {
            PlanMode::Track => Output {
                u: self.clamp(self.plan.input(t, s)),
                law: Law::of(&TRACK_LAW),
            },
            PlanMode::Lqr => self.problem.lqr.output(s),
        }
    }

    fn guards(&self, t: f64, s: &State) -> [f64; MAX_GUARDS] {
        let mut g = [1.0; MAX_GUARDS];
        g[0] = match self.mode {
            PlanMode::Track => self.plan.t_end() - t,
            PlanMode::Lqr => self.lqr_margin(s),
        };
        g
    }

    fn start(&mut self, t: f64, _s: &State) {
        self.now = t;
    }

    fn breakpoint(&self) -> f64 {
        match self.mode {
            PlanMode::Track => self.plan.next_knot(self.now),
            PlanMode::Lqr => f64::INFINITY,
        }
    }

    fn update(&mut self, t: f64, s: &State) -> bool {
        self.now = t;
        match self.mode {
            PlanMode::Track if t >= self.plan.t_end() - 1e-12 => {
                if self.problem.catches(&s.to_array()) {
                    return self.switch(t, PlanMode::Lqr, "the plan ends in the catch test: LQR");
                }
                // Off the plan at its end: from here, if a plan is found.
                self.retry_at = f64::NEG_INFINITY;
                self.replan(t, s, "off the plan at its end: plan again from here")
                    || self.switch(
                        t,
                        PlanMode::Lqr,
                        "off the plan at its end, and no plan from here: LQR",
                    )
            }
            PlanMode::Lqr if self.lqr_margin(s) < 0.0 => {
                self.replan(t, s, "left the catch region: plan again from here")
            }
            _ => false,
        }
    }

    fn mode(&self) -> ModeId {
        self.mode.id()
    }

    fn design_for(&mut self, rig: &RigDesign) -> Result<(), LqrError> {
        self.problem.lqr =
            Lqr::design_for(&self.problem.params, &self.problem.gains.lqr, &rig.lqr)?;
        Ok(())
    }
}

/// The planned swing-up in the method list.
pub const METHOD: ControllerSpec = ControllerSpec {
    id: ID,
    modes: &MODES,
    laws: std::slice::from_ref(&TRACK_LAW),
    title: "optimal swing-up (trajectory optimisation)",
    help: "the shortest swing-up under the limits (box-constrained iLQR from the paper's run), tracked by time-varying LQR, with hand-over to the same LQR",
    gains: &[
        GainGroup {
            heading: "Catch test (the paper's)",
            open: true,
            names: &["alpha", "handover_angle", "catch_rail"],
        },
        GainGroup {
            heading: "First guess (the paper's swing-up)",
            open: false,
            names: &["k1", "k2", "k3", "rest_speed", "raise_time", "remove_gain", "remove_margin"],
        },
    ],
    aims_at_e2: true,
    refuses: &[
        "integral",
        "friction_ff",
        "balance_edge",
        "actuator_lag",
        "predict_lag",
        "invert_lag",
    ],
    not_realtime: Some("it plans again mid-run when it is off its plan (up to a second of work, allocating)"),
    prepare: Some(&PREPARE),
    rules: Gains::check_alpha,
    build: |i| Ok(Box::new(Optimal::new(i)?)),
};

impl ChosenController for Optimal {
    fn gains(&self) -> &Gains {
        &self.problem.gains
    }

    fn set_gains(&mut self, gains: Gains) -> Result<(), MethodError> {
        gains.validate_for(&METHOD, &self.problem.params)?;
        let period = self.problem.lqr.period;
        self.problem.lqr = match period {
            Some(t) => Lqr::design_sampled(&self.problem.params, &gains.lqr, t, None)?,
            None => Lqr::design(&self.problem.params, &gains.lqr)?,
        };
        self.problem.e2t = gains.e2_target.value(&self.problem.params);
        self.problem.gains = gains;
        self.plan.redesign(&self.problem);
        Ok(())
    }

    fn e2_target(&self) -> Option<f64> {
        Some(self.problem.e2t)
    }

    fn next_switch(&self) -> &'static str {
        match self.mode {
            PlanMode::Track => "LQR takes over where the plan ends, in the paper's catch test",
            PlanMode::Lqr => "plans again from the current state if it leaves the catch region",
        }
    }

    fn log(&self) -> Option<&EventLog> {
        Some(&self.events)
    }

    fn as_any(&self) -> &dyn std::any::Any {
        self
    }

    /// A hand let go: LQR if the state passes the catch test, else a plan
    /// from here (at most one try per [`RETRY`]: a model far from the
    /// plant can look like a hand again and again).
    fn restart(&mut self, t: f64, s: &State) {
        self.now = t;
        if self.problem.catches(&s.to_array()) {
            if self.mode != PlanMode::Lqr {
                self.switch(t, PlanMode::Lqr, "the hand let go inside the catch test");
            }
        } else if !self.replan(t, s, "the hand let go: plan again from here")
            && self.mode != PlanMode::Lqr
        {
            self.switch(
                t,
                PlanMode::Lqr,
                "the hand let go, and no plan from here: LQR",
            );
        }
    }

    fn clone_box(&self) -> Box<dyn ChosenController> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
#[path = "mod_tests.rs"]
mod tests;
