//! Playback pace: how much simulated time a frame advances, and the speed
//! actually achieved (the simulation may fall behind on a slow machine).
//!
//! A slow frame advances by its whole duration × speed, however slow the
//! frame rate: only a real pause (a gap longer than [`PAUSE_GAP`], e.g. a
//! hidden browser tab, which gets no frames) drops time.

use std::collections::VecDeque;

/// Wall-clock gaps longer than this (s) are a pause, not a slow frame: a
/// hidden tab's, not a software-rendered page's paced frame (the pool's
/// 1 s gap and the frame's own drawing).
pub const PAUSE_GAP: f64 = 2.0;
/// Wall seconds over which the achieved speed is measured.
const WINDOW: f64 = 2.0;
/// The achieved speed is shown when it is off by more than this fraction.
const TOLERANCE: f64 = 0.05;

/// Simulated seconds for a frame that took `wall_dt` seconds.
pub fn sim_dt(wall_dt: f64, speed: f64) -> f64 {
    if wall_dt.is_finite() && wall_dt > 0.0 && wall_dt <= PAUSE_GAP {
        wall_dt * speed
    } else {
        0.0
    }
}

/// Recent (wall time, simulated time) pairs while playing.
#[derive(Clone, Debug, Default)]
pub struct Pace {
    history: VecDeque<(f64, f64)>,
}

impl Pace {
    /// Forget the history (on pause, restart, scrub, or a speed change).
    pub fn reset(&mut self) {
        self.history.clear();
    }

    /// Records the simulated time `sim_t` reached at wall time `wall`.
    pub fn record(&mut self, wall: f64, sim_t: f64) {
        if self
            .history
            .back()
            .is_some_and(|(w, _)| wall - w > PAUSE_GAP)
        {
            self.history.clear();
        }
        self.history.push_back((wall, sim_t));
        while self
            .history
            .front()
            .is_some_and(|(w, _)| wall - w > WINDOW && self.history.len() > 2)
        {
            self.history.pop_front();
        }
    }

    /// Simulated seconds per wall second over the last [`WINDOW`], once at
    /// least half of it has been seen.
    pub fn achieved(&self) -> Option<f64> {
        let (&(w0, s0), &(w1, s1)) = (self.history.front()?, self.history.back()?);
        (w1 - w0 >= 0.5 * WINDOW).then(|| (s1 - s0) / (w1 - w0))
    }

    /// The achieved speed, if it differs from `chosen` noticeably.
    pub fn off_by(&self, chosen: f64) -> Option<f64> {
        self.achieved()
            .filter(|a| (a / chosen - 1.0).abs() > TOLERANCE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slow_frames_keep_the_speed_and_a_pause_drops_time() {
        for fps in [2.0, 6.0, 60.0] {
            assert!((sim_dt(1.0 / fps, 0.5) - 0.5 / fps).abs() < 1e-12);
        }
        assert_eq!(sim_dt(5.0, 0.5), 0.0);
        assert_eq!(sim_dt(f64::NAN, 0.5), 0.0);
    }

    #[test]
    fn the_achieved_speed_is_measured_over_the_window() {
        let mut p = Pace::default();
        for i in 0..=30 {
            let w = i as f64 / 10.0;
            p.record(w, 0.25 * w);
        }
        assert!((p.achieved().unwrap() - 0.25).abs() < 1e-9);
        assert!(p.off_by(0.5).is_some() && p.off_by(0.25).is_none());
        p.reset();
        assert!(p.achieved().is_none());
    }
}
