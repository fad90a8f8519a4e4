//! Natively: rayon's threads, a runner per thread while requests remain.

use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::{Arc, Mutex, MutexGuard};

use std::time::Duration;

use super::queue::{Event, Queue};
use crate::study::work;

/// The queue and how many runners are taking from it.
#[derive(Default)]
struct Shared {
    queue: Queue,
    runners: usize,
}

pub struct Workers {
    ctx: eframe::egui::Context,
    /// How soon after a reply a frame draws it.
    period: Duration,
    threads: usize,
    shared: Arc<Mutex<Shared>>,
    tx: Sender<Event>,
    rx: Receiver<Event>,
}

impl Workers {
    pub fn start(ctx: &eframe::egui::Context, most: usize, period: Duration) -> Workers {
        let (tx, rx) = channel();
        Workers {
            ctx: ctx.clone(),
            period,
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
            let period = self.period;
            rayon::spawn(move || runner(&shared, &tx, &ctx, period));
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

    /// A frame within the reply period.
    pub fn wake_soon(&mut self, ctx: &eframe::egui::Context) {
        ctx.request_repaint_after(self.period);
    }
}

/// Answers queued requests until none is left.
fn runner(
    shared: &Mutex<Shared>,
    tx: &Sender<Event>,
    ctx: &eframe::egui::Context,
    period: Duration,
) {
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
        let progress = &mut |id, done| {
            let _ = tx.send(Event::Progress(id, done));
            ctx.request_repaint_after(period);
        };
        let answered = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            work::answer_with(&bytes, progress)
        }));
        let event = match answered {
            Ok(reply) => Event::Reply(reply),
            Err(p) => {
                let why = p.downcast_ref::<&str>().map(|s| (*s).to_owned());
                let why = why.or_else(|| p.downcast_ref::<String>().cloned());
                Event::Failed(vec![id], why.unwrap_or_default())
            }
        };
        let _ = tx.send(event);
        // The last reply is drawn at once (no other runner is still busy).
        let last = {
            let s = shared.lock().unwrap_or_else(|e| e.into_inner());
            s.queue.0.is_empty() && s.runners == 1
        };
        if last {
            ctx.request_repaint();
        } else {
            ctx.request_repaint_after(period);
        }
    }
}
