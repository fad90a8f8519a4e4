//! The extended Kalman filter's covariance and its encoder-aware correction
//! (docs/rig.md §4): the covariance is stepped with the model's Jacobian at
//! the estimate, so the gain follows the swing-up, and each encoder's
//! reading is used for what it says. A reading that moved one count says
//! the position crossed the cell's edge within the last sample (the edge,
//! known to the distance covered in a sample); a reading that stayed says
//! only that the position is inside the cell. The steady-state filter
//! treats the rounding as white noise instead, which pulls the estimate to
//! the cell's centre and drives the rig's limit cycle of a few counts.

use nalgebra::SMatrix;

use crate::model::State;

type M6 = SMatrix<f64, 6, 6>;

/// The filter's covariance and what its corrections need.
#[derive(Clone, Debug)]
pub struct Extended {
    /// The error covariance of the estimate, P.
    p: M6,
    /// Process noise over one sample, Q.
    q: M6,
    /// The encoders' grids (m, rad, rad; 0: exact).
    resolution: [f64; 3],
    /// The encoders' previous reading.
    last: Option<[f64; 3]>,
    /// Sample period (s).
    period: f64,
}

/// Variance (m², rad²) below which an exact encoder's reading is not
/// trusted: keeps the correction's denominator away from zero.
const EXACT: f64 = 1e-16;

/// Standard deviations of an innovation beyond which the covariance is
/// inflated to take it in.
const GATE: f64 = 3.0;

/// Velocity variance of the first estimate ((m/s)², (rad/s)²): the first
/// sample reads positions only.
const FIRST_SPEED: f64 = 1.0;

impl Extended {
    /// A filter for encoders on grids `resolution` sampled every `period`
    /// s, with process noise `q` over a sample.
    pub fn new(q: M6, resolution: [f64; 3], period: f64) -> Self {
        let mut p = M6::zeros();
        for (k, res) in resolution.iter().enumerate() {
            p[(2 * k, 2 * k)] = (res * res / 12.0).max(EXACT);
            p[(2 * k + 1, 2 * k + 1)] = FIRST_SPEED;
        }
        Self {
            p,
            q,
            resolution,
            last: None,
            period,
        }
    }

    /// The covariance now.
    pub fn covariance(&self) -> [[f64; 6]; 6] {
        std::array::from_fn(|i| std::array::from_fn(|j| self.p[(i, j)]))
    }

    /// Steps the covariance over a sample with the transition's Jacobian
    /// `f`: P ← F P Fᵀ + Q.
    pub fn predict(&mut self, f: &M6) {
        self.p = f * self.p * f.transpose() + self.q;
        self.p = 0.5 * (self.p + self.p.transpose());
    }

    /// Corrects `prior` with the encoders' reading `y` (x, θ1, θ2).
    pub fn correct(&mut self, prior: &State, y: [f64; 3]) -> State {
        let mut s = prior.to_array();
        let last = self.last.replace(y).unwrap_or(y);
        for j in 0..3 {
            let (pos, vel) = (2 * j, 2 * j + 1);
            let Some((z, r)) = self.measurement(y[j], last[j], s[pos], s[vel], j) else {
                continue;
            };
            let innovation = z - s[pos];
            // A reading far outside what the filter expects (a push, a hand:
            // forces its model does not know): forget, as much as it says.
            let spread = GATE * GATE * (self.p[(pos, pos)] + r);
            if innovation * innovation > spread {
                self.p *= innovation * innovation / spread;
            }
            let gain = self.p.column(pos) / (self.p[(pos, pos)] + r);
            for (i, v) in s.iter_mut().enumerate() {
                *v += gain[i] * innovation;
            }
            self.p -= gain * self.p.row(pos);
        }
        self.p = 0.5 * (self.p + self.p.transpose());
        State::from_array(s)
    }

    /// What the reading `y` (previous `last`) of encoder `j` measures, and
    /// its variance, against the predicted position `pred` moving at `v`;
    /// `None`: nothing beyond what the prediction knows.
    fn measurement(&self, y: f64, last: f64, pred: f64, v: f64, j: usize) -> Option<(f64, f64)> {
        let q = self.resolution[j];
        let cell = (q * q / 12.0).max(EXACT);
        if q <= 0.0 {
            return Some((y, cell));
        }
        let step = libm::round((y - last) / q);
        let travel = v.abs() * self.period;
        if step.abs() == 1.0 {
            // Crossed the edge at some instant of the last sample: now it is
            // past the edge by the distance covered since.
            let edge = 0.5 * (y + last);
            Some((edge + 0.5 * v * self.period, travel * travel / 12.0 + EXACT))
        } else if step == 0.0 && (pred - y).abs() > 0.5 * q {
            // Predicted outside the cell it is in: the nearest point inside.
            Some((y + 0.5 * q * (pred - y).signum(), cell))
        } else if step == 0.0 && self.p[(2 * j, 2 * j)] < cell {
            // Inside the cell, and surer of it than the cell is wide.
            None
        } else {
            Some((y, cell))
        }
    }
}
