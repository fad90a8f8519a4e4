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

    /// The response H(e^{jω}) of one pass, from `b` and `a` directly.
    fn response(f: &Butterworth, w: f64) -> nalgebra::Complex<f64> {
        let z1 = nalgebra::Complex::from_polar(1.0, -w);
        let z2 = z1 * z1;
        (f.b[0] + f.b[1] * z1 + f.b[2] * z2) / (1.0 + f.a[0] * z1 + f.a[1] * z2)
    }

    /// One pass is the bilinear transform of the analog Butterworth
    /// prototype pre-warped to the cut-off: |H|² = 1/(1 + (tan(ω/2) /
    /// tan(ωc/2))⁴) everywhere, so 1/2 at the cut-off, 1 at DC and 0 at
    /// Nyquist; its poles lie inside the unit circle (stable, and with the
    /// magnitude this fixes the coefficients).
    #[test]
    fn one_pass_is_the_prewarped_analog_prototype() {
        use std::f64::consts::{PI, TAU};
        for (cutoff, rate) in [(20.0, 1000.0), (5.0, 200.0), (180.0, 500.0)] {
            let f = Butterworth::new(cutoff, rate);
            let wc = TAU * cutoff / rate;
            let g2 = |w: f64| response(&f, w).norm_sqr();
            assert!((g2(wc) - 0.5).abs() < 1e-12, "{cutoff}/{rate}: {}", g2(wc));
            assert!((g2(0.0) - 1.0).abs() < 1e-12, "{}", g2(0.0));
            assert!(g2(PI) < 1e-24, "{}", g2(PI));
            for frac in [0.05, 0.3, 0.7, 0.95] {
                let w = frac * PI;
                let want = 1.0 / (1.0 + ((w / 2.0).tan() / (wc / 2.0).tan()).powi(4));
                assert!((g2(w) - want).abs() < 1e-12, "{cutoff}/{rate} at {frac}π");
            }
            // Poles of z² + a1·z + a2 inside the unit circle.
            let [a1, a2] = f.a;
            assert!(a2 < 1.0 && a1.abs() < 1.0 + a2, "{:?}", f.a);
        }
    }

    /// The difference equation y[k] = Σ b·x − Σ a·y with the past held at
    /// x[0] (input and output: DC gain 1), written independently.
    fn direct_form_one(f: &Butterworth, x: &[f64]) -> Vec<f64> {
        let (mut x1, mut x2) = (x[0], x[0]);
        let (mut y1, mut y2) = (x[0], x[0]);
        x.iter()
            .map(|&v| {
                let y = f.b[0] * v + f.b[1] * x1 + f.b[2] * x2 - f.a[0] * y1 - f.a[1] * y2;
                (x2, x1, y2, y1) = (x1, v, y1, y);
                y
            })
            .collect()
    }

    /// One pass starts at the steady state of its first sample: a constant
    /// is unchanged from the first output on; and it is the difference
    /// equation on any input.
    #[test]
    fn one_pass_starts_at_steady_state_and_is_the_difference_equation() {
        let f = Butterworth::new(30.0, 1000.0);
        let mut c = [-2.5; 30];
        f.pass(&mut c);
        assert!(c.iter().all(|v| (v + 2.5).abs() < 1e-13), "{c:?}");
        let x: Vec<f64> = (0..200)
            .map(|k| 1.0 + (0.07 * k as f64).sin() + if k > 50 { 2.0 } else { 0.0 })
            .collect();
        let mut y = x.clone();
        f.pass(&mut y);
        let want = direct_form_one(&f, &x);
        for (k, (a, b)) in y.iter().zip(&want).enumerate() {
            assert!((a - b).abs() < 1e-12, "sample {k}: {a} vs {b}");
        }
        let mut empty: [f64; 0] = [];
        f.pass(&mut empty);
    }

    /// filtfilt is: pad by odd reflection (2·x[0] − x[i] before, 2·x[n−1] −
    /// x[n−1−i] after), filter forward, then backward, and cut the pads;
    /// written here from the difference equation.
    #[test]
    fn filtfilt_is_odd_padding_forward_backward_and_cut() {
        let f = Butterworth::new(40.0, 1000.0);
        let long: Vec<f64> = (0..60)
            .map(|k| (0.3 * k as f64).cos() + 0.02 * (k * k) as f64)
            .collect();
        // Two samples are filtered too (one of padding at each end).
        for (x, pads) in [(&long[..], vec![0, 1, 7, 30, 59]), (&[1.0, 3.0], vec![1])] {
            let n = x.len();
            for pad in pads {
                let mut y: Vec<f64> = (1..=pad).rev().map(|i| 2.0 * x[0] - x[i]).collect();
                y.extend(x);
                y.extend((1..=pad).map(|i| 2.0 * x[n - 1] - x[n - 1 - i]));
                let fwd = direct_form_one(&f, &y);
                let rev: Vec<f64> = fwd.into_iter().rev().collect();
                let mut back = direct_form_one(&f, &rev);
                back.reverse();
                let want = &back[pad..pad + n];
                let got = f.filtfilt(x, pad);
                assert_eq!(got.len(), n, "pad {pad}");
                for (k, (a, b)) in got.iter().zip(want).enumerate() {
                    assert!(
                        (a - b).abs() < 1e-12,
                        "n {n} pad {pad} sample {k}: {a} vs {b}"
                    );
                }
            }
        }
        assert_ne!(f.filtfilt(&[1.0, 3.0], 1), [1.0, 3.0]);
    }

    /// Odd reflection continues a straight line as itself, so once the pad
    /// outlasts the filter's start-up a line passes to rounding, ends
    /// included (an even reflection, or none, bends the ends).
    #[test]
    fn filtfilt_passes_a_straight_line_with_a_long_pad() {
        let f = Butterworth::new(20.0, 1000.0);
        let x: Vec<f64> = (0..400).map(|k| 0.5 + 0.3 * k as f64).collect();
        for pad in [300, 399, 5000] {
            let y = f.filtfilt(&x, pad);
            assert_eq!(y.len(), x.len());
            let worst = x
                .iter()
                .zip(&y)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(worst < 1e-9, "pad {pad}: {worst}");
        }
        // Without a pad the ends are the filter's start-up, not the line.
        let y = f.filtfilt(&x, 0);
        assert!((y[0] - x[0]).abs() > 0.1 && (y[399] - x[399]).abs() > 0.1);
    }

    /// A pad longer than the input is clipped to n − 1 samples; inputs of
    /// 0 and 1 samples come back unchanged; the output has n samples.
    #[test]
    fn filtfilt_clips_the_pad_and_keeps_short_inputs() {
        let f = Butterworth::new(50.0, 1000.0);
        let x = [1.0, -3.0, 4.0, 0.5, 2.0, -1.0, 6.0, 0.0];
        let n = x.len();
        let clipped = f.filtfilt(&x, n - 1);
        assert_eq!(f.filtfilt(&x, n), clipped);
        assert_eq!(f.filtfilt(&x, 1000), clipped);
        assert_ne!(f.filtfilt(&x, n - 2), clipped, "the pad must matter here");
        for pad in [0, 3, n - 1, 100] {
            assert_eq!(f.filtfilt(&x, pad).len(), n);
        }
        assert_eq!(f.filtfilt(&[], 10), Vec::<f64>::new());
        assert_eq!(f.filtfilt(&[2.75], 10), vec![2.75]);
        assert_eq!(f.filtfilt(&[2.75, 2.75], 10).len(), 2);
    }

    /// One-sided differences at the ends, central ones (over 2·dt) inside,
    /// zeros for fewer than two samples: hand-worked on uneven values.
    #[test]
    fn derivative_is_one_sided_at_the_ends_and_central_inside() {
        let x = [1.0, 4.0, 2.0, 8.0, 5.0];
        let d = derivative(&x, 0.5);
        let want = [6.0, 1.0, 4.0, 3.0, -6.0];
        for (k, (a, b)) in d.iter().zip(&want).enumerate() {
            assert!((a - b).abs() < 1e-12, "sample {k}: {a} vs {b}");
        }
        assert_eq!(derivative(&[3.0, 7.0], 0.25), vec![16.0, 16.0]);
        assert_eq!(derivative(&[], 0.1), Vec::<f64>::new());
        assert_eq!(derivative(&[5.0], 0.1), vec![0.0]);
    }
}
