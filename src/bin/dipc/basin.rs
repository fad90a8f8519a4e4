//! `dipc basin`: seeded random starts from the recovery box, each a full
//! run through the library's run loop (the `simulate` code path), in
//! parallel with rayon; a table of percentiles and one summary line.

use std::time::Instant;

use rayon::prelude::*;

use dipc::model::State;
use dipc::sim::Scenario;
use dipc::study::basin::{run_from, BasinRun, StartBox};

use super::args::BasinArgs;
use super::simulate::write_file;

/// CSV columns after `start` and the initial state's components (named
/// as the sweep's axes), one row per start.
const COLUMNS: [&str; 8] = [
    "E2_start",
    "stabilised",
    "runaway",
    "t_stab",
    "max_E2",
    "max_abs_x",
    "max_abs_u1",
    "error",
];

/// The q-quantile (0..1) of `v` by the nearest-rank rule; NaN when empty.
fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[rank - 1]
}

pub fn run(args: &BasinArgs) -> Result<(), String> {
    if !(args.t_end.is_finite() && args.t_end > 0.0) {
        return Err(format!("--t-end must be positive, got {}", args.t_end));
    }
    if args.starts == 0 {
        return Err("--starts must be at least 1".into());
    }
    let mut base = Scenario {
        controller: args.controller,
        t_end: args.t_end,
        perturbations: args.perturb.list(),
        ..args.preset.scenario()
    };
    args.plant.apply(&mut base)?;
    base.validate().map_err(|e| e.to_string())?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .map_err(|e| e.to_string())?;
    let starts = StartBox::default().starts(args.seed, args.starts);
    let started = Instant::now();
    let runs: Vec<BasinRun> =
        pool.install(|| starts.par_iter().map(|s| run_from(&base, *s)).collect());
    let wall_ms = started.elapsed().as_secs_f64() * 1e3;
    if let Some(path) = &args.csv {
        write_file(path, &csv_bytes(&runs)?)?;
    }
    print_summary(&runs, pool.current_num_threads(), wall_ms);
    Ok(())
}

fn csv_bytes(runs: &[BasinRun]) -> Result<Vec<u8>, String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let header = ["start"].into_iter().chain(State::NAMES).chain(COLUMNS);
    w.write_record(header).map_err(|e| e.to_string())?;
    let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
    for (i, r) in runs.iter().enumerate() {
        let m = r.outcome.metrics.as_ref();
        let mut rec = vec![i.to_string()];
        rec.extend(r.start.to_array().iter().map(f64::to_string));
        rec.extend([
            r.e2_start.to_string(),
            r.stabilised().to_string(),
            r.runaway().to_string(),
            opt(m.and_then(|m| m.stable_since).filter(|_| r.stabilised())),
            opt(m.map(|m| m.max_e2)),
            opt(m.map(|m| m.max_abs_x)),
            opt(m.map(|m| m.max_abs_u1)),
            r.outcome.error.clone().unwrap_or_default(),
        ]);
        w.write_record(&rec).map_err(|e| e.to_string())?;
    }
    w.into_inner().map_err(|e| e.to_string())
}

fn print_summary(runs: &[BasinRun], threads: usize, wall_ms: f64) {
    let metric =
        |f: &dyn Fn(&BasinRun) -> Option<f64>| -> Vec<f64> { runs.iter().filter_map(f).collect() };
    let mut t_stab = metric(&|r| {
        r.outcome
            .metrics
            .as_ref()
            .and_then(|m| m.stable_since)
            .filter(|_| r.stabilised())
    });
    let mut x = metric(&|r| r.outcome.metrics.as_ref().map(|m| m.max_abs_x));
    let mut u1 = metric(&|r| r.outcome.metrics.as_ref().map(|m| m.max_abs_u1));
    let mut u2 = metric(&|r| r.outcome.metrics.as_ref().map(|m| m.max_abs_u2));
    let stabilised = runs.iter().filter(|r| r.stabilised()).count();
    let runaways = runs.iter().filter(|r| r.runaway()).count();
    let within_rail = x.iter().filter(|v| **v <= 0.5).count();
    println!("threads={threads}");
    println!(
        "{:<14} {:>10} {:>10} {:>10} {:>10}",
        "", "median", "p90", "p99", "max"
    );
    for (name, v) in [
        ("t_stab (s)", &mut t_stab),
        ("max|x| (m)", &mut x),
        ("max|u1| (N)", &mut u1),
        ("max|u2| (N·m)", &mut u2),
    ] {
        let q: Vec<f64> = [0.5, 0.9, 0.99, 1.0]
            .iter()
            .map(|&q| quantile(v, q))
            .collect();
        println!(
            "{name:<14} {:>10.4} {:>10.4} {:>10.4} {:>10.4}",
            q[0], q[1], q[2], q[3]
        );
    }
    println!(
        "within ±0.5 m: {within_rail} of {} ({:.1} %)",
        runs.len(),
        100.0 * within_rail as f64 / runs.len() as f64
    );
    for (i, r) in runs
        .iter()
        .enumerate()
        .filter(|(_, r)| !r.stabilised())
        .take(10)
    {
        println!(
            "not stabilised: start {i} {:?}{}",
            r.start.to_array(),
            r.outcome
                .error
                .as_ref()
                .map_or(String::new(), |e| format!(" ({e})"))
        );
    }
    println!(
        "starts={} stabilised={stabilised} runaways={runaways} t_stab_median={:.4} t_stab_p90={:.4} max_abs_x_p90={:.4} max_abs_u1_p90={:.4} wall_ms={wall_ms:.1}",
        runs.len(),
        quantile(&mut t_stab, 0.5),
        quantile(&mut t_stab, 0.9),
        quantile(&mut x, 0.9),
        quantile(&mut u1, 0.9),
    );
}
