//! A constant-gain state observer for an encoder rig (docs/rig.md §4):
//! between samples the estimate is stepped on the controller's model with
//! the inputs it sent (in flight through the believed delay and lag, as
//! the predictor steps them), then corrected towards the encoders'
//! positions by the steady-state Kalman gain of the model linearised about
//! the upright, sampled at the control rate, for process noise of σ (on
//! the accelerations) and the encoders' quantisation (one count²/12). The
//! controller then runs on the estimate instead of differenced counts.
//!
//! The steady-state error covariances that gain comes with are kept
//! ([`Estimator::covariance`], [`Estimator::prior_covariance`]): on the
//! linear plant with the noise the gain assumes, the estimate's error after
//! a correction has the covariance P⁺ (tests/rig_covariance.rs).

use nalgebra::{DMatrix, DVector, SMatrix};

use super::ekf::Extended;
use super::lqr::{dare, zoh};
use super::predict::{propagate, transition_jacobian};
use super::sampling::{Rig, Sampler};
use super::Law;
use crate::model::{linear, Params, State};

/// The observer's running state.
#[derive(Clone, Debug)]
pub struct Estimator {
    params: Params,
    /// The commands sent, in flight with the believed delay and lag.
    actuators: Sampler,
    /// Steady-state gain, 6 states × 3 positions.
    gain: [[f64; 3]; 6],
    /// Steady-state error covariance before a correction, P⁻ (the dual
    /// Riccati equation's solution).
    prior: [[f64; 6]; 6],
    /// Steady-state error covariance after a correction, P⁺ = (I − LC) P⁻.
    posterior: [[f64; 6]; 6],
    /// The extended filter, if on: the covariance stepped with the model
    /// and the encoders' readings used for what they say.
    extended: Option<Extended>,
    /// The estimate at `at`, after the first sample.
    estimate: Option<(f64, State)>,
}

impl Estimator {
    /// The observer on `params` for a rig sampled every `period` s whose
    /// encoders read on grids of `resolution` (m, rad, rad; 0: exact),
    /// believed delay and lag (s), and process noise of σ `sigma` on the
    /// accelerations; an extended filter if `extended` (its covariance
    /// starts from the encoders' cells and unknown velocities). `None` if
    /// the Riccati equation has no solution.
    pub fn new(
        params: Params,
        period: f64,
        resolution: [f64; 3],
        delay: f64,
        lag: f64,
        sigma: f64,
        extended: bool,
    ) -> Option<Self> {
        let lin = linear::upright(&params)?;
        let (ad, _) = zoh(&lin.a, &lin.b, period);
        let a = DMatrix::from_fn(6, 6, |i, j| ad[(j, i)]); // Aᵀ: the dual problem
        let c = DMatrix::from_fn(6, 3, |i, j| if i == 2 * j { 1.0 } else { 0.0 }); // Cᵀ

        // Process noise: white accelerations of spectral density σ² on each
        // coordinate, integrated over a sample onto its position and velocity.
        let mut q = DMatrix::<f64>::zeros(6, 6);
        let t = period;
        for k in 0..3 {
            let (p, v) = (2 * k, 2 * k + 1);
            q[(p, p)] = sigma * sigma * t * t * t / 3.0;
            q[(p, v)] = sigma * sigma * t * t / 2.0;
            q[(v, p)] = q[(p, v)];
            q[(v, v)] = sigma * sigma * t;
        }
        let r = DMatrix::from_diagonal(&DVector::from_iterator(
            3,
            resolution.iter().map(|res| (res * res / 12.0).max(1e-16)),
        ));
        let p = dare(&a, &c, &q, &r)?;
        let ct = c.transpose();
        let l = &p * &c * (&ct * &p * &c + &r).try_inverse()?;
        if !l.iter().all(|v| v.is_finite()) {
            return None;
        }
        // P⁺ = (I − LC) P⁻, symmetrised (it is symmetric at the optimal gain).
        let post = (DMatrix::<f64>::identity(6, 6) - &l * &ct) * &p;
        let sym = |m: &DMatrix<f64>| -> [[f64; 6]; 6] {
            std::array::from_fn(|i| std::array::from_fn(|j| 0.5 * (m[(i, j)] + m[(j, i)])))
        };
        Some(Self {
            params,
            actuators: Sampler::new(Rig {
                period,
                delay,
                lag,
                encoders: None,
            }),
            gain: std::array::from_fn(|i| std::array::from_fn(|j| l[(i, j)])),
            prior: sym(&p),
            posterior: sym(&post),
            extended: extended
                .then(|| Extended::new(SMatrix::from_fn(|i, j| q[(i, j)]), resolution, period)),
            estimate: None,
        })
    }

    /// The estimate after the encoders read `y` (x, θ1, θ2) at `t`.
    pub fn update(&mut self, t: f64, y: [f64; 3]) -> State {
        let prior = match self.estimate {
            None => State::from_array([y[0], 0.0, y[1], 0.0, y[2], 0.0]),
            Some((at, s)) => {
                if let Some(ext) = &mut self.extended {
                    self.actuators.apply_due(at);
                    ext.predict(&transition_jacobian(
                        &self.params,
                        &self.actuators,
                        at,
                        t - at,
                        &s,
                    ));
                }
                propagate(&self.params, &mut self.actuators, at, t, &s)
            }
        };
        if let Some(ext) = &mut self.extended {
            let s = ext.correct(&prior, y);
            self.estimate = Some((t, s));
            return s;
        }
        let mut s = prior.to_array();
        let innovation = [y[0] - s[0], y[1] - s[2], y[2] - s[4]];
        for (i, row) in self.gain.iter().enumerate() {
            s[i] += row.iter().zip(innovation).map(|(l, v)| l * v).sum::<f64>();
        }
        let s = State::from_array(s);
        self.estimate = Some((t, s));
        s
    }

    /// Records the command sent at `t` (after the actuators' limits).
    pub fn sent(&mut self, t: f64, u: [f64; 2]) {
        self.actuators.command(t, u, Law::NONE);
        self.actuators.apply_due(t);
    }

    /// The last estimate and its time.
    pub fn estimate(&self) -> Option<(f64, State)> {
        self.estimate
    }

    /// The estimate of the state at `t`: the last estimate, stepped on the
    /// model with the inputs in flight to `t` if `t` is later (as the next
    /// sample's prediction steps it); the last estimate itself at or before
    /// its time. `None` before the first sample. Leaves the observer as it is.
    pub fn estimate_at(&self, t: f64) -> Option<State> {
        let (at, s) = self.estimate?;
        if t <= at {
            return Some(s);
        }
        let mut actuators = self.actuators.clone();
        Some(propagate(&self.params, &mut actuators, at, t, &s))
    }

    /// The covariance of the estimate's error just after a correction:
    /// the extended filter's own P now; else the steady state's
    /// P⁺ = (I − LC) P⁻, over [x, ẋ, θ1, θ̇1, θ2, θ̇2] (m, m/s, rad, rad/s),
    /// what the error's covariance is on the upright linearisation when the
    /// process and measurement noise are as the gain assumes.
    pub fn covariance(&self) -> [[f64; 6]; 6] {
        self.extended
            .as_ref()
            .map_or(self.posterior, Extended::covariance)
    }

    /// The steady-state covariance of the prediction's error, just before
    /// a correction: P⁻, the dual discrete Riccati equation's solution.
    pub fn prior_covariance(&self) -> [[f64; 6]; 6] {
        self.prior
    }

    /// The steady-state gain L (6 states × the 3 encoder positions).
    pub fn gain(&self) -> [[f64; 3]; 6] {
        self.gain
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn the_gain_and_covariances_solve_the_filters_riccati_equation() {
        // L = P⁻Cᵀ(CP⁻Cᵀ + R)⁻¹, P⁺ = (I − LC)P⁻ and P⁻ = A P⁺ Aᵀ + Q on
        // the upright's zero-order hold, with R the cells' q²/12 and Q white
        // accelerations of σ² integrated over a sample.
        let p = Params::paper();
        let (t, res, sigma) = (1e-3, [1e-4, 2e-3, 3e-3], 5.0);
        let e = Estimator::new(p, t, res, 0.0, 0.0, sigma, false).unwrap();
        let m6 = |m: [[f64; 6]; 6]| DMatrix::from_fn(6, 6, |i, j| m[i][j]);
        let (prior, post) = (m6(e.prior_covariance()), m6(e.covariance()));
        let l = DMatrix::from_fn(6, 3, |i, j| e.gain()[i][j]);
        let c = DMatrix::from_fn(3, 6, |i, j| if j == 2 * i { 1.0 } else { 0.0 });
        let r = DMatrix::from_fn(
            3,
            3,
            |i, j| if i == j { res[i] * res[i] / 12.0 } else { 0.0 },
        );
        let want_l =
            &prior * c.transpose() * (&c * &prior * c.transpose() + &r).try_inverse().unwrap();
        assert!((&l - &want_l).abs().max() <= 1e-9 * want_l.abs().max(), "L");
        let want_post = (DMatrix::<f64>::identity(6, 6) - &l * &c) * &prior;
        assert!(
            (&post - &want_post).abs().max() <= 1e-9 * prior.abs().max(),
            "P⁺"
        );
        let lin = linear::upright(&p).unwrap();
        let (ad, _) = zoh(&lin.a, &lin.b, t);
        let a = DMatrix::from_fn(6, 6, |i, j| ad[(i, j)]);
        let s2 = sigma * sigma;
        let q = DMatrix::from_fn(6, 6, |i, j| match (i / 2 == j / 2, i % 2, j % 2) {
            (false, _, _) => 0.0,
            (true, 0, 0) => s2 * t * t * t / 3.0,
            (true, 1, 1) => s2 * t,
            _ => s2 * t * t / 2.0,
        });
        let next = &a * &post * a.transpose() + q;
        assert!(
            (&next - &prior).abs().max() <= 1e-8 * prior.abs().max(),
            "P⁻ = A P⁺ Aᵀ + Q"
        );
    }

    #[test]
    fn the_estimate_at_a_later_time_is_stepped_on_the_model_and_at_or_before_it_kept() {
        let p = Params::paper();
        let mut e = Estimator::new(p, 1e-3, [0.0; 3], 0.0, 0.0, 5.0, false).unwrap();
        assert!(e.estimate_at(0.0).is_none(), "before the first sample");
        e.update(0.0, [0.0, FRAC_PI_2 + 0.1, -0.1]);
        let s = e.update(1e-3, [0.001, FRAC_PI_2 + 0.102, -0.1]);
        assert_eq!(e.estimate(), Some((1e-3, s)));
        assert_eq!(e.estimate_at(1e-3), Some(s));
        assert_eq!(e.estimate_at(0.5e-3), Some(s), "before its time: kept");
        let later = e.estimate_at(3e-3).unwrap();
        let mut actuators = e.actuators.clone();
        let want = propagate(&p, &mut actuators, 1e-3, 3e-3, &s);
        assert_eq!(later, want);
        assert!((later.x - s.x).abs() > 1e-6, "moving: {later:?}");
    }
}
