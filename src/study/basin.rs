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
