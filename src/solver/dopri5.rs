//! Dormand–Prince 5(4) with FSAL, PI step-size control and 4th-order dense
//! output — after Hairer, Nørsett & Wanner's DOPRI5. Generic over the state
//! size; no allocation per step.

use super::kit::{
    axpy, initial_step, norm, trial_step, weights, Dense, Options, SolveError, Stats, Step,
};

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
/// An error at or below this gives the largest increase, FAC_MAX, for any
/// facold in [1e-4, 1]: err^EXPO1 / facold^BETA / SAFETY ≤ 1/FAC_MAX holds
/// up to err ≈ 8.1e-8 (facold^BETA ≥ 1e-4^0.04 = 0.69), so 1e-8 keeps a
/// wide margin over the powers' rounding.
const SATURATED: f64 = 1e-8;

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
    /// The furthest end of any step tried, accepted or rejected.
    reach: f64,
    facold: f64,
    /// Step and evaluation counters since creation (the CLI's report and the
    /// benchmark read them).
    pub stats: Stats,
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
            reach: t0,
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

    /// The furthest instant any step tried so far ended at, rejected ones
    /// included (a rejected trial, or an accepted step cut short at an
    /// event, looked past [`Self::t`]). A stop placed after it changes no
    /// step taken so far: the same steps are taken whether it was known
    /// from the start or only from now on (`Simulation::next_edit_time`).
    pub fn reach(&self) -> f64 {
        self.reach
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
            // A compare, not f64::max (a call to fmax in wasm).
            if t1 > self.reach {
                self.reach = t1;
            }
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
            if err <= 1.0 {
                // Below SATURATED the factor is clamped to 1/FAC_MAX whatever
                // facold is (the most accurate steps, such as a sampled
                // controller's short ones): its two powers are skipped.
                let fac = if err <= SATURATED {
                    1.0 / FAC_MAX
                } else {
                    let fac = libm::pow(err, EXPO1) / libm::pow(self.facold, BETA);
                    (fac / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN)
                };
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
                    dense: Dense::quartic(t, h, rc),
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
            self.h = h / (libm::pow(err, EXPO1) / SAFETY).min(1.0 / FAC_MIN);
        }
    }
}
