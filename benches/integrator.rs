//! Solver benchmarks: `cargo bench --bench integrator`.
//! The goal (issue 3): 5 s passive at rtol 1e-10 in under 1 ms natively.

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

criterion_group!(benches, passive);
criterion_main!(benches);
