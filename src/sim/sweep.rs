//! Gain sweeps: a grid over two gains or parameters, each cell a full
//! swing-up run (either strategy) through [`super::run::run`] — the code path of `dipc
//! simulate`, so a cell's metrics equal a single run's exactly.

use crate::control::{Gains, Strategy, Supervisor};
use crate::model::{Params, State};

use super::run::{run, Rows};
use super::{Metrics, Options, Simulation};

/// Why a sweep could not be set up.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SweepError {
    #[error("axis `{0}`: expected NAME=FROM:TO:N")]
    Syntax(String),
    #[error("axis `{0}`: FROM, TO must be finite numbers and N an integer from 1 to 1000")]
    Range(String),
    #[error("`{0}` is neither a gain nor a parameter, nor an initial-state component ({states})", states = INITIAL_NAMES.join(", "))]
    Unknown(String),
}

/// Sweep names of the initial state's components, in state order.
pub const INITIAL_NAMES: [&str; 6] = ["x0", "xdot0", "th1_0", "th1dot0", "th2_0", "th2dot0"];

/// One axis of the grid: N values from FROM to TO inclusive.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    pub name: String,
    pub from: f64,
    pub to: f64,
    pub n: usize,
}

impl Axis {
    /// Parses `NAME=FROM:TO:N`; NAME is any gain (k1, k2, k3, alpha, …),
    /// parameter (m0 … I2, g) or initial-state component (x0 … th2dot0).
    pub fn parse(s: &str) -> Result<Self, SweepError> {
        let syntax = || SweepError::Syntax(s.to_owned());
        let (name, spec) = s.split_once('=').ok_or_else(syntax)?;
        let parts: Vec<&str> = spec.split(':').collect();
        let [from, to, n] = parts[..] else {
            return Err(syntax());
        };
        let range = || SweepError::Range(s.to_owned());
        let (from, to) = (
            from.trim().parse::<f64>().map_err(|_| range())?,
            to.trim().parse::<f64>().map_err(|_| range())?,
        );
        let n = n.trim().parse::<usize>().map_err(|_| range())?;
        if !(from.is_finite() && to.is_finite()) || n == 0 || n > 1000 {
            return Err(range());
        }
        let name = name.trim().to_owned();
        if Gains::default().get(&name).is_err()
            && Params::paper().get(&name).is_err()
            && !INITIAL_NAMES.contains(&name.as_str())
        {
            return Err(SweepError::Unknown(name));
        }
        Ok(Self { name, from, to, n })
    }

    pub fn value(&self, i: usize) -> f64 {
        if self.n == 1 {
            self.from
        } else {
            self.from + (self.to - self.from) * i as f64 / (self.n - 1) as f64
        }
    }
}

/// The starting point every cell shares.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Base {
    pub strategy: Strategy,
    pub params: Params,
    pub gains: Gains,
    pub initial: State,
    pub t_end: f64,
    /// Grid spacing of the "sampled" peaks (s).
    pub peak_dt: f64,
}

/// The result of one cell.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    pub x: f64,
    pub y: f64,
    pub metrics: Option<Metrics>,
    pub n_maneuvers: usize,
    pub t_energy: Option<f64>,
    /// Why the cell did not run or stopped (invalid values, solver failure).
    pub error: Option<String>,
}

/// Sets the gain, parameter or initial-state component `name` of `base`.
pub fn apply(base: &mut Base, name: &str, v: f64) {
    if let Some(i) = INITIAL_NAMES.iter().position(|n| *n == name) {
        let mut a = base.initial.to_array();
        a[i] = v;
        base.initial = State::from_array(a);
    } else if base.gains.set(name, v).is_err() {
        let _ = base.params.set(name, v);
    }
}

/// What one run of a [`Base`] gave.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// `None` if the run could not start.
    pub metrics: Option<Metrics>,
    pub n_maneuvers: usize,
    pub t_energy: Option<f64>,
    /// E2T of the run (NaN for the baseline).
    pub e2_target: f64,
    /// Why the run did not start or stopped early.
    pub error: Option<String>,
}

/// Runs `base` to its horizon through [`run`], as `dipc simulate` does.
pub fn outcome(base: &Base) -> Outcome {
    let mut out = Outcome {
        metrics: None,
        n_maneuvers: 0,
        t_energy: None,
        e2_target: f64::NAN,
        error: None,
    };
    let c = match Supervisor::new(base.strategy, base.params, base.gains, &base.initial) {
        Ok(c) => c,
        Err(e) => {
            out.error = Some(e.to_string());
            return out;
        }
    };
    let mut sim = match Simulation::new(base.params, c, base.initial, Options::default()) {
        Ok(s) => s,
        Err(e) => {
            out.error = Some(e.to_string());
            return out;
        }
    };
    let mut m = Metrics::new(base.peak_dt);
    if let Err(e) = run(&mut sim, base.t_end, &mut m, Rows::Steps, |_| {}) {
        out.error = Some(e.to_string());
    }
    out.n_maneuvers = sim.controller().maneuvers().len();
    out.t_energy = sim.controller().t_energy_reached();
    out.e2_target = sim.controller().e2_target().unwrap_or(f64::NAN);
    out.metrics = Some(m);
    out
}

/// Runs the cell at grid indices (i, j).
pub fn cell(base: &Base, x: &Axis, i: usize, y: &Axis, j: usize) -> Cell {
    let (xv, yv) = (x.value(i), y.value(j));
    let mut b = *base;
    apply(&mut b, &x.name, xv);
    apply(&mut b, &y.name, yv);
    let o = outcome(&b);
    Cell {
        x: xv,
        y: yv,
        metrics: o.metrics,
        n_maneuvers: o.n_maneuvers,
        t_energy: o.t_energy,
        error: o.error,
    }
}
