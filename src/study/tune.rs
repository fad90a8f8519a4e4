//! Gains found for you: a search over the free gains of a [`Scenario`] for
//! the best objective (by default the time LQR takes over) whose run
//! stabilises within the rig's limits on the true peaks |u1|, |u2| and the
//! cart's travel.
//!
//! The search is argmin's Nelder–Mead simplex: it needs no gradient (a run's
//! metrics are piecewise smooth at best: one more manoeuvre is a jump), it
//! is deterministic, and a few hundred evaluations suffice for four gains.
//! Each gain is searched on its table row's scale (log for the log rows),
//! clamped to its row's range; a limit is a penalty on its overshoot, and a
//! run that does not stabilise costs more than any run that does.

use std::cell::RefCell;
use std::collections::HashMap;

use super::rng::Uniform;
use super::robustness::{run_card, Card};
use argmin::core::{CostFunction, Error, Executor, TerminationReason, TerminationStatus};
use argmin::solver::neldermead::NelderMead;

use crate::control::Gains;
use crate::model::{Field, Scale};
use crate::sim::metric_table::{named, MetricRow};
use crate::sim::outcome;
use crate::sim::{Metrics, Scenario};

/// What the search minimises.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Objective {
    /// When LQR first takes over (s).
    #[default]
    TLqr,
    /// Since when the state stays near the upright (s).
    TStab,
    /// The work the actuators do over the run (J): ∫ |u1 ẋ| + |u2 θ̇1| dt.
    Energy,
    /// The true peak |u1| (N).
    PeakU1,
    /// One minus the robustness scorecard's total ([`super::robustness`],
    /// the default card, seed [`CARD_SEED`]): 90 runs an evaluation.
    Robustness,
}

impl Objective {
    /// Every objective, by its CLI name.
    pub const ALL: [Objective; 5] = [
        Objective::TLqr,
        Objective::TStab,
        Objective::Energy,
        Objective::PeakU1,
        Objective::Robustness,
    ];

    /// Its row of the metric table (none for the scorecard, a study of
    /// its own).
    pub fn metric(self) -> Option<&'static MetricRow> {
        Some(named(match self {
            Objective::TLqr => "t_lqr",
            Objective::TStab => "t_stab",
            Objective::Energy => "energy",
            Objective::PeakU1 => "max_abs_u1",
            Objective::Robustness => return None,
        }))
    }

    /// The CLI's `--objective` value: the metric's key.
    pub fn name(self) -> &'static str {
        self.metric().map_or("robustness", |m| m.key)
    }

    /// What it measures, for `--help`.
    pub fn help(self) -> String {
        self.metric().map_or_else(
            || "1 − the robustness scorecard's score (90 runs an evaluation)".to_owned(),
            MetricRow::titled,
        )
    }
}

/// The scorecard's seed when it is the objective: `dipc robustness`'s
/// default, so its score of the gains found is the one the search saw.
pub const CARD_SEED: u64 = 1;

/// Runs a search is allowed by default (the CLI's `--budget`, the Tune
/// window's).
pub const BUDGET: usize = 400;

/// The rig's limits on the true peaks; `None`: unlimited.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Limits {
    /// Largest |u1| allowed (N).
    pub u1: Option<f64>,
    /// Largest |u2| allowed (N·m).
    pub u2: Option<f64>,
    /// Largest |x| allowed (m).
    pub x: Option<f64>,
}

/// A search to run.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tune {
    /// The scenario every evaluation starts from (its gains are the start).
    pub base: Scenario,
    /// The gains searched, by name.
    #[serde(with = "gain_names")]
    pub free: Vec<&'static str>,
    /// The limits a result must meet.
    pub limits: Limits,
    /// What is minimised.
    pub objective: Objective,
    /// Runs allowed (the search stops at the first iteration past it).
    pub budget: usize,
    /// Draws each simplex step's sign and length (½ to 1 of the default):
    /// different seeds explore different neighbourhoods, the same seed
    /// gives the same search.
    pub seed: u64,
}

/// Why a search could not start.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TuneError {
    /// A free name that is no gain.
    #[error("`{0}` is not a gain (see `dipc simulate --help`)")]
    Unknown(String),
    /// Nothing to search.
    #[error("no free gains")]
    NoFree,
    /// A limit that is not positive.
    #[error("the limit {0} must be a positive number")]
    Limit(&'static str),
    /// The starting scenario is invalid.
    #[error("the starting scenario: {0}")]
    Base(String),
    /// The optimiser failed.
    #[error("the search failed: {0}")]
    Search(String),
}

/// One evaluated gain set.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Trial {
    /// The full gains run.
    pub gains: Gains,
    /// Its cost (lower is better; feasible runs cost their objective).
    pub cost: f64,
    /// Stabilised ([`Metrics::stabilised`]) within the limits.
    pub feasible: bool,
    /// The run's metrics (`None` if it could not start).
    pub metrics: Option<Metrics>,
    /// The actuators' work (J).
    pub energy: f64,
}

/// A finished search: the best trial, and how many runs it took.
#[derive(Clone, Debug, PartialEq)]
pub struct Tuned {
    /// The best trial found (feasible if any was).
    pub best: Trial,
    /// The starting gains' trial.
    pub start: Trial,
    /// Runs made.
    pub evaluations: usize,
}

/// Penalty per unit of relative overshoot of a limit.
const OVERSHOOT: f64 = 100.0;
/// Added to a run that does not stabilise (more than any horizon's time).
const UNSTABLE: f64 = 1e4;
/// A simplex whose costs differ by less than this (s, J or N: a
/// millisecond of t_lqr) has converged, and the search starts again
/// around its best point with the budget left.
const SD_TOLERANCE: f64 = 1e-3;
/// Independent searches ([`Part`]s) the budget is split between.
pub const STARTS: usize = 4;
/// Iterations in a row without a new run after which a search gives up.
const MAX_IDLE: usize = 8;
/// Spreads the searches' seeds (an odd 64-bit constant, the golden ratio's).
const SEED_STRIDE: u64 = 0x9e37_79b9_7f4a_7c15;

impl Tune {
    /// The table rows of the free gains.
    fn rows(&self) -> Result<Vec<&'static Field<Gains>>, TuneError> {
        if self.free.is_empty() {
            return Err(TuneError::NoFree);
        }
        self.free
            .iter()
            .map(|n| Gains::field(n).map_err(|_| TuneError::Unknown((*n).to_owned())))
            .collect()
    }

    /// Checks the limits, the names and the starting scenario.
    pub fn validate(&self) -> Result<(), TuneError> {
        self.rows()?;
        for (name, v) in [
            ("max_u1", self.limits.u1),
            ("max_u2", self.limits.u2),
            ("max_x", self.limits.x),
        ] {
            if v.is_some_and(|v| !(v.is_finite() && v > 0.0)) {
                return Err(TuneError::Limit(name));
            }
        }
        self.base
            .validate()
            .map_err(|e| TuneError::Base(e.to_string()))
    }

    /// The gains at search point `p` (one coordinate per free gain).
    pub fn gains_at(&self, p: &[f64]) -> Gains {
        let mut g = self.base.gains;
        for (f, &v) in self.rows().unwrap_or_default().iter().zip(p) {
            (f.set)(&mut g, from_coordinate(f, v));
        }
        g
    }

    /// Runs the base scenario with `gains` and scores it.
    pub fn trial(&self, gains: Gains) -> Trial {
        let scn = Scenario {
            gains,
            ..self.base.clone()
        };
        let out = outcome(&scn);
        let Some(m) = out.metrics.as_ref() else {
            return Trial {
                gains,
                cost: f64::INFINITY,
                feasible: false,
                metrics: None,
                energy: f64::NAN,
            };
        };
        let ok = out.error.is_none();
        let over = |peak: f64, lim: Option<f64>| lim.map_or(0.0, |l| (peak / l - 1.0).max(0.0));
        let overshoot = over(m.max_abs_u1, self.limits.u1)
            + over(m.max_abs_u2, self.limits.u2)
            + over(m.max_abs_x, self.limits.x);
        let stable = ok && m.stabilised();
        let value = match self.objective.metric() {
            // A time never reached costs the horizon.
            Some(row) => (row.get)(&out).unwrap_or(scn.t_end),
            None => 1.0 - run_card(&Card::new(scn.clone(), CARD_SEED)).1,
        };
        Trial {
            gains,
            cost: value + OVERSHOOT * overshoot + if stable { 0.0 } else { UNSTABLE },
            feasible: stable && overshoot == 0.0,
            metrics: out.metrics.clone(),
            energy: m.work,
        }
    }

    /// Searches to the end of the budget, calling `progress` with the runs
    /// made and the best trial so far as they grow.
    pub fn run(&self, mut progress: impl FnMut(usize, &Trial)) -> Result<Tuned, TuneError> {
        let mut search = Search::new(self.clone())?;
        progress(search.evaluations(), &search.best());
        while search.step(1)? {
            progress(search.evaluations(), &search.best());
        }
        progress(search.evaluations(), &search.best());
        Ok(search.finish())
    }

    /// The first simplex around `from`: it and one step along each free
    /// gain's coordinate (a factor 2 on log rows, a tenth of the range on
    /// linear ones), each with a drawn sign and ½ to 1 of its length.
    fn simplex(&self, rows: &[&Field<Gains>], from: &[f64], rng: &mut Uniform) -> Vec<Vec<f64>> {
        let mut simplex = vec![from.to_vec()];
        for (i, f) in rows.iter().enumerate() {
            let mut step = match f.scale {
                Scale::Log => std::f64::consts::LN_2,
                Scale::Linear => 0.1 * (f.range.1 - f.range.0),
            };
            let sign = rng.sign();
            step *= sign * (0.5 + 0.5 * rng.draw());
            let mut p = from.to_vec();
            p[i] += step;
            simplex.push(p);
        }
        simplex
    }
}

/// A search in progress, advanced a few runs at a time: the app runs a
/// share per frame, [`Tune::run`] runs it to the end, and either way the
/// same runs are made in the same order.
///
/// Nelder–Mead finds a local minimum, and from the paper's gains under
/// tight limits that is often an infeasible one (one limit traded for
/// another): the budget is split between [`STARTS`] searches from the
/// start ([`Part`]s), each with its own seeded first simplex and a fixed
/// share of the runs. Within one, a converged simplex starts again around
/// that part's best point if feasible, else from the start, with the runs
/// left. The parts share nothing but the start, so they can also run side
/// by side ([`Tune::part`], the browser's workers) and [`merge`] gives the
/// same result as this sequence.
pub struct Search {
    start: Trial,
    /// The part running; `None` once all are done.
    part: Option<Part>,
    /// Parts finished, in order.
    done: Vec<PartResult>,
    /// The best of the finished parts and the start.
    best: Trial,
}

/// One of a search's [`STARTS`] independent Nelder–Mead searches.
pub struct Part {
    tune: Tune,
    rows: Vec<&'static Field<Gains>>,
    start_point: Vec<f64>,
    book: RefCell<Book>,
    /// Which part this is.
    k: usize,
    /// Its simplex steps' draws.
    rng: Uniform,
    /// Where its next simplex goes.
    from: Vec<f64>,
    /// The simplex being iterated; `None`: make one at `from`.
    solver: Option<NelderMead<Vec<f64>, f64>>,
    /// Iterations in a row that made no new run (a collapsed simplex).
    idle: usize,
}

/// What one part found: its best trial (the start if nothing beat it) and
/// the runs it made.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PartResult {
    /// The part's best trial.
    pub best: Trial,
    /// Runs it made (the start's not counted).
    pub evaluations: usize,
}

/// A part's runs.
struct Book {
    evaluations: usize,
    /// The part stops at this many runs.
    limit: usize,
    /// Its best so far (the start at first).
    best: Trial,
    /// Each point's cost by its bits: argmin evaluates a simplex again
    /// whenever an iteration resumes, and a point is run once.
    memo: HashMap<Vec<u64>, f64>,
}

impl Tune {
    /// Runs the starting gains: the trial every part starts from.
    pub fn start(&self) -> Result<Trial, TuneError> {
        self.validate()?;
        Ok(self.trial(self.base.gains))
    }

    /// Part `k` (of [`STARTS`]) run to its end from `start`, the trial of
    /// [`Tune::start`]: what a worker runs.
    pub fn part(&self, start: &Trial, k: usize) -> Result<PartResult, TuneError> {
        let mut part = Part::new(self.clone(), start, k)?;
        while !part.iterate()? {}
        Ok(part.result())
    }
}

/// The search's result from its start and its parts' results in order:
/// the first trial of least cost, as a sequential search books it.
pub fn merge(start: Trial, parts: &[PartResult]) -> Tuned {
    let mut best = start.clone();
    for p in parts {
        if p.best.cost < best.cost {
            best = p.best.clone();
        }
    }
    Tuned {
        best,
        start,
        evaluations: 1 + parts.iter().map(|p| p.evaluations).sum::<usize>(),
    }
}

impl Search {
    /// Checks the search and runs the starting gains.
    pub fn new(tune: Tune) -> Result<Search, TuneError> {
        let start = tune.start()?;
        let part = Part::new(tune, &start, 0)?;
        Ok(Search {
            best: start.clone(),
            start,
            part: Some(part),
            done: Vec::new(),
        })
    }

    /// Runs made so far.
    pub fn evaluations(&self) -> usize {
        let running = self
            .part
            .as_ref()
            .map_or(0, |p| p.book.borrow().evaluations);
        1 + running + self.done.iter().map(|p| p.evaluations).sum::<usize>()
    }

    /// The best trial so far.
    pub fn best(&self) -> Trial {
        let running = self.part.as_ref().map(|p| p.book.borrow().best.clone());
        match running {
            Some(t) if t.cost < self.best.cost => t,
            _ => self.best.clone(),
        }
    }

    /// Runs at least `runs` more (whole simplex iterations, so up to n + 1
    /// beyond), or to the end; false once the budget is spent.
    pub fn step(&mut self, runs: usize) -> Result<bool, TuneError> {
        let target = self.evaluations() + runs;
        while self.evaluations() < target {
            let Some(part) = self.part.as_mut() else {
                break;
            };
            if part.iterate()? {
                let r = part.result();
                let next = part.k + 1;
                if r.best.cost < self.best.cost {
                    self.best = r.best.clone();
                }
                self.done.push(r);
                self.part = match next < STARTS {
                    true => Some(Part::new(part.tune.clone(), &self.start, next)?),
                    false => None,
                };
            }
        }
        Ok(self.part.is_some())
    }

    /// The result: the best trial, the start's, the runs made.
    pub fn finish(self) -> Tuned {
        merge(self.start, &self.done)
    }
}

impl Part {
    /// Part `k`: its seeded simplex at the start, its share of the budget
    /// (the start's run is the search's, so the parts split the rest).
    fn new(tune: Tune, start: &Trial, k: usize) -> Result<Part, TuneError> {
        let rows = tune.rows()?;
        let start_point: Vec<f64> = rows
            .iter()
            .map(|f| to_coordinate(f, (f.get)(&tune.base.gains)))
            .collect();
        let runs = tune.budget.saturating_sub(1);
        let limit = runs / STARTS + usize::from(k < runs % STARTS);
        let key = start_point.iter().map(|v| v.to_bits()).collect();
        let book = RefCell::new(Book {
            evaluations: 0,
            limit,
            best: start.clone(),
            memo: HashMap::from([(key, start.cost)]),
        });
        Ok(Part {
            rng: Uniform::new(tune.seed ^ (k as u64).wrapping_mul(SEED_STRIDE)),
            from: start_point.clone(),
            tune,
            rows,
            start_point,
            book,
            k,
            solver: None,
            idle: 0,
        })
    }

    /// What it found so far.
    fn result(&self) -> PartResult {
        let b = self.book.borrow();
        PartResult {
            best: b.best.clone(),
            evaluations: b.evaluations,
        }
    }

    /// One Nelder–Mead iteration; true once the part's runs are spent (or
    /// its simplex has collapsed for good).
    fn iterate(&mut self) -> Result<bool, TuneError> {
        let made = self.book.borrow().evaluations;
        if made >= self.book.borrow().limit || self.idle >= MAX_IDLE {
            return Ok(true);
        }
        let solver = match self.solver.take() {
            Some(s) => s,
            None => NelderMead::new(self.tune.simplex(&self.rows, &self.from, &mut self.rng))
                .with_sd_tolerance(SD_TOLERANCE)
                .map_err(|e| TuneError::Search(e.to_string()))?,
        };
        let cost = Cost {
            tune: &self.tune,
            book: &self.book,
        };
        let result = Executor::new(cost, solver)
            .configure(|s| s.max_iters(1))
            .run()
            .map_err(|e| TuneError::Search(e.to_string()))?;
        let converged = result.state.termination_status
            == TerminationStatus::Terminated(TerminationReason::SolverConverged);
        let b = self.book.borrow();
        self.idle = if b.evaluations == made {
            self.idle + 1
        } else {
            0
        };
        if converged {
            self.from = if b.best.feasible {
                self.rows
                    .iter()
                    .map(|f| to_coordinate(f, (f.get)(&b.best.gains)))
                    .collect()
            } else {
                self.start_point.clone()
            };
        } else {
            self.solver = Some(result.solver);
        }
        Ok(false)
    }
}

/// The objective as argmin sees it; it books every run.
struct Cost<'a> {
    tune: &'a Tune,
    book: &'a RefCell<Book>,
}

impl CostFunction for Cost<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, p: &Vec<f64>) -> Result<f64, Error> {
        let mut b = self.book.borrow_mut();
        let key: Vec<u64> = p.iter().map(|v| v.to_bits()).collect();
        if let Some(&c) = b.memo.get(&key) {
            return Ok(c);
        }
        if b.evaluations >= b.limit {
            // Out of runs: a flat landscape lets the simplex converge.
            return Ok(b.best.cost);
        }
        let trial = self.tune.trial(self.tune.gains_at(p));
        let cost = trial.cost;
        b.evaluations += 1;
        b.memo.insert(key, cost);
        if cost < b.best.cost {
            b.best = trial;
        }
        Ok(cost)
    }
}

/// A gain's search coordinate: its log on a log row.
fn to_coordinate(f: &Field<Gains>, v: f64) -> f64 {
    match f.scale {
        Scale::Log => libm::log(v.max(f64::MIN_POSITIVE)),
        Scale::Linear => v,
    }
}

/// The gain at search coordinate `c`, clamped to its row's range (a log
/// row's lower bound kept above zero).
fn from_coordinate(f: &Field<Gains>, c: f64) -> f64 {
    let (lo, hi) = f.range;
    match f.scale {
        Scale::Log => libm::exp(c).clamp(lo.max(1e-9), hi),
        Scale::Linear => c.clamp(lo, hi),
    }
}

/// Gain names on the wire: read back as the table's own `&'static str`.
mod gain_names {
    use serde::{de::Error, Deserialize, Deserializer, Serializer};

    use crate::control::Gains;

    pub fn serialize<S: Serializer>(names: &[&'static str], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(names)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<&'static str>, D::Error> {
        let names = Vec::<std::borrow::Cow<'de, str>>::deserialize(d)?;
        names
            .iter()
            .map(|n| Gains::field(n).map(|f| f.name).map_err(D::Error::custom))
            .collect()
    }
}

/// `k1=…,k2=…` of the free gains, as `--gain` reads it.
pub fn gains_arg(free: &[&str], g: &Gains) -> String {
    free.iter()
        .map(|n| format!("{n}={}", g.get(n).unwrap_or(f64::NAN)))
        .collect::<Vec<_>>()
        .join(",")
}

#[cfg(test)]
#[path = "tune_tests.rs"]
mod tests;
