//! Any method behind one type, so the CLI, the sweep and the app run and
//! report every method through the same code.

use super::hand::{hand_force, Observer, Watch, Yield};
use super::{
    ChosenController, Controller, ControllerInput, ControllerKind, Law, MethodError, ModeId,
    Output, MAX_GUARDS,
};
use crate::model::{Params, State, Terms};

/// A running method and which one it is. A swing-up method also watches
/// for a hand (docs/design.md §11): a momentum observer on the method's
/// model estimates the external force from the measured state and the
/// inputs sent; while a hand is noticed the method is set aside and the
/// cart and link 1 are held softly ([`Yield`]), then it starts again.
#[derive(Debug)]
pub struct Supervisor {
    kind: ControllerKind,
    chosen: Box<dyn ChosenController>,
    /// The hand watch, for swing-up methods (not the open loops).
    hand: Option<Hand>,
}

/// What the supervisor knows of a hand.
#[derive(Clone, Debug)]
struct Hand {
    /// The method's model.
    params: Params,
    /// The actuators' limits the inputs are sent through.
    limits: [Option<f64>; 2],
    /// The inputs are held between samples (a sampled controller).
    zoh: bool,
    observer: Observer,
    watch: Watch,
    /// Set while a hand holds the pendulum.
    held: Option<Yield>,
    /// How long after the start the velocities the method sees are still
    /// settling (s): estimated from encoders, they start at zero.
    settle: f64,
    /// Until then the observer is anchored afresh at each update: a
    /// momentum from velocities still settling would read as a hand.
    anchor_until: f64,
}

impl Clone for Supervisor {
    fn clone(&self) -> Self {
        Self {
            kind: self.kind,
            chosen: self.chosen.clone_box(),
            hand: self.hand.clone(),
        }
    }
}

impl Supervisor {
    /// Builds `kind` for `input` (validating its gains and model).
    pub fn new(kind: ControllerKind, input: &ControllerInput) -> Result<Self, MethodError> {
        Ok(Self {
            kind,
            chosen: kind.build(input)?,
            hand: (!kind.is_open_loop()).then(|| Hand {
                params: input.params,
                limits: [None; 2],
                zoh: false,
                observer: Observer::default(),
                watch: Watch::default(),
                held: None,
                settle: 0.0,
                anchor_until: f64::NEG_INFINITY,
            }),
        })
    }

    /// Tells the hand watch about the rig: the inputs go through these
    /// limits, are held between samples if `zoh`, its noise reads as
    /// `floor` N (see [`super::hand::noise_floor`]) and the velocities it
    /// sees settle within `settle` s of the start; and the method about
    /// the noise σ on the cart's and link 1's measured speeds (m/s, rad/s),
    /// which its rest tests look above.
    pub fn set_rig(
        &mut self,
        limits: [Option<f64>; 2],
        zoh: bool,
        floor: f64,
        speed_sigma: [f64; 2],
        settle: f64,
    ) {
        self.chosen.set_speed_noise(speed_sigma);
        if let Some(h) = &mut self.hand {
            (h.limits, h.zoh, h.watch.floor, h.settle) = (limits, zoh, floor, settle);
        }
    }

    /// The external generalized force the watch estimates (N, N·m, N·m).
    pub fn hand_estimate(&self) -> Option<[f64; 3]> {
        self.hand.as_ref().map(|h| h.observer.estimate())
    }

    /// What ends the current mode, in words (the method's, or the hand's).
    pub fn next_switch(&self) -> &'static str {
        if self.held() {
            "a hand holds it: cart and link 1 yield on soft springs, nothing is pumped; \
             once the hand lets go (its estimated force stays low) the swing-up starts again"
        } else {
            self.chosen.next_switch()
        }
    }

    /// Why the current mode is the one it is: the hand, or the method's
    /// latest switch.
    pub fn reason(&self) -> &'static str {
        if self.held() {
            return "a hand was noticed: the force the momentum observer estimates stayed high";
        }
        self.chosen
            .log()
            .and_then(|l| l.last())
            .map_or("the first mode, chosen from the scenario's start", |e| {
                e.reason
            })
    }

    /// Ready for a real-time loop ([`ChosenController::realtime`]).
    pub fn realtime(&mut self) {
        self.chosen.realtime();
    }

    /// Whether a hand holds the pendulum (the controller yields).
    pub fn held(&self) -> bool {
        self.hand.as_ref().is_some_and(|h| h.held.is_some())
    }

    /// The inputs now, given the terms at `s` (the method's, if they are
    /// its model's).
    fn law(&self, t: f64, s: &State, terms: &Terms) -> Output {
        match self.hand.as_ref().and_then(|h| h.held) {
            Some(y) => Output {
                u: y.inputs(s),
                law: Law::HELD,
            },
            None => self.chosen.output_given(t, s, terms),
        }
    }

    /// The inputs as sent: through the actuators' limits.
    fn sent(&self, t: f64, s: &State, terms: &Terms) -> [f64; 2] {
        let mut u = self.law(t, s, terms).u;
        if let Some(h) = &self.hand {
            for (u, m) in u.iter_mut().zip(h.limits) {
                if let Some(m) = m {
                    *u = u.clamp(-m, m);
                }
            }
        }
        u
    }

    /// The watch's step at an update: the observer advanced to (t, s), the
    /// hand noticed or let go. Returns whether that changed the law, and
    /// whether a hand holds now.
    fn watch(&mut self, t: f64, s: &State, terms: &Terms) -> (bool, bool) {
        // The inputs that drove the motion up to t, before anything switches.
        let before = self.sent(t, s, terms);
        let Some(mut h) = self.hand.take() else {
            return (false, false);
        };
        let before = (!h.zoh).then_some(before);
        if t < h.anchor_until {
            h.observer = Observer::default();
        }
        h.observer.advance(terms, t, before);
        let force = hand_force(&h.params, h.observer.estimate());
        // LQR answers a push itself: the watch is patient while it runs.
        let in_lqr = self.chosen.mode().balances();
        let switched = h.watch.update(t, force, in_lqr);
        if switched {
            h.held = h.watch.held.then(|| Yield::at(s));
            if !h.watch.held {
                self.chosen.restart(t, s);
            }
        }
        let held = h.held.is_some();
        self.hand = Some(h);
        (switched, held)
    }

    /// Which method runs.
    pub fn kind(&self) -> ControllerKind {
        self.kind
    }

    /// The method itself: gains, energy target, events, next switch.
    pub fn chosen(&self) -> &dyn ChosenController {
        self.chosen.as_ref()
    }

    /// New gains from now on, keeping the mode.
    pub fn set_gains(&mut self, gains: super::Gains) -> Result<(), MethodError> {
        self.chosen.set_gains(gains)
    }
}

impl Controller for Supervisor {
    fn output(&self, t: f64, s: &State) -> Output {
        match self.hand.as_ref().and_then(|h| h.held) {
            Some(y) => Output {
                u: y.inputs(s),
                law: Law::HELD,
            },
            None => self.chosen.output(t, s),
        }
    }

    fn output_given(&self, t: f64, s: &State, plant: &Terms) -> Output {
        self.law(t, s, plant)
    }

    fn guards(&self, t: f64, s: &State) -> [f64; MAX_GUARDS] {
        if self.held() {
            return [1.0; MAX_GUARDS];
        }
        self.chosen.guards(t, s)
    }

    fn start(&mut self, t: f64, s: &State) {
        self.chosen.start(t, s);
        if let Some(params) = self.hand.as_ref().map(|h| h.params) {
            let terms = Terms::new(&params, s);
            let u = self.sent(t, s, &terms);
            let Some(h) = self.hand.as_mut() else { return };
            h.anchor_until = t + h.settle;
            h.observer.advance(&terms, t, None);
            h.observer.inputs_from(&terms, t, u);
        }
    }

    /// The method's, except while a hand holds the pendulum: the hand's
    /// law is smooth, and the method, not updated meanwhile, would name an
    /// instant already past (zero-length steps without end).
    fn breakpoint(&self) -> f64 {
        if self.held() {
            return f64::INFINITY;
        }
        self.chosen.breakpoint()
    }

    fn update(&mut self, t: f64, s: &State) -> bool {
        let Some(params) = self.hand.as_ref().map(|h| h.params) else {
            return self.chosen.update(t, s);
        };
        let terms = Terms::new(&params, s);
        let changed = match self.watch(t, s, &terms) {
            (switched, true) => switched,
            (switched, false) => self.chosen.update(t, s) || switched,
        };
        let u = self.sent(t, s, &terms);
        if let Some(h) = &mut self.hand {
            h.observer.inputs_from(&terms, t, u);
        }
        changed
    }

    fn mode(&self) -> ModeId {
        if self.held() {
            return ModeId::HELD;
        }
        self.chosen.mode()
    }

    fn failure(&self) -> Option<&str> {
        self.chosen.failure()
    }

    fn design_for(&mut self, rig: &super::RigDesign) -> Result<(), super::LqrError> {
        self.chosen.design_for(rig)
    }

    /// The believed model of a swing-up method (open loops have none).
    fn model(&self) -> Option<Params> {
        self.hand.as_ref().map(|h| h.params)
    }
}

#[cfg(test)]
#[path = "supervisor_tests.rs"]
mod tests;
