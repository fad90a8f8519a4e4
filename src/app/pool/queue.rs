//! What the pool and its backends share: the queue of requests not yet
//! handed to a worker, what the workers report back, and how many a web
//! worker holds and how soon a reply is drawn.

/// Requests a web worker holds at once. Its replies wait for the page's
/// thread, which a software-rendered page blocks for up to ~0.8 s at a time
/// (SwiftShader, playing or not): a worker must hold more work than that or
/// it idles. With sixteen requests of four cells (~0.15 s of work with the
/// speed-built worker) the 50×50 sweep took 6.1-9.5 s on two workers; with
/// 32 of sixteen cells (512 cells, ~1.2 s) 4.2-4.9 s, and deeper (64, or 32
/// cells a request) was no faster. Cancel drops the rest of the queue at
/// once and replaces each worker that holds only cancelled work (it would
/// run up to ~1.2 s of it first).
#[cfg(target_arch = "wasm32")]
pub const PER_WORKER: usize = 32;

/// How soon after a reply the page draws it: progress need not redraw at
/// the display's rate, and on a software-rendered page every frame costs a
/// core the workers could use.
pub const REPLY_FRAME: std::time::Duration = std::time::Duration::from_millis(250);

/// The page's frame period while the pool works on a software renderer
/// (wgpu's adapter a CPU: SwiftShader, llvmpipe), replies and the playing
/// run alike. There a frame costs the rasteriser 0.14 s of CPU for one
/// label at 1280×800 and 0.24–0.3 s for the app (headless Chromium: both
/// cores busy at any frame rate), the cores the workers need: at 2 frames
/// a second the rasteriser still took 0.63 of a core. Under the playback's
/// pause gap (2 s), so a playing run keeps time.
pub const SOFTWARE_FRAME: std::time::Duration = std::time::Duration::from_millis(1000);

/// What the workers report to the pool.
pub enum Event {
    /// A reply's bytes (its id inside).
    Reply(Vec<u8>),
    /// How far a request is ([`crate::study::work::progress_message`]).
    Progress(u64, f64),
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
