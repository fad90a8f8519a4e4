//! Lesson mode: the run pauses just before each brake and says what
//! eq. (17) and (19) predict for it.

use crate::model::{impulse, Params, State};
use crate::sim::Sample;

use super::instant::Scrub;
use super::Session;

/// The playback speed of "play the swing-up slowly again" (at most).
pub const REPLAY_SPEED: f64 = 0.25;

impl Session {
    /// Whether lesson mode pauses before each brake.
    pub fn lesson(&self) -> bool {
        self.lesson
    }

    /// Lesson mode on or off; off takes its note away.
    pub fn set_lesson(&mut self, on: bool) {
        self.lesson = on;
        if !on {
            self.lesson_note = None;
        }
    }

    /// "Play the swing-up slowly again": the same run from t = 0 (the
    /// user's pushes and drags included, as Reset), guided to its first
    /// catch at [`REPLAY_SPEED`] at most.
    pub fn replay_slowly(&mut self) {
        self.reset();
        self.guide.replay();
        self.set_speed(self.speed.min(REPLAY_SPEED));
        self.playing = !self.stale();
    }

    /// The lesson's explanation of the brake it paused before.
    pub fn lesson_note(&self) -> Option<&str> {
        self.lesson_note.as_deref()
    }

    /// In lesson mode, after a frame that started at `t_before`: pauses
    /// just before the first brake that began since, with its lesson.
    pub(super) fn pause_for_lesson(&mut self, t_before: f64) {
        if !self.lesson {
            return;
        }
        if let Some(onset) = self.brake_onset_after(t_before) {
            // Show the instant just before the brake: link 1 still moves.
            self.playing = false;
            self.scrub = Some(Scrub {
                t: onset.t,
                old_side: true,
            });
            self.lesson_note = Some(brake_lesson(&self.running.params, &onset.state));
        }
    }

    /// The last recorded sample before the first brake onset strictly
    /// after `t` (the trace keeps the old mode's row at each switch), if
    /// one started. Strictly: after a pause at a brake the frame starts at
    /// the brake's own instant, and that brake has been shown (Play used
    /// to pause there again, for ever).
    fn brake_onset_after(&self, t: f64) -> Option<Sample> {
        let new: Vec<_> = self.live.trace().between(t, f64::INFINITY).collect();
        new.windows(2)
            .find(|w| w[1].t > t && w[1].mode.is_brake() && !w[0].mode.is_brake())
            .map(|w| *w[0])
    }
}

/// The lesson's line, shown paused just before a brake at state `s`.
pub fn brake_lesson(p: &Params, s: &State) -> String {
    format!(
        "Next: a brake. Link 1 turns at θ̇1 = {:+.3} rad/s and is about to be stopped. \
         Eq. (19) predicts link 2 loses {:.4} J and eq. (17) that its relative speed jumps \
         to θ̇2(+) = {:+.3} rad/s. Press Play and watch E2 drop by that much.",
        s.th1d,
        -impulse::stop_energy_change(p, s),
        impulse::theta2d_after_stop(p, s),
    )
}
