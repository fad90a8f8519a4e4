//! `dipc sweep`: every cell of a two-axis grid is a full swing-up, run by
//! the library's sweep (the `simulate` code path), in parallel with rayon.

use std::time::Instant;

use rayon::prelude::*;

use dipc::sim::metric_table::named;
use dipc::study::sweep::{self, Axis, Cell};

use super::args::SweepArgs;
use super::simulate::write_file;

/// The metric table's rows after the two axis columns and `stabilised`
/// (keys as in `simulate --json`); `error` is the last column.
const METRIC_COLUMNS: [&str; 9] = [
    "t_lqr",
    "t_E2_reaches_E2T",
    "max_abs_u1",
    "max_abs_u2",
    "max_abs_u1_sampled_10ms",
    "max_abs_u2_sampled_10ms",
    "max_abs_x",
    "max_abs_x_swingup",
    "n_maneuvers",
];

pub fn run(args: &SweepArgs) -> Result<(), String> {
    let x = Axis::parse(&args.x).map_err(|e| format!("--x: {e}"))?;
    let y = Axis::parse(&args.y).map_err(|e| format!("--y: {e}"))?;
    if x.name == y.name {
        return Err(format!("--x and --y sweep the same name `{}`", x.name));
    }
    if !(args.t_end.is_finite() && args.t_end > 0.0) {
        return Err(format!("--t-end must be positive, got {}", args.t_end));
    }
    let base = args.base.scenario(Some(args.t_end))?;
    let pool = args.threads.pool()?;
    let started = Instant::now();
    let idx: Vec<(usize, usize)> = (0..y.n)
        .flat_map(|j| (0..x.n).map(move |i| (i, j)))
        .collect();
    let cells: Vec<Cell> = pool.install(|| {
        idx.par_iter()
            .map(|&(i, j)| sweep::cell(&base, &x, i, &y, j))
            .collect()
    });
    let wall_ms = started.elapsed().as_secs_f64() * 1e3;
    let mut w = csv::Writer::from_writer(Vec::new());
    let header: Vec<&str> = [x.name.as_str(), y.name.as_str(), "stabilised"]
        .into_iter()
        .chain(METRIC_COLUMNS)
        .chain(["error"])
        .collect();
    w.write_record(&header).map_err(|e| e.to_string())?;
    let opt = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
    for c in &cells {
        let mut rec = vec![c.x.to_string(), c.y.to_string(), c.stabilised().to_string()];
        rec.extend(METRIC_COLUMNS.map(|k| opt((named(k).get)(&c.outcome))));
        rec.push(c.outcome.error.clone().unwrap_or_default());
        w.write_record(&rec).map_err(|e| e.to_string())?;
    }
    let bytes = w.into_inner().map_err(|e| e.to_string())?;
    write_file(&args.csv, &bytes)?;
    let stabilised = cells.iter().filter(|c| c.stabilised()).count();
    println!("threads={}", pool.current_num_threads());
    println!(
        "cells={} stabilised={stabilised} wall_ms={wall_ms:.1}",
        cells.len()
    );
    Ok(())
}
