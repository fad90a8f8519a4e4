//! The largest push the balance takes: the scenario is run until it rests
//! balanced, then pushed at a body with ever larger impulses, each from a
//! copy of that instant. A push is taken when the closed loop answers it
//! without leaving the mode it balanced in (the method's own exit tests:
//! for the swing-up, LQR's catch region and energy band; a hand noticed is
//! a switch too) and without the run stopping (the rail's end, a
//! divergence), and is back within the stabilised box ([`near_upright`])
//! when the response window ends. The actuators' limits act as in the run.
//! The largest taken impulse is found by bisection to [`RESOLUTION`].

use crate::control::Controller;
use crate::model::kinematics::Body;
use crate::sim::metrics::near_upright;
use crate::sim::{Perturbation, Run, Scenario};

/// The bisection stops once the bracket is this narrow (N·s).
pub const RESOLUTION: f64 = 0.01;
/// How long a push's response is watched (s): the paper's LQR brings the
/// cart back from a 0.05 N·s push on tip 2 (0.64 m away) in about 5.5 s.
pub const RESPONSE: f64 = 10.0;
/// The run must have been in the stabilised box this long to count as
/// resting (s): twice the metrics' settled time.
pub const REST_FOR: f64 = 1.0;
/// The latest the run may come to rest (s).
pub const REST_BY: f64 = 60.0;
/// The largest impulse tried (N·s): a balance that takes it is reported
/// as taking at least this.
pub const MAX_PUSH: f64 = 20.0;
/// The first impulse tried (N·s); the bracket doubles from it.
const FIRST_TRY: f64 = 0.05;

/// What the bisection found.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PushMargin {
    /// Where the pushes act.
    pub body: Body,
    /// The largest impulse taken (N·s), within [`RESOLUTION`] of the
    /// smallest refused one (or [`MAX_PUSH`] if none was refused).
    pub taken: f64,
    /// The smallest impulse refused (N·s); `None` if [`MAX_PUSH`] was taken.
    pub refused: Option<f64>,
    /// Why the last refused impulse was refused.
    pub why: Option<String>,
    /// When the pushes start (s): the run rests balanced from then on.
    pub at: f64,
    /// Runs simulated (the rest run and each push).
    pub runs: usize,
}

/// The largest horizontal impulse (N·s, along +x) at `body` that the
/// balance of `scn` takes at rest. The scenario's own perturbations are
/// left out: the margin is the balance's, not a run's. Errors if the run
/// does not build or never rests balanced by [`REST_BY`].
pub fn largest_push(scn: &Scenario, body: Body) -> Result<PushMargin, String> {
    let clean = Scenario {
        perturbations: Vec::new(),
        ..scn.clone()
    };
    let mut sim = clean.build().map_err(|e| e.to_string())?;
    let at = rest(&mut sim, REST_BY)?;
    let mut runs = 1;
    let mut why = None;
    let mut taken_at = |j: f64| {
        runs += 1;
        match refusal(&sim, body, j) {
            None => true,
            Some(w) => {
                why = Some(w);
                false
            }
        }
    };
    // Bracket: lo taken (zero is the rest itself), hi refused.
    let (mut lo, mut hi) = (0.0, None);
    let mut j = FIRST_TRY;
    while hi.is_none() && lo < MAX_PUSH {
        if taken_at(j) {
            lo = j;
            j = (2.0 * j).min(MAX_PUSH);
        } else {
            hi = Some(j);
        }
    }
    if let Some(mut h) = hi {
        while h - lo > RESOLUTION {
            let mid = 0.5 * (lo + h);
            if taken_at(mid) {
                lo = mid;
            } else {
                h = mid;
            }
        }
        hi = Some(h);
    }
    Ok(PushMargin {
        body,
        taken: lo,
        refused: hi,
        why,
        at,
        runs,
    })
}

/// Runs `sim` until it has rested in the stabilised box for [`REST_FOR`]
/// (at `by` at the latest); returns that instant.
pub fn rest(sim: &mut Run, by: f64) -> Result<f64, String> {
    let mut since = None;
    while sim.t() < by {
        sim.step(by).map_err(|e| e.to_string())?;
        if !near_upright(sim.state()) {
            since = None;
        } else if sim.t() - *since.get_or_insert(sim.t()) >= REST_FOR {
            return Ok(sim.t());
        }
    }
    Err(format!(
        "the run never rests balanced by {by} s (within the stabilised box for {REST_FOR} s): no balance to push"
    ))
}

/// Whether the balance at `rest` (a run resting balanced, see [`rest`])
/// takes an impulse `j` at `body` pushed at the first instant an edit may
/// take effect: `None` if it does, else why not.
pub fn refusal(rest: &Run, body: Body, j: f64) -> Option<String> {
    let mut sim = rest.clone();
    let balance = sim.controller().mode();
    let t = sim.next_edit_time();
    if let Err(e) = sim.add_perturbation(Perturbation::Push { body, t, j }) {
        return Some(e);
    }
    let end = t + RESPONSE;
    while sim.t() < end {
        if let Err(e) = sim.step(end) {
            return Some(format!("the run stopped at {:.3} s: {e}", sim.t()));
        }
        let mode = sim.controller().mode();
        if mode != balance {
            return Some(format!("{balance} gave way to {mode} at {:.3} s", sim.t()));
        }
    }
    (!near_upright(sim.state()))
        .then(|| format!("not back in the stabilised box {RESPONSE} s after"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::State;
    use crate::sim::{metrics::STABLE_TOL, Preset};

    /// The paper's scenario started near the top: LQR balances at once.
    fn near_top() -> Scenario {
        let mut scn = Preset::Paper.scenario();
        let mut s = State::upright();
        s.th2 = 0.5 * STABLE_TOL;
        scn.initial = s;
        scn
    }

    /// At rest: the instant returned is where the run stands, in the
    /// stabilised box, REST_FOR (to within a step) after the run last
    /// entered it (a probe of the same run watches every step). A run that
    /// never rests says so.
    #[test]
    fn a_run_rests_once_in_the_box_for_its_time() {
        let scn = near_top();
        let mut sim = scn.build().unwrap();
        let at = rest(&mut sim, REST_BY).unwrap();
        assert_eq!(at, sim.t());
        assert!(near_upright(sim.state()));
        let mut probe = scn.build().unwrap();
        let mut since = None;
        while probe.t() < at + 5.0 {
            probe.step(at + 5.0).unwrap();
            match (near_upright(probe.state()), since) {
                (false, _) => since = None,
                (true, None) => since = Some(probe.t()),
                _ => {}
            }
        }
        let entered = since.expect("balanced from then on");
        assert!(
            at >= entered + REST_FOR && at < entered + REST_FOR + 0.05,
            "{at}, entered {entered}"
        );
        let mut fall = near_top();
        fall.controller = crate::control::ControllerKind::PASSIVE;
        fall.initial.th2 = 0.05;
        let e = rest(&mut fall.build().unwrap(), 3.0).unwrap_err();
        assert!(e.contains("never rests balanced by 3 s"), "{e}");
    }

    /// The response is watched for RESPONSE after the push, not longer: on
    /// a balance whose cart comes home slowly (Q on x 0.1: 0.05 N·s on tip
    /// 2 is back in the box after 18 s), a push the probe sees out of the
    /// box RESPONSE after it and back later is refused, pushed 6 s in
    /// (where a window of the push's instant times RESPONSE would reach the
    /// return).
    #[test]
    fn a_push_back_only_after_the_window_is_refused() {
        let mut scn = near_top();
        scn.initial = State::upright();
        scn.gains.lqr.q[0] = 0.1;
        let mut sim = scn.build().unwrap();
        let at = rest(&mut sim, REST_BY).unwrap();
        while sim.t() < at + 5.0 {
            sim.step(at + 5.0).unwrap();
        }
        assert!(near_upright(sim.state()), "still resting 5 s later");
        let j = 0.05;
        let mut probe = sim.clone();
        let t = probe.next_edit_time();
        probe
            .add_perturbation(Perturbation::Push {
                body: Body::Tip2,
                t,
                j,
            })
            .unwrap();
        let mut back = None;
        while probe.t() < t + 10.0 * RESPONSE {
            probe.step(t + 10.0 * RESPONSE).unwrap();
            if probe.t() <= t + RESPONSE {
                continue;
            }
            match (near_upright(probe.state()), back) {
                (false, _) => back = None,
                (true, None) => back = Some(probe.t() - t),
                _ => {}
            }
        }
        let back = back.expect("back in the box within 10 windows");
        assert!(back > RESPONSE + 1.0, "back {back:.2} s after");
        let why = refusal(&sim, Body::Tip2, j).expect("refused");
        assert!(why.contains("not back in the stabilised box"), "{why}");
    }

    /// The margin is a bracket RESOLUTION wide: its lower end taken, its
    /// upper end refused (each as `refusal` judges a push from the rest),
    /// with the reason; runs counted, the rest's included.
    #[test]
    fn the_margin_brackets_the_largest_push_taken() {
        let scn = near_top();
        let m = largest_push(&scn, Body::Tip2).unwrap();
        let refused = m.refused.expect("a tip push the balance refuses");
        assert!(m.taken >= FIRST_TRY && refused > m.taken, "{m:?}");
        assert!(refused - m.taken <= RESOLUTION, "{m:?}");
        let mut sim = scn.build().unwrap();
        let at = rest(&mut sim, REST_BY).unwrap();
        assert_eq!(at, m.at);
        assert_eq!(refusal(&sim, Body::Tip2, m.taken), None);
        let why = refusal(&sim, Body::Tip2, refused).expect("refused");
        assert_eq!(m.why.as_deref(), Some(why.as_str()));
        // Doubling to the first refusal, then halving the bracket.
        let doublings = (refused / FIRST_TRY).log2().ceil() as usize + 1;
        let halvings = (refused / 2.0 / RESOLUTION).log2().ceil() as usize;
        assert!(
            m.runs >= 3 && m.runs <= 1 + doublings + halvings + 1,
            "{m:?}"
        );
        assert!(
            refusal(&sim, Body::Tip2, 0.0).is_none(),
            "the rest itself is taken"
        );
        // The scenario's own pushes are not the balance's margin.
        let mut pushed = scn.clone();
        pushed.perturbations.push(Perturbation::Push {
            body: Body::Tip2,
            t: 0.5,
            j: 5.0,
        });
        assert_eq!(largest_push(&pushed, Body::Tip2).unwrap(), m);
    }
}
