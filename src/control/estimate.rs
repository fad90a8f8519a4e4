//! A constant-gain state observer for an encoder rig (docs/rig.md §4):
//! between samples the estimate is stepped on the controller's model with
//! the inputs it sent (in flight through the believed delay and lag, as
//! the predictor steps them), then corrected towards the encoders'
//! positions by the steady-state Kalman gain of the model linearised about
//! the upright, sampled at the control rate, for process noise of σ (on
//! the accelerations) and the encoders' quantisation (one count²/12). The
//! controller then runs on the estimate instead of differenced counts.

use nalgebra::{DMatrix, DVector};

use super::lqr::{dare, zoh};
use super::predict::propagate;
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
    /// The estimate at `at`, after the first sample.
    estimate: Option<(f64, State)>,
}

impl Estimator {
    /// The observer on `params` for a rig sampled every `period` s whose
    /// encoders read on grids of `resolution` (m, rad, rad; 0: exact),
    /// believed delay and lag (s), and process noise of σ `sigma` on the
    /// accelerations. `None` if the Riccati equation has no solution.
    pub fn new(
        params: Params,
        period: f64,
        resolution: [f64; 3],
        delay: f64,
        lag: f64,
        sigma: f64,
    ) -> Option<Self> {
        let lin = linear::upright(&params)?;
        let (ad, _) = zoh(&lin.a, &lin.b, period);
        let a = DMatrix::from_fn(6, 6, |i, j| ad[(j, i)]); // Aᵀ: the dual problem
        let c = DMatrix::from_fn(6, 3, |i, j| if i == 2 * j { 1.0 } else { 0.0 }); // Cᵀ
                                                                                   // Process noise: white accelerations of σ² over a sample, on the
                                                                                   // positions and velocities as a constant acceleration would move them.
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
        Some(Self {
            params,
            actuators: Sampler::new(Rig {
                period,
                delay,
                lag,
                encoders: None,
            }),
            gain: std::array::from_fn(|i| std::array::from_fn(|j| l[(i, j)])),
            estimate: None,
        })
    }

    /// The estimate after the encoders read `y` (x, θ1, θ2) at `t`.
    pub fn update(&mut self, t: f64, y: [f64; 3]) -> State {
        let prior = match self.estimate {
            None => State::from_array([y[0], 0.0, y[1], 0.0, y[2], 0.0]),
            Some((at, s)) => propagate(&self.params, &mut self.actuators, at, t, &s),
        };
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
        self.actuators.command(t, u, Law::None);
        self.actuators.apply_due(t);
    }

    /// The last estimate and its time.
    pub fn estimate(&self) -> Option<(f64, State)> {
        self.estimate
    }
}
