//! `dipc simulate`: one run, streamed to CSV, summarised as JSON and a table.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;
use std::time::Instant;

use dipc::control::{Belief, GainError, NoiseSpec, RealismError};
use dipc::model::{energy, Params, State, PARAM_FIELDS};
use dipc::sim::csv::CsvWriter;
use dipc::sim::run::{self, Rows};
use dipc::sim::{json, share};
use dipc::sim::{Metrics, Run, Sample, Scenario, ScenarioError};
use dipc::solver::{Options, SolveError};

use super::args::SimulateArgs;

/// Everything a report needs from a finished run.
pub struct Finished {
    pub sim: Run,
    /// The rows written to CSV, kept only when asked for (plotting).
    pub rows: Vec<Sample>,
    pub metrics: Metrics,
    pub initial: State,
    pub wall_ms: f64,
    /// Why the run stopped before --t-end.
    pub failure: Option<String>,
}

/// The scenario the flags describe: the preset, then every override; or,
/// with `--scenario FILE`, the file's (the command line cannot combine it
/// with scenario flags: see `args::parse`).
pub fn scenario_from(args: &SimulateArgs) -> Result<Scenario, String> {
    if let Some(path) = &args.scenario {
        return from_file(path, args);
    }
    let mut scn = args.preset.scenario();
    scn.controller = args.controller;
    args.plant.apply(&mut scn)?;
    if let Some(t) = args.e2t {
        scn.gains.e2_target = t;
    }
    if let Some(init) = args.init {
        scn.initial = init;
    }
    scn.inputs = [args.u1, args.u2];
    scn.t_end = args.t_end;
    scn.peak_dt = args.peak_dt;
    scn.perturbations = args.perturb.list();
    scn.solver = Options {
        max_steps: args.max_steps,
        ..args.solver.options()
    };
    // Realism wraps the swing-up methods only (as documented per flag).
    if !scn.controller.is_open_loop() {
        let r = &mut scn.realism;
        (r.u1_max, r.u2_max, r.rail_half) = (args.u1_max, args.u2_max, args.rail);
        r.noise = args.noise.map(|sigma| NoiseSpec {
            sigma,
            seed: args.noise_seed,
        });
        r.seed = args.noise_seed;
        (r.control_rate, r.delay, r.actuator_lag) =
            (args.control_rate, args.delay, args.actuator_lag);
        (r.u1_noise, r.u2_noise) = (args.u1_noise, args.u2_noise);
        (r.enc_counts, r.enc_cart, r.enc_filter) =
            (args.enc_counts, args.enc_cart, args.enc_filter);
        for (name, value) in &args.believe {
            let i = PARAM_FIELDS
                .iter()
                .position(|f| Params::field(name).is_ok_and(|g| g.name == f.name))
                .ok_or_else(|| format!("--believe: unknown parameter `{name}`"))?;
            r.believe[i] = Belief::Value(*value);
        }
    }
    if let Some(dt) = args.csv_dt.filter(|dt| !(dt.is_finite() && *dt > 0.0)) {
        return Err(format!("--csv-dt must be positive, got {dt}"));
    }
    scn.validate().map_err(|e| flag_message(&e))?;
    Ok(scn)
}

/// The scenario of `path`: a JSON scenario (`dipc simulate --json`'s
/// output, an app export or a bare scenario object, read by
/// `sim::json::read_scenario`) or a share link (a line starting `#v1&`, or
/// a URL containing `#v1&`; what a link does not carry keeps the paper
/// preset's value). Gains in `args` (only `dipc tune`'s re-run puts any
/// there with a file) apply on top.
fn from_file(path: &Path, args: &SimulateArgs) -> Result<Scenario, String> {
    let shown = path.display();
    let fail = |why: String| format!("--scenario {shown}: {why}");
    let text = std::fs::read_to_string(path).map_err(|e| fail(format!("cannot read it: {e}")))?;
    let mut scn = match (text.trim_start().starts_with('{'), share::find_link(&text)) {
        (false, Some(link)) => {
            let (shared, messages) = share::decode(link, share::Shared::default());
            if let Some(m) = messages.first() {
                return Err(fail(m.clone()));
            }
            shared.scenario
        }
        (false, None) if !text.trim_start().starts_with('[') => {
            return Err(fail(format!(
                "neither a JSON scenario nor a share link (a line with `#{}&`)",
                share::VERSION
            )))
        }
        _ => json::read_scenario(&text).map_err(fail)?,
    };
    args.plant.apply_gains(&mut scn)?;
    if let Some(dt) = args.csv_dt.filter(|dt| !(dt.is_finite() && *dt > 0.0)) {
        return Err(format!("--csv-dt must be positive, got {dt}"));
    }
    scn.validate().map_err(|e| fail(e.to_string()))?;
    Ok(scn)
}

/// The error in the words of the flag that set the field.
fn flag_message(e: &ScenarioError) -> String {
    // Flags are the fields' names, dashed; the rail's is short.
    let flag = |field: &'static str| match field {
        "rail_half" => "--rail".to_owned(),
        f => format!("--{}", f.replace('_', "-")),
    };
    match e {
        ScenarioError::NotPositive { field, value }
        | ScenarioError::Realism(RealismError::NotPositive { field, value }) => {
            format!("{} must be positive, got {value}", flag(field))
        }
        ScenarioError::Realism(RealismError::Noise(_)) => {
            "--noise: every σ must be a finite number ≥ 0".into()
        }
        ScenarioError::Realism(RealismError::NeedsRate(field)) => {
            format!(
                "{} needs --control-rate (a sampled controller)",
                flag(field)
            )
        }
        ScenarioError::Believed(p) => format!("--believe: {p}"),
        ScenarioError::Gains(GainError::Target(v)) => {
            format!("--e2t: E2T must be positive, got {v}")
        }
        // Name the one tolerance at fault (the solver's sentence lists all).
        ScenarioError::Solver(SolveError::BadTolerance { rtol, atol, .. }) => {
            let bad = |v: f64| !(v.is_finite() && v > 0.0);
            match (bad(*rtol), bad(*atol)) {
                (true, _) => format!("--rtol must be positive and finite, got {rtol}"),
                (_, true) => format!("--atol must be positive and finite, got {atol}"),
                _ => e.to_string(),
            }
        }
        ScenarioError::Input { field, value } => {
            format!("{} must be a finite number, got {value}", flag(field))
        }
        other => other.to_string(),
    }
}

/// Validates the arguments and runs the scenario; `keep_rows` keeps every
/// CSV row in memory as well.
pub fn execute(args: &SimulateArgs, keep_rows: bool) -> Result<(Scenario, Finished), String> {
    let scn = scenario_from(args)?;
    let sim = scn.build().map_err(|e| match &args.scenario {
        Some(path) => format!("--scenario {}: {e}", path.display()),
        None => flag_message(&e),
    })?;
    let done = integrate(args, sim, &scn, keep_rows)?;
    Ok((scn, done))
}

/// Runs to --t-end, streaming CSV rows: one per accepted step, two at a
/// switch (the old law's inputs, then the new one's), or a uniform grid.
fn integrate(
    args: &SimulateArgs,
    mut sim: Run,
    scn: &Scenario,
    keep_rows: bool,
) -> Result<Finished, String> {
    let started = Instant::now();
    let mut rows = Vec::new();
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
    let mut metrics = Metrics::new(scn.peak_dt);
    let rows_kind = args.csv_dt.map_or(Rows::Steps, Rows::Grid);
    // A run that stops early (solver failure, the rail's end) still reports.
    let failure = run::run(&mut sim, scn.t_end, &mut metrics, rows_kind, |s| {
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
        initial: scn.initial,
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
