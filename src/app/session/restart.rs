//! How a run begins again: an edit restarts it, Reset replays it with the
//! user's pushes and drags, Defaults and a loaded scenario start afresh;
//! the ghost always restarts from the same start.

use crate::app::consts::DEFAULT_SPEED;
use crate::app::scenario::Scenario;

use super::live::Live;
use super::{Invalid, Session};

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
                self.link_changed();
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

    /// Lets `edit` change the edited scenario; a change restarts the run,
    /// unless the timeline is scrubbed (then new gains wait for Continue
    /// from here, other changes for Reset).
    pub fn edit_scenario(&mut self, edit: impl FnOnce(&mut Scenario) -> bool) {
        if edit(&mut self.edit) && self.scrub.is_none() {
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
}
