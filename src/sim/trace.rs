//! A bounded history of samples: every sample is kept up to `capacity`,
//! then the oldest are dropped (and counted), so memory stays bounded
//! however long a run goes and a reader can say what is missing.

use std::collections::VecDeque;
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};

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

/// Source of [`Trace::revision`]s, unique in the process.
static REVISIONS: AtomicU64 = AtomicU64::new(0);

fn next_revision() -> u64 {
    REVISIONS.fetch_add(1, Ordering::Relaxed)
}

/// A ring buffer of [`Sample`]s. Samples have a run-wide index (0 for the
/// first ever pushed), which stays put when older samples are dropped, so
/// a reader caching something per sample (the plots' min/max pyramid) can
/// follow the trace incrementally while its [`Trace::revision`] holds.
#[derive(Debug)]
pub struct Trace {
    samples: VecDeque<Sample>,
    capacity: usize,
    /// Samples dropped from the front: the run-wide index of the first kept.
    dropped: usize,
    /// Changes whenever the trace changes other than by pushing (a
    /// truncation, a clone): what was read of it before may be stale.
    revision: u64,
}

impl Clone for Trace {
    /// A copy with its own revision: the two may diverge.
    fn clone(&self) -> Self {
        Self {
            samples: self.samples.clone(),
            capacity: self.capacity,
            dropped: self.dropped,
            revision: next_revision(),
        }
    }
}

impl Trace {
    /// A trace holding at most `capacity` samples (at least one). Memory
    /// grows with the samples held, not with the capacity.
    pub fn with_capacity(capacity: usize) -> Self {
        Self {
            samples: VecDeque::new(),
            capacity: capacity.max(1),
            dropped: 0,
            revision: next_revision(),
        }
    }

    /// Appends `s`, dropping the oldest sample once full.
    pub fn push(&mut self, s: Sample) {
        let len = self.samples.len();
        if len == self.capacity {
            self.samples.pop_front();
            self.dropped += 1;
        } else if len == self.samples.capacity() {
            // Grow by doubling, but never past the capacity (a plain push
            // would round a 600 000 budget up to 2^20 samples).
            self.samples
                .reserve_exact(len.max(1024).min(self.capacity - len));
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

    /// The most samples held.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Bytes the samples take on the heap (what the trace costs as it
    /// grows towards its capacity).
    pub fn heap_bytes(&self) -> usize {
        self.samples.capacity() * std::mem::size_of::<Sample>()
    }

    /// How many of the oldest samples were dropped to stay within the
    /// capacity (0 while every sample of the run is held).
    pub fn dropped(&self) -> usize {
        self.dropped
    }

    /// See the field: equal revisions mean only pushes (and the drops
    /// they caused) happened in between.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// The sample of run-wide index `i` (see [`Trace::dropped`]), if held.
    pub fn get(&self, i: usize) -> Option<&Sample> {
        self.samples.get(i.checked_sub(self.dropped)?)
    }

    /// The run-wide indices of the samples with t0 ≤ t ≤ t1, by bisection.
    pub fn span(&self, t0: f64, t1: f64) -> Range<usize> {
        let a = self.samples.partition_point(|s| s.t < t0);
        let b = self.samples.partition_point(|s| s.t <= t1).max(a);
        self.dropped + a..self.dropped + b
    }

    /// The held samples of run-wide indices `span`, oldest first (a slice
    /// of the deque, not a walk from its start).
    pub fn range(
        &self,
        span: Range<usize>,
    ) -> impl DoubleEndedIterator<Item = &Sample> + ExactSizeIterator {
        let len = self.samples.len();
        let a = span.start.saturating_sub(self.dropped).min(len);
        let b = span.end.saturating_sub(self.dropped).clamp(a, len);
        self.samples.range(a..b)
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
        let r = self.span(t0, t1);
        self.samples
            .range(r.start - self.dropped..r.end - self.dropped)
    }

    /// The first sample after `t`.
    pub fn after(&self, t: f64) -> Option<&Sample> {
        let i = self.samples.partition_point(|s| s.t <= t);
        self.samples.get(i)
    }

    /// Drops every sample later than `t` (for re-simulating from there).
    pub fn truncate_after(&mut self, t: f64) {
        let i = self.samples.partition_point(|s| s.t <= t);
        if i < self.samples.len() {
            self.samples.truncate(i);
            self.revision = next_revision();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(t: f64) -> Sample {
        Sample {
            t,
            state: State::default(),
            u: [0.0; 2],
            e2: 0.0,
            mode: ModeId::PASSIVE,
            law: Law::NONE,
            estimate_error: None,
        }
    }

    #[test]
    fn keeps_only_the_newest_samples() {
        let mut tr = Trace::with_capacity(3);
        let rev = tr.revision();
        for i in 0..10 {
            tr.push(at(i as f64));
        }
        assert_eq!(tr.len(), 3);
        assert_eq!((tr.dropped(), tr.revision()), (7, rev));
        let ts: Vec<f64> = tr.iter().map(|s| s.t).collect();
        assert_eq!(ts, vec![7.0, 8.0, 9.0]);
        assert_eq!(tr.get(8).map(|s| s.t), Some(8.0));
        assert_eq!(tr.get(6), None);
        assert_eq!(tr.span(7.5, 9.0), 8..10);
        assert_eq!(tr.span(8.0, 8.0), 8..9, "both ends inclusive");
        assert_eq!(tr.last().map(|s| s.t), Some(9.0));
        assert_eq!(tr.at_or_before(8.5).map(|s| s.t), Some(8.0));
        assert_eq!(tr.at_or_before(6.0), None);
        assert_eq!(tr.after(8.0).map(|s| s.t), Some(9.0));
        let b: Vec<f64> = tr.between(7.5, 9.0).map(|s| s.t).collect();
        assert_eq!(b, vec![8.0, 9.0]);
        assert_eq!(tr.between(9.5, 1.0).count(), 0);
        tr.truncate_after(9.0);
        assert_eq!(
            (tr.len(), tr.revision()),
            (3, rev),
            "nothing after: no edit"
        );
        tr.truncate_after(7.5);
        assert_eq!(tr.len(), 1);
        assert!(!tr.is_empty() && Trace::with_capacity(3).is_empty());
        assert_ne!(tr.revision(), rev, "a truncation is not a push");
        assert_ne!(tr.clone().revision(), tr.revision());
    }

    #[test]
    fn memory_grows_with_the_samples_not_past_the_capacity() {
        let mut tr = Trace::with_capacity(5000);
        assert_eq!(tr.samples.capacity(), 0);
        for i in 0..6000 {
            tr.push(at(i as f64));
            assert!(tr.samples.capacity() <= 5000);
        }
        assert_eq!((tr.len(), tr.dropped()), (5000, 1000));
        assert_eq!(tr.capacity(), 5000);
        let bytes = tr.samples.capacity() * std::mem::size_of::<Sample>();
        assert_eq!(tr.heap_bytes(), bytes);
        assert!(bytes >= 5000 * std::mem::size_of::<Sample>());
    }
}
