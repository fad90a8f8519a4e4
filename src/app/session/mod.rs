//! What the user is running, apart from how it is laid out: the edited and
//! the simulated scenario, the live run and its ghost (or an imported
//! recording), playback, the timeline's scrub and lesson mode. What the
//! user does to the pendulum (Push, drags) is part of the running
//! scenario: its perturbations are the simulation's own list, so a link,
//! an export or Reset replays them. Every panel reads and changes the run
//! through this type, so none needs another panel's state. It is the
//! app's model: it draws nothing and knows no page or file.

use crate::model::kinematics::Body;
use crate::sim::{share, Trace};

use crate::app::pool::Pool;
use crate::app::scenario::Scenario;
use instant::{Scrub, Shown};
use live::Live;
use marks::Mark;

pub mod failure;
mod guide;
mod imported;
pub mod instant;
mod lesson;
pub mod live;
pub mod marks;
mod pace;
mod perturb;
pub use perturb::PUSH_RANGE;
pub mod plan;
mod playback;
mod restart;
pub mod rig;

/// Why the edited scenario is not simulated: the core's reason, the field
/// it names (the control it is shown under) and whether it is the ghost's.
#[derive(Clone, Debug, PartialEq)]
pub struct Invalid {
    /// The reason, as shown (`ghost: …` for the ghost's).
    pub why: String,
    /// The field to blame, by its table name ([`crate::sim::ScenarioError::field`]).
    pub field: Option<&'static str>,
    /// The ghost's scenario, not the edited one.
    pub ghost: bool,
}

impl Invalid {
    fn of(e: &crate::sim::ScenarioError, ghost: bool) -> Self {
        let why = if ghost {
            format!("ghost: {e}")
        } else {
            e.to_string()
        };
        Self {
            why,
            field: e.field(),
            ghost,
        }
    }
}

/// The run being watched and everything that steers it.
pub struct Session {
    /// What the sliders show (may be invalid).
    edit: Scenario,
    /// The scenario being simulated (always valid), with what the user
    /// did to the pendulum so far in its perturbations.
    running: Scenario,
    /// Why `edit` is not simulated, if it is invalid.
    invalid: Option<Invalid>,
    live: Live,
    playing: bool,
    speed: f64,
    pace: pace::Pace,
    /// The caption's latch and the guided pace (every switch on screen).
    guide: guide::Guide,
    /// Guided playback this frame (lesson mode, or the first swing-up).
    guided: bool,
    /// The ghost's scenario (None: off) and the run itself.
    ghost_scn: Option<Scenario>,
    ghost: Option<Live>,
    /// An imported trajectory (or a rig log), replayed as the ghost from
    /// t = 0.
    recorded: Option<Trace>,
    /// The last rig log's fit, and while it is compared the scenario
    /// from before its drop.
    rig: Option<rig::RigFit>,
    /// The scrubbed instant shown instead of the live one (paused).
    scrub: Option<Scrub>,
    /// Lesson mode: pause before each brake and explain it.
    lesson: bool,
    lesson_note: Option<String>,
    /// The Push button's impulse on tip 2 (N·s).
    push_size: f64,
    /// What a share link or an import could not restore (shown until
    /// dismissed).
    notice: Vec<String>,
    /// What the page's address bar last showed as the share link.
    #[cfg(any(target_arch = "wasm32", test))]
    published: Option<share::Shared>,
    /// The plans made off the UI thread for a costly method.
    planner: plan::Planner,
    /// A start waiting for its plans (the run on screen is the last one,
    /// paused), and how far they are.
    waiting: Option<Waiting>,
    /// Wall time (s) the last start waited for its plans.
    planned_in: Option<f64>,
}

/// A start that waits for its method's plan (or its ghost's).
struct Waiting {
    /// The scenario to run from t = 0, and the continues of its link.
    scn: Scenario,
    resumes: Vec<share::Resume>,
    /// Wall clock when the first of the starts it replaced began waiting.
    since: f64,
    /// How far its plans are, as of the last frame.
    progress: f64,
}

/// The address bar's link is written again when the simulated time has
/// gone on this long (s) and nothing else changed.
#[cfg(any(target_arch = "wasm32", test))]
const LINK_HORIZON_STEP: f64 = 1.0;

impl Session {
    /// The screen a share link restores (None: the defaults at `speed`),
    /// playing: its scenario, speed, lesson mode and ghost, both runs
    /// continued where the link's were; what the link could not restore
    /// is the notice. Fails only if that scenario cannot be simulated.
    pub fn new(link: Option<&str>, speed: f64) -> Result<Self, String> {
        let defaults = share::Shared {
            speed,
            ..share::Shared::default()
        };
        let (shared, notice) = match link {
            Some(link) => share::decode(link, defaults),
            None => (defaults, Vec::new()),
        };
        let scn = shared.scenario.clone();
        let planner = plan::Planner::default();
        // A method still to plan starts still: the plan comes from the pool.
        let first = match planner.readiness(&scn) {
            plan::Readiness::Ready => Live::new(&scn),
            _ => Live::new(&plan::still(&scn)),
        };
        let mut session = Self {
            edit: scn.clone(),
            running: scn.clone(),
            invalid: None,
            live: first.map_err(|e| e.to_string())?,
            playing: true,
            speed: shared.speed,
            pace: pace::Pace::default(),
            guide: guide::Guide::default(),
            guided: false,
            ghost_scn: None,
            ghost: None,
            recorded: None,
            rig: None,
            scrub: None,
            lesson: false,
            lesson_note: None,
            push_size: marks::PUSH_J,
            notice: Vec::new(),
            #[cfg(any(target_arch = "wasm32", test))]
            published: None,
            planner,
            waiting: None,
            planned_in: None,
        };
        session.begin(shared);
        session.notice = notice;
        // The address bar shows the link it was opened with until it changes.
        #[cfg(any(target_arch = "wasm32", test))]
        {
            session.published = Some(session.shared());
        }
        Ok(session)
    }

    /// The scenario being simulated.
    pub fn scenario(&self) -> &Scenario {
        &self.running
    }

    /// The scenario the controls show (it may be invalid).
    pub fn edited(&self) -> &Scenario {
        &self.edit
    }

    /// The live run.
    pub fn live(&self) -> &Live {
        &self.live
    }

    /// Whether the run plays (it pauses at a failure, a scrub or a lesson).
    pub fn is_playing(&self) -> bool {
        self.playing
    }

    /// The chosen playback speed.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// The instant on screen (the scrubbed sample or the live state).
    pub fn shown(&self) -> Shown {
        Shown::of(&self.live, self.scrub)
    }

    /// The ghost's instant beside [`Session::shown`], if a ghost runs.
    pub fn ghost_shown(&self) -> Option<Shown> {
        let scrub = self.scrub.map(|s| Scrub::at(s.t));
        self.ghost.as_ref().map(|g| Shown::of(g, scrub))
    }

    /// The ghost's (or the recording's) plant and state at the instant
    /// `shown`, for the scene.
    pub fn ghost_pose(&self, shown: &Shown) -> Option<(crate::model::Params, crate::model::State)> {
        match (&self.ghost, &self.recorded) {
            (Some(g), _) => {
                let s = self.scrub.and_then(|s| g.trace().at_or_before(s.t));
                Some((*g.params(), s.map_or(*g.state(), |s| s.state)))
            }
            (None, Some(rec)) => rec
                .at_or_before(shown.t)
                .map(|s| (self.running.params, s.state)),
            (None, None) => None,
        }
    }

    /// What the plots draw faintly: the ghost's trace, else the recording.
    pub fn ghost_trace(&self) -> Option<&Trace> {
        self.ghost
            .as_ref()
            .map(Live::trace)
            .or(self.recorded.as_ref())
    }

    /// The running scenario's perturbations: the scenario's own and the
    /// user's pushes and drags (a drag still held has no end yet).
    pub fn perturbations(&self) -> &[crate::sim::Perturbation] {
        &self.running.perturbations
    }

    /// The perturbations as the plots mark them, up to the live instant.
    pub fn marks(&self) -> Vec<Mark> {
        marks::marks(&self.running.perturbations, self.live.t())
    }

    /// What the perturbations do now, per acting one: body, its position
    /// (m) and the force on it (N).
    pub fn forces(&self) -> Vec<(Body, [f64; 2], [f64; 2])> {
        self.live.external_forces()
    }

    /// Why the edited scenario is not simulated, if it is invalid.
    pub fn invalid_reason(&self) -> Option<&str> {
        self.invalid.as_ref().map(|i| i.why.as_str())
    }

    /// Why the edited scenario is not simulated, and which field is to blame.
    pub fn invalid(&self) -> Option<&Invalid> {
        self.invalid.as_ref()
    }

    /// The ghost run, if one is on.
    pub fn ghost(&self) -> Option<&Live> {
        self.ghost.as_ref()
    }

    /// What a link or an export carries: the running scenario with the
    /// gains it started with and, as its horizon, the time the simulation
    /// has reached (the end of its last step, within a step of the instant
    /// on screen: the metrics an export carries are up to it, and a replay
    /// to it ends on the same step; before the run has begun, the
    /// scenario's own), each "continue from here" since, the ghost as it
    /// runs, the speed and lesson mode.
    pub fn shared(&self) -> share::Shared {
        let t = self.live.sim_t();
        share::Shared {
            scenario: Scenario {
                gains: *self.live.start_gains(),
                t_end: if t > 0.0 { t } else { self.running.t_end },
                ..self.running.clone()
            },
            speed: self.speed,
            ghost: self
                .ghost
                .as_ref()
                .and(self.ghost_scn.as_ref())
                .map(|g| Scenario {
                    initial: self.running.initial,
                    realism: self.running.realism,
                    ..g.clone()
                }),
            resumes: self.live.resumes().to_vec(),
            lesson: self.lesson,
        }
    }

    /// The share link's fragment: the screen as [`Session::shared`] has it.
    pub fn link(&self) -> String {
        share::encode(&self.shared())
    }

    /// The share link if it differs from the one last returned, for the
    /// page's address bar (not while a drag is held: its end is not
    /// known yet; nor while a rig log is compared: a link cannot hold its
    /// commands, and the address keeps the scenario from before the drop). Compared each frame, so no change can leave it behind;
    /// encoded only when it changed (a long drag's link takes milliseconds).
    #[cfg(any(target_arch = "wasm32", test))]
    pub fn take_new_link(&mut self) -> Option<String> {
        let now = self.shared();
        // The horizon grows every frame: written again once a second.
        let unchanged = self.published.as_ref().is_some_and(|p| {
            let was = p.scenario.t_end;
            let mut p = p.clone();
            p.scenario.t_end = now.scenario.t_end;
            p == now && now.scenario.t_end - was < LINK_HORIZON_STEP
        });
        if self.live.holding() || unchanged || self.comparing_rig() {
            return None;
        }
        let link = share::encode(&now);
        self.published = Some(now);
        Some(link)
    }

    /// The scrubbed instant, if the timeline is away from the live run.
    pub fn scrubbed(&self) -> Option<f64> {
        self.scrub.map(|s| s.t)
    }

    /// What a share link or an import could not restore.
    pub fn notice(&self) -> &[String] {
        &self.notice
    }

    /// The user has read the notice.
    pub fn dismiss_notice(&mut self) {
        self.notice.clear();
    }

    /// The ghost's scenario, if a ghost is on.
    pub fn ghost_scenario(&self) -> Option<&Scenario> {
        self.ghost_scn.as_ref()
    }

    /// While a start waits for its plans: how far they are (0–1) and
    /// whose they are (`the optimal swing-up`, `the ghost's optimal
    /// swing-up`).
    pub fn planning(&self) -> Option<(f64, String)> {
        let w = self.waiting.as_ref()?;
        let live = self.planner.readiness(&w.scn) == plan::Readiness::Waiting;
        let (whose, scn) = match self.ghost_of(&w.scn) {
            Some(g) if !live => ("the ghost's", g),
            _ => ("the", w.scn.clone()),
        };
        Some((
            w.progress,
            format!("{whose} {} swing-up", scn.controller.as_str()),
        ))
    }

    /// Wall time (s) the last start waited for its plans, if it waited.
    pub fn planned_in(&self) -> Option<f64> {
        self.planned_in
    }

    /// The live run and the ghost cannot play: the edited scenario is not
    /// simulated, or its plan is still being made.
    fn stale(&self) -> bool {
        self.invalid.is_some() || self.waiting.is_some()
    }

    /// Once per frame: the plans a waiting start needs go to `pool`, and
    /// once they are back it starts.
    pub fn plan_frame(&mut self, pool: &mut Pool) {
        let wanted = self.wanted();
        if self.planner.frame(pool, &wanted.iter().collect::<Vec<_>>()) {
            if let Some(w) = self.waiting.take() {
                self.launch(w.scn, w.resumes, Some(w.since));
            }
        }
        let wanted = self.wanted();
        let progress = (self.planner).progress(pool, &wanted.iter().collect::<Vec<_>>());
        if let Some(w) = self.waiting.as_mut() {
            w.progress = progress;
        }
    }

    /// The runs a waiting start needs plans for: the live one, the ghost.
    fn wanted(&self) -> Vec<Scenario> {
        let Some(w) = self.waiting.as_ref() else {
            return Vec::new();
        };
        std::iter::once(w.scn.clone())
            .chain(self.ghost_of(&w.scn))
            .collect()
    }

    /// The ghost's run beside a live run of `scn`: the ghost's scenario
    /// from the same start, with the same realism.
    fn ghost_of(&self, scn: &Scenario) -> Option<Scenario> {
        self.ghost_scn.clone().map(|g| Scenario {
            initial: scn.initial,
            realism: scn.realism,
            ..g
        })
    }
}
