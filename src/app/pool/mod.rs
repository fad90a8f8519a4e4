//! The app's work off the UI thread: sweep cells, scorecard jobs and search
//! parts go out as [`work::Request`] bytes and come back as replies. In the
//! browser each of `navigator.hardwareConcurrency` web workers runs its own
//! wasm instance of the `dipc-worker` bin (no SharedArrayBuffer, so no
//! cross-origin isolation is needed); natively they run on rayon's threads.
//! Either way the bytes are those of [`work::encode`], answered by
//! [`work::answer`], so a result equals the one computed in place.
//!
//! A worker is handed its next request the moment it answers one (in its
//! reply handler, not at the next frame: a software-rendered page draws a
//! few frames a second). If no worker can start (no `Worker` in the page,
//! the worker's script missing), the requests run on the UI thread a few
//! per frame instead.

use std::collections::HashMap;
use std::time::Duration;

use crate::study::work::{self, Reply, Request};

use queue::{Event, REPLY_FRAME, SOFTWARE_FRAME};

pub mod batch;
mod chunked;
mod queue;
pub mod run_bar;

/// Seconds from a monotonic clock, in the browser too (the rig fit's wall
/// time is read from it).
pub use chunked::now;

/// Who a request belongs to: its replies go back there, and it can be
/// cancelled as a whole.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Owner {
    /// The sweep window's cells.
    Sweep,
    /// The robustness window's jobs.
    Robustness,
    /// The Tune window's search.
    Tune,
    /// The Status panel's largest push.
    PushMargin,
    /// A method's plan for the live run or its ghost.
    Plan,
}

/// A reply as the pool hands it over: its request's id and the answer, or
/// why there is none.
pub type Answer = (u64, Result<Reply, String>);

/// The requests not yet answered, whose they are, the answers not yet
/// taken, and the workers.
pub struct Pool {
    next_id: u64,
    /// Queued or in flight, and not cancelled.
    owners: HashMap<u64, Owner>,
    done: Vec<(Owner, Answer)>,
    /// How far the requests that report it are, by id.
    progress: HashMap<u64, f64>,
    workers: backend::Workers,
    /// The page is drawn by a software rasteriser, on the workers' cores.
    software: bool,
}

impl Pool {
    /// Starts one worker per core, at most `most` (0: none, the UI thread
    /// runs the requests); `ctx` is asked to repaint when a reply arrives,
    /// less often if a `software` rasteriser draws the page.
    pub fn new(ctx: &eframe::egui::Context, most: Option<usize>, software: bool) -> Pool {
        let period = if software {
            SOFTWARE_FRAME
        } else {
            REPLY_FRAME
        };
        Pool {
            next_id: 0,
            owners: HashMap::new(),
            done: Vec::new(),
            progress: HashMap::new(),
            workers: backend::Workers::start(ctx, most.unwrap_or(usize::MAX), period),
            software,
        }
    }

    /// The page's frame period while workers answer requests and a
    /// software rasteriser draws the page (None: draw at the display's
    /// rate): its frames would take the workers' cores. (Without workers
    /// the frames run the requests and come as fast as they can.)
    pub fn pace(&self) -> Option<Duration> {
        let working = self.workers.usable() > 0 && !self.owners.is_empty();
        (self.software && working).then_some(SOFTWARE_FRAME)
    }

    /// Queues `req` for `owner`; its reply comes back from [`Pool::take`]
    /// under the returned id.
    pub fn submit(&mut self, owner: Owner, req: &Request) -> u64 {
        let id = self.next_id;
        self.next_id += 1;
        self.owners.insert(id, owner);
        self.workers.submit(id, work::encode(id, req));
        id
    }

    /// Drops `owner`'s queued requests and forgets those in flight (their
    /// replies, when they come, are discarded).
    pub fn cancel(&mut self, owner: Owner) {
        self.owners.retain(|_, o| *o != owner);
        let owners = &self.owners;
        self.progress.retain(|id, _| owners.contains_key(id));
        self.workers.drop_queued(|id| owners.contains_key(&id));
        self.done.retain(|(o, _)| *o != owner);
    }

    /// The replies for `owner` that arrived since the last call.
    pub fn take(&mut self, owner: Owner) -> Vec<Answer> {
        let (mine, rest) = std::mem::take(&mut self.done)
            .into_iter()
            .partition(|(o, _)| *o == owner);
        self.done = rest;
        mine.into_iter().map(|(_, a)| a).collect()
    }

    /// How far request `id` is, if it said (a plan does; other requests
    /// are counted by their replies).
    pub fn progress(&self, id: u64) -> Option<f64> {
        self.progress.get(&id).copied()
    }

    /// How many workers run requests (0: they run on the UI thread).
    pub fn workers(&self) -> usize {
        self.workers.usable()
    }

    /// Once per frame: collects the replies (asking for a frame to draw
    /// them: a paused page gets no other), and without workers runs some
    /// requests here within the frame's budget (asking for the next frame
    /// while some remain).
    pub fn pump(&mut self, ctx: &eframe::egui::Context) {
        let events = self.workers.events();
        if !events.is_empty() {
            self.workers.wake_soon(ctx);
        }
        for event in events {
            match event {
                Event::Reply(bytes) => self.receive(&bytes),
                Event::Progress(id, done) => {
                    if self.owners.contains_key(&id) {
                        self.progress.insert(id, done);
                    }
                }
                Event::Failed(ids, why) => {
                    for id in ids {
                        self.progress.remove(&id);
                        if let Some(owner) = self.owners.remove(&id) {
                            let msg = format!("a worker failed: {why}");
                            self.done.push((owner, (id, Err(msg))));
                        }
                    }
                }
            }
        }
        if self.workers.usable() > 0 || !self.workers.settled() {
            return;
        }
        let (mut more, mut ran) = (false, false);
        chunked::within_budget(ctx.input(|i| i.unstable_dt as f64), || {
            let Some(bytes) = self.workers.pop_queued() else {
                return false;
            };
            // Within the frame: no progress to show until it is done.
            self.receive(&work::answer_with(&bytes, &mut |_, _| {}));
            ran = true;
            more = self.workers.has_queued();
            more
        });
        if more || ran {
            ctx.request_repaint();
        }
    }

    /// Books a reply (or drops it, if cancelled).
    fn receive(&mut self, bytes: &[u8]) {
        let (id, reply) = match work::decode::<Result<Reply, String>>(bytes) {
            Ok(m) => m,
            Err(e) => (u64::MAX, Err(e)),
        };
        self.progress.remove(&id);
        if let Some(owner) = self.owners.remove(&id) {
            self.done.push((owner, (id, reply)));
        } else if id == u64::MAX {
            // A worker that cannot read a request (say, a page and a worker
            // from two builds) would leave every panel waiting: fail what is
            // outstanding, with the reason, where the panels show it.
            log::error!("worker: {reply:?}");
            let why = reply.err().unwrap_or_default();
            self.progress.clear();
            for (id, owner) in std::mem::take(&mut self.owners) {
                let msg = format!("a worker could not read its request ({why}); reload the page");
                self.done.push((owner, (id, Err(msg))));
            }
        }
    }
}

#[cfg(not(target_arch = "wasm32"))]
#[path = "native.rs"]
mod backend;
#[cfg(target_arch = "wasm32")]
#[path = "web.rs"]
mod backend;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unreadable_request_fails_what_is_outstanding_with_the_reason() {
        let ctx = eframe::egui::Context::default();
        let mut pool = Pool::new(&ctx, Some(0), false);
        let sweep = pool.submit(Owner::Sweep, &Request::Outcomes(Vec::new()));
        let tune = pool.submit(Owner::Tune, &Request::Outcomes(Vec::new()));
        // What a worker answers a message it cannot read.
        pool.receive(&work::answer(b"not a request"));
        let (s, t) = (pool.take(Owner::Sweep), pool.take(Owner::Tune));
        assert_eq!(s.len(), 1, "{s:?}");
        assert_eq!(s[0].0, sweep);
        assert!(s[0]
            .1
            .as_ref()
            .is_err_and(|e| e.contains("reload the page")));
        assert_eq!((t.len(), t[0].0), (1, tune));
        assert!(pool.owners.is_empty());
    }

    #[test]
    fn a_software_rendered_page_is_paced_only_while_workers_answer() {
        let ctx = eframe::egui::Context::default();
        let none = || Request::Outcomes(Vec::new());
        let mut soft = Pool::new(&ctx, Some(1), true);
        assert_eq!(soft.pace(), None, "nothing outstanding");
        soft.submit(Owner::Sweep, &none());
        assert_eq!(soft.pace(), Some(SOFTWARE_FRAME));
        soft.cancel(Owner::Sweep);
        assert_eq!(soft.pace(), None, "cancelled");
        let mut gpu = Pool::new(&ctx, Some(1), false);
        gpu.submit(Owner::Sweep, &none());
        assert_eq!(gpu.pace(), None, "a GPU draws beside the workers");
        let mut alone = Pool::new(&ctx, Some(0), true);
        alone.submit(Owner::Sweep, &none());
        assert_eq!(alone.pace(), None, "without workers the frames run it");
    }

    #[test]
    fn a_reply_booked_in_a_frame_asks_for_the_next_to_draw_it() {
        // No workers: the request runs within the frame's budget.
        let ctx = eframe::egui::Context::default();
        let mut pool = Pool::new(&ctx, Some(0), false);
        let id = pool.submit(Owner::Tune, &Request::Outcomes(Vec::new()));
        let frame = |f: &mut dyn FnMut(&mut eframe::egui::Ui)| {
            // A headless frame: its textures go nowhere.
            ctx.run_ui(Default::default(), f).textures_delta.clear();
        };
        // egui's own first frames ask for more; then it is idle.
        for _ in 0..5 {
            frame(&mut |_| {});
        }
        assert!(!ctx.has_requested_repaint(), "an idle frame asks for none");
        frame(&mut |ui| pool.pump(ui.ctx()));
        assert_eq!(pool.take(Owner::Tune)[0].0, id);
        assert!(ctx.has_requested_repaint(), "the reply is drawn next frame");
    }
}
