//! Dormand–Prince 5(4) with FSAL, PI step-size control, 4th-order dense
//! output and event location — after Hairer, Nørsett & Wanner's DOPRI5.
//!
//! Generic over the state size; no allocation per step. All powers go
//! through `libm` so the step sequence is identical on every target.
//!
//! [`Options`], [`Dense`], [`Step`] and the event locator are shared with
//! the higher-order [`super::dop853`], chosen by [`Options::method`].

/// Which adaptive Runge–Kutta pair advances the state.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
pub enum Method {
    /// Dormand–Prince 5(4), 4th-order dense output: cheapest per step, the
    /// default (every committed result is computed with it).
    #[default]
    Dopri5,
    /// Dormand–Prince 8(5,3), 7th-order dense output
    /// ([`super::dop853::Dop853`]): fewer evaluations at tight tolerances.
    Dop853,
}

impl Method {
    /// Every pair, the default first.
    pub const ALL: [Method; 2] = [Method::Dopri5, Method::Dop853];

    /// Its name on the CLI (`--solver`) and in the JSON.
    pub fn name(self) -> &'static str {
        match self {
            Method::Dopri5 => "dopri5",
            Method::Dop853 => "dop853",
        }
    }

    /// The pair called `name`.
    pub fn parse(name: &str) -> Option<Method> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// Solver settings. Every field has a documented default.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Options {
    /// Relative tolerance of the local error. Default 1e-8.
    pub rtol: f64,
    /// Absolute tolerance of the local error. Default 1e-10.
    pub atol: f64,
    /// Largest step (s). Default 0.05: controllers are sampled at least this often.
    pub h_max: f64,
    /// Smallest step (s) before the solver gives up. Default 1e-12.
    pub h_min: f64,
    /// Attempted steps (accepted + rejected) before the solver gives up, so
    /// an extremely stiff set (say k3 = 1e12) stops with a message instead
    /// of running for hours. Default: no limit.
    pub max_steps: Option<u64>,
    /// The Runge–Kutta pair (used by [`crate::sim::Simulation`]; the solver
    /// types themselves ignore it). Default [`Method::Dopri5`].
    pub method: Method,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-10,
            h_max: 0.05,
            h_min: 1e-12,
            max_steps: None,
            method: Method::Dopri5,
        }
    }
}

/// Why the solver stopped.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// rtol, atol, h_max or h_min is not positive and finite.
    #[error("tolerances must be positive and finite, and so must the step limits (rtol = {rtol}, atol = {atol}, h_max = {h_max}, h_min = {h_min})")]
    BadTolerance {
        /// The relative tolerance given.
        rtol: f64,
        /// The absolute tolerance given.
        atol: f64,
        /// The largest step given (s).
        h_max: f64,
        /// The smallest step given (s).
        h_min: f64,
    },
    /// The step the error control wants fell below h_min: the right-hand
    /// side is too stiff or singular there.
    #[error(
        "step size fell below {h_min:e} s at t = {t} s: the problem is too stiff or singular here"
    )]
    StepTooSmall {
        /// Where (s).
        t: f64,
        /// The limit (s).
        h_min: f64,
    },
    /// A stage stayed non-finite down to the smallest step.
    #[error("the state became non-finite at t = {t} s")]
    NonFinite {
        /// Where (s).
        t: f64,
    },
    /// The `max_steps` budget ran out.
    #[error("gave up after {max} steps at t = {t} s: the problem is too stiff for this budget")]
    TooManySteps {
        /// Where (s).
        t: f64,
        /// The budget (attempted steps).
        max: u64,
    },
}

impl Options {
    /// Checks the tolerances and step bounds before any step is tried.
    pub fn validate(&self) -> Result<(), SolveError> {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if ok(self.rtol) && ok(self.atol) && ok(self.h_max) && ok(self.h_min) {
            Ok(())
        } else {
            Err(SolveError::BadTolerance {
                rtol: self.rtol,
                atol: self.atol,
                h_max: self.h_max,
                h_min: self.h_min,
            })
        }
    }
}

/// Counters since the solver was created.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Steps taken.
    pub accepted: u64,
    /// Steps retried smaller: error estimate too large or a stage non-finite.
    pub rejected: u64,
    /// Right-hand-side calls: the cost of a run, as each one evaluates the
    /// controller.
    pub evaluations: u64,
}

/// The continuous extension of one accepted step, valid on [t0, t0 + h]:
/// either solver's interpolant, so event location, grid rows and metrics
/// read one type whichever [`Method`] ran.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dense<const N: usize> {
    /// The step's start (s).
    pub t0: f64,
    /// The step's length (s).
    pub h: f64,
    poly: Poly<N>,
}

/// Coefficients in Hairer's nested form (CONTD5 / CONTD8), θ = (t − t0)/h.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Poly<const N: usize> {
    /// DOPRI5: Shampine's quartic.
    Quartic([[f64; N]; 5]),
    /// DOP853: Dormand & Prince's degree-7 polynomial.
    Septic([[f64; N]; 8]),
}

impl<const N: usize> Dense<N> {
    /// DOP853's interpolant from its eight coefficient rows.
    pub(crate) fn septic(t0: f64, h: f64, rc: [[f64; N]; 8]) -> Self {
        Self {
            t0,
            h,
            poly: Poly::Septic(rc),
        }
    }

    /// The end of the interval.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }

    /// The interpolant's order (4 for DOPRI5, 7 for DOP853), for reports
    /// and tests that check which solver produced a step.
    pub fn order(&self) -> u32 {
        match self.poly {
            Poly::Quartic(_) => 4,
            Poly::Septic(_) => 7,
        }
    }

    /// The interpolated state at `t` (exact at both ends up to rounding).
    pub fn eval(&self, t: f64) -> [f64; N] {
        let th = if self.h == 0.0 {
            0.0
        } else {
            (t - self.t0) / self.h
        };
        let th1 = 1.0 - th;
        match &self.poly {
            Poly::Quartic(rc) => std::array::from_fn(|i| {
                rc[0][i] + th * (rc[1][i] + th1 * (rc[2][i] + th * (rc[3][i] + th1 * rc[4][i])))
            }),
            Poly::Septic(rc) => std::array::from_fn(|i| {
                let par = rc[4][i] + th * (rc[5][i] + th1 * (rc[6][i] + th * rc[7][i]));
                rc[0][i] + th * (rc[1][i] + th1 * (rc[2][i] + th * (rc[3][i] + th1 * par)))
            }),
        }
    }
}

/// An accepted step: the state moved from (t0, y0) to (t1, y1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step<const N: usize> {
    /// Start (s).
    pub t0: f64,
    /// State at `t0`.
    pub y0: [f64; N],
    /// End (s): exactly `t_stop` for a step shortened to land on it.
    pub t1: f64,
    /// State at `t1` (the 5th-order solution).
    pub y1: [f64; N],
    /// The interpolant in between, for events and grid rows.
    pub dense: Dense<N>,
}

// Butcher tableau of Dormand & Prince (1980).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// 5th minus 4th order weights: the local error estimate.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Shampine's 4th-order continuous extension, as in DOPRI5).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// Step-size controller (Hairer's PI controller constants).
const SAFETY: f64 = 0.9;
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - BETA * 0.75;
const FAC_MIN: f64 = 0.2; // largest decrease per step: ×0.2
const FAC_MAX: f64 = 10.0; // largest increase per step: ×10

/// The solver's running state.
#[derive(Clone, Debug)]
pub struct Dopri5<const N: usize> {
    opts: Options,
    t: f64,
    y: [f64; N],
    /// f(t, y), reused as the first stage (FSAL) while `fsal` holds.
    k1: [f64; N],
    fsal: bool,
    /// The next step to try; 0 means "choose one".
    h: f64,
    facold: f64,
    /// Step and evaluation counters since creation (the CLI's report and the
    /// benchmark read them).
    pub stats: Stats,
}

/// The next step to try from `t` towards `t_stop`: `h` capped by h_max,
/// cut to land exactly on `t_stop` (then `last`); refused once the step
/// budget is spent or when it would fall below h_min short of `t_stop`.
pub(crate) fn trial_step(
    opts: &Options,
    stats: &Stats,
    t: f64,
    h: f64,
    t_stop: f64,
) -> Result<(f64, bool), SolveError> {
    if let Some(max) = opts.max_steps {
        if stats.accepted + stats.rejected >= max {
            return Err(SolveError::TooManySteps { t, max });
        }
    }
    let remaining = t_stop - t;
    let h = h.min(opts.h_max);
    if remaining <= h * (1.0 + 1e-9) {
        return Ok((remaining, true));
    }
    if h < opts.h_min {
        return Err(SolveError::StepTooSmall {
            t,
            h_min: opts.h_min,
        });
    }
    Ok((h, false))
}

/// y + h·Σ cⱼ·kⱼ, the stage and update sums of both solvers.
#[inline]
pub(crate) fn axpy<const N: usize>(y: &[f64; N], h: f64, terms: &[(f64, &[f64; N])]) -> [f64; N] {
    std::array::from_fn(|i| {
        let mut acc = 0.0;
        for (c, k) in terms {
            acc += c * k[i];
        }
        y[i] + h * acc
    })
}

/// The error scale of each component: atol + rtol·max(|a|, |b|).
pub(crate) fn weights<const N: usize>(opts: &Options, a: &[f64; N], b: &[f64; N]) -> [f64; N] {
    std::array::from_fn(|i| opts.atol + opts.rtol * a[i].abs().max(b[i].abs()))
}

/// The root-mean-square of v/w.
fn norm<const N: usize>(v: &[f64; N], w: &[f64; N]) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let r = v[i] / w[i];
        s += r * r;
    }
    libm::sqrt(s / N as f64)
}

/// Hairer's starting step (HINIT) from the size of y, f0 = f(t, y) and a
/// trial f': h such that h^order·max(‖f0‖, ‖f'‖) = 0.01, where
/// `inv_order` = 1/order. Costs one evaluation, counted in `stats`.
pub(crate) fn initial_step<const N: usize, F: FnMut(f64, &[f64; N]) -> [f64; N]>(
    f: &mut F,
    t: f64,
    y: &[f64; N],
    f0: &[f64; N],
    opts: &Options,
    inv_order: f64,
    stats: &mut Stats,
) -> f64 {
    let w = weights(opts, y, y);
    let d0 = norm(y, &w);
    let d1 = norm(f0, &w);
    let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h0 = h0.min(opts.h_max);
    let y1 = axpy(y, h0, &[(1.0, f0)]);
    let f1 = f(t + h0, &y1);
    stats.evaluations += 1;
    let df: [f64; N] = std::array::from_fn(|i| f1[i] - f0[i]);
    let d2 = norm(&df, &w) / h0;
    let big = d1.max(d2);
    let h1 = if big <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        libm::pow(0.01 / big, inv_order)
    };
    (100.0 * h0).min(h1).min(opts.h_max)
}

impl<const N: usize> Dopri5<N> {
    /// A solver at (t0, y0); fails on bad options. The first step size is
    /// chosen when the first step is taken.
    pub fn new(t0: f64, y0: [f64; N], opts: Options) -> Result<Self, SolveError> {
        opts.validate()?;
        Ok(Self {
            opts,
            t: t0,
            y: y0,
            k1: [0.0; N],
            fsal: false,
            h: 0.0,
            facold: 1e-4,
            stats: Stats::default(),
        })
    }

    /// The time of the current state (s).
    pub fn t(&self) -> f64 {
        self.t
    }

    /// The current state.
    pub fn y(&self) -> &[f64; N] {
        &self.y
    }

    /// Continues from (t, y) after a discontinuity of the right-hand side (an
    /// event, a mode switch): the FSAL stage is recomputed, the step size kept.
    pub fn restart(&mut self, t: f64, y: [f64; N]) {
        self.t = t;
        self.y = y;
        self.fsal = false;
    }

    fn weights(&self, a: &[f64; N], b: &[f64; N]) -> [f64; N] {
        weights(&self.opts, a, b)
    }

    /// Hairer's starting step for a 5th-order method.
    fn initial_step<F: FnMut(f64, &[f64; N]) -> [f64; N]>(&mut self, f: &mut F) -> f64 {
        initial_step(
            f,
            self.t,
            &self.y,
            &self.k1,
            &self.opts,
            0.2,
            &mut self.stats,
        )
    }

    /// Takes one accepted step, ending no later than `t_stop`.
    pub fn step<F: FnMut(f64, &[f64; N]) -> [f64; N]>(
        &mut self,
        f: &mut F,
        t_stop: f64,
    ) -> Result<Step<N>, SolveError> {
        if !self.fsal {
            self.k1 = f(self.t, &self.y);
            self.stats.evaluations += 1;
            self.fsal = true;
            if self.h == 0.0 {
                self.h = self.initial_step(f);
            }
        }
        let mut rejected = false;
        loop {
            let (h, last) = trial_step(&self.opts, &self.stats, self.t, self.h, t_stop)?;
            let (t, y, k1) = (self.t, &self.y, &self.k1);
            let y2 = axpy(y, h, &[(A21, k1)]);
            let k2 = f(t + C2 * h, &y2);
            let y3 = axpy(y, h, &[(A31, k1), (A32, &k2)]);
            let k3 = f(t + C3 * h, &y3);
            let y4 = axpy(y, h, &[(A41, k1), (A42, &k2), (A43, &k3)]);
            let k4 = f(t + C4 * h, &y4);
            let y5 = axpy(y, h, &[(A51, k1), (A52, &k2), (A53, &k3), (A54, &k4)]);
            let k5 = f(t + C5 * h, &y5);
            let y6 = axpy(
                y,
                h,
                &[(A61, k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
            );
            let t1 = if last { t_stop } else { t + h };
            let k6 = f(t1, &y6);
            let y7 = axpy(
                y,
                h,
                &[(A71, k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)],
            );
            let k7 = f(t1, &y7);
            self.stats.evaluations += 6;
            let errv: [f64; N] = std::array::from_fn(|i| {
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i])
            });
            let err = norm(&errv, &self.weights(y, &y7));
            if !err.is_finite() {
                // A stage left the domain (overflow, NaN): shrink hard and retry.
                self.stats.rejected += 1;
                rejected = true;
                self.h = h * FAC_MIN;
                if self.h < self.opts.h_min {
                    return Err(SolveError::NonFinite { t: self.t });
                }
                continue;
            }
            let fac11 = libm::pow(err, EXPO1);
            if err <= 1.0 {
                let fac = fac11 / libm::pow(self.facold, BETA);
                let fac = (fac / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                let mut h_new = h / fac;
                if rejected {
                    h_new = h_new.min(h);
                }
                self.facold = err.max(1e-4);
                let mut rc = [[0.0; N]; 5];
                for i in 0..N {
                    let dy = y7[i] - y[i];
                    let bspl = h * k1[i] - dy;
                    rc[0][i] = y[i];
                    rc[1][i] = dy;
                    rc[2][i] = bspl;
                    rc[3][i] = dy - h * k7[i] - bspl;
                    rc[4][i] = h
                        * (D1 * k1[i]
                            + D3 * k3[i]
                            + D4 * k4[i]
                            + D5 * k5[i]
                            + D6 * k6[i]
                            + D7 * k7[i]);
                }
                let step = Step {
                    t0: t,
                    y0: *y,
                    t1,
                    y1: y7,
                    dense: Dense {
                        t0: t,
                        h,
                        poly: Poly::Quartic(rc),
                    },
                };
                self.stats.accepted += 1;
                self.t = t1;
                self.y = y7;
                self.k1 = k7;
                // A step shortened to land on t_stop says nothing about the
                // next one: keep the larger of the two proposals.
                self.h = if last { h_new.max(self.h) } else { h_new };
                return Ok(step);
            }
            self.stats.rejected += 1;
            rejected = true;
            self.h = h / (fac11 / SAFETY).min(1.0 / FAC_MIN);
        }
    }
}

/// Locates a sign change of `g` along a step's dense output by the Illinois
/// variant of regula falsi, to within `tol` in time. `ga` and `gb` are g at
/// the step's ends and must differ in sign (or `gb` be zero). Returns the
/// time just *after* the crossing (g there already has its new sign, or is
/// zero) and the interpolated state there.
pub fn locate<const N: usize, G: FnMut(f64, &[f64; N]) -> f64>(
    dense: &Dense<N>,
    g: &mut G,
    ga: f64,
    gb: f64,
    tol: f64,
) -> (f64, [f64; N]) {
    let (mut a, mut b) = (dense.t0, dense.t1());
    let (mut fa, mut fb) = (ga, gb);
    let mut side = 0i8;
    for _ in 0..200 {
        if (b - a).abs() <= tol || fb == 0.0 {
            break;
        }
        let mut c = b - fb * (b - a) / (fb - fa);
        // Guard against stagnation at an end: fall back to bisection.
        if !(c > a.min(b) && c < a.max(b)) {
            c = 0.5 * (a + b);
        }
        let fc = g(c, &dense.eval(c));
        if fc == 0.0 {
            b = c;
            break;
        }
        if (fc > 0.0) == (fb > 0.0) {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    (b, dense.eval(b))
}

/// True if g changed sign over a step (a zero at the start does not count,
/// a zero at the end does).
pub fn crosses(ga: f64, gb: f64) -> bool {
    (ga > 0.0 && gb <= 0.0) || (ga < 0.0 && gb >= 0.0)
}
