//! Headline metrics of a run, gathered as it goes.
//!
//! "True" peaks are taken over every accepted step end and both sides of
//! every located switch — braking inputs peak right at brake onset, so the
//! switch instants matter. "Sampled" peaks are the same inputs read on a
//! uniform grid (default 10 ms) through the dense output, as a plot sampled
//! at that rate would show them (docs/design.md §3 item 7).

use super::{Sample, StepInfo};
use crate::control::Controller;
use crate::model::State;

use super::Simulation;

/// Distance from the upright (rad, rad/s, m) inside which a run counts as
/// stabilised.
pub const STABLE_TOL: f64 = 1e-2;

/// How long (s) before its last sample a run must have come within
/// [`STABLE_TOL`] (and stayed) to count as stabilised: a run that reaches
/// the tolerance only at its last sample would pass or fail a re-run on a
/// rounding.
pub const SETTLED_FOR: f64 = 0.5;

/// At most this many catch times are kept (an hour of pushes fits).
pub const MAX_CATCHES: usize = 4096;

/// The headline numbers of one run, updated sample by sample so no trace
/// needs keeping.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Metrics {
    /// True peak |u1| (N): step ends and both sides of every switch.
    pub max_abs_u1: f64,
    /// True peak |u2| (N·m).
    pub max_abs_u2: f64,
    /// Peak |u1| (N) on the `sample_dt` grid: what a plot at that rate shows.
    pub max_abs_u1_sampled: f64,
    /// Peak |u2| (N·m) on the `sample_dt` grid.
    pub max_abs_u2_sampled: f64,
    /// Grid spacing of the sampled peaks (s).
    pub sample_dt: f64,
    /// Largest |x| (m) over the whole run: the half-rail it needed.
    pub max_abs_x: f64,
    /// Largest |x| before LQR first took over.
    pub max_abs_x_swingup: f64,
    /// First time LQR took over.
    pub t_lqr: Option<f64>,
    /// Every time LQR took over (the first is `t_lqr`); a re-catch after a
    /// push adds one. At most [`MAX_CATCHES`] are kept.
    pub catches: Vec<f64>,
    /// The largest E2 seen (J): a run-away shows here.
    pub max_e2: f64,
    /// Since when the state has stayed within [`STABLE_TOL`] of the upright.
    pub stable_since: Option<f64>,
    /// The time of the last sample observed (s): the horizon, once a run ended.
    pub t_last: f64,
    /// The actuators' work so far, ∫ |u1·ẋ| + |u2·θ̇1| dt by the trapezoid
    /// over the observed samples (J).
    pub work: f64,
    /// The last sample's time and actuator power, for the next trapezoid.
    last_power: Option<(f64, f64)>,
    next_grid: u64,
    /// The last observed sample was in LQR.
    in_lqr: bool,
}

impl Metrics {
    /// Nothing observed yet. `sample_dt` (s) must be positive and finite, or
    /// [`Metrics::observe_grid`] never returns.
    pub fn new(sample_dt: f64) -> Self {
        // A grid of no spacing would never advance (observe_grid would spin).
        assert!(
            sample_dt.is_finite() && sample_dt > 0.0,
            "the peak grid's spacing must be positive, got {sample_dt}"
        );
        Self {
            max_abs_u1: 0.0,
            max_abs_u2: 0.0,
            max_abs_u1_sampled: 0.0,
            max_abs_u2_sampled: 0.0,
            sample_dt,
            max_abs_x: 0.0,
            max_abs_x_swingup: 0.0,
            t_lqr: None,
            catches: Vec::new(),
            max_e2: f64::NEG_INFINITY,
            stable_since: None,
            t_last: f64::NEG_INFINITY,
            work: 0.0,
            last_power: None,
            next_grid: 0,
            in_lqr: false,
        }
    }

    /// Every distinct sample: step ends and both sides of a switch.
    pub fn observe(&mut self, s: &Sample) {
        self.t_last = s.t;
        let power = (s.u[0] * s.state.xd).abs() + (s.u[1] * s.state.th1d).abs();
        if let Some((t0, p0)) = self.last_power {
            self.work += 0.5 * (p0 + power) * (s.t - t0);
        }
        self.last_power = Some((s.t, power));
        self.max_abs_u1 = self.max_abs_u1.max(s.u[0].abs());
        self.max_abs_u2 = self.max_abs_u2.max(s.u[1].abs());
        self.max_abs_x = self.max_abs_x.max(s.state.x.abs());
        self.max_e2 = self.max_e2.max(s.e2);
        let in_lqr = s.law.balances();
        if in_lqr && !self.in_lqr && self.catches.len() < MAX_CATCHES {
            self.catches.push(s.t);
        }
        self.in_lqr = in_lqr;
        if in_lqr {
            self.t_lqr.get_or_insert(s.t);
        } else if self.t_lqr.is_none() {
            self.max_abs_x_swingup = self.max_abs_x_swingup.max(s.state.x.abs());
        }
        if near_upright(&s.state) {
            self.stable_since.get_or_insert(s.t);
        } else {
            self.stable_since = None;
        }
    }

    /// The grid points inside a step, read before the mode switch so the
    /// law that drove the step is the one evaluated.
    pub fn observe_grid<C: Controller>(&mut self, sim: &Simulation<C>, info: &StepInfo) {
        loop {
            let t = self.next_grid as f64 * self.sample_dt;
            if t > info.t {
                break;
            }
            let s = State::from_array(info.dense.eval(t.max(info.dense.t0)));
            let u = sim.controller().output(t, &s).u;
            self.max_abs_u1_sampled = self.max_abs_u1_sampled.max(u[0].abs());
            self.max_abs_u2_sampled = self.max_abs_u2_sampled.max(u[1].abs());
            self.next_grid += 1;
        }
    }

    /// Stabilised, the one meaning every study and view uses (the
    /// scorecard's success under noise is its own, beside it): within
    /// [`STABLE_TOL`] of the upright in every component from some time until
    /// the last sample, that time at least [`SETTLED_FOR`] before it.
    pub fn stabilised(&self) -> bool {
        self.stable_since
            .is_some_and(|t| t <= self.t_last - SETTLED_FOR)
    }
}

/// Within [`STABLE_TOL`] of the upright equilibrium in every component.
pub fn near_upright(s: &State) -> bool {
    s.upright_error().iter().all(|v| v.abs() < STABLE_TOL)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{Law, ModeId};

    /// A sample at `t` with the upright error `e` (x, ẋ, θ1, θ̇1, θ2, θ̇2).
    fn at(t: f64, e: [f64; 6]) -> Sample {
        let mut s = e;
        s[2] += std::f64::consts::FRAC_PI_2;
        Sample {
            t,
            state: State::from_array(s),
            u: [0.0; 2],
            e2: 0.0,
            mode: ModeId::PASSIVE,
            law: Law::LQR,
            estimate_error: None,
        }
    }

    /// Metrics of samples every 10 ms to `t_last`, all within `inside` of
    /// the upright but `component` at `off` from `from` on.
    fn stabilised(component: usize, off: f64, from: f64, t_last: f64) -> bool {
        let mut m = Metrics::new(0.01);
        let n = (t_last / 0.01).round() as usize;
        for k in 0..=n {
            let t = k as f64 * 0.01;
            let mut e = [0.0; 6];
            e[component] = if t >= from - 1e-9 { off } else { 0.5 };
            m.observe(&at(t, e));
        }
        m.stabilised()
    }

    #[test]
    fn stabilised_means_within_a_hundredth_for_half_a_second_before_the_end() {
        for c in 0..6 {
            // Within 1e-2 in every component (just inside, just outside).
            assert!(stabilised(c, 0.0099, 1.0, 2.0), "component {c} at 0.0099");
            assert!(!stabilised(c, 0.0101, 1.0, 2.0), "component {c} at 0.0101");
            assert!(
                !stabilised(c, 0.01, 1.0, 2.0),
                "component {c}: within means below"
            );
            assert!(
                !stabilised(c, -0.0101, 1.0, 2.0),
                "component {c} at −0.0101"
            );
        }
        // From 0.5 s before the last sample at least.
        assert!(stabilised(0, 0.0, 1.0, 1.5));
        assert!(!stabilised(0, 0.0, 1.0, 1.49));
        // Once out again, the clock starts over.
        let mut m = Metrics::new(0.01);
        for k in 0..=300 {
            let t = k as f64 * 0.01;
            let e = if k == 200 {
                [0.02, 0.0, 0.0, 0.0, 0.0, 0.0]
            } else {
                [0.0; 6]
            };
            m.observe(&at(t, e));
        }
        assert_eq!(m.stable_since, Some(201.0 * 0.01));
        assert!(m.stabilised(), "2.01 ≤ 3 − 0.5");
        assert_eq!(STABLE_TOL, 1e-2);
        assert_eq!(SETTLED_FOR, 0.5);
    }

    #[test]
    fn at_most_4096_catches_are_kept() {
        let mut m = Metrics::new(0.01);
        for k in 0..2 * MAX_CATCHES + 10 {
            let mut s = at(k as f64 * 0.01, [0.0; 6]);
            s.law = if k % 2 == 0 { Law::LQR } else { Law::NONE };
            m.observe(&s);
        }
        assert_eq!(m.catches.len(), 4096);
        assert_eq!(MAX_CATCHES, 4096);
    }

    #[test]
    fn catches_peaks_and_work_are_what_the_samples_say() {
        let mut m = Metrics::new(0.01);
        let mut s = at(0.0, [0.1, 1.0, 0.0, 2.0, 0.0, 0.0]);
        (s.u, s.law) = ([3.0, -4.0], Law::NONE);
        m.observe(&s);
        let mut s2 = at(0.5, [-0.3, 1.0, 0.0, 2.0, 0.0, 0.0]);
        s2.u = [-5.0, 1.0];
        m.observe(&s2);
        let mut s3 = at(2.0, [0.2, 0.0, 0.0, 0.0, 0.0, 0.0]);
        s3.law = Law::NONE;
        m.observe(&s3);
        m.observe(&at(3.0, [0.0; 6]));
        assert_eq!((m.max_abs_u1, m.max_abs_u2, m.max_abs_x), (5.0, 4.0, 0.3));
        assert_eq!(m.t_lqr, Some(0.5));
        assert_eq!(m.catches, vec![0.5, 3.0], "each entry into a balancing law");
        assert_eq!(m.max_abs_x_swingup, 0.1, "before the first catch only");
        // Power |u1 ẋ| + |u2 θ̇1|: 3 + 8 = 11 W at 0 s, 5 + 2 = 7 W at 0.5 s,
        // then 0 at 2 s and 3 s: trapezoids of 0.5 s and 1.5 s.
        assert!(
            (m.work - (0.5 * 18.0 * 0.5 + 0.5 * 7.0 * 1.5)).abs() < 1e-12,
            "{}",
            m.work
        );
    }

    /// Inputs cos(10πt) and sin(10πt): ±1 on a 0.1 s grid, and 0 there.
    struct Wave;

    impl Controller for Wave {
        fn output(&self, t: f64, _s: &State) -> crate::control::Output {
            let w = 10.0 * std::f64::consts::PI * t;
            crate::control::Output {
                u: [w.cos(), w.sin()],
                law: Law::CONSTANT,
            }
        }

        fn mode(&self) -> ModeId {
            ModeId::CONSTANT
        }
    }

    #[test]
    fn sampled_peaks_are_read_on_their_grid() {
        use crate::sim::{run, Simulation};
        let p = crate::model::Params::paper();
        let mut sim =
            Simulation::new(p, Wave, State::hanging(), crate::solver::Options::default()).unwrap();
        let mut m = Metrics::new(0.1);
        run::run(&mut sim, 1.0, &mut m, run::Rows::Steps, |_| {}).unwrap();
        assert!(
            (m.max_abs_u1_sampled - 1.0).abs() < 1e-12,
            "{}",
            m.max_abs_u1_sampled
        );
        assert!(
            m.max_abs_u2_sampled < 1e-12,
            "sin on the grid: {}",
            m.max_abs_u2_sampled
        );
        // The true peaks, at the steps' ends, see the sine's peaks.
        assert!(m.max_abs_u2 > 0.9, "{}", m.max_abs_u2);
        // A grid of 0.1 s to 1 s: eleven points, none skipped or repeated.
        assert_eq!(m.next_grid, 11);
    }
}
