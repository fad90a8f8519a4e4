//! Command-line grammar. Flags spelled out in the issues are contracts.

use std::path::PathBuf;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

use dipc::control::{ControllerKind, EnergyTarget, Gains, GAIN_FIELDS};
use dipc::model::{Field, Params, State, PARAM_FIELDS};
use dipc::sim::{Perturbation, Preset, Scenario, PAPER_T_END};
use dipc::solver::{Options, Scheme};
use dipc::study::robustness::{self, Criterion};
use dipc::study::tune::{self, Objective};

/// `name — help (unit)` for every row of a table, one per line.
fn table_help<T>(title: &str, fields: &[Field<T>]) -> String {
    let rows: Vec<String> = fields
        .iter()
        .map(|f| {
            let unit = if f.unit.is_empty() {
                String::new()
            } else {
                format!(" ({})", f.unit)
            };
            format!("  {:<15} {}{unit}, default {}", f.name, f.help, f.default)
        })
        .collect();
    format!("{title}:\n{}", rows.join("\n"))
}

/// Parses the command line; `--help` lists every parameter and gain from
/// their tables, so the help cannot fall behind them.
pub fn parse() -> Result<Cli, clap::Error> {
    let names = format!(
        "{}\n\n{}",
        table_help("Parameters (--param NAME=VALUE)", &PARAM_FIELDS),
        table_help("Gains (--gain NAME=VALUE)", &GAIN_FIELDS)
    );
    let mut cmd = Cli::command();
    for sub in ["simulate", "plot", "basin", "sweep", "robustness", "tune"] {
        cmd = cmd.mut_subcommand(sub, |c| c.after_long_help(names.clone()));
    }
    let mut matches = cmd.try_get_matches()?;
    refuse_flags_beside_scenario(&matches)?;
    Cli::from_arg_matches_mut(&mut matches)
}

/// Flags of [`SimulateArgs`] that choose outputs, not the scenario: the
/// only ones `--scenario FILE` takes beside it.
const OUTPUT_FLAGS: [&str; 5] = ["scenario", "csv", "csv_dt", "json", "quiet"];

/// With `--scenario FILE`, every other flag of [`SimulateArgs`] given on
/// the command line (any not in [`OUTPUT_FLAGS`], so a flag added later is
/// refused too) is an error naming them all.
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
    let simulate = <SimulateArgs as clap::Args>::augment_args(clap::Command::new("simulate"));
    let given: Vec<String> = simulate
        .get_arguments()
        .map(|a| a.get_id().as_str())
        .filter(|id| !OUTPUT_FLAGS.contains(id))
        .filter(|id| sub.value_source(id) == Some(ValueSource::CommandLine))
        .map(|id| {
            let arg = simulate.get_arguments().find(|a| a.get_id() == id);
            format!("--{}", arg.and_then(|a| a.get_long()).unwrap_or(id))
        })
        .collect();
    if given.is_empty() {
        return Ok(());
    }
    Err(clap::Error::raw(
        clap::error::ErrorKind::ArgumentConflict,
        format!(
            "--scenario defines the whole scenario: remove {} (only --csv, --csv-dt, --json and --quiet may be added)\n",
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
    /// Time the 6 s scenario of a preset: median and minimum wall time per run.
    Bench(BenchArgs),
    /// Run a scenario and draw states, inputs and E2 vs E2T into a PNG.
    Plot(Box<PlotArgs>),
    /// Sweep two gains, parameters or initial-state components over a grid;
    /// one CSV row per cell.
    Sweep(SweepArgs),
    /// Run seeded random starts (the basin of attraction); one CSV row per start.
    Basin(BasinArgs),
    /// Score robustness: six criteria (model, noise, torque_noise,
    /// torque_response, delay, perturbation), each a ladder of levels with
    /// seeded runs; a table and one summary line.
    Robustness(RobustnessArgs),
    /// Search the free gains for the best objective whose run stabilises
    /// within the limits; prints progress, then the gains as --gain reads
    /// them.
    Tune(Box<TuneArgs>),
}

/// `--preset`: the core's presets, by name.
fn preset() -> impl TypedValueParser<Value = Preset> {
    PossibleValuesParser::new(Preset::ALL.map(|p| PossibleValue::new(p.name()).help(p.help())))
        .map(|s| Preset::parse(&s).expect("a listed preset"))
}

/// `--controller`: the methods of `list`, by id.
fn method(list: &'static [ControllerKind]) -> impl TypedValueParser<Value = ControllerKind> {
    let values = list
        .iter()
        .map(|m| PossibleValue::new(m.as_str()).help(m.spec().help));
    PossibleValuesParser::new(values).map(|s| ControllerKind::parse(&s).expect("a listed method"))
}

/// `--solver`: the adaptive Runge–Kutta pairs, by name.
fn solver() -> impl TypedValueParser<Value = Scheme> {
    let help = |m: Scheme| match m {
        Scheme::Dopri5 => "Dormand–Prince 5(4): the default, cheapest per step",
        Scheme::Dop853 => "Dormand–Prince 8(5,3): fewer evaluations below rtol ≈ 1e-10",
    };
    PossibleValuesParser::new(Scheme::ALL.map(|m| PossibleValue::new(m.name()).help(help(m))))
        .map(|s| Scheme::parse(&s).expect("a listed solver"))
}

/// Every method `simulate` runs: the open loops, then the swing-ups.
const ANY_METHOD: [ControllerKind; 4] = [
    ControllerKind::OPEN_LOOP[0],
    ControllerKind::OPEN_LOOP[1],
    ControllerKind::ALL[0],
    ControllerKind::ALL[1],
];

#[derive(Clone, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct SimulateArgs {
    /// Parameters, gains and initial state to start from.
    #[arg(long, default_value = "paper", value_parser = preset())]
    pub preset: Preset,
    /// Which inputs drive the plant.
    #[arg(long, default_value = "swing-up", value_parser = method(&ANY_METHOD))]
    pub controller: ControllerKind,
    /// Initial state X,XD,TH1,TH1D,TH2,TH2D (m, m/s, rad, rad/s, rad, rad/s);
    /// overrides the preset's.
    #[arg(long, value_parser = parse_state, allow_hyphen_values = true)]
    pub init: Option<State>,
    /// End time (s).
    #[arg(long, default_value_t = PAPER_T_END)]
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
    #[command(flatten)]
    pub solver: SolverArgs,
    /// Give up after this many solver steps (exit 3), e.g. for very stiff gains.
    #[arg(long)]
    pub max_steps: Option<u64>,
    #[command(flatten)]
    pub plant: PlantArgs,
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
    /// Sample the controller at this rate (Hz), its inputs held between
    /// samples (zero-order hold). Default: continuous, as in the paper.
    #[arg(long)]
    pub control_rate: Option<f64>,
    /// Pure input delay (s) from a sample to its command acting (needs
    /// --control-rate).
    #[arg(long)]
    pub delay: Option<f64>,
    /// First-order actuator lag of u1 and u2 (time constant, s; needs
    /// --control-rate).
    #[arg(long)]
    pub actuator_lag: Option<f64>,
    /// σ of smooth noise on the cart force (N).
    #[arg(long)]
    pub u1_noise: Option<f64>,
    /// σ of smooth noise on the joint torque (N·m).
    #[arg(long)]
    pub u2_noise: Option<f64>,
    /// Joint encoders' counts per revolution; velocities then come from a
    /// filtered difference (needs --control-rate).
    #[arg(long)]
    pub enc_counts: Option<f64>,
    /// Cart encoder resolution (m per count; needs --control-rate).
    #[arg(long)]
    pub enc_cart: Option<f64>,
    /// Cut-off of the encoders' velocity low-pass (Hz, default 200).
    #[arg(long)]
    pub enc_filter: Option<f64>,
    /// Model mismatch: the controller believes this parameter value, e.g.
    /// --believe m2=0.12 (repeatable; the plant keeps --param's). Friction
    /// (b0, c0, b1, b2) is unknown to the controller unless believed.
    #[arg(long = "believe", value_parser = parse_param)]
    pub believe: Vec<(String, f64)>,
    /// Grid spacing (s) of the "sampled" input peaks in the metrics.
    #[arg(long, default_value_t = 0.01)]
    pub peak_dt: f64,
    #[command(flatten)]
    pub perturb: PerturbArgs,
    /// Run the scenario of this file again, to the last bit: a `--json`
    /// output, an app export, a bare JSON scenario, or a file holding a
    /// share link (a line starting `#v1&`, or a URL containing it; what a
    /// link does not carry — horizon, solver, peak grid, constant inputs —
    /// is the paper preset's). Every other scenario flag is refused with it
    /// (the file says everything); --csv, --csv-dt, --json and --quiet may
    /// be added. See docs/cli.md.
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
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
    /// Scenario every cell starts from.
    #[arg(long, default_value = "paper", value_parser = preset())]
    pub preset: Preset,
    /// First axis, NAME=FROM:TO:N (a gain such as k1, k3, alpha, or a parameter).
    #[arg(long)]
    pub x: String,
    /// Second axis, NAME=FROM:TO:N.
    #[arg(long)]
    pub y: String,
    /// The controller of every cell.
    #[arg(long, default_value = "swing-up", value_parser = method(&ControllerKind::ALL))]
    pub controller: ControllerKind,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Simulated time per cell (s).
    #[arg(long, default_value_t = PAPER_T_END)]
    pub t_end: f64,
    /// Where to write one row per cell.
    #[arg(long)]
    pub csv: PathBuf,
    #[command(flatten)]
    pub perturb: PerturbArgs,
    #[command(flatten)]
    pub plant: PlantArgs,
}

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct BasinArgs {
    /// Plant and gains every start uses (its initial state is replaced).
    #[arg(long, default_value = "paper", value_parser = preset())]
    pub preset: Preset,
    /// The controller of every run.
    #[arg(long, default_value = "swing-up", value_parser = method(&ControllerKind::ALL))]
    pub controller: ControllerKind,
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
    #[command(flatten)]
    pub plant: PlantArgs,
    /// Where to write one row per start.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    #[command(flatten)]
    pub perturb: PerturbArgs,
}

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct RobustnessArgs {
    /// Plant, gains and initial state every run starts from.
    #[arg(long, default_value = "paper", value_parser = preset())]
    pub preset: Preset,
    /// The controller of every run.
    #[arg(long, default_value = "swing-up", value_parser = method(&ControllerKind::ALL))]
    pub controller: ControllerKind,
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
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Write the card (levels, fractions, scores, every run's outcome) as
    /// JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
    #[command(flatten)]
    pub perturb: PerturbArgs,
    #[command(flatten)]
    pub plant: PlantArgs,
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
    /// Threads for the search's four independent parts (default: all
    /// cores; the result is the same on any number). With 1, progress is
    /// shown run by run; otherwise part by part.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// `--objective`: the search's objectives, by name.
fn objective() -> impl TypedValueParser<Value = Objective> {
    PossibleValuesParser::new(Objective::ALL.map(|o| PossibleValue::new(o.name()).help(o.help())))
        .map(|s| {
            Objective::ALL
                .into_iter()
                .find(|o| o.name() == s)
                .expect("a listed objective")
        })
}

/// `--rtol`, `--atol`, `--solver`: the adaptive solver's choices.
#[derive(Clone, clap::Args)]
pub struct SolverArgs {
    /// Relative tolerance of the adaptive solver.
    #[arg(long, default_value_t = Options::default().rtol)]
    pub rtol: f64,
    /// Absolute tolerance of the adaptive solver.
    #[arg(long, default_value_t = Options::default().atol)]
    pub atol: f64,
    /// The adaptive solver.
    #[arg(long = "solver", default_value = "dopri5", value_parser = solver())]
    pub scheme: Scheme,
}

impl SolverArgs {
    /// The solver options they give (the rest at their defaults).
    pub fn options(&self) -> Options {
        Options {
            rtol: self.rtol,
            atol: self.atol,
            scheme: self.scheme,
            ..Options::default()
        }
    }
}

/// `--param`, `--gain`: the plant and the gains over the preset's, the same
/// on every verb that runs scenarios.
#[derive(Clone, clap::Args)]
pub struct PlantArgs {
    /// Override a physical parameter, e.g. --param m2=0.12 (repeatable).
    #[arg(long = "param", value_parser = parse_param)]
    pub params: Vec<(String, f64)>,
    /// Override gains, e.g. --gain k1=2,alpha=0.15 (repeatable; every name
    /// is listed at the end of --help).
    #[arg(long = "gain", value_parser = parse_gains)]
    pub gains: Vec<Vec<(String, f64)>>,
}

impl PlantArgs {
    /// Sets the parameters, then the gains, on `scn`.
    pub fn apply(&self, scn: &mut Scenario) -> Result<(), String> {
        for (name, value) in &self.params {
            scn.params.set(name, *value).map_err(|e| e.to_string())?;
        }
        self.apply_gains(scn)
    }

    /// Sets the gains only (over a scenario file's own).
    pub fn apply_gains(&self, scn: &mut Scenario) -> Result<(), String> {
        for (name, value) in self.gains.iter().flatten() {
            scn.gains.set(name, *value).map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

/// `--push`, `--drag`, `--hold`: what a hand does to the plant (the
/// controller is not told). Repeatable; together they are the scenario's
/// perturbations.
#[derive(Clone, clap::Args)]
pub struct PerturbArgs {
    /// A horizontal impulse J (N·s) on BODY (cart, joint2, tip2) from T (s),
    /// a constant force over 0.05 s, e.g. --push tip2:3:0.05 (repeatable).
    #[arg(long = "push", value_name = "BODY:T:J", value_parser = perturbation("push"), allow_hyphen_values = true)]
    pub push: Vec<Perturbation>,
    /// From T0 to T1 (s) a spring (30 N/m, at most 20 N) pulls BODY towards
    /// the world point (X, Y) m, y up, origin at the rail's centre
    /// (repeatable).
    #[arg(long = "drag", value_name = "BODY:T0:T1:X:Y", value_parser = perturbation("drag"), allow_hyphen_values = true)]
    pub drag: Vec<Perturbation>,
    /// From T0 to T1 (s) the same spring holds BODY where it was at T0: a
    /// hand holding it still, e.g. --hold tip2:3:8 (repeatable).
    #[arg(long = "hold", value_name = "BODY:T0:T1", value_parser = perturbation("hold"), allow_hyphen_values = true)]
    pub hold: Vec<Perturbation>,
}

impl PerturbArgs {
    /// Every perturbation given: pushes, then drags, then holds.
    pub fn list(&self) -> Vec<Perturbation> {
        [&self.push, &self.drag, &self.hold]
            .into_iter()
            .flatten()
            .copied()
            .collect()
    }
}

/// A perturbation flag's parser: the error names the flag and the reason.
fn perturbation(kind: &'static str) -> impl Fn(&str) -> Result<Perturbation, String> + Clone {
    move |s| Perturbation::parse(kind, s)
}

#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct BenchArgs {
    /// Scenario to time.
    #[arg(long, default_value = "paper", value_parser = preset())]
    pub preset: Preset,
    /// Which inputs drive the plant (`none`: the passive pendulum).
    #[arg(long, default_value = "swing-up", value_parser = method(&ANY_METHOD))]
    pub controller: ControllerKind,
    /// Timed runs (after one warm-up run).
    #[arg(long, default_value_t = 200)]
    pub runs: usize,
    /// Simulated time per run (s).
    #[arg(long, default_value_t = PAPER_T_END)]
    pub t_end: f64,
    #[command(flatten)]
    pub solver: SolverArgs,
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

fn parse_ladder(s: &str) -> Result<(Criterion, Vec<f64>), String> {
    let (name, values) = s.split_once('=').ok_or("expected CRITERION=L1,L2,...")?;
    let names = Criterion::ALL.map(Criterion::name).join(", ");
    let c = Criterion::parse(name.trim())
        .ok_or_else(|| format!("unknown criterion `{}` (known: {names})", name.trim()))?;
    let levels = values
        .split(',')
        .map(|v| {
            let l: f64 = v
                .trim()
                .parse()
                .map_err(|_| format!("`{v}` is not a number"))?;
            c.check(l).map(|()| l)
        })
        .collect::<Result<Vec<f64>, String>>()?;
    Ok((c, levels))
}

fn parse_target(s: &str) -> Result<EnergyTarget, String> {
    EnergyTarget::parse(s)
}
