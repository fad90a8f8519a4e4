//! The instant on screen: the live state, or the recorded sample the
//! timeline is scrubbed to, with everything the status panel, the caption
//! and the scene flags say about it. Everything shown describes this
//! instant, never the simulation's own (possibly later) time.

use crate::control::{ControllerKind, ModeId};
use crate::model::{energy, State};
use crate::sim::{Metrics, Outcome, Sample, Trace};

use super::live::Live;
use crate::control::Realism;

/// Where the timeline stands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scrub {
    /// The instant (s).
    pub t: f64,
    /// At a mode switch two samples share `t`: show the old mode's (the
    /// state just before the switch) instead of the new one's.
    pub old_side: bool,
}

impl Scrub {
    pub fn at(t: f64) -> Self {
        Self { t, old_side: false }
    }
}

/// The recorded sample shown for `scrub`.
pub fn sample_at(trace: &Trace, scrub: Scrub) -> Option<&Sample> {
    if scrub.old_side {
        if let Some(s) = trace.after(scrub.t - 1e-12).filter(|s| s.t == scrub.t) {
            return Some(s);
        }
    }
    trace.at_or_before(scrub.t)
}

/// What is known about the instant on screen.
#[derive(Clone, Debug, PartialEq)]
pub struct Shown {
    pub t: f64,
    pub state: State,
    pub u: [f64; 2],
    pub mode: ModeId,
    pub e2: f64,
    /// True for the live run's own instant, false for a scrubbed sample.
    pub live: bool,
    /// The run's method.
    pub controller: ControllerKind,
    /// The run's results up to this instant (its peaks, travel, work,
    /// first catch), read through the metric table's rows.
    pub so_far: Outcome,
    /// The latest LQR catch by this instant (a re-catch after a push
    /// replaces the first).
    pub t_lqr: Option<f64>,
    /// Manoeuvres started by this instant.
    pub maneuvers: usize,
    /// What ends the mode: the controller's rule (live) or the switch the
    /// recording shows next (scrubbed).
    pub next: String,
}

impl Shown {
    /// The instant of `live` shown for `scrub` (None: the live instant).
    pub fn of(live: &Live, scrub: Option<Scrub>) -> Self {
        let c = live.controller();
        let sample = scrub.and_then(|s| sample_at(live.trace(), s));
        let Some(s) = sample else {
            let m = live.metrics();
            let state = *live.state();
            return Self {
                t: live.t(),
                state,
                u: live.inputs(),
                mode: live.mode(),
                e2: energy::e2(live.params(), &state),
                live: true,
                controller: c.kind(),
                so_far: Outcome::of(c, m.clone(), state, None),
                t_lqr: m.catches.last().copied(),
                maneuvers: c.chosen().maneuvers().len(),
                next: c.next_switch().to_owned(),
            };
        };
        // The recording up to the instant, observed as the run observed it.
        let mut m = Metrics::new(live.metrics().sample_dt);
        for r in live.trace().between(f64::NEG_INFINITY, s.t) {
            m.observe(r);
        }
        let next = live
            .trace()
            .iter()
            .skip_while(|r| r.t < s.t)
            .find(|r| r.mode != s.mode)
            .map_or("no switch recorded after this instant".to_owned(), |r| {
                format!("recorded: {} at t = {:.3} s", r.mode, r.t)
            });
        Self {
            t: s.t,
            state: s.state,
            u: s.u,
            mode: s.mode,
            e2: s.e2,
            live: false,
            controller: c.kind(),
            t_lqr: m.catches.last().copied(),
            so_far: Outcome::of(c, m, s.state, None),
            maneuvers: c
                .chosen()
                .maneuvers()
                .iter()
                .filter(|m| m.t_start <= s.t)
                .count(),
            next,
        }
    }

    /// Warnings for the limits active at this instant (shown in the panel
    /// and over the scene).
    pub fn flags(&self, realism: &Realism) -> Vec<String> {
        let mut out = Vec::new();
        let at_limit = |u: f64, max: f64| u.abs() >= max * (1.0 - 1e-9);
        if let Some(m) = realism.u1_max.filter(|m| at_limit(self.u[0], *m)) {
            out.push(format!("u1 saturated at ±{m} N"));
        }
        if let Some(m) = realism.u2_max.filter(|m| at_limit(self.u[1], *m)) {
            out.push(format!("u2 saturated at ±{m} N·m"));
        }
        if let Some(r) = realism.rail_half {
            let room = r - self.state.x.abs();
            if room < 0.1 * r {
                out.push(format!("cart {room:.3} m from the rail's end"));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::scenario::Scenario;

    #[test]
    fn a_scrubbed_instant_reads_the_recording_not_the_live_run() {
        let mut live = Live::new(&Scenario::default()).unwrap();
        live.advance(3.0);
        let now = Shown::of(&live, None);
        assert!(now.live && (now.t - 3.0).abs() < 1e-9);
        let then = Shown::of(&live, Some(Scrub::at(0.95)));
        let s = live.trace().at_or_before(0.95).unwrap();
        assert!(!then.live);
        assert_eq!((then.t, then.mode, then.e2), (s.t, s.mode, s.e2));
        let peak = |s: &Shown| s.so_far.metrics.as_ref().unwrap().max_abs_u1;
        assert!(peak(&then) <= peak(&now));
        assert!(peak(&then) > 0.0);
        assert!(then.maneuvers <= now.maneuvers);
        assert!(then.t_lqr.is_none_or(|t| t <= 0.95));
        assert!(then.next.starts_with("recorded: "), "{}", then.next);
    }

    #[test]
    fn the_old_side_of_a_switch_is_the_state_before_it() {
        let mut live = Live::new(&Scenario::default()).unwrap();
        live.advance(2.0);
        let v: Vec<_> = live.trace().iter().collect();
        let w = v
            .windows(2)
            .find(|w| w[1].mode.is_brake() && !w[0].mode.is_brake())
            .expect("a brake by 2 s");
        let old = sample_at(
            live.trace(),
            Scrub {
                t: w[0].t,
                old_side: true,
            },
        )
        .unwrap();
        assert_eq!(old.mode, w[0].mode);
        assert_eq!(
            sample_at(live.trace(), Scrub::at(w[0].t)).unwrap().mode,
            crate::control::Mode::Brake.id()
        );
    }
}
