//! What a dropped file brings into the session: a scenario and its speed,
//! or a recorded trajectory replayed as the ghost.

use crate::sim::{share, Sample, Trace};

use super::Session;

impl Session {
    /// Runs an imported scenario at its speed; `notice` is what the file
    /// could not restore. A recording (or a rig log) replayed so far
    /// stops, and a rig log's fit is forgotten.
    pub fn load_shared(&mut self, shared: share::Shared, notice: Vec<String>) {
        self.edit = shared.scenario;
        self.speed = shared.speed;
        self.recorded = None;
        self.rig = None;
        self.restart();
        self.notice = notice;
    }

    /// Replays `rows` as the ghost: the live run restarts from the
    /// recording's first state, both clocks from zero (a rig log's
    /// comparison ends: its scenario is the one before its drop).
    pub fn load_recording(&mut self, rows: Vec<Sample>) {
        self.close_rig_fit();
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

    /// Shows `line` (a refused file's) in the notice until dismissed; the
    /// same line again is shown once.
    pub fn tell(&mut self, line: String) {
        if !self.notice.contains(&line) {
            self.notice.push(line);
        }
    }

    /// The imported trajectory being replayed, if any.
    pub fn recording(&self) -> Option<&Trace> {
        self.recorded.as_ref()
    }
}
