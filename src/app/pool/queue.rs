//! What the pool and its backends share: the queue of requests not yet
//! handed to a worker, what the workers report back, and how many a web
//! worker holds and how soon a reply is drawn.

/// Requests a web worker holds at once. Its replies wait for the page's
/// thread, which a software-rendered frame blocks for a few hundred
/// milliseconds: with two in hand a worker idled most of the time (the 12×12
/// sweep took 5 s on two workers, 0.95 s in one request); with sixteen
/// (sweep cells four to a request: about half a second of work) it is
/// still busy when the page comes back. Cancel drops the rest of the queue
/// at once; what the workers hold is run and discarded.
#[cfg(target_arch = "wasm32")]
pub const PER_WORKER: usize = 16;

/// How soon after a reply the page draws it: progress need not redraw at
/// the display's rate, and on a software-rendered page every frame costs a
/// core the workers could use.
pub const REPLY_FRAME: std::time::Duration = std::time::Duration::from_millis(250);

/// TEMP (measurement only): a number from the page's query string.
pub fn knob(name: &str, default: usize) -> usize {
    #[cfg(target_arch = "wasm32")]
    {
        let search = web_sys::window()
            .and_then(|w| w.location().search().ok())
            .unwrap_or_default();
        for pair in search.trim_start_matches('?').split('&') {
            if let Some((k, v)) = pair.split_once('=') {
                if k == name {
                    if let Ok(n) = v.parse() {
                        return n;
                    }
                }
            }
        }
    }
    let _ = name;
    default
}

/// TEMP: [`REPLY_FRAME`], or `?pool_frame_ms=`.
pub fn reply_frame() -> std::time::Duration {
    std::time::Duration::from_millis(knob("pool_frame_ms", REPLY_FRAME.as_millis() as usize) as u64)
}

/// What the workers report to the pool.
pub enum Event {
    /// A reply's bytes (its id inside).
    Reply(Vec<u8>),
    /// These requests will not be answered, and why (their worker died, or
    /// natively: a request panicked, which is a bug).
    Failed(Vec<u64>, String),
}

/// The queue of requests not yet handed to a worker.
#[derive(Default)]
pub struct Queue(pub std::collections::VecDeque<(u64, Vec<u8>)>);

impl Queue {
    pub fn drop_where(&mut self, keep: impl Fn(u64) -> bool) {
        self.0.retain(|(id, _)| keep(*id));
    }
}
