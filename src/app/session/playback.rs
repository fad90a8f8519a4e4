//! Playback: how the run advances frame by frame at the chosen speed,
//! single steps, play and pause, the timeline's scrub and "continue from
//! here".

use crate::control::ModeId;

use super::instant::{Scrub, Shown};
use super::{guide, pace, Invalid, Session};

impl Session {
    /// The speed actually achieved while playing, when it is noticeably
    /// off the chosen one.
    pub fn off_pace(&self) -> Option<f64> {
        // Guided, the view holds at each switch on purpose: no figure.
        self.pace
            .off_by(self.speed)
            .filter(|_| self.playing && !self.guided)
    }

    /// Advances the run by one frame of `wall_dt` if it plays; returns
    /// whether it played (then the next frame is wanted). The caption's
    /// latch follows at wall time `wall_now`.
    pub fn advance_frame(&mut self, wall_dt: f64, wall_now: f64) -> bool {
        let playing = self.playing;
        let t0 = self.live.t();
        if playing {
            self.play(wall_dt, wall_now);
        } else {
            self.pace.reset();
            self.guided = false;
        }
        let shown = self.shown();
        if self.playing && shown.live {
            // Unguided, a brake may fall between two frames (guided
            // playback stops at every switch).
            let passed = (shown.t > t0 && !self.guided)
                .then(|| {
                    self.live
                        .trace()
                        .between(t0, shown.t)
                        .find(|s| s.mode.is_brake())
                })
                .flatten()
                .map(|s| s.mode);
            self.guide.caption(shown.mode, passed, wall_now);
        } else {
            self.guide.still(shown.mode, wall_now);
        }
        playing
    }

    /// The mode whose caption is on screen for `shown`: while the live run
    /// plays, the latched one (each stays up its minimum); else `shown`'s.
    pub fn caption_mode(&self, shown: &Shown) -> ModeId {
        match self.guide.latched() {
            Some(m) if self.playing && shown.live => m,
            _ => shown.mode,
        }
    }

    /// Guide the first swing-up (until its catch, a failure or a restart).
    pub fn guide_first_swing_up(&mut self) {
        self.guide.first_run_on();
    }

    /// Whether the view is paced to show every switch (lesson mode, or
    /// the page's first swing-up), as the speed shown says.
    pub fn guided(&self) -> bool {
        self.guided
    }

    /// Advances the live run (and the ghost) by one frame of `wall_dt`;
    /// guided, to the next switch at most, held there until its caption
    /// has been seen, a manoeuvre spread over its frames.
    fn play(&mut self, wall_dt: f64, wall_now: f64) {
        let t_before = self.live.trace().last().map_or(0.0, |s| s.t);
        let mode = self.live.mode();
        let was_guided = self.guided;
        self.guided = self.guiding(mode, wall_now);
        let dt = pace::sim_dt(wall_dt, self.speed);
        if !self.guided {
            self.live.advance(dt);
        } else if (!self.guide.holds(mode, wall_now) || self.live.holding())
            && self.live.advance_until(self.guide.limit(dt), true)
        {
            let live = &self.live;
            let left = || live.mode_left(guide::FORESIGHT);
            self.guide.switched(live.mode(), left);
        }
        self.guided = self.guiding(self.live.mode(), wall_now);
        if was_guided && !self.guided {
            // The guided frames held still on purpose: not a slow machine.
            self.pace.reset();
        }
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

    /// Whether this frame (at wall time `now`) is guided, the live run in `mode`.
    fn guiding(&mut self, mode: ModeId, now: f64) -> bool {
        let failed = self.live.failure.is_some();
        self.guide.first_run(self.live.t(), mode, failed, now) || self.lesson
    }

    /// Shows the recorded instant `t` (pausing), or the live run again.
    pub fn scrub_to(&mut self, t: Option<f64>) {
        self.scrub = t.map(Scrub::at);
        if t.is_some() {
            self.playing = false;
        }
    }

    /// Play or pause; Play while scrubbing goes back to the live run. A
    /// stale run (invalid, or waiting for its plan) never plays.
    pub fn toggle_play(&mut self) {
        self.lesson_note = None;
        self.playing = (!self.playing || self.scrub.is_some()) && !self.stale();
        self.scrub = None;
    }

    /// One integrator step of the live run (the ghost follows), paused.
    pub fn step(&mut self) {
        self.lesson_note = None;
        if self.stale() {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{Mode, ModeId};
    use crate::sim::share;

    /// One painted frame: the instant, its mode, the caption's mode, wall time.
    type Frame = (f64, ModeId, ModeId, f64);

    /// The guided first swing-up at `fps` and `speed`, frame by frame,
    /// until the catch.
    fn frames(fps: f64, speed: f64) -> (Session, Vec<Frame>) {
        frames_of(Session::new(None, speed).unwrap(), fps)
    }

    /// As [`frames`], for the session `s`.
    fn frames_of(mut s: Session, fps: f64) -> (Session, Vec<Frame>) {
        s.guide_first_swing_up();
        let mut out = Vec::new();
        for k in 0..2000 {
            let wall = k as f64 / fps;
            s.advance_frame(1.0 / fps, wall);
            let sh = s.shown();
            out.push((sh.t, sh.mode, s.caption_mode(&sh), wall));
            if sh.mode.balances() && !s.guided() {
                return (s, out);
            }
        }
        panic!("no catch in {} frames", out.len());
    }

    #[test]
    fn guided_at_3_fps_every_switch_is_painted_and_held_with_its_caption() {
        for speed in [1.0, 4.0] {
            let (s, f) = frames(3.0, speed);
            let trace = s.live().trace();
            let switches: Vec<_> = trace
                .iter()
                .zip(trace.iter().skip(1))
                .filter(|(a, b)| a.mode != b.mode)
                .map(|(_, b)| (b.t, b.mode))
                .collect();
            assert!(switches.len() >= 12, "{} switches", switches.len());
            for &(t, m) in &switches {
                let held: Vec<f64> = f
                    .iter()
                    .filter(|fr| fr.0 == t && fr.1 == m && fr.2 == m)
                    .map(|fr| fr.3)
                    .collect();
                let (first, last) = (held.first(), held.last());
                let span = last.zip(first).map_or(-1.0, |(l, f)| l - f);
                // The frame after the last held one still shows it: ≥ 0.4 s.
                assert!(
                    span + 1.0 / 3.0 >= guide::SWITCH_HOLD - 1e-9,
                    "{speed}×: switch to {m} at {t} s painted with its caption for {span} s"
                );
            }
            let brake = Mode::Brake.id();
            assert!(f.iter().any(|fr| fr.2 == brake), "the brake's caption");
            // Each manoeuvre and the final swing: at least six pictures.
            for w in switches.windows(2) {
                let ((t0, m), (t1, _)) = (w[0], w[1]);
                if guide::spread(m) {
                    let mut ts: Vec<f64> = f
                        .iter()
                        .filter(|fr| fr.0 >= t0 && fr.0 < t1)
                        .map(|fr| fr.0)
                        .collect();
                    ts.dedup();
                    assert!(
                        ts.len() >= 6,
                        "{speed}×: {m} at {t0} s: {} frames",
                        ts.len()
                    );
                }
            }
        }
    }

    #[test]
    fn lesson_mode_plays_through_every_brake_of_the_first_swing_up_with_play_alone() {
        for fps in [2.0, 9.0] {
            let mut s = Session::new(None, 0.5).unwrap();
            s.guide_first_swing_up();
            s.set_lesson(true);
            let mut paused_at = Vec::new();
            let mut k = 0;
            while s.live().mode() != Mode::Lqr.id() {
                k += 1;
                assert!(k < 5000, "{fps} fps: no catch; paused at {paused_at:?}");
                s.advance_frame(1.0 / fps, k as f64 / fps);
                if !s.is_playing() {
                    let t = s.shown().t;
                    assert!(
                        s.lesson_note().is_some(),
                        "{fps} fps: paused without a note"
                    );
                    assert!(!paused_at.contains(&t), "{fps} fps: paused twice at {t} s");
                    paused_at.push(t);
                    s.toggle_play();
                }
            }
            let trace = s.live().trace();
            let brakes = trace
                .iter()
                .zip(trace.iter().skip(1))
                .filter(|(a, b)| b.mode.is_brake() && !a.mode.is_brake())
                .count();
            assert!(brakes >= 4, "{brakes} brakes");
            assert_eq!(paused_at.len(), brakes, "{fps} fps: one pause a brake");
        }
    }

    #[test]
    fn after_a_restart_the_caption_is_the_new_runs() {
        // Balancing, then an edit restarts the run: its first frame's
        // caption is its own mode, not the old run's "LQR: balancing".
        let (mut s, f) = frames(3.0, 1.0);
        let mut wall = f.last().unwrap().3;
        for _ in 0..3 {
            wall += 1.0 / 3.0;
            s.advance_frame(1.0 / 3.0, wall);
        }
        assert_eq!(s.caption_mode(&s.shown()), Mode::Lqr.id());
        s.edit_scenario(|scn| {
            scn.gains.k1 = 1.5;
            true
        });
        assert!(s.is_playing());
        wall += 1.0 / 3.0;
        s.advance_frame(1.0 / 3.0, wall);
        let sh = s.shown();
        assert!(sh.t < 1.0, "the new run at {} s", sh.t);
        assert_eq!(s.caption_mode(&sh), sh.mode, "at {} s", sh.t);
    }

    #[test]
    fn the_achieved_speed_after_the_guided_swing_up_leaves_its_holds_out() {
        let (mut s, f) = frames(3.0, 1.0);
        let mut wall = f.last().unwrap().3;
        for k in 0..9 {
            wall += 1.0 / 3.0;
            s.advance_frame(1.0 / 3.0, wall);
            assert_eq!(s.off_pace(), None, "frame {k} after the guidance");
        }
    }

    #[test]
    fn an_edit_during_a_lesson_pause_restarts_the_run() {
        let mut s = Session::new(None, 0.5).unwrap();
        s.set_lesson(true);
        let mut k = 0;
        while s.is_playing() {
            k += 1;
            assert!(k < 2000, "no lesson pause");
            s.advance_frame(1.0 / 3.0, k as f64 / 3.0);
        }
        assert!(s.lesson_note().is_some() && s.scrubbed().is_some());
        s.edit_scenario(|scn| {
            scn.params.m0 = 1.0;
            true
        });
        assert_eq!(s.scenario().params.m0, 1.0, "the run is the edited one");
        assert!(s.scrubbed().is_none() && s.lesson_note().is_none());
        assert!(s.live().t() < 0.01, "from the start: {}", s.live().t());
    }

    #[test]
    fn a_sampled_controller_is_guided_by_its_modes_not_its_samples() {
        // At 1 kHz every control sample ends a step as a switch does.
        let (_, continuous) = frames(10.0, 1.0);
        let mut shared = share::Shared::default();
        shared.scenario.realism.control_rate = Some(1000.0);
        let s = Session::new(Some(&share::encode(&shared)), 1.0).unwrap();
        let (_, sampled) = frames_of(s, 10.0);
        let (a, b) = (continuous.len(), sampled.len());
        assert!(b < a * 3 / 2, "{b} frames sampled, {a} continuous");
    }

    #[test]
    fn a_caption_stays_up_one_and_a_half_seconds_guided_or_not() {
        let (mut s, f) = frames(3.0, 1.0);
        let check = |f: &[Frame]| {
            let mut since = f[0].3;
            for w in f.windows(2) {
                if w[1].2 != w[0].2 {
                    assert!(
                        w[1].3 - since >= guide::CAPTION_MIN - 1e-9,
                        "{} replaced after {} s at t = {}",
                        w[0].2,
                        w[1].3 - since,
                        w[1].0
                    );
                    since = w[1].3;
                }
            }
        };
        check(&f);
        // After it, a push at 4× on 3 fps: the re-catch's switches are not
        // held, their captions still are.
        s.set_speed(4.0);
        s.push();
        let wall0 = f.last().unwrap().3;
        let mut after = Vec::new();
        for k in 1..60 {
            let wall = wall0 + k as f64 / 3.0;
            s.advance_frame(1.0 / 3.0, wall);
            assert!(!s.guided());
            let sh = s.shown();
            after.push((sh.t, sh.mode, s.caption_mode(&sh), wall));
        }
        check(&after);
    }
}
