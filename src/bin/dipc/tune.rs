//! `dipc tune`: the library's search (`study::tune`) over the free gains of
//! the scenario the `simulate` flags describe. Progress goes to stdout as
//! the best set improves; the tuned gains are then re-run exactly as
//! `dipc simulate --gain …` runs them, and that run's peaks end the output.

use std::time::Instant;

use dipc::control::Gains;
use dipc::study::tune::{self, gains_arg, Limits, Objective, Trial, Tune, Tuned, STARTS};
use rayon::prelude::*;

use super::args::TuneArgs;
use super::report;
use super::simulate::{execute, scenario_from};

/// The gains every summary line names, then any other free ones.
const ALWAYS: [&str; 4] = ["k1", "k2", "k3", "alpha"];

pub fn run(args: &TuneArgs) -> Result<(), String> {
    let base = scenario_from(&args.simulate)?;
    let mut free = Vec::new();
    for name in &args.free {
        let f = Gains::field(name.trim()).map_err(|e| format!("--free: {e}"))?;
        if !free.contains(&f.name) {
            free.push(f.name);
        }
    }
    if args.budget == 0 {
        return Err("--budget must be at least 1".into());
    }
    let tune = Tune {
        base,
        free: free.clone(),
        limits: Limits {
            u1: args.max_u1,
            u2: args.max_u2,
            x: args.max_x,
        },
        objective: args.objective,
        budget: args.budget,
        seed: args.seed,
    };
    tune.validate().map_err(|e| e.to_string())?;
    println!(
        "tune: {} free ({}), objective {}, budget {} runs, seed {}",
        free.len(),
        free.join(","),
        args.objective.name(),
        args.budget,
        args.seed
    );
    let started = Instant::now();
    let pool = args.threads.pool()?;
    let tuned = if pool.current_num_threads() == 1 {
        sequential(&tune, &free)
    } else {
        pool.install(|| side_by_side(&tune, &free))
    }
    .map_err(|e| e.to_string())?;
    let search_ms = started.elapsed().as_secs_f64() * 1e3;
    let names: Vec<&str> = ALWAYS
        .into_iter()
        .chain(free.iter().copied().filter(|n| !ALWAYS.contains(n)))
        .collect();
    let gains = gains_arg(&names, &tuned.best.gains);
    // The re-run: the same flags plus the tuned gains, through simulate.
    let mut again = args.simulate.clone();
    again.base.plant.gains.extend(
        names
            .iter()
            .map(|n| ((*n).to_owned(), tuned.best.gains.get(n).unwrap_or(f64::NAN))),
    );
    again.quiet = true;
    let (scn, done) = execute(&again, false)?;
    report::emit(&again, &scn, &done)?;
    let m = &done.metrics;
    let feasible = done.failure.is_none()
        && m.stabilised()
        && within(m.max_abs_u1, args.max_u1)
        && within(m.max_abs_u2, args.max_u2)
        && within(m.max_abs_x, args.max_x);
    println!(
        "tune: {} runs in {search_ms:.0} ms; the start cost {}, the best {} ({})",
        tuned.evaluations,
        cost(&tuned.start),
        cost(&tuned.best),
        if feasible {
            "stabilises within the limits"
        } else {
            "NOT within the limits: no run in the budget was; try a larger --budget or another --seed"
        }
    );
    if args.objective == Objective::Robustness && tuned.best.feasible {
        println!(
            "the scorecard's score of the gains found: {:.3} (dipc robustness --gain {gains})",
            1.0 - tuned.best.cost
        );
    }
    println!(
        "evaluations={} t_lqr={} max_abs_u1={} max_abs_u2={} max_abs_x={} gains={gains}",
        tuned.evaluations,
        m.t_lqr.map_or("none".into(), |t| t.to_string()),
        m.max_abs_u1,
        m.max_abs_u2,
        m.max_abs_x,
    );
    Ok(())
}

/// The search run by run, a progress line when the best improves by 0.1 %
/// and every tenth of the budget.
fn sequential(tune: &Tune, free: &[&str]) -> Result<Tuned, tune::TuneError> {
    let (mut last_cost, mut next_tick) = (f64::INFINITY, 0usize);
    tune.run(|n, best| {
        let improved = best.cost < last_cost * (1.0 - 1e-3);
        if improved || n >= next_tick || n == tune.budget {
            println!(
                "{}",
                progress(&format!("run {n}/{}", tune.budget), best, free)
            );
            last_cost = best.cost;
            next_tick = n + tune.budget.div_ceil(10);
        }
    })
}

/// The search's parts on rayon's threads, a line as each ends; merged as
/// the sequential search books them, so the result is the same.
fn side_by_side(tune: &Tune, free: &[&str]) -> Result<Tuned, tune::TuneError> {
    let start = tune.start()?;
    println!(
        "{}",
        progress(&format!("run 1/{}", tune.budget), &start, free)
    );
    let parts = (0..STARTS)
        .into_par_iter()
        .map(|k| {
            let part = tune.part(&start, k)?;
            let label = format!("part {}/{STARTS}, {} runs", k + 1, part.evaluations);
            println!("{}", progress(&label, &part.best, free));
            Ok(part)
        })
        .collect::<Result<Vec<_>, tune::TuneError>>()?;
    Ok(tune::merge(start, &parts))
}

fn within(peak: f64, limit: Option<f64>) -> bool {
    limit.is_none_or(|l| peak <= l)
}

fn cost(t: &Trial) -> String {
    if t.cost.is_finite() {
        format!("{:.4}", t.cost)
    } else {
        "∞ (could not run)".into()
    }
}

/// `run 40/400: best 2.31 (feasible) k1=…,…` with the run's peaks, after
/// `label` (`run 40/400`, `part 2/4, 100 runs`).
fn progress(label: &str, best: &Trial, free: &[&str]) -> String {
    let peaks = best.metrics.as_ref().map_or(String::new(), |m| {
        format!(
            " |u1| {:.1} N, |u2| {:.1} N·m, |x| {:.3} m,",
            m.max_abs_u1, m.max_abs_u2, m.max_abs_x
        )
    });
    format!(
        "{label}: best {} ({}){peaks} {}",
        cost(best),
        if best.feasible {
            "feasible"
        } else {
            "infeasible"
        },
        gains_arg(free, &best.gains)
    )
}
