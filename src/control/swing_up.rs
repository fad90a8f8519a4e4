//! The swing-up supervisor of Section V as an explicit state machine.
//!
//! Modes and the choices the paper leaves open (each tested in
//! `tests/swing_up.rs`):
//! - **raise** (step 2): if link 1 is not at rest in the α window, it is
//!   raised to the upright by [`RaisePlan`]; then **hold**.
//! - **hold** (Case II): cart and link 1 held. The direction of the next
//!   manoeuvre is the sign of θ̈1 that Case I would produce now. At rest
//!   (θ̇1 = 0) this is exactly the paper's rule sign(u2c − u2b), since the
//!   two laws share the cart row; with the small residual θ̇1 of a finished
//!   brake, u2b also contains −k3·θ̇1 and the paper's comparison can point
//!   the wrong way, so the acceleration itself is used. A manoeuvre starts
//!   only at rest (|θ̇1| ≤ rest_speed) and with room in that direction (link
//!   1 more than 5 % of α inside the far edge); otherwise hold waits for the
//!   sign to change (a located event).
//! - **pump+ / pump−** (Case I): link 1 driven by eq. (21). Braking starts
//!   predictively: under θ̈1 = −k3 θ̇1 link 1 travels θ̇1/k3 more, so the
//!   brake starts when θ1 + θ̇1/k3 reaches the window edge, and link 1 stops
//!   on it. Pumping ends when E2 + ΔE2(eq. 19) — the energy link 2 would
//!   keep after an instant stop — reaches E2T; then the brake starts at once.
//! - **brake** (Case II) until |θ̇1| < rest_speed; then hold, or final if
//!   the energy test was met.
//! - **final** (Case II): link 1 held, link 2 swinging up like a pendulum.
//!   LQR takes over when link 2's absolute angle, wrapped, comes within
//!   handover_angle of the vertical. If link 2 turns back first (its angular
//!   velocity changes sign), it fell short: pumping resumes from hold.
//! - **lqr**: the linear regulator. If the state leaves the catch region
//!   (|θ1 − π/2| or link 2's wrapped angle beyond 1 rad), the swing-up
//!   starts again with a raise.

use std::f64::consts::FRAC_PI_2;

use super::laws;
use super::{Controller, Gains, Law, Lqr, Output, RaisePlan, MAX_GUARDS};
use crate::model::{energy, impulse, wrap_pi, Params, State, Terms};

/// The supervisor's modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mode {
    Raise,
    Hold,
    PumpCcw,
    PumpCw,
    Brake,
    Final,
    Lqr,
}

impl Mode {
    pub fn as_str(self) -> &'static str {
        match self {
            Mode::Raise => "raise",
            Mode::Hold => "hold",
            Mode::PumpCcw => "pump+",
            Mode::PumpCw => "pump-",
            Mode::Brake => "brake",
            Mode::Final => "final",
            Mode::Lqr => "lqr",
        }
    }
}

/// A mode switch, with the reason it happened.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeEvent {
    pub t: f64,
    pub from: Mode,
    pub to: Mode,
    pub reason: &'static str,
}

/// One rest-to-rest manoeuvre, as measured by the controller's model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Maneuver {
    /// Start time (s).
    pub t_start: f64,
    /// +1 counter-clockwise, −1 clockwise.
    pub direction: i8,
    /// E2 at the start (J).
    pub e2_before: f64,
    /// E2 once link 1 is at rest again (J); NaN until then.
    pub e2_after: f64,
    /// θ̇1 when the brake started (rad/s); NaN until then.
    pub th1d_brake: f64,
    /// Eq. (22)'s lower bound on the gain, ½ k1 m2 l1² (θ̇1⁻)² (J).
    pub gain_bound_eq22: f64,
    /// The impulse model's gain, ½ m2 l1² (θ̇1⁻)² (k1 + m2 d2² C2² / J2) (J).
    pub gain_impulse_model: f64,
}

/// Why the supervisor could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SwingUpError {
    #[error(transparent)]
    Gains(#[from] super::GainError),
    #[error(transparent)]
    Params(#[from] crate::model::ParamError),
    #[error("LQR design failed: {0}")]
    Lqr(#[from] super::LqrError),
}

/// Room a manoeuvre needs: link 1 must start this fraction of α inside the
/// far edge, so a hold at an edge never restarts towards it.
const ROOM: f64 = 0.05;
/// Half-width of LQR's catch region (rad) before the swing-up restarts.
const CATCH: f64 = 1.0;
/// At most this many mode events are kept (the count goes on).
const EVENT_LOG: usize = 4096;

/// The impulse-momentum swing-up with hand-over to LQR.
#[derive(Clone, Debug)]
pub struct SwingUp {
    /// The model the controller believes (may differ from the plant's).
    params: Params,
    gains: Gains,
    e2t: f64,
    lqr: Lqr,
    mode: Mode,
    raise: RaisePlan,
    /// The energy test was met: the next rest leads to final, not hold.
    pumped: bool,
    /// Sign of link 2's absolute angular velocity on entering final.
    final_dir: f64,
    maneuvers: Vec<Maneuver>,
    t_energy: Option<f64>,
    events: Vec<ModeEvent>,
    event_count: u64,
}

fn th1_rel(s: &State) -> f64 {
    wrap_pi(s.th1 - FRAC_PI_2)
}

/// Link 2's absolute angle from the vertical, wrapped.
fn link2_from_top(s: &State) -> f64 {
    wrap_pi(s.th1 + s.th2 - FRAC_PI_2)
}

impl SwingUp {
    /// Validates everything, designs the LQR, and picks the first mode at
    /// (0, `s0`): hold if link 1 rests in the window and the cart at the
    /// origin, raise otherwise.
    pub fn new(params: Params, gains: Gains, s0: &State) -> Result<Self, SwingUpError> {
        params.validate()?;
        gains.validate(&params)?;
        let lqr = Lqr::design(&params, &gains.lqr)?;
        let mut c = Self {
            params,
            gains,
            e2t: gains.e2_target.value(&params),
            lqr,
            mode: Mode::Hold,
            raise: RaisePlan::new(0.0, s0, gains.raise_time),
            pumped: false,
            final_dir: 1.0,
            maneuvers: Vec::new(),
            t_energy: None,
            events: Vec::new(),
            event_count: 0,
        };
        let settled = th1_rel(s0).abs() <= gains.alpha
            && s0.th1d.abs() <= gains.rest_speed
            && s0.x.abs() < 1e-6
            && s0.xd.abs() < 1e-6;
        if !settled {
            c.mode = Mode::Raise;
        }
        Ok(c)
    }

    pub fn current(&self) -> Mode {
        self.mode
    }

    pub fn gains(&self) -> &Gains {
        &self.gains
    }

    /// New gains from now on, keeping the mode and the record ("continue
    /// from here" with changed gains); the LQR is redesigned.
    pub fn set_gains(&mut self, gains: Gains) -> Result<(), SwingUpError> {
        gains.validate(&self.params)?;
        self.lqr = Lqr::design(&self.params, &gains.lqr)?;
        self.e2t = gains.e2_target.value(&self.params);
        self.gains = gains;
        Ok(())
    }

    /// The E2T in use (J).
    pub fn e2_target(&self) -> f64 {
        self.e2t
    }

    pub fn lqr(&self) -> &Lqr {
        &self.lqr
    }

    /// The manoeuvres so far (entries into pump±; at most 4096 kept).
    pub fn maneuvers(&self) -> &[Maneuver] {
        &self.maneuvers
    }

    /// The most recent mode events (at most 4096 kept).
    pub fn events(&self) -> &[ModeEvent] {
        &self.events
    }

    pub fn event_count(&self) -> u64 {
        self.event_count
    }

    /// θ̈1 under Case I: positive means a counter-clockwise manoeuvre.
    /// `None` where Case I is singular.
    pub fn direction_indicator(&self, s: &State) -> Option<f64> {
        let t = Terms::new(&self.params, s);
        let u = laws::case1(&self.params, &t, s, self.gains.k1, self.gains.k2).ok()?;
        Some(t.accel(u[0], u[1])[1])
    }

    /// The paper's indicator u2c − u2b (same sign as
    /// [`SwingUp::direction_indicator`] when link 1 is at rest).
    pub fn paper_direction_indicator(&self, s: &State) -> Option<f64> {
        let t = Terms::new(&self.params, s);
        let c1 = laws::case1(&self.params, &t, s, self.gains.k1, self.gains.k2).ok()?;
        let c2 = laws::case2(&t, s, self.gains.k2, self.gains.k3);
        Some(c1[1] - c2[1])
    }

    /// When E2 − |ΔE2| first reached E2T (s).
    pub fn t_energy_reached(&self) -> Option<f64> {
        self.t_energy
    }

    /// What ends the current mode, in words (for a status line).
    pub fn next_switch(&self) -> &'static str {
        match self.mode {
            Mode::Raise => "raise ends on schedule, then hold",
            Mode::Hold => "a manoeuvre starts when Case I would accelerate link 1 into the window",
            Mode::PumpCcw | Mode::PumpCw => {
                "brake when link 1 would stop at the α edge, or when E2 − |ΔE2| reaches E2T"
            }
            Mode::Brake => "hold once link 1 is at rest",
            Mode::Final => {
                "LQR takes over as link 2 nears the top; if it turns back, pumping resumes"
            }
            Mode::Lqr => "restart the swing-up if the state leaves the catch region",
        }
    }

    fn switch(&mut self, t: f64, to: Mode, reason: &'static str) -> bool {
        let ev = ModeEvent {
            t,
            from: self.mode,
            to,
            reason,
        };
        if self.events.len() < EVENT_LOG {
            self.events.push(ev);
        }
        self.event_count += 1;
        self.mode = to;
        true
    }

    /// Energy link 2 would keep if link 1 stopped now, minus E2T.
    fn energy_margin(&self, s: &State) -> f64 {
        impulse::e2_after_stop(&self.params, s) - self.e2t
    }

    fn start_maneuver(&mut self, t: f64, s: &State, direction: i8) {
        if self.maneuvers.len() < EVENT_LOG {
            self.maneuvers.push(Maneuver {
                t_start: t,
                direction,
                e2_before: energy::e2(&self.params, s),
                e2_after: f64::NAN,
                th1d_brake: f64::NAN,
                gain_bound_eq22: f64::NAN,
                gain_impulse_model: f64::NAN,
            });
        }
    }

    fn brake_maneuver(&mut self, s: &State) {
        let (p, k1) = (self.params, self.gains.k1);
        if let Some(m) = self.maneuvers.last_mut().filter(|m| m.th1d_brake.is_nan()) {
            m.th1d_brake = s.th1d;
            m.gain_bound_eq22 = impulse::maneuver_gain_bound(&p, s, k1);
            m.gain_impulse_model = impulse::maneuver_gain(&p, s, k1);
        }
    }

    fn end_maneuver(&mut self, s: &State) {
        let e2 = energy::e2(&self.params, s);
        if let Some(m) = self.maneuvers.last_mut().filter(|m| m.e2_after.is_nan()) {
            m.e2_after = e2;
        }
    }

    /// Where link 1 (relative to the upright) would come to rest if the
    /// brake started now: under θ̈1 = −k3 θ̇1 it travels θ̇1/k3 more.
    fn predicted_stop(&self, s: &State) -> f64 {
        th1_rel(s) + s.th1d / self.gains.k3
    }

    /// The predicted stop lies at or beyond the edge link 1 is moving
    /// towards: the sign of θ̇1 once |θ̇1| exceeds rest_speed, the
    /// manoeuvre's own direction before (a manoeuvre starting at an edge,
    /// with the brake's residual θ̇1 still pointing out, moves away from it).
    fn stop_beyond_edge(&self, s: &State) -> bool {
        let dir = if s.th1d.abs() > self.gains.rest_speed {
            s.th1d.signum()
        } else if self.mode == Mode::PumpCcw {
            1.0
        } else {
            -1.0
        };
        dir * self.predicted_stop(s) >= self.gains.alpha
    }

    /// The inputs of the current mode, from the model's terms at `s`
    /// (`plant`'s if they are the model's, else computed here).
    fn law(&self, t: f64, s: &State, plant: Option<&Terms>) -> Output {
        let own;
        let terms = match plant.filter(|p| p.is_for(&self.params, s)) {
            Some(p) => p,
            // LQR needs no terms: do not compute them for it.
            None if self.mode == Mode::Lqr => return self.lqr.output(s),
            None => {
                own = Terms::new(&self.params, s);
                &own
            }
        };
        let (k1, k2, k3) = (self.gains.k1, self.gains.k2, self.gains.k3);
        let hold = || Output {
            u: laws::case2(terms, s, k2, k3),
            law: Law::Case2,
        };
        match self.mode {
            Mode::Raise => Output {
                u: self.raise.inputs(terms, t, s),
                law: Law::Raise,
            },
            Mode::PumpCcw | Mode::PumpCw => match laws::case1(&self.params, terms, s, k1, k2) {
                Ok(u) => Output { u, law: Law::Case1 },
                // Singular Case I: hold safely rather than divide by ~0.
                Err(_) => hold(),
            },
            Mode::Hold | Mode::Brake | Mode::Final => hold(),
            Mode::Lqr => self.lqr.output(s),
        }
    }
}

impl Controller for SwingUp {
    fn output(&self, t: f64, s: &State) -> Output {
        self.law(t, s, None)
    }

    fn output_given(&self, t: f64, s: &State, plant: &Terms) -> Output {
        self.law(t, s, Some(plant))
    }

    fn guards(&self, t: f64, s: &State) -> [f64; MAX_GUARDS] {
        let mut g = [1.0; MAX_GUARDS];
        let a = self.gains.alpha;
        match self.mode {
            Mode::Raise => g[0] = self.raise.t_end() - t,
            Mode::Hold => g[0] = self.direction_indicator(s).unwrap_or(0.0),
            Mode::PumpCcw | Mode::PumpCw => {
                let stop = self.predicted_stop(s);
                g[0] = a - stop;
                g[1] = a + stop;
                g[2] = -self.energy_margin(s);
            }
            Mode::Brake => g[0] = s.th1d.abs() - self.gains.rest_speed,
            Mode::Final => {
                g[0] = link2_from_top(s).abs() - self.gains.handover_angle;
                g[1] = self.final_dir * (s.th1d + s.th2d);
            }
            Mode::Lqr => g[0] = CATCH - th1_rel(s).abs().max(link2_from_top(s).abs()),
        }
        g
    }

    fn update(&mut self, t: f64, s: &State) -> bool {
        let a = self.gains.alpha;
        match self.mode {
            Mode::Raise if t >= self.raise.t_end() => self.switch(t, Mode::Hold, "link 1 raised"),
            Mode::Hold => {
                if s.th1d.abs() > self.gains.rest_speed {
                    return false;
                }
                let Some(dir) = self.direction_indicator(s) else {
                    return false;
                };
                let rel = th1_rel(s);
                if dir > 0.0 && rel < a * (1.0 - ROOM) {
                    self.start_maneuver(t, s, 1);
                    self.switch(t, Mode::PumpCcw, "u2c > u2b with room above")
                } else if dir < 0.0 && rel > -a * (1.0 - ROOM) {
                    self.start_maneuver(t, s, -1);
                    self.switch(t, Mode::PumpCw, "u2c < u2b with room below")
                } else {
                    false
                }
            }
            Mode::PumpCcw | Mode::PumpCw => {
                if self.energy_margin(s) >= 0.0 {
                    self.pumped = true;
                    self.t_energy.get_or_insert(t);
                    self.brake_maneuver(s);
                    self.switch(t, Mode::Brake, "E2 − |ΔE2| reached E2T")
                } else if self.stop_beyond_edge(s) {
                    self.brake_maneuver(s);
                    self.switch(t, Mode::Brake, "link 1 would stop at the α edge")
                } else {
                    false
                }
            }
            Mode::Brake if s.th1d.abs() <= self.gains.rest_speed => {
                self.end_maneuver(s);
                if self.pumped {
                    self.final_dir = if s.th1d + s.th2d >= 0.0 { 1.0 } else { -1.0 };
                    self.switch(t, Mode::Final, "link 1 at rest, E2 ≈ E2T")
                } else {
                    self.switch(t, Mode::Hold, "link 1 at rest")
                }
            }
            Mode::Final => {
                if link2_from_top(s).abs() <= self.gains.handover_angle {
                    self.switch(t, Mode::Lqr, "link 2 near the top")
                } else if self.final_dir * (s.th1d + s.th2d) <= 0.0 {
                    self.pumped = false;
                    self.switch(t, Mode::Hold, "link 2 turned back: pump more")
                } else {
                    false
                }
            }
            Mode::Lqr if th1_rel(s).abs().max(link2_from_top(s).abs()) >= CATCH => {
                self.pumped = false;
                self.raise = RaisePlan::new(t, s, self.gains.raise_time);
                self.switch(t, Mode::Raise, "left the LQR catch region")
            }
            _ => false,
        }
    }

    fn mode(&self) -> &'static str {
        self.mode.as_str()
    }
}
