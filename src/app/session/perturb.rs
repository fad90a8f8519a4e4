//! What the user does to the pendulum: the Push button and the hand's
//! drags. Each becomes a perturbation of the running scenario (the
//! simulation's own list), so a link, an export or Reset replays it.

use crate::model::kinematics::Body;

use super::Session;

/// The Push button's impulses (N·s): from a tap to twice the hardest the
/// scorecard gives the cart.
pub const PUSH_RANGE: std::ops::RangeInclusive<f64> = 0.005..=16.0;

impl Session {
    /// Back to the live run, and the reproducible push there: `push
    /// tip2:T:J` at the first instant still ahead, J the push size.
    pub fn push(&mut self) {
        self.scrub = None;
        self.guide.hand_acts();
        if self.live.push(Body::Tip2, self.push_size).is_ok() {
            self.sync_perturbations();
        }
    }

    /// The Push button's impulse on tip 2 (N·s).
    pub fn push_size(&self) -> f64 {
        self.push_size
    }

    /// Sets the Push button's impulse (N·s), kept within [`PUSH_RANGE`].
    pub fn set_push_size(&mut self, j: f64) {
        self.push_size = j.clamp(*PUSH_RANGE.start(), *PUSH_RANGE.end());
    }

    /// The hand pulls `body` towards the world point `target` (m) from the
    /// first instant still ahead: a new drag segment when the target
    /// moved, the running one when it did not.
    /// The target is kept on a 1 mm grid, so a hand's tremor below that
    /// adds no segments to the scenario (and its link).
    pub fn pull(&mut self, body: Body, target: [f64; 2]) {
        let target = target.map(|v| (v * 1e3).round() / 1e3);
        self.guide.hand_acts();
        if self.scrub.is_none() && self.live.drag(body, Some(target)).is_ok() {
            self.sync_perturbations();
        }
    }

    /// The drag ends: no more force from the first instant still ahead.
    pub fn release(&mut self, body: Body) {
        if self.live.drag(body, None).is_ok() {
            self.sync_perturbations();
        }
    }

    /// The running scenario's perturbations are the simulation's.
    pub(super) fn sync_perturbations(&mut self) {
        if self.running.perturbations != self.live.perturbations() {
            self.running.perturbations = self.live.perturbations().to_vec();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::scenario::Scenario;
    use crate::sim::run::{self, Rows};
    use crate::sim::{Metrics, Perturbation, Sample};

    /// The pointer's path in simulated time: tip 2 grabbed at 3 s and held
    /// still, moved at 11/3 s, released at 13/3 s (instants both 3 and 60
    /// fps have a frame at).
    fn pointer(t: f64) -> Option<[f64; 2]> {
        let at = |s: f64| t >= s - 1e-6;
        if at(13.0 / 3.0) {
            None
        } else if at(11.0 / 3.0) {
            Some([0.15, 0.8])
        } else if at(3.0) {
            Some([0.05, 0.85])
        } else {
            None
        }
    }

    /// Plays the default scenario at 1× and `fps` with the gesture, then
    /// single-steps to the release's end.
    fn gesture_at(fps: f64) -> Session {
        let mut s = Session::new(None, 1.0).unwrap();
        let dt = 1.0 / fps;
        let mut held = false;
        for k in 1.. {
            s.advance_frame(dt, k as f64 * dt);
            match pointer(s.live().t()) {
                Some(target) => {
                    s.pull(Body::Tip2, target);
                    held = true;
                }
                None if held => {
                    s.release(Body::Tip2);
                    break;
                }
                None => {}
            }
        }
        let end = s.perturbations().last().unwrap().span().1;
        while s.live().sim_t() < end {
            s.step();
        }
        assert_eq!(s.live().sim_t(), end, "the last step lands on the release");
        s
    }

    /// The scenario run from scratch through the core's loop to `t_end`.
    fn from_scratch(scn: &Scenario, t_end: f64) -> (Metrics, Vec<Sample>, crate::model::State) {
        let mut sim = scn.build().unwrap();
        let mut metrics = Metrics::new(scn.peak_dt);
        let mut rows = Vec::new();
        run::run(&mut sim, t_end, &mut metrics, Rows::Steps, |s| {
            rows.push(*s)
        })
        .unwrap();
        (metrics, rows, *sim.state())
    }

    fn bits(s: &crate::model::State) -> Vec<u64> {
        s.to_array().iter().map(|v| v.to_bits()).collect()
    }

    #[test]
    fn a_drag_records_the_same_list_at_3_and_60_fps_and_replays_bit_for_bit() {
        let slow = gesture_at(3.0);
        let fast = gesture_at(60.0);
        let list = slow.perturbations().to_vec();
        // (a) The same path in time, the same perturbations: holding still
        // is one segment, the move starts the next.
        assert_eq!(list, fast.perturbations(), "3 fps vs 60 fps");
        assert_eq!(list.len(), 2, "{list:?}");
        let (
            Perturbation::Drag {
                t0: a0,
                t1: a1,
                x: ax,
                ..
            },
            Perturbation::Drag {
                t0: b0,
                t1: b1,
                x: bx,
                ..
            },
        ) = (list[0], list[1])
        else {
            panic!("two drags: {list:?}");
        };
        assert_eq!((ax, bx), (0.05, 0.15));
        assert_eq!(a1, b0, "the move ends one segment where the next starts");
        assert!(
            (a0 - 3.0).abs() < 0.02 && (b0 - 11.0 / 3.0).abs() < 0.02,
            "{list:?}"
        );
        assert!((b1 - 13.0 / 3.0).abs() < 0.02 && b1.is_finite());
        // The running scenario (what links and exports carry) has them.
        assert_eq!(slow.scenario().perturbations, list);
        // (b) The live run is the scenario's run from scratch, bit for bit.
        let scn = Scenario {
            perturbations: list.clone(),
            ..Scenario::default()
        };
        let (metrics, rows, state) = from_scratch(&scn, b1);
        for s in [&slow, &fast] {
            assert_eq!(*s.live().metrics(), metrics);
            assert_eq!(bits(s.live().state()), bits(&state));
            for r in s.live().trace().iter() {
                assert!(
                    rows.iter()
                        .any(|q| q.t == r.t && bits(&q.state) == bits(&r.state)),
                    "the live sample at t = {} is a step of the replay",
                    r.t
                );
            }
        }
        // And the drag did something.
        let (_, _, undisturbed) = from_scratch(&Scenario::default(), b1);
        assert_ne!(bits(&undisturbed), bits(&state));
    }

    #[test]
    fn reset_replays_the_users_drag_and_an_edit_drops_it() {
        let mut s = gesture_at(60.0);
        let list = s.perturbations().to_vec();
        let (end, metrics) = (s.live().sim_t(), s.live().metrics().clone());
        s.reset();
        assert_eq!(s.live().t(), 0.0);
        assert_eq!(s.perturbations(), list, "Reset keeps the user's drag");
        while s.live().sim_t() < end {
            s.step();
        }
        assert_eq!(*s.live().metrics(), metrics, "and replays it bit for bit");
        s.edit_scenario(|scn| {
            scn.gains.k1 = 1.5;
            true
        });
        assert!(
            s.perturbations().is_empty(),
            "a changed scenario starts clean"
        );
        assert!(s.marks().is_empty());
    }

    #[test]
    fn a_held_drag_is_in_the_scenario_and_reset_ends_it_where_the_run_was() {
        let mut s = Session::new(None, 1.0).unwrap();
        s.advance_frame(0.5, 0.5);
        s.pull(Body::Tip2, [0.1, 0.8]);
        s.advance_frame(0.5, 1.0);
        let held = s.perturbations().to_vec();
        assert!(matches!(held[..], [Perturbation::Drag { t1, .. }] if t1.is_infinite()));
        assert_eq!(s.marks()[0].t1, s.live().t(), "marked up to now");
        let at = s.live().sim_t();
        s.reset();
        assert!(
            matches!(s.perturbations()[..], [Perturbation::Drag { t1, .. }] if t1 == at),
            "{:?}",
            s.perturbations()
        );
    }

    #[test]
    fn a_target_moved_while_paused_changes_the_segment_that_has_not_begun() {
        let mut s = Session::new(None, 1.0).unwrap();
        s.advance_frame(0.5, 0.5);
        s.toggle_play();
        s.pull(Body::Tip2, [0.1, 0.8]);
        s.pull(Body::Tip2, [0.2, 0.8]);
        assert!(matches!(s.perturbations()[..], [Perturbation::Drag { x, .. }] if x == 0.2));
        s.release(Body::Tip2);
        assert!(s.perturbations().is_empty(), "it never acted");
    }
}
