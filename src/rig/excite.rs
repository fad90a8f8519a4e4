//! An excitation to play on the bench: a multisine on each input (the cart
//! force on odd frequency bins, the joint torque on even ones, so the two
//! are uncorrelated; Schroeder phases for a low crest factor; no bin near
//! the links' two swinging modes, which are hardly damped and would throw
//! the links over at any amplitude that moves the cart), faded in and out,
//! plus a stated cart-centring PD on the measured cart position that the
//! bench runs (u1 += −kp·x − kd·ẋ), from the links hanging at rest. It is
//! run on the scenario's rig (its sample rate, encoders, delay and limits)
//! and its amplitude lowered until the cart stays inside the rail, the
//! links below the horizontal and the inputs inside their limits.

use super::log::RigLog;
use crate::control::{Controller, Law, ModeId, Output, Realistic};
use crate::model::State;
use crate::sim::{Scenario, Simulation};

/// How the excitation is made.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExciteOptions {
    /// Length (s).
    pub duration: f64,
    /// Lowest and highest frequency (Hz).
    pub band: (f64, f64),
    /// The multisines' peak before any lowering (N, N·m); `None`: 30 % of
    /// the limit (10 N and 1 N·m without one).
    pub peak: [Option<f64>; 2],
    /// Cart-centring PD: N/m and N·s/m on the measured cart position.
    pub pd: (f64, f64),
    /// Half the rail (m) the cart must stay inside (with 20 % to spare).
    pub rail: f64,
    /// Largest swing of link 1 and of link 2 from hanging (rad; below
    /// π/2: the links stay below the horizontal).
    pub swing: (f64, f64),
}

impl Default for ExciteOptions {
    fn default() -> Self {
        Self {
            duration: 60.0,
            band: (0.1, 5.0),
            peak: [None; 2],
            pd: (100.0, 40.0),
            rail: 0.5,
            swing: (1.2, 1.4),
        }
    }
}

/// No bin within this factor of a swinging mode's frequency (either way):
/// a bench's modes sit within ±15 % of the model's for masses ±30 %.
const NOTCH: f64 = 1.5;

/// The links' two swinging modes about hanging with the cart held (Hz):
/// det(K − ω²M) = 0 for the links' mass matrix M and gravity stiffness K.
pub fn hanging_modes(p: &crate::model::Params) -> [f64; 2] {
    let a = crate::model::dynamics::mass_matrix(
        p,
        &crate::model::Trig::new(-std::f64::consts::FRAC_PI_2, 0.0),
    );
    let (p1, p2) = (p.m1 * p.d1 + p.m2 * p.l1, p.m2 * p.d2);
    let (m11, m12, m22) = (a[1][1], a[1][2], a[2][2]);
    let (k11, k12, k22) = (p.g * (p1 + p2), p.g * p2, p.g * p2);
    // (m11 m22 − m12²) λ² − (m11 k22 + m22 k11 − 2 m12 k12) λ + (k11 k22 − k12²) = 0
    let qa = m11 * m22 - m12 * m12;
    let qb = -(m11 * k22 + m22 * k11 - 2.0 * m12 * k12);
    let qc = k11 * k22 - k12 * k12;
    let root = (qb * qb - 4.0 * qa * qc).max(0.0).sqrt();
    let hz = |l: f64| l.max(0.0).sqrt() / std::f64::consts::TAU;
    [hz((-qb - root) / (2.0 * qa)), hz((-qb + root) / (2.0 * qa))]
}

/// The multisines' period (s): the frequency resolution is its inverse.
const PERIOD: f64 = 20.0;
/// Fade in and out over this long (s).
const FADE: f64 = 2.0;
/// Lowering per try, and tries.
const LOWER: f64 = 0.85;
const TRIES: usize = 40;

/// The excitation's controller: multisines plus the PD on the measured x.
#[derive(Clone, Debug)]
struct Exciter {
    /// Per input: (ω rad/s, amplitude, phase).
    tones: [Vec<(f64, f64, f64)>; 2],
    pd: (f64, f64),
    duration: f64,
}

impl Exciter {
    fn new(opts: &ExciteOptions, peak: [f64; 2], modes: [f64; 2]) -> Self {
        let lo = (opts.band.0 * PERIOD).ceil().max(1.0) as usize;
        let hi = (opts.band.1 * PERIOD).floor() as usize;
        let clear = |b: usize| {
            let f = b as f64 / PERIOD;
            modes.iter().all(|m| f < m / NOTCH || f > m * NOTCH)
        };
        let tones = std::array::from_fn(|input| {
            let bins: Vec<usize> = (lo..=hi)
                .filter(|b| b % 2 == (1 - input) && clear(*b))
                .collect();
            let n = bins.len().max(1) as f64;
            // Schroeder's phases; the sum's peak is then about √(2n)·a/√2… so
            // the amplitude is set from the computed peak below.
            let raw: Vec<(f64, f64, f64)> = bins
                .iter()
                .enumerate()
                .map(|(i, &b)| {
                    let k = i as f64 + 1.0;
                    (
                        std::f64::consts::TAU * b as f64 / PERIOD,
                        1.0,
                        -std::f64::consts::PI * k * (k - 1.0) / n,
                    )
                })
                .collect();
            let top = (0..20_000)
                .map(|i| {
                    let t = i as f64 * PERIOD / 20_000.0;
                    raw.iter()
                        .map(|(w, a, p)| a * (w * t + p).cos())
                        .sum::<f64>()
                        .abs()
                })
                .fold(0.0, f64::max)
                .max(1e-12);
            raw.into_iter()
                .map(|(w, a, p)| (w, a * peak[input] / top, p))
                .collect()
        });
        Self {
            tones,
            pd: opts.pd,
            duration: opts.duration,
        }
    }

    /// The multisines at `t` (the feed-forward, before the PD).
    fn feed_forward(&self, t: f64) -> [f64; 2] {
        let env = self.envelope(t);
        std::array::from_fn(|i| {
            self.tones[i]
                .iter()
                .map(|(w, a, p)| a * (w * t + p).cos())
                .sum::<f64>()
                * env
        })
    }

    fn envelope(&self, t: f64) -> f64 {
        let edge = t.min(self.duration - t).max(0.0);
        if edge >= FADE {
            1.0
        } else {
            0.5 - 0.5 * (std::f64::consts::PI * edge / FADE).cos()
        }
    }
}

impl Controller for Exciter {
    fn output(&self, t: f64, s: &State) -> Output {
        let env = self.envelope(t);
        let sine = |i: usize| -> f64 {
            self.tones[i]
                .iter()
                .map(|(w, a, p)| a * (w * t + p).cos())
                .sum::<f64>()
                * env
        };
        Output {
            u: [sine(0) - self.pd.0 * s.x - self.pd.1 * s.xd, sine(1)],
            law: Law::RECORDED,
        }
    }

    fn mode(&self) -> ModeId {
        ModeId::RECORDED
    }
}

/// What [`excite`] made: the commands to play, the amplitude it settled
/// on, the run's log and extremes on the scenario's model.
#[derive(Clone, Debug)]
pub struct Excitation {
    /// The feed-forward at each sample (t, u1, u2), the PD stated: what
    /// the bench plays.
    pub commands: crate::control::recorded::Commands,
    /// The run's log on the scenario's model (the commands sent include
    /// the PD's share).
    pub log: RigLog,
    /// The links' swinging modes the multisines leave out (Hz).
    pub modes: [f64; 2],
    /// The multisines' peaks (N, N·m).
    pub peak: [f64; 2],
    /// Largest |x| (m), and swing of link 1 and link 2 from hanging (rad)
    /// on the model.
    pub extremes: [f64; 3],
    /// The PD's gains.
    pub pd: (f64, f64),
}

impl Excitation {
    /// The excitation as a bench plays it, on `base`'s plant and rig: the
    /// recorded inputs with their stated PD, from the links hanging at
    /// rest, to the last row (what `dipc simulate --inputs FILE
    /// --init=0,0,-1.5707963267948966,0,0,0` runs).
    pub fn played(&self, base: &Scenario) -> Scenario {
        Scenario {
            controller: crate::control::ControllerKind::RECORDED,
            commands: Some(std::sync::Arc::new(self.commands.clone())),
            initial: State::hanging(),
            t_end: self.commands.rows().last().map_or(base.t_end, |r| r[0]),
            ..base.clone()
        }
    }
}

/// Designs the excitation for `scn`'s rig (a control rate is needed).
pub fn excite(scn: &Scenario, opts: &ExciteOptions) -> Result<Excitation, String> {
    let rate = scn
        .realism
        .control_rate
        .ok_or("an excitation is played at the rig's sample rate: give --control-rate (or a preset with one)")?;
    if opts.duration.is_nan() || opts.duration <= 2.0 * FADE {
        return Err(format!(
            "--duration must exceed {} s, got {}",
            2.0 * FADE,
            opts.duration
        ));
    }
    if !(opts.band.0 > 0.0 && opts.band.1 > opts.band.0 && opts.band.1 < 0.25 * rate) {
        return Err(format!(
            "--band {}:{} Hz: need 0 < low < high < {} Hz (a quarter of the sample rate)",
            opts.band.0,
            opts.band.1,
            0.25 * rate
        ));
    }
    let limits = [scn.realism.u1_max, scn.realism.u2_max];
    let mut peak: [f64; 2] = std::array::from_fn(|i| {
        opts.peak[i].unwrap_or_else(|| limits[i].map_or([10.0, 1.0][i], |l| 0.3 * l))
    });
    let mut realism = scn.realism;
    realism.rail_half = Some(opts.rail);
    let modes = hanging_modes(&scn.params);
    let mut why = String::new();
    // The joint torque's peak is found first, with no cart force (it
    // drives the links directly); then the cart force's, with it. Each
    // failed try lowers the input being found.
    let mut settling = 1;
    for _ in 0..TRIES {
        let tried = if settling == 1 { [0.0, peak[1]] } else { peak };
        let inner = Exciter::new(opts, tried, modes);
        let ff = inner.clone();
        let mut c = Realistic::new(inner, realism).map_err(|e| e.to_string())?;
        c.record_readings();
        let mut sim = Simulation::new(scn.params, c, State::hanging(), scn.solver)
            .map_err(|e| e.to_string())?;
        let mut extremes = [0.0f64; 3];
        let mut ok = true;
        while sim.t() < opts.duration {
            if let Err(e) = sim.step(opts.duration) {
                why = e.to_string();
                ok = false;
                break;
            }
            let s = sim.state();
            let hang = std::f64::consts::FRAC_PI_2;
            let e = [
                s.x.abs(),
                (s.th1 + hang).abs(),
                (s.th1 + s.th2 + hang).abs(),
            ];
            for (m, v) in extremes.iter_mut().zip(e) {
                *m = m.max(v);
            }
            if e[0] > 0.8 * opts.rail || e[1] > opts.swing.0 || e[2] > opts.swing.1 {
                why = format!(
                    "at t = {:.3} s: |x| = {:.3} m, links {:.3} and {:.3} rad from hanging",
                    sim.t(),
                    e[0],
                    e[1],
                    e[2]
                );
                ok = false;
                break;
            }
        }
        let readings = sim.controller().readings();
        let clipped = readings.iter().any(|r| {
            (0..2).any(|i| limits[i].is_some_and(|l| r.sent[i].abs() >= l * (1.0 - 1e-12)))
        });
        if clipped {
            why = "an input reached its limit".into();
        }
        if ok && !clipped && settling == 1 {
            settling = 0;
            continue;
        }
        if ok && !clipped {
            let rows = readings
                .iter()
                .map(|r| {
                    let [u1, u2] = ff.feed_forward(r.t);
                    [r.t, u1, u2]
                })
                .collect();
            let commands = crate::control::recorded::Commands::new(rows)
                .and_then(|c| c.with_pd([opts.pd.0, opts.pd.1]))?;
            return Ok(Excitation {
                commands,
                log: RigLog::from_readings(readings, false),
                modes,
                peak,
                extremes,
                pd: opts.pd,
            });
        }
        peak[settling] *= LOWER;
    }
    Err(format!(
        "no excitation kept the cart inside ±{} m, the links within {} and {} rad and the inputs inside their limits after {TRIES} tries (last peaks {:.3} N, {:.3} N·m; {why}): try a wider --rail, a stiffer --pd or lower peaks",
        0.8 * opts.rail,
        opts.swing.0,
        opts.swing.1,
        peak[0],
        peak[1]
    ))
}

#[cfg(test)]
#[path = "excite_tests.rs"]
mod tests;
