//! In the browser: web workers running the `dipc-worker` bin.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::Rc;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{ErrorEvent, MessageEvent, Worker};

use std::time::Duration;

use super::queue::{Event, Queue, PER_WORKER};
use crate::study::work;

/// The worker's script (assets/worker_loader.js, beside the page): it
/// loads the glue and the wasm Trunk builds for the worker bin.
const LOADER: &str = "./worker_loader.js";
/// More workers than this would only cost memory (each is a wasm
/// instance) on any machine this runs on.
const MAX_WORKERS: usize = 16;

/// The smallest delay egui takes as "one frame, now" rather than "two".
const ONE_FRAME_NOW: std::time::Duration = std::time::Duration::from_millis(1);

/// The id of the run a worker is handed once it is ready, before any
/// request (no owner: its reply is dropped, and draws no frame). V8 runs a
/// wasm function as baseline code first and optimises the hot ones in the
/// background as they run; warmed up, the workers are past that when Run
/// is pressed: the default scorecard took 0.80 s in the page against
/// 0.92 s without it (medians of three, alternated; docs/performance.md).
const WARM_UP: u64 = u64::MAX - 1;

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
    /// How soon after a reply a frame draws it.
    period: Duration,
}

impl Shared {
    /// Hands queued requests to the ready workers, each time to the one
    /// holding fewest, until each holds `PER_WORKER` (so a small batch, the
    /// search's four parts say, is spread over the workers instead of
    /// filling the first one).
    fn feed(&mut self) {
        while !self.queue.0.is_empty() {
            let ready = (0..self.slots.len()).filter(|&w| self.slots[w].life == Life::Ready);
            let Some(w) = ready.min_by_key(|&w| self.slots[w].held.len()) else {
                return;
            };
            if self.slots[w].held.len() >= PER_WORKER {
                return;
            }
            let Some((id, bytes)) = self.queue.0.pop_front() else {
                return;
            };
            if let Err(bytes) = self.post(w, id, bytes) {
                self.queue.0.push_front((id, bytes));
            }
        }
    }

    /// Hands request `id` to worker `w` (which holds it until it answers);
    /// if it cannot take it, the worker fails and the bytes come back.
    fn post(&mut self, w: usize, id: u64, bytes: Vec<u8>) -> Result<(), Vec<u8>> {
        let array = js_sys::Uint8Array::from(&bytes[..]);
        let transfer = js_sys::Array::of1(&array.buffer());
        match self.slots[w]
            .worker
            .post_message_with_transfer(&array, &transfer)
        {
            Ok(()) => {
                self.slots[w].held.push_back(id);
                Ok(())
            }
            Err(e) => {
                self.fail(w, format!("{e:?}"));
                Err(bytes)
            }
        }
    }

    /// Asks for a frame within the reply period, once however
    /// many replies arrive meanwhile, and at once for the last (no worker
    /// holds or waits for more: its result need not wait a period). (A
    /// timer and then `request_repaint`: egui's `request_repaint_after`
    /// from outside a frame did not wake eframe's web loop here.)
    fn wake_soon(&mut self) {
        let (Some(wake), Some(window)) = (&self.wake, web_sys::window()) else {
            return;
        };
        let last = self.queue.0.is_empty() && self.slots.iter().all(|s| s.held.is_empty());
        if !self.wake_pending || last {
            let ms = if last {
                0
            } else {
                self.period.as_millis() as i32
            };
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
    // Each worker's handlers live as long as it; the timer's callback as
    // long as the pool.
    handlers: Vec<Handlers>,
    _wake: Closure<dyn FnMut()>,
}

impl Workers {
    pub fn start(ctx: &eframe::egui::Context, most: usize, period: Duration) -> Workers {
        let cores = web_sys::window().map_or(1.0, |w| w.navigator().hardware_concurrency());
        let n = (cores.clamp(1.0, MAX_WORKERS as f64) as usize).min(most);
        let shared = Rc::new(RefCell::new(Shared {
            period,
            ..Shared::default()
        }));
        let (sh, c) = (shared.clone(), ctx.clone());
        let wake = Closure::<dyn FnMut()>::new(move || {
            sh.borrow_mut().wake_pending = false;
            // One frame: egui answers a zero-delay request with two (to let
            // things settle), and on a software-rendered page the second
            // costs as much CPU as the first while drawing nothing new.
            c.request_repaint_after(ONE_FRAME_NOW);
        });
        shared.borrow_mut().wake = Some(wake.as_ref().unchecked_ref::<js_sys::Function>().clone());
        let mut handlers = Vec::new();
        for _ in 0..n {
            match spawn(&shared, None) {
                Ok(h) => handlers.push(h),
                Err(e) => {
                    log::warn!("no web worker ({e:?}): the work runs on the page's thread");
                    break;
                }
            }
        }
        Workers {
            shared,
            handlers,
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
        s.feed();
    }

    /// Drops the queued requests `keep` refuses, and replaces each worker
    /// that holds only such requests: it would run them to the end (up to
    /// ~1.2 s of a sweep, see `PER_WORKER`) before the next work it is
    /// handed, and a fresh one loads its cached module in less.
    pub fn drop_queued(&mut self, keep: impl Fn(u64) -> bool) {
        let idle = {
            let mut s = self.shared.borrow_mut();
            s.queue.drop_where(&keep);
            (0..s.slots.len())
                .filter(|&w| {
                    let slot = &s.slots[w];
                    let mut held = slot.held.iter().filter(|&&id| id != WARM_UP);
                    slot.life == Life::Ready
                        && held.clone().next().is_some()
                        && !held.any(|&id| keep(id))
                })
                .collect::<Vec<_>>()
        };
        for w in idle {
            let old = self.shared.borrow().slots[w].worker.clone();
            // Detached first: a reply already on the page's queue finds no
            // handler, so it is not taken for the new worker's.
            old.set_onmessage(None);
            old.set_onerror(None);
            old.terminate();
            match spawn(&self.shared, Some(w)) {
                Ok(h) => self.handlers[w] = h,
                Err(e) => self.shared.borrow_mut().fail(w, format!("{e:?}")),
            }
        }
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

    /// A frame within the reply period, on the same timer the replies arm,
    /// so frames come at most once per period however many ask. (egui's
    /// `request_repaint_after` from the frame would be a second clock, out
    /// of phase with the timer: twice the frames.)
    pub fn wake_soon(&mut self, _ctx: &eframe::egui::Context) {
        self.shared.borrow_mut().wake_soon();
    }
}

/// The warm-up run's request: the paper's swing-up and catch, ~1 ms.
fn warm_up() -> Vec<u8> {
    let paper = crate::sim::Scenario::default();
    work::encode(WARM_UP, &work::Request::Outcomes(vec![paper]))
}

/// A new worker in `shared`'s slots (in slot `at`, replacing its worker,
/// or a new one); its handlers book replies, feed it the next requests and
/// ask for a frame.
fn spawn(shared: &Rc<RefCell<Shared>>, at: Option<usize>) -> Result<Handlers, JsValue> {
    let worker = Worker::new(LOADER)?;
    let w = {
        let mut s = shared.borrow_mut();
        let slot = Slot {
            worker: worker.clone(),
            life: Life::Loading,
            held: VecDeque::new(),
        };
        match at {
            Some(w) => {
                s.slots[w] = slot;
                w
            }
            None => {
                s.slots.push(slot);
                s.slots.len() - 1
            }
        }
    };
    let sh = shared.clone();
    let on_message = Closure::<dyn FnMut(MessageEvent)>::new(move |e: MessageEvent| {
        let data = e.data();
        let mut s = sh.borrow_mut();
        let text = data.as_string();
        if let Some((id, done)) = text.as_deref().and_then(work::read_progress) {
            // Not an answer: the request stays held.
            s.events.push(Event::Progress(id, done));
            s.wake_soon();
            return;
        }
        if text.as_deref() == Some(work::READY) {
            s.slots[w].life = Life::Ready;
            let _ = s.post(w, WARM_UP, warm_up());
        } else if s.slots[w].held.pop_front() == Some(WARM_UP) {
            // Nobody waits for it: no frame either.
            s.feed();
            return;
        } else {
            let bytes = js_sys::Uint8Array::new(&data).to_vec();
            s.events.push(Event::Reply(bytes));
        }
        s.feed();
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
