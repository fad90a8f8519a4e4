//! `dipc simulate`: one run, streamed to CSV, summarised as JSON and a table.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::time::Instant;

use dipc::control::{
    Constant, Controller, Gains, Noise, Passive, Realism, Realistic, Strategy, Supervisor,
};
use dipc::model::{energy, Params, State};
use dipc::sim::csv::CsvWriter;
use dipc::sim::run::{self, Rows};
use dipc::sim::{Metrics, Options, Sample, Simulation};

use super::args::{ControllerKind, SimulateArgs};
use super::report;

/// Everything a report needs from a finished run.
pub struct Finished<C: Controller> {
    pub sim: Simulation<C>,
    /// The rows written to CSV, kept only when asked for (plotting).
    pub rows: Vec<Sample>,
    pub metrics: Metrics,
    pub initial: State,
    pub wall_ms: f64,
    /// Why the run stopped before --t-end.
    pub failure: Option<String>,
}

pub fn params_from(args: &SimulateArgs) -> Result<Params, String> {
    let mut params = Params::paper();
    for (name, value) in &args.params {
        params.set(name, *value).map_err(|e| e.to_string())?;
    }
    params.validate().map_err(|e| e.to_string())?;
    Ok(params)
}

pub fn gains_from(args: &SimulateArgs) -> Result<Gains, String> {
    let mut gains = args.preset.gains();
    for (name, value) in args.gains.iter().flatten() {
        gains.set(name, *value).map_err(|e| e.to_string())?;
    }
    if let Some(t) = args.e2t {
        gains.e2_target = t;
    }
    Ok(gains)
}

/// Runs, reports, and returns why the run stopped early, if it did (the
/// outputs are still written up to that instant).
pub fn run(args: &SimulateArgs) -> Result<Option<String>, String> {
    let (params, done) = execute(args, false)?;
    match &done {
        Run::Open(d) => report::emit(args, &params, d, None)?,
        Run::Constant(d) => report::emit(args, &params, d, None)?,
        Run::Supervised(d) => report::emit(args, &params, d, Some(&d.sim.controller().inner))?,
    }
    Ok(match done {
        Run::Open(d) => d.failure,
        Run::Constant(d) => d.failure,
        Run::Supervised(d) => d.failure,
    })
}

/// The realism options of the command line.
fn realism_from(args: &SimulateArgs) -> Result<Realism, String> {
    let positive = |flag: &str, v: Option<f64>| match v {
        Some(x) if !(x.is_finite() && x > 0.0) => Err(format!("{flag} must be positive, got {x}")),
        _ => Ok(v),
    };
    let noise = match &args.noise {
        None => None,
        Some(sig) => {
            if sig.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
                return Err("--noise: every σ must be a finite number ≥ 0".into());
            }
            Some(Noise::new(*sig, args.noise_seed))
        }
    };
    Ok(Realism {
        u1_max: positive("--u1-max", args.u1_max)?,
        u2_max: positive("--u2-max", args.u2_max)?,
        rail_half: positive("--rail", args.rail)?,
        noise,
    })
}

/// A finished run of any controller.
pub enum Run {
    Open(Finished<Passive>),
    Constant(Finished<Constant>),
    Supervised(Box<Finished<Realistic<Supervisor>>>),
}

/// Validates the arguments and runs the scenario; `keep_rows` keeps every
/// CSV row in memory as well.
pub fn execute(args: &SimulateArgs, keep_rows: bool) -> Result<(Params, Run), String> {
    let params = params_from(args)?;
    let gains = gains_from(args)?;
    if !(args.t_end.is_finite() && args.t_end > 0.0) {
        return Err(format!("--t-end must be positive, got {}", args.t_end));
    }
    for (flag, v) in [("--csv-dt", args.csv_dt), ("--peak-dt", Some(args.peak_dt))] {
        if let Some(dt) = v.filter(|dt| !(dt.is_finite() && *dt > 0.0)) {
            return Err(format!("{flag} must be positive, got {dt}"));
        }
    }
    let opts = Options {
        rtol: args.rtol,
        atol: args.atol,
        max_steps: args.max_steps,
        ..Options::default()
    };
    opts.validate().map_err(|e| e.to_string())?;
    let init = args.init.unwrap_or_else(|| args.preset.initial());
    let run = match args.controller {
        ControllerKind::None => Run::Open(integrate(args, params, Passive, init, opts, keep_rows)?),
        ControllerKind::Constant => {
            let c = Constant {
                u1: args.u1,
                u2: args.u2,
            };
            Run::Constant(integrate(args, params, c, init, opts, keep_rows)?)
        }
        ControllerKind::SwingUp | ControllerKind::CartEnergy => {
            let strategy = if args.controller == ControllerKind::SwingUp {
                Strategy::SwingUp
            } else {
                Strategy::CartEnergy
            };
            gains.validate(&params).map_err(|e| e.to_string())?;
            let mut believed = params;
            for (name, value) in &args.believe {
                believed.set(name, *value).map_err(|e| e.to_string())?;
            }
            believed.validate().map_err(|e| format!("--believe: {e}"))?;
            let su =
                Supervisor::new(strategy, believed, gains, &init).map_err(|e| e.to_string())?;
            let c = Realistic::new(su, realism_from(args)?).map_err(|e| e.to_string())?;
            Run::Supervised(Box::new(integrate(args, params, c, init, opts, keep_rows)?))
        }
    };
    Ok((params, run))
}

/// Runs to --t-end, streaming CSV rows: one per accepted step, two at a
/// switch (the old law's inputs, then the new one's), or a uniform grid.
fn integrate<C: Controller>(
    args: &SimulateArgs,
    params: Params,
    controller: C,
    init: State,
    opts: Options,
    keep_rows: bool,
) -> Result<Finished<C>, String> {
    let started = Instant::now();
    let mut rows = Vec::new();
    let mut sim = Simulation::new(params, controller, init, opts).map_err(|e| e.to_string())?;
    let mut csv = match &args.csv {
        Some(path) => {
            let file =
                File::create(path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            Some(CsvWriter::new(BufWriter::new(file)).map_err(|e| e.to_string())?)
        }
        None => None,
    };
    let mut io_error: Option<String> = None;
    let mut write = |csv: &mut Option<CsvWriter<BufWriter<File>>>, s: &Sample| {
        if keep_rows {
            rows.push(*s);
        }
        if let Some(w) = csv.as_mut() {
            if let Err(e) = w.write(s) {
                io_error.get_or_insert(e.to_string());
            }
        }
    };
    let mut metrics = Metrics::new(args.peak_dt);
    let rows_kind = args.csv_dt.map_or(Rows::Steps, Rows::Grid);
    // A run that stops early (solver failure, the rail's end) still reports.
    let failure = run::run(&mut sim, args.t_end, &mut metrics, rows_kind, |s| {
        write(&mut csv, s)
    })
    .err()
    .map(|e| e.to_string());
    if let Some(e) = io_error {
        return Err(format!("writing CSV: {e}"));
    }
    if let Some(mut w) = csv {
        w.flush().map_err(|e| format!("writing CSV: {e}"))?;
    }
    Ok(Finished {
        sim,
        rows,
        metrics,
        initial: init,
        wall_ms: started.elapsed().as_secs_f64() * 1e3,
        failure,
    })
}

/// E2 at the initial state, for reports.
pub fn e2_initial(params: &Params, s: &State) -> f64 {
    energy::e2(params, s)
}

/// Writes `bytes` to `path`, or says why not.
pub fn write_file(path: &std::path::Path, bytes: &[u8]) -> Result<(), String> {
    File::create(path)
        .and_then(|mut f| f.write_all(bytes))
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}
