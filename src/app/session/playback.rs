//! Playback: how the run advances frame by frame at the chosen speed,
//! single steps, play and pause, the timeline's scrub and "continue from
//! here".

use super::instant::Scrub;
use super::{pace, Invalid, Session};

impl Session {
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

    /// Advances the live run (and the ghost) by one frame of `wall_dt`.
    fn play(&mut self, wall_dt: f64, wall_now: f64) {
        let t_before = self.live.trace().last().map_or(0.0, |s| s.t);
        self.live.advance(pace::sim_dt(wall_dt, self.speed));
        self.pace.record(wall_now, self.live.t());
        self.pause_for_lesson(t_before);
        if let Some(g) = self.ghost.as_mut() {
            // Keep the ghost on the live run's clock.
            let lag = self.live.t() - g.t();
            g.advance(lag);
        }
        if self.live.failure.is_some() {
            self.playing = false;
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
}
