//! The solver kit the Runge–Kutta pairs share: the [`Scheme`] choice, the
//! [`Options`], the step's [`Dense`] output and [`Step`] report, the step
//! budget, the first-step guess (Hairer, Nørsett & Wanner, §II.4) and the
//! event locator. All powers go through `libm` so the step sequence is
//! identical on every target.

/// Which adaptive Runge–Kutta pair advances the state.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
pub enum Scheme {
    /// Dormand–Prince 5(4), 4th-order dense output: cheapest per step, the
    /// default (every committed result is computed with it).
    #[default]
    Dopri5,
    /// Dormand–Prince 8(5,3), 7th-order dense output
    /// ([`super::Dop853`]): fewer evaluations at tight tolerances.
    Dop853,
}

impl Scheme {
    /// Every pair, the default first.
    pub const ALL: [Scheme; 2] = [Scheme::Dopri5, Scheme::Dop853];

    /// Its name on the CLI (`--solver`) and in the JSON.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Dopri5 => "dopri5",
            Scheme::Dop853 => "dop853",
        }
    }

    /// The pair called `name`.
    pub fn parse(name: &str) -> Option<Scheme> {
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
    /// types themselves ignore it). Default [`Scheme::Dopri5`].
    pub scheme: Scheme,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-10,
            h_max: 0.05,
            h_min: 1e-12,
            max_steps: None,
            scheme: Scheme::Dopri5,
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
/// read one type whichever [`Scheme`] ran.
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
    /// DOPRI5's interpolant from its five coefficient rows.
    pub(crate) fn quartic(t0: f64, h: f64, rc: [[f64; N]; 5]) -> Self {
        Self {
            t0,
            h,
            poly: Poly::Quartic(rc),
        }
    }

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
    // A stop the step lands on anyway keeps the step's own h: t_stop − t
    // may differ from it in the last bit, and a run to the end of an
    // earlier run's step (a link's horizon) must take that very step.
    if t + h == t_stop {
        return Ok((h, true));
    }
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
    std::array::from_fn(|i| {
        // A compare and select, not f64::max: wasm lowers that to a call to
        // fmax for its NaN rule (a NaN state fails the step's error test
        // either way).
        let (x, y) = (a[i].abs(), b[i].abs());
        opts.atol + opts.rtol * if x < y { y } else { x }
    })
}

/// The root-mean-square of v/w.
pub(crate) fn norm<const N: usize>(v: &[f64; N], w: &[f64; N]) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let r = v[i] / w[i];
        s += r * r;
    }
    // Not libm's: a square root is correctly rounded on every IEEE 754
    // target (so native and wasm agree to the bit), and std's is one
    // instruction on both, where libm's is a software routine in wasm.
    (s / N as f64).sqrt()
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
