//! The basin of attraction: seeded random starts from a box of states, each
//! run to its horizon through the same loop as `dipc simulate`
//! ([`crate::sim::outcome()`]), summarised as stabilised or not, and as a
//! run-away if link 2's energy grew far beyond where it started.

use super::rng::Uniform;

use super::robustness::Balance;
use crate::model::{energy, State};
use crate::sim::outcome::observed;
use crate::sim::Outcome;
use crate::sim::Scenario;

/// The box starts are drawn from: angles anywhere, |x| ≤ x, |ẋ| ≤ xd,
/// |θ̇1| ≤ th1d, |θ̇2| ≤ th2d (m, m/s, rad/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StartBox {
    /// Largest |x| of a start (m).
    pub x: f64,
    /// Largest |ẋ| (m/s).
    pub xd: f64,
    /// Largest |θ̇1| (rad/s).
    pub th1d: f64,
    /// Largest |θ̇2| (rad/s), link 2 relative to link 1.
    pub th2d: f64,
}

impl Default for StartBox {
    /// The recovery box of the issue that asked for it: a hard push from
    /// anywhere, cart near the middle of a ±0.5 m rail.
    fn default() -> Self {
        Self {
            x: 0.3,
            xd: 1.0,
            th1d: 10.0,
            th2d: 40.0,
        }
    }
}

impl StartBox {
    /// `n` starts from `seed`, uniform in the box (angles in [−π, π)); the
    /// same seed gives the same starts on every target.
    pub fn starts(&self, seed: u64, n: usize) -> Vec<State> {
        let mut rng = Uniform::new(seed);
        let mut u = move || rng.draw();
        let pi = std::f64::consts::PI;
        (0..n)
            .map(|_| {
                let mut sym = |h: f64| h * (2.0 * u() - 1.0);
                State::from_array([
                    sym(self.x),
                    sym(self.xd),
                    sym(pi),
                    sym(self.th1d),
                    sym(pi),
                    sym(self.th2d),
                ])
            })
            .collect()
    }
}

/// One start and how its run went.
#[derive(Clone, Debug, PartialEq)]
pub struct BasinRun {
    /// The initial state of this run.
    pub start: State,
    /// E2 at the start (J).
    pub e2_start: f64,
    /// How the run went: metrics, manoeuvres, error.
    pub outcome: Outcome,
    /// The scorecard's "balanced" over the run's last 2 s (its test under
    /// noise; for a rig with sensors the verdict that can be met).
    pub balanced: bool,
}

impl BasinRun {
    /// Stabilised at the horizon, without an error ([`Outcome::stabilised`]).
    pub fn stabilised(&self) -> bool {
        self.outcome.stabilised()
    }

    /// E2 rose above 2·max(E2 at the start, E2T) + 0.1 J.
    pub fn runaway(&self) -> bool {
        let m = self.outcome.metrics.as_ref();
        m.is_some_and(|m| m.max_e2 > runaway_level(self.e2_start, self.outcome.e2_target))
    }
}

/// The E2 (J) above which a run counts as a run-away.
pub fn runaway_level(e2_start: f64, e2_target: f64) -> f64 {
    2.0 * e2_start.max(e2_target) + 0.1
}

/// Runs `base` from `start` (the base's own initial state is replaced).
pub fn run_from(base: &Scenario, start: State) -> BasinRun {
    let b = Scenario {
        initial: start,
        ..base.clone()
    };
    let mut balance = Balance::new(b.t_end);
    let outcome = observed(&b, |s| balance.observe(s));
    BasinRun {
        start,
        e2_start: energy::e2(&base.params, &start),
        balanced: outcome.error.is_none() && balance.balanced(),
        outcome,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::ControllerKind;
    use crate::sim::{Metrics, Preset};

    /// Starts fill the box (every component inside it, the extremes near
    /// its faces, angles over the whole turn), the same for a seed and
    /// different for another.
    #[test]
    fn starts_fill_the_box() {
        let b = StartBox::default();
        let starts = b.starts(7, 2000);
        assert_eq!(starts.len(), 2000);
        let half = [
            b.x,
            b.xd,
            std::f64::consts::PI,
            b.th1d,
            std::f64::consts::PI,
            b.th2d,
        ];
        for (i, h) in half.iter().enumerate() {
            let v: Vec<f64> = starts.iter().map(|s| s.to_array()[i]).collect();
            assert!(v.iter().all(|x| x.abs() <= *h), "[{i}] outside ±{h}");
            let (lo, hi) = v
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
            assert!(lo < -0.99 * h && hi > 0.99 * h, "[{i}] {lo}..{hi} of ±{h}");
        }
        assert_eq!(b.starts(7, 5), starts[..5]);
        assert_ne!(b.starts(8, 5), starts[..5]);
    }

    /// A run-away: the run's peak E2 past twice the larger of its start's
    /// and the target, plus 0.1 J.
    #[test]
    fn a_runaway_is_a_peak_past_its_level() {
        assert_eq!(runaway_level(0.3, 0.62), 2.0 * 0.62 + 0.1);
        assert_eq!(runaway_level(0.9, 0.62), 2.0 * 0.9 + 0.1);
        let run = |max_e2: f64| {
            let mut m = Metrics::new(0.01);
            m.max_e2 = max_e2;
            BasinRun {
                start: State::hanging(),
                e2_start: 0.3,
                outcome: Outcome {
                    metrics: Some(m),
                    n_maneuvers: 0,
                    t_energy: None,
                    e2_target: 0.62,
                    end: None,
                    error: None,
                },
                balanced: false,
            }
        };
        let level = runaway_level(0.3, 0.62);
        assert!(run(level + 1e-9).runaway());
        assert!(!run(level).runaway());
        assert!(!run(level + 1e-9).stabilised(), "a peak is not a balance");
    }

    /// A run from a start replaces the base's initial state: from near the
    /// top it balances at once and is stabilised and balanced; the passive
    /// plant from the same start falls, neither.
    #[test]
    fn a_run_starts_where_it_is_told() {
        let mut base = Preset::Paper.scenario();
        base.t_end = 10.0;
        let mut top = State::upright();
        top.th2 = 0.05;
        let r = run_from(&base, top);
        assert_eq!(r.start, top);
        assert_eq!(r.e2_start, energy::e2(&base.params, &top));
        assert!(
            r.stabilised() && r.balanced && !r.runaway(),
            "{:?}",
            r.outcome
        );
        let caught = r.outcome.metrics.as_ref().and_then(|m| m.t_lqr);
        assert!(
            caught.is_some_and(|t| t < 0.5),
            "caught near the top: {caught:?}"
        );
        base.controller = ControllerKind::PASSIVE;
        let r = run_from(&base, top);
        assert!(!r.stabilised() && !r.balanced && r.outcome.error.is_none());
    }
}
