//! How a run begins again: an edit restarts it, Reset replays it with the
//! user's pushes and drags, Defaults and a loaded scenario start afresh;
//! the ghost always restarts from the same start.

use crate::app::consts::DEFAULT_SPEED;
use crate::app::pool::now;
use crate::app::scenario::Scenario;
use crate::sim::share::{self, Resume};

use super::live::Live;
use super::{guide, Invalid, Session, Waiting};

impl Session {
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
        self.launch(scn, Vec::new(), None);
    }

    /// Runs `scn` from t = 0 and continues it at each of `resumes` (a
    /// link's); or, while its method's plan or the ghost's is being made
    /// off this thread, waits for it with the last run paused on screen
    /// (`since`: when the start it follows began waiting). A plan that
    /// failed is shown as the scenario's error, as an invalid value is.
    pub(super) fn launch(&mut self, scn: Scenario, resumes: Vec<Resume>, since: Option<f64>) {
        use super::plan::Readiness;
        self.scrub = None;
        self.lesson_note = None;
        let ghost = self.ghost_of(&scn).map(|g| self.planner.readiness(&g));
        let live = self.planner.readiness(&scn);
        let since = since.or(self.waiting.take().map(|w| w.since));
        if live == Readiness::Waiting || ghost == Some(Readiness::Waiting) {
            self.waiting = Some(Waiting {
                scn,
                resumes,
                since: since.unwrap_or_else(now),
                progress: 0.0,
            });
            // Whatever was wrong before, the plan is what it waits for now.
            self.invalid = None;
            self.playing = false;
            return;
        }
        if let Readiness::Failed(why) = live {
            self.invalid = Some(Invalid {
                why,
                field: None,
                ghost: false,
            });
            self.playing = false;
            return;
        }
        let ghost_failed = match ghost {
            Some(Readiness::Failed(why)) => Some(why),
            _ => None,
        };
        self.start_now(scn, since.is_some(), ghost_failed);
        self.resume(&resumes);
        if let Some(t0) = since {
            self.planned_in = Some(now() - t0);
        }
    }

    /// Builds and runs `scn` from t = 0 (quick: any plan is kept); a run
    /// that `waited` for its plan, was invalid or failed plays at once.
    fn start_now(&mut self, scn: Scenario, waited: bool, ghost_failed: Option<String>) {
        self.pace.reset();
        self.guide.restart();
        let was_invalid = self.invalid.is_some();
        let had_failed = self.live.failure.is_some();
        match Live::new(&scn) {
            Ok(live) => {
                self.live = live;
                self.running = scn;
                self.invalid = None;
                if was_invalid || had_failed || waited {
                    self.playing = true;
                }
                // A run that starts in a mode guided playback spreads (a
                // planned swing-up) is sized as a switch into it would be.
                let live = &self.live;
                (self.guide).switched(live.mode(), || live.mode_left(guide::FORESIGHT));
            }
            Err(e) => {
                self.invalid = Some(Invalid::of(&e, false));
                self.playing = false;
            }
        }
        self.start_ghost(ghost_failed);
    }

    /// Starts the ghost (if one is chosen) from the running scenario's
    /// start, with its realism; not if its plan `failed` (why, shown).
    fn start_ghost(&mut self, failed: Option<String>) {
        let scn = self.ghost_of(&self.running);
        self.ghost = scn.and_then(|scn| {
            let built = match &failed {
                Some(why) => Err(Invalid {
                    why: format!("ghost: {why}"),
                    field: None,
                    ghost: true,
                }),
                None => Live::new(&scn).map_err(|e| Invalid::of(&e, true)),
            };
            match built {
                Ok(l) => Some(l),
                Err(invalid) => {
                    self.invalid = Some(invalid);
                    self.playing = false;
                    None
                }
            }
        });
    }

    /// Lets `edit` change the edited scenario; a change restarts the run,
    /// unless the user scrubbed the timeline (then new gains wait for
    /// Continue from here, other changes for Reset). A lesson's pause is
    /// not such a scrub: there an edit restarts too (it waited, and Play
    /// went on with the old run while the sliders showed the new one).
    pub fn edit_scenario(&mut self, edit: impl FnOnce(&mut Scenario) -> bool) {
        let scrubbed = self.scrub.is_some() && self.lesson_note.is_none();
        if edit(&mut self.edit) && !scrubbed {
            self.restart();
        }
    }

    /// Lets `edit` change the ghost's scenario (None: no ghost), given the
    /// edited one; a change restarts both runs.
    pub fn edit_ghost(&mut self, edit: impl FnOnce(&mut Option<Scenario>, &Scenario) -> bool) {
        if edit(&mut self.ghost_scn, &self.edit) {
            self.restart();
        }
    }

    /// The screen of a link: its ghost and lesson mode, its scenario run
    /// from t = 0 and continued (with the ghost) at each of its resumes,
    /// so the runs are the link's to the bit.
    pub(super) fn begin(&mut self, shared: share::Shared) {
        self.edit = shared.scenario.clone();
        self.ghost_scn = shared.ghost;
        self.lesson = shared.lesson;
        self.speed = shared.speed;
        self.launch(shared.scenario, shared.resumes, None);
    }

    /// Continues the run just started (and the ghost) at each of a link's
    /// `resumes` with its gains.
    fn resume(&mut self, resumes: &[Resume]) {
        // Each continue drops what starts after it: the link's come later.
        let list = self.live.perturbations().to_vec();
        let ghost_list = self.ghost.as_ref().map(|g| g.perturbations().to_vec());
        for r in resumes {
            if let Err(e) = self.live.continue_from(r.t, Some(r.gains)) {
                self.notice
                    .push(format!("the link's continue at {} s: {e}", r.t));
                break;
            }
            self.live.set_perturbations(list.clone());
            self.running.gains = r.gains;
            self.edit.gains = r.gains;
            if let (Some(g), Some(list)) = (self.ghost.as_mut(), &ghost_list) {
                let _ = g.continue_from(r.t, None);
                g.set_perturbations(list.clone());
            }
        }
    }

    /// Runs `scn` (a sweep cell's values) from its start.
    pub fn load(&mut self, scn: Scenario) {
        self.edit = scn;
        self.restart();
    }

    /// Every value back to the paper's scenario, no ghost, the default
    /// speed (a rig log's fit forgotten).
    pub fn reset_to_defaults(&mut self) {
        self.edit = Scenario::default();
        self.ghost_scn = None;
        self.recorded = None;
        self.rig = None;
        self.speed = DEFAULT_SPEED;
        self.restart();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::kinematics::Body;

    /// Plays `s` at 1× in 1/60 s frames until the live run reaches `t`.
    fn play_to(s: &mut Session, t: f64) {
        while s.live().t() < t - 1e-9 {
            s.advance_frame(1.0 / 60.0, 0.0);
        }
    }

    #[test]
    fn after_continue_from_here_the_link_replays_the_screen() {
        let mut s = Session::new(None, 1.0).unwrap();
        s.edit_ghost(|g, edit| {
            *g = Some(Scenario {
                controller: crate::control::ControllerKind::CART_ENERGY,
                ..edit.clone()
            });
            true
        });
        play_to(&mut s, 1.5);
        s.push();
        play_to(&mut s, 2.0);
        assert_eq!(s.take_new_link().as_deref(), Some(s.link().as_str()));
        // Back to 1.2 s with another k1: the push (at 1.5 s) is dropped.
        s.scrub_to(Some(1.2));
        s.edit_scenario(|e| {
            e.gains.k1 = 2.0;
            true
        });
        s.continue_here();
        let link = s.take_new_link().expect("the address bar hears of it");
        assert!(link.contains("&continue=1.2:k1=2"), "{link}");
        assert!(
            link.contains("&ghost=on&ghost.strategy=cart-energy"),
            "{link}"
        );
        assert_eq!(s.take_new_link(), None, "once");
        // The link in a fresh app: the same runs, bit for bit, later on.
        let mut fresh = Session::new(Some(&link), 0.5).unwrap();
        assert!(fresh.notice().is_empty(), "{:?}", fresh.notice());
        assert_eq!(fresh.link(), link);
        assert_eq!(fresh.live().t(), s.live().t());
        assert_eq!(fresh.edited().gains.k1, 2.0, "the sliders show the new k1");
        for session in [&mut s, &mut fresh] {
            play_to(session, 3.0);
        }
        assert_eq!(fresh.live().state(), s.live().state());
        assert_eq!(fresh.live().trace().len(), s.live().trace().len());
        let (g, h) = (fresh.ghost().unwrap(), s.ghost().unwrap());
        assert_eq!(g.controller().kind(), h.controller().kind());
        assert_eq!(g.state(), h.state());
        assert_eq!(fresh.link(), s.link());
    }

    /// What `dipc simulate --scenario` runs from `link` (its path without
    /// the file): the link's scenario to `t_end` with its gain changes.
    fn cli_run(link: &str, t_end: f64) -> (crate::sim::Metrics, Vec<crate::sim::Sample>) {
        use crate::sim::{run::Rows, schedule::run_scheduled, Metrics};
        let (shared, messages) = share::decode(link, share::Shared::default());
        assert!(messages.is_empty(), "{messages:?}");
        let scn = Scenario {
            t_end,
            ..shared.scenario
        };
        let mut sim = scn.build().unwrap();
        let (mut metrics, mut rows) = (Metrics::new(scn.peak_dt), Vec::new());
        run_scheduled(
            &mut sim,
            t_end,
            &shared.resumes,
            &mut metrics,
            Rows::Steps,
            |r| rows.push(*r),
        )
        .unwrap();
        (metrics, rows)
    }

    /// Plays to just past `t_end` and has the live run end a step at
    /// `t_end` (as the CLI's run ends), keeping the gains.
    fn end_at(s: &mut Session, t_end: f64) {
        play_to(s, t_end + 0.1);
        s.live.continue_from(t_end, None).unwrap();
    }

    /// Every sample the app recorded is one of the CLI's rows, bit for bit
    /// (the app keeps one per 2 ms and both sides of each switch), and the
    /// metrics are the same.
    fn assert_same_run(s: &Session, cli: &(crate::sim::Metrics, Vec<crate::sim::Sample>)) {
        let (metrics, rows) = cli;
        let trace: Vec<_> = s.live.trace().iter().copied().collect();
        assert!(trace.len() > 500, "{}", trace.len());
        for a in &trace {
            assert!(rows.contains(a), "the app's sample {a:?} is not the CLI's");
        }
        assert_eq!(rows.last(), trace.last());
        assert_eq!(metrics, s.live.metrics());
    }

    #[test]
    fn the_cli_replays_the_live_run_after_continue_from_here() {
        let t_end = crate::sim::PAPER_T_END;
        let mut s = Session::new(None, 1.0).unwrap();
        play_to(&mut s, 0.5);
        s.push();
        play_to(&mut s, 2.0);
        s.scrub_to(Some(1.2));
        s.edit_scenario(|e| {
            e.gains.k1 = 2.0;
            true
        });
        s.continue_here();
        play_to(&mut s, 2.5);
        s.push();
        // A second continue, after that push.
        play_to(&mut s, 3.2);
        s.scrub_to(Some(2.9));
        s.edit_scenario(|e| {
            e.gains.k2 = 1.5;
            true
        });
        s.continue_here();
        end_at(&mut s, t_end);
        let link = s.link();
        assert!(
            link.contains("&continue=1.2:k1=2&continue=2.9:k2=1.5"),
            "{link}"
        );
        let cli = cli_run(&link, t_end);
        assert_same_run(&s, &cli);
        // The app opening the link runs the same, too.
        let mut fresh = Session::new(Some(&link), 0.5).unwrap();
        assert!(fresh.notice().is_empty(), "{:?}", fresh.notice());
        end_at(&mut fresh, t_end);
        assert_same_run(&fresh, &cli);
        assert_eq!(fresh.link(), link);
    }

    #[test]
    fn a_link_made_mid_run_carries_its_horizon_and_replays_to_the_last_bit() {
        // A 9 s run with a push and a slow drag of the cart, linked while it
        // plays (no "Continue"): the link's horizon is the time reached,
        // and the CLI's run to it is the app's, metrics and every sample.
        let mut s = Session::new(None, 1.0).unwrap();
        play_to(&mut s, 2.5);
        s.push();
        play_to(&mut s, 4.0);
        for k in 0..40 {
            s.pull(Body::Cart, [0.002 * f64::from(k), 0.0]);
            s.advance_frame(1.0 / 60.0, 0.0);
        }
        s.release(Body::Cart);
        play_to(&mut s, 9.0);
        let link = s.link();
        let t = s.live().sim_t();
        assert!(link.contains(&format!("&t_end={t}&")), "{link}");
        let (shared, _) = share::decode(&link, share::Shared::default());
        assert_eq!(shared.scenario.t_end, t);
        let cli = cli_run(&link, t);
        assert_same_run(&s, &cli);
    }

    #[test]
    fn a_continue_soon_after_another_keeps_its_gains_until_then() {
        let t_end = crate::sim::PAPER_T_END;
        let mut s = Session::new(None, 1.0).unwrap();
        for (t, k1) in [(1.01, 2.0), (1.03, 2.5)] {
            play_to(&mut s, t + 0.5);
            s.scrub_to(Some(t));
            s.edit_scenario(|e| {
                e.gains.k1 = k1;
                true
            });
            s.continue_here();
        }
        end_at(&mut s, t_end);
        let link = s.link();
        assert!(
            link.ends_with("&continue=1.01:k1=2&continue=1.03:k1=2.5"),
            "{link}"
        );
        assert_same_run(&s, &cli_run(&link, t_end));
    }
}
