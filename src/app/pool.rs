//! The app's work off the UI thread: sweep cells, scorecard jobs and search
//! parts go out as [`work::Request`] bytes and come back as replies. In the
//! browser each of `navigator.hardwareConcurrency` web workers runs its own
//! wasm instance of the `dipc-worker` bin (no SharedArrayBuffer, so no
//! cross-origin isolation is needed); natively they run on rayon's threads.
//! Either way the bytes are those of [`work::encode`], answered by
//! [`work::answer`], so a result equals the one computed in place.
//!
//! If no worker can start (no `Worker` in the page, the worker's script
//! missing), the requests run on the UI thread a few per frame instead.

use std::collections::{HashMap, VecDeque};

use crate::sim::work::{self, Reply, Request};

use super::chunked;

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
}

/// Requests one worker holds at once: the next is already there when it
/// finishes one, and Cancel still drops most of the queue.
const PER_WORKER: usize = 2;

/// A reply as the pool hands it over: its request's id and the answer, or
/// why there is none.
pub type Answer = (u64, Result<Reply, String>);

/// The queue, what is in flight, and the workers.
pub struct Pool {
    next_id: u64,
    queue: VecDeque<(u64, Owner, Vec<u8>)>,
    /// Sent and not yet answered: its owner and the worker holding it.
    in_flight: HashMap<u64, (Owner, usize)>,
    done: Vec<(Owner, Answer)>,
    workers: backend::Workers,
}

impl Pool {
    /// Starts one worker per core, at most `most` (0: none, the UI thread
    /// runs the requests); `ctx` is asked to repaint when a reply arrives.
    pub fn new(ctx: &eframe::egui::Context, most: Option<usize>) -> Pool {
        Pool {
            next_id: 0,
            queue: VecDeque::new(),
            in_flight: HashMap::new(),
            done: Vec::new(),
            workers: backend::Workers::start(ctx, most.unwrap_or(usize::MAX)),
        }
    }

    /// Queues `req` for `owner`; its reply comes back from [`Pool::take`]
    /// under the returned id.
    pub fn submit(&mut self, owner: Owner, req: &Request) -> u64 {
        let id = self.next_id;
        self.next_id += 1;
        self.queue.push_back((id, owner, work::encode(id, req)));
        id
    }

    /// Drops `owner`'s queued requests and forgets those in flight (their
    /// replies, when they come, are discarded).
    pub fn cancel(&mut self, owner: Owner) {
        self.queue.retain(|(_, o, _)| *o != owner);
        self.in_flight.retain(|_, (o, _)| *o != owner);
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

    /// How many workers run requests (0: they run on the UI thread).
    pub fn workers(&self) -> usize {
        self.workers.usable()
    }

    /// Once per frame: collects replies, sends queued requests to free
    /// workers, and without workers runs some here within the frame's
    /// budget (asking for the next frame while some remain).
    pub fn pump(&mut self, ctx: &eframe::egui::Context) {
        for event in self.workers.events() {
            match event {
                backend::Event::Reply(bytes) => self.receive(&bytes),
                backend::Event::Failed(w, why) => {
                    let lost: Vec<u64> = self
                        .in_flight
                        .iter()
                        .filter(|(_, (_, at))| *at == w)
                        .map(|(id, _)| *id)
                        .collect();
                    for id in lost {
                        if let Some((owner, _)) = self.in_flight.remove(&id) {
                            let msg = format!("a worker failed: {why}");
                            self.done.push((owner, (id, Err(msg))));
                        }
                    }
                }
            }
        }
        if self.workers.usable() == 0 && self.workers.settled() {
            chunked::within_budget(ctx.input(|i| i.unstable_dt as f64), || {
                let Some((id, owner, bytes)) = self.queue.pop_front() else {
                    return false;
                };
                self.in_flight.insert(id, (owner, usize::MAX));
                self.receive(&work::answer(&bytes));
                !self.queue.is_empty()
            });
            if !self.queue.is_empty() {
                ctx.request_repaint();
            }
            return;
        }
        while let Some(w) = self.workers.free(PER_WORKER) {
            let Some((id, owner, bytes)) = self.queue.pop_front() else {
                break;
            };
            self.in_flight.insert(id, (owner, w));
            self.workers.send(w, bytes);
        }
    }

    /// Books a worker's reply (or drops it, if cancelled).
    fn receive(&mut self, bytes: &[u8]) {
        let (id, reply) = match work::decode::<Result<Reply, String>>(bytes) {
            Ok(m) => m,
            Err(e) => (u64::MAX, Err(e)),
        };
        if let Some((owner, _)) = self.in_flight.remove(&id) {
            self.done.push((owner, (id, reply)));
        } else if id == u64::MAX {
            log::error!("worker: {reply:?}");
        }
    }
}

/// Natively: rayon's threads, one "worker" per thread.
#[cfg(not(target_arch = "wasm32"))]
mod backend {
    use std::sync::mpsc::{channel, Receiver, Sender};

    use crate::sim::work;

    /// What the workers reported.
    pub enum Event {
        /// A reply's bytes.
        Reply(Vec<u8>),
        /// A request panicked on thread slot `w` (a bug): as a web worker
        /// dies of it, its request fails and the app goes on.
        Failed(usize, String),
    }

    pub struct Workers {
        ctx: eframe::egui::Context,
        tx: Sender<(usize, Result<Vec<u8>, String>)>,
        rx: Receiver<(usize, Result<Vec<u8>, String>)>,
        /// Requests each thread slot holds.
        held: Vec<usize>,
    }

    impl Workers {
        pub fn start(ctx: &eframe::egui::Context, most: usize) -> Workers {
            let (tx, rx) = channel();
            Workers {
                ctx: ctx.clone(),
                tx,
                rx,
                held: vec![0; rayon::current_num_threads().min(most)],
            }
        }

        pub fn usable(&self) -> usize {
            self.held.len()
        }

        pub fn settled(&self) -> bool {
            true
        }

        pub fn events(&mut self) -> Vec<Event> {
            self.rx
                .try_iter()
                .map(|(w, reply)| {
                    self.held[w] -= 1;
                    match reply {
                        Ok(bytes) => Event::Reply(bytes),
                        Err(why) => Event::Failed(w, why),
                    }
                })
                .collect()
        }

        /// A slot holding fewer than `most` requests.
        pub fn free(&self, most: usize) -> Option<usize> {
            (0..self.held.len())
                .filter(|&w| self.held[w] < most)
                .min_by_key(|&w| self.held[w])
        }

        pub fn send(&mut self, w: usize, bytes: Vec<u8>) {
            self.held[w] += 1;
            let (tx, ctx) = (self.tx.clone(), self.ctx.clone());
            rayon::spawn(move || {
                let reply = std::panic::catch_unwind(|| work::answer(&bytes)).map_err(|p| match p
                    .downcast_ref::<&str>(
                ) {
                    Some(s) => (*s).to_owned(),
                    None => p.downcast_ref::<String>().cloned().unwrap_or_default(),
                });
                let _ = tx.send((w, reply));
                ctx.request_repaint();
            });
        }
    }
}

/// In the browser: web workers running the `dipc-worker` bin.
#[cfg(target_arch = "wasm32")]
mod backend {
    use std::cell::RefCell;
    use std::rc::Rc;

    use wasm_bindgen::prelude::*;
    use wasm_bindgen::JsCast;
    use web_sys::{ErrorEvent, MessageEvent, Worker};

    use crate::sim::work;

    /// The worker's script (assets/worker_loader.js, beside the page): it
    /// loads the glue and the wasm Trunk builds for the worker bin.
    const LOADER: &str = "./worker_loader.js";
    /// More workers than this would only cost memory (each is a wasm
    /// instance) on any machine this runs on.
    const MAX_WORKERS: usize = 16;

    /// What the workers reported.
    pub enum Event {
        /// A reply's bytes.
        Reply(Vec<u8>),
        /// Worker `w` stopped, and why.
        Failed(usize, String),
    }

    /// What a worker's handlers saw, for the next frame to read.
    enum Seen {
        Ready(usize),
        Reply(usize, Vec<u8>),
        Failed(usize, String),
    }

    #[derive(Clone, Copy, PartialEq)]
    enum Life {
        Loading,
        Ready,
        Failed,
    }

    struct Slot {
        worker: Worker,
        life: Life,
        held: usize,
        // Kept alive as long as the worker.
        _on_message: Closure<dyn FnMut(MessageEvent)>,
        _on_error: Closure<dyn FnMut(ErrorEvent)>,
    }

    pub struct Workers {
        slots: Vec<Slot>,
        seen: Rc<RefCell<Vec<Seen>>>,
    }

    impl Workers {
        pub fn start(ctx: &eframe::egui::Context, most: usize) -> Workers {
            let cores = web_sys::window().map_or(1.0, |w| w.navigator().hardware_concurrency());
            let n = (cores.clamp(1.0, MAX_WORKERS as f64) as usize).min(most);
            let seen = Rc::new(RefCell::new(Vec::new()));
            let slots = (0..n)
                .filter_map(|w| match spawn(w, &seen, ctx) {
                    Ok(s) => Some(s),
                    Err(e) => {
                        log::warn!("no web worker ({e:?}): the work runs on the page's thread");
                        None
                    }
                })
                .collect();
            Workers { slots, seen }
        }

        pub fn usable(&self) -> usize {
            self.slots.iter().filter(|s| s.life == Life::Ready).count()
        }

        /// No worker is still loading.
        pub fn settled(&self) -> bool {
            self.slots.iter().all(|s| s.life != Life::Loading)
        }

        pub fn events(&mut self) -> Vec<Event> {
            let seen = std::mem::take(&mut *self.seen.borrow_mut());
            let mut out = Vec::new();
            for s in seen {
                match s {
                    Seen::Ready(w) => self.slots[w].life = Life::Ready,
                    Seen::Reply(w, bytes) => {
                        self.slots[w].held = self.slots[w].held.saturating_sub(1);
                        out.push(Event::Reply(bytes));
                    }
                    Seen::Failed(w, why) => {
                        log::error!("web worker {w}: {why}");
                        self.slots[w].life = Life::Failed;
                        self.slots[w].worker.terminate();
                        out.push(Event::Failed(w, why));
                    }
                }
            }
            out
        }

        /// A ready worker holding fewer than `most` requests.
        pub fn free(&self, most: usize) -> Option<usize> {
            (0..self.slots.len())
                .filter(|&w| self.slots[w].life == Life::Ready && self.slots[w].held < most)
                .min_by_key(|&w| self.slots[w].held)
        }

        pub fn send(&mut self, w: usize, bytes: Vec<u8>) {
            let slot = &mut self.slots[w];
            let array = js_sys::Uint8Array::from(&bytes[..]);
            let transfer = js_sys::Array::of1(&array.buffer());
            match slot.worker.post_message_with_transfer(&array, &transfer) {
                Ok(()) => slot.held += 1,
                Err(e) => self
                    .seen
                    .borrow_mut()
                    .push(Seen::Failed(w, format!("{e:?}"))),
            }
        }
    }

    /// Worker `w`, its handlers writing into `seen`.
    fn spawn(
        w: usize,
        seen: &Rc<RefCell<Vec<Seen>>>,
        ctx: &eframe::egui::Context,
    ) -> Result<Slot, JsValue> {
        let worker = Worker::new(LOADER)?;
        let (s, c) = (seen.clone(), ctx.clone());
        let on_message = Closure::<dyn FnMut(MessageEvent)>::new(move |e: MessageEvent| {
            let data = e.data();
            let event = if data.as_string().as_deref() == Some(work::READY) {
                Seen::Ready(w)
            } else {
                Seen::Reply(w, js_sys::Uint8Array::new(&data).to_vec())
            };
            s.borrow_mut().push(event);
            c.request_repaint();
        });
        let (s, c) = (seen.clone(), ctx.clone());
        let on_error = Closure::<dyn FnMut(ErrorEvent)>::new(move |e: ErrorEvent| {
            let why = match e.message() {
                m if m.is_empty() => "it could not load or it stopped".to_owned(),
                m => m,
            };
            s.borrow_mut().push(Seen::Failed(w, why));
            c.request_repaint();
        });
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        Ok(Slot {
            worker,
            life: Life::Loading,
            held: 0,
            _on_message: on_message,
            _on_error: on_error,
        })
    }
}
