//! Wall time of a 50×50 sweep of the paper scenario inside headless
//! Chromium (one thread, as the page runs it). A measurement, not a test of
//! speed: `.ci/bench` runs it in release mode and prints the line.
#![cfg(target_arch = "wasm32")]

use dipc::sim::Preset;
use dipc::study::sweep::{cell, Axis};
use wasm_bindgen_test::{console_log, wasm_bindgen_test, wasm_bindgen_test_configure};

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
fn time_a_50_by_50_sweep() {
    // The swing-up on the paper's plant, gains and start, 6 s, 0.01 s peaks.
    let base = Preset::Paper.scenario();
    let x = Axis::parse("k1=0.5:2:50").unwrap();
    let y = Axis::parse("alpha=0.08:0.3:50").unwrap();
    let t0 = js_sys::Date::now();
    let mut stabilised = 0;
    for j in 0..y.n {
        for i in 0..x.n {
            let c = cell(&base, &x, i, &y, j);
            stabilised += usize::from(c.stabilised());
        }
    }
    let ms = js_sys::Date::now() - t0;
    console_log!(
        "chromium sweep 50x50 k1 x alpha cells=2500 stabilised={stabilised} wall_ms={ms:.0}"
    );
}
