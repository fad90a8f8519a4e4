//! The plots' decimation, kept up as samples arrive, so a frame costs the
//! points it draws, not the samples of the run: per series, a pyramid of
//! min/max nodes over the trace's run-wide sample indices (level k holds
//! blocks of `BLOCK << k` samples). A span is cut into buckets of a power
//! of two samples aligned to the run (so a rolling window's points do not
//! shimmer), each bucket's first minimum and maximum read from a few nodes
//! and at most `2 BLOCK` samples at its ends. Spans short enough for
//! buckets under `BLOCK` samples are scanned as before ([`scan`]).

use std::collections::VecDeque;
use std::ops::Range;

use crate::sim::{Sample, Trace};

/// A plotted value of a sample.
pub type Value = fn(&Sample) -> f64;

/// Points drawn per series at most (two per bucket), besides the last
/// sample and the two part buckets at a span's ends.
pub const MAX_POINTS: usize = 1200;

/// Samples in a node of the lowest level: smaller buckets are scanned.
const BLOCK: usize = 16;

/// A run of samples' first minimum and first maximum: (run-wide index,
/// value).
#[derive(Clone, Copy, Debug)]
struct Extremes {
    lo: (usize, f64),
    hi: (usize, f64),
}

impl Extremes {
    fn one(i: usize, v: f64) -> Self {
        Self {
            lo: (i, v),
            hi: (i, v),
        }
    }

    /// With `later` (the samples after these): ties keep the earlier.
    fn then(self, later: Self) -> Self {
        Self {
            lo: if later.lo.1 < self.lo.1 {
                later.lo
            } else {
                self.lo
            },
            hi: if later.hi.1 > self.hi.1 {
                later.hi
            } else {
                self.hi
            },
        }
    }
}

/// One level: consecutive nodes, the first of index `first`.
#[derive(Clone, Debug, Default)]
struct Level {
    first: usize,
    nodes: VecDeque<Extremes>,
}

impl Level {
    fn get(&self, j: usize) -> Option<&Extremes> {
        self.nodes.get(j.checked_sub(self.first)?)
    }
}

/// One series' pyramid over one trace, valid while the trace's revision
/// is the one it was built on.
#[derive(Clone, Debug)]
pub struct Pyramid {
    value: Value,
    revision: Option<u64>,
    /// Run-wide indices below this are folded in.
    built: usize,
    /// The lowest-level block being filled, if it was from its start.
    pending: Option<Extremes>,
    levels: Vec<Level>,
}

impl Pyramid {
    pub fn new(value: Value) -> Self {
        Self {
            value,
            revision: None,
            built: 0,
            pending: None,
            levels: Vec::new(),
        }
    }

    /// Folds in what `trace` gained since the last call (all of it after
    /// a truncation or for another trace) and forgets what it dropped.
    pub fn update(&mut self, trace: &Trace) {
        let start = trace.dropped();
        if self.revision != Some(trace.revision()) {
            *self = Self::new(self.value);
            self.revision = Some(trace.revision());
            self.built = start;
        }
        if self.built < start {
            self.built = start;
            self.pending = None;
        }
        for (k, level) in self.levels.iter_mut().enumerate() {
            let size = BLOCK << k;
            while !level.nodes.is_empty() && level.first * size < start {
                level.nodes.pop_front();
                level.first += 1;
            }
        }
        let end = start + trace.len();
        for i in self.built..end {
            let s = trace
                .get(i)
                .expect("held: between the first kept and the last");
            let e = Extremes::one(i, (self.value)(s));
            self.pending = if i.is_multiple_of(BLOCK) {
                Some(e)
            } else {
                self.pending.map(|p| p.then(e))
            };
            if (i + 1).is_multiple_of(BLOCK) {
                if let Some(block) = self.pending.take() {
                    self.push(0, i / BLOCK, block);
                }
            }
        }
        self.built = end;
    }

    /// Node `j` of level `k`, and the nodes above it it completes.
    fn push(&mut self, k: usize, j: usize, e: Extremes) {
        if self.levels.len() == k {
            self.levels.push(Level::default());
        }
        let level = &mut self.levels[k];
        if level.nodes.is_empty() {
            level.first = j;
        }
        // Contiguous: a level loses only its oldest nodes, and only what
        // is unbuilt is dropped from the trace (then every node goes).
        debug_assert_eq!(level.first + level.nodes.len(), j);
        level.nodes.push_back(e);
        let pair = (!j.is_multiple_of(2))
            .then(|| level.get(j - 1).copied())
            .flatten();
        if let Some(left) = pair {
            self.push(k + 1, j / 2, left.then(e));
        }
    }

    /// The extremes of run-wide indices `a..b` (all held, `b` at most what
    /// was folded in): the largest aligned nodes that fit, samples where
    /// none does.
    fn extremes(&self, trace: &Trace, a: usize, b: usize) -> Extremes {
        let mut acc: Option<Extremes> = None;
        let mut p = a;
        while p < b {
            let node = (0..self.levels.len()).rev().find_map(|k| {
                let size = BLOCK << k;
                (p.is_multiple_of(size) && p + size <= b)
                    .then(|| self.levels[k].get(p / size).map(|e| (*e, size)))
                    .flatten()
            });
            let (e, n) = node.unwrap_or_else(|| {
                let s = trace.get(p).expect("held");
                (Extremes::one(p, (self.value)(s)), 1)
            });
            acc = Some(acc.map_or(e, |x| x.then(e)));
            p += n;
        }
        acc.expect("a non-empty run")
    }

    /// The points of run-wide indices `span` of `trace` (after
    /// [`Pyramid::update`] on it): at most two per bucket, each bucket's
    /// first minimum and first maximum in time order, and the last sample.
    pub fn points(&self, trace: &Trace, span: Range<usize>) -> Vec<[f64; 2]> {
        let bucket = span.len().div_ceil(MAX_POINTS / 2).max(1);
        if bucket < BLOCK {
            return scan(trace.range(span), self.value);
        }
        let size = bucket.next_power_of_two();
        let mut pts = Vec::with_capacity(MAX_POINTS + 5);
        let point = |(i, v): (usize, f64)| [trace.get(i).expect("held").t, v];
        let mut a = span.start;
        while a < span.end {
            let b = ((a / size + 1) * size).min(span.end);
            let e = self.extremes(trace, a, b);
            let (first, second) = if e.lo.0 <= e.hi.0 {
                (e.lo, e.hi)
            } else {
                (e.hi, e.lo)
            };
            pts.push(point(first));
            if second.0 != first.0 {
                pts.push(point(second));
            }
            a = b;
        }
        push_last(&mut pts, trace.get(span.end - 1), self.value);
        pts
    }
}

/// The full scan: `samples` in buckets of `len / (MAX_POINTS / 2)` from the
/// first, each bucket's first minimum and maximum in time order, and the
/// last sample, so a brake's spike survives however long the span. One
/// pass, in the trace's order: the samples are read once, not collected.
pub fn scan<'a>(samples: impl ExactSizeIterator<Item = &'a Sample>, f: Value) -> Vec<[f64; 2]> {
    let bucket = samples.len().div_ceil(MAX_POINTS / 2).max(1);
    let mut pts: Vec<[f64; 2]> = Vec::with_capacity(MAX_POINTS + 1);
    // Position in the bucket, and its first minimum and maximum as
    // (position, [t, value]).
    let mut k = 0;
    let (mut lo, mut hi) = ((0, [0.0; 2]), (0, [0.0; 2]));
    let mut flush = |lo: (usize, [f64; 2]), hi: (usize, [f64; 2])| {
        let (a, b) = if lo.0 <= hi.0 { (lo, hi) } else { (hi, lo) };
        pts.push(a.1);
        if b.0 != a.0 {
            pts.push(b.1);
        }
    };
    let mut last = None;
    for s in samples {
        let v = f(s);
        if k == 0 {
            (lo, hi) = ((0, [s.t, v]), (0, [s.t, v]));
        } else {
            if v < lo.1[1] {
                lo = (k, [s.t, v]);
            }
            if v > hi.1[1] {
                hi = (k, [s.t, v]);
            }
        }
        k += 1;
        if k == bucket {
            flush(lo, hi);
            k = 0;
        }
        last = Some(s);
    }
    if k > 0 {
        flush(lo, hi);
    }
    push_last(&mut pts, last, f);
    pts
}

/// The span's last sample, unless the last point is it already.
fn push_last(pts: &mut Vec<[f64; 2]>, last: Option<&Sample>, f: Value) {
    if let Some(last) = last.filter(|l| pts.last().is_some_and(|p| p[0] < l.t)) {
        pts.push([last.t, f(last)]);
    }
}

/// The plots' pyramids, one per series and trace role (live or ghost),
/// kept between frames.
#[derive(Clone, Debug, Default)]
pub struct Pyramids(Vec<((bool, &'static str), Pyramid)>);

impl Pyramids {
    /// The points of `span` of `trace` for the series `name` (of the ghost
    /// if `ghost`), its pyramid brought up to date first.
    pub fn points(
        &mut self,
        (ghost, name): (bool, &'static str),
        trace: &Trace,
        span: Range<usize>,
        value: Value,
    ) -> Vec<[f64; 2]> {
        let i = match self.0.iter().position(|(k, _)| *k == (ghost, name)) {
            Some(i) => i,
            None => {
                self.0.push(((ghost, name), Pyramid::new(value)));
                self.0.len() - 1
            }
        };
        let p = &mut self.0[i].1;
        p.update(trace);
        if span.is_empty() {
            return Vec::new();
        }
        p.points(trace, span)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{Law, ModeId};
    use crate::model::State;

    fn sample(t: f64, u1: f64) -> Sample {
        Sample {
            t,
            state: State::default(),
            u: [u1, 0.0],
            e2: 0.0,
            mode: ModeId::PASSIVE,
            law: Law::NONE,
            estimate_error: None,
        }
    }

    fn u1(s: &Sample) -> f64 {
        s.u[0]
    }

    /// A repeatable jumble.
    fn jumble(i: usize) -> f64 {
        ((i as u64).wrapping_mul(6364136223846793005) >> 44) as f64
    }

    /// The same buckets (aligned to the run, a power of two samples) by
    /// brute force over the samples; the full scan for small buckets.
    fn brute(trace: &Trace, span: Range<usize>) -> Vec<[f64; 2]> {
        let bucket = span.len().div_ceil(MAX_POINTS / 2);
        if bucket < BLOCK {
            return scan(span.map(|i| trace.get(i).unwrap()), u1);
        }
        let size = bucket.next_power_of_two();
        let mut pts = Vec::new();
        let mut a = span.start;
        while a < span.end {
            let b = ((a / size + 1) * size).min(span.end);
            let (mut lo, mut hi) = (a, a);
            for i in a..b {
                let v = u1(trace.get(i).unwrap());
                if v < u1(trace.get(lo).unwrap()) {
                    lo = i;
                }
                if v > u1(trace.get(hi).unwrap()) {
                    hi = i;
                }
            }
            let at = |i: usize| [trace.get(i).unwrap().t, u1(trace.get(i).unwrap())];
            pts.push(at(lo.min(hi)));
            if lo != hi {
                pts.push(at(lo.max(hi)));
            }
            a = b;
        }
        push_last(&mut pts, trace.get(span.end - 1), u1);
        pts
    }

    #[test]
    fn a_20_s_run_at_5_khz_is_drawn_whole_with_its_one_sample_spike() {
        // Two samples a control step (both sides of each switch), as the
        // app records a 5 kHz controller: 200 002 samples.
        let mut trace = Trace::with_capacity(600_000);
        for k in 0..=100_000 {
            let t = k as f64 / 5000.0;
            trace.push(sample(t, t.sin()));
            trace.push(sample(t, if k == 61_803 { 500.0 } else { t.sin() }));
        }
        let mut p = Pyramids::default();
        let whole = trace.span(0.0, 20.0);
        let pts = p.points((false, "u1"), &trace, whole.clone(), u1);
        assert_eq!(pts.first().unwrap()[0], 0.0);
        assert_eq!(pts.last().unwrap()[0], 20.0);
        assert!(pts.iter().any(|q| q[1] == 500.0), "the spike survives");
        assert!(pts.len() <= MAX_POINTS + 5, "{}", pts.len());
        assert!(pts.windows(2).all(|w| w[0][0] <= w[1][0]), "time order");
        assert_eq!(pts, brute(&trace, whole));
        // A window of it: its own span only.
        let pts = p.points((false, "u1"), &trace, trace.span(12.0, 14.0), u1);
        assert_eq!((pts[0][0], pts.last().unwrap()[0]), (12.0, 14.0));
        assert!(pts.iter().any(|q| q[1] == 500.0));
    }

    #[test]
    fn the_pyramid_follows_pushes_drops_and_truncations() {
        let mut trace = Trace::with_capacity(30_000);
        let mut p = Pyramids::default();
        let key = (true, "u1");
        let check = |p: &mut Pyramids, trace: &Trace| {
            let (a, n) = (trace.dropped(), trace.len());
            let cuts = (1..24).map(|k| a + n * k / 24 + k % 7);
            let spans = cuts
                .map(|c| c / 3..c)
                .chain([a..a + n, a + 7..a + n - 3, a..a + 40]);
            for span in spans.filter(|s| s.start >= a && s.end > s.start) {
                let got = p.points(key, trace, span.clone(), u1);
                assert!(
                    got == brute(trace, span.clone()),
                    "{span:?} of {a}..{}",
                    a + n
                );
            }
        };
        let mut i = 0;
        for chunk in [5_000, 1, 17, 9_000, 20_000, 33_333] {
            for _ in 0..chunk {
                trace.push(sample(i as f64 * 1e-3, jumble(i)));
                i += 1;
            }
            check(&mut p, &trace);
        }
        assert!(trace.dropped() > 0);
        trace.truncate_after(i as f64 * 1e-3 - 5.0);
        for _ in 0..3_000 {
            trace.push(sample(i as f64 * 1e-3, -jumble(i)));
            i += 1;
        }
        check(&mut p, &trace);
    }

    /// The full scan by slices: each chunk's first minimum and maximum.
    fn chunked(samples: &[&Sample]) -> Vec<[f64; 2]> {
        let bucket = samples.len().div_ceil(MAX_POINTS / 2).max(1);
        let mut pts = Vec::new();
        for chunk in samples.chunks(bucket) {
            let (mut lo, mut hi) = (0, 0);
            for i in 1..chunk.len() {
                if u1(chunk[i]) < u1(chunk[lo]) {
                    lo = i;
                }
                if u1(chunk[i]) > u1(chunk[hi]) {
                    hi = i;
                }
            }
            let at = |i: usize| [chunk[i].t, u1(chunk[i])];
            pts.push(at(lo.min(hi)));
            if lo != hi {
                pts.push(at(lo.max(hi)));
            }
        }
        push_last(&mut pts, samples.last().copied(), u1);
        pts
    }

    #[test]
    fn the_scan_in_one_pass_is_the_scan_by_chunks() {
        let mut trace = Trace::with_capacity(10_000);
        for i in 0..7_000 {
            trace.push(sample(i as f64 * 1e-3, jumble(i % 97)));
        }
        for n in [1, 2, 3, 599, 600, 601, 1_199, 1_201, 6_999] {
            let refs: Vec<&Sample> = trace.iter().take(n).collect();
            assert_eq!(
                scan(refs.iter().copied(), u1),
                chunked(&refs),
                "{n} samples"
            );
        }
    }

    #[test]
    fn the_drawing_is_the_full_scans() {
        // Buckets of a power of two samples from the run's start are the
        // full scan's buckets: the same points.
        let mut trace = Trace::with_capacity(100_000);
        for i in 0..(MAX_POINTS / 2) * 32 {
            trace.push(sample(
                i as f64 * 1e-3,
                jumble(i) + (i == 9_999) as u8 as f64 * 1e3,
            ));
        }
        let mut p = Pyramids::default();
        let whole = 0..trace.len();
        assert_eq!(
            p.points((false, "u1"), &trace, whole, u1),
            scan(trace.iter(), u1)
        );
        // A short span (under 16 samples a bucket) is the full scan itself.
        let small = 100..5_000;
        let refs = small.clone().map(|i| trace.get(i).unwrap());
        assert_eq!(p.points((false, "u1"), &trace, small, u1), scan(refs, u1));
    }
}
