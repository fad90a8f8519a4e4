//! What the user is running, apart from how it is laid out: the edited and
//! the simulated scenario, the live run and its ghost (or an imported
//! recording), playback, the timeline's scrub and lesson mode. What the
//! user does to the pendulum (Push, drags) is part of the running
//! scenario: its perturbations are the simulation's own list, so a link,
//! an export or Reset replays them. Every panel reads and changes the run
//! through this type, so none needs another panel's state.

use crate::sim::{Sample, Trace};

use super::consts::DEFAULT_SPEED;
use super::files::{self, Import};
use super::instant::{Scrub, Shown};
use super::live::Live;
use super::marks::{self, Mark};
use super::scenario::Scenario;
use super::{caption, pace, share};
use crate::model::kinematics::Body;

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
    /// The ghost's scenario (None: off) and the run itself.
    ghost_scn: Option<Scenario>,
    ghost: Option<Live>,
    /// An imported trajectory, replayed as the ghost from t = 0.
    recorded: Option<Trace>,
    /// The scrubbed instant shown instead of the live one (paused).
    scrub: Option<Scrub>,
    /// Lesson mode: pause before each brake and explain it.
    lesson: bool,
    lesson_note: Option<String>,
    /// What a share link or an import could not restore (shown until
    /// dismissed).
    notice: Vec<String>,
}

impl Session {
    /// The scenario and speed a share link restores (None: the defaults
    /// at `speed`), playing; what the link could not restore is the
    /// notice. Fails only if that scenario cannot be simulated.
    pub fn new(link: Option<&str>, speed: f64) -> Result<Self, String> {
        let defaults = share::Shared {
            speed,
            ..share::Shared::default()
        };
        let (shared, notice) = match link {
            Some(link) => share::decode(link, defaults),
            None => (defaults, Vec::new()),
        };
        let scn = shared.scenario;
        Ok(Self {
            edit: scn.clone(),
            running: scn.clone(),
            invalid: None,
            live: Live::new(&scn).map_err(|e| e.to_string())?,
            playing: true,
            speed: shared.speed,
            pace: pace::Pace::default(),
            ghost_scn: None,
            ghost: None,
            recorded: None,
            scrub: None,
            lesson: false,
            lesson_note: None,
            notice,
        })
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

    /// The running scenario and speed, as a link or an export carries them.
    pub fn shared(&self) -> share::Shared {
        share::Shared {
            scenario: self.running.clone(),
            speed: self.speed,
        }
    }

    /// The share link's fragment for the running scenario and speed.
    pub fn link(&self) -> String {
        share::encode(&self.shared())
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

    /// The imported trajectory being replayed, if any.
    pub fn recording(&self) -> Option<&Trace> {
        self.recorded.as_ref()
    }

    /// Whether lesson mode pauses before each brake.
    pub fn lesson(&self) -> bool {
        self.lesson
    }

    /// Lesson mode on or off.
    pub fn set_lesson(&mut self, on: bool) {
        self.lesson = on;
    }

    /// The lesson's explanation of the brake it paused before.
    pub fn lesson_note(&self) -> Option<&str> {
        self.lesson_note.as_deref()
    }

    /// The speed actually achieved while playing, when it is noticeably
    /// off the chosen one.
    pub fn off_pace(&self) -> Option<f64> {
        self.pace.off_by(self.speed).filter(|_| self.playing)
    }

    /// Advances the run by one frame of `wall_dt` if it plays; returns
    /// whether it played (then the next frame is wanted).
    pub fn advance_frame(&mut self, wall_dt: f64, wall_now: f64) -> bool {
        let playing = self.playing;
        if playing {
            self.play(wall_dt, wall_now);
        } else {
            self.pace.reset();
        }
        playing
    }

    /// Restarts the live run (and the ghost, from the same start) on the
    /// edited scenario: the user's pushes and drags are dropped (those the
    /// scenario itself brought, from a link or a file, stay). An invalid
    /// scenario is not simulated: the old run pauses, greyed out. A run
    /// that failed (diverged) plays again at once.
    pub fn restart(&mut self) {
        let scn = self.edit.clone();
        self.start(scn);
    }

    /// Reset (R): the running scenario again from t = 0, the user's pushes
    /// and drags included (a drag still held ends where the run is now), so
    /// the same run replays bit for bit; if the edited scenario differs in
    /// anything but the perturbations (a change waiting while scrubbing),
    /// it starts instead and the user's perturbations are dropped.
    pub fn reset(&mut self) {
        let same = Scenario {
            perturbations: self.running.perturbations.clone(),
            ..self.edit.clone()
        } == self.running;
        if !same {
            return self.restart();
        }
        // A drag still held ends where the run is now (a segment not begun
        // yet never acted).
        let end = self.live.sim_t();
        let mut scn = self.running.clone();
        scn.perturbations
            .retain(|p| p.span().1.is_finite() || p.span().0 < end);
        for p in &mut scn.perturbations {
            if let crate::sim::Perturbation::Drag { t1, .. } = p {
                if t1.is_infinite() {
                    *t1 = end;
                }
            }
        }
        self.start(scn);
    }

    /// Runs `scn` from t = 0 (see [`Session::restart`]).
    fn start(&mut self, scn: Scenario) {
        self.scrub = None;
        self.pace.reset();
        let was_invalid = self.invalid.is_some();
        let had_failed = self.live.failure.is_some();
        match Live::new(&scn) {
            Ok(live) => {
                self.live = live;
                self.running = scn;
                self.invalid = None;
                if was_invalid || had_failed {
                    self.playing = true;
                }
                #[cfg(target_arch = "wasm32")]
                super::web::publish_link(&self.link());
            }
            Err(e) => {
                self.invalid = Some(Invalid::of(&e, false));
                self.playing = false;
            }
        }
        self.ghost = self.ghost_scn.clone().and_then(|g| {
            let scn = Scenario {
                initial: self.running.initial,
                realism: self.running.realism,
                ..g
            };
            match Live::new(&scn) {
                Ok(l) => Some(l),
                Err(e) => {
                    self.invalid = Some(Invalid::of(&e, true));
                    self.playing = false;
                    None
                }
            }
        });
    }

    /// The running scenario's perturbations are the simulation's.
    fn sync_perturbations(&mut self) {
        if self.running.perturbations != self.live.perturbations() {
            self.running.perturbations = self.live.perturbations().to_vec();
            #[cfg(target_arch = "wasm32")]
            if !self.live.holding() {
                super::web::publish_link(&self.link());
            }
        }
    }

    /// "Continue from here": the live run (and the ghost) re-simulate from
    /// the scrubbed instant, the live one with the edited gains; of the
    /// user's perturbations those that started before it stay (a drag
    /// acting then ends there).
    pub fn continue_here(&mut self) {
        let Some(s) = self.scrub.take() else { return };
        self.pace.reset();
        match self.live.continue_from(s.t, Some(self.edit.gains)) {
            Ok(()) => {
                self.running.gains = self.edit.gains;
                if let Some(g) = self.ghost.as_mut() {
                    let _ = g.continue_from(s.t, None);
                }
                self.sync_perturbations();
                self.playing = true;
            }
            Err(why) => {
                self.invalid = Some(Invalid {
                    why,
                    field: None,
                    ghost: false,
                })
            }
        }
    }

    /// Shows the recorded instant `t` (pausing), or the live run again.
    pub fn scrub_to(&mut self, t: Option<f64>) {
        self.scrub = t.map(Scrub::at);
        if t.is_some() {
            self.playing = false;
        }
    }

    /// Play or pause; Play while scrubbing goes back to the live run. A
    /// stale (invalid) run never plays.
    pub fn toggle_play(&mut self) {
        self.lesson_note = None;
        self.playing = (!self.playing || self.scrub.is_some()) && self.invalid.is_none();
        self.scrub = None;
    }

    /// One integrator step of the live run (the ghost follows), paused.
    pub fn step(&mut self) {
        self.lesson_note = None;
        if self.invalid.is_some() {
            return;
        }
        self.playing = false;
        self.scrub = None;
        self.live.step();
        if let Some(g) = self.ghost.as_mut() {
            let dt = self.live.t() - g.t();
            g.advance(dt);
        }
    }

    /// A new playback speed; the achieved one is measured afresh.
    pub fn set_speed(&mut self, speed: f64) {
        self.speed = speed;
        self.pace.reset();
    }

    /// Back to the live run, and the reproducible demo push there: `push
    /// tip2:T:0.05` at the first instant still ahead.
    pub fn push(&mut self) {
        self.scrub = None;
        if self.live.push(Body::Tip2, marks::PUSH_J).is_ok() {
            self.sync_perturbations();
        }
    }

    /// The hand pulls `body` towards the world point `target` (m) from the
    /// first instant still ahead: a new drag segment when the target
    /// moved, the running one when it did not.
    /// The target is kept on a 1 mm grid, so a hand's tremor below that
    /// adds no segments to the scenario (and its link).
    pub fn pull(&mut self, body: Body, target: [f64; 2]) {
        let target = target.map(|v| (v * 1e3).round() / 1e3);
        if self.scrub.is_none() && self.live.drag(body, Some(target)).is_ok() {
            self.sync_perturbations();
        }
    }

    /// The drag ends: no more force from the first instant still ahead.
    pub fn release(&mut self, body: Body) {
        if self.live.drag(body, None).is_ok() {
            self.sync_perturbations();
        }
    }

    /// Lets `edit` change the edited scenario; a change restarts the run,
    /// unless the timeline is scrubbed (then new gains wait for Continue
    /// from here, other changes for Reset).
    pub fn edit_scenario(&mut self, edit: impl FnOnce(&mut Scenario) -> bool) {
        if edit(&mut self.edit) && self.scrub.is_none() {
            self.restart();
        }
    }

    /// The ghost's scenario, if a ghost is on.
    pub fn ghost_scenario(&self) -> Option<&Scenario> {
        self.ghost_scn.as_ref()
    }

    /// Lets `edit` change the ghost's scenario (None: no ghost), given the
    /// edited one; a change restarts both runs.
    pub fn edit_ghost(&mut self, edit: impl FnOnce(&mut Option<Scenario>, &Scenario) -> bool) {
        if edit(&mut self.ghost_scn, &self.edit) {
            self.restart();
        }
    }

    /// Runs `scn` (a sweep cell's values) from its start.
    pub fn load(&mut self, scn: Scenario) {
        self.edit = scn;
        self.restart();
    }

    /// Every value back to the paper's scenario, no ghost, the default
    /// speed.
    pub fn reset_to_defaults(&mut self) {
        self.edit = Scenario::default();
        self.ghost_scn = None;
        self.speed = DEFAULT_SPEED;
        self.restart();
    }

    /// Loads a `.json` scenario or replays a `.csv` trajectory; returns
    /// what happened, or why not (naming the key, or the row and column).
    pub fn import_file(&mut self, name: &str, bytes: &[u8]) -> String {
        match files::import(name, bytes, share::Shared::default()) {
            Ok(Import::Scenario(shared, messages)) => {
                self.edit = shared.scenario;
                self.speed = shared.speed;
                self.recorded = None;
                self.restart();
                self.notice = messages;
                format!("loaded {name}")
            }
            Ok(Import::Trajectory(rows)) => {
                let n = rows.len();
                self.load_recording(rows);
                format!("replaying {name} ({n} rows) as the ghost, from its first state")
            }
            Err(e) => e,
        }
    }

    /// Replays `rows` as the ghost: the live run restarts from the
    /// recording's first state, both clocks from zero.
    fn load_recording(&mut self, rows: Vec<Sample>) {
        let t0 = rows[0].t;
        let mut trace = Trace::with_capacity(rows.len());
        for mut s in rows {
            s.t -= t0;
            trace.push(s);
        }
        self.edit.initial = trace.iter().next().map_or(self.edit.initial, |s| s.state);
        self.ghost_scn = None;
        self.restart();
        self.recorded = Some(trace);
    }

    /// Advances the live run (and the ghost) by one frame of `wall_dt`.
    fn play(&mut self, wall_dt: f64, wall_now: f64) {
        let t_before = self.live.trace().last().map_or(0.0, |s| s.t);
        self.live.advance(pace::sim_dt(wall_dt, self.speed));
        self.pace.record(wall_now, self.live.t());
        if self.lesson {
            if let Some(onset) = self.brake_onset_after(t_before) {
                // Show the instant just before the brake: link 1 still moves.
                self.playing = false;
                self.scrub = Some(Scrub {
                    t: onset.t,
                    old_side: true,
                });
                self.lesson_note = Some(caption::brake_lesson(&self.running.params, &onset.state));
            }
        }
        if let Some(g) = self.ghost.as_mut() {
            // Keep the ghost on the live run's clock.
            let lag = self.live.t() - g.t();
            g.advance(lag);
        }
        if self.live.failure.is_some() {
            self.playing = false;
        }
    }

    /// The last recorded sample before the first brake onset after `t`
    /// (the trace keeps the old mode's row at each switch), if one started.
    fn brake_onset_after(&self, t: f64) -> Option<Sample> {
        let new: Vec<_> = self.live.trace().between(t, f64::INFINITY).collect();
        new.windows(2)
            .find(|w| w[1].mode.is_brake() && !w[0].mode.is_brake())
            .map(|w| *w[0])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::run::{self, Rows};
    use crate::sim::{Metrics, Perturbation};

    /// The pointer's path in simulated time: tip 2 grabbed at 3 s and held
    /// still, moved at 11/3 s, released at 13/3 s (instants both 3 and 60
    /// fps have a frame at).
    fn pointer(t: f64) -> Option<[f64; 2]> {
        let at = |s: f64| t >= s - 1e-6;
        if at(13.0 / 3.0) {
            None
        } else if at(11.0 / 3.0) {
            Some([0.15, 0.8])
        } else if at(3.0) {
            Some([0.05, 0.85])
        } else {
            None
        }
    }

    /// Plays the default scenario at 1× and `fps` with the gesture, then
    /// single-steps to the release's end.
    fn gesture_at(fps: f64) -> Session {
        let mut s = Session::new(None, 1.0).unwrap();
        let dt = 1.0 / fps;
        let mut held = false;
        for k in 1.. {
            s.advance_frame(dt, k as f64 * dt);
            match pointer(s.live().t()) {
                Some(target) => {
                    s.pull(Body::Tip2, target);
                    held = true;
                }
                None if held => {
                    s.release(Body::Tip2);
                    break;
                }
                None => {}
            }
        }
        let end = s.perturbations().last().unwrap().span().1;
        while s.live().sim_t() < end {
            s.step();
        }
        assert_eq!(s.live().sim_t(), end, "the last step lands on the release");
        s
    }

    /// The scenario run from scratch through the core's loop to `t_end`.
    fn from_scratch(scn: &Scenario, t_end: f64) -> (Metrics, Vec<Sample>, crate::model::State) {
        let mut sim = scn.build().unwrap();
        let mut metrics = Metrics::new(scn.peak_dt);
        let mut rows = Vec::new();
        run::run(&mut sim, t_end, &mut metrics, Rows::Steps, |s| {
            rows.push(*s)
        })
        .unwrap();
        (metrics, rows, *sim.state())
    }

    fn bits(s: &crate::model::State) -> Vec<u64> {
        s.to_array().iter().map(|v| v.to_bits()).collect()
    }

    #[test]
    fn a_drag_records_the_same_list_at_3_and_60_fps_and_replays_bit_for_bit() {
        let slow = gesture_at(3.0);
        let fast = gesture_at(60.0);
        let list = slow.perturbations().to_vec();
        // (a) The same path in time, the same perturbations: holding still
        // is one segment, the move starts the next.
        assert_eq!(list, fast.perturbations(), "3 fps vs 60 fps");
        assert_eq!(list.len(), 2, "{list:?}");
        let (
            Perturbation::Drag {
                t0: a0,
                t1: a1,
                x: ax,
                ..
            },
            Perturbation::Drag {
                t0: b0,
                t1: b1,
                x: bx,
                ..
            },
        ) = (list[0], list[1])
        else {
            panic!("two drags: {list:?}");
        };
        assert_eq!((ax, bx), (0.05, 0.15));
        assert_eq!(a1, b0, "the move ends one segment where the next starts");
        assert!(
            (a0 - 3.0).abs() < 0.02 && (b0 - 11.0 / 3.0).abs() < 0.02,
            "{list:?}"
        );
        assert!((b1 - 13.0 / 3.0).abs() < 0.02 && b1.is_finite());
        // The running scenario (what links and exports carry) has them.
        assert_eq!(slow.scenario().perturbations, list);
        // (b) The live run is the scenario's run from scratch, bit for bit.
        let scn = Scenario {
            perturbations: list.clone(),
            ..Scenario::default()
        };
        let (metrics, rows, state) = from_scratch(&scn, b1);
        for s in [&slow, &fast] {
            assert_eq!(*s.live().metrics(), metrics);
            assert_eq!(bits(s.live().state()), bits(&state));
            for r in s.live().trace().iter() {
                assert!(
                    rows.iter()
                        .any(|q| q.t == r.t && bits(&q.state) == bits(&r.state)),
                    "the live sample at t = {} is a step of the replay",
                    r.t
                );
            }
        }
        // And the drag did something.
        let (_, _, undisturbed) = from_scratch(&Scenario::default(), b1);
        assert_ne!(bits(&undisturbed), bits(&state));
    }

    #[test]
    fn reset_replays_the_users_drag_and_an_edit_drops_it() {
        let mut s = gesture_at(60.0);
        let list = s.perturbations().to_vec();
        let (end, metrics) = (s.live().sim_t(), s.live().metrics().clone());
        s.reset();
        assert_eq!(s.live().t(), 0.0);
        assert_eq!(s.perturbations(), list, "Reset keeps the user's drag");
        while s.live().sim_t() < end {
            s.step();
        }
        assert_eq!(*s.live().metrics(), metrics, "and replays it bit for bit");
        s.edit_scenario(|scn| {
            scn.gains.k1 = 1.5;
            true
        });
        assert!(
            s.perturbations().is_empty(),
            "a changed scenario starts clean"
        );
        assert!(s.marks().is_empty());
    }

    #[test]
    fn a_held_drag_is_in_the_scenario_and_reset_ends_it_where_the_run_was() {
        let mut s = Session::new(None, 1.0).unwrap();
        s.advance_frame(0.5, 0.5);
        s.pull(Body::Tip2, [0.1, 0.8]);
        s.advance_frame(0.5, 1.0);
        let held = s.perturbations().to_vec();
        assert!(matches!(held[..], [Perturbation::Drag { t1, .. }] if t1.is_infinite()));
        assert_eq!(s.marks()[0].t1, s.live().t(), "marked up to now");
        let at = s.live().sim_t();
        s.reset();
        assert!(
            matches!(s.perturbations()[..], [Perturbation::Drag { t1, .. }] if t1 == at),
            "{:?}",
            s.perturbations()
        );
    }

    #[test]
    fn a_target_moved_while_paused_changes_the_segment_that_has_not_begun() {
        let mut s = Session::new(None, 1.0).unwrap();
        s.advance_frame(0.5, 0.5);
        s.toggle_play();
        s.pull(Body::Tip2, [0.1, 0.8]);
        s.pull(Body::Tip2, [0.2, 0.8]);
        assert!(matches!(s.perturbations()[..], [Perturbation::Drag { x, .. }] if x == 0.2));
        s.release(Body::Tip2);
        assert!(s.perturbations().is_empty(), "it never acted");
    }
}
