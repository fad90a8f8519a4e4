//! Zero-phase low-pass filtering and the derivatives the regressor needs:
//! a second-order Butterworth run forward then backward (no delay, the
//! magnitude squared), padded at both ends by odd reflection so the ends
//! start at steady state (as `scipy.signal.filtfilt` does).

/// A second-order Butterworth low-pass (bilinear transform, pre-warped).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Butterworth {
    b: [f64; 3],
    a: [f64; 2],
}

impl Butterworth {
    /// Cut-off `cutoff` Hz at sample rate `rate` Hz (cutoff below rate/2).
    pub fn new(cutoff: f64, rate: f64) -> Self {
        let k = (std::f64::consts::PI * cutoff / rate).tan();
        let norm = 1.0 / (1.0 + std::f64::consts::SQRT_2 * k + k * k);
        let b0 = k * k * norm;
        Self {
            b: [b0, 2.0 * b0, b0],
            a: [
                2.0 * (k * k - 1.0) * norm,
                (1.0 - std::f64::consts::SQRT_2 * k + k * k) * norm,
            ],
        }
    }

    /// One pass over `x` in place (direct form II transposed), started at
    /// the steady state of a constant `x[0]`.
    fn pass(&self, x: &mut [f64]) {
        let Some(&x0) = x.first() else { return };
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        let mut z2 = (b2 - a2) * x0;
        let mut z1 = (b1 - a1) * x0 + z2;
        for v in x.iter_mut() {
            let xin = *v;
            let y = b0 * xin + z1;
            z1 = b1 * xin - a1 * y + z2;
            z2 = b2 * xin - a2 * y;
            *v = y;
        }
    }

    /// `x` filtered forward and backward, padded by `pad` samples of odd
    /// reflection at each end (fewer if `x` is shorter).
    pub fn filtfilt(&self, x: &[f64], pad: usize) -> Vec<f64> {
        let n = x.len();
        if n < 2 {
            return x.to_vec();
        }
        let pad = pad.min(n - 1);
        let mut y = Vec::with_capacity(n + 2 * pad);
        y.extend((1..=pad).rev().map(|i| 2.0 * x[0] - x[i]));
        y.extend_from_slice(x);
        y.extend((1..=pad).map(|i| 2.0 * x[n - 1] - x[n - 1 - i]));
        self.pass(&mut y);
        y.reverse();
        self.pass(&mut y);
        y.reverse();
        y.drain(..pad);
        y.truncate(n);
        y
    }
}

/// Central differences of `x` at spacing `dt`: the first derivative, and
/// the ends by one-sided differences.
pub fn derivative(x: &[f64], dt: f64) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|k| match (k, n) {
            (_, 0 | 1) => 0.0,
            (0, _) => (x[1] - x[0]) / dt,
            (k, n) if k == n - 1 => (x[k] - x[k - 1]) / dt,
            (k, _) => (x[k + 1] - x[k - 1]) / (2.0 * dt),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_the_band_without_delay_and_stops_above_it() {
        let (rate, dt) = (1000.0, 1e-3);
        let f = Butterworth::new(20.0, rate);
        let sine = |hz: f64| -> Vec<f64> {
            (0..4000)
                .map(|k| (std::f64::consts::TAU * hz * k as f64 * dt).sin())
                .collect()
        };
        // 2 Hz: |H|² = 1/(1 + (2/20)⁴) and no phase: within 1e-4 of the input.
        let (x, y) = (sine(2.0), f.filtfilt(&sine(2.0), 200));
        let worst = x[500..3500]
            .iter()
            .zip(&y[500..3500])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 2e-4, "{worst}");
        // 200 Hz: |H|² = 1/(1 + 10⁴): below 1e-3 of the input.
        let y = f.filtfilt(&sine(200.0), 200);
        let peak = y[500..3500].iter().map(|v| v.abs()).fold(0.0, f64::max);
        assert!(peak < 1.5e-3, "{peak}");
        // A constant passes exactly, ends included.
        let c = f.filtfilt(&[3.0; 50], 200);
        assert!(c.iter().all(|v| (v - 3.0).abs() < 1e-12), "{c:?}");
    }

    #[test]
    fn derivative_of_a_parabola_is_exact() {
        let x: Vec<f64> = (0..10).map(|k| (k as f64 * 0.1).powi(2)).collect();
        let d = derivative(&x, 0.1);
        for (k, v) in d.iter().enumerate().take(9).skip(1) {
            assert!((v - 2.0 * k as f64 * 0.1).abs() < 1e-12);
        }
    }
}
