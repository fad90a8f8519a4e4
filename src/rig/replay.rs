//! A log's commands replayed on a model: output error on short windows,
//! each started from the state the filter estimates at its first sample
//! (the upright is unstable: one long replay would only say that it fell).
//! The applied input is the logged command held and delayed, as the fit
//! assumes; the plant is stepped by RK4 (steps ≤ 0.25 ms) split at every
//! change of the applied input.

use super::identify::Prepared;
use super::log::RigLog;
use crate::model::{dynamics, Params, State};

/// Over windows, per coordinate (x, θ1, θ2): the median RMS error and the
/// worst window.
pub fn summary(w: &[Window]) -> Option<[(f64, Window); 3]> {
    let worst = |c: usize| {
        *w.iter()
            .max_by(|a, b| a.rms[c].total_cmp(&b.rms[c]))
            .expect("not empty")
    };
    (!w.is_empty()).then(|| {
        std::array::from_fn(|c| {
            let mut v: Vec<f64> = w.iter().map(|w| w.rms[c]).collect();
            v.sort_by(f64::total_cmp);
            (v[v.len() / 2], worst(c))
        })
    })
}

/// The longest RK4 step (s).
const H: f64 = 2.5e-4;

/// One window's error: measured minus replayed, RMS over its samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    /// The window's first and last sample times (s).
    pub t: (f64, f64),
    /// RMS of x (m), θ1, θ2 (rad).
    pub rms: [f64; 3],
}

fn rk4(p: &Params, s: &State, u: [f64; 2], dt: f64) -> State {
    let n = (dt / H).ceil().max(1.0) as usize;
    let h = dt / n as f64;
    let mut y = s.to_array();
    let f = |y: &[f64; 6]| dynamics::state_derivative(p, &State::from_array(*y), u);
    for _ in 0..n {
        let k1 = f(&y);
        let k2 = f(&std::array::from_fn(|i| y[i] + 0.5 * h * k1[i]));
        let k3 = f(&std::array::from_fn(|i| y[i] + 0.5 * h * k2[i]));
        let k4 = f(&std::array::from_fn(|i| y[i] + h * k3[i]));
        y = std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    State::from_array(y)
}

/// The replayed positions at samples `k0..k1` from `start` at `k0`.
pub fn replay(
    p: &Params,
    log: &RigLog,
    period: f64,
    delay: f64,
    start: State,
    (k0, k1): (usize, usize),
) -> Vec<[f64; 3]> {
    let shift = delay / period;
    let command = |j: f64| -> [f64; 2] {
        if j < 0.0 {
            [0.0; 2]
        } else {
            let j = (j as usize).min(log.len() - 1);
            [log.u[0][j], log.u[1][j]]
        }
    };
    let mut s = start;
    let mut out = Vec::with_capacity(k1 - k0);
    for k in k0..k1 {
        out.push([s.x, s.th1, s.th2]);
        let kf = k as f64;
        let m = (kf - shift).floor();
        let switch = (m + 1.0 + shift).min(kf + 1.0);
        s = rk4(p, &s, command(m), (switch - kf) * period);
        if switch < kf + 1.0 {
            s = rk4(p, &s, command(m + 1.0), (kf + 1.0 - switch) * period);
        }
        if !s.to_array().iter().all(|v| v.is_finite()) {
            break;
        }
    }
    out
}

/// Windows of `length` s over samples `range`, each replayed from the
/// filter's state at its start.
pub fn windows(
    p: &Params,
    log: &RigLog,
    prep: &Prepared,
    delay: f64,
    range: (usize, usize),
    length: f64,
) -> Vec<Window> {
    let n = ((length / prep.period).round() as usize).max(2);
    (range.0..range.1)
        .step_by(n)
        .filter(|k| k + n <= range.1)
        .map(|k0| {
            let sim = replay(p, log, prep.period, delay, prep.state(k0), (k0, k0 + n));
            let rms = std::array::from_fn(|c| {
                let ss: f64 = sim
                    .iter()
                    .enumerate()
                    .map(|(i, q)| (log.q[c][k0 + i] - q[c]).powi(2))
                    .sum();
                if sim.len() < n {
                    f64::INFINITY
                } else {
                    (ss / n as f64).sqrt()
                }
            });
            Window {
                t: (log.t[k0], log.t[k0 + n - 1]),
                rms,
            }
        })
        .collect()
}

#[cfg(test)]
#[path = "replay_tests.rs"]
mod tests;
