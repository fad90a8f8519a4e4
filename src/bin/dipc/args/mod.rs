//! Command-line grammar. Flags spelled out in the issues are contracts.
//! Every verb that runs scenarios flattens the same [`ScenarioArgs`].

mod realism;
mod scenario;
mod values;

use std::path::PathBuf;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

use dipc::control::{GAIN_FIELDS, REALISM_FIELDS};
use dipc::model::PARAM_FIELDS;
use dipc::rig::FitOptions;
use dipc::sim::PAPER_T_END;
use dipc::study::robustness::{self, Criterion};
use dipc::study::tune::{self, Objective};

pub use scenario::{ScenarioArgs, ThreadsArgs};
use values::{objective, parse_ladder, table_help};

/// Parses the command line; `--help` lists every parameter, gain and
/// realism knob from their tables, so the help cannot fall behind them.
pub fn parse() -> Result<Cli, clap::Error> {
    let names = format!(
        "{}\n\n{}\n\n{}",
        table_help("Parameters (--param NAME=VALUE)", &PARAM_FIELDS),
        table_help("Gains (--gain NAME=VALUE)", &GAIN_FIELDS),
        table_help(
            "Realism (--NAME VALUE, dashed; the rail's is --rail)",
            &REALISM_FIELDS
        )
    );
    let mut cmd = Cli::command();
    for sub in [
        "simulate",
        "plot",
        "basin",
        "sweep",
        "robustness",
        "tune",
        "bench",
        "push-margin",
        "identify",
        "excite",
    ] {
        cmd = cmd.mut_subcommand(sub, |c| c.after_long_help(names.clone()));
    }
    let mut matches = cmd.try_get_matches()?;
    refuse_flags_beside_scenario(&matches)?;
    let t_end_given = t_end_beside_scenario(&matches);
    let mut cli = Cli::from_arg_matches_mut(&mut matches)?;
    if let Some(t) = t_end_given {
        eprintln!("note: --t-end {t} overrides the horizon of the --scenario file");
        match &mut cli.command {
            Command::Simulate(a) => a.t_end_given = true,
            Command::Plot(a) => a.simulate.t_end_given = true,
            Command::Tune(a) => a.simulate.t_end_given = true,
            _ => {}
        }
    }
    Ok(cli)
}

/// `--t-end`'s value when given on the command line beside `--scenario`:
/// it overrides the file's horizon (every verb; the studies' own default
/// horizon is theirs, the file's is not used by them).
fn t_end_beside_scenario(m: &clap::ArgMatches) -> Option<f64> {
    use clap::parser::ValueSource;
    let (_, sub) = m.subcommand()?;
    let given = |id: &str| {
        matches!(sub.try_contains_id(id), Ok(true))
            && sub.value_source(id) == Some(ValueSource::CommandLine)
    };
    (given("scenario") && given("t_end"))
        .then(|| sub.get_one::<f64>("t_end").copied())
        .flatten()
}

/// With `--scenario FILE`, every scenario flag given on the command line
/// (every flag of [`ScenarioArgs`], so a flag added later is refused too)
/// is an error naming them all. `--t-end` is not one: it overrides the
/// file's horizon ([`t_end_beside_scenario`]).
fn refuse_flags_beside_scenario(m: &clap::ArgMatches) -> Result<(), clap::Error> {
    use clap::parser::ValueSource;
    let Some((_, sub)) = m.subcommand() else {
        return Ok(());
    };
    if !matches!(sub.try_contains_id("scenario"), Ok(true))
        || sub.value_source("scenario") != Some(ValueSource::CommandLine)
    {
        return Ok(());
    }
    let scenario = <ScenarioArgs as clap::Args>::augment_args(clap::Command::new("scenario"));
    let given: Vec<String> = scenario
        .get_arguments()
        .filter(|a| a.get_id() != "scenario")
        .filter(|a| sub.value_source(a.get_id().as_str()) == Some(ValueSource::CommandLine))
        .map(|a| format!("--{}", a.get_long().unwrap_or(a.get_id().as_str())))
        .collect();
    if given.is_empty() {
        return Ok(());
    }
    Err(clap::Error::raw(
        clap::error::ErrorKind::ArgumentConflict,
        format!(
            "--scenario defines the whole scenario: remove {}\n",
            given.join(", ")
        ),
    ))
}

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
    /// Time a scenario (the paper's 6 s by default): median and minimum wall time per run.
    Bench(Box<BenchArgs>),
    /// Run a scenario and draw states, inputs and E2 vs E2T into a PNG.
    Plot(Box<PlotArgs>),
    /// Sweep two gains, parameters or initial-state components over a grid;
    /// one CSV row per cell.
    Sweep(Box<SweepArgs>),
    /// Run seeded random starts (the basin of attraction); one CSV row per start.
    Basin(Box<BasinArgs>),
    /// Score robustness: six criteria (model, noise, torque_noise,
    /// torque_response, delay, perturbation), each a ladder of levels with
    /// seeded runs; a table and one summary line.
    Robustness(Box<RobustnessArgs>),
    /// Search the free gains for the best objective whose run stabilises
    /// within the limits; prints progress, then the gains as --gain reads
    /// them.
    Tune(Box<TuneArgs>),
    /// The largest push the balance takes: run until it rests balanced,
    /// then bisect the impulse at a body (its own exit tests and the limits
    /// decide); one line.
    PushMargin(Box<PushMarginArgs>),
    /// Fit the plant to a rig's log: the six combinations of masses,
    /// lengths and inertias the motion depends on and the friction, with
    /// 95 % intervals, the unexcited ones named, the prediction error on a
    /// held-out part; the model as a scenario (--json) or --believe flags.
    Identify(Box<IdentifyArgs>),
    /// Write an excitation to play on the bench (t,u1,u2 at the control
    /// rate, and the stated cart-centring PD kp,kd the bench adds):
    /// multisines on both inputs, from hanging, inside the limits and the rail.
    Excite(Box<ExciteArgs>),
}

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct IdentifyArgs {
    /// The rig's log (CSV: t, x, th1, th2, u1, u2; xdot, th1dot, th2dot
    /// used when present; docs/cli.md).
    pub log: PathBuf,
    /// The rig's scenario: its g and delay are used, its plant and
    /// believed model replaced in --json.
    #[command(flatten)]
    pub base: ScenarioArgs,
    /// Another layout: READING=COLUMN[:unit=U][:sign=-1][:offset=V],…
    /// (readings t, x, th1, th2, u1, u2, xdot, th1dot, th2dot; units such
    /// as ms, mm, deg, counts/4096, or a number: SI per unit).
    #[arg(long)]
    pub columns: Option<String>,
    /// What a scale and a ruler give: m2, and m1 or d1 (and l2), e.g.
    /// --fix m2=0.1,d1=0.312; the scenario's values otherwise.
    #[arg(long)]
    pub fix: Option<String>,
    /// Fit the delay between command and actuator (else the scenario's
    /// --delay, 0 without one).
    #[arg(long)]
    pub fit_delay: bool,
    /// The longest delay tried by --fit-delay (s; at most 0.1).
    #[arg(long, default_value_t = 0.01)]
    pub max_delay: f64,
    /// Cut-off of the zero-phase low-pass on both sides of the equations (Hz).
    #[arg(long, default_value_t = FitOptions::default().cutoff)]
    pub cutoff: f64,
    /// Cut-off of the light low-pass on the positions before they are
    /// differentiated into rates (Hz; at most 0.4 × the sample rate).
    #[arg(long, default_value_t = FitOptions::default().state_cutoff)]
    pub state_cutoff: f64,
    /// Fraction of the log, at its end, held out to measure the
    /// prediction error.
    #[arg(long, default_value_t = FitOptions::default().holdout)]
    pub holdout: f64,
    /// Replay this other log's commands on the fitted model, window by
    /// window, and print the error.
    #[arg(long, value_name = "LOG2")]
    pub validate: Option<PathBuf>,
    /// Length of each replay window (s).
    #[arg(long, default_value_t = 0.5)]
    pub window: f64,
    /// Draw the log (the --validate one if given, else the held-out part)
    /// against the model's replay into this PNG.
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// Write the scenario with the fit as plant and believed model (for
    /// every verb's --scenario), and the fit itself.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Print the fit as --believe flags on stdout (the report goes to stderr).
    #[arg(long)]
    pub believe_args: bool,
}

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct ExciteArgs {
    /// The rig: its control rate, limits, encoders and delay (the
    /// excitation is tried on its model); its rail (--rail, 0.5 m
    /// without one) bounds the cart.
    #[command(flatten)]
    pub base: ScenarioArgs,
    /// Where to write t,u1,u2.
    #[arg(long)]
    pub out: PathBuf,
    /// Length (s).
    #[arg(long, default_value_t = 60.0)]
    pub duration: f64,
    /// Frequency band LOW:HIGH (Hz).
    #[arg(long, default_value = "0.1:5")]
    pub band: String,
    /// The cart force multisine's peak (N); default 30 % of the limit.
    #[arg(long)]
    pub peak_u1: Option<f64>,
    /// The joint torque multisine's peak (N·m); default 30 % of the limit.
    #[arg(long)]
    pub peak_u2: Option<f64>,
    /// The stated cart-centring PD the bench runs, KP:KD (N/m : N·s/m) on
    /// the measured cart position: u1 += −KP·x − KD·ẋ.
    #[arg(long, default_value = "100:40")]
    pub pd: String,
    /// Also write the simulated rig's log here (what the bench would record).
    #[arg(long)]
    pub rig_log: Option<PathBuf>,
}

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct PushMarginArgs {
    /// The scenario whose balance is pushed (its own perturbations are
    /// left out).
    #[command(flatten)]
    pub base: ScenarioArgs,
    /// Where the pushes act: cart, joint2 or tip2.
    #[arg(long, default_value = "tip2", value_parser = body())]
    pub body: dipc::model::kinematics::Body,
}

/// A body by its name (`cart`, `joint2`, `tip2`).
fn body() -> impl clap::builder::TypedValueParser<Value = dipc::model::kinematics::Body> {
    use clap::builder::TypedValueParser;
    use dipc::model::kinematics::Body;
    clap::builder::PossibleValuesParser::new(Body::ALL.map(Body::as_str))
        .map(|s: String| Body::parse(&s).expect("a listed body"))
}

#[derive(Clone, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub base: ScenarioArgs,
    /// End time (s). With --scenario, the file's horizon unless given.
    #[arg(long, default_value_t = PAPER_T_END)]
    pub t_end: f64,
    /// `--t-end` was given beside `--scenario` (set by [`parse`]).
    #[arg(skip)]
    pub t_end_given: bool,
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
    /// Write what a rig logs to this CSV: per control sample, t, the
    /// sensors' readings x, th1, th2 (after encoders and noise; xdot,
    /// th1dot, th2dot too where no encoders are modelled) and the commands
    /// sent u1, u2 (after the limits, before input noise and delay). Needs
    /// --control-rate. See docs/cli.md.
    #[arg(long, value_name = "FILE")]
    pub rig_log: Option<PathBuf>,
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

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct SweepArgs {
    /// The scenario every cell starts from.
    #[command(flatten)]
    pub base: ScenarioArgs,
    /// First axis, NAME=FROM:TO:N (a gain such as k1, k3, alpha, a
    /// parameter, a realism knob or an initial-state component).
    #[arg(long)]
    pub x: String,
    /// Second axis, NAME=FROM:TO:N.
    #[arg(long)]
    pub y: String,
    #[command(flatten)]
    pub threads: ThreadsArgs,
    /// Simulated time per cell (s).
    #[arg(long, default_value_t = PAPER_T_END)]
    pub t_end: f64,
    /// Where to write one row per cell.
    #[arg(long)]
    pub csv: PathBuf,
}

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct BasinArgs {
    /// The scenario every start uses (its initial state is replaced).
    #[command(flatten)]
    pub base: ScenarioArgs,
    /// Number of random starts.
    #[arg(long, default_value_t = 1000)]
    pub starts: usize,
    /// Seed of the starts (the same seed gives the same starts).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Simulated time per start (s).
    #[arg(long, default_value_t = 30.0)]
    pub t_end: f64,
    #[command(flatten)]
    pub threads: ThreadsArgs,
    /// Where to write one row per start.
    #[arg(long)]
    pub csv: Option<PathBuf>,
}

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct RobustnessArgs {
    /// The scenario every run starts from (each criterion adds its imperfection).
    #[command(flatten)]
    pub base: ScenarioArgs,
    /// Seed of every run's randomness (the same seed gives the same card).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Seeded runs per level.
    #[arg(long, default_value_t = robustness::RUNS)]
    pub runs: usize,
    /// Simulated time per run (s); the last 2 s decide whether it ended
    /// balanced (the cart-energy baseline needs about 14).
    #[arg(long, default_value_t = robustness::HORIZON)]
    pub t_end: f64,
    /// Replace a criterion's ladder, e.g. --levels delay=1e-4,5e-4,1e-3
    /// (repeatable).
    #[arg(long = "levels", value_parser = parse_ladder)]
    pub levels: Vec<(Criterion, Vec<f64>)>,
    #[command(flatten)]
    pub threads: ThreadsArgs,
    /// Write the card (levels, fractions, scores, every run's outcome) as
    /// JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct TuneArgs {
    /// The scenario searched around (its gains are the start); --csv and
    /// --json get the tuned run, as `dipc simulate --gain …` writes it.
    #[command(flatten)]
    pub simulate: SimulateArgs,
    /// Largest |u1| allowed, the true peak (N).
    #[arg(long)]
    pub max_u1: Option<f64>,
    /// Largest |u2| allowed, the true peak (N·m).
    #[arg(long)]
    pub max_u2: Option<f64>,
    /// Largest cart travel |x| allowed (m).
    #[arg(long)]
    pub max_x: Option<f64>,
    /// The gains searched, comma-separated (any gain names).
    #[arg(long, value_delimiter = ',', default_value = "k1,k2,k3,alpha")]
    pub free: Vec<String>,
    /// What is minimised among the runs that stabilise within the limits.
    #[arg(long, default_value = "t_lqr", value_parser = objective())]
    pub objective: Objective,
    /// Runs allowed.
    #[arg(long, default_value_t = tune::BUDGET)]
    pub budget: usize,
    /// Seed of the simplex steps: another seed, another path to (maybe)
    /// another optimum; the same seed, the same search.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The search's four independent parts run on these threads; with 1,
    /// progress is shown run by run, otherwise part by part.
    #[command(flatten)]
    pub threads: ThreadsArgs,
}

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct BenchArgs {
    /// The scenario to time.
    #[command(flatten)]
    pub base: ScenarioArgs,
    /// Timed runs (after one warm-up run).
    #[arg(long, default_value_t = 200)]
    pub runs: usize,
    /// Simulated time per run (s).
    #[arg(long, default_value_t = PAPER_T_END)]
    pub t_end: f64,
}
