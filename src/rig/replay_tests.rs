//! Pins the replay: the summary over windows, the RK4 step, the held and
//! delayed command, and each window's output error.

use super::*;
use crate::control::recorded::Commands;
use crate::control::ControllerKind;
use crate::sim::Preset;

/// One classical RK4 run of `n` equal steps over `dt`.
fn rk4_n(p: &Params, y: [f64; 6], u: [f64; 2], dt: f64, n: usize) -> [f64; 6] {
    let h = dt / n as f64;
    let f = |y: [f64; 6]| dynamics::state_derivative(p, &State::from_array(y), u);
    let add =
        |y: [f64; 6], k: [f64; 6], c: f64| -> [f64; 6] { std::array::from_fn(|i| y[i] + c * k[i]) };
    let mut y = y;
    for _ in 0..n {
        let k1 = f(y);
        let k2 = f(add(y, k1, h / 2.0));
        let k3 = f(add(y, k2, h / 2.0));
        let k4 = f(add(y, k3, h));
        for i in 0..6 {
            y[i] += h * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0;
        }
    }
    y
}

fn gap(a: [f64; 6], b: [f64; 6]) -> f64 {
    (0..6).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
}

/// A fast state: the links spinning, the cart pushed.
fn fast() -> State {
    State::from_array([0.1, 2.0, 0.3, 25.0, -0.7, -40.0])
}

const U: [f64; 2] = [30.0, 2.0];

/// The window in `summary`'s tests: `rms` from `t0`.
fn window(t0: f64, rms: [f64; 3]) -> Window {
    Window {
        t: (t0, t0 + 1.0),
        rms,
    }
}

/// Per coordinate: the sorted values' element len/2 (the upper median
/// of an even count) and the whole window with the largest value.
#[test]
fn summary_is_the_median_and_the_worst_window_per_coordinate() {
    assert_eq!(summary(&[]), None);
    let w = [
        window(0.0, [3.0, 0.1, 7.0]),
        window(1.0, [1.0, 0.4, 5.0]),
        window(2.0, [4.0, 0.3, 6.0]),
        window(3.0, [2.0, 0.2, 8.0]),
    ];
    let s = summary(&w).unwrap();
    assert_eq!(s[0], (3.0, w[2]));
    assert_eq!(s[1], (0.3, w[1]));
    assert_eq!(s[2], (7.0, w[3]));
    let s = summary(&w[..3]).unwrap();
    assert_eq!(s[0], (3.0, w[2]));
    assert_eq!(s[1], (0.3, w[1]));
    assert_eq!(s[2], (6.0, w[0]));
    let s = summary(&w[1..2]).unwrap();
    assert_eq!(s[2], (5.0, w[1]));
}

/// RK4 in ceil(dt / H) equal steps: the same bits as that many of the
/// test's own RK4 steps, and clearly not one step more or fewer.
#[test]
fn rk4_takes_ceil_dt_over_h_equal_steps() {
    let p = Params::paper();
    let y = fast().to_array();
    for (dt, n) in [
        (0.3 * H, 1),
        (H, 1),
        (1.001 * H, 2),
        (2.0 * H, 2),
        (7.5 * H, 8),
    ] {
        let got = rk4(&p, &fast(), U, dt).to_array();
        assert!(gap(got, rk4_n(&p, y, U, dt, n)) < 1e-14, "{dt}");
        if dt > H {
            assert!(gap(got, rk4_n(&p, y, U, dt, n - 1)) > 1e-13, "{dt}");
            assert!(gap(got, rk4_n(&p, y, U, dt, n + 1)) > 1e-13, "{dt}");
        }
    }
    assert_eq!(rk4(&p, &fast(), U, 0.0), fast());
}

/// Over 10 ms of fast motion RK4 at H is within 3e-10 of 800 steps (a
/// step of 2H would be 16 times as far).
#[test]
fn rk4_is_accurate_over_a_sample() {
    let p = Params::paper();
    let got = rk4(&p, &fast(), U, 0.01).to_array();
    let fine = rk4_n(&p, fast().to_array(), U, 0.01, 800);
    assert!(gap(got, fine) < 3e-10, "{:e}", gap(got, fine));
}

/// The sample period of the hand-made logs (s).
const T: f64 = 0.01;

/// A log of `n` samples with distinct commands at every sample.
fn hand_log(n: usize) -> RigLog {
    let u = |c: usize| {
        (0..n)
            .map(|k| {
                let z = (k as f64 * 1.7 + c as f64).sin();
                [12.0, 0.6][c] * z + [2.0, -0.1][c]
            })
            .collect::<Vec<f64>>()
    };
    RigLog {
        t: (0..n).map(|k| k as f64 * T).collect(),
        q: std::array::from_fn(|_| vec![0.0; n]),
        u: [u(0), u(1)],
        rates: None,
    }
}

fn start() -> State {
    State::from_array([0.05, 0.1, -1.4, 0.3, 0.2, -0.5])
}

/// Substeps per sample in [`reference`]: every delay used here puts its
/// switch on their grid.
const FINE: usize = 200;

/// The replay by brute force: fine RK4 steps, each under the command that
/// acts at its midpoint τ: the log's row ⌊(τ − delay)/T⌋, none before the
/// log, the last after it.
fn reference(p: &Params, log: &RigLog, delay: f64, (k0, k1): (usize, usize)) -> Vec<[f64; 3]> {
    let mut y = start().to_array();
    let mut out = Vec::new();
    let h = T / FINE as f64;
    for k in k0..k1 {
        out.push([y[0], y[2], y[4]]);
        for i in 0..FINE {
            let tau = (k as f64 + (i as f64 + 0.5) / FINE as f64) * T;
            let j = ((tau - delay) / T).floor();
            let u = if j < 0.0 {
                [0.0; 2]
            } else {
                let j = (j as usize).min(log.len() - 1);
                [log.u[0][j], log.u[1][j]]
            };
            y = rk4_n(p, y, u, h, 1);
        }
    }
    out
}

fn far(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .flat_map(|(a, b)| (0..3).map(move |c| (a[c] - b[c]).abs()))
        .fold(0.0, f64::max)
}

/// The held, delayed command against the brute-force replay: no delay, a
/// fractional one, more than a sample, commands before the log (zero),
/// from a later sample, and on past the log's last sample.
#[test]
fn replay_holds_each_command_from_its_delayed_instant() {
    let p = Params::paper();
    let log = hand_log(20);
    for (delay, k0, k1) in [
        (0.0, 0, 20),
        (0.25 * T, 0, 20),
        (1.375 * T, 5, 20),
        (2.5 * T, 0, 20),
        (4.25 * T, 3, 20),
        (0.5 * T, 12, 24),
    ] {
        let got = replay(&p, &log, T, delay, start(), (k0, k1));
        assert_eq!(got[0], [start().x, start().th1, start().th2]);
        let want = reference(&p, &log, delay, (k0, k1));
        assert!(
            far(&got, &want) < 1e-11,
            "{delay} from {k0}: {:e}",
            far(&got, &want)
        );
    }
}

/// A delay of one period is the commands one sample later, undelayed
/// (to the bit); half a period is neither.
#[test]
fn a_delay_of_one_period_shifts_the_commands_by_one_sample() {
    let p = Params::paper();
    let log = hand_log(20);
    let mut later = log.clone();
    for u in &mut later.u {
        u.rotate_right(1);
        u[0] = 0.0;
    }
    let one = replay(&p, &log, T, T, start(), (0, 20));
    assert_eq!(one, replay(&p, &later, T, 0.0, start(), (0, 20)));
    let half = replay(&p, &log, T, 0.5 * T, start(), (0, 20));
    let none = replay(&p, &log, T, 0.0, start(), (0, 20));
    assert!(far(&half, &one) > 1e-3 && far(&half, &none) > 1e-3);
}

/// The replay ends at the first sample whose state is not finite: an
/// infinite x from the start (the rest stays finite), an infinite command.
#[test]
fn replay_stops_on_a_non_finite_state() {
    let p = Params::paper();
    let log = hand_log(20);
    let mut s = start();
    s.x = f64::INFINITY;
    assert_eq!(replay(&p, &log, T, 0.0, s, (0, 20)).len(), 1);
    let mut bad = log.clone();
    bad.u[0][5] = f64::INFINITY;
    for delay in [0.0, 0.5 * T] {
        let got = replay(&p, &bad, T, delay, start(), (0, 20));
        assert_eq!(got.len(), 6, "{delay}");
        assert!(got.iter().flatten().all(|v| v.is_finite()));
    }
}

/// The rig's rate for the recorded logs (Hz), their samples, and the
/// delay from a command to its action (s): one and a half samples.
const RATE: f64 = 100.0;
const SAMPLES: usize = 200;
const DELAY: f64 = 0.015;

/// The log a 100 Hz rig that reads rates (no encoders) records of the
/// paper's plant playing a few sines from hanging, each command acting
/// DELAY late: the crate's simulation, its adaptive solver.
fn recorded() -> RigLog {
    let rows = (0..SAMPLES)
        .map(|k| {
            let t = k as f64 / RATE;
            let w = std::f64::consts::TAU * t;
            [
                t,
                6.0 * (1.3 * w).sin() + 3.0 * (3.1 * w).cos(),
                0.15 * (2.2 * w).sin(),
            ]
        })
        .collect();
    let mut scn = Preset::Hanging.scenario();
    scn.controller = ControllerKind::RECORDED;
    scn.commands = Some(std::sync::Arc::new(Commands::new(rows).unwrap()));
    scn.realism.control_rate = Some(RATE);
    scn.realism.delay = Some(DELAY);
    scn.t_end = (SAMPLES - 1) as f64 / RATE;
    let mut sim = scn.build_recording(true).unwrap();
    while sim.t() < scn.t_end {
        sim.step(scn.t_end).unwrap();
    }
    let c = sim.controller();
    RigLog::from_readings(c.readings(), c.reads_rates())
}

/// What `windows` should give, computed here: each window of `n` samples
/// from `k0`, replayed from the filter's state there, its RMS per
/// coordinate over the n samples.
fn direct(p: &Params, log: &RigLog, prep: &Prepared, k0: usize, n: usize) -> Window {
    let sim = replay(p, log, prep.period, DELAY, prep.state(k0), (k0, k0 + n));
    assert_eq!(sim.len(), n);
    let rms = std::array::from_fn(|c| {
        let ss: f64 = (0..n).map(|i| (log.q[c][k0 + i] - sim[i][c]).powi(2)).sum();
        (ss / n as f64).sqrt()
    });
    Window {
        t: (log.t[k0], log.t[k0 + n - 1]),
        rms,
    }
}

/// Windows of round(length / period) samples (at least 2) from the
/// range's start, every one that fits, each scored by its RMS.
#[test]
fn windows_tile_the_range_and_score_each_by_its_rms() {
    let log = recorded();
    let prep = Prepared::new(&log, 10.0, 40.0).unwrap();
    let p = Params::paper();
    let starts = |a: usize, b: usize, n: usize| (a..).step_by(n).take_while(move |k| k + n <= b);
    for (range, length, n) in [
        ((10, 190), 0.2, 20),
        ((10, 189), 0.196, 20),
        ((13, 120), 0.204, 20),
        ((10, 20), 0.001, 2),
        ((11, 17), 0.0, 2),
    ] {
        let got = windows(&p, &log, &prep, DELAY, range, length);
        let want: Vec<Window> = starts(range.0, range.1, n)
            .map(|k0| direct(&p, &log, &prep, k0, n))
            .collect();
        assert_eq!(got, want, "{range:?} {length}");
    }
    assert_eq!(windows(&p, &log, &prep, DELAY, (10, 190), 0.2).len(), 9);
    assert_eq!(windows(&p, &log, &prep, DELAY, (10, 189), 0.2).len(), 8);
    assert_eq!(windows(&p, &log, &prep, DELAY, (10, 20), 0.001).len(), 5);
}

/// A window whose replay stopped early (an infinite command in it) is
/// infinitely wrong; the others are not.
#[test]
fn a_window_whose_replay_stops_is_infinitely_wrong() {
    let mut log = recorded();
    log.u[0][55] = f64::INFINITY;
    let prep = Prepared::new(&log, 10.0, 40.0).unwrap();
    let w = windows(&Params::paper(), &log, &prep, DELAY, (10, 110), 0.2);
    assert_eq!(w.len(), 5);
    for (i, w) in w.iter().enumerate() {
        if i == 2 {
            assert_eq!(w.rms, [f64::INFINITY; 3]);
        } else {
            assert!(w.rms.iter().all(|r| *r < 1e-5), "{i}: {:?}", w.rms);
        }
    }
}

/// The plant that made a log replays it to within the filter's error;
/// heavier links, or the wrong delay, clearly do not.
#[test]
fn a_model_replays_its_own_log_and_not_anothers() {
    let log = recorded();
    let prep = Prepared::new(&log, 10.0, 40.0).unwrap();
    let p = Params::paper();
    let own = windows(&p, &log, &prep, DELAY, (10, 190), 0.2);
    let worst = own.iter().flat_map(|w| w.rms).fold(0.0, f64::max);
    assert!(worst < 2e-6, "{own:?}");
    let mut heavy = p;
    heavy.m1 *= 1.1;
    let late = windows(&p, &log, &prep, 0.0, (10, 190), 0.2);
    for other in [windows(&heavy, &log, &prep, DELAY, (10, 190), 0.2), late] {
        let sum = summary(&other).unwrap();
        for (median, _) in sum {
            assert!(median > 50.0 * worst, "{median} vs {worst}");
        }
    }
}
