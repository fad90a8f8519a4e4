//! The baseline: a cart-only (u2 = 0) energy-based swing-up with hand-over
//! to the same LQR as the impulse-momentum method — the Lyapunov design of
//! X. Xin, "Analysis of the energy-based swing-up control for the double
//! pendulum on a cart", Int. J. Robust Nonlinear Control 21 (2011), the
//! paper's reference [12]. The law is derived here, not copied:
//!
//! With u2 = 0 the only power into the system is the cart's, Ė = ẋ u1, where
//! E is the total energy (cart included) and E* its value at rest upright.
//! For V = ½(E − E*)² + ½ kv ẋ² + ½ kx x²,
//! V̇ = ẋ [(E − E*) u1 + kv ẍ + kx x], and ẍ = h₀ + (A⁻¹)₀₀ u1, so
//!
//! u1 = −(kd ẋ + kx x + kv h₀) / (E − E* + kv (A⁻¹)₀₀)   gives V̇ = −kd ẋ².
//!
//! The denominator stays positive if kv (A⁻¹)₀₀ > E* − E_min. Since A is
//! positive definite, (A⁻¹)₀₀ ≥ 1/A₀₀ = 1/(m0 + m1 + m2), so
//! kv = kv_margin · (E* − E_min)(m0 + m1 + m2) with kv_margin > 1 is safe at
//! every state. The trajectories tend to E = E* with the cart at rest at the
//! origin; at that energy the double pendulum wanders until both links pass
//! within `catch_angle` of the vertical, where LQR takes over. If the state
//! leaves LQR's catch region (1 rad), energy pumping resumes.

use std::f64::consts::FRAC_PI_2;

use super::mode::{ModeSpec, Role};

use super::LawSpec;
use super::{
    ChosenController, Controller, ControllerSpec, EventLog, GainGroup, Gains, Law, Lqr,
    MethodError, ModeId, Output, MAX_GUARDS,
};
use crate::model::{energy, wrap_pi, Params, State, Terms};

/// Half-width of LQR's catch region (rad) before pumping resumes.
const CATCH: f64 = 1.0;
/// "Energy reached" when |E − E*| falls below this fraction of E* − E_min.
const ENERGY_TOL: f64 = 0.01;

/// The baseline's modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EnergyMode {
    /// Energy pumping by the cart (u2 = 0).
    Pump,
    /// LQR about the upright.
    Lqr,
}

/// The method's id: `--controller`, the link's `strategy`, its modes' method.
const ID: &str = "cart-energy";

/// Each mode's name, caption and role, in [`EnergyMode`]'s order.
static MODES: [ModeSpec; 2] = [
    ModeSpec {
        method: ID,
        name: "energy",
        caption: "cart-energy baseline: the cart alone pumps the total energy towards E* \
                  (from rest hanging it never starts, the bottom is its equilibrium: push or drag it)",
        role: Role::Pumping,
    },
    ModeSpec {
        method: ID,
        name: "lqr",
        caption: super::lqr::CAPTION,
        role: Role::Balance,
    },
];

/// The baseline's own law: the cart-only energy pumping.
static PUMP_LAW: LawSpec = LawSpec {
    name: "cart_energy",
    balances: false,
};

impl CartEnergy {
    /// The baseline's cart-only energy pumping.
    pub const PUMP: Law = Law::of(&PUMP_LAW);
}

impl EnergyMode {
    /// The mode as every view and the CSV know it ([`MODES`]).
    pub const fn id(self) -> ModeId {
        ModeId::of(&MODES[self as usize])
    }
}

/// The cart-only (u2 = 0) energy-pumping baseline with LQR hand-over: what
/// the impulse-momentum method is compared against.
#[derive(Clone, Debug)]
pub struct CartEnergy {
    /// The model the controller believes.
    params: Params,
    gains: Gains,
    lqr: Lqr,
    /// E*: total energy at rest upright (J).
    e_star: f64,
    /// E* − E_min: the energy between hanging and upright at rest (J).
    e_span: f64,
    kv: f64,
    mode: EnergyMode,
    t_energy: Option<f64>,
    /// The switches (the first [`super::ModeEvent::LOG`] kept).
    events: EventLog,
}

/// Both links' angles from the vertical, wrapped: the larger one (rad).
fn from_top(s: &State) -> f64 {
    let e1 = wrap_pi(s.th1 - FRAC_PI_2);
    let e2 = wrap_pi(s.th1 + s.th2 - FRAC_PI_2);
    e1.abs().max(e2.abs())
}

/// kv = kv_margin · (E* − E_min)(m0 + m1 + m2): above the bound that keeps
/// the law's denominator positive.
fn kv_for(p: &Params, g: &Gains, e_span: f64) -> f64 {
    g.kv_margin * e_span * (p.m0 + p.m1 + p.m2)
}

impl CartEnergy {
    /// Validates, designs the LQR, and starts in LQR if `s0` is already
    /// inside the catch angle, pumping otherwise.
    pub fn new(params: Params, gains: Gains, s0: &State) -> Result<Self, MethodError> {
        params.validate()?;
        gains.validate_for(&METHOD, &params)?;
        let lqr = Lqr::design(&params, &gains.lqr)?;
        let e_star = energy::potential(&params, &State::upright());
        let e_span = e_star - energy::potential(&params, &State::hanging());
        let kv = kv_for(&params, &gains, e_span);
        let mode = if from_top(s0) < gains.catch_angle {
            EnergyMode::Lqr
        } else {
            EnergyMode::Pump
        };
        Ok(Self {
            params,
            gains,
            lqr,
            e_star,
            e_span,
            kv,
            mode,
            t_energy: None,
            events: EventLog::default(),
        })
    }

    /// The gains in use, as validated by [`CartEnergy::new`] or
    /// [`CartEnergy::set_gains`].
    pub fn gains(&self) -> &Gains {
        &self.gains
    }

    /// New gains from now on, keeping the mode; the LQR is redesigned.
    pub fn set_gains(&mut self, gains: Gains) -> Result<(), MethodError> {
        gains.validate_for(&METHOD, &self.params)?;
        self.lqr = Lqr::design(&self.params, &gains.lqr)?;
        self.kv = kv_for(&self.params, &gains, self.e_span);
        self.gains = gains;
        Ok(())
    }

    /// The current mode as the baseline's own enum ([`Controller::mode`] wraps
    /// it in a [`ModeId`]).
    pub fn current(&self) -> EnergyMode {
        self.mode
    }

    /// E*, the total energy at rest upright (J).
    pub fn energy_target(&self) -> f64 {
        self.e_star
    }

    /// The kv in use (from kv_margin).
    pub fn kv(&self) -> f64 {
        self.kv
    }

    /// When |E − E*| first fell below 1 % of E* − E_min while pumping (s);
    /// `None` if LQR caught the pendulum before that.
    pub fn t_energy_reached(&self) -> Option<f64> {
        self.t_energy
    }

    /// What ends the current mode, in words (for a status line).
    pub fn next_switch(&self) -> &'static str {
        match self.mode {
            EnergyMode::Pump => "LQR takes over when both links are within the catch angle",
            EnergyMode::Lqr => "pumping resumes if the state leaves the catch region",
        }
    }

    /// The pumping law's cart force, from the model's terms `t` at `s`.
    fn pump(&self, s: &State, t: &Terms) -> f64 {
        let e = energy::total(&self.params, s) - self.e_star;
        let g = &self.gains;
        -(g.kd * s.xd + g.kx * s.x + self.kv * t.h[0]) / (e + self.kv * t.ainv[0][0])
    }

    fn switch(&mut self, t: f64, to: EnergyMode, reason: &'static str) -> bool {
        self.events.keep(t, self.mode.id(), to.id(), reason);
        self.mode = to;
        true
    }
}

impl Controller for CartEnergy {
    fn output(&self, t: f64, s: &State) -> Output {
        self.output_given(t, s, &Terms::new(&self.params, s))
    }

    fn output_given(&self, _t: f64, s: &State, plant: &Terms) -> Output {
        match self.mode {
            EnergyMode::Pump => {
                let u1 = if plant.is_for(&self.params, s) {
                    self.pump(s, plant)
                } else {
                    self.pump(s, &Terms::new(&self.params, s))
                };
                Output {
                    u: [u1, 0.0],
                    law: CartEnergy::PUMP,
                }
            }
            EnergyMode::Lqr => self.lqr.output(s),
        }
    }

    fn guards(&self, _t: f64, s: &State) -> [f64; MAX_GUARDS] {
        let mut g = [1.0; MAX_GUARDS];
        match self.mode {
            EnergyMode::Pump => {
                g[0] = from_top(s) - self.gains.catch_angle;
                if self.t_energy.is_none() {
                    let e = energy::total(&self.params, s) - self.e_star;
                    g[1] = e.abs() - ENERGY_TOL * self.e_span;
                }
            }
            EnergyMode::Lqr => g[0] = CATCH - from_top(s),
        }
        g
    }

    fn update(&mut self, t: f64, s: &State) -> bool {
        let e = energy::total(&self.params, s) - self.e_star;
        if self.mode == EnergyMode::Pump && e.abs() <= ENERGY_TOL * self.e_span {
            self.t_energy.get_or_insert(t);
        }
        match self.mode {
            EnergyMode::Pump if from_top(s) <= self.gains.catch_angle => {
                self.switch(t, EnergyMode::Lqr, "both links within the catch angle")
            }
            EnergyMode::Lqr if from_top(s) >= CATCH => {
                self.switch(t, EnergyMode::Pump, "left the catch region")
            }
            _ => false,
        }
    }

    fn mode(&self) -> ModeId {
        self.mode.id()
    }
}

/// The cart-energy baseline in the method list.
pub const METHOD: ControllerSpec = ControllerSpec {
    id: ID,
    modes: &MODES,
    laws: std::slice::from_ref(&PUMP_LAW),
    title: "cart-energy baseline",
    help: "baseline: cart-only energy pumping (Xin 2011, the paper's [12]), u2 = 0, with hand-over to the same LQR",
    gains: &[GainGroup {
        heading: "Baseline gains (cart-energy)",
        open: true,
        names: &["kx", "kd", "kv_margin", "catch_angle"],
    }],
    aims_at_e2: false,
    refuses: &super::kind::REDESIGN_ROWS,
    not_realtime: None,
    prepare: None,
    rules: Gains::check_kv_margin,
    build: |i| Ok(Box::new(CartEnergy::new(i.params, i.gains, &i.initial)?)),
};

impl ChosenController for CartEnergy {
    fn gains(&self) -> &Gains {
        CartEnergy::gains(self)
    }
    fn set_gains(&mut self, gains: Gains) -> Result<(), MethodError> {
        CartEnergy::set_gains(self, gains)
    }
    fn t_energy_reached(&self) -> Option<f64> {
        CartEnergy::t_energy_reached(self)
    }
    fn next_switch(&self) -> &'static str {
        CartEnergy::next_switch(self)
    }
    fn log(&self) -> Option<&EventLog> {
        Some(&self.events)
    }
    fn realtime(&mut self) {
        self.events.reserve();
    }
    fn total_energy_target(&self) -> Option<f64> {
        Some(self.e_star)
    }
    fn clone_box(&self) -> Box<dyn ChosenController> {
        Box::new(self.clone())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The law makes V̇ = −kd ẋ² at any state (checked through the plant's
    /// own acceleration, not the law's algebra).
    #[test]
    fn lyapunov_derivative_is_minus_kd_xdot_squared() {
        let p = Params::paper();
        let g = Gains::default();
        let s0 = State::hanging();
        let c = CartEnergy::new(p, g, &s0).unwrap();
        for s in [
            State::from_array([0.1, -0.3, -1.2, 2.0, 0.7, -3.0]),
            State::from_array([-0.4, 1.1, 2.9, -0.5, -2.2, 4.0]),
        ] {
            let u = c.output(0.0, &s).u;
            assert_eq!(u[1], 0.0);
            let qdd = Terms::new(&p, &s).accel(u[0], 0.0);
            let e = energy::total(&p, &s) - c.e_star;
            let vdot = s.xd * (e * u[0] + c.kv * qdd[0] + g.kx * s.x);
            assert!((vdot + g.kd * s.xd * s.xd).abs() < 1e-9, "{vdot}");
        }
    }

    /// kv is kv_margin times its bound (E* − E_min)(m0 + m1 + m2), with
    /// E* − E_min = 2g(m1 d1 + m2 (l1 + d2)) from the centres' heights; the
    /// law's denominator stays positive at any state.
    #[test]
    fn kv_keeps_the_denominator_positive_everywhere() {
        let p = Params::paper();
        let g = Gains::default();
        let c = CartEnergy::new(p, g, &State::hanging()).unwrap();
        let span = 2.0 * p.g * (p.m1 * p.d1 + p.m2 * (p.l1 + p.d2));
        let want = g.kv_margin * span * (p.m0 + p.m1 + p.m2);
        assert!(
            (c.kv() - want).abs() < 1e-12 * want,
            "{} against {want}",
            c.kv()
        );
        let e_min = energy::potential(&p, &State::hanging()) - c.energy_target();
        for th1 in [-1.57, 0.0, 1.0, 2.5] {
            for th2 in [-3.0, 0.0, 1.5, 3.1] {
                let s = State::from_array([0.0, 0.0, th1, 0.0, th2, 0.0]);
                let t = Terms::new(&p, &s);
                // E − E* ≥ E_min − E* at rest; speed only adds to it.
                let den = e_min + c.kv() * t.ainv[0][0];
                assert!(den > 0.0, "θ1 {th1}, θ2 {th2}: {den}");
            }
        }
    }

    /// "Energy reached" is within 1 % of E* − E_min, the first time only.
    #[test]
    fn the_energy_is_reached_within_a_hundredth_of_its_span() {
        let p = Params::paper();
        let mut c = CartEnergy::new(p, Gains::default(), &State::hanging()).unwrap();
        let span = c.energy_target() - energy::potential(&p, &State::hanging());
        // Hanging, the cart alone moving: E − E* = ½ M ẋ² − span.
        let at = |excess: f64| {
            let mut s = State::hanging();
            s.xd = (2.0 * span * (1.0 + excess) / (p.m0 + p.m1 + p.m2)).sqrt();
            s
        };
        c.update(1.0, &at(-0.0101));
        c.update(1.5, &at(0.0101));
        assert_eq!(c.t_energy_reached(), None);
        c.update(2.0, &at(0.0099));
        c.update(2.5, &at(-0.0099));
        assert_eq!(c.t_energy_reached(), Some(2.0));
        assert_eq!(c.current(), EnergyMode::Pump);
        // Each mode says what ends it.
        let mut top = CartEnergy::new(p, Gains::default(), &State::upright()).unwrap();
        assert_eq!(top.current(), EnergyMode::Lqr);
        // Balanced at E* from the start: never "reached" by pumping.
        top.update(1.0, &State::upright());
        assert_eq!(top.t_energy_reached(), None);
        assert!(c.next_switch().starts_with("LQR takes over"));
        assert!(top.next_switch().starts_with("pumping resumes"));
    }

    /// Links at `e1` and `e2` from the vertical (link 2's absolute angle),
    /// at rest, a turn away for link 1.
    fn off_top(e1: f64, e2: f64) -> State {
        let th1 = FRAC_PI_2 + e1 + std::f64::consts::TAU;
        State::from_array([0.0, 0.0, th1, 0.0, e2 - e1, 0.0])
    }

    #[test]
    fn the_guards_and_switches_are_the_catch_angle_the_energy_and_the_catch_region() {
        let p = Params::paper();
        let g = Gains::default();
        let mut c = CartEnergy::new(p, g, &State::hanging()).unwrap();
        let span = c.energy_target() - energy::potential(&p, &State::hanging());
        // Pumping: the larger angle from the top against the catch angle,
        // |E − E*| against 1 % of the span until it is reached.
        let s = off_top(0.3, -0.5);
        let e = energy::total(&p, &s) - c.energy_target();
        let guards = c.guards(0.0, &s);
        assert!(
            (guards[0] - (0.5 - g.catch_angle)).abs() < 1e-12,
            "{guards:?}"
        );
        assert!(
            (guards[1] - (e.abs() - 0.01 * span)).abs() < 1e-12,
            "{guards:?}"
        );
        assert_eq!(guards[2..], [1.0; MAX_GUARDS - 2]);
        c.t_energy = Some(1.0);
        assert_eq!(c.guards(0.0, &s)[1], 1.0, "reached: no longer watched");
        // Inside the catch angle LQR takes over …
        let a = 0.9 * g.catch_angle;
        assert!(!c.update(2.0, &off_top(1.1 * g.catch_angle, 0.0)));
        assert!(c.update(2.0, &off_top(-a, a)));
        assert_eq!(c.current(), EnergyMode::Lqr);
        // … until either link is a radian from the top.
        let guards = c.guards(0.0, &off_top(0.2, 0.7));
        assert!((guards[0] - 0.3).abs() < 1e-12, "{guards:?}");
        assert!(!c.update(3.0, &off_top(0.2, 0.99)));
        assert!(c.update(3.0, &off_top(0.2, -1.01)));
        assert_eq!(c.current(), EnergyMode::Pump);
        let log = c.events.events();
        assert_eq!(log.len(), 2);
        assert_eq!((log[0].t, log[1].t), (2.0, 3.0));
    }

    #[test]
    fn the_method_view_is_the_baselines() {
        let p = Params::paper();
        let input = super::super::ControllerInput {
            gains: Gains {
                kx: 3.0,
                ..Gains::default()
            },
            ..super::super::ControllerInput::paper(State::hanging())
        };
        let mut m = (METHOD.build)(&input).unwrap();
        let e_star = energy::potential(&p, &State::upright());
        assert_eq!(m.total_energy_target(), Some(e_star));
        assert_eq!(m.gains().kx, 3.0);
        let bad = Gains {
            kv_margin: 0.5,
            ..Gains::default()
        };
        assert!(m.set_gains(bad).is_err());
        m.set_gains(Gains::default()).unwrap();
        assert_eq!(m.gains(), &Gains::default());
        // Reaching E* while pumping, then the catch: both seen through the view.
        let mut s = State::hanging();
        let span = e_star - energy::potential(&p, &s);
        s.xd = (2.0 * span / (p.m0 + p.m1 + p.m2)).sqrt();
        assert_eq!(m.t_energy_reached(), None);
        m.update(1.0, &s);
        assert_eq!(m.t_energy_reached(), Some(1.0));
        assert!(m.next_switch().starts_with("LQR takes over"));
        assert!(m.update(2.0, &off_top(0.0, 0.0)));
        let log = m.log().expect("a log");
        assert_eq!(log.events().len(), 1);
        assert_eq!(m.events(), log.events(), "the view's events are the log's");
        assert_eq!(
            log.last().map(|e| e.reason),
            Some("both links within the catch angle")
        );
    }

    #[test]
    fn new_gains_are_checked_and_redesign_kv() {
        let p = Params::paper();
        let mut c = CartEnergy::new(p, Gains::default(), &State::hanging()).unwrap();
        let kv = c.kv();
        let g = Gains {
            kv_margin: 4.0,
            kx: 3.0,
            ..Gains::default()
        };
        c.set_gains(g).unwrap();
        assert_eq!(c.gains(), &g);
        assert!((c.kv() / kv - 4.0 / Gains::default().kv_margin).abs() < 1e-12);
        let bad = Gains {
            kv_margin: 0.5,
            ..Gains::default()
        };
        assert!(c.set_gains(bad).is_err());
        assert_eq!(c.gains(), &g);
    }

    #[test]
    fn kv_margin_of_one_or_less_is_rejected() {
        let g = Gains {
            kv_margin: 1.0,
            ..Gains::default()
        };
        let e = CartEnergy::new(Params::paper(), g, &State::hanging()).unwrap_err();
        assert!(e.to_string().contains("kv_margin"), "{e}");
    }
}
