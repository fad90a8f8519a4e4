//! Command-line grammar. Flags spelled out in the issues are contracts.

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};

use dipc::control::{EnergyTarget, Gains, Strategy};
use dipc::model::{Params, State};
use dipc::sim::Options;

#[derive(Parser)]
#[command(
    name = "dipc",
    version,
    about = "Double inverted pendulum on a cart, headless"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Simulate one run; write its trajectory (CSV) and metrics (JSON, table).
    Simulate(Box<SimulateArgs>),
    /// Time the 6 s scenario of a preset: median and minimum wall time per run.
    Bench(BenchArgs),
    /// Run a scenario and draw states, inputs and E2 vs E2T into a PNG.
    Plot(Box<PlotArgs>),
    /// Sweep two gains, parameters or initial-state components over a grid;
    /// one CSV row per cell.
    Sweep(SweepArgs),
    /// Run seeded random starts (the basin of attraction); one CSV row per start.
    Basin(BasinArgs),
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ControllerKind {
    /// No input: the passive plant.
    None,
    /// Constant inputs --u1 and --u2.
    Constant,
    /// The paper's impulse-momentum swing-up with LQR hand-over.
    SwingUp,
    /// Baseline: cart-only energy pumping (Xin 2011, the paper's [12]),
    /// u2 = 0, with hand-over to the same LQR.
    CartEnergy,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Preset {
    /// Section VI: the paper's parameters, gains and eq. (34) start.
    Paper,
    /// As `paper`, aiming at the printed E2T = 0.615087 J.
    PaperPrintedE2t,
    /// The paper's pendulum with both links hanging at rest: runs step 2.
    Hanging,
}

impl Preset {
    pub fn initial(self) -> State {
        match self {
            Preset::Paper | Preset::PaperPrintedE2t => State::paper_initial(),
            Preset::Hanging => State::hanging(),
        }
    }

    pub fn gains(self) -> Gains {
        let mut g = Gains::default();
        if self == Preset::PaperPrintedE2t {
            g.e2_target = EnergyTarget::Printed;
        }
        g
    }

    pub fn name(self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::PaperPrintedE2t => "paper-printed-e2t",
            Preset::Hanging => "hanging",
        }
    }
}

#[derive(Clone, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct SimulateArgs {
    /// Parameters, gains and initial state to start from.
    #[arg(long, value_enum, default_value = "paper")]
    pub preset: Preset,
    /// Which inputs drive the plant.
    #[arg(long, value_enum, default_value = "swing-up")]
    pub controller: ControllerKind,
    /// Initial state X,XD,TH1,TH1D,TH2,TH2D (m, m/s, rad, rad/s, rad, rad/s);
    /// overrides the preset's.
    #[arg(long, value_parser = parse_state, allow_hyphen_values = true)]
    pub init: Option<State>,
    /// End time (s).
    #[arg(long, default_value_t = 6.0)]
    pub t_end: f64,
    /// Write the trajectory to this CSV file.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Resample the CSV onto a uniform grid of this spacing (s) through the
    /// dense output. Default: a row at every accepted step and at both sides
    /// of every switch.
    #[arg(long)]
    pub csv_dt: Option<f64>,
    /// Write the headline metrics as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Relative tolerance of the adaptive solver.
    #[arg(long, default_value_t = Options::default().rtol)]
    pub rtol: f64,
    /// Absolute tolerance of the adaptive solver.
    #[arg(long, default_value_t = Options::default().atol)]
    pub atol: f64,
    /// Give up after this many solver steps (exit 3), e.g. for very stiff gains.
    #[arg(long)]
    pub max_steps: Option<u64>,
    /// Override a physical parameter, e.g. --param m2=0.12 (repeatable).
    #[arg(long = "param", value_parser = parse_param)]
    pub params: Vec<(String, f64)>,
    /// Override gains, e.g. --gain k1=2,alpha=0.15 (repeatable). Names:
    /// k1 k2 k3 alpha rest_speed handover_angle raise_time q_x q_xd q_th1
    /// q_th1d q_th2 q_th2d r_u1 r_u2, and the baseline's kx kd kv_margin
    /// catch_angle.
    #[arg(long = "gain", value_parser = parse_gains)]
    pub gains: Vec<Vec<(String, f64)>>,
    /// E2T: `computed` (m2·g·(l1 + d2), default), `printed` (0.615087 J) or
    /// a value in J; overrides the preset's.
    #[arg(long, value_parser = parse_target)]
    pub e2t: Option<EnergyTarget>,
    /// Cart force for --controller constant (N).
    #[arg(long, default_value_t = 0.0)]
    pub u1: f64,
    /// Joint-1 torque for --controller constant (N·m).
    #[arg(long, default_value_t = 0.0)]
    pub u2: f64,
    /// Saturate the cart force at ±this (N) (swing-up and cart-energy).
    #[arg(long)]
    pub u1_max: Option<f64>,
    /// Saturate the joint torque at ±this (N·m) (swing-up and cart-energy).
    #[arg(long)]
    pub u2_max: Option<f64>,
    /// Rail half-length (m): the run stops when the cart reaches an end.
    #[arg(long)]
    pub rail: Option<f64>,
    /// Measurement noise σ per state, SX,SXD,STH1,STH1D,STH2,STH2D
    /// (swing-up and cart-energy).
    #[arg(long, value_parser = parse_state_sigma)]
    pub noise: Option<[f64; 6]>,
    /// Seed of the measurement noise.
    #[arg(long, default_value_t = 1)]
    pub noise_seed: u64,
    /// Model mismatch: the controller believes this parameter value, e.g.
    /// --believe m2=0.12 (repeatable; the plant keeps --param's).
    #[arg(long = "believe", value_parser = parse_param)]
    pub believe: Vec<(String, f64)>,
    /// Grid spacing (s) of the "sampled" input peaks in the metrics.
    #[arg(long, default_value_t = 0.01)]
    pub peak_dt: f64,
    /// Print no metrics table.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(clap::Args)]
pub struct PlotArgs {
    /// The scenario, as for `simulate` (its --csv-dt sets the plot's
    /// sampling, default 0.002 s).
    #[command(flatten)]
    pub simulate: SimulateArgs,
    /// Where to write the figure.
    #[arg(long)]
    pub png: PathBuf,
    /// Clip the u1 axis to ±this (N). Default: 1.2 × the sampled peak.
    #[arg(long)]
    pub clip_u1: Option<f64>,
    /// Clip the u2 axis to ±this (N·m). Default: 1.2 × the sampled peak.
    #[arg(long)]
    pub clip_u2: Option<f64>,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SweepController {
    /// The paper's impulse-momentum swing-up with LQR hand-over.
    SwingUp,
    /// Baseline: cart-only energy pumping with hand-over to the same LQR.
    CartEnergy,
}

impl SweepController {
    pub fn strategy(self) -> Strategy {
        match self {
            SweepController::SwingUp => Strategy::SwingUp,
            SweepController::CartEnergy => Strategy::CartEnergy,
        }
    }
}

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct SweepArgs {
    /// Scenario every cell starts from.
    #[arg(long, value_enum, default_value = "paper")]
    pub preset: Preset,
    /// First axis, NAME=FROM:TO:N (a gain such as k1, k3, alpha, or a parameter).
    #[arg(long)]
    pub x: String,
    /// Second axis, NAME=FROM:TO:N.
    #[arg(long)]
    pub y: String,
    /// The controller of every cell.
    #[arg(long, value_enum, default_value = "swing-up")]
    pub controller: SweepController,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Simulated time per cell (s).
    #[arg(long, default_value_t = 6.0)]
    pub t_end: f64,
    /// Where to write one row per cell.
    #[arg(long)]
    pub csv: PathBuf,
}

#[derive(clap::Args)]
pub struct BasinArgs {
    /// Plant and gains every start uses (its initial state is replaced).
    #[arg(long, value_enum, default_value = "paper")]
    pub preset: Preset,
    /// The controller of every run.
    #[arg(long, value_enum, default_value = "swing-up")]
    pub controller: SweepController,
    /// Number of random starts.
    #[arg(long, default_value_t = 1000)]
    pub starts: usize,
    /// Seed of the starts (the same seed gives the same starts).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Simulated time per start (s).
    #[arg(long, default_value_t = 30.0)]
    pub t_end: f64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Gains, NAME=VALUE[,NAME=VALUE...] (as `simulate --gain`).
    #[arg(long = "gain", value_parser = parse_gains)]
    pub gains: Vec<Vec<(String, f64)>>,
    /// A plant parameter, NAME=VALUE (as `simulate --param`); repeatable.
    #[arg(long = "param", value_parser = parse_param)]
    pub params: Vec<(String, f64)>,
    /// Where to write one row per start.
    #[arg(long)]
    pub csv: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct BenchArgs {
    /// Scenario to time.
    #[arg(long, value_enum, default_value = "paper")]
    pub preset: Preset,
    /// Timed runs (after one warm-up run).
    #[arg(long, default_value_t = 200)]
    pub runs: usize,
    /// Simulated time per run (s).
    #[arg(long, default_value_t = 6.0)]
    pub t_end: f64,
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

fn parse_state_sigma(s: &str) -> Result<[f64; 6], String> {
    parse_state(s).map(|st| st.to_array())
}

fn parse_pair(s: &str) -> Result<(String, f64), String> {
    let (name, value) = s.split_once('=').ok_or("expected NAME=VALUE")?;
    let value: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("`{value}` is not a number"))?;
    Ok((name.trim().to_owned(), value))
}

fn parse_param(s: &str) -> Result<(String, f64), String> {
    let (name, value) = parse_pair(s)?;
    Params::paper().get(&name).map_err(|e| e.to_string())?;
    Ok((name, value))
}

fn parse_gains(s: &str) -> Result<Vec<(String, f64)>, String> {
    s.split(',')
        .map(|item| {
            let (name, value) = parse_pair(item)?;
            Gains::default().get(&name).map_err(|e| e.to_string())?;
            Ok((name, value))
        })
        .collect()
}

fn parse_target(s: &str) -> Result<EnergyTarget, String> {
    match s {
        "computed" => Ok(EnergyTarget::Computed),
        "printed" => Ok(EnergyTarget::Printed),
        v => v
            .parse::<f64>()
            .map(EnergyTarget::Custom)
            .map_err(|_| format!("`{v}`: expected computed, printed or a number (J)")),
    }
}
