//! A rig's log against the model fitted to it. The fit is the core's, as
//! `dipc identify` runs it (`rig::identify`, `rig::model`, the held-out
//! windows of `rig::replay`). To compare them on screen and in the plots,
//! the log is replayed as the ghost (its measured positions, the rates
//! from the fit's own filter) and the live run is the fitted model
//! playing the log's commands from the log's first state, held and
//! delayed as the fit assumes. "Use" gives the scenario from before the
//! drop the fit as its plant and believed model.

use std::sync::Arc;

use crate::app::scenario::Scenario;
use crate::control::recorded::Commands;
use crate::control::{ControllerKind, Law, ModeId, Realism};
use crate::model::energy;
use crate::rig::identify::{identify, Fit, FitOptions, Prepared};
use crate::rig::model::{self, Fixes, Identified};
use crate::rig::replay::{self, Window};
use crate::rig::RigLog;
use crate::sim::{Sample, Trace};

use super::Session;

/// The held-out prediction's window (s): `dipc identify`'s default
/// `--window`.
pub const WINDOW: f64 = 0.5;
/// Windows in the [`Figure`]: as `dipc identify --png`, few enough to tell
/// the lines apart.
const FIGURE_WINDOWS: usize = 10;

/// The log beside the model's replay in windows, each from the log's
/// filtered state, over the start of the held-out part (else of the fitted
/// one): what `dipc identify --png` draws. A swinging double pendulum is
/// chaotic, so one replay of the whole log (the live run) parts from it
/// within seconds; a window shows what the model predicts.
pub struct Figure {
    /// Per coordinate (x, θ1, θ2), the log's (t, value) points.
    pub log: [Vec<[f64; 2]>; 3],
    /// Per coordinate, the model's points window by window.
    pub model: [Vec<Vec<[f64; 2]>>; 3],
}

/// A rig log's fit and what it was made for.
pub struct RigFit {
    /// The log's file name.
    pub name: String,
    /// The log's samples and their times (s): the fitted and held-out
    /// parts are ranges of them.
    pub times: Vec<f64>,
    pub fit: Fit,
    /// The model it gives over the scenario's parameters.
    pub model: Identified,
    /// The held-out part's prediction error, window by window.
    pub held: Vec<Window>,
    pub figure: Figure,
    /// The fit's wall time (s), on the page's thread.
    pub seconds: f64,
    /// The scenario the fit was made over (the one before the drop), while
    /// the comparison runs; `None` once it is in use.
    before: Option<Scenario>,
}

/// The fit of `log` over `base` (its g, its delay and the parameters it
/// does not excite), and the held-out prediction: the CLI's defaults.
fn fit(name: &str, log: &RigLog, base: &Scenario) -> Result<(RigFit, Prepared), String> {
    let t0 = crate::app::pool::now();
    let opts = FitOptions {
        g: base.params.g,
        delay: Some(base.realism.delay.unwrap_or(0.0)),
        ..FitOptions::default()
    };
    let fit = identify(log, &opts)?;
    let model = model::model(&fit, &base.params, &Fixes::default())?;
    let prep = Prepared::new(log, opts.cutoff, opts.state_cutoff)?;
    let held = if fit.held_range.0 < fit.held_range.1 {
        replay::windows(&model.params, log, &prep, fit.delay, fit.held_range, WINDOW)
    } else {
        Vec::new()
    };
    let figure = figure(log, &prep, &fit, &model);
    let rig = RigFit {
        name: name.to_owned(),
        times: log.t.clone(),
        fit,
        model,
        held,
        figure,
        seconds: crate::app::pool::now() - t0,
        before: Some(base.clone()),
    };
    Ok((rig, prep))
}

/// See [`Figure`].
fn figure(log: &RigLog, prep: &Prepared, fit: &Fit, id: &Identified) -> Figure {
    let range = if fit.held_range.0 < fit.held_range.1 {
        fit.held_range
    } else {
        fit.fit_range
    };
    let n = ((WINDOW / prep.period).round() as usize).max(2);
    let last = range.1.min(range.0 + FIGURE_WINDOWS * n);
    let mut model: [Vec<Vec<[f64; 2]>>; 3] = Default::default();
    for k0 in (range.0..last).step_by(n).filter(|k| k + n <= last) {
        let start = prep.state(k0);
        let sim = replay::replay(&id.params, log, prep.period, fit.delay, start, (k0, k0 + n));
        for (c, m) in model.iter_mut().enumerate() {
            m.push(
                sim.iter()
                    .enumerate()
                    .map(|(i, q)| [log.t[k0 + i], q[c]])
                    .collect(),
            );
        }
    }
    Figure {
        log: std::array::from_fn(|c| (range.0..last).map(|k| [log.t[k], log.q[c][k]]).collect()),
        model,
    }
}

/// The fitted model playing the log's commands from the filter's first
/// state, sampled at the log's rate (to a µHz) and delayed by the fit's
/// delay (no other realism: the fit assumes none), for the log's duration.
/// Row k is due at the sampler's k-th instant, k · (1 / rate), so no
/// rounding in the log's clock shifts a command by a sample.
fn replay_scenario(
    base: &Scenario,
    log: &RigLog,
    prep: &Prepared,
    rig: &RigFit,
) -> Result<Scenario, String> {
    let rate = (1e6 / rig.fit.period).round() / 1e6;
    let period = 1.0 / rate;
    let rows = (0..log.len())
        .map(|k| [k as f64 * period, log.u[0][k], log.u[1][k]])
        .collect();
    let commands = Commands::new(rows)?;
    let scn = Scenario {
        controller: ControllerKind::RECORDED,
        params: rig.model.params,
        realism: Realism {
            control_rate: Some(rate),
            delay: (rig.fit.delay > 0.0).then_some(rig.fit.delay),
            ..Realism::default()
        },
        initial: prep.state(0),
        commands: Some(Arc::new(commands)),
        t_end: log.t[log.len() - 1] - log.t[0],
        perturbations: Vec::new(),
        ..base.clone()
    };
    scn.build().map_err(|e| e.to_string())?;
    Ok(scn)
}

/// The log as a trajectory from t = 0: its measured positions, the rates
/// the fit's filter gives, the commands, and link 2's energy on the
/// fitted model.
fn log_trace(log: &RigLog, prep: &Prepared, p: &crate::model::Params) -> Trace {
    let mut trace = Trace::with_capacity(log.len());
    for k in 0..log.len() {
        let mut state = prep.state(k);
        (state.x, state.th1, state.th2) = (log.q[0][k], log.q[1][k], log.q[2][k]);
        trace.push(Sample {
            t: log.t[k] - log.t[0],
            state,
            u: [log.u[0][k], log.u[1][k]],
            e2: energy::e2(p, &state),
            mode: ModeId::RECORDED,
            law: Law::RECORDED,
            estimate_error: None,
        });
    }
    trace
}

impl Session {
    /// Fits `log` (see the module's doc) over the scenario in use before
    /// any comparison, and runs the comparison; an error (the core's one
    /// line) changes nothing.
    pub fn compare_rig_log(&mut self, name: &str, log: &RigLog) -> Result<&RigFit, String> {
        let base = match self.rig.as_ref().and_then(|r| r.before.as_ref()) {
            Some(b) => b.clone(),
            None => Scenario {
                perturbations: self.edit.perturbations.clone(),
                ..self.running.clone()
            },
        };
        let (rig, prep) = fit(name, log, &base)?;
        let replay = replay_scenario(&base, log, &prep, &rig)?;
        self.edit = replay;
        self.ghost_scn = None;
        self.restart();
        self.recorded = Some(log_trace(log, &prep, &rig.model.params));
        Ok(self.rig.insert(rig))
    }

    /// The last rig log's fit, if one is shown.
    pub fn rig_fit(&self) -> Option<&RigFit> {
        self.rig.as_ref()
    }

    /// A rig log is being compared with its fitted model (the live run is
    /// the model replaying the log's commands).
    pub fn comparing_rig(&self) -> bool {
        self.rig.as_ref().is_some_and(|r| r.before.is_some())
    }

    /// Ends the comparison with the scenario from before the drop, the fit
    /// as its plant and believed model (`rig::model::apply`): the
    /// scorecard, the search and the sweeps run on it from now on.
    pub fn use_rig_fit(&mut self) {
        let Some(rig) = self.rig.as_mut() else { return };
        let Some(before) = rig.before.take() else {
            return;
        };
        self.edit = model::apply(&before, &rig.model);
        self.recorded = None;
        self.restart();
    }

    /// Forgets the fit; a comparison still running goes back to the
    /// scenario from before the drop.
    pub fn close_rig_fit(&mut self) {
        if let Some(before) = self.rig.take().and_then(|r| r.before) {
            self.edit = before;
            self.recorded = None;
            self.restart();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rig::excite::{excite, ExciteOptions};
    use crate::sim::{share, Preset};

    /// The `rig` preset's own log of 10 s of `excite`'s commands.
    fn log() -> RigLog {
        let nominal = Preset::Rig.scenario();
        let opts = ExciteOptions {
            duration: 10.0,
            ..ExciteOptions::default()
        };
        let ex = excite(&nominal, &opts).unwrap();
        let played = ex.played(&nominal);
        let mut sim = played.build_recording(true).unwrap();
        while sim.t() < played.t_end {
            sim.step(played.t_end).unwrap();
        }
        let c = sim.controller();
        RigLog::from_readings(c.readings(), c.reads_rates())
    }

    #[test]
    fn a_comparison_stays_out_of_the_link_and_close_goes_back() {
        let shared = share::Shared {
            scenario: Preset::Rig.scenario(),
            ..share::Shared::default()
        };
        let mut s = Session::new(Some(&share::encode(&shared)), 1.0).unwrap();
        let before = s.scenario().clone();
        let address = s.take_new_link();
        // A rig's clock that started before the log (its times' last bits
        // then differ from sample to sample).
        let mut log = log();
        log.t.iter_mut().for_each(|t| *t += 1000.0);
        s.compare_rig_log("bench.csv", &log).unwrap();
        assert!(s.comparing_rig());
        assert_eq!(s.recording().map(Trace::len), Some(log.len()));
        // Both start together: the log's reading, and the filter's state.
        let first = *s.recording().unwrap().iter().next().unwrap();
        let (a, b) = (first.state.to_array(), s.scenario().initial.to_array());
        assert_eq!(first.t, 0.0);
        assert!((0..6).all(|i| (a[i] - b[i]).abs() < 1e-6), "{a:?} {b:?}");
        s.set_speed(4.0);
        while s.live().t() < 9.9 {
            s.advance_frame(1.0 / 30.0, 0.0);
        }
        assert_eq!(s.take_new_link(), None, "the address keeps {address:?}");
        // The model is driven by the log's commands, each held for its
        // sample and delayed by the scenario's 1 ms (the rig's clock: no
        // sample slips as its times are rounded, however long the log).
        let (h, delay) = (1e-3, 1e-3);
        let trace: Vec<Sample> = s.live().trace().iter().copied().collect();
        let mut checked = 0;
        // The last sample at each instant holds what is applied after it.
        for w in trace
            .windows(2)
            .filter(|w| w[1].t > w[0].t && w[0].t >= delay)
        {
            let k = ((w[0].t - delay) / h + 1e-6).floor() as usize;
            assert_eq!(w[0].u, [log.u[0][k], log.u[1][k]], "t = {}", w[0].t);
            checked += 1;
        }
        assert!(checked > 100, "{checked}");
        // A second log is fitted over the same scenario, not the replay.
        s.compare_rig_log("bench.csv", &log).unwrap();
        s.close_rig_fit();
        assert!(s.rig_fit().is_none() && s.recording().is_none());
        assert_eq!(s.scenario(), &before);
    }
}
