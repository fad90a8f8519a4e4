//! One panel's run in the pool: the requests it queued, what each stands
//! for, and when and where it ran. The sweep, the scorecard and the search
//! each drive the pool through one, so none keeps its own map of ids.

use std::collections::HashMap;

use crate::study::work::{Reply, Request};

use super::chunked;
use super::{Owner, Pool};

/// The requests of one run for `owner` still in flight, each with the
/// caller's key `K` (a job's index, a range of cells, a search's part).
pub struct Batch<K> {
    owner: Owner,
    pending: HashMap<u64, K>,
    /// Wall clock at the start (s).
    started: f64,
    /// Workers at the start (0: the UI thread).
    workers: usize,
}

impl<K> Batch<K> {
    /// An empty run for `owner`, starting now on `pool`'s workers.
    pub fn new(owner: Owner, pool: &Pool) -> Self {
        Self {
            owner,
            pending: HashMap::new(),
            started: chunked::now(),
            workers: pool.workers(),
        }
    }

    /// Queues `req`; its reply comes back from [`Batch::receive`] with `key`.
    pub fn submit(&mut self, pool: &mut Pool, req: &Request, key: K) {
        let id = pool.submit(self.owner, req);
        self.pending.insert(id, key);
    }

    /// The replies that arrived since the last call, in their order, each
    /// with its request's key (replies to a cancelled run are dropped).
    pub fn receive(&mut self, pool: &mut Pool) -> Vec<(K, Result<Reply, String>)> {
        (pool.take(self.owner).into_iter())
            .filter_map(|(id, reply)| Some((self.pending.remove(&id)?, reply)))
            .collect()
    }

    /// Drops the requests still queued and forgets those in flight.
    pub fn cancel(&mut self, pool: &mut Pool) {
        pool.cancel(self.owner);
        self.pending.clear();
    }

    /// The keys of the requests still unanswered.
    pub fn keys(&self) -> impl Iterator<Item = &K> {
        self.pending.values()
    }

    /// How far the first unanswered request whose key passes `is` is, as
    /// it last said (0 before it said anything).
    pub fn progress(&self, pool: &Pool, is: impl Fn(&K) -> bool) -> Option<f64> {
        let (id, _) = self.pending.iter().find(|(_, k)| is(k))?;
        Some(pool.progress(*id).unwrap_or(0.0))
    }

    /// Whether some requests are still unanswered.
    pub fn running(&self) -> bool {
        !self.pending.is_empty()
    }

    /// How many workers it ran on (0: the UI thread, a few per frame), for
    /// the browser tests.
    #[cfg(target_arch = "wasm32")]
    pub fn workers(&self) -> usize {
        self.workers
    }

    /// "2 workers", or "the page's thread" without any.
    pub fn ran_on(&self) -> String {
        ran_on(self.workers)
    }

    /// Wall time since the start (s).
    pub fn elapsed(&self) -> f64 {
        chunked::now() - self.started
    }
}

/// Where a panel's run is, for the browser tests (`window.__dipc.sweep`,
/// `.robustness` and `.tune`).
#[cfg(target_arch = "wasm32")]
pub struct Status {
    /// Results in, of `total`.
    pub done: usize,
    pub total: usize,
    /// Wall time (s) from Run to the frame that booked the last result,
    /// once finished.
    pub took: Option<f64>,
    /// Workers it ran on (0: the page's thread).
    pub workers: usize,
    /// What it found once finished: the sweep's fingerprint, the
    /// scorecard's scores and the search's best gains as the CLI prints them.
    pub summary: Option<String>,
}

/// "2 workers", "1 worker", or "the page's thread" without any.
fn ran_on(workers: usize) -> String {
    match workers {
        0 => "the page's thread".to_owned(),
        1 => "1 worker".to_owned(),
        n => format!("{n} workers"),
    }
}
