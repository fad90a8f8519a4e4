//! Timing of the benchmark workloads in wasm (node), for the wasm/native
//! ratio. Not a test of speed (no assertion on time): `.ci/bench` runs it in
//! release mode and prints the medians next to the native ones.
#![cfg(target_arch = "wasm32")]

use std::hint::black_box;

use wasm_bindgen_test::{console_log, wasm_bindgen_test};

#[path = "../benches/workloads.rs"]
#[allow(dead_code)]
mod workloads;

/// `performance.now()` (ms, sub-millisecond in node and browsers; `Date`
/// ticks in whole milliseconds, which quantised a 40-run batch to 25 µs).
fn now_ms() -> f64 {
    let perf = js_sys::Reflect::get(&js_sys::global(), &"performance".into()).expect("performance");
    let now: js_sys::Function = js_sys::Reflect::get(&perf, &"now".into())
        .expect("performance.now")
        .into();
    now.call0(&perf).expect("now()").as_f64().expect("a number")
}

/// Median over `batches` of the mean time (ms) of `per_batch` runs.
fn median_ms(batches: usize, per_batch: usize, mut f: impl FnMut()) -> f64 {
    f();
    let mut t: Vec<f64> = (0..batches)
        .map(|_| {
            let t0 = now_ms();
            for _ in 0..per_batch {
                f();
            }
            (now_ms() - t0) / per_batch as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

#[wasm_bindgen_test]
fn time_workloads() {
    let passive = median_ms(15, 40, || {
        black_box(workloads::passive_paper(black_box(5.0), 1e-10));
    });
    let paper = median_ms(15, 40, || {
        black_box(workloads::paper_swing_up(black_box(6.0)));
    });
    console_log!("wasm passive_5s_rtol1e-10 median_ms={passive:.4}");
    console_log!("wasm paper_swing_up_6s median_ms={paper:.4}");
}
