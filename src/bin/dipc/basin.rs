//! `dipc basin`: seeded random starts from the recovery box, each a full
//! run through the library's run loop (the `simulate` code path), in
//! parallel with rayon; a table of percentiles and one summary line.

use std::time::Instant;

use rayon::prelude::*;

use dipc::model::State;
use dipc::sim::metric_table::named;
use dipc::study::basin::{run_from, BasinRun, StartBox};

use super::args::BasinArgs;
use super::simulate::write_file;

/// CSV columns after `start` and the initial state's components (named
/// as the sweep's axes), one row per start: E2 at the start, the verdicts,
/// these rows of the metric table, and the error.
const METRIC_COLUMNS: [&str; 4] = ["t_stab", "max_E2", "max_abs_x", "max_abs_u1"];

/// A run's value of the metric `key`; `t_stab` only for a stabilised run.
fn value(r: &BasinRun, key: &str) -> Option<f64> {
    (named(key).get)(&r.outcome).filter(|_| key != "t_stab" || r.stabilised())
}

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
    let base = args.base.scenario(Some(args.t_end))?;
    let pool = args.threads.pool()?;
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
    let header = ["start"]
        .into_iter()
        .chain(State::NAMES)
        .chain(["E2_start", "stabilised", "runaway"])
        .chain(METRIC_COLUMNS)
        .chain(["error", "balanced"]);
    w.write_record(header).map_err(|e| e.to_string())?;
    let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
    for (i, r) in runs.iter().enumerate() {
        let mut rec = vec![i.to_string()];
        rec.extend(r.start.to_array().iter().map(f64::to_string));
        rec.extend([
            r.e2_start.to_string(),
            r.stabilised().to_string(),
            r.runaway().to_string(),
        ]);
        rec.extend(METRIC_COLUMNS.map(|k| opt(value(r, k))));
        rec.push(r.outcome.error.clone().unwrap_or_default());
        rec.push(r.balanced.to_string());
        w.write_record(&rec).map_err(|e| e.to_string())?;
    }
    w.into_inner().map_err(|e| e.to_string())
}

fn print_summary(runs: &[BasinRun], threads: usize, wall_ms: f64) {
    let metric = |key: &str| -> Vec<f64> { runs.iter().filter_map(|r| value(r, key)).collect() };
    let mut t_stab = metric("t_stab");
    let mut x = metric("max_abs_x");
    let mut u1 = metric("max_abs_u1");
    let mut u2 = metric("max_abs_u2");
    let stabilised = runs.iter().filter(|r| r.stabilised()).count();
    let runaways = runs.iter().filter(|r| r.runaway()).count();
    let balanced = runs.iter().filter(|r| r.balanced).count();
    let within_rail = x.iter().filter(|v| **v <= 0.5).count();
    println!("threads={threads}");
    println!(
        "{:<16} {:>10} {:>10} {:>10} {:>10}",
        "", "median", "p90", "p99", "max"
    );
    for (key, v) in [
        ("t_stab", &mut t_stab),
        ("max_abs_x", &mut x),
        ("max_abs_u1", &mut u1),
        ("max_abs_u2", &mut u2),
    ] {
        let name = format!("{key} ({})", named(key).unit);
        let q: Vec<f64> = [0.5, 0.9, 0.99, 1.0]
            .iter()
            .map(|&q| quantile(v, q))
            .collect();
        println!(
            "{name:<16} {:>10.4} {:>10.4} {:>10.4} {:>10.4}",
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
        "starts={} stabilised={stabilised} runaways={runaways} balanced={balanced} t_stab_median={:.4} t_stab_p90={:.4} max_abs_x_p90={:.4} max_abs_u1_p90={:.4} wall_ms={wall_ms:.1}",
        runs.len(),
        quantile(&mut t_stab, 0.5),
        quantile(&mut t_stab, 0.9),
        quantile(&mut x, 0.9),
        quantile(&mut u1, 0.9),
    );
}
