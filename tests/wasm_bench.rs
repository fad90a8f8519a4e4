//! Timing of the benchmark workloads with one harness on both targets, for
//! the wasm/native ratio: natively (`cargo test --release --test
//! wasm_bench -- --nocapture`) and in wasm (node, the same with
//! `--target wasm32-unknown-unknown` and wasm-bindgen's runner). Each
//! prints `<target> <workload> median_ms=…` lines. Not a test of speed (no
//! assertion on time): `.ci/bench` runs both in the same minutes and prints
//! the medians and their ratio.

use std::hint::black_box;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

#[path = "../benches/workloads.rs"]
#[allow(dead_code)]
mod workloads;

/// `performance.now()` (ms, sub-millisecond in node and browsers; `Date`
/// ticks in whole milliseconds, which quantised a 40-run batch to 25 µs).
#[cfg(target_arch = "wasm32")]
fn now_ms() -> f64 {
    let perf = js_sys::Reflect::get(&js_sys::global(), &"performance".into()).expect("performance");
    let now: js_sys::Function = js_sys::Reflect::get(&perf, &"now".into())
        .expect("performance.now")
        .into();
    now.call0(&perf).expect("now()").as_f64().expect("a number")
}

/// Milliseconds since the first call.
#[cfg(not(target_arch = "wasm32"))]
fn now_ms() -> f64 {
    use std::sync::OnceLock;
    use std::time::Instant;
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64() * 1e3
}

#[cfg(target_arch = "wasm32")]
const TARGET: &str = "wasm";
#[cfg(not(target_arch = "wasm32"))]
const TARGET: &str = "native";

fn report(line: &str) {
    #[cfg(target_arch = "wasm32")]
    wasm_bindgen_test::console_log!("{line}");
    #[cfg(not(target_arch = "wasm32"))]
    eprintln!("{line}");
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

#[test]
#[cfg_attr(
    not(target_arch = "wasm32"),
    ignore = "a timing run, not a test: .ci/bench runs it with --ignored"
)]
fn time_workloads() {
    let passive = median_ms(15, 40, || {
        black_box(workloads::passive_paper(black_box(5.0), 1e-10));
    });
    let paper = median_ms(15, 40, || {
        black_box(workloads::paper_swing_up(black_box(6.0)));
    });
    // The paper run's LQR design alone: the part of that run the passive
    // one does not have (linear algebra rather than the model's terms).
    let lqr = median_ms(15, 40, || {
        black_box(dipc::control::Lqr::design(
            black_box(&dipc::model::Params::paper()),
            &dipc::control::Gains::default().lqr,
        ))
        .expect("the paper's LQR");
    });
    report(&format!(
        "{TARGET} passive_5s_rtol1e-10 median_ms={passive:.4}"
    ));
    report(&format!("{TARGET} paper_swing_up_6s median_ms={paper:.4}"));
    report(&format!("{TARGET} lqr_design median_ms={lqr:.4}"));
    // Identification of a 60 s, 1 kHz rig log (issue 38: <= 1 s natively,
    // <= 2 s in the page).
    let log = workloads::rig_log_60s();
    let fit = median_ms(5, 1, || {
        black_box(workloads::identify(black_box(&log)));
    });
    report(&format!("{TARGET} identify_60s_1khz median_ms={fit:.4}"));
    // The optimal method's plan from the paper's start under the paper's
    // peaks (issue 39: <= 2 s natively, <= 4 s in the page).
    let input = dipc::sim::Preset::Paper.scenario().controller_input();
    let prepare = dipc::control::ControllerKind::parse("optimal")
        .and_then(|k| k.spec().prepare)
        .expect("optimal prepares");
    let plan = median_ms(3, 1, || {
        black_box((prepare.run)(black_box(&input), &mut |_| {})).expect("a plan");
    });
    report(&format!("{TARGET} optimal_plan_paper median_ms={plan:.4}"));
}
