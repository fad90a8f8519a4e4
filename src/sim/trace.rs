//! A bounded history of samples: the newest `capacity` are kept, so memory
//! stays flat however long a run goes.

use std::collections::VecDeque;

use crate::control::{Law, ModeId};
use crate::model::State;

/// One recorded instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// The plant's state (not what a noisy controller measured).
    pub state: State,
    /// Inputs (u1 N, u2 N·m) at this instant.
    pub u: [f64; 2],
    /// Link 2's energy E2 (J).
    pub e2: f64,
    /// The controller's mode when the sample was taken.
    pub mode: ModeId,
    /// The law that produced `u` (the CSV's `law` column).
    pub law: Law,
    /// The controller's state estimate − the true state here, when it runs
    /// on an observer (the CSV's `err_*` columns): recorded, never fed back.
    pub estimate_error: Option<[f64; 6]>,
}

/// A ring buffer of [`Sample`]s.
#[derive(Clone, Debug)]
pub struct Trace {
    samples: VecDeque<Sample>,
    capacity: usize,
}

impl Trace {
    /// A trace holding at most `capacity` samples (at least one).
    pub fn with_capacity(capacity: usize) -> Self {
        let capacity = capacity.max(1);
        Self {
            samples: VecDeque::with_capacity(capacity),
            capacity,
        }
    }

    /// Appends `s`, dropping the oldest sample once full.
    pub fn push(&mut self, s: Sample) {
        if self.samples.len() == self.capacity {
            self.samples.pop_front();
        }
        self.samples.push_back(s);
    }

    /// Samples held (at most the capacity).
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// No sample yet.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Oldest to newest.
    pub fn iter(&self) -> impl DoubleEndedIterator<Item = &Sample> + ExactSizeIterator {
        self.samples.iter()
    }

    /// The newest sample.
    pub fn last(&self) -> Option<&Sample> {
        self.samples.back()
    }

    /// The newest sample at or before `t` (samples are in time order).
    pub fn at_or_before(&self, t: f64) -> Option<&Sample> {
        let i = self.samples.partition_point(|s| s.t <= t);
        i.checked_sub(1).map(|i| &self.samples[i])
    }

    /// The samples with t0 ≤ t ≤ t1, found by bisection.
    pub fn between(&self, t0: f64, t1: f64) -> impl DoubleEndedIterator<Item = &Sample> {
        let a = self.samples.partition_point(|s| s.t < t0);
        let b = self.samples.partition_point(|s| s.t <= t1).max(a);
        self.samples.range(a..b)
    }

    /// The first sample after `t`.
    pub fn after(&self, t: f64) -> Option<&Sample> {
        let i = self.samples.partition_point(|s| s.t <= t);
        self.samples.get(i)
    }

    /// Drops every sample later than `t` (for re-simulating from there).
    pub fn truncate_after(&mut self, t: f64) {
        let i = self.samples.partition_point(|s| s.t <= t);
        self.samples.truncate(i);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_only_the_newest_samples() {
        let mut tr = Trace::with_capacity(3);
        for i in 0..10 {
            tr.push(Sample {
                t: i as f64,
                state: State::default(),
                u: [0.0; 2],
                e2: 0.0,
                mode: ModeId::Passive,
                law: Law::None,
                estimate_error: None,
            });
        }
        assert_eq!(tr.len(), 3);
        let ts: Vec<f64> = tr.iter().map(|s| s.t).collect();
        assert_eq!(ts, vec![7.0, 8.0, 9.0]);
        assert_eq!(tr.at_or_before(8.5).map(|s| s.t), Some(8.0));
        assert_eq!(tr.at_or_before(6.0), None);
        assert_eq!(tr.after(8.0).map(|s| s.t), Some(9.0));
        let b: Vec<f64> = tr.between(7.5, 9.0).map(|s| s.t).collect();
        assert_eq!(b, vec![8.0, 9.0]);
        assert_eq!(tr.between(9.5, 1.0).count(), 0);
        tr.truncate_after(7.5);
        assert_eq!(tr.len(), 1);
    }
}
