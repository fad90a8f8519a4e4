//! The running simulation as the UI sees it. Simulated time advances by
//! frame time × speed; the core's integrator takes its own steps (never cut
//! at frame boundaries) and the displayed state is read from the dense
//! output, so the frame rate never changes the result.
//!
//! Snapshots of the whole run (simulation, controller, metrics) are kept
//! every [`SNAPSHOT_DT`], so "continue from here" restarts from the last
//! snapshot before the chosen instant and re-simulates up to it: with the
//! same gains the future is the original one to solver tolerance.

use std::collections::VecDeque;

use crate::control::{Controller, Gains, ModeId, Supervisor};
use crate::model::kinematics::Body;
use crate::model::State;
use crate::sim::hand::{DragEdit, Hand};
use crate::sim::run::{Recorder, Rows};
use crate::sim::share::Resume;
use crate::sim::{Metrics, Perturbation, Trace};
use crate::solver::Dense;

use crate::app::scenario::Scenario;

use super::failure::Failure;

/// At most this many samples are kept (every step end and both sides of
/// every switch, the rows of the CLI's `--csv`; about 86 MB at 144 bytes a
/// sample): a run longer than that drops its oldest. A 5 kHz control rate
/// records two samples a control step, so this holds 60 s of it; the paper's
/// continuous controller, hours.
pub const TRACE_CAPACITY: usize = 600_000;
/// Integrator steps allowed per frame before the view time is held back.
const STEP_BUDGET: usize = 20_000;
/// Simulated time between snapshots (s).
pub const SNAPSHOT_DT: f64 = 0.25;
/// Snapshots kept (the newest): 60 s of history.
const SNAPSHOTS: usize = 240;

/// Everything that evolves in a run, cloned whole for a snapshot.
#[derive(Clone)]
struct Run {
    sim: crate::sim::Run,
    metrics: Metrics,
    recorder: Recorder,
}

pub struct Live {
    run: Run,
    trace: Trace,
    snapshots: VecDeque<Run>,
    /// The instant shown (≤ the simulation's own time).
    t_view: f64,
    view: State,
    last: Option<Dense<6>>,
    /// The app's hand: the drag it still holds.
    hand: Hand,
    /// Why the run stopped, if it did.
    pub failure: Option<Failure>,
    /// The latest mode switch's instant (a step ends there) and the mode
    /// before it: the view may not have reached it yet.
    switch_at: Option<(f64, ModeId)>,
    /// The gains the run started with, and each "continue from here"
    /// since: what a link needs to replay it.
    start_gains: Gains,
    resumes: Vec<Resume>,
}

impl Live {
    pub fn new(scn: &Scenario) -> Result<Self, crate::sim::ScenarioError> {
        let sim = scn.build()?;
        let mut trace = Trace::with_capacity(TRACE_CAPACITY);
        let mut metrics = Metrics::new(scn.peak_dt);
        let mut recorder = Recorder::new(Rows::Steps);
        recorder.start(&sim, &mut metrics, |s, _| trace.push(*s));
        let run = Run {
            sim,
            metrics,
            recorder,
        };
        Ok(Self {
            snapshots: VecDeque::from([run.clone()]),
            run,
            trace,
            t_view: 0.0,
            view: scn.initial,
            last: None,
            hand: Hand::default(),
            failure: None,
            switch_at: None,
            start_gains: scn.gains,
            resumes: Vec::new(),
        })
    }

    /// The gains the run started with (before any "continue from here").
    pub fn start_gains(&self) -> &Gains {
        &self.start_gains
    }

    /// Each "continue from here" with gains that shaped this run, in time
    /// order (a later continue to an earlier instant drops those after it).
    pub fn resumes(&self) -> &[Resume] {
        &self.resumes
    }

    pub fn t(&self) -> f64 {
        self.t_view
    }

    pub fn state(&self) -> &State {
        &self.view
    }

    pub fn trace(&self) -> &Trace {
        &self.trace
    }

    pub fn metrics(&self) -> &Metrics {
        &self.run.metrics
    }

    pub fn controller(&self) -> &Supervisor {
        &self.run.sim.controller().inner
    }

    /// The mode at the instant shown: the controller's, unless its latest
    /// switch lies ahead of the view (the last step ended past it).
    pub fn mode(&self) -> ModeId {
        match self.switch_at {
            Some((ts, before)) if ts > self.t_view => before,
            _ => self.controller().mode(),
        }
    }

    /// The plant's parameters.
    pub fn params(&self) -> &crate::model::Params {
        self.run.sim.params()
    }

    /// E2T: the swing-up's target, or m2·g·(l1 + d2) of the plant for the
    /// baseline (a reference line for both).
    pub fn e2_target(&self) -> f64 {
        self.controller()
            .chosen()
            .e2_target()
            .unwrap_or_else(|| crate::model::energy::e2_target(self.run.sim.params()))
    }

    /// Which inputs sit at their limits at the displayed instant.
    pub fn saturated(&self) -> [bool; 2] {
        self.run.sim.controller().saturated(self.t_view, &self.view)
    }

    /// The inputs at the displayed instant.
    pub fn inputs(&self) -> [f64; 2] {
        self.run.sim.controller().output(self.t_view, &self.view).u
    }

    /// Advances the view by `dt` seconds of simulated time.
    pub fn advance(&mut self, dt: f64) {
        self.advance_until(dt, false);
    }

    /// Advances the view by `dt`, or less: to the first mode switch on the
    /// way if `at_switch`. Returns whether it stopped at one (the view then
    /// shows the switch's instant, in the new mode).
    pub fn advance_until(&mut self, dt: f64, at_switch: bool) -> bool {
        if self.failure.is_some() || dt.is_nan() || dt <= 0.0 {
            return false;
        }
        let mut target = self.t_view + dt;
        // A step ends at each switch; the last one may have ended past the view.
        let ahead = self
            .switch_at
            .filter(|&(ts, _)| ts > self.t_view && ts <= target);
        let mut switched = at_switch && ahead.is_some();
        if switched {
            target = ahead.map_or(target, |(ts, _)| ts);
        }
        let mut steps = 0;
        while self.run.sim.t() < target && steps < STEP_BUDGET {
            match self.step_once(f64::INFINITY) {
                Ok(true) if at_switch && self.run.sim.t() <= target => {
                    target = self.run.sim.t();
                    switched = true;
                }
                Ok(_) => {}
                Err(e) => {
                    self.failure = Some(Failure::of(&e, self.run.sim.t()));
                    break;
                }
            }
            steps += 1;
        }
        self.t_view = target.min(self.run.sim.t());
        self.view = match self.last {
            Some(d) if self.t_view >= d.t0 && self.t_view < self.run.sim.t() => {
                State::from_array(d.eval(self.t_view))
            }
            _ => *self.run.sim.state(),
        };
        switched
    }

    /// How long the current mode lasts if nothing else happens, at most
    /// `horizon` (s): foreseen on a copy of the run, the run itself untouched.
    pub fn mode_left(&self, horizon: f64) -> f64 {
        let mut run = self.run.clone();
        let (t0, end) = (run.sim.t(), run.sim.t() + horizon);
        let mode = run.sim.controller().mode();
        while run.sim.t() < end && run.sim.controller().mode() == mode {
            let step = run
                .recorder
                .step(&mut run.sim, end, &mut run.metrics, |_, _| {});
            if step.is_err() {
                break;
            }
        }
        run.sim.t() - t0
    }

    /// One integrator step (the "single step" control).
    pub fn step(&mut self) {
        if self.failure.is_none() {
            if let Err(e) = self.step_once(f64::INFINITY) {
                self.failure = Some(Failure::of(&e, self.run.sim.t()));
            }
        }
        self.t_view = self.run.sim.t();
        self.view = *self.run.sim.state();
    }

    /// The earliest instant "continue from here" can restart from (s).
    pub fn earliest_restart(&self) -> f64 {
        self.snapshots.front().map_or(0.0, |r| r.sim.t())
    }

    /// Re-simulates from the last snapshot up to `t` and continues from
    /// there, with `gains` from `t` on if given. The trace after `t` is
    /// dropped, and so are the perturbations that start at or after `t`;
    /// a drag still acting at `t` ends there.
    pub fn continue_from(&mut self, t: f64, gains: Option<Gains>) -> Result<(), String> {
        let earliest = self.earliest_restart();
        if t < earliest {
            return Err(format!("snapshots reach back to t = {earliest:.2} s only"));
        }
        let kept = kept_until(self.perturbations(), t);
        while self.snapshots.back().is_some_and(|r| r.sim.t() > t) {
            self.snapshots.pop_back();
        }
        let snap = self.snapshots.back().expect("one at or before t").clone();
        self.trace.truncate_after(snap.sim.t());
        self.run = snap;
        // The snapshot's list is older: it may lack what was added since,
        // or hold a drag that was still open then.
        self.run.sim.replace_perturbations(kept);
        self.failure = None;
        self.hand.forget();
        self.switch_at = None;
        while self.run.sim.t() < t {
            if let Err(e) = self.step_once(t) {
                self.failure = Some(Failure::of(&e, self.run.sim.t()));
                break;
            }
        }
        self.resumes.retain(|r| r.t < t);
        if let Some(g) = gains {
            self.run
                .sim
                .modify_controller(|c| c.inner.set_gains(g))
                .map_err(|e| e.to_string())?;
            self.resumes.push(Resume { t, gains: g });
            // A later continue restarts from the last snapshot before it:
            // that one must hold these gains.
            if self.failure.is_none() {
                if self.snapshots.back().is_some_and(|r| r.sim.t() >= t) {
                    self.snapshots.pop_back();
                }
                if self.snapshots.len() == SNAPSHOTS {
                    self.snapshots.pop_front();
                }
                self.snapshots.push_back(self.run.clone());
            }
        }
        self.t_view = self.run.sim.t();
        self.view = *self.run.sim.state();
        self.last = None;
        Ok(())
    }

    /// Sets the perturbations to `list`: a link's, all of them, after a
    /// continue dropped those starting after its instant (they start after
    /// it: the run is the same).
    pub fn set_perturbations(&mut self, list: Vec<Perturbation>) {
        self.run.sim.replace_perturbations(list);
    }

    /// The simulation's own time: the end of the last step, at or after
    /// the instant shown.
    pub fn sim_t(&self) -> f64 {
        self.run.sim.t()
    }

    /// The perturbations so far (the scenario's and the user's).
    pub fn perturbations(&self) -> &[Perturbation] {
        self.run.sim.perturbations()
    }

    /// What the perturbations do now: body, its position and the force (N).
    pub fn external_forces(&self) -> Vec<(Body, [f64; 2], [f64; 2])> {
        self.run.sim.external_forces()
    }

    /// A push `j` (N·s) on `body` at the first instant still ahead.
    pub fn push(&mut self, body: Body, j: f64) -> Result<Perturbation, String> {
        let t = self.run.sim.next_edit_time();
        let p = Perturbation::Push { body, t, j };
        self.run.sim.add_perturbation(p)?;
        Ok(p)
    }

    /// The hand pulls `body` towards `target` from the first instant still
    /// ahead; `None` lets go. A target that did not move keeps the drag
    /// that runs (so holding still is one perturbation at any frame rate);
    /// a moved one ends it there and starts the next segment. A segment
    /// that has not begun yet (paused, or a frame shorter than the edit
    /// grid) is changed in place, or dropped on release: it never acted.
    /// Returns whether the list changed.
    pub fn drag(&mut self, body: Body, target: Option<[f64; 2]>) -> Result<bool, String> {
        let edit = self.hand.drag(&mut self.run.sim, body, target)?;
        Ok(edit != DragEdit::None)
    }

    /// Whether a drag of the app's hand is still held.
    pub fn holding(&self) -> bool {
        self.hand.holding()
    }

    /// One step; returns whether it ended at a switch to another mode.
    fn step_once(&mut self, t_stop: f64) -> Result<bool, crate::sim::SimError> {
        let run = &mut self.run;
        let mode_before = run.sim.controller().mode();
        let trace = &mut self.trace;
        let info = run
            .recorder
            .step(&mut run.sim, t_stop, &mut run.metrics, |s, _| {
                trace.push(*s)
            })?;
        self.last = Some(info.dense);
        // A sampled controller's every sample ends a step as a switch would
        // (`mode_changed`): only a new mode counts here.
        let switched = run.sim.controller().mode() != mode_before;
        if switched {
            self.switch_at = Some((run.sim.t(), mode_before));
        }
        let due = self
            .snapshots
            .back()
            .is_none_or(|r| run.sim.t() >= r.sim.t() + SNAPSHOT_DT);
        if due {
            if self.snapshots.len() == SNAPSHOTS {
                self.snapshots.pop_front();
            }
            self.snapshots.push_back(run.clone());
        }
        Ok(switched)
    }
}

/// What "continue from `t`" keeps of `list`: what started before `t`, a
/// drag still acting at `t` ending there.
fn kept_until(list: &[Perturbation], t: f64) -> Vec<Perturbation> {
    list.iter()
        .filter(|p| p.span().0 < t)
        .map(|p| match *p {
            Perturbation::Drag { body, t0, t1, x, y } if t1 > t => Perturbation::Drag {
                body,
                t0,
                t1: t,
                x,
                y,
            },
            other => other,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(live: &mut Live, t: f64) -> State {
        live.advance(t - live.t());
        assert!((live.t() - t).abs() < 1e-12);
        *live.state()
    }

    fn dist(a: &State, b: &State) -> f64 {
        let (a, b) = (a.to_array(), b.to_array());
        (0..6).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
    }

    #[test]
    fn continuing_with_the_same_gains_reproduces_the_future() {
        let scn = Scenario::default();
        let mut live = Live::new(&scn).unwrap();
        let want = [at(&mut live, 1.6), at(&mut live, 2.4)];
        live.continue_from(0.93, Some(scn.gains)).unwrap();
        assert!((live.t() - 0.93).abs() < 1e-12);
        assert!(live.trace().last().unwrap().t <= 0.93 + 1e-12);
        let got = [at(&mut live, 1.6), at(&mut live, 2.4)];
        for (w, g) in want.iter().zip(&got) {
            assert!(dist(w, g) < 1e-5, "{w:?} vs {g:?}");
        }
        // Other gains from the same instant: another future.
        let mut other = Live::new(&scn).unwrap();
        at(&mut other, 2.4);
        let gains = Gains {
            k1: 2.0,
            ..scn.gains
        };
        other.continue_from(0.93, Some(gains)).unwrap();
        assert!(dist(&at(&mut other, 2.4), &want[1]) > 1e-3);
        assert_eq!(other.controller().chosen().gains().k1, 2.0);
    }

    #[test]
    fn a_push_is_reproducible_and_moves_the_run() {
        let scn = Scenario::default();
        let run = |push: bool| {
            let mut live = Live::new(&scn).unwrap();
            at(&mut live, 0.4);
            if push {
                live.push(Body::Tip2, 0.05).unwrap();
            }
            at(&mut live, 0.8)
        };
        let (a, b, none) = (run(true), run(true), run(false));
        assert_eq!(a, b);
        assert!(dist(&a, &none) > 1e-4);
    }

    #[test]
    fn continuing_inside_a_drag_keeps_what_started_before_and_ends_the_drag_there() {
        let scn = Scenario::default();
        let mut live = Live::new(&scn).unwrap();
        at(&mut live, 1.0);
        live.drag(Body::Tip2, Some([0.1, 0.8])).unwrap();
        at(&mut live, 1.6);
        live.drag(Body::Tip2, Some([0.2, 0.8])).unwrap();
        at(&mut live, 2.0);
        live.drag(Body::Tip2, None).unwrap();
        live.push(Body::Tip2, 0.05).unwrap();
        at(&mut live, 2.5);
        // Back to 1.3 s, inside the first segment (after a snapshot taken
        // while it was open, before the second was added).
        live.continue_from(1.3, Some(scn.gains)).unwrap();
        let kept = live.perturbations().to_vec();
        assert_eq!(kept.len(), 1, "{kept:?}");
        assert!(matches!(kept[0], Perturbation::Drag { t1, x, .. } if t1 == 1.3 && x == 0.1));
        assert!(!live.holding());
        // The future is that list's run from scratch (the drag's end at
        // 1.3 s is a step boundary in both).
        let mut scratch = Live::new(&Scenario {
            perturbations: kept,
            ..scn
        })
        .unwrap();
        let (a, b) = (at(&mut live, 2.4), at(&mut scratch, 2.4));
        assert_eq!(a, b, "bit for bit");
    }

    #[test]
    fn continuing_before_the_oldest_snapshot_is_refused() {
        let mut live = Live::new(&Scenario::default()).unwrap();
        at(&mut live, 0.5);
        assert!(live.continue_from(-1.0, None).is_err());
    }
}
