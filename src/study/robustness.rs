//! The robustness scorecard (issue 15), after the robustness benchmark of
//! dfki-ric-underactuated-lab/double_pendulum: six criteria, each a ladder
//! of levels from gentle to hard; at each level [`Card::runs`] seeded runs
//! of the base scenario with that one imperfection; a level's result is the
//! fraction of its runs that end balanced ([`HOLD`]), a criterion's score
//! the mean over its levels, the card's the mean of the six.
//!
//! Every run is a [`Scenario`] built with [`Scenario::build`] and stepped
//! by the loop of `dipc simulate` ([`crate::sim::run`]); the perturbation
//! criterion's push is one of the scenario's perturbations, so a job's
//! scenario replays the run in `dipc simulate`. The whole card follows from its seed, bit for bit: each run's
//! randomness (model factors, noise tones, push time and sign) is drawn
//! from a seed mixed from the card's seed, the criterion, the level and
//! the run.
//!
//! # The default ladders
//!
//! Chosen so that the paper's gains pass the first levels and fail the
//! last; the counts are the runs that ended balanced out of 18 on the
//! `paper` preset (seeds 1 to 6, three runs each, 6 s horizon).
//!
//! | criterion | levels | balanced of 18 |
//! |---|---|---|
//! | `model` | ±2, 5, 10, 30, 60 % | 18, 18, 16, 9, 2 |
//! | `noise` | σ = 0.1, 1, 3, 10, 30 mrad | 18, 18, 18, 11, 0 |
//! | `torque_noise` | σ = 0.3, 1, 3, 10, 30 N | 18, 18, 15, 11, 6 |
//! | `torque_response` | τ = 1, 3, 10, 30, 100 ms | pass, pass, pass, fail, fail |
//! | `delay` | 0.1, 0.3, 1, 1.5, 3 ms | pass, pass, pass, fail, fail |
//! | `perturbation` | 0.5, 1, 2, 4, 8 N·s | 18, 18, 18, 18, 0 |
//!
//! - `model`: the LQR tolerates a wrong model, the swing-up less so: it
//!   pumps link 2 to the believed model's E2T and predicts its impulses
//!   with it, so from ±10 % the catch starts to be missed.
//! - `noise` and `torque_noise`: the swing-up's switches and the catch are
//!   what noise breaks first (a failed run is still swinging at the end).
//! - `torque_response` and `delay` have nothing random: every run of a
//!   level is the same run, and the level passes or fails as a whole. The
//!   delay's edge is the brake's (Case II, θ̈1 = −k3·θ̇1): delayed by τ it
//!   is stable only while k3·τ < π/2, 1.57 ms for the paper's k3 = 1000
//!   s⁻¹ (the 5 kHz hold adds half a period).
//! - `perturbation`: the LQR re-catches pushes up to 4 N·s (Δẋ ≈ 3 m/s)
//!   in every run and loses the pendulum from 5 N·s on in every run (40 of
//!   40 each), so the ladder doubles up to 4 and ends past the edge.

use super::rng::{mix, Uniform};

use crate::control::{noise_of, Belief};
use crate::model::kinematics::Body;
use crate::model::{wrap_pi, State, PARAM_FIELDS};
use crate::sim::outcome::observed;
use crate::sim::{Perturbation, Sample, Scenario};

/// Simulated time per run (s): the paper's swing-up hands over to the LQR
/// at 1.66 s, which leaves 2.3 s to settle (or to be pushed and recover)
/// before the [`HOLD`] window. A slower method (the cart-energy baseline
/// catches at 9 s) needs a longer horizon.
pub const HORIZON: f64 = 6.0;

/// The success window: a run ends balanced if it did not stop (rail,
/// divergence, solver) and over the last `HOLD` seconds of its horizon
/// both links stay within [`ANGLE_TOL`] of the upright and the speeds
/// within [`XDOT_TOL`] and [`RATE_TOL`].
pub const HOLD: f64 = 2.0;

/// Largest angle (rad) of either link from the upright in the hold window:
/// a pendulum past it is falling or being swung, one inside it is held
/// (the jitter of passing runs stays below 0.11 rad at every level; a
/// failed run is typically hanging or spinning, ~π).
pub const ANGLE_TOL: f64 = 0.2;

/// Largest |ẋ| (m/s) in the hold window: loose enough for the jitter that
/// 30 N of input noise leaves on a balanced run (up to 1.1 m/s), tight
/// enough to refuse a cart running away.
pub const XDOT_TOL: f64 = 2.0;

/// Largest |θ̇1|, |θ̇2| (rad/s) in the hold window: the jitter of balanced
/// runs under the hardest noise reaches 6–8 rad/s (the links move less
/// than 0.1 rad, at 2–40 Hz); a link swinging or spinning through the
/// window goes faster.
pub const RATE_TOL: f64 = 10.0;

/// Sample rate (Hz) of the controller in the `torque_response` and `delay`
/// criteria, which need a sampled controller (unless the base scenario is
/// sampled already): at 5 kHz the paper's braking gain k3 = 1000 s⁻¹ gives
/// k3·T = 0.2, so sampling alone does not fail the paper's run (its catch
/// moves by 0.1 ms).
pub const BASE_RATE: f64 = 5000.0;

/// Earliest push (s): after the paper's first catch at 1.66 s.
pub const PUSH_FROM: f64 = 2.0;

/// Time (s) a run is given between the latest push and the hold window:
/// pushes fall in [`PUSH_FROM`, t_end − [`HOLD`] − `PUSH_RECOVER`]
/// (2 s to 3 s for the default horizon).
pub const PUSH_RECOVER: f64 = 1.0;

/// Seeded runs per level of the default card: three keep the default card
/// (90 runs, a third of them with noise, which makes the solver take
/// 10–25 times more steps) within 2 s on one core.
pub const RUNS: usize = 3;

/// One imperfection the card tests; the names are a contract (CLI, JSON).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Criterion {
    /// Parameter mismatch: the controller's model off by a random factor.
    Model,
    /// Measurement noise on the state the controller sees.
    Noise,
    /// Noise on the inputs the plant receives.
    TorqueNoise,
    /// Actuator lag (first order) of a sampled controller.
    TorqueResponse,
    /// Pure input delay of a sampled controller.
    Delay,
    /// A force pulse on the cart at a random time.
    Perturbation,
}

impl Criterion {
    /// Every criterion, in the card's (and the summary line's) order.
    pub const ALL: [Criterion; 6] = [
        Criterion::Model,
        Criterion::Noise,
        Criterion::TorqueNoise,
        Criterion::TorqueResponse,
        Criterion::Delay,
        Criterion::Perturbation,
    ];

    /// The key in the CLI's summary line and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Criterion::Model => "model",
            Criterion::Noise => "noise",
            Criterion::TorqueNoise => "torque_noise",
            Criterion::TorqueResponse => "torque_response",
            Criterion::Delay => "delay",
            Criterion::Perturbation => "perturbation",
        }
    }

    /// Its name for people (the app's checkboxes, tables and captions).
    pub fn label(self) -> &'static str {
        match self {
            Criterion::TorqueNoise => "torque noise",
            Criterion::TorqueResponse => "torque response",
            other => other.name(),
        }
    }

    /// The criterion called `name`.
    pub fn parse(name: &str) -> Option<Criterion> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The unit of its levels (the model's are relative: empty).
    pub fn unit(self) -> &'static str {
        match self {
            Criterion::Model => "",
            Criterion::Noise => "m, rad",
            Criterion::TorqueNoise => "N",
            Criterion::TorqueResponse | Criterion::Delay => "s",
            Criterion::Perturbation => "N·s",
        }
    }

    /// What a level L means, for tables and tooltips.
    pub fn help(self) -> &'static str {
        match self {
            Criterion::Model => "the controller believes m0, m1, m2, l1, d1, d2, I1, I2 each scaled by a random factor in [1 − L, 1 + L]",
            Criterion::Noise => "measurement noise: σ = L on positions and angles, 10 L on velocities",
            Criterion::TorqueNoise => "input noise: σ = L on the cart force (N), L/10 on the joint torque (N·m)",
            Criterion::TorqueResponse => "first-order actuator lag of time constant L, controller sampled at 5 kHz",
            Criterion::Delay => "input delay L, controller sampled at 5 kHz",
            Criterion::Perturbation => "a push on the cart: an impulse of L N·s over 0.05 s, random sign and time",
        }
    }

    /// Whether `level` is a strength this criterion can run: finite and
    /// ≥ 0, and below 1 for the model (a factor must stay positive).
    pub fn check(self, level: f64) -> Result<(), String> {
        let ok = level.is_finite() && level >= 0.0 && (self != Criterion::Model || level < 1.0);
        if ok {
            Ok(())
        } else if self == Criterion::Model {
            Err(format!(
                "{} levels must lie in [0, 1), got {level}",
                self.name()
            ))
        } else {
            Err(format!(
                "{} levels must be finite and ≥ 0, got {level}",
                self.name()
            ))
        }
    }

    /// The default ladder, gentle to hard, chosen so that the paper's
    /// default gains pass the first levels and fail the last (the module's
    /// table gives what was measured).
    pub fn default_levels(self) -> Vec<f64> {
        match self {
            Criterion::Model => vec![0.02, 0.05, 0.1, 0.3, 0.6],
            Criterion::Noise => vec![1e-4, 1e-3, 3e-3, 1e-2, 3e-2],
            Criterion::TorqueNoise => vec![0.3, 1.0, 3.0, 10.0, 30.0],
            Criterion::TorqueResponse => vec![1e-3, 3e-3, 1e-2, 3e-2, 0.1],
            Criterion::Delay => vec![1e-4, 3e-4, 1e-3, 1.5e-3, 3e-3],
            Criterion::Perturbation => vec![0.5, 1.0, 2.0, 4.0, 8.0],
        }
    }

    fn index(self) -> u64 {
        Self::ALL.iter().position(|c| *c == self).unwrap_or(0) as u64
    }
}

/// One criterion's levels, gentle to hard.
#[derive(Clone, Debug, PartialEq)]
pub struct Ladder {
    /// What is varied.
    pub criterion: Criterion,
    /// Its strengths, in [`Criterion::unit`].
    pub levels: Vec<f64>,
}

/// A whole scorecard: the base scenario, the ladders, runs per level, the
/// seed every run's randomness follows from, and the horizon.
#[derive(Clone, Debug, PartialEq)]
pub struct Card {
    /// The scenario every run starts from (its own `t_end` is replaced).
    pub base: Scenario,
    /// One ladder per criterion, in the order scored.
    pub ladders: Vec<Ladder>,
    /// Seeded runs per level.
    pub runs: usize,
    /// The same seed gives the same card, bit for bit, on every target.
    pub seed: u64,
    /// Simulated time per run (s); the last [`HOLD`] seconds decide.
    pub t_end: f64,
}

/// One run of a card: which criterion, level and run it is, and all it
/// needs to run on its own (so a job can be sent to a worker or shown).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Job {
    /// The criterion tested.
    pub criterion: Criterion,
    /// Index into the ladder's levels.
    pub level: usize,
    /// Index of the run at this level.
    pub run: usize,
    /// The base with this level's imperfection (and the card's horizon,
    /// and the perturbation criterion's push): `dipc simulate` on it gives
    /// the same run.
    pub scenario: Scenario,
}

/// How one job went.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JobResult {
    /// Ended balanced: no error and within the tolerances over the hold.
    pub success: bool,
    /// Why the run could not start or stopped early.
    pub error: Option<String>,
    /// First LQR catch (s).
    pub t_catch: Option<f64>,
    /// Largest |x| over the run (m).
    pub max_abs_x: f64,
    /// Largest |u1| applied (N).
    pub max_abs_u1: f64,
    /// Largest |u2| applied (N·m).
    pub max_abs_u2: f64,
    /// Largest angle of either link from the upright over the hold window
    /// (rad); infinite if the run stopped before the window.
    pub hold_angle: f64,
    /// Largest |ẋ| over the hold window (m/s); infinite if not reached.
    pub hold_xdot: f64,
    /// Largest |θ̇1|, |θ̇2| over the hold window (rad/s); infinite if not reached.
    pub hold_rate: f64,
    /// The larger of the two links' angles from the upright at the end (rad).
    pub final_angle: f64,
}

impl JobResult {
    /// A run that did not happen or did not finish, and why: nothing
    /// observed (peaks zero), the hold window never reached.
    pub fn failed(why: String) -> JobResult {
        JobResult {
            success: false,
            error: Some(why),
            t_catch: None,
            max_abs_x: 0.0,
            max_abs_u1: 0.0,
            max_abs_u2: 0.0,
            hold_angle: f64::INFINITY,
            hold_xdot: f64::INFINITY,
            hold_rate: f64::INFINITY,
            final_angle: f64::INFINITY,
        }
    }
}

/// One criterion's result.
#[derive(Clone, Debug, PartialEq)]
pub struct Score {
    /// The criterion.
    pub criterion: Criterion,
    /// Its levels, as in the card.
    pub levels: Vec<f64>,
    /// Per level, the fraction of its runs that ended balanced (NaN for a
    /// level without results yet).
    pub fractions: Vec<f64>,
    /// The mean of the fractions over the levels that have results (NaN
    /// if none has).
    pub score: f64,
}

/// The seed of one run: differs per criterion, level and run.
fn job_seed(seed: u64, c: Criterion, level: usize, run: usize) -> u64 {
    mix(mix(mix(seed ^ c.index()) ^ level as u64) ^ run as u64)
}

/// The parameter rows the model criterion scales (`l2` only draws, `g`
/// is known, friction is left out of the nominal model anyway).
pub const MODEL_ROWS: [&str; 8] = ["m0", "m1", "m2", "l1", "d1", "d2", "I1", "I2"];

/// Draws of the model criterion before giving up on a physical model.
const MODEL_TRIES: usize = 1000;

impl Card {
    /// The default card on `base` (its method, plant, gains, realism,
    /// initial state and solver are kept): every criterion's default
    /// ladder, [`RUNS`] runs per level, the [`HORIZON`].
    pub fn new(base: Scenario, seed: u64) -> Card {
        Card {
            base,
            ladders: Criterion::ALL
                .into_iter()
                .map(|criterion| Ladder {
                    criterion,
                    levels: criterion.default_levels(),
                })
                .collect(),
            runs: RUNS,
            seed,
            t_end: HORIZON,
        }
    }

    /// Every run of the card, ladder by ladder, level by level: levels ×
    /// runs per ladder.
    pub fn jobs(&self) -> Vec<Job> {
        let mut jobs = Vec::new();
        for ladder in &self.ladders {
            for (level, &l) in ladder.levels.iter().enumerate() {
                for run in 0..self.runs {
                    jobs.push(self.job(ladder.criterion, level, l, run));
                }
            }
        }
        jobs
    }

    /// The job of `run` at level index `level` of strength `l`.
    fn job(&self, criterion: Criterion, level: usize, l: f64, run: usize) -> Job {
        let seed = job_seed(self.seed, criterion, level, run);
        let mut rng = Uniform::new(seed);
        let mut u = move || rng.draw();
        let mut scenario = Scenario {
            t_end: self.t_end,
            ..self.base.clone()
        };
        let r = &mut scenario.realism;
        match criterion {
            Criterion::Model => {
                // Redrawn until the believed model is physical (d1 ≤ l1 can
                // break from 12 % on): uniform over the physical factors.
                for _ in 0..MODEL_TRIES {
                    for name in MODEL_ROWS {
                        if let Some(i) = PARAM_FIELDS.iter().position(|f| f.name == name) {
                            r.believe[i] = Belief::Scale(1.0 + l * (2.0 * u() - 1.0));
                        }
                    }
                    if r.believed(&scenario.params).validate().is_ok() {
                        break;
                    }
                }
            }
            Criterion::Noise => r.noise = Some(noise_of(l, seed)),
            Criterion::TorqueNoise => {
                r.u1_noise = Some(l);
                r.u2_noise = Some(l / 10.0);
                r.seed = seed;
            }
            Criterion::TorqueResponse => {
                r.control_rate = r.control_rate.or(Some(BASE_RATE));
                r.actuator_lag = Some(l);
            }
            Criterion::Delay => {
                r.control_rate = r.control_rate.or(Some(BASE_RATE));
                r.delay = Some(l);
            }
            Criterion::Perturbation => {
                let last = (self.t_end - HOLD - PUSH_RECOVER).max(PUSH_FROM);
                let t = PUSH_FROM + (last - PUSH_FROM) * u();
                let sign = if u() < 0.5 { -1.0 } else { 1.0 };
                scenario.perturbations.push(Perturbation::Push {
                    body: Body::Cart,
                    t,
                    j: sign * l,
                });
            }
        }
        Job {
            criterion,
            level,
            run,
            scenario,
        }
    }
}

/// The larger of the two links' absolute angles from the upright (rad).
fn link_angle(s: &State) -> f64 {
    let e = s.upright_error();
    e[2].abs().max(wrap_pi(e[2] + e[4]).abs())
}

/// The scorecard's "balanced", its own test under noise (the metrics'
/// `stabilised` is the noise-free one): over the last [`HOLD`] s of a run,
/// both links within [`ANGLE_TOL`] of the upright, |ẋ| within
/// [`XDOT_TOL`], |θ̇1| and |θ̇2| within [`RATE_TOL`]. Fed sample by sample.
#[derive(Clone, Debug)]
pub struct Balance {
    from: f64,
    reached: bool,
    angle: f64,
    xdot: f64,
    rate: f64,
}

impl Balance {
    /// Nothing seen yet of a run to `t_end`.
    pub fn new(t_end: f64) -> Balance {
        Balance {
            from: t_end - HOLD,
            reached: false,
            angle: 0.0,
            xdot: 0.0,
            rate: 0.0,
        }
    }

    /// The window reached, and every sample in it within the tolerances.
    pub fn balanced(&self) -> bool {
        self.reached && self.angle < ANGLE_TOL && self.xdot < XDOT_TOL && self.rate < RATE_TOL
    }

    /// One sample of the run.
    pub fn observe(&mut self, s: &Sample) {
        if s.t >= self.from {
            self.reached = true;
            self.angle = self.angle.max(link_angle(&s.state));
            self.xdot = self.xdot.max(s.state.xd.abs());
            self.rate = self.rate.max(s.state.th1d.abs().max(s.state.th2d.abs()));
        }
    }
}

/// Runs one job through [`Scenario::build`] and the run loop of `dipc
/// simulate` ([`run`]; a push is one of the scenario's perturbations).
pub fn run_job(job: &Job) -> JobResult {
    let scn = &job.scenario;
    let mut hold = Balance::new(scn.t_end);
    let o = observed(scn, |s| hold.observe(s));
    let Some(m) = o.metrics else {
        return JobResult::failed(o.error.unwrap_or_default());
    };
    let mut out = JobResult {
        error: o.error,
        t_catch: m.t_lqr,
        max_abs_x: m.max_abs_x,
        max_abs_u1: m.max_abs_u1,
        max_abs_u2: m.max_abs_u2,
        final_angle: o.end.as_ref().map_or(f64::INFINITY, link_angle),
        ..JobResult::failed(String::new())
    };
    if hold.reached {
        out.hold_angle = hold.angle;
        out.hold_xdot = hold.xdot;
        out.hold_rate = hold.rate;
    }
    out.success = out.error.is_none() && hold.balanced();
    out
}

/// Per level of `levels`, the fraction of the results of `criterion` at
/// that level that succeeded (NaN where there are none), and their mean
/// over the levels that have results.
fn fractions(criterion: Criterion, levels: usize, results: &[(Job, JobResult)]) -> (Vec<f64>, f64) {
    let mut counts = vec![(0usize, 0usize); levels];
    for (job, r) in results.iter().filter(|(j, _)| j.criterion == criterion) {
        if let Some(c) = counts.get_mut(job.level) {
            c.0 += usize::from(r.success);
            c.1 += 1;
        }
    }
    let f: Vec<f64> = counts
        .iter()
        .map(|&(ok, n)| {
            if n == 0 {
                f64::NAN
            } else {
                ok as f64 / n as f64
            }
        })
        .collect();
    let done: Vec<f64> = f.iter().copied().filter(|v| !v.is_nan()).collect();
    let mean = if done.is_empty() {
        f64::NAN
    } else {
        done.iter().sum::<f64>() / done.len() as f64
    };
    (f, mean)
}

/// Scores the card's ladders from `results` (in any order, possibly
/// partial): one [`Score`] per ladder, and the total, the mean of the
/// ladders' scores (over those with results; NaN if none).
pub fn score(card: &Card, results: &[(Job, JobResult)]) -> (Vec<Score>, f64) {
    let scores: Vec<Score> = card
        .ladders
        .iter()
        .map(|l| {
            let (fractions, score) = fractions(l.criterion, l.levels.len(), results);
            Score {
                criterion: l.criterion,
                levels: l.levels.clone(),
                fractions,
                score,
            }
        })
        .collect();
    let done: Vec<f64> = scores
        .iter()
        .map(|s| s.score)
        .filter(|v| !v.is_nan())
        .collect();
    let total = if done.is_empty() {
        f64::NAN
    } else {
        done.iter().sum::<f64>() / done.len() as f64
    };
    (scores, total)
}

/// For each job, the index of an earlier job of the same criterion and
/// level with the same scenario, if any: the lag and delay runs have
/// nothing random, so all runs of a level are one run, run once.
pub fn twins(jobs: &[Job]) -> Vec<Option<usize>> {
    (0..jobs.len())
        .map(|i| {
            (0..i).find(|&k| {
                let (a, b) = (&jobs[k], &jobs[i]);
                a.criterion == b.criterion && a.level == b.level && a.scenario == b.scenario
            })
        })
        .collect()
}

/// Runs every job of `card` here, one after another (twins once), and
/// scores them: what `dipc robustness` prints, on one thread.
pub fn run_card(card: &Card) -> (Vec<Score>, f64) {
    let jobs = card.jobs();
    let twin = twins(&jobs);
    let mut results: Vec<(Job, JobResult)> = Vec::with_capacity(jobs.len());
    for (i, job) in jobs.into_iter().enumerate() {
        let r = match twin[i] {
            Some(k) => results[k].1.clone(),
            None => run_job(&job),
        };
        results.push((job, r));
    }
    score(card, &results)
}

/// The job to show a user: the first failing run at the lowest failing
/// level of the worst criterion (lowest score, the first of
/// [`Criterion::ALL`] on a tie; None if all pass).
pub fn worst(results: &[(Job, JobResult)]) -> Option<&Job> {
    let failing = |c: Criterion| {
        results
            .iter()
            .filter(move |(j, r)| j.criterion == c && !r.success)
    };
    let criterion = Criterion::ALL
        .into_iter()
        .filter(|&c| failing(c).next().is_some())
        .map(|c| {
            let levels = results
                .iter()
                .filter(|(j, _)| j.criterion == c)
                .map(|(j, _)| j.level + 1)
                .max()
                .unwrap_or(0);
            (c, fractions(c, levels, results).1)
        })
        .reduce(|a, b| if b.1 < a.1 { b } else { a })?
        .0;
    failing(criterion)
        .map(|(j, _)| j)
        .min_by_key(|j| (j.level, j.run))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{Law, ModeId};

    /// A sample at `t` of `state` under LQR.
    fn sample(t: f64, state: State) -> Sample {
        Sample {
            t,
            state,
            u: [0.0; 2],
            e2: 0.0,
            mode: ModeId::PASSIVE,
            law: Law::LQR,
            estimate_error: None,
        }
    }

    /// A run to 6 s, sampled every 10 ms at the upright but for `e`
    /// (x, ẋ, θ1, θ̇1, θ2, θ̇2 off the upright) from `from` on.
    fn balanced(e: [f64; 6], from: f64) -> bool {
        let mut b = Balance::new(6.0);
        for k in 0..=600 {
            let t = k as f64 * 0.01;
            let mut s = if t >= from - 1e-9 { e } else { [0.0; 6] };
            s[2] += std::f64::consts::FRAC_PI_2;
            b.observe(&sample(t, State::from_array(s)));
        }
        b.balanced()
    }

    /// What people read of a criterion: the two-word names spaced, the
    /// units of the levels, a help that says what L is; and the refusal
    /// names the range that was broken.
    #[test]
    fn criteria_read_as_their_labels_units_and_help() {
        let labels = Criterion::ALL.map(Criterion::label);
        assert_eq!(
            labels,
            [
                "model",
                "noise",
                "torque noise",
                "torque response",
                "delay",
                "perturbation"
            ]
        );
        let units = Criterion::ALL.map(Criterion::unit);
        assert_eq!(units, ["", "m, rad", "N", "s", "s", "N·s"]);
        let helps = Criterion::ALL.map(Criterion::help);
        for (c, h) in Criterion::ALL.iter().zip(helps) {
            assert!(h.contains('L'), "{c:?}: {h}");
            assert_eq!(helps.iter().filter(|o| **o == h).count(), 1, "{c:?}");
        }
        let model = Criterion::Model.check(1.0).unwrap_err();
        assert!(model.contains("model levels must lie in [0, 1)"), "{model}");
        let delay = Criterion::Delay.check(-1.0).unwrap_err();
        assert!(
            delay.contains("delay levels must be finite and ≥ 0"),
            "{delay}"
        );
        assert!(Criterion::Model.check(0.99).is_ok() && Criterion::Noise.check(1.0).is_ok());
    }

    /// Every run of a card has a seed of its own, for odd and even card
    /// seeds alike (or-ing in the criterion or the level would merge some).
    #[test]
    fn every_run_of_a_card_draws_from_its_own_seed() {
        for seed in 0..16u64 {
            let mut seeds: Vec<u64> = Criterion::ALL
                .iter()
                .flat_map(|&c| {
                    (0..5).flat_map(move |l| (0..RUNS).map(move |r| job_seed(seed, c, l, r)))
                })
                .collect();
            let n = seeds.len();
            seeds.sort_unstable();
            seeds.dedup();
            assert_eq!(seeds.len(), n, "card seed {seed}");
        }
    }

    /// The perturbation's pushes: at the cart, of the level's size, at
    /// times spread over [PUSH_FROM, t_end − HOLD − PUSH_RECOVER] (2 to 3 s
    /// on the default horizon), at PUSH_FROM when the horizon leaves no
    /// room.
    #[test]
    fn pushes_fall_between_the_first_catch_and_the_recovery_time() {
        let pushes = |t_end: f64| -> Vec<(f64, f64)> {
            let card = Card {
                t_end,
                runs: 60,
                ..Card::new(Scenario::default(), 5)
            };
            (0..card.runs)
                .map(|run| card.job(Criterion::Perturbation, 0, 1.5, run))
                .map(|j| match j.scenario.perturbations[..] {
                    [Perturbation::Push {
                        body: Body::Cart,
                        t,
                        j,
                    }] => (t, j),
                    ref other => panic!("{other:?}"),
                })
                .collect()
        };
        let p = pushes(HORIZON);
        let last = HORIZON - HOLD - PUSH_RECOVER;
        assert!(p
            .iter()
            .all(|&(t, j)| (PUSH_FROM..=last).contains(&t) && j.abs() == 1.5));
        let early = p
            .iter()
            .filter(|(t, _)| *t < 0.5 * (PUSH_FROM + last))
            .count();
        assert!(
            (15..=45).contains(&early),
            "{early} of 60 in the first half"
        );
        let first = p.iter().map(|v| v.0).fold(f64::INFINITY, f64::min);
        let latest = p.iter().map(|v| v.0).fold(0.0, f64::max);
        assert!(
            first < PUSH_FROM + 0.1 && latest > last - 0.1,
            "{first} {latest}"
        );
        let left = p.iter().filter(|(_, j)| *j < 0.0).count();
        assert!((15..=45).contains(&left), "{left} of 60 to the left");
        assert!(pushes(4.0).iter().all(|&(t, _)| t == PUSH_FROM));
    }

    /// A job's result carries the run's own numbers: the angle where it
    /// ended, its peaks and catch (an independent run of the scenario).
    #[test]
    fn a_jobs_result_is_its_runs() {
        let mut base = crate::sim::Preset::Paper.scenario();
        base.initial = State::upright();
        base.initial.th2 = 0.01;
        let card = Card {
            t_end: 3.0,
            ..Card::new(base, 1)
        };
        let job = card.job(Criterion::Model, 0, 0.02, 0);
        let r = run_job(&job);
        let o = crate::sim::outcome(&job.scenario);
        let m = o.metrics.unwrap();
        assert!(r.success && r.error.is_none());
        assert_eq!(r.final_angle, link_angle(&o.end.unwrap()));
        assert!(r.final_angle < 0.01, "{}", r.final_angle);
        assert_eq!(
            (r.max_abs_x, r.max_abs_u1, r.max_abs_u2),
            (m.max_abs_x, m.max_abs_u1, m.max_abs_u2)
        );
        assert_eq!(r.t_catch, m.t_lqr);
        // The window holds the last sample: its largest angle is at least the end's.
        assert!(r.hold_angle >= r.final_angle && r.hold_angle < ANGLE_TOL);
    }

    /// A job that ran: success as given (a run's other numbers do not
    /// matter to the verdicts).
    fn result(success: bool) -> JobResult {
        JobResult {
            success,
            error: None,
            ..JobResult::failed(String::new())
        }
    }

    /// The jobs of criterion `c` at `levels` levels and `runs` runs, each
    /// failing where `fails(level, run)`.
    fn results(
        c: Criterion,
        levels: usize,
        runs: usize,
        fails: impl Fn(usize, usize) -> bool,
    ) -> Vec<(Job, JobResult)> {
        let card = Card {
            ladders: vec![Ladder {
                criterion: c,
                levels: c.default_levels()[..levels].to_vec(),
            }],
            runs,
            ..Card::new(Scenario::default(), 1)
        };
        card.jobs()
            .into_iter()
            .map(|j| {
                let ok = !fails(j.level, j.run);
                (j, result(ok))
            })
            .collect()
    }

    /// The worst job: the lowest-scoring criterion (each level's share of
    /// passing runs, averaged over the levels it has, its top level
    /// included), the first of ALL on a tie, then its lowest failing level
    /// and run; none if every run passed.
    #[test]
    fn the_worst_job_is_the_first_failure_of_the_lowest_score() {
        let pick = |r: &[(Job, JobResult)]| worst(r).map(|j| (j.criterion, j.level, j.run));
        // Model fails only at its top level (0.5), noise at its first in
        // one run of two (0.75): the model, though a score without its top
        // level would be 1.0 and noise's 0.5.
        let mut r = results(Criterion::Model, 2, 2, |l, _| l == 1);
        r.extend(results(Criterion::Noise, 2, 2, |l, run| l == 0 && run == 1));
        assert_eq!(pick(&r), Some((Criterion::Model, 1, 0)));
        // Levels counted per criterion: model's three levels (⅔) against
        // noise's one (¾).
        let mut r = results(Criterion::Model, 3, 1, |l, _| l == 2);
        r.extend(results(Criterion::Noise, 1, 4, |_, run| run == 3));
        assert_eq!(pick(&r), Some((Criterion::Model, 2, 0)));
        // A tie: the first of ALL, not the last (delay ties model, noise
        // between them scores better).
        let mut r = results(Criterion::Model, 2, 1, |l, _| l == 1);
        r.extend(results(Criterion::Noise, 2, 2, |l, run| l == 1 && run == 0));
        r.extend(results(Criterion::Delay, 2, 1, |l, _| l == 0));
        assert_eq!(pick(&r), Some((Criterion::Model, 1, 0)));
        // Within the criterion: the lowest failing level, then run.
        let r = results(Criterion::Noise, 3, 4, |l, run| {
            (l == 2 && run == 1) || (l == 1 && run >= 2)
        });
        assert_eq!(pick(&r), Some((Criterion::Noise, 1, 2)));
        assert_eq!(pick(&results(Criterion::Noise, 3, 2, |_, _| false)), None);
    }

    /// Twins: the runs of a level with nothing random are the first run's
    /// twins; a drawn run, or the same scenario at another level or
    /// criterion, is not.
    #[test]
    fn twins_are_earlier_runs_of_the_same_level_and_scenario() {
        let card = Card {
            ladders: vec![
                Ladder {
                    criterion: Criterion::Delay,
                    levels: vec![1e-3, 2e-3],
                },
                Ladder {
                    criterion: Criterion::Noise,
                    levels: vec![1e-3],
                },
            ],
            ..Card::new(Scenario::default(), 1)
        };
        let jobs = card.jobs();
        assert_eq!(
            twins(&jobs),
            [
                None,
                Some(0),
                Some(0),
                None,
                Some(3),
                Some(3),
                None,
                None,
                None
            ]
        );
        let mut same = jobs[0].clone();
        same.level = 1;
        let mut other = jobs[0].clone();
        other.criterion = Criterion::TorqueResponse;
        assert_eq!(
            twins(&[jobs[0].clone(), same, other, jobs[0].clone()]),
            [None, None, None, Some(0)]
        );
    }

    /// The card run here is each job run on its own and scored.
    #[test]
    fn a_card_run_here_is_its_jobs_scored() {
        let mut base = crate::sim::Preset::Paper.scenario();
        base.initial = State::upright();
        base.initial.th2 = 0.01;
        let card = Card {
            ladders: vec![
                Ladder {
                    criterion: Criterion::Delay,
                    levels: vec![1e-4, 5e-2],
                },
                Ladder {
                    criterion: Criterion::Model,
                    levels: vec![0.02],
                },
            ],
            runs: 2,
            t_end: 2.5,
            ..Card::new(base, 1)
        };
        let results: Vec<(Job, JobResult)> = card
            .jobs()
            .into_iter()
            .map(|j| {
                let r = run_job(&j);
                (j, r)
            })
            .collect();
        let want = score(&card, &results);
        assert_eq!(run_card(&card), want);
        assert!(want.1 > 0.0 && want.1 < 1.0, "{want:?}");
    }

    #[test]
    fn balanced_is_within_its_tolerances_over_the_last_two_seconds() {
        // Either link within 0.2 rad (link 2 absolute: θ1 + θ2), |ẋ| within
        // 2 m/s, |θ̇1|, |θ̇2| within 10 rad/s, over the last 2 s.
        let cases: [([f64; 6], bool); 10] = [
            ([0.0, 0.0, 0.199, 0.0, -0.199, 0.0], true),
            ([0.0, 0.0, 0.201, 0.0, -0.201, 0.0], false),
            ([0.0, 0.0, 0.0, 0.0, 0.201, 0.0], false),
            ([0.0, 0.0, 0.15, 0.0, 0.1, 0.0], false),
            ([0.3, 1.99, 0.0, 0.0, 0.0, 0.0], true),
            ([0.0, -2.01, 0.0, 0.0, 0.0, 0.0], false),
            ([0.0, 0.0, 0.0, 9.99, 0.0, -9.99], true),
            ([0.0, 0.0, 0.0, 10.01, 0.0, 0.0], false),
            ([0.0, 0.0, 0.0, 0.0, 0.0, -10.01], false),
            ([5.0, 0.0, 0.0, 0.0, 0.0, 0.0], true),
        ];
        for (e, want) in cases {
            assert_eq!(balanced(e, 0.0), want, "{e:?}");
        }
        // Only the window counts: far off until just before 4 s, not after.
        let off = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
        let mut b = Balance::new(6.0);
        for k in 0..=600 {
            let t = k as f64 * 0.01;
            let mut s = if t < 3.995 { off } else { [0.0; 6] };
            s[2] += std::f64::consts::FRAC_PI_2;
            b.observe(&sample(t, State::from_array(s)));
        }
        assert!(b.balanced(), "off before the window only");
        assert!(!balanced(off, 4.01), "off inside the window");
        // A run that ended before the window is not balanced.
        let mut short = Balance::new(6.0);
        short.observe(&sample(3.9, State::upright()));
        assert!(!short.balanced());
    }
}
