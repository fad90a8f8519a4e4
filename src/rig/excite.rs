//! An excitation to play on the bench: a multisine on each input (the cart
//! force on odd frequency bins, the joint torque on even ones, so the two
//! are uncorrelated; Schroeder phases for a low crest factor), faded in
//! and out, plus a cart-centring PD on the measured cart position, from
//! the links hanging at rest. It is run on the scenario's rig (its sample
//! rate, encoders, delay and limits) and its amplitude lowered until the
//! cart stays inside the rail, the links stay below the horizontal and
//! the inputs inside their limits; the commands it sent are the file.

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
            pd: (40.0, 20.0),
            rail: 0.5,
            swing: (1.2, 1.4),
        }
    }
}

/// The multisines' period (s): the frequency resolution is its inverse.
const PERIOD: f64 = 20.0;
/// Fade in and out over this long (s).
const FADE: f64 = 2.0;
/// Lowering per try, and tries.
const LOWER: f64 = 0.85;
const TRIES: usize = 30;

/// The excitation's controller: multisines plus the PD on the measured x.
#[derive(Clone, Debug)]
struct Exciter {
    /// Per input: (ω rad/s, amplitude, phase).
    tones: [Vec<(f64, f64, f64)>; 2],
    pd: (f64, f64),
    duration: f64,
}

impl Exciter {
    fn new(opts: &ExciteOptions, peak: [f64; 2]) -> Self {
        let lo = (opts.band.0 * PERIOD).ceil().max(1.0) as usize;
        let hi = (opts.band.1 * PERIOD).floor() as usize;
        let tones = std::array::from_fn(|input| {
            let bins: Vec<usize> = (lo..=hi).filter(|b| b % 2 == (1 - input)).collect();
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
            law: Law::Recorded,
        }
    }

    fn mode(&self) -> ModeId {
        ModeId::Recorded
    }
}

/// What [`excite`] made: the commands' log, the amplitude it settled on
/// and the run's extremes on the scenario's model.
#[derive(Clone, Debug)]
pub struct Excitation {
    /// The run's log: its commands are the excitation.
    pub log: RigLog,
    /// The multisines' peaks (N, N·m).
    pub peak: [f64; 2],
    /// Largest |x| (m), and swing of link 1 and link 2 from hanging (rad)
    /// on the model.
    pub extremes: [f64; 3],
    /// The PD's gains.
    pub pd: (f64, f64),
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
    let mut why = String::new();
    for _ in 0..TRIES {
        let inner = Exciter::new(opts, peak);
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
        if ok && !clipped {
            return Ok(Excitation {
                log: RigLog::from_readings(readings, false),
                peak,
                extremes,
                pd: opts.pd,
            });
        }
        peak = peak.map(|p| p * LOWER);
    }
    Err(format!(
        "no excitation kept the cart inside ±{} m, the links within {} and {} rad and the inputs inside their limits after {TRIES} tries (last peaks {:.3} N, {:.3} N·m; {why}): try a wider --rail or stiffer --pd",
        0.8 * opts.rail,
        opts.swing.0,
        opts.swing.1,
        peak[0],
        peak[1]
    ))
}
