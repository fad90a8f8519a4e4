//! The fit: weighted least squares on the regressor ([`super::regressor`])
//! with zero-phase filtered derivatives, the standard "inverse dynamics"
//! identification of robotics (Gautier & Khalil; Swevers et al.), in its
//! form without accelerations (the filtered equations of Lagrange):
//!
//! 1. the measured positions are low-passed forward and backward (no
//!    phase) at a wide cut-off, [`FitOptions::state_cutoff`], only to take
//!    the edge off the encoders' counts, and differentiated once by central
//!    differences (measured rates, where the log has them, are used);
//! 2. the applied inputs are the logged commands held (zero-order hold) and
//!    delayed by the actuator delay, averaged over each sample's interval;
//! 3. both sides of d/dt(m·θ) + n·θ = u pass through one zero-phase
//!    low-pass F at [`FitOptions::cutoff`]: the equations are linear in θ,
//!    so F·d/dt(m)·θ + F·n·θ = F·u holds exactly, and the derivative falls
//!    on the filtered momentum terms. The states enter only pointwise, so
//!    motion faster than the cut-off (a brake) does not bias the fit, and
//!    the encoders' noise is filtered where it is differentiated. The ends
//!    are cut where F has not settled, and the rows are decimated to four
//!    per cut-off period (neighbours carry no new information);
//! 4. iteratively reweighted least squares: each equation weighted by its
//!    residual's σ, each sample by Huber's weight (brakes and impacts the
//!    filter smears, a glitch in the log, count less); the covariance from
//!    the weighted normal matrix, scaled by the residuals' autocorrelation
//!    time, or the block sandwich (cluster-robust) variance where that is
//!    larger;
//! 5. the delay, if asked, by the least weighted residual over a grid of a
//!    quarter of a sample period.

use nalgebra::{SMatrix, SVector, SymmetricEigen};

use super::filter::{derivative, Butterworth};
use super::log::RigLog;
use super::regressor::{lagrange, Motion, THETA};

/// How the fit runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitOptions {
    /// Gravity (m/s²), known.
    pub g: f64,
    /// The equations' low-pass cut-off (Hz).
    pub cutoff: f64,
    /// The positions' light low-pass before they are differentiated (Hz;
    /// at most 0.4 × the sample rate).
    pub state_cutoff: f64,
    /// The delay between command and actuator (s), known; or `None`:
    /// fitted on a grid up to [`FitOptions::max_delay`].
    pub delay: Option<f64>,
    /// The longest delay tried when fitting it (s).
    pub max_delay: f64,
    /// The fraction of the log, at its end, held out of the fit to
    /// measure its prediction error.
    pub holdout: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            g: 9.81,
            cutoff: 5.0,
            state_cutoff: 50.0,
            delay: Some(0.0),
            max_delay: 0.01,
            holdout: 0.2,
        }
    }
}

/// One fitted value and its 95 % interval's half-width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The value.
    pub value: f64,
    /// Half the 95 % interval (1.96 σ); infinite when the log does not
    /// determine it.
    pub half: f64,
}

impl Estimate {
    /// The interval's half-width relative to the value.
    pub fn relative(&self) -> f64 {
        self.half / self.value.abs()
    }

    /// What a friction row's estimate says: not determined (no interval),
    /// consistent with 0 (its interval holds it), imprecise (relative
    /// interval over [`EXCITED`]), or nothing to add.
    pub fn friction_note(&self) -> Option<&'static str> {
        if !self.half.is_finite() {
            Some("NOT DETERMINED")
        } else if self.value - self.half <= 0.0 {
            Some("consistent with 0")
        } else if self.relative() > EXCITED {
            Some("imprecise")
        } else {
            None
        }
    }
}

/// A combination is excited when its relative 95 % interval is at most this.
pub const EXCITED: f64 = 0.1;
/// Huber's constant (in σ): 95 % efficiency on Gaussian residuals.
const HUBER: f64 = 1.345;
/// Huber's weight of a residual `z` σ from the fit: 1 within [`HUBER`],
/// HUBER/|z| beyond (a far outlier's pull is bounded, not squared).
fn huber(z: f64) -> f64 {
    let z = z.abs();
    if z <= HUBER {
        1.0
    } else {
        HUBER / z
    }
}
/// Reweighting passes.
const PASSES: usize = 6;

/// What the fit found.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// θ = (M, P1, P2, J1, J2, P3, b0, c0, b1, b2) with intervals.
    pub theta: [Estimate; THETA],
    /// The delay used (s), and whether it was fitted.
    pub delay: f64,
    /// The delay was fitted (on a grid of [`Fit::delay_step`]).
    pub delay_fitted: bool,
    /// The grid step of a fitted delay (s).
    pub delay_step: f64,
    /// RMS of each equation's residual on the fitted part (N, N·m, N·m).
    pub residual: [f64; 3],
    /// The same on the held-out part (`None` without one).
    pub holdout_residual: Option<[f64; 3]>,
    /// Rows used in the fit (after decimation).
    pub rows: usize,
    /// The samples fitted and held out: `fit.0..fit.1`, `held.0..held.1`.
    pub fit_range: (usize, usize),
    /// The held-out samples (empty without a hold-out).
    pub held_range: (usize, usize),
    /// The sample period (s).
    pub period: f64,
}

impl Fit {
    /// Whether combination `i` (of the six) is excited: its relative
    /// interval is at most [`EXCITED`].
    pub fn excited(&self, i: usize) -> bool {
        self.theta[i].relative() <= EXCITED
    }
}

/// A log made ready for the regression: filtered states, applied inputs.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// Filtered x, θ1, θ2.
    pub q: [Vec<f64>; 3],
    /// Their rates.
    pub qd: [Vec<f64>; 3],
    /// The sample period (s).
    pub period: f64,
    /// Samples at each end the equations' filter has not settled over.
    pub settle: usize,
    filter: Butterworth,
}

impl Prepared {
    /// Filters `log`'s states at `state_cutoff` Hz (capped at 0.4 × the
    /// sample rate) for equations filtered at `cutoff` Hz.
    pub fn new(log: &RigLog, cutoff: f64, state_cutoff: f64) -> Result<Self, String> {
        let period = log.period();
        let rate = 1.0 / period;
        if !(cutoff > 0.0 && cutoff < 0.45 * rate) {
            return Err(format!(
                "--cutoff {cutoff} Hz must lie between 0 and {} Hz (0.45 × the {rate} Hz sample rate)",
                0.45 * rate
            ));
        }
        if state_cutoff.is_nan() || state_cutoff <= 0.0 {
            return Err(format!(
                "--state-cutoff must be positive, got {state_cutoff}"
            ));
        }
        let filter = Butterworth::new(cutoff, rate);
        let settle = (3.0 * rate / cutoff).ceil() as usize;
        if log.len() < 4 * settle + 8 {
            return Err(format!(
                "the log holds {} samples ({:.3} s): too short to fit at a {cutoff} Hz cut-off (at least {:.3} s)",
                log.len(),
                log.len() as f64 * period,
                (4 * settle + 8) as f64 * period
            ));
        }
        let light = Butterworth::new(state_cutoff.min(0.4 * rate), rate);
        let pad = (3.0 * rate / state_cutoff.min(0.4 * rate)).ceil() as usize;
        let q = log.q.each_ref().map(|v| light.filtfilt(v, pad));
        let qd = match &log.rates {
            Some(r) => r.clone(),
            None => q.each_ref().map(|v| derivative(v, period)),
        };
        Ok(Self {
            q,
            qd,
            period,
            settle,
            filter,
        })
    }

    /// The state at sample `k`, as the filter estimates it.
    pub fn state(&self, k: usize) -> crate::model::State {
        crate::model::State::from_array([
            self.q[0][k],
            self.qd[0][k],
            self.q[1][k],
            self.qd[1][k],
            self.q[2][k],
            self.qd[2][k],
        ])
    }

    fn motion(&self, k: usize) -> Motion {
        Motion {
            q: [self.q[0][k], self.q[1][k], self.q[2][k]],
            qd: [self.qd[0][k], self.qd[1][k], self.qd[2][k]],
        }
    }

    /// The regressor's 30 columns (3 equations × θ) at every sample:
    /// d/dt F(m) + F(n).
    fn regressor(&self, g: f64) -> Vec<Vec<f64>> {
        let n = self.q[0].len();
        let mut m_cols: Vec<Vec<f64>> = (0..3 * THETA).map(|_| Vec::with_capacity(n)).collect();
        let mut n_cols: Vec<Vec<f64>> = (0..3 * THETA).map(|_| Vec::with_capacity(n)).collect();
        for k in 0..n {
            let (m, r) = lagrange(&self.motion(k), g);
            for e in 0..3 {
                for j in 0..THETA {
                    m_cols[e * THETA + j].push(m[e][j]);
                    n_cols[e * THETA + j].push(r[e][j]);
                }
            }
        }
        let filtered = |c: &Vec<f64>| {
            (!c.iter().all(|v| *v == 0.0)).then(|| self.filter.filtfilt(c, self.settle))
        };
        m_cols
            .iter()
            .zip(&n_cols)
            .map(|(m, r)| {
                let dm = filtered(m).map(|f| derivative(&f, self.period));
                match (dm, filtered(r)) {
                    (Some(a), Some(b)) => a.iter().zip(&b).map(|(x, y)| x + y).collect(),
                    (Some(a), None) => a,
                    (None, Some(b)) => b,
                    (None, None) => vec![0.0; n],
                }
            })
            .collect()
    }

    /// The inputs applied over each sample's interval, filtered: the
    /// commands held and delayed by `delay`.
    fn applied(&self, log: &RigLog, delay: f64) -> [Vec<f64>; 2] {
        let shift = delay / self.period;
        log.u.each_ref().map(|u| {
            let at = |j: f64| {
                if j < 0.0 {
                    0.0
                } else {
                    u[(j as usize).min(u.len() - 1)]
                }
            };
            let held: Vec<f64> = (0..u.len())
                .map(|k| {
                    let a = k as f64 - 0.5 - shift;
                    let j = a.floor();
                    let f = a - j;
                    (1.0 - f) * at(j) + f * at(j + 1.0)
                })
                .collect();
            self.filter.filtfilt(&held, self.settle)
        })
    }
}

/// The rows of one regression: samples, decimated, and their columns.
struct Rows<'a> {
    ks: Vec<usize>,
    cols: &'a [Vec<f64>],
    rhs: [&'a [f64]; 2],
}

impl Rows<'_> {
    fn y(&self, k: usize, e: usize) -> [f64; THETA] {
        std::array::from_fn(|j| self.cols[e * THETA + j][k])
    }

    fn b(&self, k: usize, e: usize) -> f64 {
        if e < 2 {
            self.rhs[e][k]
        } else {
            0.0
        }
    }

    fn residual(&self, theta: &[f64; THETA], k: usize, e: usize) -> f64 {
        let y = self.y(k, e);
        y.iter().zip(theta).map(|(a, b)| a * b).sum::<f64>() - self.b(k, e)
    }

    /// RMS per equation at `theta`.
    fn rms(&self, theta: &[f64; THETA]) -> [f64; 3] {
        std::array::from_fn(|e| {
            let ss: f64 = self
                .ks
                .iter()
                .map(|&k| self.residual(theta, k, e).powi(2))
                .sum();
            (ss / self.ks.len().max(1) as f64).sqrt()
        })
    }

    /// Weighted least squares: θ, the inverse of the weighted normal
    /// matrix (infinite where undetermined), the weighted residuals.
    fn solve(
        &self,
        sigma: [f64; 3],
        weight: impl Fn(usize, usize) -> f64,
    ) -> ([f64; THETA], SMatrix<f64, THETA, THETA>) {
        let (n, r) = self.normal(sigma, &weight, 0..self.ks.len());
        solve_normal(&n, &r)
    }

    /// The weighted normal matrix and right-hand side of rows `range`.
    fn normal(
        &self,
        sigma: [f64; 3],
        weight: &impl Fn(usize, usize) -> f64,
        range: std::ops::Range<usize>,
    ) -> (SMatrix<f64, THETA, THETA>, SVector<f64, THETA>) {
        let mut n = SMatrix::<f64, THETA, THETA>::zeros();
        let mut r = SVector::<f64, THETA>::zeros();
        for i in range {
            let k = self.ks[i];
            for (e, s) in sigma.iter().enumerate() {
                let w = weight(i, e) / (s * s);
                if w == 0.0 {
                    continue;
                }
                let y = SVector::<f64, THETA>::from(self.y(k, e));
                n += w * y * y.transpose();
                r += w * self.b(k, e) * y;
            }
        }
        (n, r)
    }

    /// The block sandwich (cluster-robust) covariance of θ over [`BLOCKS`]
    /// contiguous blocks, N⁻¹·(Σ s_b s_bᵀ)·N⁻¹·B/(B − 1) with s_b a
    /// block's weighted score: it sees what the least squares' own
    /// covariance cannot, errors that differ from one stretch of the log
    /// to another and are correlated within it (a few brakes, a cart that
    /// moved only now and then).
    fn sandwich(
        &self,
        theta: &[f64; THETA],
        sigma: [f64; 3],
        weight: &impl Fn(usize, usize) -> f64,
        inv: &SMatrix<f64, THETA, THETA>,
    ) -> SMatrix<f64, THETA, THETA> {
        let len = self.ks.len();
        let mut meat = SMatrix::<f64, THETA, THETA>::zeros();
        for g in 0..BLOCKS {
            let mut score = SVector::<f64, THETA>::zeros();
            for i in g * len / BLOCKS..(g + 1) * len / BLOCKS {
                let k = self.ks[i];
                for (e, s) in sigma.iter().enumerate() {
                    let w = weight(i, e) / (s * s);
                    if w != 0.0 {
                        let y = SVector::<f64, THETA>::from(self.y(k, e));
                        score += w * self.residual(theta, k, e) * y;
                    }
                }
            }
            meat += score * score.transpose();
        }
        let finite = inv.map(|v| if v.is_finite() { v } else { 0.0 });
        let b = BLOCKS as f64;
        finite * meat * finite * (b / (b - 1.0))
    }
}

/// A parameter is in an undetermined direction when its share of that
/// direction (a unit eigenvector) is above this: the direction of a cart
/// that never moved is M, b0 and c0 with a trace of the links' terms,
/// which stay determined by the links' equations.
const NULL_SHARE: f64 = 0.05;

/// A direction of the unit-diagonal normal matrix with an eigenvalue below
/// this share of the largest is undetermined (a condition number over 1e9:
/// what is left of it is rounding and noise).
const COLLINEAR: f64 = 1e-9;

/// Blocks of the sandwich covariance.
const BLOCKS: usize = 20;

/// θ and the (pseudo-)inverse of the normal matrix.
fn solve_normal(
    n: &SMatrix<f64, THETA, THETA>,
    r: &SVector<f64, THETA>,
) -> ([f64; THETA], SMatrix<f64, THETA, THETA>) {
    let inv = pseudo_inverse(n);
    let theta = inv.map(|v| if v.is_finite() { v } else { 0.0 }) * r;
    (theta.into(), inv)
}

/// The inverse of the symmetric `n`, scaled to unit diagonal first; a
/// direction the data do not determine (eigenvalue below [`COLLINEAR`] of the
/// largest) gives infinite variance to every parameter in it.
fn pseudo_inverse(n: &SMatrix<f64, THETA, THETA>) -> SMatrix<f64, THETA, THETA> {
    let d: [f64; THETA] = std::array::from_fn(|i| {
        let v = n[(i, i)];
        if v > 0.0 {
            1.0 / v.sqrt()
        } else {
            0.0
        }
    });
    let scaled = SMatrix::<f64, THETA, THETA>::from_fn(|i, j| n[(i, j)] * d[i] * d[j]);
    let eig = SymmetricEigen::new(scaled);
    let top = eig.eigenvalues.max();
    let mut inv = SMatrix::<f64, THETA, THETA>::zeros();
    let mut null = [false; THETA];
    for (i, &l) in eig.eigenvalues.iter().enumerate() {
        let v = eig.eigenvectors.column(i);
        if l > COLLINEAR * top {
            inv += v * v.transpose() / l;
        } else {
            for (j, c) in v.iter().enumerate() {
                null[j] |= c.abs() > NULL_SHARE;
            }
        }
    }
    SMatrix::from_fn(|i, j| {
        if d[i] == 0.0 || d[j] == 0.0 || null[i] || null[j] {
            if i == j {
                f64::INFINITY
            } else {
                0.0
            }
        } else {
            inv[(i, j)] * d[i] * d[j]
        }
    })
}

/// The integrated autocorrelation time of `r` (≥ 1): how many rows one
/// independent residual spans (summed until the autocorrelation first
/// turns negative).
fn correlation_time(r: &[f64]) -> f64 {
    let n = r.len();
    let var: f64 = r.iter().map(|v| v * v).sum::<f64>() / n.max(1) as f64;
    if var == 0.0 {
        return 1.0;
    }
    let mut tau = 1.0;
    for lag in 1..n.min(200) {
        let c: f64 = (lag..n).map(|i| r[i] * r[i - lag]).sum::<f64>() / n as f64 / var;
        if c <= 0.0 {
            break;
        }
        tau += 2.0 * c;
    }
    tau
}

/// The cart moves faster than this many Coulomb speeds for its equation
/// to count: slower, its friction c0·tanh(ẋ/V) turns within velocities
/// that a cart encoder cannot tell apart sample by sample, and a cart that
/// sticks and creeps would bias M, b0 and c0.
pub const MOVING: f64 = 3.0;

/// Per row, the prior weight of each equation: the cart's is 1 only where
/// the cart moved faster than [`MOVING`] Coulomb speeds throughout a tenth
/// of the cut-off's period on either side of the row, else 0.
fn cart_moving(prep: &Prepared, ks: &[usize], cutoff: f64) -> Vec<[f64; 3]> {
    let v = &prep.qd[0];
    let h = ((0.1 / cutoff) / prep.period).round() as usize;
    let fast = MOVING * crate::model::COULOMB_SPEED;
    ks.iter()
        .map(|&k| {
            let (a, b) = (k.saturating_sub(h), (k + h + 1).min(v.len()));
            let moving = v[a..b].iter().all(|s| s.abs() >= fast);
            [if moving { 1.0 } else { 0.0 }, 1.0, 1.0]
        })
        .collect()
}

/// The filters' second opinion: the fit again with both cut-offs at this
/// share of theirs.
const SECOND_CUTOFF: f64 = 0.7;

/// Fits θ to `log`. Each interval also holds how far the value moves when
/// both filters' cut-offs are lowered to [`SECOND_CUTOFF`] of theirs: what
/// the filters make of the motion they smooth (a brake, a cart's reversal)
/// is model error that the residuals cannot show.
pub fn identify(log: &RigLog, opts: &FitOptions) -> Result<Fit, String> {
    let mut fit = fit_once(log, opts)?;
    let second = FitOptions {
        cutoff: SECOND_CUTOFF * opts.cutoff,
        state_cutoff: SECOND_CUTOFF * opts.state_cutoff,
        delay: Some(fit.delay),
        ..*opts
    };
    if let Ok(other) = fit_once(log, &second) {
        for (e, o) in fit.theta.iter_mut().zip(other.theta) {
            if e.half.is_finite() && o.half.is_finite() {
                e.half = e.half.hypot(e.value - o.value);
            }
        }
    }
    Ok(fit)
}

/// The longest delay [`FitOptions::max_delay`] may ask for (s): an
/// actuator's is milliseconds, and each grid point is a fit.
pub const MAX_DELAY: f64 = 0.1;

/// One fit at `opts`' cut-offs.
fn fit_once(log: &RigLog, opts: &FitOptions) -> Result<Fit, String> {
    if !(0.0..0.9).contains(&opts.holdout) {
        return Err(format!("--holdout {} must lie in [0, 0.9)", opts.holdout));
    }
    match opts.delay {
        Some(d) if !(d.is_finite() && d >= 0.0) => {
            return Err(format!(
                "a delay of {d} s between command and actuator: it must be 0 or more"
            ))
        }
        None if !(0.0..=MAX_DELAY).contains(&opts.max_delay) => {
            return Err(format!(
            "--max-delay {} s must lie in [0, {MAX_DELAY}] s (a grid of a quarter sample a fit)",
            opts.max_delay
        ))
        }
        _ => {}
    }
    let prep = Prepared::new(log, opts.cutoff, opts.state_cutoff)?;
    let n = log.len();
    let cols = prep.regressor(opts.g);
    let s = prep.settle;
    let split = ((1.0 - opts.holdout) * n as f64) as usize;
    let fit_range = (s, split.saturating_sub(s).max(s + 1));
    let held_range = if opts.holdout > 0.0 && split + 2 * s + 8 < n {
        (split + s, n - s)
    } else {
        (n, n)
    };
    let step = ((1.0 / prep.period) / (4.0 * opts.cutoff)).floor().max(1.0) as usize;
    let pick = |(a, b): (usize, usize)| (a..b).step_by(step).collect::<Vec<usize>>();
    let fit_ks = pick(fit_range);
    if fit_ks.len() < 4 * THETA {
        return Err(format!(
            "the fitted part holds {} rows after filtering: too few for {THETA} parameters (a longer log, or a smaller --holdout)",
            fit_ks.len()
        ));
    }
    let delay_step = 0.25 * prep.period;
    let prior = cart_moving(&prep, &fit_ks, opts.cutoff);
    let (delay, applied) = match opts.delay {
        Some(d) => (d, prep.applied(log, d)),
        None => {
            // Every candidate scored with the same σ per equation (from no
            // delay), so the costs compare: the weighted sum of squares.
            let mut sigma = None;
            let mut best: Option<(f64, f64, [Vec<f64>; 2])> = None;
            let steps = (opts.max_delay / delay_step).round() as usize;
            for i in 0..=steps {
                let d = i as f64 * delay_step;
                let u = prep.applied(log, d);
                let rows = Rows {
                    ks: fit_ks.clone(),
                    cols: &cols,
                    rhs: [&u[0], &u[1]],
                };
                let s = *sigma.get_or_insert_with(|| {
                    let (theta, _) = rows.solve([1.0; 3], |i, e| prior[i][e]);
                    rows.rms(&theta).map(|s| if s > 0.0 { s } else { 1.0 })
                });
                let (theta, _) = rows.solve(s, |i, e| prior[i][e]);
                let cost: f64 = rows
                    .ks
                    .iter()
                    .enumerate()
                    .map(|(i, &k)| {
                        (0..3)
                            .map(|e| prior[i][e] * (rows.residual(&theta, k, e) / s[e]).powi(2))
                            .sum::<f64>()
                    })
                    .sum();
                if best.as_ref().is_none_or(|b| cost < b.1) {
                    best = Some((d, cost, u));
                }
            }
            let (d, _, u) = best.expect("one delay at least");
            (d, u)
        }
    };
    let rows = Rows {
        ks: fit_ks,
        cols: &cols,
        rhs: [&applied[0], &applied[1]],
    };
    let (mut theta, _) = rows.solve([1.0; 3], |i, e| prior[i][e]);
    let mut sigma = rows.rms(&theta).map(|s| if s > 0.0 { s } else { 1.0 });
    let mut weights = prior.clone();
    for _ in 0..PASSES {
        for (i, &k) in rows.ks.iter().enumerate() {
            for e in 0..3 {
                weights[i][e] = prior[i][e] * huber(rows.residual(&theta, k, e) / sigma[e]);
            }
        }
        (theta, _) = rows.solve(sigma, |i, e| weights[i][e]);
        // σ from the inliers' weighted residuals.
        sigma = std::array::from_fn(|e| {
            let (mut ss, mut ws) = (0.0, 0.0);
            for (i, &k) in rows.ks.iter().enumerate() {
                ss += weights[i][e] * rows.residual(&theta, k, e).powi(2);
                ws += weights[i][e];
            }
            if ws > 0.0 {
                (ss / ws).sqrt().max(1e-300)
            } else {
                1.0
            }
        });
    }
    let (theta, inv) = rows.solve(sigma, |i, e| weights[i][e]);
    // The weighted residuals of each equation: their autocorrelation time
    // says how many rows one independent observation spans.
    let tau = (0..3)
        .map(|e| {
            let r: Vec<f64> = rows
                .ks
                .iter()
                .enumerate()
                .map(|(i, &k)| weights[i][e].sqrt() * rows.residual(&theta, k, e) / sigma[e])
                .collect();
            correlation_time(&r)
        })
        .fold(1.0, f64::max);
    let inv = inv.map(|v| v * tau);
    let (_, raw) = rows.solve(sigma, |i, e| weights[i][e]);
    let robust = rows.sandwich(&theta, sigma, &|i, e| weights[i][e], &raw);
    let estimates = std::array::from_fn(|i| Estimate {
        value: theta[i],
        half: 1.96 * inv[(i, i)].max(robust[(i, i)]).sqrt(),
    });
    let holdout_residual = (held_range.0 < held_range.1).then(|| {
        Rows {
            ks: pick(held_range),
            cols: &cols,
            rhs: [&applied[0], &applied[1]],
        }
        .rms(&theta)
    });
    Ok(Fit {
        theta: estimates,
        delay,
        delay_fitted: opts.delay.is_none(),
        delay_step,
        residual: rows.rms(&theta),
        holdout_residual,
        rows: rows.ks.len(),
        fit_range,
        held_range,
        period: prep.period,
    })
}

#[cfg(test)]
#[path = "identify_tests.rs"]
pub(crate) mod tests;
