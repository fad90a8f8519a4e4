//! What the optimal method's unit tests share: the paper's model and
//! gains as a planning problem, and a start a plan is quick from.

use super::problem::{Problem, X};
use crate::control::{Gains, Lqr};
use crate::model::{energy, Params, State};

/// The paper's model, gains and LQR under `limits` and `rail`.
pub fn problem(limits: [Option<f64>; 2], rail: Option<f64>) -> Problem {
    let (params, gains) = (Params::paper(), Gains::default());
    let lqr = Lqr::design(&params, &gains.lqr).expect("the paper's LQR");
    Problem::new(params, gains, limits, rail, lqr)
}

/// Link 1 at rest at the top, link 2 0.2 rad off it and rising with 1 %
/// more than E2T: outside the catch test, and the paper's method catches
/// after a few knots (a swing-up in miniature).
pub fn rising(p: &Problem) -> X {
    rising_from(p, -0.2)
}

/// Link 1 at rest at the top, link 2 `th2` off it and rising with 1 %
/// more than E2T.
pub fn rising_from(p: &Problem, th2: f64) -> X {
    let mut s = State::upright();
    s.th2 = th2;
    let spare = 1.01 * p.e2t - energy::e2(&p.params, &s);
    let pr = &p.params;
    s.th2d = (2.0 * spare / (pr.i2 + pr.m2 * pr.d2 * pr.d2)).sqrt();
    s.to_array()
}
