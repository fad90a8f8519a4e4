//! The swing-up supervisor of Section V as an explicit state machine, with
//! recovery from any state (docs/design.md §5).
//!
//! Modes and the choices the paper leaves open (each tested in
//! `tests/swing_up.rs` and `tests/recovery.rs`):
//! - **stop**: the start (or a restart) with link 1 moving. Link 1 is braked
//!   where it is (θ̈1 = −k3 θ̇1, near-impulsive: an instant stop never adds
//!   energy to link 2, eq. 19) and the cart by ẍ = −100 ẋ. At rest the
//!   supervisor decides: hold if link 1 rests in the window with the cart
//!   home; else, if link 2 has more energy than the raise can carry to the
//!   top without overshooting E2T, **hold** in a window about link 1's
//!   current angle and remove it first; otherwise **raise**. Where gravity
//!   has a lever on the pivot's path (C1 ≠ 0) it may set Case I's
//!   direction at every instant; if that points out of the window
//!   downwards, the window slides one α down and the manoeuvre goes on:
//!   link 1 walks towards hanging, each step removing energy.
//! - **raise** (step 2): link 1 raised to the upright by [`RaisePlan`]; then
//!   **hold**.
//! - **hold** (Case II): cart and link 1 held. Link 2 is then a pendulum on
//!   a fixed pivot and E2 is constant. If E2 exceeds the target at link 1's
//!   angle, E2T − m2 g l1 (1 − S1), by more than remove_margin·E2T, the next
//!   manoeuvre removes energy; otherwise it pumps (the paper), or, away from
//!   the upright, the raise follows. The direction is the sign of θ̈1 that
//!   Case I (with the manoeuvre's k1) would produce now. At rest (θ̇1 = 0)
//!   this is exactly the paper's rule sign(u2c − u2b), since the two laws
//!   share the cart row; with the small residual θ̇1 of a finished brake,
//!   u2b also contains −k3·θ̇1 and the paper's comparison can point the
//!   wrong way, so the acceleration itself is used. A manoeuvre starts only
//!   at rest (|θ̇1| ≤ rest_speed) and with room in that direction (link 1
//!   more than 5 % of α inside the far edge); otherwise hold waits for the
//!   sign to change (a located event).
//! - **pump+ / pump−** (Case I, k1 > 0): link 1 driven by eq. (21). Braking
//!   starts predictively: under θ̈1 = −k3 θ̇1 link 1 travels θ̇1/k3 more, so
//!   the brake starts when θ1 + θ̇1/k3 reaches the window edge, and link 1
//!   stops on it. Pumping ends when E2 + ΔE2(eq. 19) — the energy link 2
//!   would keep after an instant stop — reaches E2T; then the brake starts
//!   at once.
//! - **remove** (Case I with k1 = −(1 + remove_gain)): the manoeuvre in
//!   reverse. With the cart held, eq. (21) makes F = m2 (1 + k1) l1 θ̈1, so
//!   Ė2 = F l1 θ̇1 = d/dt[½ m2 (1 + k1) l1² θ̇1²]: from rest, E2 only falls
//!   while link 1 speeds up, and the brake loses eq. (19) on top. Braked at
//!   the window edge as pumping is, at 4 rad/s (the brake's peak inputs grow
//!   with θ̇1), or once E2 + ΔE2 is within half the
//!   margin of the target.
//! - **brake** (Case II) until |θ̇1| < rest_speed; then hold, or final if
//!   the energy test was met at the upright.
//! - **final** (Case II): link 1 held, link 2 swinging up like a pendulum.
//!   LQR takes over when link 2's absolute angle, wrapped, comes within
//!   handover_angle of the vertical and LQR's linear prediction keeps the
//!   cart within 80 % of catch_rail; if it does not, an LQR with 100× the
//!   weight on x is tried; if neither does, link 1 rests too far off the
//!   upright for this catch, and a stop and a raise centre it. If link 2
//!   turns back first (its angular velocity changes sign), it fell short:
//!   pumping resumes from hold.
//! - **lqr**: the linear regulator (a catch on the rail-shaped one hands
//!   back to the designed one once settled). If the state leaves the catch
//!   region (|θ1 − π/2| or link 2's wrapped angle beyond 1 rad, or E2 more
//!   than 0.5·E2T from E2T), the swing-up starts again from the current
//!   state with a stop. A hand that lets go where the swing-up would hand
//!   over resumes LQR directly.

use std::f64::consts::FRAC_PI_2;

use super::laws;
use super::mode::{ModeSpec, Role};
use super::LawSpec;
use super::MethodError;
use super::{
    ChosenController, Controller, ControllerSpec, EventLog, GainGroup, Gains, Law, Lqr, LqrError,
    ModeEvent, ModeId, Output, RaisePlan, RigDesign, MAX_GUARDS,
};
use crate::model::{energy, impulse, wrap_pi, Params, State, Terms, COULOMB_SPEED};

/// Decay rate (1/s) of the cart's velocity while link 1 is stopped.
const CART_STOP: f64 = 100.0;
/// No mode may take E2 above max(E2 at the (re)start, E2T)·(1 + this),
/// nor a pump above E2T·(1 + this): a raise that would is stopped, a pump
/// that would brakes.
pub const ENERGY_CAP: f64 = 0.1;
/// Cart speed (m/s) under which a stop counts as done.
const CART_REST: f64 = 1e-4;
/// With noisy speed sensors a stop is done once both speeds read within
/// this many σ of zero (or under their thresholds, if larger): sensors that
/// never read both under 1e-4 at once would hold the stop for ever.
const REST_SIGMAS: f64 = 3.0;
/// A removal brakes once link 1 turns this fast (rad/s): the brake's peak
/// inputs grow with θ̇1 (k3·θ̇1 against link 1's inertia), while a slower
/// manoeuvre only removes less per swing. About the paper's own pumping
/// speeds.
const REMOVE_SPEED: f64 = 4.0;
/// Fraction of catch_rail the predicted cart travel of a catch may use.
const RAIL_USE: f64 = 0.8;
/// The rail-shaped LQR weighs the cart position this much more: a slower
/// return of the angles for a cart kept near the middle.
const RAIL_Q_X: f64 = 100.0;
/// The integral action's share of u1 is kept within this (N): enough for
/// a rig's unmodelled cart friction, not enough to wind up into a run-away.
pub const INTEGRAL_FORCE: f64 = 5.0;
/// The believed Coulomb friction is fed forward as c0·tanh(ẋ / FF_SPEED)
/// (m/s), twice the plant's boundary layer: near rest the compensation's
/// slope is then below the friction's own for a c0 believed up to twice
/// the true one, so an over-estimate cannot turn friction into negative
/// damping (with the plant's own 1 cm/s, believing 1.5 N of a true 1 N
/// ran the cart away at 50 N·s/m of negative damping).
pub const FF_SPEED: f64 = 2.0 * COULOMB_SPEED;
/// LQR gives up when |E2 − E2T| exceeds this fraction of E2T.
const LQR_ENERGY_BAND: f64 = 0.5;
/// The raise goes on past its schedule until the cart is this close to
/// home (m, m/s): the paper's hold keeps the cart where it is.
const HOME_X: f64 = 0.01;
const HOME_XD: f64 = 0.05;

/// Below zero once the cart is within [`HOME_X`] and [`HOME_XD`] of home.
fn cart_home_guard(s: &State) -> f64 {
    (s.x.abs() / HOME_X).max(s.xd.abs() / HOME_XD) - 1.0
}

/// The supervisor's modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mode {
    /// Link 1 and the cart braked where they are, before choosing to
    /// remove energy, raise or hold.
    Stop,
    /// Step 2: link 1 raised to the upright by a [`RaisePlan`].
    Raise,
    /// Case II: cart and link 1 held (E2 constant) until a manoeuvre, or
    /// away from the top the raise, starts.
    Hold,
    /// Case I with θ̈1 > 0: link 1 driven counter-clockwise to pump E2 (`pump+`).
    PumpCcw,
    /// Case I with θ̈1 < 0: link 1 driven clockwise to pump E2 (`pump-`).
    PumpCw,
    /// Case I with k1 = −(1 + remove_gain): energy out of link 2.
    Remove,
    /// Case II until link 1 is at rest: ends a manoeuvre, losing eq. (19).
    Brake,
    /// Case II, link 1 held while link 2 swings up to the hand-over.
    Final,
    /// The linear regulator about the upright.
    Lqr,
}

/// The method's id: `--controller`, the link's `strategy`, its modes' method.
const ID: &str = "swing-up";

/// Each mode's name, caption and role, in [`Mode`]'s order.
static MODES: [ModeSpec; 9] = {
    const fn mode(name: &'static str, caption: &'static str, role: Role) -> ModeSpec {
        ModeSpec {
            method: ID,
            name,
            caption,
            role,
        }
    }
    const PUMP: &str = "link 1 pumps energy into link 2: watch E2 climb to the E2T line";
    [
        mode(
            "stop",
            "re-catching: link 1 and the cart brake where they are, then the swing-up resumes",
            Role::Recatch,
        ),
        mode(
            "raise",
            "raise: link 1 is lifted into the window about the upright",
            Role::Prepare,
        ),
        mode(
            "hold",
            "hold: link 1 waits at rest until a manoeuvre can pump link 2",
            Role::Prepare,
        ),
        mode("pump+", PUMP, Role::Pump),
        mode("pump-", PUMP, Role::Pump),
        mode(
            "remove",
            "removing energy: link 2 has more than E2T, each stop of link 1 takes some out (eq. 19)",
            Role::Removal,
        ),
        mode(
            "brake",
            "brake: link 1 stops, θ̇2 jumps (eq. 17) and E2 drops (eq. 19)",
            Role::Brake,
        ),
        mode(
            "final",
            "final: E2 is at E2T, link 2 swings up to the top",
            Role::Final,
        ),
        mode("lqr", super::lqr::CAPTION, Role::Balance),
    ]
};

/// The swing-up's own laws: Case I, Case II, the raise.
static LAWS: [LawSpec; 3] = [
    LawSpec {
        name: "case1",
        balances: false,
    },
    LawSpec {
        name: "case2",
        balances: false,
    },
    LawSpec {
        name: "raise",
        balances: false,
    },
];

impl SwingUp {
    /// Case I of the paper: cart held, link 1 driven (eq. 29–30).
    pub const CASE1: Law = Law::of(&LAWS[0]);
    /// Case II: cart and link 1 braked and held (eq. 32–33).
    pub const CASE2: Law = Law::of(&LAWS[1]);
    /// Step 2: link 1 raised into the α window.
    pub const RAISE: Law = Law::of(&LAWS[2]);
}

impl Mode {
    /// The mode as every view and the CSV know it ([`MODES`]).
    pub const fn id(self) -> ModeId {
        ModeId::of(&MODES[self as usize])
    }
}

/// One rest-to-rest manoeuvre, as measured by the controller's model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Maneuver {
    /// Start time (s).
    pub t_start: f64,
    /// +1 counter-clockwise, −1 clockwise.
    pub direction: i8,
    /// A removal (energy out of link 2), not a pump.
    pub removes: bool,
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

/// Room a manoeuvre needs: link 1 must start this fraction of α inside the
/// far edge, so a hold at an edge never restarts towards it.
const ROOM: f64 = 0.05;
/// Half-width of LQR's catch region (rad) before the swing-up restarts.
const CATCH: f64 = 1.0;
/// A catch on the rail-shaped LQR hands over to the designed one once every
/// component of the upright error is within this (m, m/s, rad, rad/s).
const SETTLED_ERROR: f64 = 0.01;

/// The impulse-momentum swing-up with hand-over to LQR.
#[derive(Clone, Debug)]
pub struct SwingUp {
    /// The model the controller believes (may differ from the plant's).
    params: Params,
    gains: Gains,
    e2t: f64,
    lqr: Lqr,
    /// The rail-shaped LQR, designed at the first catch that needs it
    /// (boxed: most runs never need it).
    rail_lqr: Option<Box<Lqr>>,
    /// The running catch uses `rail_lqr`.
    on_rail_lqr: bool,
    /// What the LQR is designed for (docs/rig.md); default: the paper's.
    rig: RigDesign,
    /// The integrated cart position z = ∫x dt (m·s) of the running catch.
    z: f64,
    /// The cart position at the previous sample of the running catch.
    last_x: Option<f64>,
    /// With friction feed-forward: the believed cart friction (b0, c0),
    /// the Coulomb part taken out of the laws' model and fed forward with
    /// a boundary layer of [`FF_SPEED`].
    friction: (f64, f64),
    mode: Mode,
    /// The noise (σ) on the cart's and link 1's speeds the sensors read
    /// (m/s, rad/s): a stop's rest test looks above it ([`REST_SIGMAS`]).
    speed_noise: [f64; 2],
    raise: RaisePlan,
    /// The energy test was met: the next rest leads to final, not hold.
    pumped: bool,
    /// Link 1's rest angle the window is centred on: the upright, or where
    /// link 1 was stopped while energy is removed before a raise.
    centre: f64,
    /// Direction of the running removal (+1 ccw, −1 cw).
    remove_dir: f64,
    /// max(E2 at the (re)start, E2T)·(1 + [`ENERGY_CAP`]) (J).
    e2_ceiling: f64,
    /// A catch was refused for the rail: the next stop raises link 1 to
    /// the upright even if it rests inside the window.
    recentre: bool,
    /// Sign of link 2's absolute angular velocity on entering final.
    final_dir: f64,
    maneuvers: Vec<Maneuver>,
    t_energy: Option<f64>,
    events: EventLog,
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
    /// (0, `s0`): stop if link 1 or the cart moves; at rest, hold if link 1
    /// rests in the window with the cart at the origin, hold to remove
    /// energy first if link 2 has too much for a raise, raise otherwise.
    pub fn new(params: Params, gains: Gains, s0: &State) -> Result<Self, MethodError> {
        params.validate()?;
        gains.validate_for(&METHOD, &params)?;
        let lqr = Lqr::design(&params, &gains.lqr)?;
        let mut c = Self {
            params,
            gains,
            e2t: gains.e2_target.value(&params),
            lqr,
            rail_lqr: None,
            on_rail_lqr: false,
            rig: RigDesign::default(),
            z: 0.0,
            last_x: None,
            friction: (0.0, 0.0),
            mode: Mode::Hold,
            speed_noise: [0.0; 2],
            raise: RaisePlan::new(0.0, s0, gains.raise_time),
            pumped: false,
            centre: FRAC_PI_2,
            remove_dir: 1.0,
            e2_ceiling: f64::INFINITY,
            recentre: false,
            final_dir: 1.0,
            maneuvers: Vec::new(),
            t_energy: None,
            events: EventLog::default(),
        };
        c.restart_ceiling(s0);
        c.mode = if s0.th1d.abs() <= gains.rest_speed && s0.xd.abs() <= CART_REST {
            c.after_stop(0.0, s0)
        } else {
            Mode::Stop
        };
        Ok(c)
    }

    /// The current mode as the swing-up's own enum ([`Controller::mode`]
    /// wraps it in a [`ModeId`]).
    pub fn current(&self) -> Mode {
        self.mode
    }

    /// The gains in use, as validated by [`SwingUp::new`] or
    /// [`SwingUp::set_gains`].
    pub fn gains(&self) -> &Gains {
        &self.gains
    }

    /// New gains from now on, keeping the mode and the record ("continue
    /// from here" with changed gains); the LQR is redesigned.
    pub fn set_gains(&mut self, gains: Gains) -> Result<(), MethodError> {
        gains.validate_for(&METHOD, &self.params)?;
        self.lqr = Lqr::design_for(&self.lqr_model(), &gains.lqr, &self.rig.lqr)?;
        self.rail_lqr = None;
        self.on_rail_lqr = false;
        self.e2t = gains.e2_target.value(&self.params);
        self.gains = gains;
        Ok(())
    }

    /// The E2T in use (J).
    pub fn e2_target(&self) -> f64 {
        self.e2t
    }

    /// The integrated cart position z = ∫x dt (m·s) of the running catch's
    /// integral action (0 without it).
    pub fn cart_integral(&self) -> f64 {
        self.z
    }

    /// The designed regulator (not the rail-shaped one a catch may switch to).
    pub fn lqr(&self) -> &Lqr {
        &self.lqr
    }

    /// The manoeuvres so far (entries into pump± and remove; the first 4096
    /// are kept).
    pub fn maneuvers(&self) -> &[Maneuver] {
        &self.maneuvers
    }

    /// The mode events so far, oldest first (the first 4096 are kept;
    /// [`SwingUp::event_count`] counts them all).
    pub fn events(&self) -> &[ModeEvent] {
        self.events.events()
    }

    /// Every mode switch so far, including those past the event log's 4096.
    pub fn event_count(&self) -> u64 {
        self.events.count()
    }

    /// θ̈1 under Case I: positive means a counter-clockwise manoeuvre.
    /// `None` where Case I is singular.
    pub fn direction_indicator(&self, s: &State) -> Option<f64> {
        self.case1_accel(s, self.gains.k1)
    }

    /// θ̈1 under Case I with gain `k1`.
    fn case1_accel(&self, s: &State, k1: f64) -> Option<f64> {
        let t = Terms::new(&self.params, s);
        let u = laws::case1(&self.params, &t, s, k1, self.gains.k2).ok()?;
        Some(t.accel(u[0], u[1])[1])
    }

    /// Case I's k1 for a removal.
    fn remove_k1(&self) -> f64 {
        -(1.0 + self.gains.remove_gain)
    }

    /// E2 that link 2 needs with link 1 resting at `th1`: E2T less the
    /// height link 2's pivot still has to rise, m2 g l1 (1 − sin θ1). At
    /// the upright it is E2T.
    pub fn energy_target_at(&self, th1: f64) -> f64 {
        let p = &self.params;
        self.e2t - p.m2 * p.g * p.l1 * (1.0 - libm::sin(th1))
    }

    /// The window is centred on the upright.
    fn at_top(&self) -> bool {
        self.centre == FRAC_PI_2
    }

    /// Link 1 relative to the window's centre.
    fn rel(&self, s: &State) -> f64 {
        if self.at_top() {
            th1_rel(s)
        } else {
            wrap_pi(s.th1 - self.centre)
        }
    }

    /// `e2` above the target: E2T at the top (the catch wants E2T
    /// whatever link 1's small offset), the target at link 1's angle
    /// elsewhere (what the raise from there will carry up).
    fn excess(&self, e2: f64, s: &State) -> f64 {
        let at = if self.at_top() { FRAC_PI_2 } else { s.th1 };
        e2 - self.energy_target_at(at)
    }

    /// Removal's band, as fractions of remove_margin·E2T: it starts above
    /// the first and ends (E2 after an instant stop) below the second. At
    /// the top the band lies above E2T, so the catch follows; elsewhere
    /// below the target, so the raise's own coupling has room.
    fn removal_band(&self) -> (f64, f64) {
        let m = self.gains.remove_margin * self.e2t;
        if self.at_top() {
            (m, 0.5 * m)
        } else {
            (0.0, -0.5 * m)
        }
    }

    /// Hold's next manoeuvre removes energy.
    fn must_remove(&self, s: &State) -> bool {
        self.excess(energy::e2(&self.params, s), s) > self.removal_band().0
    }

    /// Below zero once a removal has taken enough out.
    fn removal_left(&self, s: &State) -> f64 {
        self.excess(impulse::e2_after_stop(&self.params, s), s) - self.removal_band().1
    }

    /// Case I's θ̈1 for the manoeuvre hold would start now.
    fn hold_indicator(&self, s: &State) -> Option<f64> {
        if self.must_remove(s) {
            self.case1_accel(s, self.remove_k1())
        } else {
            self.direction_indicator(s)
        }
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
            Mode::Stop => "link 1 and the cart brake where they are; then remove energy, raise or hold",
            Mode::Raise => "raise ends on schedule with the cart home, then hold",
            Mode::Hold => "a manoeuvre starts when Case I would accelerate link 1 into the window",
            Mode::Remove => {
                "brake at the α edge, at 4 rad/s, or once E2 − |ΔE2| is down to the target; the brake loses eq. (19)"
            }
            Mode::PumpCcw | Mode::PumpCw => {
                "brake when link 1 would stop at the α edge, or when E2 − |ΔE2| reaches E2T"
            }
            Mode::Brake => "hold once link 1 is at rest",
            Mode::Final => {
                "LQR takes over as link 2 nears the top; if it turns back, pumping resumes"
            }
            Mode::Lqr => "re-catch from the current state if it leaves the catch region",
        }
    }

    fn switch(&mut self, t: f64, to: Mode, reason: &'static str) -> bool {
        self.events.keep(t, self.mode.id(), to.id(), reason);
        self.mode = to;
        true
    }

    /// The speeds (m/s, rad/s) under which the cart and link 1 count as
    /// stopped: the thresholds, or [`REST_SIGMAS`] σ of the sensors' noise.
    fn rest_thresholds(&self) -> [f64; 2] {
        let [cart, link] = self.speed_noise.map(|v| REST_SIGMAS * v);
        [cart.max(CART_REST), link.max(self.gains.rest_speed)]
    }

    /// Whether a stop is done: both speeds read under their thresholds.
    fn at_rest(&self, s: &State) -> bool {
        let [cart, link] = self.rest_thresholds();
        s.th1d.abs() <= link && s.xd.abs() <= cart
    }

    /// Energy link 2 would keep if link 1 stopped now, minus E2T.
    fn energy_margin(&self, s: &State) -> f64 {
        impulse::e2_after_stop(&self.params, s) - self.e2t
    }

    fn start_maneuver(&mut self, t: f64, s: &State, direction: i8, removes: bool) {
        if self.maneuvers.len() < ModeEvent::LOG {
            self.maneuvers.push(Maneuver {
                t_start: t,
                direction,
                removes,
                e2_before: energy::e2(&self.params, s),
                e2_after: f64::NAN,
                th1d_brake: f64::NAN,
                gain_bound_eq22: f64::NAN,
                gain_impulse_model: f64::NAN,
            });
        }
    }

    fn brake_maneuver(&mut self, s: &State) {
        let p = self.params;
        let k1 = if self.mode == Mode::Remove {
            self.remove_k1()
        } else {
            self.gains.k1
        };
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
        self.rel(s) + s.th1d / self.gains.k3
    }

    /// The predicted stop lies at or beyond the edge link 1 is moving
    /// towards: the sign of θ̇1 once |θ̇1| exceeds rest_speed, the
    /// manoeuvre's own direction before (a manoeuvre starting at an edge,
    /// with the brake's residual θ̇1 still pointing out, moves away from it).
    fn stop_beyond_edge(&self, s: &State) -> bool {
        let dir = if s.th1d.abs() > self.gains.rest_speed {
            s.th1d.signum()
        } else {
            match self.mode {
                Mode::PumpCcw => 1.0,
                Mode::Remove => self.remove_dir,
                _ => -1.0,
            }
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
            None if self.mode == Mode::Lqr => return self.balance(s),
            None => {
                own = Terms::new(&self.params, s);
                &own
            }
        };
        let (k1, k2, k3) = (self.gains.k1, self.gains.k2, self.gains.k3);
        let hold = || Output {
            u: laws::case2(terms, s, k2, k3),
            law: SwingUp::CASE2,
        };
        let case1 = |k1, k2| match laws::case1(&self.params, terms, s, k1, k2) {
            Ok(u) => Output {
                u,
                law: SwingUp::CASE1,
            },
            // Singular Case I: hold safely rather than divide by ~0.
            Err(_) => hold(),
        };
        let mut out = match self.mode {
            Mode::Stop => Output {
                u: laws::computed_torque(terms, -CART_STOP * s.xd, -k3 * s.th1d),
                law: SwingUp::CASE2,
            },
            Mode::Raise => Output {
                u: self.raise.inputs(terms, t, s),
                law: SwingUp::RAISE,
            },
            Mode::PumpCcw | Mode::PumpCw => case1(k1, k2),
            // The cart's residual speed would exchange energy with link 2:
            // removal stops it as fast as a stop does.
            Mode::Remove => case1(self.remove_k1(), CART_STOP),
            Mode::Hold | Mode::Brake | Mode::Final => hold(),
            Mode::Lqr => return self.balance(s),
        };
        if self.rig.friction_ff.is_some() {
            out.u[0] += self.coulomb_feed_forward(s);
        }
        out
    }

    /// The model the LQR is designed on: the believed one, less the cart
    /// friction fed forward (with feed-forward its Coulomb part is already
    /// out of `params`).
    fn lqr_model(&self) -> Params {
        let mut p = self.params;
        if let Some(f) = self.rig.friction_ff {
            p.b0 = self.friction.0 * (1.0 - f).max(0.0);
            p.c0 = self.friction.1 * (1.0 - f).max(0.0);
        }
        p
    }

    /// The believed Coulomb friction fed forward at `s` (N), in every mode.
    fn coulomb_feed_forward(&self, s: &State) -> f64 {
        self.rig
            .friction_ff
            .map_or(0.0, |f| f * self.friction.1 * libm::tanh(s.xd / FF_SPEED))
    }

    /// LQR's inputs: u = −K e (the paper), and with the rig-ready rows the
    /// integral term −ki·z and the friction feed-forward (the viscous part
    /// here; the laws' model carries it in the other modes).
    fn balance(&self, s: &State) -> Output {
        let lqr = self.active_lqr();
        if self.rig == RigDesign::default() {
            return lqr.output(s);
        }
        let mut out = if self.rig.edge == 0.0 {
            lqr.output_integral(s, self.z)
        } else {
            self.balance_on_edge(lqr, s)
        };
        if let Some(f) = self.rig.friction_ff {
            out.u[0] += f * self.friction.0 * s.xd + self.coulomb_feed_forward(s);
        }
        out
    }

    /// LQR about the equilibrium on the encoders' edges: link 1 at
    /// π/2 + edge, link 2 upright (θ2 = −edge), held by the joint torque's
    /// share of link 1's gravity, (m1·d1 + m2·l1)·g·cos θ1 (link 2, upright,
    /// adds none). At rest in the upright a state sits in the middle of a
    /// count and drifts unseen until it crosses an edge; on an edge any
    /// motion changes a count, and the extended filter's reading of the
    /// cell it is in pulls the estimate back every sample (docs/rig.md §4).
    fn balance_on_edge(&self, lqr: &Lqr, s: &State) -> Output {
        let edge = self.rig.edge;
        let mut off = *s;
        off.th1 -= edge;
        off.th2 += edge;
        let mut out = lqr.output_integral(&off, self.z);
        let p = &self.params;
        out.u[1] += (p.m1 * p.d1 + p.m2 * p.l1) * p.g * libm::cos(FRAC_PI_2 + edge);
        out
    }

    /// At a sample in LQR: z advanced by T·x of the previous sample (the
    /// design's z ← z + T·x), unless the cart force is at its limit and the
    /// step would push it further (anti-windup); the integral's share of u1
    /// is kept within [`INTEGRAL_FORCE`].
    fn integrate(&mut self, s: &State) {
        let Some(period) = self
            .rig
            .lqr
            .period
            .filter(|_| self.rig.lqr.integral.is_some())
        else {
            return;
        };
        let ki = self.active_lqr().ki[0];
        if let Some(x) = self.last_x {
            let dz = period * x;
            let u1 = self.balance(s).u[0];
            let pushes_further = (-ki * dz) * u1 > 0.0;
            let saturated = self.rig.u1_max.is_some_and(|m| u1.abs() >= m);
            if !(saturated && pushes_further) {
                self.z += dz;
            }
            if ki != 0.0 {
                let cap = INTEGRAL_FORCE / ki.abs();
                self.z = self.z.clamp(-cap, cap);
            }
        }
        self.last_x = Some(s.x);
    }
}

impl SwingUp {
    /// The energy ceiling of a (re)start from `s`.
    fn restart_ceiling(&mut self, s: &State) {
        let e2 = energy::e2(&self.params, s);
        self.e2_ceiling = e2.max(self.e2t) * (1.0 + ENERGY_CAP);
    }

    /// The ceiling a mode must keep E2 under (pumps aim at E2T, so theirs
    /// is E2T's).
    fn ceiling_guard(&self, s: &State) -> f64 {
        let ceiling = match self.mode {
            Mode::PumpCcw | Mode::PumpCw => self.e2t * (1.0 + ENERGY_CAP),
            _ => self.e2_ceiling,
        };
        ceiling - energy::e2(&self.params, s)
    }

    /// Link 1 and the cart are at rest after a stop (or at the start):
    /// remove energy where link 1 is, raise it, or hold at the top.
    fn after_stop(&mut self, t: f64, s: &State) -> Mode {
        let home = s.x.abs() < 1e-6 && s.xd.abs() < 1e-6;
        let recentre = std::mem::take(&mut self.recentre);
        if th1_rel(s).abs() <= self.gains.alpha && home && !recentre {
            self.centre = FRAC_PI_2;
            return Mode::Hold;
        }
        self.centre = s.th1;
        if self.must_remove(s) {
            return Mode::Hold;
        }
        self.start_raise(t, s);
        Mode::Raise
    }

    fn start_raise(&mut self, t: f64, s: &State) {
        self.centre = FRAC_PI_2;
        self.raise = RaisePlan::new(t, s, self.gains.raise_time);
    }

    /// How far LQR is from its catch region: negative once outside.
    fn lqr_margin(&self, s: &State) -> f64 {
        let angle = CATCH - th1_rel(s).abs().max(link2_from_top(s).abs());
        let e2 = energy::e2(&self.params, s);
        let energy = LQR_ENERGY_BAND - (e2 - self.e2t).abs() / self.e2t;
        angle.min(energy)
    }

    /// The regulator of the running catch.
    fn active_lqr(&self) -> &Lqr {
        match (&self.rail_lqr, self.on_rail_lqr) {
            (Some(l), true) => l,
            _ => &self.lqr,
        }
    }

    /// Chooses the regulator for a catch now: the designed LQR if its
    /// linear prediction keeps the cart within RAIL_USE·catch_rail, else
    /// the rail-shaped one if it does; `false` if neither does.
    fn choose_catch(&mut self, s: &State) -> bool {
        let limit = RAIL_USE * self.gains.catch_rail;
        self.on_rail_lqr = false;
        if self.lqr.predicted_travel(s) <= limit {
            return true;
        }
        self.design_rail_lqr();
        self.on_rail_lqr = self
            .rail_lqr
            .as_ref()
            .is_some_and(|l| l.predicted_travel(s) <= limit);
        self.on_rail_lqr
    }

    /// The rail-shaped LQR, unless it is designed already (or cannot be).
    fn design_rail_lqr(&mut self) {
        if self.rail_lqr.is_none() {
            let mut w = self.gains.lqr;
            w.q[0] *= RAIL_Q_X;
            self.rail_lqr = Lqr::design_for(&self.lqr_model(), &w, &self.rig.lqr)
                .ok()
                .map(Box::new);
        }
    }

    /// Back from the rail-shaped LQR to the designed one once the catch has
    /// settled ([`SETTLED_ERROR`]) where the designed one's prediction fits
    /// the rail: the rail-shaped gains answer the next push more violently
    /// (they pushed a 0.05 N·s push on tip 2 out of the energy band), and
    /// the balance at rest should not depend on how it was caught. The
    /// integral's force is kept across the change. True if the law changed.
    fn leave_rail_lqr(&mut self, s: &State) -> bool {
        let settled = s.upright_error().iter().all(|e| e.abs() <= SETTLED_ERROR);
        if !self.on_rail_lqr
            || !settled
            || self.lqr.predicted_travel(s) > RAIL_USE * self.gains.catch_rail
        {
            return false;
        }
        let rail_ki = self.active_lqr().ki[0];
        self.on_rail_lqr = false;
        let ki = self.lqr.ki[0];
        if ki != 0.0 {
            self.z *= rail_ki / ki;
        }
        true
    }

    /// A released state LQR takes directly: link 1 inside the α window,
    /// link 2 within handover_angle of the top (the swing-up's own catch
    /// test), E2 within LQR's band, and a catch whose predicted cart travel
    /// fits the rail.
    fn resumes_balance(&mut self, s: &State) -> bool {
        th1_rel(s).abs() <= self.gains.alpha
            && link2_from_top(s).abs() <= self.gains.handover_angle
            && self.lqr_margin(s) > 0.0
            && self.choose_catch(s)
    }

    /// Removal is done: E2 after an instant stop is within half the margin
    /// of the target.
    fn removed_enough(&self, s: &State) -> bool {
        self.removal_left(s) <= 0.0
    }

    /// Away from the top, removal can stall with link 1 at a window edge
    /// and Case I pulling it further out (gravity's pull on the pivot
    /// outweighs link 2's swing). If "further out" is downwards, the window
    /// moves one α that way; going down lowers the pivot, so E2 only falls.
    fn slide_down(&mut self, s: &State, dir: f64) {
        let (rel, a) = (self.rel(s), self.gains.alpha);
        let outward =
            (dir > 0.0 && rel >= a * (1.0 - ROOM)) || (dir < 0.0 && rel <= -a * (1.0 - ROOM));
        let next = self.centre + dir.signum() * a;
        if outward && libm::sin(next) < libm::sin(self.centre) {
            self.centre = next;
        }
    }

    /// Hold: start a manoeuvre if at rest with room in Case I's direction,
    /// or the raise once energy is low enough away from the top.
    fn update_hold(&mut self, t: f64, s: &State) -> bool {
        if s.th1d.abs() > self.gains.rest_speed {
            return false;
        }
        let removes = self.must_remove(s);
        if !removes && !self.at_top() {
            self.start_raise(t, s);
            return self.switch(t, Mode::Raise, "energy low enough to raise link 1");
        }
        let Some(dir) = self.hold_indicator(s) else {
            return false;
        };
        if removes && !self.at_top() {
            self.slide_down(s, dir);
        }
        let (rel, a) = (self.rel(s), self.gains.alpha);
        let sign: i8 = if dir > 0.0 && rel < a * (1.0 - ROOM) {
            1
        } else if dir < 0.0 && rel > -a * (1.0 - ROOM) {
            -1
        } else {
            return false;
        };
        self.start_maneuver(t, s, sign, removes);
        if removes {
            self.remove_dir = f64::from(sign);
            return self.switch(t, Mode::Remove, "E2 above its target: remove energy");
        }
        if sign > 0 {
            self.switch(t, Mode::PumpCcw, "u2c > u2b with room above")
        } else {
            self.switch(t, Mode::PumpCw, "u2c < u2b with room below")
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
            Mode::Stop => {
                let [cart, link] = self.rest_thresholds();
                g[0] = s.th1d.abs() - link;
                g[1] = s.xd.abs() - cart;
            }
            Mode::Raise => {
                g[0] = self.raise.t_end() - t;
                // Only once the schedule is done: earlier crossings of the
                // home box would cut steps for nothing.
                if t >= self.raise.t_end() {
                    g[1] = cart_home_guard(s);
                }
                g[2] = self.ceiling_guard(s);
            }
            Mode::Hold => g[0] = self.hold_indicator(s).unwrap_or(0.0),
            Mode::PumpCcw | Mode::PumpCw | Mode::Remove => {
                let stop = self.predicted_stop(s);
                g[0] = a - stop;
                g[1] = a + stop;
                g[2] = if self.mode == Mode::Remove {
                    self.removal_left(s)
                } else {
                    -self.energy_margin(s)
                };
                // E2 only falls in a removal: its fourth guard is the speed cap.
                g[3] = if self.mode == Mode::Remove {
                    REMOVE_SPEED - s.th1d.abs()
                } else {
                    self.ceiling_guard(s)
                };
            }
            Mode::Brake => g[0] = s.th1d.abs() - self.gains.rest_speed,
            Mode::Final => {
                g[0] = link2_from_top(s).abs() - self.gains.handover_angle;
                g[1] = self.final_dir * (s.th1d + s.th2d);
            }
            Mode::Lqr => g[0] = self.lqr_margin(s),
        }
        g
    }

    fn update(&mut self, t: f64, s: &State) -> bool {
        match self.mode {
            Mode::Stop if self.at_rest(s) => {
                let to = self.after_stop(t, s);
                self.switch(t, to, "link 1 and the cart stopped")
            }
            Mode::Raise if self.ceiling_guard(s) <= 0.0 => {
                self.switch(t, Mode::Stop, "the raise would lift E2 above its ceiling")
            }
            Mode::Raise if t >= self.raise.t_end() && cart_home_guard(s) <= 0.0 => {
                self.switch(t, Mode::Hold, "link 1 raised, the cart home")
            }
            Mode::Hold => self.update_hold(t, s),
            Mode::PumpCcw | Mode::PumpCw => {
                if self.energy_margin(s) >= 0.0 {
                    self.pumped = true;
                    self.t_energy.get_or_insert(t);
                    self.brake_maneuver(s);
                    self.switch(t, Mode::Brake, "E2 − |ΔE2| reached E2T")
                } else if self.stop_beyond_edge(s) {
                    self.brake_maneuver(s);
                    self.switch(t, Mode::Brake, "link 1 would stop at the α edge")
                } else if self.ceiling_guard(s) <= 0.0 {
                    self.brake_maneuver(s);
                    self.switch(t, Mode::Brake, "E2 at its ceiling")
                } else {
                    false
                }
            }
            Mode::Remove => {
                if s.th1d.abs() >= REMOVE_SPEED {
                    self.brake_maneuver(s);
                    self.switch(t, Mode::Brake, "link 1 at the removal's speed cap")
                } else if self.removed_enough(s) {
                    self.pumped = self.at_top();
                    self.brake_maneuver(s);
                    self.switch(t, Mode::Brake, "E2 − |ΔE2| down to the target")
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
                    if self.choose_catch(s) {
                        (self.z, self.last_x) = (0.0, None);
                        self.switch(t, Mode::Lqr, "link 2 near the top")
                    } else {
                        // Link 1 rests too far off the upright for this
                        // catch: centre it (stop, then raise), swing again.
                        self.pumped = false;
                        self.recentre = true;
                        self.switch(
                            t,
                            Mode::Stop,
                            "a catch now would overrun the rail: re-centre",
                        )
                    }
                } else if self.final_dir * (s.th1d + s.th2d) <= 0.0 {
                    self.pumped = false;
                    self.switch(t, Mode::Hold, "link 2 turned back: pump more")
                } else {
                    false
                }
            }
            Mode::Lqr if self.lqr_margin(s) <= 0.0 => {
                self.pumped = false;
                self.restart_ceiling(s);
                self.switch(t, Mode::Stop, "left the LQR catch region: re-catch")
            }
            Mode::Lqr => {
                self.integrate(s);
                self.leave_rail_lqr(s)
            }
            _ => false,
        }
    }

    /// Redesigns the LQR (and the rail-shaped one) for `rig`.
    fn design_for(&mut self, rig: &RigDesign) -> Result<(), LqrError> {
        if rig.friction_ff.is_some() && self.rig.friction_ff.is_none() {
            // The Coulomb part leaves the laws' model: it is fed forward.
            self.friction = (self.params.b0, self.params.c0);
            self.params.c0 = 0.0;
        }
        self.rig = *rig;
        self.lqr = Lqr::design_for(&self.lqr_model(), &self.gains.lqr, &rig.lqr)?;
        self.rail_lqr = None;
        self.on_rail_lqr = false;
        Ok(())
    }

    fn mode(&self) -> ModeId {
        self.mode.id()
    }
}

/// The impulse-momentum swing-up in the method list.
pub const METHOD: ControllerSpec = ControllerSpec {
    id: ID,
    modes: &MODES,
    laws: &LAWS,
    title: "impulse-momentum swing-up",
    help: "the paper's impulse-momentum swing-up with LQR hand-over",
    gains: &[
        GainGroup {
            heading: "Swing-up gains",
            open: true,
            names: &["k1", "k2", "k3", "alpha"],
        },
        GainGroup {
            heading: "Recovery (after a push)",
            open: false,
            names: &["remove_gain", "remove_margin", "catch_rail"],
        },
        GainGroup {
            heading: "Switching",
            open: false,
            names: &["rest_speed", "handover_angle", "raise_time"],
        },
    ],
    aims_at_e2: true,
    refuses: &[],
    not_realtime: None,
    prepare: None,
    rules: Gains::check_alpha,
    build: |i| Ok(Box::new(SwingUp::new(i.params, i.gains, &i.initial)?)),
};

impl ChosenController for SwingUp {
    fn gains(&self) -> &Gains {
        SwingUp::gains(self)
    }
    fn set_gains(&mut self, gains: Gains) -> Result<(), MethodError> {
        SwingUp::set_gains(self, gains)
    }
    fn e2_target(&self) -> Option<f64> {
        Some(SwingUp::e2_target(self))
    }
    fn t_energy_reached(&self) -> Option<f64> {
        SwingUp::t_energy_reached(self)
    }
    fn next_switch(&self) -> &'static str {
        SwingUp::next_switch(self)
    }
    fn log(&self) -> Option<&EventLog> {
        Some(&self.events)
    }
    /// The logs' room taken, the rail-shaped LQR designed now.
    fn realtime(&mut self) {
        self.events.reserve();
        self.maneuvers
            .reserve_exact(ModeEvent::LOG - self.maneuvers.len());
        self.design_rail_lqr();
    }
    fn maneuvers(&self) -> &[Maneuver] {
        SwingUp::maneuvers(self)
    }
    fn manoeuvre_gain(&self) -> Option<f64> {
        Some(self.gains.k1)
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
    fn set_speed_noise(&mut self, sigma: [f64; 2]) {
        self.speed_noise = sigma;
    }
    /// LQR again if the hand let go where the swing-up itself would hand
    /// over ([`SwingUp::resumes_balance`]); else a stop, as when LQR loses
    /// its catch: the ceiling from here.
    fn restart(&mut self, t: f64, s: &State) {
        self.pumped = false;
        self.restart_ceiling(s);
        if self.resumes_balance(s) {
            (self.z, self.last_x) = (0.0, None);
            self.switch(t, Mode::Lqr, "the hand let go inside the catch region");
        } else {
            self.switch(t, Mode::Stop, "the hand let go: start again");
        }
    }
    fn clone_box(&self) -> Box<dyn ChosenController> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
#[path = "swing_up_tests.rs"]
mod tests;
