//! The headless CLI: `dipc simulate ...` writes a trajectory as CSV.
//! Errors print one line and exit with status 2.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

use dipc::control::{Constant, Controller, Passive};
use dipc::model::{Params, State};
use dipc::sim::csv::CsvWriter;
use dipc::sim::{Options, Simulation};

#[derive(Parser)]
#[command(
    name = "dipc",
    version,
    about = "Double inverted pendulum on a cart, headless"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate one run and write its trajectory.
    Simulate(SimulateArgs),
}

#[derive(Clone, Copy, ValueEnum)]
enum ControllerKind {
    /// No input: the passive plant.
    None,
    /// Constant inputs --u1 and --u2.
    Constant,
}

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
struct SimulateArgs {
    /// Which inputs drive the plant.
    #[arg(long, value_enum, default_value = "none")]
    controller: ControllerKind,
    /// Initial state X,XD,TH1,TH1D,TH2,TH2D (m, m/s, rad, rad/s, rad, rad/s).
    /// Default: the paper's eq. (34).
    #[arg(long, value_parser = parse_state, allow_hyphen_values = true)]
    init: Option<State>,
    /// End time (s).
    #[arg(long, default_value_t = 6.0)]
    t_end: f64,
    /// Write the trajectory to this CSV file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Resample the CSV onto a uniform grid of this spacing (s) through the
    /// dense output. Default: one row per accepted step.
    #[arg(long)]
    csv_dt: Option<f64>,
    /// Relative tolerance of the adaptive solver.
    #[arg(long, default_value_t = Options::default().rtol)]
    rtol: f64,
    /// Absolute tolerance of the adaptive solver.
    #[arg(long, default_value_t = Options::default().atol)]
    atol: f64,
    /// Override a physical parameter, e.g. --param m2=0.12 (repeatable).
    #[arg(long = "param", value_parser = parse_param)]
    params: Vec<(String, f64)>,
    /// Cart force for --controller constant (N).
    #[arg(long, default_value_t = 0.0)]
    u1: f64,
    /// Joint-1 torque for --controller constant (N·m).
    #[arg(long, default_value_t = 0.0)]
    u2: f64,
}

fn parse_state(s: &str) -> Result<State, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| {
            x.trim()
                .parse::<f64>()
                .map_err(|_| format!("`{x}` is not a number"))
        })
        .collect::<Result<_, _>>()?;
    let arr: [f64; 6] = v
        .try_into()
        .map_err(|v: Vec<f64>| format!("expected 6 comma-separated values, got {}", v.len()))?;
    let state = State::from_array(arr);
    if state.is_finite() {
        Ok(state)
    } else {
        Err("every component must be finite".into())
    }
}

fn parse_param(s: &str) -> Result<(String, f64), String> {
    let (name, value) = s.split_once('=').ok_or("expected NAME=VALUE")?;
    let value: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("`{value}` is not a number"))?;
    Params::paper()
        .get(name.trim())
        .map_err(|e| e.to_string())?;
    Ok((name.trim().to_owned(), value))
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            let rendered = e.render().to_string();
            let line = rendered
                .lines()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("error");
            eprintln!("{line} (see `dipc --help`)");
            return ExitCode::from(2);
        }
    };
    match cli.command {
        Command::Simulate(args) => match simulate(&args) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(2)
            }
        },
    }
}

fn simulate(args: &SimulateArgs) -> Result<(), String> {
    let mut params = Params::paper();
    for (name, value) in &args.params {
        params.set(name, *value).map_err(|e| e.to_string())?;
    }
    if !(args.t_end.is_finite() && args.t_end > 0.0) {
        return Err(format!("--t-end must be positive, got {}", args.t_end));
    }
    if let Some(dt) = args.csv_dt {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(format!("--csv-dt must be positive, got {dt}"));
        }
    }
    let opts = Options {
        rtol: args.rtol,
        atol: args.atol,
        ..Options::default()
    };
    let init = args.init.unwrap_or_else(State::paper_initial);
    match args.controller {
        ControllerKind::None => run(args, params, Passive, init, opts),
        ControllerKind::Constant => {
            let c = Constant {
                u1: args.u1,
                u2: args.u2,
            };
            run(args, params, c, init, opts)
        }
    }
}

fn run<C: Controller>(
    args: &SimulateArgs,
    params: Params,
    controller: C,
    init: State,
    opts: Options,
) -> Result<(), String> {
    let mut sim = Simulation::new(params, controller, init, opts).map_err(|e| e.to_string())?;
    let mut writer = match &args.csv {
        Some(path) => {
            let file =
                File::create(path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            Some(CsvWriter::new(BufWriter::new(file)).map_err(|e| e.to_string())?)
        }
        None => None,
    };
    let mut io_error = None;
    let mut emit = |w: &mut CsvWriter<BufWriter<File>>, s| {
        if let Err(e) = w.write(&s) {
            io_error.get_or_insert(e.to_string());
        }
    };
    if let Some(w) = writer.as_mut() {
        emit(w, sim.sample());
    }
    // Grid points still to write when resampling: k·dt for k = next_k, ...
    let mut next_k: u64 = 1;
    sim.run_until(args.t_end, |sim, info| {
        let Some(w) = writer.as_mut() else { return };
        match args.csv_dt {
            None => emit(w, sim.sample()),
            Some(dt) => loop {
                let t = next_k as f64 * dt;
                if t > info.t + 1e-12 * info.t.max(1.0) || t > args.t_end + 1e-12 {
                    break;
                }
                let s = State::from_array(info.dense.eval(t.min(info.t)));
                emit(w, sim.sample_at(t, &s));
                next_k += 1;
            },
        }
    })
    .map_err(|e| e.to_string())?;
    if let Some(e) = io_error {
        return Err(format!("writing CSV: {e}"));
    }
    if let Some(mut w) = writer {
        w.flush().map_err(|e| format!("writing CSV: {e}"))?;
    }
    let st = sim.stats();
    let s = sim.state();
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "t={} steps={} rejected={} evaluations={} final={},{},{},{},{},{}",
        sim.t(),
        st.accepted,
        st.rejected,
        st.evaluations,
        s.x,
        s.xd,
        s.th1,
        s.th1d,
        s.th2,
        s.th2d
    );
    Ok(())
}
