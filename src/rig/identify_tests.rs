//! `rig::identify`'s parts pinned one by one against computations made
//! here: the intervals' notes, the log's preparation, the held and delayed
//! inputs, the weighted least squares, the pseudo-inverse, the residuals'
//! correlation time, the cart's rows, and whole fits of a log simulated
//! here (RK4 on the model, not the crate's simulator), at 256 Hz: fast, and
//! every sample time exact in binary.

use super::*;
use crate::model::{dynamics, Params, State};

const RATE: f64 = 256.0;

/// The paper's pendulum with friction in every row.
fn truth() -> Params {
    let mut p = Params::paper();
    (p.b0, p.c0, p.b1, p.b2) = (2.0, 1.0, 0.004, 0.002);
    p
}

/// A log of `p` over `seconds` at [`RATE`]: the links from hanging, the
/// sent commands a multisine on each input (the cart's with a centring PD
/// on the true state) held from each sample and applied `delay` samples
/// later; RK4 with ten steps a sample; positions logged without noise.
fn simulated(p: &Params, seconds: f64, delay: usize) -> RigLog {
    let dt = 1.0 / RATE;
    let n = (seconds * RATE) as usize;
    let tone = |t: f64, parts: &[(f64, f64, f64)]| -> f64 {
        parts
            .iter()
            .map(|(a, hz, ph)| a * (std::f64::consts::TAU * hz * t + ph).sin())
            .sum()
    };
    let mut s = State::hanging();
    let mut log = RigLog::default();
    for k in 0..n {
        let t = k as f64 * dt;
        let u1 = tone(t, &[(4.0, 0.35, 0.0), (3.0, 1.3, 1.0), (2.0, 3.7, 2.0)])
            - 30.0 * s.x
            - 10.0 * s.xd;
        let u2 = tone(t, &[(0.08, 0.45, 0.5), (0.06, 1.7, 1.5), (0.04, 4.1, 0.3)]);
        log.t.push(t);
        for (c, v) in log.q.iter_mut().zip([s.x, s.th1, s.th2]) {
            c.push(v);
        }
        log.u[0].push(u1);
        log.u[1].push(u2);
        let applied = if k >= delay {
            [log.u[0][k - delay], log.u[1][k - delay]]
        } else {
            [0.0; 2]
        };
        let h = dt / 10.0;
        for _ in 0..10 {
            let f = |y: &[f64; 6]| dynamics::state_derivative(p, &State::from_array(*y), applied);
            let y = s.to_array();
            let k1 = f(&y);
            let k2 = f(&std::array::from_fn(|i| y[i] + 0.5 * h * k1[i]));
            let k3 = f(&std::array::from_fn(|i| y[i] + 0.5 * h * k2[i]));
            let k4 = f(&std::array::from_fn(|i| y[i] + h * k3[i]));
            s = State::from_array(std::array::from_fn(|i| {
                y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            }));
        }
    }
    log
}

/// A log of `n` samples at [`RATE`] with the given positions' shapes.
fn shaped(n: usize, q: impl Fn(usize, f64) -> f64) -> RigLog {
    let t: Vec<f64> = (0..n).map(|k| k as f64 / RATE).collect();
    RigLog {
        q: std::array::from_fn(|c| t.iter().map(|&t| q(c, t)).collect()),
        u: [vec![0.0; n], vec![0.0; n]],
        rates: None,
        t,
    }
}

/// A fit with these estimates and nothing else: what a model is made of.
pub(crate) fn fit_of(theta: [Estimate; THETA]) -> Fit {
    Fit {
        theta,
        delay: 0.0,
        delay_fitted: false,
        delay_step: 0.0,
        residual: [0.0; 3],
        holdout_residual: None,
        rows: 0,
        fit_range: (0, 0),
        held_range: (0, 0),
        period: 1.0,
    }
}

fn options() -> FitOptions {
    FitOptions {
        holdout: 0.25,
        ..FitOptions::default()
    }
}

#[test]
fn an_estimate_says_what_its_interval_holds() {
    let e = |value, half| Estimate { value, half };
    assert_eq!(e(-2.0, 0.5).relative(), 0.25, "relative to |value|");
    assert_eq!(
        e(1.0, f64::INFINITY).friction_note(),
        Some("NOT DETERMINED")
    );
    assert_eq!(e(0.5, 0.5).friction_note(), Some("consistent with 0"));
    assert_eq!(e(-0.1, 0.05).friction_note(), Some("consistent with 0"));
    assert_eq!(e(1.0, 0.100_001).friction_note(), Some("imprecise"));
    assert_eq!(e(1.0, 0.1).friction_note(), None, "at EXCITED: precise");
    assert_eq!(e(1.0, 0.01).friction_note(), None);
}

/// A combination is excited up to a relative interval of [`EXCITED`].
#[test]
fn excited_means_a_relative_interval_of_at_most_a_tenth() {
    let e = |value, half| Estimate { value, half };
    let mut theta = [e(1.0, 0.01); THETA];
    theta[1] = e(-2.0, 0.2);
    theta[2] = e(2.0, 0.200_001);
    theta[3] = e(1.0, f64::INFINITY);
    let fit = fit_of(theta);
    let excited: Vec<bool> = (0..6).map(|i| fit.excited(i)).collect();
    assert_eq!(excited, [true, true, false, false, true, true]);
}

#[test]
fn preparation_refuses_cutoffs_and_short_logs_by_name() {
    let log = shaped(2000, |_, t| t);
    let err = |c, s| Prepared::new(&log, c, s).err().unwrap_or_default();
    assert_eq!(
        err(0.0, 50.0),
        "--cutoff 0 Hz must lie between 0 and 115.2 Hz (0.45 × the 256 Hz sample rate)"
    );
    assert!(err(115.2, 50.0).starts_with("--cutoff 115.2 Hz"));
    assert!(err(f64::NAN, 50.0).starts_with("--cutoff"));
    assert!(Prepared::new(&log, 115.1, 50.0).is_ok());
    assert!(err(5.0, 0.0).contains("--state-cutoff must be positive, got 0"));
    assert!(err(5.0, f64::NAN).contains("--state-cutoff"));
    assert!(err(5.0, -1.0).contains("--state-cutoff"));
    // settle = ⌈3·256/5⌉ = 154 samples: at least 4·154 + 8 = 624.
    let p = Prepared::new(&shaped(624, |_, t| t), 5.0, 50.0).unwrap();
    assert_eq!(p.settle, 154);
    assert_eq!(p.period, 1.0 / RATE);
    let e = Prepared::new(&shaped(623, |_, t| t), 5.0, 50.0).unwrap_err();
    assert!(
        e.starts_with("the log holds 623 samples (2.434 s): too short to fit at a 5 Hz cut-off (at least 2.43"),
        "{e}"
    );
}

/// The positions pass the light filter at `state_cutoff` (capped at 0.4 ×
/// the rate, padded three of its time constants) and are differentiated
/// by central differences, unless the log has rates; `state` orders them
/// as the model's state.
#[test]
fn preparation_filters_positions_and_takes_logged_rates() {
    let mut log = shaped(700, |c, t| [0.1, -1.0, 0.5][c] * (7.0 * t + c as f64).sin());
    for (cap, asked) in [(50.0, 50.0), (102.4, 120.0)] {
        let p = Prepared::new(&log, 5.0, asked).unwrap();
        let light = Butterworth::new(cap, RATE);
        let pad = (3.0 * RATE / cap).ceil() as usize;
        for c in 0..3 {
            let want = light.filtfilt(&log.q[c], pad);
            assert_eq!(p.q[c], want, "coordinate {c} at {asked} Hz");
            assert_eq!(p.qd[c], derivative(&want, 1.0 / RATE), "{c}");
        }
    }
    let rates: [Vec<f64>; 3] = std::array::from_fn(|c| vec![c as f64 + 1.0; 700]);
    log.rates = Some(rates.clone());
    let p = Prepared::new(&log, 5.0, 50.0).unwrap();
    assert_eq!(p.qd, rates);
    let s = p.state(300);
    assert_eq!(
        s.to_array(),
        [p.q[0][300], 1.0, p.q[1][300], 2.0, p.q[2][300], 3.0]
    );
}

/// The applied input over sample k's interval is the mean, over
/// [k − ½, k + ½] periods, of the command held from each sample and
/// delayed (zero before the log), then the equations' filter: averaged
/// here on a fine grid.
#[test]
fn applied_inputs_are_the_held_commands_delayed_and_averaged() {
    let mut log = shaped(700, |_, _| 0.0);
    log.u[0] = (0..700).map(|k| ((k * 7919) % 13) as f64 - 6.0).collect();
    log.u[1] = (0..700).map(|k| (k as f64 * 0.05).sin()).collect();
    let p = Prepared::new(&log, 5.0, 50.0).unwrap();
    for shift in [0.0, 0.25, 1.0, 2.7] {
        let got = p.applied(&log, shift / RATE);
        for (i, u) in log.u.iter().enumerate() {
            let held = |tau: f64| {
                let j = (tau - shift).floor();
                if j < 0.0 {
                    0.0
                } else {
                    u[(j as usize).min(u.len() - 1)]
                }
            };
            let fine = 1000;
            let mean: Vec<f64> = (0..u.len())
                .map(|k| {
                    (0..fine)
                        .map(|m| held(k as f64 - 0.5 + (m as f64 + 0.5) / fine as f64))
                        .sum::<f64>()
                        / fine as f64
                })
                .collect();
            let want = Butterworth::new(5.0, RATE).filtfilt(&mean, p.settle);
            let worst = got[i]
                .iter()
                .zip(&want)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(worst < 1e-9, "input {i}, shift {shift}: {worst}");
        }
    }
}

/// On a noise-free log of the model, the regressor's columns times θ give
/// the filtered applied inputs and 0 for the passive joint: the filtered
/// equations of motion, sample by sample (the ends left to the filter).
#[test]
fn the_regressor_times_theta_is_the_filtered_input() {
    let p = truth();
    let log = simulated(&p, 8.0, 0);
    let prep = Prepared::new(&log, 5.0, 50.0).unwrap();
    let cols = prep.regressor(p.g);
    let u = prep.applied(&log, 0.0);
    let theta = crate::rig::regressor::Combos::theta(&p);
    let scale = [
        u[0].iter().map(|v| v.abs()).fold(0.0, f64::max),
        u[1].iter().map(|v| v.abs()).fold(0.0, f64::max),
    ];
    for k in (prep.settle..log.len() - prep.settle).step_by(7) {
        for e in 0..3 {
            let lhs: f64 = (0..THETA).map(|j| cols[e * THETA + j][k] * theta[j]).sum();
            let rhs = if e < 2 { u[e][k] } else { 0.0 };
            let tol = 0.01 * scale[e.min(1)];
            assert!((lhs - rhs).abs() < tol, "k {k} eq {e}: {lhs} vs {rhs}");
        }
    }
    // Columns that are zero at every sample (M in the links' equations)
    // stay zero, at full length.
    assert_eq!(cols[THETA].len(), log.len());
    assert!(cols[THETA].iter().all(|v| *v == 0.0));
    assert!(cols[2 * THETA + 6].iter().all(|v| *v == 0.0), "b0 in eq 3");
}

/// Small random rows with their weights: the normal equations and the
/// solve against nalgebra's least squares on the stacked weighted rows.
#[test]
fn weighted_least_squares_is_the_stacked_solution() {
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    let n = 60;
    let cols: Vec<Vec<f64>> = (0..3 * THETA)
        .map(|_| (0..n).map(|_| rnd()).collect())
        .collect();
    let rhs: [Vec<f64>; 2] = std::array::from_fn(|_| (0..n).map(|_| rnd()).collect());
    let ks: Vec<usize> = (0..n).step_by(2).collect();
    let rows = Rows {
        ks: ks.clone(),
        cols: &cols,
        rhs: [&rhs[0], &rhs[1]],
    };
    let sigma = [0.5, 2.0, 1.5];
    let weight = |i: usize, e: usize| {
        if (i + e).is_multiple_of(5) {
            0.0
        } else {
            1.0 + 0.1 * e as f64
        }
    };
    let (theta, inv) = rows.solve(sigma, weight);
    let mut a = nalgebra::DMatrix::<f64>::zeros(3 * ks.len(), THETA);
    let mut b = nalgebra::DVector::<f64>::zeros(3 * ks.len());
    for (i, &k) in ks.iter().enumerate() {
        for e in 0..3 {
            let w = weight(i, e).sqrt() / sigma[e];
            for j in 0..THETA {
                a[(3 * i + e, j)] = w * cols[e * THETA + j][k];
            }
            b[3 * i + e] = w * if e < 2 { rhs[e][k] } else { 0.0 };
        }
    }
    let want = a.clone().svd(true, true).solve(&b, 1e-14).unwrap();
    let ata_inv = (a.transpose() * &a).try_inverse().unwrap();
    for j in 0..THETA {
        assert!(
            (theta[j] - want[j]).abs() < 1e-9,
            "θ{j}: {} vs {}",
            theta[j],
            want[j]
        );
        for l in 0..THETA {
            assert!((inv[(j, l)] - ata_inv[(j, l)]).abs() < 1e-9 * ata_inv[(j, j)].abs());
        }
    }
    // The residuals and their RMS per equation, over the rows' samples.
    for e in 0..3 {
        let ss: f64 = ks
            .iter()
            .map(|&k| {
                let y: f64 = (0..THETA).map(|j| cols[e * THETA + j][k] * theta[j]).sum();
                (y - if e < 2 { rhs[e][k] } else { 0.0 }).powi(2)
            })
            .sum();
        let rms = rows.rms(&theta)[e];
        assert!(
            (rms - (ss / ks.len() as f64).sqrt()).abs() < 1e-12,
            "eq {e}"
        );
    }
    let empty = Rows {
        ks: Vec::new(),
        cols: &cols,
        rhs: [&rhs[0], &rhs[1]],
    };
    assert_eq!(empty.rms(&theta), [0.0; 3], "no rows: no error, no NaN");
}

/// The block sandwich: N⁻¹ (Σ_b s_b s_bᵀ) N⁻¹ · B/(B − 1), each block's
/// score s_b = Σ w/σ² · r · y over its rows, computed here from the rows.
#[test]
fn the_sandwich_is_the_block_scores_outer_product() {
    let n = 100;
    let cols: Vec<Vec<f64>> = (0..3 * THETA)
        .map(|c| {
            (0..n)
                .map(|k| ((c * 31 + k * 17) % 23) as f64 / 23.0 - 0.4)
                .collect()
        })
        .collect();
    let rhs: [Vec<f64>; 2] = [
        (0..n).map(|k| (k as f64 * 0.3).sin()).collect(),
        (0..n).map(|k| (k as f64 * 0.7).cos()).collect(),
    ];
    let ks: Vec<usize> = (0..n).collect();
    let rows = Rows {
        ks: ks.clone(),
        cols: &cols,
        rhs: [&rhs[0], &rhs[1]],
    };
    let sigma = [1.0, 0.5, 2.0];
    let weight = |i: usize, e: usize| if i % 9 == e { 0.0 } else { 1.0 };
    let (theta, inv) = rows.solve(sigma, weight);
    let got = rows.sandwich(&theta, sigma, &weight, &inv);
    let mut meat = SMatrix::<f64, THETA, THETA>::zeros();
    for b in 0..BLOCKS {
        let mut s = SVector::<f64, THETA>::zeros();
        for i in b * n / BLOCKS..(b + 1) * n / BLOCKS {
            for (e, sg) in sigma.iter().enumerate() {
                let y = SVector::<f64, THETA>::from_fn(|j, _| cols[e * THETA + j][i]);
                let r = y.dot(&SVector::from(theta)) - if e < 2 { rhs[e][i] } else { 0.0 };
                s += weight(i, e) / (sg * sg) * r * y;
            }
        }
        meat += s * s.transpose();
    }
    let want = inv * meat * inv * (BLOCKS as f64 / (BLOCKS as f64 - 1.0));
    for j in 0..THETA {
        for l in 0..THETA {
            let tol = 1e-9 * want[(j, j)].abs().max(want[(l, l)].abs());
            assert!((got[(j, l)] - want[(j, l)]).abs() <= tol, "({j}, {l})");
        }
    }
    // An undetermined parameter's infinite variance is left out of it.
    let mut inf = inv;
    inf[(3, 3)] = f64::INFINITY;
    assert!(rows
        .sandwich(&theta, sigma, &weight, &inf)
        .iter()
        .all(|v| v.is_finite()));
}

/// A symmetric matrix from its eigenvalues and an orthogonal basis.
fn from_eigen(
    values: [f64; THETA],
    basis: &SMatrix<f64, THETA, THETA>,
) -> SMatrix<f64, THETA, THETA> {
    basis * SMatrix::<f64, THETA, THETA>::from_diagonal(&SVector::from(values)) * basis.transpose()
}

/// A rotation mixing parameters 0 and 1 only (their null direction has a
/// share of 1/√2 in each), the others untouched.
fn mix01() -> SMatrix<f64, THETA, THETA> {
    let mut q = SMatrix::<f64, THETA, THETA>::identity();
    let c = std::f64::consts::FRAC_1_SQRT_2;
    q[(0, 0)] = c;
    q[(0, 1)] = -c;
    q[(1, 0)] = c;
    q[(1, 1)] = c;
    q
}

#[test]
fn the_pseudo_inverse_inverts_what_is_determined_and_no_more() {
    // Full rank, unequal scales: the inverse.
    let values: [f64; THETA] = std::array::from_fn(|i| 1.0 + i as f64);
    let mut n = from_eigen(values, &mix01());
    for i in 0..THETA {
        for j in 0..THETA {
            n[(i, j)] *= 10f64.powi(i as i32 - 4) * 10f64.powi(j as i32 - 4);
        }
    }
    let inv = pseudo_inverse(&n);
    let id = inv * n;
    assert!((id - SMatrix::<f64, THETA, THETA>::identity()).abs().max() < 1e-9);
    // A direction in parameters 0 and 1 with an eigenvalue 1e-10 of the
    // largest: both undetermined (infinite, no covariance), the rest the
    // inverse of their block. At 1e-8 of the largest: determined.
    for (small, undetermined) in [(1e-10, true), (1e-8, false)] {
        let mut values: [f64; THETA] = std::array::from_fn(|i| 2.0 + i as f64);
        values[0] = small * 11.0;
        let n = from_eigen(values, &mix01());
        let inv = pseudo_inverse(&n);
        for i in 0..2 {
            assert_eq!(inv[(i, i)].is_infinite(), undetermined, "{small}: {i}");
        }
        if undetermined {
            assert_eq!(inv[(0, 1)], 0.0);
            assert_eq!(inv[(0, 5)], 0.0);
            for i in 2..THETA {
                assert!((inv[(i, i)] * n[(i, i)] - 1.0).abs() < 1e-12, "{i}");
            }
        } else {
            assert!(
                (inv * n - SMatrix::<f64, THETA, THETA>::identity())
                    .abs()
                    .max()
                    < 1e-6
            );
        }
    }
    // A parameter no row touches: infinite, the others untouched.
    let mut n = SMatrix::<f64, THETA, THETA>::identity() * 4.0;
    n[(7, 7)] = 0.0;
    let inv = pseudo_inverse(&n);
    assert!(inv[(7, 7)].is_infinite());
    assert_eq!(inv[(6, 6)], 0.25);
    assert_eq!(inv[(6, 7)], 0.0);
    // solve_normal: θ from the finite part only.
    let r = SVector::<f64, THETA>::from_fn(|i, _| i as f64);
    let (theta, _) = solve_normal(&n, &r);
    assert_eq!(theta[7], 0.0);
    assert_eq!(theta[6], 1.5);
}

/// A parameter counts as in a null direction from a share of 5 % of it.
/// The normal matrix is the Gram matrix of unit vectors (so its scaling
/// leaves it be): e0, e1, e2, then a3 ∝ e0 + e1 + ε·e2, then e3…e8; its
/// null direction (1, 1, ε, −|e0 + e1 + ε·e2|) gives parameter 2 the share
/// ε/√(4 + 2ε²).
#[test]
fn a_null_directions_share_decides_who_is_undetermined() {
    for (share, in_null) in [(0.06f64, true), (0.04, false)] {
        let eps = (4.0 * share * share / (1.0 - 2.0 * share * share)).sqrt();
        let mut a = nalgebra::DMatrix::<f64>::zeros(9, THETA);
        for (col, row) in [(0, 0), (1, 1), (2, 2)]
            .into_iter()
            .chain((4..THETA).map(|c| (c, c - 1)))
        {
            a[(row, col)] = 1.0;
        }
        let norm = (2.0 + eps * eps).sqrt();
        (a[(0, 3)], a[(1, 3)], a[(2, 3)]) = (1.0 / norm, 1.0 / norm, eps / norm);
        let g = a.transpose() * a;
        let n = SMatrix::<f64, THETA, THETA>::from_fn(|i, j| g[(i, j)]);
        let inv = pseudo_inverse(&n);
        for i in [0, 1, 3] {
            assert!(inv[(i, i)].is_infinite(), "share {share}: {i}");
        }
        assert_eq!(inv[(2, 2)].is_infinite(), in_null, "share {share}");
        // No covariance between an undetermined parameter and any other.
        for i in [0, 3] {
            assert_eq!((inv[(i, 2)], inv[(2, i)]), (0.0, 0.0), "share {share}: {i}");
        }
        for i in 4..THETA {
            assert!((inv[(i, i)] - 1.0).abs() < 1e-9, "share {share}: {i}");
        }
    }
}

#[test]
fn the_correlation_time_sums_the_positive_autocorrelations() {
    assert_eq!(correlation_time(&[0.0; 50]), 1.0, "no residual");
    let alternating: Vec<f64> = (0..100)
        .map(|k| if k % 2 == 0 { 3.0 } else { -3.0 })
        .collect();
    assert_eq!(correlation_time(&alternating), 1.0, "lag 1 is negative");
    // A constant (3: a variance of 9): c(lag) = (n − lag)/n, summed over
    // lags 1..199.
    let n = 1000;
    let want = 1.0 + 2.0 * (1..200).map(|l| (n - l) as f64 / n as f64).sum::<f64>();
    let got = correlation_time(&vec![3.0; n]);
    assert!((got - want).abs() < 1e-9, "{got} vs {want}");
    // Blocks of three unequal values, signs alternating block to block:
    // c(1) > 0, then c(2) < 0 stops the sum.
    let blocks: Vec<f64> = (0..300)
        .map(|k| [2.0, 1.5, 3.0][k % 3] * if (k / 3) % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let var = blocks.iter().map(|v| v * v).sum::<f64>() / 300.0;
    let c = |lag: usize| (lag..300).map(|i| blocks[i] * blocks[i - lag]).sum::<f64>() / 300.0 / var;
    assert!(c(1) > 0.0 && c(2) < 0.0, "{} {}", c(1), c(2));
    let want = 1.0 + 2.0 * c(1);
    assert!((correlation_time(&blocks) - want).abs() < 1e-12);
}

/// The cart's equation counts at a row only where |ẋ| ≥ 3 Coulomb speeds
/// at every sample within a tenth of the cut-off's period either side
/// (h = round(0.1/5 Hz · 256 Hz) = 5 samples); the links' always.
#[test]
fn the_cart_counts_only_where_it_moved_fast_throughout() {
    let log = shaped(700, |_, t| t);
    let mut prep = Prepared::new(&log, 5.0, 50.0).unwrap();
    let fast = MOVING * crate::model::COULOMB_SPEED;
    prep.qd[0] = vec![fast; 700];
    prep.qd[0][300] = -0.999 * fast;
    prep.qd[0][400] = -fast;
    let ks = [294, 295, 305, 306, 400, 405, 699];
    let w = cart_moving(&prep, &ks, 5.0);
    let cart: Vec<f64> = w.iter().map(|r| r[0]).collect();
    assert_eq!(cart, [1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0]);
    assert!(w.iter().all(|r| r[1] == 1.0 && r[2] == 1.0));
    // The window is cut at the log's ends.
    prep.qd[0][2] = 0.0;
    let ends: Vec<f64> = cart_moving(&prep, &[0, 7, 8], 5.0)
        .iter()
        .map(|r| r[0])
        .collect();
    assert_eq!(ends, [0.0, 0.0, 1.0]);
}

#[test]
fn hubers_weight_is_one_inside_and_falls_as_one_over_z() {
    assert_eq!(huber(0.0), 1.0);
    assert_eq!(huber(-1.345), 1.0);
    assert_eq!(huber(1.3451), 1.345 / 1.3451);
    assert_eq!(huber(-2.69), 0.5);
}

#[test]
fn a_fit_refuses_a_bad_holdout_and_too_few_rows() {
    let log = simulated(&truth(), 12.0, 0);
    for bad in [-0.01, 0.9, f64::NAN] {
        let e = identify(
            &log,
            &FitOptions {
                holdout: bad,
                ..options()
            },
        )
        .unwrap_err();
        assert!(e.contains("must lie in [0, 0.9)"), "{bad}: {e}");
    }
    for bad in [-1e-3, f64::NAN, f64::INFINITY] {
        let e = identify(
            &log,
            &FitOptions {
                delay: Some(bad),
                ..options()
            },
        )
        .unwrap_err();
        assert!(e.contains(&format!("a delay of {bad} s")), "{e}");
    }
    for bad in [-1e-3, MAX_DELAY * 1.001, f64::NAN] {
        let opts = FitOptions {
            delay: None,
            max_delay: bad,
            ..options()
        };
        let e = identify(&log, &opts).unwrap_err();
        assert!(
            e.starts_with(&format!("--max-delay {bad} s must lie in [0, 0.1] s")),
            "{e}"
        );
    }
    let at_most = FitOptions {
        delay: None,
        max_delay: 0.0,
        ..options()
    };
    assert_eq!(identify(&log, &at_most).unwrap().delay, 0.0);
    // 700 samples: settle 154, the fitted part 154..525 - 154 = 217
    // samples, a row every ⌊256/20⌋ = 12: 19 rows, under 4 × 10.
    let e = identify(&log.slice(0..700), &options()).unwrap_err();
    assert!(
        e.starts_with("the fitted part holds 19 rows after filtering: too few for 10"),
        "{e}"
    );
}

/// The fitted part never goes empty or backwards (at least one sample:
/// then refused for its rows), and a fit needs 4 × 10 rows, exactly 40
/// accepted: settle 154, a row every 12 samples.
#[test]
fn the_fitted_part_has_its_rows_or_is_refused_by_their_count() {
    let log = simulated(&truth(), 3.1, 0);
    let rows = |n: usize, holdout: f64| {
        let opts = FitOptions {
            holdout,
            ..options()
        };
        match fit_once(&log.slice(0..n), &opts) {
            Ok(f) => Ok(f.rows),
            Err(e) => Err(e),
        }
    };
    // 624 samples, 0.6 held out: the split at 249 is before 2·154, the
    // part is sample 154 alone.
    let e = rows(624, 0.6).unwrap_err();
    assert!(e.starts_with("the fitted part holds 1 rows"), "{e}");
    // 780 − 2·154 = 472 samples: 40 rows; 768: 39.
    assert_eq!(rows(780, 0.0), Ok(40));
    let e = rows(768, 0.0).unwrap_err();
    assert!(e.starts_with("the fitted part holds 39 rows"), "{e}");
}

/// A hold-out needs room for both filters' ends and 8 samples: held out
/// from a split 2·154 + 8 before the end, not at exactly that.
#[test]
fn a_hold_out_needs_room_for_the_filters_ends() {
    let log = simulated(&truth(), 12.5, 0);
    let opts = FitOptions {
        holdout: 0.1,
        ..options()
    };
    // 3160 samples: the split at 2844, and 2844 + 316 = 3160.
    let f = fit_once(&log.slice(0..3160), &opts).unwrap();
    assert_eq!(f.held_range, (3160, 3160));
    assert!(f.holdout_residual.is_none());
    // 3161: the split still at 2844, one sample to spare.
    let f = fit_once(&log.slice(0..3161), &opts).unwrap();
    assert_eq!(f.held_range, (2844 + 154, 3161 - 154));
    assert!(f.holdout_residual.is_some());
}

/// A noise-free log of the model, fitted at its delay: every parameter
/// within 1 % (the filters' bias), inside its interval; the ranges, rows
/// and residuals as the options say.
#[test]
fn a_noise_free_log_gives_back_its_model() {
    let p = truth();
    let log = simulated(&p, 20.0, 0);
    let fit = identify(&log, &options()).unwrap();
    let want = crate::rig::regressor::Combos::theta(&p);
    for (i, (e, w)) in fit.theta.iter().zip(want).enumerate() {
        let err = (e.value - w).abs() / w;
        assert!(err < 0.01, "θ{i}: {} vs {w} ({err:.2e})", e.value);
        assert!(e.half.is_finite() && e.half < 0.1 * w, "θ{i}: ± {}", e.half);
    }
    for i in 0..6 {
        assert!(fit.excited(i), "{i}");
    }
    let (n, s) = (log.len(), 154);
    let split = (0.75 * n as f64) as usize;
    assert_eq!(fit.fit_range, (s, split - s));
    assert_eq!(fit.held_range, (split + s, n - s));
    assert_eq!(fit.rows, (split - 2 * s).div_ceil(12));
    assert_eq!(
        (fit.delay, fit.delay_fitted, fit.delay_step),
        (0.0, false, 0.25 / RATE)
    );
    assert_eq!(fit.period, 1.0 / RATE);
    let held = fit.holdout_residual.unwrap();
    for e in 0..2 {
        assert!(
            fit.residual[e] > 0.0 && fit.residual[e] < 0.05,
            "{:?}",
            fit.residual
        );
        assert!(held[e] < 0.05, "{held:?}");
    }
    // Without a hold-out: the whole log fitted, none held out.
    let all = identify(
        &log,
        &FitOptions {
            holdout: 0.0,
            ..options()
        },
    )
    .unwrap();
    assert_eq!(all.fit_range, (s, n - s));
    assert_eq!(all.held_range, (n, n));
    assert!(all.holdout_residual.is_none());
}

/// The second opinion widens each interval by the move of its value when
/// both cut-offs are lowered to 0.7 of theirs: the two fits made here.
#[test]
fn the_interval_holds_the_filters_second_opinion() {
    let log = simulated(&truth(), 15.0, 0);
    let opts = options();
    let fit = identify(&log, &opts).unwrap();
    let first = fit_once(&log, &opts).unwrap();
    let second = fit_once(
        &log,
        &FitOptions {
            cutoff: 3.5,
            state_cutoff: 35.0,
            ..opts
        },
    )
    .unwrap();
    for i in 0..THETA {
        let (a, b) = (first.theta[i], second.theta[i]);
        assert_eq!(fit.theta[i].value, a.value);
        assert_eq!(fit.theta[i].half, a.half.hypot(a.value - b.value), "θ{i}");
    }
}

/// A delay between command and actuator, fitted on the quarter-sample
/// grid: the log's 2 samples (7.8 ms) found within a step, and a better
/// fit there than at none.
#[test]
fn a_delay_is_found_on_its_grid() {
    let p = truth();
    let log = simulated(&p, 15.0, 2);
    let fit = identify(
        &log,
        &FitOptions {
            delay: None,
            max_delay: 0.012,
            ..options()
        },
    )
    .unwrap();
    assert!(fit.delay_fitted);
    assert!(
        (fit.delay - 2.0 / RATE).abs() <= fit.delay_step,
        "{}",
        fit.delay
    );
    let at = |d: f64| {
        let f = fit_once(
            &log,
            &FitOptions {
                delay: Some(d),
                ..options()
            },
        )
        .unwrap();
        (f.theta[0].value - crate::rig::regressor::Combos::theta(&p)[0]).abs()
    };
    assert!(
        at(2.0 / RATE) < 0.2 * at(0.0),
        "the right delay fits better"
    );
}

/// A burst of wrong commands in the log (a logger's glitch: 200 N more
/// logged for 0.1 s, never applied) is down-weighted by Huber's weights:
/// every combination within 1 %; least squares alone has M far off.
#[test]
fn a_glitch_in_the_log_is_down_weighted() {
    let p = truth();
    let mut log = simulated(&p, 20.0, 0);
    for k in 2000..2025 {
        log.u[0][k] += 200.0;
    }
    let fit = identify(&log, &options()).unwrap();
    let want = crate::rig::regressor::Combos::theta(&p);
    for (i, (e, w)) in fit.theta.iter().zip(want).take(6).enumerate() {
        let err = (e.value - w) / w;
        assert!(err.abs() < 0.01, "θ{i}: {err:.4}");
    }
}

/// The intervals say how far noise moves the values: on eight logs of one
/// motion with independent position noise (σ 2·10⁻⁴, an encoder's
/// quantisation), each parameter's half-interval over 1.96 lies within a
/// factor of the spread of its values, and above it on average (it holds
/// the filters' bias too: 1.1–1.6 times here).
#[test]
fn the_intervals_are_the_spread_that_noise_gives() {
    let p = truth();
    let clean = simulated(&p, 12.0, 0);
    let mut seed = 99u64;
    let mut uniform = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let mut gauss = || (-2.0 * uniform().ln()).sqrt() * (std::f64::consts::TAU * uniform()).cos();
    let reps = 8;
    let fits: Vec<Fit> = (0..reps)
        .map(|_| {
            let mut log = clean.clone();
            for v in log.q.iter_mut().flatten() {
                *v += 2e-4 * gauss();
            }
            fit_once(&log, &options()).unwrap()
        })
        .collect();
    let ratios: Vec<f64> = (0..THETA)
        .map(|i| {
            let v: Vec<f64> = fits.iter().map(|f| f.theta[i].value).collect();
            let mean = v.iter().sum::<f64>() / reps as f64;
            let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (reps - 1) as f64).sqrt();
            let half = fits.iter().map(|f| f.theta[i].half).sum::<f64>() / reps as f64;
            half / 1.96 / sd
        })
        .collect();
    let mean = ratios.iter().sum::<f64>() / THETA as f64;
    assert!((1.0..2.5).contains(&mean), "{mean}: {ratios:.2?}");
    assert!(
        ratios.iter().all(|r| (0.7..3.5).contains(r)),
        "{ratios:.2?}"
    );
}

/// The delay grid runs to the step nearest `max_delay`: 7.6 steps is 8,
/// where the log's delay is, found exactly.
#[test]
fn the_delay_grid_ends_at_the_nearest_step() {
    let log = simulated(&truth(), 12.0, 2);
    let step = 0.25 / RATE;
    let fit = identify(
        &log,
        &FitOptions {
            delay: None,
            max_delay: 7.6 * step,
            ..options()
        },
    )
    .unwrap();
    assert_eq!(fit.delay, 8.0 * step);
}
