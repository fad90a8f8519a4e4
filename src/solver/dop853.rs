//! Dormand–Prince 8(5,3) with FSAL, Hairer's step-size control and the
//! 7th-order dense output — after Hairer, Nørsett & Wanner's DOP853
//! (*Solving ODEs I*, 2nd ed., §II.5 and §II.10; the code `dop853.f`).
//!
//! For tight tolerances: 12 stages per step (11 new evaluations, the 12th
//! reused as the next step's first) plus 3 for the dense output, against
//! DOPRI5's 6, but the 8th-order steps are long enough to win below about
//! rtol 1e-10. Same shape as [`super::dopri5::Dopri5`]: the same
//! [`Options`], [`Step`] and [`Dense`] (so event location, grid rows and
//! metrics work unchanged); no allocation per step; all powers through
//! `libm` and no fused multiply-add, so the step sequence is identical on
//! every target.

// The coefficients are dop853.f's, digit for digit, so that they can be
// checked against it; the compiler rounds each to the nearest f64.
#![allow(clippy::excessive_precision)]

use super::kit::{
    axpy, initial_step, trial_step, weights, Dense, Options, SolveError, Stats, Step,
};

// Nodes (stages 12 and 13 sit at c = 1).
const C2: f64 = 0.526001519587677318785587544488e-01;
const C3: f64 = 0.789002279381515978178381316732e-01;
const C4: f64 = 0.118350341907227396726757197510e+00;
const C5: f64 = 0.281649658092772603273242802490e+00;
const C6: f64 = 0.333333333333333333333333333333e+00;
const C7: f64 = 0.25e+00;
const C8: f64 = 0.307692307692307692307692307692e+00;
const C9: f64 = 0.651282051282051282051282051282e+00;
const C10: f64 = 0.6e+00;
const C11: f64 = 0.857142857142857142857142857142e+00;
const C14: f64 = 0.1e+00;
const C15: f64 = 0.2e+00;
const C16: f64 = 0.777777777777777777777777777778e+00;

// 8th-order weights.
const B1: f64 = 5.42937341165687622380535766363e-2;
const B6: f64 = 4.45031289275240888144113950566e0;
const B7: f64 = 1.89151789931450038304281599044e0;
const B8: f64 = -5.8012039600105847814672114227e0;
const B9: f64 = 3.1116436695781989440891606237e-1;
const B10: f64 = -1.52160949662516078556178806805e-1;
const B11: f64 = 2.01365400804030348374776537501e-1;
const B12: f64 = 4.47106157277725905176885569043e-2;

// The 3rd-order weights subtracted from the 8th: the 3rd-order estimate.
const BHH1: f64 = 0.244094488188976377952755905512e+00;
const BHH2: f64 = 0.733846688281611857341361741547e+00;
const BHH3: f64 = 0.220588235294117647058823529412e-01;

// 8th minus 5th-order weights: the 5th-order estimate.
const ER1: f64 = 0.1312004499419488073250102996e-01;
const ER6: f64 = -0.1225156446376204440720569753e+01;
const ER7: f64 = -0.4957589496572501915214079952e+00;
const ER8: f64 = 0.1664377182454986536961530415e+01;
const ER9: f64 = -0.3503288487499736816886487290e+00;
const ER10: f64 = 0.3341791187130174790297318841e+00;
const ER11: f64 = 0.8192320648511571246570742613e-01;
const ER12: f64 = -0.2235530786388629525884427845e-01;

// The Runge–Kutta matrix, stages 2 to 12.
const A21: f64 = 5.26001519587677318785587544488e-2;
const A31: f64 = 1.97250569845378994544595329183e-2;
const A32: f64 = 5.91751709536136983633785987549e-2;
const A41: f64 = 2.95875854768068491816892993775e-2;
const A43: f64 = 8.87627564304205475450678981324e-2;
const A51: f64 = 2.41365134159266685502369798665e-1;
const A53: f64 = -8.84549479328286085344864962717e-1;
const A54: f64 = 9.24834003261792003115737966543e-1;
const A61: f64 = 3.7037037037037037037037037037e-2;
const A64: f64 = 1.70828608729473871279604482173e-1;
const A65: f64 = 1.25467687566822425016691814123e-1;
const A71: f64 = 3.7109375e-2;
const A74: f64 = 1.70252211019544039314978060272e-1;
const A75: f64 = 6.02165389804559606850219397283e-2;
const A76: f64 = -1.7578125e-2;
const A81: f64 = 3.70920001185047927108779319836e-2;
const A84: f64 = 1.70383925712239993810214054705e-1;
const A85: f64 = 1.07262030446373284651809199168e-1;
const A86: f64 = -1.53194377486244017527936158236e-2;
const A87: f64 = 8.27378916381402288758473766002e-3;
const A91: f64 = 6.24110958716075717114429577812e-1;
const A94: f64 = -3.36089262944694129406857109825e0;
const A95: f64 = -8.68219346841726006818189891453e-1;
const A96: f64 = 2.75920996994467083049415600797e1;
const A97: f64 = 2.01540675504778934086186788979e1;
const A98: f64 = -4.34898841810699588477366255144e1;
const A101: f64 = 4.77662536438264365890433908527e-1;
const A104: f64 = -2.48811461997166764192642586468e0;
const A105: f64 = -5.90290826836842996371446475743e-1;
const A106: f64 = 2.12300514481811942347288949897e1;
const A107: f64 = 1.52792336328824235832596922938e1;
const A108: f64 = -3.32882109689848629194453265587e1;
const A109: f64 = -2.03312017085086261358222928593e-2;
const A111: f64 = -9.3714243008598732571704021658e-1;
const A114: f64 = 5.18637242884406370830023853209e0;
const A115: f64 = 1.09143734899672957818500254654e0;
const A116: f64 = -8.14978701074692612513997267357e0;
const A117: f64 = -1.85200656599969598641566180701e1;
const A118: f64 = 2.27394870993505042818970056734e1;
const A119: f64 = 2.49360555267965238987089396762e0;
const A1110: f64 = -3.0467644718982195003823669022e0;
const A121: f64 = 2.27331014751653820792359768449e0;
const A124: f64 = -1.05344954667372501984066689879e1;
const A125: f64 = -2.00087205822486249909675718444e0;
const A126: f64 = -1.79589318631187989172765950534e1;
const A127: f64 = 2.79488845294199600508499808837e1;
const A128: f64 = -2.85899827713502369474065508674e0;
const A129: f64 = -8.87285693353062954433549289258e0;
const A1210: f64 = 1.23605671757943030647266201528e1;
const A1211: f64 = 6.43392746015763530355970484046e-1;

// The three extra stages of the dense output (stage 13 is f at the new point).
const A141: f64 = 5.61675022830479523392909219681e-2;
const A147: f64 = 2.53500210216624811088794765333e-1;
const A148: f64 = -2.46239037470802489917441475441e-1;
const A149: f64 = -1.24191423263816360469010140626e-1;
const A1410: f64 = 1.5329179827876569731206322685e-1;
const A1411: f64 = 8.20105229563468988491666602057e-3;
const A1412: f64 = 7.56789766054569976138603589584e-3;
const A1413: f64 = -8.298e-3;
const A151: f64 = 3.18346481635021405060768473261e-2;
const A156: f64 = 2.83009096723667755288322961402e-2;
const A157: f64 = 5.35419883074385676223797384372e-2;
const A158: f64 = -5.49237485713909884646569340306e-2;
const A1511: f64 = -1.08347328697249322858509316994e-4;
const A1512: f64 = 3.82571090835658412954920192323e-4;
const A1513: f64 = -3.40465008687404560802977114492e-4;
const A1514: f64 = 1.41312443674632500278074618366e-1;
const A161: f64 = -4.28896301583791923408573538692e-1;
const A166: f64 = -4.69762141536116384314449447206e0;
const A167: f64 = 7.68342119606259904184240953878e0;
const A168: f64 = 4.06898981839711007970213554331e0;
const A169: f64 = 3.56727187455281109270669543021e-1;
const A1613: f64 = -1.39902416515901462129418009734e-3;
const A1614: f64 = 2.9475147891527723389556272149e0;
const A1615: f64 = -9.15095847217987001081870187138e0;

// Dense output: rows 4 to 7 of the interpolant, over stages 1, 6–16.
const D41: f64 = -0.84289382761090128651353491142e+01;
const D46: f64 = 0.56671495351937776962531783590e+00;
const D47: f64 = -0.30689499459498916912797304727e+01;
const D48: f64 = 0.23846676565120698287728149680e+01;
const D49: f64 = 0.21170345824450282767155149946e+01;
const D410: f64 = -0.87139158377797299206789907490e+00;
const D411: f64 = 0.22404374302607882758541771650e+01;
const D412: f64 = 0.63157877876946881815570249290e+00;
const D413: f64 = -0.88990336451333310820698117400e-01;
const D414: f64 = 0.18148505520854727256656404962e+02;
const D415: f64 = -0.91946323924783554000451984436e+01;
const D416: f64 = -0.44360363875948939664310572000e+01;
const D51: f64 = 0.10427508642579134603413151009e+02;
const D56: f64 = 0.24228349177525818288430175319e+03;
const D57: f64 = 0.16520045171727028198505394887e+03;
const D58: f64 = -0.37454675472269020279518312152e+03;
const D59: f64 = -0.22113666853125306036270938578e+02;
const D510: f64 = 0.77334326684722638389603898808e+01;
const D511: f64 = -0.30674084731089398182061213626e+02;
const D512: f64 = -0.93321305264302278729567221706e+01;
const D513: f64 = 0.15697238121770843886131091075e+02;
const D514: f64 = -0.31139403219565177677282850411e+02;
const D515: f64 = -0.93529243588444783865713862664e+01;
const D516: f64 = 0.35816841486394083752465898540e+02;
const D61: f64 = 0.19985053242002433820987653617e+02;
const D66: f64 = -0.38703730874935176555105901742e+03;
const D67: f64 = -0.18917813819516756882830838328e+03;
const D68: f64 = 0.52780815920542364900561016686e+03;
const D69: f64 = -0.11573902539959630126141871134e+02;
const D610: f64 = 0.68812326946963000169666922661e+01;
const D611: f64 = -0.10006050966910838403183860980e+01;
const D612: f64 = 0.77771377980534432092869265740e+00;
const D613: f64 = -0.27782057523535084065932004339e+01;
const D614: f64 = -0.60196695231264120758267380846e+02;
const D615: f64 = 0.84320405506677161018159903784e+02;
const D616: f64 = 0.11992291136182789328035130030e+02;
const D71: f64 = -0.25693933462703749003312586129e+02;
const D76: f64 = -0.15418974869023643374053993627e+03;
const D77: f64 = -0.23152937917604549567536039109e+03;
const D78: f64 = 0.35763911791061412378285349910e+03;
const D79: f64 = 0.93405324183624310003907691704e+02;
const D710: f64 = -0.37458323136451633156875139351e+02;
const D711: f64 = 0.10409964950896230045147246184e+03;
const D712: f64 = 0.29840293426660503123344363579e+02;
const D713: f64 = -0.43533456590011143754432175058e+02;
const D714: f64 = 0.96324553959188282948394950600e+02;
const D715: f64 = -0.39177261675615439165231486172e+02;
const D716: f64 = -0.14972683625798562581422125276e+03;

// Step-size controller: dop853.f's defaults. Its β defaults to 0 (no Lund
// stabilisation, unlike DOPRI5's 0.04), so the factor is err^(1/8) alone.
const SAFETY: f64 = 0.9;
const EXPO: f64 = 1.0 / 8.0;
/// FAC1: the largest decrease per step, h_new ≥ 0.333·h.
const FAC1: f64 = 0.333;
/// FAC2: the largest increase per step, h_new ≤ 6·h.
const FAC2: f64 = 6.0;
/// An error at or below this gives the largest increase, FAC2:
/// err^(1/8) / SAFETY ≤ 1/FAC2 up to err = 0.15^8 ≈ 2.6e-7; 1e-7 keeps a
/// margin over the power's rounding.
const SATURATED: f64 = 1e-7;

/// The solver's running state.
#[derive(Clone, Debug)]
pub struct Dop853<const N: usize> {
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
    /// Step and evaluation counters since creation (the CLI's report and the
    /// benchmark read them).
    pub stats: Stats,
}

impl<const N: usize> Dop853<N> {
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
                self.h = initial_step(
                    f,
                    self.t,
                    &self.y,
                    &self.k1,
                    &self.opts,
                    EXPO,
                    &mut self.stats,
                );
            }
        }
        let mut rejected = false;
        loop {
            let (h, last) = trial_step(&self.opts, &self.stats, self.t, self.h, t_stop)?;
            let (t, y, k1) = (self.t, &self.y, &self.k1);
            let t1 = if last { t_stop } else { t + h };
            // A compare, not f64::max (a call to fmax in wasm).
            if t1 > self.reach {
                self.reach = t1;
            }
            let k = stages(f, t, t1, y, k1, h);
            self.stats.evaluations += 11;
            let (y1, err) = solution(&self.opts, y, h, &k);
            if !err.is_finite() {
                // A stage left the domain (overflow, NaN): shrink and retry.
                self.stats.rejected += 1;
                rejected = true;
                self.h = h * FAC1;
                if self.h < self.opts.h_min {
                    return Err(SolveError::NonFinite { t: self.t });
                }
                continue;
            }
            if err <= 1.0 {
                // h_new/h within [FAC1, FAC2]; at or below SATURATED the
                // factor is clamped to 1/FAC2 and the power is skipped.
                let fac = if err <= SATURATED {
                    1.0 / FAC2
                } else {
                    (libm::pow(err, EXPO) / SAFETY).clamp(1.0 / FAC2, 1.0 / FAC1)
                };
                let mut h_new = h / fac;
                if rejected {
                    h_new = h_new.min(h);
                }
                // Stage 13, f at the new point: the next step's first stage.
                let k13 = f(t1, &y1);
                let rc = dense(f, t, h, y, &y1, &k, &k13);
                self.stats.evaluations += 4;
                let step = Step {
                    t0: t,
                    y0: *y,
                    t1,
                    y1,
                    dense: Dense::septic(t, h, rc),
                };
                self.stats.accepted += 1;
                self.t = t1;
                self.y = y1;
                self.k1 = k13;
                // A step shortened to land on t_stop says nothing about the
                // next one: keep the larger of the two proposals.
                self.h = if last { h_new.max(self.h) } else { h_new };
                return Ok(step);
            }
            self.stats.rejected += 1;
            rejected = true;
            self.h = h / (libm::pow(err, EXPO) / SAFETY).min(1.0 / FAC1);
        }
    }
}

/// Stages 2 to 12 of a step of `h` from (t, y), whose first stage is
/// `k1`; stage 12 sits at `t1` (the step's end). All twelve, in order.
fn stages<const N: usize, F: FnMut(f64, &[f64; N]) -> [f64; N]>(
    f: &mut F,
    t: f64,
    t1: f64,
    y: &[f64; N],
    k1: &[f64; N],
    h: f64,
) -> [[f64; N]; 12] {
    let k2 = f(t + C2 * h, &axpy(y, h, &[(A21, k1)]));
    let k3 = f(t + C3 * h, &axpy(y, h, &[(A31, k1), (A32, &k2)]));
    let k4 = f(t + C4 * h, &axpy(y, h, &[(A41, k1), (A43, &k3)]));
    let k5 = f(
        t + C5 * h,
        &axpy(y, h, &[(A51, k1), (A53, &k3), (A54, &k4)]),
    );
    let k6 = f(
        t + C6 * h,
        &axpy(y, h, &[(A61, k1), (A64, &k4), (A65, &k5)]),
    );
    let k7 = f(
        t + C7 * h,
        &axpy(y, h, &[(A71, k1), (A74, &k4), (A75, &k5), (A76, &k6)]),
    );
    let k8 = f(
        t + C8 * h,
        &axpy(
            y,
            h,
            &[(A81, k1), (A84, &k4), (A85, &k5), (A86, &k6), (A87, &k7)],
        ),
    );
    let k9 = f(
        t + C9 * h,
        &axpy(
            y,
            h,
            &[
                (A91, k1),
                (A94, &k4),
                (A95, &k5),
                (A96, &k6),
                (A97, &k7),
                (A98, &k8),
            ],
        ),
    );
    let k10 = f(
        t + C10 * h,
        &axpy(
            y,
            h,
            &[
                (A101, k1),
                (A104, &k4),
                (A105, &k5),
                (A106, &k6),
                (A107, &k7),
                (A108, &k8),
                (A109, &k9),
            ],
        ),
    );
    let k11 = f(
        t + C11 * h,
        &axpy(
            y,
            h,
            &[
                (A111, k1),
                (A114, &k4),
                (A115, &k5),
                (A116, &k6),
                (A117, &k7),
                (A118, &k8),
                (A119, &k9),
                (A1110, &k10),
            ],
        ),
    );
    let k12 = f(
        t1,
        &axpy(
            y,
            h,
            &[
                (A121, k1),
                (A124, &k4),
                (A125, &k5),
                (A126, &k6),
                (A127, &k7),
                (A128, &k8),
                (A129, &k9),
                (A1210, &k10),
                (A1211, &k11),
            ],
        ),
    );
    [*k1, k2, k3, k4, k5, k6, k7, k8, k9, k10, k11, k12]
}

/// The 8th-order solution y + h·Σ bᵢkᵢ and its error norm (Hairer's
/// combined 5th/3rd-order estimate).
fn solution<const N: usize>(
    opts: &Options,
    y: &[f64; N],
    h: f64,
    k: &[[f64; N]; 12],
) -> ([f64; N], f64) {
    let [k1, _, _, _, _, k6, k7, k8, k9, k10, k11, k12] = k;
    let bk: [f64; N] = std::array::from_fn(|i| {
        B1 * k1[i]
            + B6 * k6[i]
            + B7 * k7[i]
            + B8 * k8[i]
            + B9 * k9[i]
            + B10 * k10[i]
            + B11 * k11[i]
            + B12 * k12[i]
    });
    let y1: [f64; N] = std::array::from_fn(|i| y[i] + h * bk[i]);
    // Hairer's combined estimate: err5²/√(err5² + 0.01·err3²) ~ h⁸.
    let sk = weights(opts, y, &y1);
    let (mut err5, mut err3) = (0.0, 0.0);
    for i in 0..N {
        let e3 = (bk[i] - BHH1 * k1[i] - BHH2 * k9[i] - BHH3 * k12[i]) / sk[i];
        let e5 = (ER1 * k1[i]
            + ER6 * k6[i]
            + ER7 * k7[i]
            + ER8 * k8[i]
            + ER9 * k9[i]
            + ER10 * k10[i]
            + ER11 * k11[i]
            + ER12 * k12[i])
            / sk[i];
        err3 += e3 * e3;
        err5 += e5 * e5;
    }
    let mut deno = err5 + 0.01 * err3;
    if deno <= 0.0 {
        deno = 1.0;
    }
    // std's sqrt, as in `kit::norm`: correctly rounded on every target.
    let err = h.abs() * err5 * (1.0 / (N as f64 * deno)).sqrt();
    (y1, err)
}

/// The dense output's eight coefficient rows: stages 14 to 16 evaluated
/// here, beside the step's twelve and `k13` = f at its end.
fn dense<const N: usize, F: FnMut(f64, &[f64; N]) -> [f64; N]>(
    f: &mut F,
    t: f64,
    h: f64,
    y: &[f64; N],
    y1: &[f64; N],
    k: &[[f64; N]; 12],
    k13: &[f64; N],
) -> [[f64; N]; 8] {
    let [k1, _, _, _, _, k6, k7, k8, k9, k10, k11, k12] = k;
    let k14 = f(
        t + C14 * h,
        &axpy(
            y,
            h,
            &[
                (A141, k1),
                (A147, k7),
                (A148, k8),
                (A149, k9),
                (A1410, k10),
                (A1411, k11),
                (A1412, k12),
                (A1413, k13),
            ],
        ),
    );
    let k15 = f(
        t + C15 * h,
        &axpy(
            y,
            h,
            &[
                (A151, k1),
                (A156, k6),
                (A157, k7),
                (A158, k8),
                (A1511, k11),
                (A1512, k12),
                (A1513, k13),
                (A1514, &k14),
            ],
        ),
    );
    let k16 = f(
        t + C16 * h,
        &axpy(
            y,
            h,
            &[
                (A161, k1),
                (A166, k6),
                (A167, k7),
                (A168, k8),
                (A169, k9),
                (A1613, k13),
                (A1614, &k14),
                (A1615, &k15),
            ],
        ),
    );
    rows(h, y, y1, k, [k13, &k14, &k15, &k16])
}

/// Hairer's CONTD8 rows from the step's sixteen stages.
fn rows<const N: usize>(
    h: f64,
    y: &[f64; N],
    y1: &[f64; N],
    k: &[[f64; N]; 12],
    [k13, k14, k15, k16]: [&[f64; N]; 4],
) -> [[f64; N]; 8] {
    let [k1, _, _, _, _, k6, k7, k8, k9, k10, k11, k12] = k;
    let mut rc = [[0.0; N]; 8];
    for i in 0..N {
        let dy = y1[i] - y[i];
        let bspl = h * k1[i] - dy;
        rc[0][i] = y[i];
        rc[1][i] = dy;
        rc[2][i] = bspl;
        rc[3][i] = dy - h * k13[i] - bspl;
        rc[4][i] = h
            * (D41 * k1[i]
                + D46 * k6[i]
                + D47 * k7[i]
                + D48 * k8[i]
                + D49 * k9[i]
                + D410 * k10[i]
                + D411 * k11[i]
                + D412 * k12[i]
                + D413 * k13[i]
                + D414 * k14[i]
                + D415 * k15[i]
                + D416 * k16[i]);
        rc[5][i] = h
            * (D51 * k1[i]
                + D56 * k6[i]
                + D57 * k7[i]
                + D58 * k8[i]
                + D59 * k9[i]
                + D510 * k10[i]
                + D511 * k11[i]
                + D512 * k12[i]
                + D513 * k13[i]
                + D514 * k14[i]
                + D515 * k15[i]
                + D516 * k16[i]);
        rc[6][i] = h
            * (D61 * k1[i]
                + D66 * k6[i]
                + D67 * k7[i]
                + D68 * k8[i]
                + D69 * k9[i]
                + D610 * k10[i]
                + D611 * k11[i]
                + D612 * k12[i]
                + D613 * k13[i]
                + D614 * k14[i]
                + D615 * k15[i]
                + D616 * k16[i]);
        rc[7][i] = h
            * (D71 * k1[i]
                + D76 * k6[i]
                + D77 * k7[i]
                + D78 * k8[i]
                + D79 * k9[i]
                + D710 * k10[i]
                + D711 * k11[i]
                + D712 * k12[i]
                + D713 * k13[i]
                + D714 * k14[i]
                + D715 * k15[i]
                + D716 * k16[i]);
    }
    rc
}
