//! Every moment visible at any frame rate. A slow machine paints a few
//! frames a second: at 3 fps a 0.27 s pump is one frame and an 8 ms brake
//! none, and a caption that follows the mode is gone before it is read.
//!
//! - The caption latches: a new mode's caption replaces the one on screen
//!   only once that has been up [`CAPTION_MIN`] of wall time.
//! - Guided playback (lesson mode, and the page's first swing-up until the
//!   first catch): the view stops at each mode switch and stays there until
//!   the new mode's caption has been painted for [`SWITCH_HOLD`]; a
//!   manoeuvre (pump or removal) advances by at most a [`MANOEUVRE_FRAMES`]th
//!   of its length per frame, so it gets that many frames at any rate.
//!
//! Only the view's pace changes: the simulation is the same run. A push or
//! a drag ends the first run's guidance (the run must answer the hand at
//! once), and a drag held in lesson mode is never frozen.

use crate::control::{ModeId, Role};

/// Least wall time (s) a caption stays on screen while the run plays.
pub const CAPTION_MIN: f64 = 1.5;
/// Least wall time (s) a switch's frame is held with its caption (guided).
pub const SWITCH_HOLD: f64 = 0.4;
/// Frames a manoeuvre is spread over at least (guided): one more than the
/// six promised, as its length is foreseen on a copy of the run and a
/// hand may change it.
pub const MANOEUVRE_FRAMES: f64 = 7.0;

/// How far ahead (s) a manoeuvre's length is foreseen.
pub const FORESIGHT: f64 = 2.0;

/// The caption on screen and when it first was.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Latched {
    mode: ModeId,
    since: f64,
}

/// The caption's latch and the guided pace.
#[derive(Clone, Debug)]
pub struct Guide {
    caption: Option<Latched>,
    /// The page's first swing-up is still under way (guided by default).
    first_run: bool,
    /// Most simulated time a frame may advance in this manoeuvre (s).
    cap: Option<f64>,
    /// The live time last seen: a run that went back was restarted.
    last_t: f64,
    /// A brake passed while another caption was up: shown next.
    missed: Option<ModeId>,
}

impl Default for Guide {
    fn default() -> Self {
        Self {
            caption: None,
            first_run: false,
            cap: None,
            last_t: 0.0,
            missed: None,
        }
    }
}

impl Guide {
    /// The mode whose caption is on screen for a live run in `mode`, at
    /// wall time `now`, while it plays.
    /// `passed` is a brake the run went through since the last frame (an
    /// 8 ms brake is rarely the mode at a frame's instant): while another
    /// caption is up it waits, and shows once that one has had its time.
    pub fn caption(&mut self, mode: ModeId, passed: Option<ModeId>, now: f64) -> ModeId {
        if let Some(b) = passed.filter(|b| *b != mode) {
            if self.caption.is_some_and(|c| c.mode != b) {
                self.missed = Some(b);
            }
        }
        match self.caption {
            Some(c) if (c.mode == mode && self.missed.is_none()) || now - c.since < CAPTION_MIN => {
                c.mode
            }
            _ => {
                let shown = self.missed.take().unwrap_or(mode);
                self.caption = Some(Latched {
                    mode: shown,
                    since: now,
                });
                shown
            }
        }
    }

    /// A new run from t = 0: the old run's caption and manoeuvre cap go
    /// with it (its caption stayed up to [`CAPTION_MIN`] over the new run).
    pub fn restart(&mut self) {
        self.caption = None;
        self.cap = None;
        self.missed = None;
    }

    /// The run starts again from t = 0 to be watched: guided again until
    /// its first catch, whatever ended the guidance before.
    pub fn replay(&mut self) {
        self.restart();
        self.first_run = true;
        self.last_t = 0.0;
    }

    /// Paused (or scrubbed): the caption says what is on screen now.
    pub fn still(&mut self, mode: ModeId, now: f64) {
        self.caption = Some(Latched { mode, since: now });
    }

    /// The caption latched, if any.
    pub fn latched(&self) -> Option<ModeId> {
        self.caption.map(|c| c.mode)
    }

    /// Whether this frame stays where it is: guided, the caption is not yet
    /// the live `mode`'s, or has been up less than [`SWITCH_HOLD`].
    pub fn holds(&self, mode: ModeId, now: f64) -> bool {
        self.caption
            .is_some_and(|c| c.mode != mode || now - c.since < SWITCH_HOLD)
    }

    /// Guide the run from here until its first catch.
    pub fn first_run_on(&mut self) {
        self.first_run = true;
    }

    /// The user pushes or drags: the run answers at once, unguided.
    pub fn hand_acts(&mut self) {
        self.first_run = false;
    }

    /// Whether the page's first swing-up is still being guided at wall
    /// time `now`; `t` is the live time, `mode` its mode. A catch (once
    /// held on screen), a failure or a restart (the live time went back)
    /// ends it.
    pub fn first_run(&mut self, t: f64, mode: ModeId, failed: bool, now: f64) -> bool {
        // The catch's own switch is still shown and held.
        // A method without manoeuvres has nothing to guide.
        let caught = matches!(mode.role(), Role::Balance | Role::Pumping) && !self.holds(mode, now);
        if t < self.last_t || caught || failed {
            self.first_run = false;
        }
        self.last_t = t;
        self.first_run
    }

    /// The view stopped at a switch into `mode`; `left` is how long the
    /// mode would last (foreseen), asked only for a mode [`spread`] over
    /// frames.
    pub fn switched(&mut self, mode: ModeId, left: impl FnOnce() -> f64) {
        self.cap = spread(mode).then(|| left() / MANOEUVRE_FRAMES);
    }

    /// `dt` limited to this manoeuvre's share per frame.
    pub fn limit(&self, dt: f64) -> f64 {
        self.cap.map_or(dt, |c| dt.min(c))
    }
}

/// A mode the guided view spreads over [`MANOEUVRE_FRAMES`] frames: a
/// manoeuvre, the final swing of link 2 to the top (it got one to three
/// frames, the moment a class waits for), and a planned swing-up followed
/// to its catch (the optimal one's whole swing-up: 0.14 s from the
/// paper's start).
pub fn spread(mode: ModeId) -> bool {
    is_manoeuvre(mode) || matches!(mode.role(), Role::Final | Role::Track)
}

/// A rest-to-rest manoeuvre of link 1: a pump or a removal.
pub fn is_manoeuvre(mode: ModeId) -> bool {
    mode.role().is_manoeuvre()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::Mode;

    const PUMP: ModeId = Mode::PumpCcw.id();
    const BRAKE: ModeId = Mode::Brake.id();
    const HOLD: ModeId = Mode::Hold.id();

    #[test]
    fn a_caption_stays_up_its_minimum_then_shows_the_mode_of_now() {
        let mut g = Guide::default();
        assert_eq!(g.caption(PUMP, None, 0.0), PUMP);
        assert_eq!(g.caption(HOLD, None, 1.4), PUMP);
        assert_eq!(g.caption(HOLD, None, 1.5), HOLD);
        assert_eq!(g.caption(HOLD, None, 1.6), HOLD);
    }

    #[test]
    fn a_brake_passed_between_frames_is_captioned_once_the_latch_frees() {
        let mut g = Guide::default();
        assert_eq!(g.caption(PUMP, None, 0.0), PUMP);
        // The 8 ms brake fell between two frames: it waits its turn.
        assert_eq!(g.caption(HOLD, Some(BRAKE), 0.3), PUMP);
        assert_eq!(g.caption(HOLD, None, 1.5), BRAKE);
        assert_eq!(g.caption(HOLD, None, 2.9), BRAKE);
        assert_eq!(g.caption(HOLD, None, 3.0), HOLD);
        // Passed while its own caption is up: nothing waits.
        assert_eq!(g.caption(BRAKE, None, 5.0), BRAKE);
        assert_eq!(g.caption(HOLD, Some(BRAKE), 5.1), BRAKE);
        assert_eq!(g.caption(HOLD, None, 6.5), HOLD);
        // A restart forgets it.
        g.caption(HOLD, Some(BRAKE), 7.0);
        g.restart();
        assert_eq!(g.caption(PUMP, None, 7.1), PUMP);
    }

    #[test]
    fn a_switch_is_held_until_its_caption_has_been_up_the_hold() {
        let mut g = Guide::default();
        g.caption(PUMP, None, 0.0);
        assert!(g.holds(BRAKE, 0.5), "the pump's caption is still up");
        assert_eq!(g.caption(BRAKE, None, 1.6), BRAKE);
        assert!(g.holds(BRAKE, 1.9));
        assert!(!g.holds(BRAKE, 2.01));
    }

    #[test]
    fn a_manoeuvre_is_spread_over_its_frames_and_other_modes_are_not() {
        let mut g = Guide::default();
        g.switched(PUMP, || 0.28);
        assert!((g.limit(1.0) - 0.04).abs() < 1e-12);
        assert_eq!(g.limit(0.01), 0.01);
        g.switched(BRAKE, || unreachable!("a brake is not foreseen"));
        assert_eq!(g.limit(1.0), 1.0);
    }

    #[test]
    fn the_first_run_ends_at_the_catch_a_failure_or_a_restart() {
        let on = || {
            let mut g = Guide::default();
            g.first_run_on();
            g
        };
        assert!(
            !Guide::default().first_run(0.5, PUMP, false, 0.0),
            "off unless asked"
        );
        let mut g = on();
        assert!(g.first_run(0.5, PUMP, false, 0.0));
        assert!(!g.first_run(0.2, PUMP, false, 0.0), "restarted");
        let mut g = on();
        assert!(!g.first_run(1.7, Mode::Lqr.id(), false, 0.0));
        assert!(!g.first_run(1.8, PUMP, false, 0.0), "stays ended");
        assert!(!on().first_run(0.1, PUMP, true, 0.0));
        let mut g = on();
        g.hand_acts();
        assert!(!g.first_run(0.1, PUMP, false, 0.0), "a hand ends it");
    }
}
