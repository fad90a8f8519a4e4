//! Solver benchmarks: `cargo bench --bench integrator`.
//! The goal (issue 3): 5 s passive at rtol 1e-10 in under 1 ms natively;
//! and the identification of a 60 s rig log (issue 38).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

#[path = "workloads.rs"]
mod workloads;

fn passive(c: &mut Criterion) {
    let (_, stats) = workloads::passive_paper(5.0, 1e-10);
    println!(
        "passive 5 s, rtol 1e-10: {} steps, {} rejected, {} evaluations",
        stats.accepted, stats.rejected, stats.evaluations
    );
    c.bench_function("dopri5 passive 5 s rtol 1e-10", |b| {
        b.iter(|| workloads::passive_paper(black_box(5.0), 1e-10))
    });
    c.bench_function("dopri5 passive 5 s rtol 1e-8", |b| {
        b.iter(|| workloads::passive_paper(black_box(5.0), 1e-8))
    });
    c.bench_function("rk4 passive 5 s h 1e-4", |b| {
        b.iter(|| workloads::passive_paper_rk4(black_box(5.0), 1e-4))
    });
    c.bench_function("paper swing-up 6 s (with LQR design)", |b| {
        b.iter(|| workloads::paper_swing_up(black_box(6.0)))
    });
    c.bench_function("state derivative", |b| {
        let p = dipc::model::Params::paper();
        let s = dipc::model::State::paper_initial();
        b.iter(|| dipc::model::dynamics::state_derivative(&p, black_box(&s), [0.0, 0.0]))
    });
}

/// Issue 38 item 6: a 60 s, 1 kHz rig log identified in ≤ 1 s natively.
fn identify(c: &mut Criterion) {
    let log = workloads::rig_log_60s();
    c.bench_function("identify 60 s rig log at 1 kHz", |b| {
        b.iter(|| workloads::identify(black_box(&log)))
    });
}

criterion_group!(benches, passive, identify);
criterion_main!(benches);
