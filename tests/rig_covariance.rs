//! The observer's error stays within its own covariance (docs/rig.md §4):
//! on the paper's plant balanced about the top by a discrete LQR at 1 kHz,
//! with the process noise and the measurement noise the observer's gain
//! assumes (white accelerations of spectral density σ² on each coordinate;
//! the encoders' count²/12), the estimate's error after each correction has
//! the steady-state covariance P⁺ the observer reports.
//!
//! The plant is stepped here by the same RK4 as the observer's prediction,
//! with the same held inputs, so the only differences between the two are
//! the noise (drawn here, seeded, from the documented model, not from the
//! observer's matrices) and the linearisation, which is exact to second
//! order in the few mrad the pendulum moves.

use dipc::control::estimate::Estimator;
use dipc::control::predict::propagate;
use dipc::control::sampling::{Rig, Sampler};
use dipc::control::{Law, Lqr, LqrWeights};
use dipc::model::{Params, State};
use nalgebra::{Matrix6, Vector6};
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

const PERIOD: f64 = 1e-3;
/// 4096-count joint encoders and a 2.3e-5 m cart encoder (the rig preset's).
const RES: [f64; 3] = [
    2.3e-5,
    std::f64::consts::TAU / 4096.0,
    std::f64::consts::TAU / 4096.0,
];
const NAMES: [&str; 6] = ["x", "xdot", "th1", "th1dot", "th2", "th2dot"];

/// Standard normal draws (Box–Muller) from a seeded ChaCha8.
struct Normal(ChaCha8Rng);

impl Normal {
    fn uniform(&mut self) -> f64 {
        ((self.0.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn draw(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
    }
}

/// How the encoders read.
#[derive(Clone, Copy, PartialEq)]
enum Reading {
    /// Position plus Gaussian noise of variance count²/12.
    Gaussian,
    /// Position rounded to the count (the rig's encoders, no added noise).
    Quantised,
}

/// What a run measured, over the samples after the first second.
struct Stats {
    /// The observer's P⁺ diagonal.
    predicted: [f64; 6],
    /// Mean square of each component's error (estimate − true).
    empirical: [f64; 6],
    /// Fraction of samples within 3 √P⁺ᵢᵢ, per component.
    within: [f64; 6],
    /// Mean of eᵀ P⁺⁻¹ e (6 for a consistent filter).
    nees: f64,
    /// Integrated autocorrelation time of each component's error (samples).
    tau: [f64; 6],
    /// Samples recorded.
    n: usize,
    /// Largest |angle from the top| over the run (rad).
    worst_angle: f64,
}

/// A balanced run of `seconds` with process noise σ (both the plant's and
/// the observer's assumption) and the encoders read as `reading`.
fn run(sigma: f64, reading: Reading, seconds: f64, seed: u64) -> Stats {
    let p = Params::paper();
    // The weights the bounds below were measured with (link 1's rate
    // weighted 1, the default before issue 37): how the loop moves decides
    // how far rounding is from Gaussian.
    let mut w = LqrWeights::default();
    w.q[3] = 1.0;
    let lqr = Lqr::design_sampled(&p, &w, PERIOD, None).unwrap();
    let mut est = Estimator::new(p, PERIOD, RES, 0.0, 0.0, sigma, false).unwrap();
    let mut plant = Sampler::new(Rig {
        period: PERIOD,
        delay: 0.0,
        lag: 0.0,
        encoders: None,
    });
    let mut rng = Normal(ChaCha8Rng::seed_from_u64(seed));
    let top = std::f64::consts::FRAC_PI_2;
    let mut x = State::from_array([0.0, 0.0, top + 0.01, 0.0, -0.01, 0.0]);
    let cov = est.covariance();
    let pinv = Matrix6::from_fn(|i, j| cov[i][j]).try_inverse().unwrap();
    let steps = (seconds / PERIOD).round() as usize;
    let warm = (1.0 / PERIOD) as usize;
    let mut errs: Vec<[f64; 6]> = Vec::with_capacity(steps);
    let mut worst_angle: f64 = 0.0;
    for k in 0..steps {
        let t = k as f64 * PERIOD;
        let a = x.to_array();
        let pos = [a[0], a[2], a[4]];
        let y: [f64; 3] = std::array::from_fn(|i| match reading {
            Reading::Gaussian => pos[i] + RES[i] / 12f64.sqrt() * rng.draw(),
            Reading::Quantised => (pos[i] / RES[i]).round() * RES[i],
        });
        let xh = est.update(t, y);
        if k >= warm {
            let e = xh.to_array();
            errs.push(std::array::from_fn(|i| e[i] - a[i]));
            let u = x.upright_error();
            worst_angle = worst_angle.max(u[2].abs()).max(u[4].abs());
        }
        let u = lqr.output(&xh).u;
        est.sent(t, u);
        plant.command(t, u, Law::NONE);
        plant.apply_due(t);
        // The plant over the sample, then the sample's process noise:
        // white acceleration of density σ² integrated over T gives a
        // velocity kick of variance σ²T and a position kick of σ²T³/3
        // correlated σ²T²/2 with it (T/2 of the kick plus an independent
        // σ²T³/12).
        let mut next = propagate(&p, &mut plant, t, t + PERIOD, &x).to_array();
        for c in 0..3 {
            let dv = sigma * PERIOD.sqrt() * rng.draw();
            let dp = 0.5 * PERIOD * dv + sigma * (PERIOD.powi(3) / 12.0).sqrt() * rng.draw();
            next[2 * c] += dp;
            next[2 * c + 1] += dv;
        }
        x = State::from_array(next);
    }
    let n = errs.len();
    let predicted: [f64; 6] = std::array::from_fn(|i| cov[i][i]);
    let empirical =
        std::array::from_fn(|i| errs.iter().map(|e| e[i] * e[i]).sum::<f64>() / n as f64);
    let within = std::array::from_fn(|i| {
        let bound = 3.0 * predicted[i].sqrt();
        errs.iter().filter(|e| e[i].abs() <= bound).count() as f64 / n as f64
    });
    let nees = errs
        .iter()
        .map(|e| {
            let v = Vector6::from_column_slice(e);
            (v.transpose() * pinv * v)[(0, 0)]
        })
        .sum::<f64>()
        / n as f64;
    let tau = std::array::from_fn(|i| autocorrelation_time(errs.iter().map(|e| e[i])));
    Stats {
        predicted,
        empirical,
        within,
        nees,
        tau,
        n,
        worst_angle,
    }
}

/// 1 + 2 Σ ρ(k), summed until ρ first drops below 0.05 (samples).
fn autocorrelation_time(v: impl Iterator<Item = f64>) -> f64 {
    let v: Vec<f64> = v.collect();
    let n = v.len();
    let mean = v.iter().sum::<f64>() / n as f64;
    let c = |lag: usize| {
        (0..n - lag)
            .map(|i| (v[i] - mean) * (v[i + lag] - mean))
            .sum::<f64>()
            / (n - lag) as f64
    };
    let c0 = c(0);
    let mut tau = 1.0;
    for lag in 1..n / 10 {
        let rho = c(lag) / c0;
        if rho < 0.05 {
            break;
        }
        tau += 2.0 * rho;
    }
    tau
}

fn report(label: &str, s: &Stats) {
    eprintln!(
        "{label}: {} samples, NEES {:.3} (6), worst angle {:.2e} rad",
        s.n, s.nees, s.worst_angle
    );
    for (i, name) in NAMES.iter().enumerate() {
        eprintln!(
            "  {:7} predicted σ {:.3e}  empirical rms {:.3e}  ratio of variances {:.3}  within 3σ {:.4}  τ {:.1} samples",
            name,
            s.predicted[i].sqrt(),
            s.empirical[i].sqrt(),
            s.empirical[i] / s.predicted[i],
            s.within[i],
            s.tau[i]
        );
    }
}

/// The bound on the ratio of empirical to predicted variance, both ways.
/// Over 59 000 samples whose errors decorrelate within τ ≤ 25 samples
/// (measured: 1–23), at least 2 300 are independent, so a consistent
/// filter's mean square is within √(2/2300) ≈ 3 % of P⁺ᵢᵢ one standard
/// deviation out: 1.25 is eight of them, so no seed flakes the Gaussian
/// runs (measured: 0.978–1.017 over σ 0.1–1). Rounding is not quite
/// Gaussian: at σ = 0.7, 0.909–1.116 over seeds 3–5 (at σ = 0.5 up to
/// 1.33, the motion nearing sub-count). Yet a covariance off by 12 % in σ
/// fails it: the 3× would let through a process noise without its
/// position–velocity term (ẋ: 0.73 of P⁺) or a gain for the wrong period
/// (x: 1.33), both caught here.
const FACTOR: f64 = 1.25;

/// Checks a run against its covariance.
fn check(label: &str, s: &Stats, angle: f64) {
    report(label, s);
    assert!(
        s.worst_angle < angle,
        "{label}: balanced? {}",
        s.worst_angle
    );
    for (i, name) in NAMES.iter().enumerate() {
        let ratio = s.empirical[i] / s.predicted[i];
        assert!(
            (1.0 / FACTOR..=FACTOR).contains(&ratio),
            "{label}, {name}: empirical/predicted variance {ratio:.3}"
        );
        assert!(
            s.within[i] >= 0.95,
            "{label}, {name}: {:.4} within 3σ",
            s.within[i]
        );
        assert!(s.tau[i] < 25.0, "{label}, {name}: τ {}", s.tau[i]);
    }
    // The whole covariance, not only its diagonal: E[eᵀP⁻¹e] = 6.
    assert!(
        (s.nees / 6.0 - 1.0).abs() < FACTOR - 1.0,
        "{label}: NEES {}",
        s.nees
    );
}

/// Gaussian counts: the filter's own model, at two process noises (the
/// LQR holds white accelerations up to σ ≈ 1; from 3 it falls).
#[test]
fn the_error_stays_within_its_own_covariance() {
    check(
        "σ 0.1, Gaussian counts",
        &run(0.1, Reading::Gaussian, 60.0, 1),
        0.1,
    );
    check(
        "σ 0.3, Gaussian counts",
        &run(0.3, Reading::Gaussian, 60.0, 2),
        0.3,
    );
}

/// The rig's encoders round instead of adding Gaussian noise: the rounding
/// error is uniform, of the count²/12 the gain assumes, and nearly white
/// while the motion between samples spans counts (σ = 0.7: the pendulum
/// wanders up to 0.5 rad from the top, and one count of 1.5 mrad is crossed
/// every few samples). Then the error is within its covariance too. (With
/// σ = 0.1 the motion is sub-count, the rounding error is correlated, and
/// θ1's error variance is 3.9× P⁺: docs/rig.md §4.)
#[test]
fn quantised_encoders_stay_within_the_covariance() {
    check(
        "σ 0.7, quantised counts",
        &run(0.7, Reading::Quantised, 60.0, 3),
        0.6,
    );
}
