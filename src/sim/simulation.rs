//! A plant coupled to a controller, advanced by the adaptive solver
//! ([`Options::method`]) with the controller's mode switches located as
//! events.

use crate::control::{Controller, Output, MAX_GUARDS};
use crate::model::{dynamics, energy, ParamError, Params, State, Terms};

use super::perturb::{Forces, Perturbation};
use super::Sample;
use crate::solver::{self, Dense, Dop853, Dopri5, Options, Scheme, SolveError, Step};

/// Why a simulation could not start or go on.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The plant's parameters are invalid.
    #[error("invalid parameters: {0}")]
    Params(#[from] ParamError),
    /// A component of the initial state is NaN or infinite.
    #[error("invalid initial state: every component must be finite")]
    InitialState,
    /// Bad solver options, or the solver failed (too stiff, non-finite).
    #[error(transparent)]
    Solver(#[from] SolveError),
    /// The controller asked the run to stop (e.g. the cart hit the end of
    /// the rail); the message says why.
    #[error("{0}")]
    Stopped(String),
    /// A perturbation cannot run (its reason).
    #[error("perturbation: {0}")]
    Perturbation(String),
    /// The state left its physical bounds; the simulation keeps the last
    /// good state (the step was not taken).
    #[error("diverged at t = {t:.6} s: {why}; rolled back to the last good state")]
    Diverged {
        /// When the state left its bounds (s).
        t: f64,
        /// Which component, and how far.
        why: String,
    },
}

/// Bound on |x| (m). Beyond this or the two below the run is not physics
/// any more: the step is rolled back ([`SimError::Diverged`]).
pub(crate) const MAX_X: f64 = 1e3;
/// Bound on |ẋ| (m/s), |θ̇1| and |θ̇2| (rad/s).
pub(crate) const MAX_SPEED: f64 = 1e4;
/// Bound on |θ1| and |θ2| (rad), which are unwrapped: about 160 000 turns.
pub(crate) const MAX_ANGLE: f64 = 1e6;

/// Why `s` is not a physical state, if it is not.
pub(crate) fn unphysical(s: &State) -> Option<String> {
    let names = ["x", "ẋ", "θ1", "θ̇1", "θ2", "θ̇2"];
    let limits = [MAX_X, MAX_SPEED, MAX_ANGLE, MAX_SPEED, MAX_ANGLE, MAX_SPEED];
    let a = s.to_array();
    (0..6).find_map(|i| {
        if !a[i].is_finite() {
            Some(format!("{} became {}", names[i], a[i]))
        } else if a[i].abs() > limits[i] {
            Some(format!(
                "|{}| = {:e} exceeds {:e}",
                names[i],
                a[i].abs(),
                limits[i]
            ))
        } else {
            None
        }
    })
}

/// What one call of [`Simulation::step`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInfo {
    /// The step's continuous extension; valid from `dense.t0` to the new time.
    pub dense: Dense<6>,
    /// The time reached (the step's end, or the located event).
    pub t: f64,
    /// A controller guard crossed inside the step and the step was cut there.
    pub event: bool,
    /// The controller switched mode at `t` (false while `before_switch` runs).
    pub mode_changed: bool,
}

/// The adaptive solver [`Options::method`] chose. Both hand back the same
/// [`Step`] (with its [`Dense`] output), so everything downstream is shared.
#[derive(Clone, Debug)]
enum Solver {
    /// The default.
    Dopri5(Dopri5<6>),
    /// For tight tolerances.
    Dop853(Dop853<6>),
}

impl Solver {
    fn new(y0: [f64; 6], opts: Options) -> Result<Self, SolveError> {
        Ok(match opts.scheme {
            Scheme::Dopri5 => Self::Dopri5(Dopri5::new(0.0, y0, opts)?),
            Scheme::Dop853 => Self::Dop853(Dop853::new(0.0, y0, opts)?),
        })
    }

    fn step<F: FnMut(f64, &[f64; 6]) -> [f64; 6]>(
        &mut self,
        f: &mut F,
        t_stop: f64,
    ) -> Result<Step<6>, SolveError> {
        match self {
            Self::Dopri5(s) => s.step(f, t_stop),
            Self::Dop853(s) => s.step(f, t_stop),
        }
    }

    fn restart(&mut self, t: f64, y: [f64; 6]) {
        match self {
            Self::Dopri5(s) => s.restart(t, y),
            Self::Dop853(s) => s.restart(t, y),
        }
    }

    fn stats(&self) -> solver::Stats {
        match self {
            Self::Dopri5(s) => s.stats,
            Self::Dop853(s) => s.stats,
        }
    }

    fn reach(&self) -> f64 {
        match self {
            Self::Dopri5(s) => s.reach(),
            Self::Dop853(s) => s.reach(),
        }
    }
}

/// Plant + controller + solver. The controller is evaluated at every stage.
#[derive(Clone, Debug)]
pub struct Simulation<C: Controller> {
    params: Params,
    controller: C,
    solver: Solver,
    state: State,
    /// Time resolution of located events (s).
    event_tol: f64,
    /// The scenario's perturbations: force laws on body points.
    forces: Forces,
    /// The time of `state` (the solver may be past it after a failure).
    t_state: f64,
}

/// Edits of a running simulation's perturbations take effect on this grid
/// (s), strictly after the time reached and after every step the solver
/// has tried: a run built with the edited list from the start then takes
/// the very same steps (bit for bit), and the times read as round numbers.
pub const EDIT_GRID: f64 = 1e-3;

impl<C: Controller> Simulation<C> {
    /// Validates parameters and state, then starts at t = 0.
    pub fn new(
        params: Params,
        mut controller: C,
        initial: State,
        opts: Options,
    ) -> Result<Self, SimError> {
        params.validate()?;
        if !initial.is_finite() {
            return Err(SimError::InitialState);
        }
        let solver = Solver::new(initial.to_array(), opts)?;
        controller.start(0.0, &initial);
        Ok(Self {
            params,
            controller,
            solver,
            state: initial,
            event_tol: 1e-10,
            forces: Forces::default(),
            t_state: 0.0,
        })
    }

    /// As [`Simulation::new`], with perturbations (each validated).
    pub fn with_perturbations(
        params: Params,
        controller: C,
        initial: State,
        opts: Options,
        perturbations: Vec<Perturbation>,
    ) -> Result<Self, SimError> {
        if let Some(e) = perturbations.iter().find_map(|p| p.validate().err()) {
            return Err(SimError::Perturbation(e));
        }
        let mut sim = Self::new(params, controller, initial, opts)?;
        sim.forces = Forces::new(perturbations);
        Ok(sim)
    }

    /// The perturbations, as given and as added since.
    pub fn perturbations(&self) -> &[Perturbation] {
        self.forces.list()
    }

    /// The first instant on [`EDIT_GRID`] at which an edit of the
    /// perturbations can still act: strictly after the time reached, and
    /// after the end of every step tried so far. A step is cut at the
    /// perturbations' starts and ends it knows of, so a rejected trial, or
    /// a step cut short at an event, that ended past the time reached would
    /// have been cut at an earlier edit (a run built with the final list
    /// from the start knows it there): the run would take other steps.
    pub fn next_edit_time(&self) -> f64 {
        // A compare, not f64::max (a call to fmax in wasm).
        let reach = self.solver.reach();
        let t = if reach > self.t_state {
            reach
        } else {
            self.t_state
        };
        let mut k = libm::floor(t / EDIT_GRID) + 1.0;
        while k * EDIT_GRID <= t + 1e-6 {
            k += 1.0;
        }
        k * EDIT_GRID
    }

    /// Adds a perturbation that starts no earlier than
    /// [`Simulation::next_edit_time`] (else it is refused, naming why).
    pub fn add_perturbation(&mut self, p: Perturbation) -> Result<usize, String> {
        p.validate()?;
        let earliest = self.next_edit_time();
        if p.span().0 < earliest {
            return Err(format!(
                "{p} starts before {earliest} s, the earliest instant still ahead"
            ));
        }
        self.forces.push(p);
        Ok(self.forces.list().len() - 1)
    }

    /// Replaces the perturbations (e.g. after restoring a snapshot taken
    /// before some were added, or to drop those after a restart instant);
    /// a hold keeps its anchor if it is unchanged.
    pub fn replace_perturbations(&mut self, list: Vec<Perturbation>) {
        self.forces.replace(list);
    }

    /// Ends the (open) drag `i` at `t1`, no earlier than
    /// [`Simulation::next_edit_time`] and after its start.
    pub fn end_drag(&mut self, i: usize, t1: f64) -> Result<(), String> {
        let p = *self.forces.list().get(i).ok_or("no such perturbation")?;
        let earliest = self.next_edit_time();
        if t1 < earliest || t1 <= p.span().0 {
            return Err(format!("{p} cannot end at {t1} s"));
        }
        self.forces.end_drag(i, t1);
        Ok(())
    }

    /// What the perturbations do at the current instant: per acting one,
    /// its body, where the body is (m) and the force on it (N).
    pub fn external_forces(&self) -> Vec<(crate::model::kinematics::Body, [f64; 2], [f64; 2])> {
        let mut f = self.forces.clone();
        f.begin(&self.params, self.t_state, &self.state);
        f.forces(&self.params, &self.state).collect()
    }

    /// The time of [`Simulation::state`] (s).
    pub fn t(&self) -> f64 {
        self.t_state
    }

    /// The current state (the last good one after a failed step).
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The plant's parameters (the controller may believe others).
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The controller, for its mode, events and method.
    pub fn controller(&self) -> &C {
        &self.controller
    }

    /// Changes the controller (e.g. its gains) at the current instant; the
    /// integrator restarts on the new right-hand side.
    pub fn modify_controller<R>(&mut self, f: impl FnOnce(&mut C) -> R) -> R {
        let r = f(&mut self.controller);
        self.solver.restart(self.t(), self.state.to_array());
        r
    }

    /// The solver's step and evaluation counters.
    pub fn stats(&self) -> solver::Stats {
        self.solver.stats()
    }

    /// The controller's output at the current instant.
    pub fn output(&self) -> Output {
        self.controller.output(self.t(), &self.state)
    }

    /// A sample at the current instant.
    pub fn sample(&self) -> Sample {
        self.sample_at(self.t(), &self.state)
    }

    /// A sample of the current mode at (t, s), e.g. interpolated in a step.
    pub fn sample_at(&self, t: f64, s: &State) -> Sample {
        let out = self.controller.output(t, s);
        Sample {
            t,
            state: *s,
            u: out.u,
            e2: energy::e2(&self.params, s),
            mode: self.controller.mode(),
            law: out.law,
            estimate_error: self.controller.estimate_error(t, s),
        }
    }

    /// One accepted step, ending no later than `t_stop`, cut short at a
    /// controller event; then the controller may switch mode.
    pub fn step(&mut self, t_stop: f64) -> Result<StepInfo, SimError> {
        self.step_observed(t_stop, |_, _| {})
    }

    /// As [`Simulation::step`], calling `before_switch` once the state has
    /// reached the step's end but before the controller switches mode: it
    /// sees the step under the law that drove it (for resampling the dense
    /// output, or for the row on the old side of a switch).
    pub fn step_observed(
        &mut self,
        t_stop: f64,
        before_switch: impl FnOnce(&Self, &StepInfo),
    ) -> Result<StepInfo, SimError> {
        // Borrowed, not copied (a copy is a `memory.copy` call in wasm).
        let params = &self.params;
        // What acts over this step: a step never crosses a perturbation's
        // start or end, nor a breakpoint of the inputs (a sample).
        self.forces.begin(params, self.t_state, &self.state);
        let boundary = self.forces.boundary_after(self.t_state);
        let t_stop = t_stop.min(self.controller.breakpoint()).min(boundary);
        let (ctrl, forces) = (&self.controller, &self.forces);
        let pushed = forces.any();
        let mut rhs = |t: f64, y: &[f64; 6]| {
            let terms = Terms::new(params, &State::from_array(*y));
            let u = ctrl.output_given(t, &terms.state, &terms).u;
            let mut d = [0.0; 3];
            if pushed {
                forces.add_to(params, &terms.state, &mut d);
            }
            dynamics::derivative(&terms, u, d)
        };
        let step = self.solver.step(&mut rhs, t_stop)?;
        let ga = ctrl.guards(step.t0, &State::from_array(step.y0));
        let gb = ctrl.guards(step.t1, &State::from_array(step.y1));
        // The earliest located crossing of any guard ends the step.
        let mut first: Option<(f64, [f64; 6])> = None;
        for i in 0..MAX_GUARDS {
            if solver::crosses(ga[i], gb[i]) {
                let mut g = |t: f64, y: &[f64; 6]| ctrl.guards(t, &State::from_array(*y))[i];
                let (te, ye) = solver::locate(&step.dense, &mut g, ga[i], gb[i], self.event_tol);
                if first.is_none_or(|(tf, _)| te < tf) {
                    first = Some((te, ye));
                }
            }
        }
        let (t, y, event) = match first {
            Some((te, ye)) => (te, ye, true),
            None => (step.t1, step.y1, false),
        };
        let state = State::from_array(y);
        if let Some(why) = unphysical(&state) {
            // Roll back: the solver restarts from the last good state.
            self.solver.restart(self.t_state, self.state.to_array());
            return Err(SimError::Diverged { t, why });
        }
        self.state = state;
        self.t_state = t;
        // At a perturbation's start or end the force jumps: a new start.
        if event || t >= boundary {
            self.solver.restart(t, y);
        }
        let mut info = StepInfo {
            dense: step.dense,
            t,
            event,
            mode_changed: false,
        };
        before_switch(self, &info);
        info.mode_changed = self.controller.update(t, &state);
        if info.mode_changed && !event {
            self.solver.restart(t, y);
        }
        Ok(info)
    }

    /// Steps until `t_end` is reached exactly, calling `on_step` after each.
    pub fn run_until(
        &mut self,
        t_end: f64,
        mut on_step: impl FnMut(&Self, &StepInfo),
    ) -> Result<(), SimError> {
        while self.t() < t_end {
            let info = self.step(t_end)?;
            on_step(self, &info);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Preset;

    #[test]
    fn a_state_is_unphysical_just_past_its_bounds() {
        let limits = [MAX_X, MAX_SPEED, MAX_ANGLE, MAX_SPEED, MAX_ANGLE, MAX_SPEED];
        for (i, limit) in limits.into_iter().enumerate() {
            let with = |v: f64| {
                let mut a = [0.0; 6];
                a[i] = v;
                unphysical(&State::from_array(a))
            };
            assert_eq!(with(limit), None, "component {i} at its bound");
            assert_eq!(with(-limit), None, "component {i} at its bound");
            let past = with(-limit * (1.0 + 1e-12)).expect("past the bound");
            assert!(past.contains("exceeds"), "{past}");
            let nan = with(f64::NAN).expect("NaN");
            assert!(nan.contains("became NaN"), "{nan}");
        }
    }

    #[test]
    fn each_step_starts_where_the_last_ended_through_events_and_switches() {
        // The swing-up's guards cut steps at located events and its
        // switches restart the solver: the next step starts at that instant
        // and state, not at the end of the step tried.
        let mut sim = Preset::Paper.scenario().build().unwrap();
        let (mut t, mut y) = (sim.t(), sim.state().to_array());
        let (mut steps, mut events, mut switches) = (0, 0, 0);
        while sim.t() < 3.0 {
            let info = sim.step(3.0).unwrap();
            assert_eq!(info.dense.t0, t, "step {steps}");
            let y0 = info.dense.eval(t);
            assert!((0..6).all(|i| (y0[i] - y[i]).abs() < 1e-12), "step {steps}");
            (t, y) = (info.t, sim.state().to_array());
            steps += 1;
            events += usize::from(info.event);
            switches += usize::from(info.mode_changed);
        }
        assert!(
            events > 0 && switches > 0,
            "{events} events, {switches} switches"
        );
        let stats = sim.stats();
        assert_eq!(stats.accepted, steps);
        assert!(stats.evaluations >= 6 * steps, "{stats:?}");
    }

    #[test]
    fn an_edit_acts_on_the_millisecond_grid_at_least_a_microsecond_ahead() {
        let mut sim = Preset::Paper.scenario().build().unwrap();
        assert_eq!(sim.next_edit_time(), EDIT_GRID);
        let rig = Preset::Rig.scenario();
        assert_eq!(
            rig.build().unwrap().params(),
            &rig.params,
            "the plant's, friction and all"
        );
        for (stop, next) in [(5e-3 - 0.5e-6, 6e-3), (7e-3 - 2e-6, 7e-3)] {
            while sim.t() < stop {
                sim.step(stop).unwrap();
            }
            let got = sim.next_edit_time();
            assert!((got - next).abs() < 1e-12, "at {} s: {got}", sim.t());
        }
    }

    #[test]
    fn a_drag_pulls_its_body_towards_the_target_until_it_ends_ahead() {
        use crate::model::kinematics::{points, Body};
        let mut sim = Preset::Paper.scenario().build().unwrap();
        let t0 = sim.next_edit_time();
        let target = [0.3, 0.1];
        let drag = Perturbation::Drag {
            body: Body::Tip2,
            t0,
            t1: f64::INFINITY,
            x: target[0],
            y: target[1],
        };
        let i = sim.add_perturbation(drag).unwrap();
        assert!(sim.external_forces().is_empty(), "not begun");
        assert!(sim.end_drag(i, t0).is_err(), "ends where it starts");
        while sim.t() < t0 + 0.01 {
            sim.step(t0 + 0.01).unwrap();
        }
        let acting = sim.external_forces();
        assert_eq!(acting.len(), 1);
        let (body, at, f) = acting[0];
        let tip = Body::Tip2.at(&points(sim.params(), sim.state()));
        assert_eq!((body, at), (Body::Tip2, tip));
        let towards = [target[0] - tip[0], target[1] - tip[1]];
        assert!(
            f[0] * towards[0] + f[1] * towards[1] > 0.0,
            "{f:?} against {towards:?}"
        );
        // It ends no earlier than the next edit instant.
        let earliest = sim.next_edit_time();
        assert!(sim.end_drag(i, earliest - 1e-4).is_err());
        assert!(sim.end_drag(i + 1, earliest).is_err(), "no such drag");
        sim.end_drag(i, earliest).unwrap();
        assert_eq!(sim.perturbations()[i].span(), (t0, earliest));
    }

    /// No input until `at`, then `u` N on the cart: a timed switch at a
    /// step's end, no event; and two guards that cross at `events`.
    #[derive(Clone, Debug)]
    struct Timed {
        at: f64,
        u: f64,
        on: bool,
        events: [f64; 2],
    }

    impl Controller for Timed {
        fn output(&self, _t: f64, _s: &State) -> Output {
            let law = crate::control::Law::CONSTANT;
            Output {
                u: [if self.on { self.u } else { 0.0 }, 0.0],
                law,
            }
        }
        fn guards(&self, t: f64, _s: &State) -> [f64; MAX_GUARDS] {
            let mut g = [1.0; MAX_GUARDS];
            (g[0], g[1]) = (t - self.events[0], t - self.events[1]);
            g
        }
        fn breakpoint(&self) -> f64 {
            if self.on {
                f64::INFINITY
            } else {
                self.at
            }
        }
        fn update(&mut self, t: f64, _s: &State) -> bool {
            let switch = !self.on && t >= self.at;
            self.on |= switch;
            switch
        }
        fn mode(&self) -> crate::control::ModeId {
            crate::control::ModeId::PASSIVE
        }
    }

    fn timed(events: [f64; 2]) -> Simulation<Timed> {
        let c = Timed {
            at: 0.5,
            u: 10.0,
            on: false,
            events,
        };
        Simulation::new(Params::paper(), c, State::hanging(), Options::default()).unwrap()
    }

    #[test]
    fn of_two_guards_crossing_in_one_step_the_earlier_event_ends_it() {
        // At rest the steps grow to h_max (50 ms, from 0.25 s to 0.3 s):
        // both cross inside one.
        for events in [[0.28, 0.27], [0.27, 0.28]] {
            let mut sim = timed(events);
            let mut seen = Vec::new();
            while sim.t() < 0.4 {
                let info = sim.step(0.4).unwrap();
                if info.event {
                    seen.push(info.t);
                }
            }
            assert_eq!(seen.len(), 2, "{events:?}: {seen:?}");
            assert!(
                (seen[0] - 0.27).abs() < 1e-9 && (seen[1] - 0.28).abs() < 1e-9,
                "{seen:?}"
            );
        }
    }

    #[test]
    fn after_a_switch_at_a_steps_end_the_next_step_starts_on_the_new_law() {
        // The step after the 0.5 s switch starts with ẍ under 10 N, not
        // under the old law's nothing (the solver restarted, its first stage
        // recomputed).
        let mut sim = timed([10.0, 10.0]);
        while sim.t() < 0.5 {
            let info = sim.step(1.0).unwrap();
            assert!(!info.event);
        }
        assert_eq!(sim.t(), 0.5);
        let s = *sim.state();
        let want = Terms::new(sim.params(), &s).accel(10.0, 0.0)[0];
        let info = sim.step(1.0).unwrap();
        let dt = 1e-7;
        let (a, b) = (info.dense.eval(0.5), info.dense.eval(0.5 + dt));
        let slope = (b[1] - a[1]) / dt;
        assert!(
            (slope - want).abs() < 1e-3 * want.abs(),
            "{slope} against {want}"
        );
    }

    #[test]
    fn between_events_a_step_costs_six_evaluations() {
        // DOPRI5's last stage is the next step's first (FSAL): no restart
        // without a switch, an event or a perturbation's edge.
        let mut sim = timed([10.0, 10.0]);
        for (from, to) in [(0.1, 0.45), (0.6, 0.95)] {
            while sim.t() < from {
                sim.step(1.0).unwrap();
            }
            let a = sim.stats();
            while sim.t() < to {
                let info = sim.step(to).unwrap();
                assert!(!info.event && !info.mode_changed);
            }
            let b = sim.stats();
            let tried = (b.accepted - a.accepted) + (b.rejected - a.rejected);
            assert!(tried >= 5, "{tried} steps");
            assert_eq!(b.evaluations - a.evaluations, 6 * tried, "from {from} s");
        }
    }
}
