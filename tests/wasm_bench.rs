//! Timing of the benchmark workloads in wasm (node), for the wasm/native
//! ratio. Not a test of speed (no assertion on time): `.ci/bench` runs it in
//! release mode and prints the medians next to the native ones.
#![cfg(target_arch = "wasm32")]

use std::hint::black_box;

use wasm_bindgen_test::{console_log, wasm_bindgen_test};

#[path = "../benches/workloads.rs"]
#[allow(dead_code)]
mod workloads;

/// Median over `batches` of the mean time (ms) of `per_batch` runs.
fn median_ms(batches: usize, per_batch: usize, mut f: impl FnMut()) -> f64 {
    f();
    let mut t: Vec<f64> = (0..batches)
        .map(|_| {
            let t0 = js_sys::Date::now();
            for _ in 0..per_batch {
                f();
            }
            (js_sys::Date::now() - t0) / per_batch as f64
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
