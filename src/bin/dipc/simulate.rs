//! `dipc simulate`: one run, streamed to CSV, summarised as JSON and a table.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::time::Instant;

use dipc::model::{energy, Params, State};
use dipc::sim::csv::CsvWriter;
use dipc::sim::run::Rows;
use dipc::sim::schedule::run_scheduled;
use dipc::sim::share::Resume;
use dipc::sim::{Metrics, Run, Sample, Scenario};
use dipc::study::robustness::Balance;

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
    /// The scorecard's "balanced" over the rows (its test under noise).
    pub balanced: bool,
    /// Each "Continue from here" the run replayed (a link's).
    pub resumes: Vec<Resume>,
}

/// The scenario the flags describe (the file's horizon with
/// `--scenario` unless `--t-end` is given, else --t-end's); a file whose
/// gains change during the run is refused (see [`scheduled_from`]).
pub fn scenario_from(args: &SimulateArgs) -> Result<Scenario, String> {
    check_csv_dt(args)?;
    args.base.scenario(horizon(args))
}

/// The horizon the flags set over the scenario's (`None`: the file's).
fn horizon(args: &SimulateArgs) -> Option<f64> {
    (args.base.scenario.is_none() || args.t_end_given).then_some(args.t_end)
}

/// As [`scenario_from`], with the gain changes of a file's link (its
/// "Continue from here"s) to replay.
fn scheduled_from(args: &SimulateArgs) -> Result<(Scenario, Vec<Resume>), String> {
    check_csv_dt(args)?;
    let (scn, resumes) = args.base.scheduled(horizon(args))?;
    // An old link has no horizon: the app's run may have gone on past it.
    if let Some(r) = resumes.iter().find(|r| r.t >= scn.t_end) {
        eprintln!(
            "note: the link's continue at {} s lies at or past the horizon ({} s): not reached",
            r.t, scn.t_end
        );
    }
    Ok((scn, resumes))
}

fn check_csv_dt(args: &SimulateArgs) -> Result<(), String> {
    match args.csv_dt.filter(|dt| !(dt.is_finite() && *dt > 0.0)) {
        Some(dt) => Err(format!("--csv-dt must be positive, got {dt}")),
        None => Ok(()),
    }
}

/// Validates the arguments and runs the scenario; `keep_rows` keeps every
/// CSV row in memory as well.
pub fn execute(args: &SimulateArgs, keep_rows: bool) -> Result<(Scenario, Finished), String> {
    let (scn, resumes) = scheduled_from(args)?;
    if args.rig_log.is_some() && scn.realism.control_rate.is_none() {
        return Err("--rig-log writes one row per control sample: give --control-rate HZ (the rig's sample rate)".into());
    }
    let sim = scn
        .build_recording(args.rig_log.is_some())
        .map_err(|e| args.base.message(&e))?;
    let done = integrate(args, sim, &scn, resumes, keep_rows)?;
    if let Some(path) = &args.rig_log {
        let c = done.sim.controller();
        let log = dipc::rig::RigLog::from_readings(c.readings(), c.reads_rates());
        let file =
            File::create(path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        log.write(BufWriter::new(file))
            .map_err(|e| format!("writing {}: {e}", path.display()))?;
    }
    Ok((scn, done))
}

/// Runs to --t-end, streaming CSV rows: one per accepted step, two at a
/// switch (the old law's inputs, then the new one's), or a uniform grid;
/// the gains change at each of `resumes`.
fn integrate(
    args: &SimulateArgs,
    mut sim: Run,
    scn: &Scenario,
    resumes: Vec<Resume>,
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
    let mut balance = Balance::new(scn.t_end);
    let mut write = |csv: &mut Option<CsvWriter<BufWriter<File>>>, s: &Sample| {
        balance.observe(s);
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
    let failure = run_scheduled(
        &mut sim,
        scn.t_end,
        &resumes,
        &mut metrics,
        rows_kind,
        |s| write(&mut csv, s),
    )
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
        balanced: failure.is_none() && balance.balanced(),
        failure,
        resumes,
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
