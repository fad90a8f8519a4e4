//! Work that can run anywhere: the messages of the browser's pool of web
//! workers (each with its own wasm instance, no shared memory), and the one
//! function that answers them. A request is self-contained — scenarios,
//! scorecard jobs, a search part with its start — and its reply depends on
//! nothing else, so the pool's results equal the single-threaded ones.
//!
//! On the wire they are postcard bytes: every f64 keeps its bits (NaN and
//! infinities too, which JSON cannot carry). A long request (a method's
//! plan) also reports how far it is, as [`progress_message`] strings
//! before its reply.

use serde::{de::DeserializeOwned, Deserialize, Serialize};

use super::push_margin::{largest_push, PushMargin};
use super::robustness::{run_job, Job, JobResult};
use super::tune::{PartResult, Trial, Tune};
use crate::model::kinematics::Body;
use crate::sim::Scenario;
use crate::sim::{outcome, Outcome};

/// What a worker posts (as a string) once it can take requests: messages
/// sent before would be lost.
pub const READY: &str = "dipc-worker ready";

/// What a worker is asked to do.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Request {
    /// Run each scenario to its horizon (sweep cells, basin starts).
    Outcomes(Vec<Scenario>),
    /// Run these scorecard jobs.
    Jobs(Vec<Job>),
    /// Run a gain search's starting gains ([`Tune::start`]).
    TuneStart(Box<Tune>),
    /// Run part `k` of a gain search from its start trial.
    TunePart {
        /// The search.
        tune: Box<Tune>,
        /// The starting gains' trial ([`Tune::start`]).
        start: Box<Trial>,
        /// Which part.
        k: usize,
    },
    /// Find the largest push at `body` the scenario's balance takes.
    PushMargin(Box<Scenario>, Body),
    /// Run part `k` of a gain search, running its start trial first (one
    /// run, the same bits on every worker as in [`Request::TuneStart`]):
    /// the parts go out beside the start instead of after its reply, which
    /// in a software-rendered page waited for a frame (~0.3–0.5 s).
    TunePartFromStart {
        /// The search.
        tune: Box<Tune>,
        /// Which part.
        k: usize,
    },
    /// Compute the costly part of the scenario's method
    /// ([`crate::control::Prepare`]: a trajectory optimisation), for the
    /// page to keep and build on its own thread.
    Plan(Box<Scenario>),
}

/// A worker's answer, in the request's order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Reply {
    /// One outcome per scenario.
    Outcomes(Vec<Outcome>),
    /// One result per job.
    Jobs(Vec<JobResult>),
    /// The starting gains' trial, or why the search cannot start.
    TuneStart(Result<Trial, String>),
    /// The part's result, or why the search could not run.
    TunePart(Result<PartResult, String>),
    /// The largest push taken, or why there is no balance to push.
    PushMargin(Result<PushMargin, String>),
    /// The plan's numbers, or why there is none (`no trajectory: …`).
    Plan(Result<Vec<f64>, String>),
}

/// Answers a request; the same on every thread, worker and target.
pub fn handle(req: &Request) -> Reply {
    handle_with(req, &mut |_| {})
}

/// [`handle`], telling `progress` how far a long request is (in [0, 1]).
pub fn handle_with(req: &Request, progress: &mut dyn FnMut(f64)) -> Reply {
    match req {
        Request::Outcomes(s) => Reply::Outcomes(s.iter().map(outcome).collect()),
        Request::Jobs(j) => Reply::Jobs(j.iter().map(run_job).collect()),
        Request::TuneStart(tune) => Reply::TuneStart(tune.start().map_err(|e| e.to_string())),
        Request::TunePart { tune, start, k } => {
            Reply::TunePart(tune.part(start, *k).map_err(|e| e.to_string()))
        }
        Request::PushMargin(scn, body) => Reply::PushMargin(largest_push(scn, *body)),
        Request::TunePartFromStart { tune, k } => Reply::TunePart(
            (tune.start())
                .and_then(|start| tune.part(&start, *k))
                .map_err(|e| e.to_string()),
        ),
        Request::Plan(scn) => Reply::Plan(plan(scn, progress)),
    }
}

/// The scenario's method's costly part, from its controller input.
fn plan(scn: &Scenario, progress: &mut dyn FnMut(f64)) -> Result<Vec<f64>, String> {
    scn.validate().map_err(|e| e.to_string())?;
    let spec = scn.controller.spec();
    let prepare = spec
        .prepare
        .ok_or_else(|| format!("{} has nothing to plan", spec.id))?;
    (prepare.run)(&scn.controller_input(), progress).map_err(|e| e.to_string())
}

/// What a worker posts (as a string) while it answers request `id`, `done`
/// of the way: the prefix [`PROGRESS`], the id and the share.
pub fn progress_message(id: u64, done: f64) -> String {
    format!("{PROGRESS}{id} {done}")
}

/// A progress message's prefix (a reply is bytes, never a string).
pub const PROGRESS: &str = "dipc-worker progress ";

/// The id and share of a [`progress_message`].
pub fn read_progress(msg: &str) -> Option<(u64, f64)> {
    let (id, done) = msg.strip_prefix(PROGRESS)?.split_once(' ')?;
    Some((id.parse().ok()?, done.parse().ok()?))
}

/// A message's bytes: the request or reply and the id that pairs them.
pub fn encode<T: Serialize>(id: u64, body: &T) -> Vec<u8> {
    postcard::to_stdvec(&(id, body)).expect("plain data serialises")
}

/// The id and body of a message's bytes.
pub fn decode<T: DeserializeOwned>(bytes: &[u8]) -> Result<(u64, T), String> {
    postcard::from_bytes(bytes).map_err(|e| format!("a malformed worker message: {e}"))
}

/// What a worker does with a message: decode, answer, encode. A message it
/// cannot read is answered with an error under id `u64::MAX` (so the page
/// can say so) instead of being dropped. Its progress goes nowhere: the
/// worker's bin posts it to the page through [`answer_with`].
pub fn answer(bytes: &[u8]) -> Vec<u8> {
    answer_with(bytes, &mut |_, _| {})
}

/// [`answer`], telling `progress` the request's id and how far it is
/// (each hundredth at most once: a message costs the page a frame).
pub fn answer_with(bytes: &[u8], progress: &mut dyn FnMut(u64, f64)) -> Vec<u8> {
    match decode::<Request>(bytes) {
        Ok((id, req)) => {
            let mut told = f64::NEG_INFINITY;
            let mut tell = |done: f64| {
                if done >= told + 0.01 {
                    told = done;
                    progress(id, done);
                }
            };
            encode(id, &Ok::<Reply, String>(handle_with(&req, &mut tell)))
        }
        Err(e) => encode(u64::MAX, &Err::<Reply, String>(e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::ControllerKind;
    use crate::model::State;

    /// The optimal method from 5 mrad off the top: a plan in well under a
    /// second.
    fn optimal_near_top() -> Scenario {
        let mut scn = crate::sim::Preset::Paper.scenario();
        scn.controller = ControllerKind::parse("optimal").unwrap();
        let top = std::f64::consts::FRAC_PI_2;
        scn.initial = State::from_array([0.0, 0.0, top + 0.005, 0.0, -0.005, 0.0]);
        scn
    }

    /// A plan request answers the method's own plan, reporting its
    /// progress; a method with nothing to plan says so.
    #[test]
    fn a_plan_is_the_methods_costly_part() {
        let mut scn = optimal_near_top();
        let mut shares = Vec::new();
        let Reply::Plan(Ok(plan)) = handle_with(&Request::Plan(Box::new(scn.clone())), &mut |d| {
            shares.push(d)
        }) else {
            panic!("no plan")
        };
        // The knot width, then u1, u2 per knot; kept for the method to build.
        assert!((scn.controller.spec().prepare.unwrap().ready)(
            &scn.controller_input()
        ));
        assert!(
            plan.len() >= 3 && plan.len() % 2 == 1 && plan[0] > 0.0,
            "{} numbers",
            plan.len()
        );
        assert!(
            !shares.is_empty() && shares.iter().all(|d| (0.0..=1.0).contains(d)),
            "{shares:?}"
        );
        scn.controller = ControllerKind::SWING_UP;
        let Reply::Plan(Err(why)) = handle(&Request::Plan(Box::new(scn))) else {
            panic!("a plan of the swing-up")
        };
        assert!(why.contains("has nothing to plan"), "{why}");
    }

    /// Progress messages read back as the id and share they were made of;
    /// anything else is no progress message.
    #[test]
    fn progress_messages_read_back() {
        for (id, done) in [(7, 0.25), (u64::MAX, 1.0), (0, 0.0)] {
            assert_eq!(read_progress(&progress_message(id, done)), Some((id, done)));
        }
        assert!(progress_message(3, 0.5).starts_with(PROGRESS));
        for bad in [
            "",
            "dipc-worker progress 3",
            "dipc-worker progress x 0.5",
            "dipc-worker progress 3 y",
            "other 3 0.5",
            READY,
        ] {
            assert_eq!(read_progress(bad), None, "{bad:?}");
        }
    }

    /// A worker's answer to a plan: the reply under the request's id, and
    /// its progress under that id, a hundredth apart at least and rising.
    #[test]
    fn a_workers_progress_is_told_a_hundredth_at_a_time() {
        let scn = optimal_near_top();
        let req = Request::Plan(Box::new(scn.clone()));
        let mut raw = Vec::new();
        handle_with(&req, &mut |d| raw.push(d));
        let mut told = Vec::new();
        let reply = answer_with(&encode(42, &req), &mut |id, d| told.push((id, d)));
        let (id, body): (u64, Result<Reply, String>) = decode(&reply).unwrap();
        assert_eq!((id, body), (42, Ok(handle(&req))));
        assert!(told.iter().all(|(id, _)| *id == 42));
        let shares: Vec<f64> = told.iter().map(|t| t.1).collect();
        assert_eq!(shares.first(), raw.first(), "the first share is told");
        assert!(shares.windows(2).all(|w| w[1] >= w[0] + 0.01), "{shares:?}");
        // Each share told is the first of its hundredth.
        for w in shares.windows(2) {
            let next = raw.iter().find(|&&d| d >= w[0] + 0.01).unwrap();
            assert_eq!(*next, w[1]);
        }
        let bad = answer(b"not a message");
        let (id, body): (u64, Result<Reply, String>) = decode(&bad).unwrap();
        assert_eq!(id, u64::MAX);
        assert!(body.unwrap_err().contains("malformed worker message"));
    }
}
