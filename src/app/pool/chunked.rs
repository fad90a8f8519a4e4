//! Work spread over frames: where no worker can take them, the pool's
//! requests run a few per frame on the UI thread, within a time budget, so
//! the page stays responsive and Cancel works at any time.

/// Wall time spent on work per frame (s): at least this, so frames keep
/// coming on a fast display …
const FRAME_BUDGET_S: f64 = 0.012;
/// … and up to this share of a slow frame (a software-rendered page at a few
/// frames per second would otherwise take minutes), capped at 0.1 s so input
/// stays responsive.
const SLOW_FRAME_SHARE: f64 = 0.6;
const MAX_BUDGET_S: f64 = 0.1;

/// Calls `step` while it says more remains and the budget of a frame that
/// followed one of `frame_dt` seconds is not spent (at least one call).
pub fn within_budget(frame_dt: f64, mut step: impl FnMut() -> bool) {
    let budget = (SLOW_FRAME_SHARE * frame_dt).clamp(FRAME_BUDGET_S, MAX_BUDGET_S);
    let t0 = now();
    while step() && now() - t0 < budget {}
}

/// Seconds from a monotonic clock that also works in the browser.
pub fn now() -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        js_sys::Date::now() / 1e3
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::sync::OnceLock;
        static T0: OnceLock<std::time::Instant> = OnceLock::new();
        T0.get_or_init(std::time::Instant::now)
            .elapsed()
            .as_secs_f64()
    }
}
