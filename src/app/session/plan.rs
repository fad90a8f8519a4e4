//! A method's costly preparation off the UI thread. Building the `optimal`
//! method runs a trajectory optimisation (seconds in wasm): a scenario
//! whose method states a [`crate::control::Prepare`] and whose plan is not
//! kept yet is not built on the page's thread. Its plan goes to the worker
//! pool; the run waits (the last one paused on screen, with the progress)
//! and starts once the plan is back and kept, when the build is quick.
//!
//! A plan whose scenario was edited meanwhile is kept all the same (an
//! edit back finds it), but only the current scenario is built. While a
//! slider drags, no plan is queued per frame: at most as many plans are
//! out as the runs waiting need (the live run's, the ghost's), and the
//! latest scenario goes out once an older one comes back.

use std::collections::VecDeque;

use crate::app::pool::batch::Batch;
use crate::app::pool::{Owner, Pool};
use crate::app::scenario::Scenario;
use crate::control::ControllerInput;
use crate::study::work::{Reply, Request};

/// Failed plans remembered, newest last: an edit back to one shows its
/// reason at once instead of planning again.
const FAILED_KEPT: usize = 8;

/// Where a scenario's build stands.
#[derive(Clone, Debug, PartialEq)]
pub enum Readiness {
    /// Building it is quick: its method has no costly part, or its plan
    /// is kept (or it is invalid, which the build says at once).
    Ready,
    /// Its plan is being made, or is to be.
    Waiting,
    /// No plan for it, and why (`no trajectory: …`).
    Failed(String),
}

/// The plans out in the pool and the ones that failed.
#[derive(Default)]
pub struct Planner {
    /// The plans under way, each under its scenario.
    batch: Option<Batch<Scenario>>,
    failed: VecDeque<(ControllerInput, String)>,
}

impl Planner {
    /// Where `scn`'s build stands.
    pub fn readiness(&self, scn: &Scenario) -> Readiness {
        if !scn.costly() {
            return Readiness::Ready;
        }
        let input = scn.controller_input();
        match self.failed.iter().find(|(i, _)| *i == input) {
            Some((_, why)) => Readiness::Failed(why.clone()),
            None => Readiness::Waiting,
        }
    }

    /// Once per frame: keeps the plans that came back (or remembers why
    /// there is none) and sends out those `wanted` still waits for, no more
    /// at once than it waits for. Returns whether a plan came back.
    pub fn frame(&mut self, pool: &mut Pool, wanted: &[&Scenario]) -> bool {
        let came = self.receive(pool);
        let waiting = self.waiting(wanted);
        let batch = (self.batch).get_or_insert_with(|| Batch::new(Owner::Plan, pool));
        for scn in &waiting {
            let input = scn.controller_input();
            let sent = batch.keys().any(|k| k.controller_input() == input);
            if !sent && batch.keys().count() < waiting.len() {
                batch.submit(
                    pool,
                    &Request::Plan(Box::new((*scn).clone())),
                    (*scn).clone(),
                );
            }
        }
        came
    }

    /// How far the plans `wanted` waits for are, on average (0 for one not
    /// sent yet).
    pub fn progress(&self, pool: &Pool, wanted: &[&Scenario]) -> f64 {
        let waiting = self.waiting(wanted);
        let Some(batch) = self.batch.as_ref() else {
            return 0.0;
        };
        let done: f64 = (waiting.iter())
            .map(|s| {
                let input = s.controller_input();
                let of = batch.progress(pool, |k| k.controller_input() == input);
                of.unwrap_or(0.0)
            })
            .sum();
        done / waiting.len().max(1) as f64
    }

    /// The scenarios of `wanted` that wait for a plan, one per controller
    /// input (a ghost that copies the live run needs no plan of its own).
    fn waiting<'a>(&self, wanted: &[&'a Scenario]) -> Vec<&'a Scenario> {
        let mut out: Vec<&Scenario> = Vec::new();
        for s in wanted {
            let input = s.controller_input();
            let new = out.iter().all(|o| o.controller_input() != input);
            if new && self.readiness(s) == Readiness::Waiting {
                out.push(s);
            }
        }
        out
    }

    /// Books the plans that came back: kept for the build, or why not.
    fn receive(&mut self, pool: &mut Pool) -> bool {
        let Some(batch) = self.batch.as_mut() else {
            return false;
        };
        let replies = batch.receive(pool);
        let came = !replies.is_empty();
        for (scn, reply) in replies {
            let input = scn.controller_input();
            let plan = match reply {
                Ok(Reply::Plan(plan)) => plan,
                Ok(_) => Err("a worker answered another request".to_owned()),
                Err(e) => Err(e),
            };
            match (plan, scn.controller.spec().prepare) {
                (Ok(plan), Some(prepare)) => (prepare.keep)(&input, plan),
                (Ok(_), None) => {}
                (Err(why), _) => {
                    if self.failed.len() == FAILED_KEPT {
                        self.failed.pop_front();
                    }
                    self.failed.push_back((input, why));
                }
            }
        }
        came
    }
}

/// What is on screen while a first run's plan is made (a link opened on
/// the method): the pendulum at its start without input, paused.
pub fn still(scn: &Scenario) -> Scenario {
    Scenario {
        controller: crate::control::ControllerKind::PASSIVE,
        perturbations: Vec::new(),
        ..scn.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::session::Session;
    use crate::control::ControllerKind;

    fn optimal() -> ControllerKind {
        ControllerKind::parse("optimal").expect("the planner is a method")
    }

    /// Frames (with the pool's threads working between them) until the
    /// start no longer waits; the frames it took.
    fn until_started(s: &mut Session, pool: &mut Pool) -> usize {
        let ctx = eframe::egui::Context::default();
        for k in 0..6000 {
            pool.pump(&ctx);
            s.plan_frame(pool);
            if s.planning().is_none() {
                return k;
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        panic!("the plan never came back")
    }

    /// A start near the top: a short plan, quick even unoptimised.
    fn near_top(th2: f64) -> Scenario {
        let mut scn = Scenario::default();
        scn.initial.th1 = 1.5;
        scn.initial.th2 = th2;
        scn
    }

    #[test]
    fn an_edit_while_planning_runs_only_the_latest_and_keeps_the_older_plan() {
        let ctx = eframe::egui::Context::default();
        let mut pool = Pool::new(&ctx, Some(2), false);
        let mut s = Session::new(None, 1.0).unwrap();
        let (a, b) = (near_top(0.1), near_top(0.12));
        for scn in [&a, &b] {
            s.edit_scenario(|e| {
                *e = Scenario {
                    controller: optimal(),
                    ..scn.clone()
                };
                true
            });
            s.plan_frame(&mut pool);
            assert!(s.planning().is_some(), "waits for its plan");
            assert!(!s.is_playing());
            assert_eq!(s.live().controller().kind(), ControllerKind::SWING_UP);
        }
        until_started(&mut s, &mut pool);
        assert_eq!(s.live().controller().kind(), optimal());
        assert_eq!(s.scenario().initial, b.initial, "the latest edit runs");
        assert!(s.is_playing());
        assert!(s.planned_in().is_some());
        // The older plan came back too (one out at a time: first) and is kept.
        let a = Scenario {
            controller: optimal(),
            ..a
        };
        assert_eq!(s.planner.readiness(&a), Readiness::Ready);
    }

    #[test]
    fn no_trajectory_is_the_scenarios_error_and_the_last_run_stays() {
        let ctx = eframe::egui::Context::default();
        let mut pool = Pool::new(&ctx, Some(2), false);
        let mut s = Session::new(None, 1.0).unwrap();
        let mut hanging = crate::sim::Preset::Hanging.scenario();
        hanging.realism.u1_max = Some(2.0);
        hanging.realism.u2_max = Some(0.3);
        hanging.controller = optimal();
        s.edit_scenario(|e| {
            *e = hanging.clone();
            true
        });
        until_started(&mut s, &mut pool);
        let why = s.invalid_reason().expect("the reason is shown");
        assert!(why.starts_with("no trajectory:"), "{why}");
        assert_eq!(s.live().controller().kind(), ControllerKind::SWING_UP);
        assert!(!s.is_playing());
        // An edit away and back shows it again at once, without a plan.
        s.edit_scenario(|e| {
            e.controller = ControllerKind::SWING_UP;
            true
        });
        assert!(s.invalid_reason().is_none());
        s.edit_scenario(|e| {
            e.controller = optimal();
            true
        });
        assert!(s.planning().is_none());
        assert!(s
            .invalid_reason()
            .is_some_and(|w| w.starts_with("no trajectory:")));
    }
}
