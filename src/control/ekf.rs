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

/// Probability of the cell under the prediction below which the cell
/// says nothing more (the prediction is then outside it: a point update).
const MIN_MASS: f64 = 1e-12;

const SQRT_2: f64 = std::f64::consts::SQRT_2;
/// √(2π), the normal density's divisor.
const SQRT_TAU: f64 = 2.506_628_274_631_000_2;

/// What an encoder's reading says.
enum Reading {
    /// The position, with this variance.
    Point(f64, f64),
    /// Only that the position lies in this cell.
    Cell(f64, f64),
}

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
            match self.measurement(y[j], last[j], s[pos], s[vel], j) {
                Reading::Point(z, r) => self.point(&mut s, pos, z, r),
                Reading::Cell(lo, hi) => self.truncate(&mut s, pos, lo, hi),
            }
        }
        self.p = 0.5 * (self.p + self.p.transpose());
        State::from_array(s)
    }

    /// A measurement `z` of variance `r` of the position at `pos`.
    fn point(&mut self, s: &mut [f64; 6], pos: usize, z: f64, r: f64) {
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

    /// The position at `pos` is known to lie in [`lo`, `hi`]: the estimate
    /// takes the mean and variance of its Gaussian truncated to the cell
    /// (the density truncation of D. Simon's survey of constrained Kalman
    /// filters, 2010), the other components follow through their
    /// covariance with it. A prediction at a cell's edge is thus moved into
    /// the cell the encoder reads, by as much as its spread allows, sample
    /// after sample.
    fn truncate(&mut self, s: &mut [f64; 6], pos: usize, lo: f64, hi: f64) {
        let var = self.p[(pos, pos)];
        if var < EXACT {
            return;
        }
        let sd = libm::sqrt(var);
        let (a, b) = ((lo - s[pos]) / sd, (hi - s[pos]) / sd);
        let mass = 0.5 * (libm::erfc(-b / SQRT_2) - libm::erfc(-a / SQRT_2));
        if mass < MIN_MASS {
            return;
        }
        let pdf = |x: f64| libm::exp(-0.5 * x * x) / SQRT_TAU;
        let (pa, pb) = (pdf(a), pdf(b));
        let shift = (pa - pb) / mass;
        let ratio = (1.0 + (a * pa - b * pb) / mass - shift * shift).clamp(0.0, 1.0);
        let gain = self.p.column(pos) / var;
        for (i, v) in s.iter_mut().enumerate() {
            *v += gain[i] * sd * shift;
        }
        self.p -= gain * self.p.row(pos) * (1.0 - ratio);
    }

    /// What the reading `y` (previous `last`) of encoder `j` says against
    /// the predicted position `pred` moving at `v`.
    fn measurement(&self, y: f64, last: f64, pred: f64, v: f64, j: usize) -> Reading {
        let q = self.resolution[j];
        let cell = (q * q / 12.0).max(EXACT);
        if q <= 0.0 {
            return Reading::Point(y, cell);
        }
        let step = libm::round((y - last) / q);
        let travel = v.abs() * self.period;
        if step.abs() == 1.0 {
            // Crossed the edge at some instant of the last sample: now it is
            // past the edge by the distance covered since.
            let edge = 0.5 * (y + last);
            Reading::Point(edge + 0.5 * v * self.period, travel * travel / 12.0 + EXACT)
        } else if step == 0.0 && (pred - y).abs() > 0.5 * q {
            // Predicted outside the cell it is in: the nearest point inside.
            Reading::Point(y + 0.5 * q * (pred - y).signum(), cell)
        } else if step == 0.0 {
            Reading::Cell(y - 0.5 * q, y + 0.5 * q)
        } else {
            Reading::Point(y, cell)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A filter on one joint encoder of cell `q`, with P = `p` (the other
    /// components' variances 1, uncorrelated but for `p`'s entries).
    fn filter(q: f64, p: &[((usize, usize), f64)]) -> Extended {
        let mut f = Extended::new(M6::zeros(), [0.0, q, 0.0], 1e-3);
        f.p = M6::identity();
        for &((i, j), v) in p {
            f.p[(i, j)] = v;
            f.p[(j, i)] = v;
        }
        f
    }

    #[test]
    fn the_covariance_starts_from_the_cells_and_unknown_speeds_and_adds_q() {
        // A position's variance is its cell's q²/12 (an exact encoder's
        // 1e-16), a velocity's 1 (m/s)² or (rad/s)²; each prediction
        // P ← F P Fᵀ + Q.
        let q = M6::from_fn(|i, j| if i == j { 1e-9 * (i + 1) as f64 } else { 0.0 });
        let mut f = Extended::new(q, [1e-4, 2e-3, 0.0], 1e-3);
        let want = [1e-8 / 12.0, 1.0, 4e-6 / 12.0, 1.0, 1e-16, 1.0];
        let p = f.covariance();
        for (i, row) in p.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                let w = if i == j { want[i] } else { 0.0 };
                assert!((v - w).abs() <= 1e-15 * w.abs(), "P[{i}][{j}] {v}");
            }
        }
        // F: positions advance by a millisecond of their velocity.
        let step = M6::from_fn(|i, j| match (i, j) {
            _ if i == j => 1.0,
            (0, 1) | (2, 3) | (4, 5) => 1e-3,
            _ => 0.0,
        });
        f.predict(&step);
        let p = f.covariance();
        for k in 0..3 {
            let (x, v) = (2 * k, 2 * k + 1);
            let px = want[x] + 1e-6 * want[v] + q[(x, x)];
            assert!(
                (p[x][x] - px).abs() <= 1e-12 * px,
                "P[{x}][{x}] {} against {px}",
                p[x][x]
            );
            assert!(
                (p[x][v] - 1e-3 * want[v]).abs() <= 1e-15,
                "P[{x}][{v}] {}",
                p[x][v]
            );
            assert!(
                (p[v][v] - (want[v] + q[(v, v)])).abs() <= 1e-15,
                "P[{v}][{v}]"
            );
        }
    }

    #[test]
    fn a_reading_beyond_three_sigma_inflates_the_covariance_to_take_it_in() {
        // Within 3σ of what the filter expects: the plain Kalman update,
        // P ← P − P²/(P + r); beyond it, P first grows by innovation²/(9 (P + r)).
        let (var, r) = (4e-6, 1e-6);
        for (innovation, grow) in [(2.9, 1.0), (4.0, 16.0 / 9.0)] {
            let mut f = filter(0.0, &[((2, 2), var)]);
            let mut s = [0.0; 6];
            let z = innovation * (var + r).sqrt();
            f.point(&mut s, 2, z, r);
            let p = grow * var;
            let want = p - p * p / (p + r);
            assert!(
                (f.p[(2, 2)] - want).abs() < 1e-12 * want,
                "{innovation}σ: P {} against {want}",
                f.p[(2, 2)]
            );
            assert!(
                (s[2] - z * p / (p + r)).abs() < 1e-15,
                "{innovation}σ: {}",
                s[2]
            );
        }
    }

    #[test]
    fn a_prediction_on_a_cells_edge_moves_into_the_cell() {
        // σ a hundredth of the cell, the prediction on its lower edge: to
        // the prior the cell is a half-line, and the truncated Gaussian
        // a half-normal, mean σ·√(2/π) inside, variance σ²(1 − 2/π).
        let (q, sd, cov) = (1e-3, 1e-5, 3e-6);
        let mut f = filter(q, &[((2, 2), sd * sd), ((2, 3), cov)]);
        let mut s = [0.0; 6];
        f.truncate(&mut s, 2, 0.0, q);
        let half = (2.0 / std::f64::consts::PI).sqrt();
        assert!((s[2] / (sd * half) - 1.0).abs() < 1e-9, "{}", s[2]);
        let var = f.p[(2, 2)] / (sd * sd);
        assert!(
            (var - (1.0 - 2.0 / std::f64::consts::PI)).abs() < 1e-9,
            "{var}"
        );
        // The velocity follows through its covariance with the angle.
        assert!((s[3] - cov / (sd * sd) * s[2]).abs() < 1e-12, "{}", s[3]);
    }

    #[test]
    fn the_truncation_is_the_same_in_any_cell_and_skips_a_variance_below_1e_16() {
        // The half-normal of the edge test, two cells up: the same shift.
        let (q, sd) = (1e-3, 1e-5);
        let mut f = filter(q, &[((2, 2), sd * sd)]);
        let mut s = [0.0, 0.0, 2.0 * q, 0.0, 0.0, 0.0];
        f.truncate(&mut s, 2, 2.0 * q, 3.0 * q);
        let half = (2.0 / std::f64::consts::PI).sqrt();
        assert!(
            ((s[2] - 2.0 * q) / (sd * half) - 1.0).abs() < 1e-6,
            "{}",
            s[2]
        );
        // At 1e-16 it still moves (by 0.8 σ); below, it is left as it is.
        for (var, moves) in [(EXACT, true), (0.5 * EXACT, false)] {
            let mut f = filter(q, &[((2, 2), var)]);
            let mut s = [0.0; 6];
            f.truncate(&mut s, 2, 0.0, q);
            assert_eq!(s[2] > 0.0, moves, "variance {var:e}: {}", s[2]);
        }
    }

    #[test]
    fn a_wide_prior_is_truncated_on_both_sides_of_its_cell() {
        // σ half the cell, the prediction a quarter in: the mean of a normal
        // truncated to [lo, hi], μ + σ (φ(α) − φ(β)) / (Φ(β) − Φ(α)).
        let (q, sd) = (1e-3, 0.5e-3);
        let mut f = filter(q, &[((2, 2), sd * sd)]);
        let mut s = [0.0, 0.0, 0.25 * q, 0.0, 0.0, 0.0];
        f.truncate(&mut s, 2, 0.0, q);
        let (al, be) = (-0.25 * q / sd, 0.75 * q / sd);
        let phi = |x: f64| (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt();
        let cdf = |x: f64| 0.5 * (1.0 + libm::erf(x / 2f64.sqrt()));
        let z = cdf(be) - cdf(al);
        let shift = (phi(al) - phi(be)) / z;
        let want = 0.25 * q + sd * shift;
        assert!((s[2] - want).abs() < 1e-12, "{} against {want}", s[2]);
        // Its variance σ² (1 + (α φ(α) − β φ(β)) / Z − shift²).
        let var = sd * sd * (1.0 + (al * phi(al) - be * phi(be)) / z - shift * shift);
        assert!(
            (f.p[(2, 2)] - var).abs() < 1e-9 * var,
            "{} against {var}",
            f.p[(2, 2)]
        );
    }

    #[test]
    fn a_prediction_deep_inside_its_cell_or_far_outside_is_left_alone() {
        // Mid-cell the cell says nothing new; twenty σ below it the cell's
        // probability is under 1e-12, which is the point update's to take.
        let (q, sd) = (1e-3, 1e-5);
        for at in [0.5 * q, -20.0 * sd] {
            let mut f = filter(q, &[((2, 2), sd * sd)]);
            let mut s = [0.0, 0.0, at, 0.0, 0.0, 0.0];
            f.truncate(&mut s, 2, 0.0, q);
            assert_eq!(s[2], at);
            assert!((f.p[(2, 2)] / (sd * sd) - 1.0).abs() < 1e-12, "at {at}");
        }
    }

    #[test]
    fn the_same_count_reads_as_its_cell_and_a_new_count_as_its_edge() {
        let q = 1e-3;
        let f = filter(q, &[]);
        // Inside the cell the last count read: the cell itself.
        assert!(matches!(
            f.measurement(2.0 * q, 2.0 * q, 2.2 * q, 0.0, 1),
            Reading::Cell(lo, hi) if (lo - 1.5 * q).abs() < 1e-15 && (hi - 2.5 * q).abs() < 1e-15
        ));
        // Predicted outside the cell the count says: its nearest edge, with
        // the cell's variance q²/12; two counts on: the count itself.
        assert!(matches!(
            f.measurement(2.0 * q, 2.0 * q, 3.1 * q, 0.0, 1),
            Reading::Point(z, r) if (z - 2.5 * q).abs() < 1e-15 && (r - q * q / 12.0).abs() < 1e-20
        ));
        assert!(matches!(
            f.measurement(2.0 * q, 2.0 * q, 0.9 * q, 0.0, 1),
            Reading::Point(z, _) if (z - 1.5 * q).abs() < 1e-15
        ));
        assert!(matches!(
            f.measurement(4.0 * q, 2.0 * q, 3.0 * q, 0.0, 1),
            Reading::Point(z, r) if z == 4.0 * q && (r - q * q / 12.0).abs() < 1e-20
        ));
        // One count on at rest: the edge, known to the floor's 1e-16.
        assert!(matches!(
            f.measurement(3.0 * q, 2.0 * q, 2.5 * q, 0.0, 1),
            Reading::Point(z, r) if z == 2.5 * q && r == EXACT
        ));
        // One count on: the edge between the two, plus half a sample's
        // travel, known to that travel's (v T)²/12.
        let travel: f64 = 0.1 * 1e-3;
        assert!(matches!(
            f.measurement(3.0 * q, 2.0 * q, 2.5 * q, 0.1, 1),
            Reading::Point(z, r) if (z - (2.5 * q + 0.5 * travel)).abs() < 1e-15
                && (r - travel * travel / 12.0).abs() < 2e-16
        ));
    }
}
