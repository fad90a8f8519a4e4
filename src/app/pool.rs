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

/// Requests a web worker holds at once. Its replies wait for the page's
/// thread, which a software-rendered frame blocks for a few hundred
/// milliseconds: with two in hand a worker idled most of the time (the 12×12
/// sweep took 5 s on two workers, 0.95 s in one request); with sixteen
/// (sweep cells four to a request: about half a second of work) it is
/// still busy when the page comes back. Cancel drops the rest of the queue
/// at once; what the workers hold is run and discarded.
#[cfg(target_arch = "wasm32")]
const PER_WORKER: usize = 16;

/// How soon after a reply the page draws it: progress need not redraw at
/// the display's rate, and on a software-rendered page every frame costs a
/// core the workers could use.
const REPLY_FRAME: std::time::Duration = std::time::Duration::from_millis(250);

/// A reply as the pool hands it over: its request's id and the answer, or
/// why there is none.
pub type Answer = (u64, Result<Reply, String>);

/// What the workers report to the pool.
enum Event {
    /// A reply's bytes (its id inside).
    Reply(Vec<u8>),
    /// These requests will not be answered, and why (their worker died, or
    /// natively: a request panicked, which is a bug).
    Failed(Vec<u64>, String),
}

/// The requests not yet answered, whose they are, the answers not yet
/// taken, and the workers.
pub struct Pool {
    next_id: u64,
    /// Queued or in flight, and not cancelled.
    owners: HashMap<u64, Owner>,
    done: Vec<(Owner, Answer)>,
    workers: backend::Workers,
}

impl Pool {
    /// Starts one worker per core, at most `most` (0: none, the UI thread
    /// runs the requests); `ctx` is asked to repaint when a reply arrives.
    pub fn new(ctx: &eframe::egui::Context, most: Option<usize>) -> Pool {
        Pool {
            next_id: 0,
            owners: HashMap::new(),
            done: Vec::new(),
            workers: backend::Workers::start(ctx, most.unwrap_or(usize::MAX)),
        }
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

    /// How many workers run requests (0: they run on the UI thread).
    pub fn workers(&self) -> usize {
        self.workers.usable()
    }

    /// Once per frame: collects the replies, and without workers runs some
    /// requests here within the frame's budget (asking for the next frame
    /// while some remain).
    pub fn pump(&mut self, ctx: &eframe::egui::Context) {
        for event in self.workers.events() {
            match event {
                Event::Reply(bytes) => self.receive(&bytes),
                Event::Failed(ids, why) => {
                    for id in ids {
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
        let mut more = false;
        chunked::within_budget(ctx.input(|i| i.unstable_dt as f64), || {
            let Some(bytes) = self.workers.pop_queued() else {
                return false;
            };
            self.receive(&work::answer(&bytes));
            more = self.workers.has_queued();
            more
        });
        if more {
            ctx.request_repaint();
        }
    }

    /// Books a reply (or drops it, if cancelled).
    fn receive(&mut self, bytes: &[u8]) {
        let (id, reply) = match work::decode::<Result<Reply, String>>(bytes) {
            Ok(m) => m,
            Err(e) => (u64::MAX, Err(e)),
        };
        if let Some(owner) = self.owners.remove(&id) {
            self.done.push((owner, (id, reply)));
        } else if id == u64::MAX {
            log::error!("worker: {reply:?}");
        }
    }
}

/// The queue of requests not yet handed to a worker.
#[derive(Default)]
struct Queue(std::collections::VecDeque<(u64, Vec<u8>)>);

impl Queue {
    fn drop_where(&mut self, keep: impl Fn(u64) -> bool) {
        self.0.retain(|(id, _)| keep(*id));
    }
}

/// Natively: rayon's threads, a runner per thread while requests remain.
#[cfg(not(target_arch = "wasm32"))]
mod backend {
    use std::sync::mpsc::{channel, Receiver, Sender};
    use std::sync::{Arc, Mutex, MutexGuard};

    use super::{Event, Queue};
    use crate::sim::work;

    /// The queue and how many runners are taking from it.
    #[derive(Default)]
    struct Shared {
        queue: Queue,
        runners: usize,
    }

    pub struct Workers {
        ctx: eframe::egui::Context,
        threads: usize,
        shared: Arc<Mutex<Shared>>,
        tx: Sender<Event>,
        rx: Receiver<Event>,
    }

    impl Workers {
        pub fn start(ctx: &eframe::egui::Context, most: usize) -> Workers {
            let (tx, rx) = channel();
            Workers {
                ctx: ctx.clone(),
                threads: rayon::current_num_threads().min(most),
                shared: Arc::default(),
                tx,
                rx,
            }
        }

        fn lock(&self) -> MutexGuard<'_, Shared> {
            // A runner never panics while holding the lock.
            self.shared.lock().unwrap_or_else(|e| e.into_inner())
        }

        pub fn usable(&self) -> usize {
            self.threads
        }

        pub fn settled(&self) -> bool {
            true
        }

        pub fn submit(&mut self, id: u64, bytes: Vec<u8>) {
            let mut s = self.lock();
            s.queue.0.push_back((id, bytes));
            if s.runners < self.threads {
                s.runners += 1;
                let (shared, tx, ctx) = (self.shared.clone(), self.tx.clone(), self.ctx.clone());
                rayon::spawn(move || runner(&shared, &tx, &ctx));
            }
        }

        pub fn drop_queued(&mut self, keep: impl Fn(u64) -> bool) {
            self.lock().queue.drop_where(keep);
        }

        pub fn pop_queued(&mut self) -> Option<Vec<u8>> {
            self.lock().queue.0.pop_front().map(|(_, b)| b)
        }

        pub fn has_queued(&self) -> bool {
            !self.lock().queue.0.is_empty()
        }

        pub fn events(&mut self) -> Vec<Event> {
            self.rx.try_iter().collect()
        }
    }

    /// Answers queued requests until none is left.
    fn runner(shared: &Mutex<Shared>, tx: &Sender<Event>, ctx: &eframe::egui::Context) {
        loop {
            let next = {
                let mut s = shared.lock().unwrap_or_else(|e| e.into_inner());
                let next = s.queue.0.pop_front();
                if next.is_none() {
                    s.runners -= 1;
                }
                next
            };
            let Some((id, bytes)) = next else { return };
            let event = match std::panic::catch_unwind(|| work::answer(&bytes)) {
                Ok(reply) => Event::Reply(reply),
                Err(p) => {
                    let why = p.downcast_ref::<&str>().map(|s| (*s).to_owned());
                    let why = why.or_else(|| p.downcast_ref::<String>().cloned());
                    Event::Failed(vec![id], why.unwrap_or_default())
                }
            };
            let _ = tx.send(event);
            ctx.request_repaint_after(super::REPLY_FRAME);
        }
    }
}

/// In the browser: web workers running the `dipc-worker` bin.
#[cfg(target_arch = "wasm32")]
mod backend {
    use std::cell::RefCell;
    use std::collections::VecDeque;
    use std::rc::Rc;

    use wasm_bindgen::prelude::*;
    use wasm_bindgen::JsCast;
    use web_sys::{ErrorEvent, MessageEvent, Worker};

    use super::{Event, Queue, PER_WORKER};
    use crate::sim::work;

    /// The worker's script (assets/worker_loader.js, beside the page): it
    /// loads the glue and the wasm Trunk builds for the worker bin.
    const LOADER: &str = "./worker_loader.js";
    /// More workers than this would only cost memory (each is a wasm
    /// instance) on any machine this runs on.
    const MAX_WORKERS: usize = 16;

    #[derive(Clone, Copy, PartialEq)]
    enum Life {
        Loading,
        Ready,
        Failed,
    }

    struct Slot {
        worker: Worker,
        life: Life,
        /// The ids it holds, in the order it answers them.
        held: VecDeque<u64>,
    }

    /// What the page and the workers' handlers share.
    #[derive(Default)]
    struct Shared {
        queue: Queue,
        slots: Vec<Slot>,
        events: Vec<Event>,
        /// Asks egui for a frame; set once the pool starts.
        wake: Option<js_sys::Function>,
        /// A wake-up is already on the timer.
        wake_pending: bool,
    }

    impl Shared {
        /// Hands worker `w` queued requests until it holds `PER_WORKER`.
        fn feed(&mut self, w: usize) {
            while self.slots[w].life == Life::Ready && self.slots[w].held.len() < PER_WORKER {
                let Some((id, bytes)) = self.queue.0.pop_front() else {
                    return;
                };
                let array = js_sys::Uint8Array::from(&bytes[..]);
                let transfer = js_sys::Array::of1(&array.buffer());
                match self.slots[w]
                    .worker
                    .post_message_with_transfer(&array, &transfer)
                {
                    Ok(()) => self.slots[w].held.push_back(id),
                    Err(e) => {
                        self.queue.0.push_front((id, bytes));
                        self.fail(w, format!("{e:?}"));
                    }
                }
            }
        }

        /// Asks for a frame within [`super::REPLY_FRAME`], once however
        /// many replies arrive meanwhile. (A timer and then
        /// `request_repaint`: egui's `request_repaint_after` from outside a
        /// frame did not wake eframe's web loop here.)
        fn wake_soon(&mut self) {
            let (Some(wake), Some(window)) = (&self.wake, web_sys::window()) else {
                return;
            };
            if !self.wake_pending {
                let ms = super::REPLY_FRAME.as_millis() as i32;
                let set = window.set_timeout_with_callback_and_timeout_and_arguments_0(wake, ms);
                self.wake_pending = set.is_ok();
            }
        }

        /// Worker `w` is gone: what it held fails.
        fn fail(&mut self, w: usize, why: String) {
            log::error!("web worker {w}: {why}");
            let slot = &mut self.slots[w];
            slot.life = Life::Failed;
            slot.worker.terminate();
            let lost = slot.held.drain(..).collect();
            self.events.push(Event::Failed(lost, why));
        }
    }

    /// A worker's message and error handlers.
    type Handlers = (
        Closure<dyn FnMut(MessageEvent)>,
        Closure<dyn FnMut(ErrorEvent)>,
    );

    pub struct Workers {
        shared: Rc<RefCell<Shared>>,
        // The handlers and the timer's callback live as long as the pool.
        _handlers: Vec<Handlers>,
        _wake: Closure<dyn FnMut()>,
    }

    impl Workers {
        pub fn start(ctx: &eframe::egui::Context, most: usize) -> Workers {
            let cores = web_sys::window().map_or(1.0, |w| w.navigator().hardware_concurrency());
            let n = (cores.clamp(1.0, MAX_WORKERS as f64) as usize).min(most);
            let shared = Rc::new(RefCell::new(Shared::default()));
            let (sh, c) = (shared.clone(), ctx.clone());
            let wake = Closure::<dyn FnMut()>::new(move || {
                sh.borrow_mut().wake_pending = false;
                c.request_repaint();
            });
            shared.borrow_mut().wake =
                Some(wake.as_ref().unchecked_ref::<js_sys::Function>().clone());
            let mut handlers = Vec::new();
            for _ in 0..n {
                match spawn(&shared) {
                    Ok(h) => handlers.push(h),
                    Err(e) => {
                        log::warn!("no web worker ({e:?}): the work runs on the page's thread");
                        break;
                    }
                }
            }
            Workers {
                shared,
                _handlers: handlers,
                _wake: wake,
            }
        }

        pub fn usable(&self) -> usize {
            let s = self.shared.borrow();
            s.slots.iter().filter(|s| s.life == Life::Ready).count()
        }

        /// No worker is still loading.
        pub fn settled(&self) -> bool {
            let s = self.shared.borrow();
            s.slots.iter().all(|s| s.life != Life::Loading)
        }

        pub fn submit(&mut self, id: u64, bytes: Vec<u8>) {
            let mut s = self.shared.borrow_mut();
            s.queue.0.push_back((id, bytes));
            for w in 0..s.slots.len() {
                s.feed(w);
            }
        }

        pub fn drop_queued(&mut self, keep: impl Fn(u64) -> bool) {
            self.shared.borrow_mut().queue.drop_where(keep);
        }

        pub fn pop_queued(&mut self) -> Option<Vec<u8>> {
            let mut s = self.shared.borrow_mut();
            s.queue.0.pop_front().map(|(_, b)| b)
        }

        pub fn has_queued(&self) -> bool {
            !self.shared.borrow().queue.0.is_empty()
        }

        pub fn events(&mut self) -> Vec<Event> {
            std::mem::take(&mut self.shared.borrow_mut().events)
        }
    }

    /// A new worker in `shared`'s slots; its handlers book replies, feed it
    /// the next requests and ask for a frame.
    fn spawn(shared: &Rc<RefCell<Shared>>) -> Result<Handlers, JsValue> {
        let worker = Worker::new(LOADER)?;
        let w = {
            let mut s = shared.borrow_mut();
            s.slots.push(Slot {
                worker: worker.clone(),
                life: Life::Loading,
                held: VecDeque::new(),
            });
            s.slots.len() - 1
        };
        let sh = shared.clone();
        let on_message = Closure::<dyn FnMut(MessageEvent)>::new(move |e: MessageEvent| {
            let data = e.data();
            let mut s = sh.borrow_mut();
            if data.as_string().as_deref() == Some(work::READY) {
                s.slots[w].life = Life::Ready;
            } else {
                s.slots[w].held.pop_front();
                let bytes = js_sys::Uint8Array::new(&data).to_vec();
                s.events.push(Event::Reply(bytes));
            }
            s.feed(w);
            s.wake_soon();
        });
        let sh = shared.clone();
        let on_error = Closure::<dyn FnMut(ErrorEvent)>::new(move |e: ErrorEvent| {
            let why = match e.message() {
                m if m.is_empty() => "it could not load or it stopped".to_owned(),
                m => m,
            };
            let mut s = sh.borrow_mut();
            s.fail(w, why);
            s.wake_soon();
        });
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        Ok((on_message, on_error))
    }
}
