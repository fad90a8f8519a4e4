//! The flags every verb that runs scenarios takes (simulate, plot, tune,
//! sweep, basin, robustness, bench), and the scenario they describe: the
//! preset, then every override; or a scenario file.

use std::path::{Path, PathBuf};

use dipc::control::{ControllerKind, EnergyTarget, GainError, RealismError};
use dipc::model::State;
use dipc::sim::share::Resume;
use dipc::sim::{json, share, Perturbation, Preset, Scenario, ScenarioError};
use dipc::solver::{Options, Scheme, SolveError};

use super::realism::{flag, RealismArgs};
use super::values::{
    controller, parse_gain, parse_param, parse_state, parse_target, perturbation, preset, solver,
};

/// The scenario: preset, controller, plant, gains, realism, the hand, the
/// solver; or `--scenario FILE`.
#[derive(Clone, clap::Args)]
pub struct ScenarioArgs {
    /// Parameters, gains, initial state and realism to start from.
    #[arg(long, default_value = "paper", value_parser = preset())]
    pub preset: Preset,
    /// Which inputs drive the plant.
    #[arg(long, default_value = "swing-up", value_parser = controller())]
    pub controller: ControllerKind,
    /// Initial state X,XD,TH1,TH1D,TH2,TH2D (m, m/s, rad, rad/s, rad, rad/s);
    /// overrides the preset's.
    #[arg(long, value_parser = parse_state, allow_hyphen_values = true)]
    pub init: Option<State>,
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
    /// Play recorded commands: a CSV with columns t, u1, u2 (others
    /// ignored: a rig log is one), each row held until the next; open loop,
    /// or with the cart-centring PD its columns kp, kd state (dipc
    /// excite's files). Replaces --controller (the method is `inputs`);
    /// realism applies.
    #[arg(long, value_name = "FILE")]
    pub inputs: Option<PathBuf>,
    #[command(flatten)]
    pub realism: RealismArgs,
    #[command(flatten)]
    pub solver: SolverArgs,
    /// Grid spacing (s) of the "sampled" input peaks in the metrics.
    #[arg(long, default_value_t = 0.01)]
    pub peak_dt: f64,
    #[command(flatten)]
    pub perturb: PerturbArgs,
    /// Run the scenario of this file again, to the last bit: a `--json`
    /// output, an app export, a bare JSON scenario, or a file holding a
    /// share link (a line starting `#v1&`, or a URL containing it; what an
    /// older link does not carry — horizon, solver, peak grid, constant
    /// inputs — is the paper preset's; its Continue from here items change
    /// the gains at their instants in simulate and plot, and are refused
    /// elsewhere). Every other scenario flag is refused with it (the file
    /// says everything); `--t-end` overrides its horizon, with a note on
    /// stderr. See docs/cli.md.
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
}

impl ScenarioArgs {
    /// The scenario the flags describe, validated, with horizon `t_end`
    /// (`None`: the file's, or the preset's). A file whose gains change
    /// during the run (a link's `continue=`) is refused: only
    /// [`ScenarioArgs::scheduled`] runs those.
    pub fn scenario(&self, t_end: Option<f64>) -> Result<Scenario, String> {
        let (scn, resumes) = self.scheduled(t_end)?;
        match (resumes.first(), &self.scenario) {
            (Some(r), Some(path)) => Err(format!(
                "--scenario {}: the link's `continue={}` changes the gains during the run (the app's Continue from here): only simulate and plot replay it, this verb would run the starting gains throughout",
                path.display(),
                r.t
            )),
            _ => Ok(scn),
        }
    }

    /// The scenario as [`ScenarioArgs::scenario`] gives it, and each
    /// "Continue from here" of a file's link (the gains from each instant
    /// on; none without `--scenario`), for a run that replays them.
    pub fn scheduled(&self, t_end: Option<f64>) -> Result<(Scenario, Vec<Resume>), String> {
        let (mut scn, resumes) = match &self.scenario {
            Some(path) => self.file_scenario(path)?,
            None => (self.flags_scenario()?, Vec::new()),
        };
        if let Some(t) = t_end {
            scn.t_end = t;
        }
        scn.validate().map_err(|e| self.message(&e))?;
        Ok((scn, resumes))
    }

    /// A scenario error in the words of the flag (or file) that set it.
    pub fn message(&self, e: &ScenarioError) -> String {
        match &self.scenario {
            Some(path) => format!("--scenario {}: {e}", path.display()),
            None => flag_message(e),
        }
    }

    fn flags_scenario(&self) -> Result<Scenario, String> {
        let mut scn = self.preset.scenario();
        scn.controller = self.controller;
        self.plant.apply(&mut scn)?;
        if let Some(t) = self.e2t {
            scn.gains.e2_target = t;
        }
        if let Some(init) = self.init {
            scn.initial = init;
        }
        scn.inputs = [self.u1, self.u2];
        if let Some(path) = &self.inputs {
            let bytes = std::fs::read(path)
                .map_err(|e| format!("--inputs {}: cannot read it: {e}", path.display()))?;
            let commands = dipc::rig::log::read_commands(&bytes)
                .map_err(|e| format!("--inputs {}: {e}", path.display()))?;
            scn.controller = ControllerKind::RECORDED;
            scn.commands = Some(std::sync::Arc::new(commands));
        }
        scn.peak_dt = self.peak_dt;
        scn.perturbations = self.perturb.list();
        scn.solver = self.solver.options();
        // Realism wraps the swing-up controllers and recorded inputs (a
        // rig plays those), not the other open loops (as documented per flag).
        if !scn.controller.is_open_loop() || scn.controller == ControllerKind::RECORDED {
            self.realism.apply(&mut scn.realism)?;
        }
        Ok(scn)
    }

    /// The scenario of `path`: a JSON scenario (`dipc simulate --json`'s
    /// output, an app export or a bare scenario object, read by
    /// `sim::json::read_scenario`) or a share link (a line starting `#v1&`,
    /// or a URL containing `#v1&`; what a link does not carry keeps the
    /// paper preset's value); and the resumes of its link (a JSON file's
    /// top-level `link`). Gains in `self` (only `dipc tune`'s re-run puts
    /// any there with a file) apply on top.
    fn file_scenario(&self, path: &Path) -> Result<(Scenario, Vec<Resume>), String> {
        let shown = path.display();
        let fail = |why: String| format!("--scenario {shown}: {why}");
        let text =
            std::fs::read_to_string(path).map_err(|e| fail(format!("cannot read it: {e}")))?;
        let (mut scn, link) = match (text.trim_start().starts_with('{'), share::find_link(&text)) {
            (false, Some(link)) => {
                let shared = read_link(link).map_err(fail)?;
                (shared.scenario.clone(), Some(shared))
            }
            (false, None) if !text.trim_start().starts_with('[') => {
                return Err(fail(format!(
                    "neither a JSON scenario nor a share link (a line with `#{}&`)",
                    share::VERSION
                )))
            }
            _ => {
                let scn = json::read_scenario(&text).map_err(fail)?;
                // read_scenario has checked an app export's link.
                let link = serde_json::from_str::<serde_json::Value>(&text)
                    .ok()
                    .and_then(|v| v.get("link")?.as_str().map(read_link))
                    .transpose()
                    .map_err(fail)?;
                (scn, link)
            }
        };
        self.plant.apply_gains(&mut scn)?;
        let Some(shared) = link else {
            return Ok((scn, Vec::new()));
        };
        let app_only = match (shared.ghost.is_some(), shared.lesson) {
            (true, true) => Some("ghost and lesson mode are"),
            (true, false) => Some("ghost is"),
            (false, true) => Some("lesson mode is"),
            (false, false) => None,
        };
        if let Some(what) = app_only {
            eprintln!("note: --scenario {shown}: the link's {what} the app's only; this runs the live run alone");
        }
        Ok((scn, shared.resumes))
    }
}

/// A share link decoded; any item it could not use is an error.
fn read_link(link: &str) -> Result<share::Shared, String> {
    let (shared, messages) = share::decode(link, share::Shared::default());
    match messages.into_iter().next() {
        Some(m) => Err(m),
        None => Ok(shared),
    }
}

/// The error in the words of the flag that set the field.
fn flag_message(e: &ScenarioError) -> String {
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

/// `--rtol`, `--atol`, `--solver`, `--max-steps`: the adaptive solver's choices.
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
    /// Give up after this many solver steps (exit 3), e.g. for very stiff gains.
    #[arg(long)]
    pub max_steps: Option<u64>,
}

impl SolverArgs {
    /// The solver options they give (the rest at their defaults).
    pub fn options(&self) -> Options {
        Options {
            rtol: self.rtol,
            atol: self.atol,
            scheme: self.scheme,
            max_steps: self.max_steps,
            ..Options::default()
        }
    }
}

/// `--param`, `--gain`: the plant and the gains over the preset's.
#[derive(Clone, clap::Args)]
pub struct PlantArgs {
    /// Override a physical parameter, e.g. --param m2=0.12 (repeatable).
    #[arg(long = "param", value_parser = parse_param)]
    pub params: Vec<(String, f64)>,
    /// Override gains, e.g. --gain k1=2,alpha=0.15 (repeatable; every name
    /// is listed at the end of --help).
    #[arg(long = "gain", value_delimiter = ',', value_parser = parse_gain)]
    pub gains: Vec<(String, f64)>,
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
        for (name, value) in &self.gains {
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

/// `--threads`: the worker threads of a study (default: all cores; the
/// results are the same on any number).
#[derive(Clone, clap::Args)]
pub struct ThreadsArgs {
    /// Worker threads (default: all cores; the results are the same on any number).
    #[arg(long)]
    pub threads: Option<usize>,
}

impl ThreadsArgs {
    /// The thread pool they ask for.
    pub fn pool(&self) -> Result<rayon::ThreadPool, String> {
        rayon::ThreadPoolBuilder::new()
            .num_threads(self.threads.unwrap_or(0))
            .build()
            .map_err(|e| e.to_string())
    }
}
