//! A method's mode switches, with their reasons: the first [`ModeEvent::LOG`]
//! kept for the views and the CSV, every one counted, the latest always at
//! hand (a rig's status line asks why the mode is what it is, however long
//! the run).

use super::ModeId;

/// A mode switch, with the reason it happened.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeEvent {
    /// When (s).
    pub t: f64,
    /// The mode left.
    pub from: ModeId,
    /// The mode entered.
    pub to: ModeId,
    /// Why, in words.
    pub reason: &'static str,
}

impl ModeEvent {
    /// Switches a method keeps: the first this many (a bounded log).
    pub const LOG: usize = 4096;
}

/// The switches of one run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EventLog {
    kept: Vec<ModeEvent>,
    count: u64,
    last: Option<ModeEvent>,
}

impl EventLog {
    /// Records the switch from `from` to `to` at `t`: kept while the log
    /// has room, counted and remembered as the latest in any case.
    pub fn keep(&mut self, t: f64, from: ModeId, to: ModeId, reason: &'static str) {
        let e = ModeEvent {
            t,
            from,
            to,
            reason,
        };
        if self.kept.len() < ModeEvent::LOG {
            self.kept.push(e);
        }
        self.count += 1;
        self.last = Some(e);
    }

    /// The switches kept, oldest first.
    pub fn events(&self) -> &[ModeEvent] {
        &self.kept
    }

    /// Every switch so far, including those past the log's room.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// The latest switch.
    pub fn last(&self) -> Option<&ModeEvent> {
        self.last.as_ref()
    }

    /// Takes the whole log's room now, so that no later switch allocates
    /// (a real-time loop).
    pub fn reserve(&mut self) {
        self.kept.reserve_exact(ModeEvent::LOG - self.kept.len());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_latest_switch_outlives_the_kept_ones() {
        let mut log = EventLog::default();
        log.reserve();
        let room = log.kept.capacity();
        for k in 0..ModeEvent::LOG + 3 {
            log.keep(k as f64, ModeId::HELD, ModeId::PASSIVE, "why");
        }
        assert_eq!(log.events().len(), ModeEvent::LOG);
        assert_eq!(log.count(), ModeEvent::LOG as u64 + 3);
        assert_eq!(log.last().map(|e| e.t), Some((ModeEvent::LOG + 2) as f64));
        assert_eq!(log.kept.capacity(), room, "reserved once");
    }
}
