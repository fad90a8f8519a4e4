//! Actuator and sensor realism around any controller: input saturation, a
//! finite rail, measurement noise on the states the controller sees, input
//! noise, a sampled controller with delay, actuator lag and encoders
//! ([`super::sampling`]), and — by building the inner controller with other
//! parameters than the plant's — model mismatch. Every knob is a row of
//! [`FIELDS`]: the CLI, links, sweeps and sliders read it.
//!
//! Noise is band-limited and smooth in time (a sum of sinusoids with seeded
//! random frequencies and phases), so the right-hand side stays smooth for
//! the adaptive solver, and the same seed gives the same run bit for bit.
//! The sum is tabulated: evaluated with its derivative at nodes [`NODE`]
//! apart and interpolated between them (cubic Hermite: continuous with its
//! derivative, within 1.1e-5 σ of the sum at the band's top), so a stage
//! costs a few multiplications instead of 12 sines per component.

use std::cell::RefCell;

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::rig_loop::{RigLoop, Sensed};
use super::sampling::{Encoders, Rig, Sampler};
use super::{Controller, ModeId, Output, MAX_GUARDS};
use crate::model::{Field, Params, State, Terms, FRICTION, PARAM_FIELDS};

/// Sinusoids per noisy state component.
const TONES: usize = 12;
/// Frequency band of the noise (Hz).
const BAND: (f64, f64) = (2.0, 40.0);
/// Spacing of the noise's nodes (s): 25 per period at the band's top, where
/// cubic Hermite interpolation is off by at most (ωh)⁴/384 = 1.04e-5 of a
/// tone's amplitude.
pub const NODE: f64 = 1e-3;

/// What noise to add: its size and seed (the tones follow from the seed).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NoiseSpec {
    /// Standard deviation per state component [x, ẋ, θ1, θ̇1, θ2, θ̇2].
    pub sigma: [f64; 6],
    /// The same seed gives the same noise on every target.
    pub seed: u64,
}

/// Seeded, smooth noise on N components (the state's six, or the two inputs).
#[derive(Clone, Debug)]
pub struct Noise<const N: usize = 6> {
    /// Standard deviation per component ([x, ẋ, θ1, θ̇1, θ2, θ̇2] for the state).
    pub sigma: [f64; N],
    /// The seed the tones were drawn from.
    pub seed: u64,
    /// (angular frequency rad/s, phase rad) per component and tone.
    tones: [[(f64, f64); TONES]; N],
    /// The nodes last computed. Stages advance in time and guards look one
    /// step back, so a few nodes serve nearly every evaluation.
    cache: RefCell<Nodes<N>>,
}

/// Nodes a noise keeps.
const CACHED: usize = 4;

/// A ring of computed nodes: by index, per component the sum of the tones
/// and its time derivative; and the slot to replace next.
#[derive(Clone, Debug)]
struct Nodes<const N: usize> {
    ring: [(i64, [[f64; 2]; N]); CACHED],
    next: usize,
}

impl<const N: usize> Noise<N> {
    /// Draws the tones of `seed`.
    pub fn new(sigma: [f64; N], seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut uniform = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        let tones = std::array::from_fn(|_| {
            std::array::from_fn(|_| {
                let f = BAND.0 + (BAND.1 - BAND.0) * uniform();
                (std::f64::consts::TAU * f, std::f64::consts::TAU * uniform())
            })
        });
        Self {
            sigma,
            seed,
            tones,
            cache: RefCell::new(Nodes {
                ring: [(i64::MIN, [[0.0; 2]; N]); CACHED],
                next: 0,
            }),
        }
    }

    /// Per component, the sum of its tones and the sum's time derivative
    /// at node k (zero for components of zero σ).
    fn node(&self, k: i64) -> [[f64; 2]; N] {
        let mut cache = self.cache.borrow_mut();
        if let Some(hit) = cache.ring.iter().find(|n| n.0 == k) {
            return hit.1;
        }
        let t = k as f64 * NODE;
        let node = std::array::from_fn(|i| {
            if self.sigma[i] == 0.0 {
                return [0.0; 2];
            }
            self.tones[i].iter().fold([0.0, 0.0], |[v, d], &(w, ph)| {
                let (s, c) = libm::sincos(w * t + ph);
                [v + s, d + w * c]
            })
        });
        let slot = cache.next;
        cache.ring[slot] = (k, node);
        cache.next = (slot + 1) % CACHED;
        node
    }

    /// Adds the noise at time t to `a` (components of zero σ untouched).
    pub fn add(&self, t: f64, a: &mut [f64; N]) {
        // Each tone has variance ½; the sum of TONES has TONES/2.
        let norm = (2.0 / TONES as f64).sqrt();
        let x = t / NODE;
        let k = libm::floor(x);
        let (n0, n1) = (self.node(k as i64), self.node(k as i64 + 1));
        let u = x - k;
        // Cubic Hermite basis on [0, 1]; the derivatives scaled by NODE.
        let (u2, u3) = (u * u, u * u * u);
        let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
        let h10 = u3 - 2.0 * u2 + u;
        let h01 = -2.0 * u3 + 3.0 * u2;
        let h11 = u3 - u2;
        for (i, v) in a.iter_mut().enumerate() {
            if self.sigma[i] != 0.0 {
                let ([v0, d0], [v1, d1]) = (n0[i], n1[i]);
                let n = h00 * v0 + h10 * NODE * d0 + h01 * v1 + h11 * NODE * d1;
                *v += self.sigma[i] * norm * n;
            }
        }
    }
}

/// Equal noises have equal tones; the cache is not part of the value.
impl<const N: usize> PartialEq for Noise<N> {
    fn eq(&self, other: &Self) -> bool {
        self.sigma == other.sigma && self.seed == other.seed && self.tones == other.tones
    }
}

impl Noise {
    /// The measured state at time t.
    pub fn apply(&self, t: f64, s: &State) -> State {
        let mut a = s.to_array();
        self.add(t, &mut a);
        State::from_array(a)
    }
}

/// What the controller believes one plant parameter to be.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Belief {
    /// The controller's nominal model: the plant's value, except friction,
    /// which a nominal model leaves out ([`FRICTION`] rows believe 0).
    #[default]
    Nominal,
    /// The plant's value times this factor (the app's mass sliders).
    Scale(f64),
    /// This value, whatever the plant's (the CLI's `--believe`).
    Value(f64),
}

/// What is made realistic. Every knob is off (`None`) by default.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Realism {
    /// |u1| limit (N).
    pub u1_max: Option<f64>,
    /// |u2| limit (N·m).
    pub u2_max: Option<f64>,
    /// Half-length of the rail (m): the run fails when |x| reaches it.
    pub rail_half: Option<f64>,
    /// Measurement noise on the states the controller sees.
    pub noise: Option<NoiseSpec>,
    /// Model mismatch: per row of the parameter table, what the controller
    /// believes.
    pub believe: [Belief; PARAM_FIELDS.len()],
    /// Sample rate of the controller (Hz), its command held between
    /// samples; `None`: continuous, as in the paper.
    pub control_rate: Option<f64>,
    /// Pure delay from a sample to its command acting (s).
    pub delay: Option<f64>,
    /// Time constant of the actuators' first-order lag (s).
    pub actuator_lag: Option<f64>,
    /// σ of the cart force's noise (N).
    pub u1_noise: Option<f64>,
    /// σ of the joint torque's noise (N·m).
    pub u2_noise: Option<f64>,
    /// Joint encoders' counts per revolution.
    pub enc_counts: Option<f64>,
    /// Cart encoder's resolution (m per count).
    pub enc_cart: Option<f64>,
    /// Cut-off of the velocity estimate's low-pass (Hz); `None`: the row's default.
    pub enc_filter: Option<f64>,
    /// Rig-ready: the balancing LQR designed for the sampled plant
    /// (discrete Riccati, zero-order hold); any value switches it on.
    pub dlqr: Option<f64>,
    /// Rig-ready: integral action on the cart position in the (discrete)
    /// balancing LQR, this the weight on ∫x dt in Q.
    pub integral: Option<f64>,
    /// Rig-ready: the fraction of the believed cart friction fed forward
    /// while LQR balances (the believed c0, b0 are `believe` rows).
    pub friction_ff: Option<f64>,
    /// Rig-ready: the delay (s) the predictor believes; the state is
    /// predicted this far ahead on the controller's model.
    pub predict_delay: Option<f64>,
    /// Rig-ready: the actuator lag (s) the predictor believes: the inputs
    /// in flight pass through it in the prediction (`invert_lag` inverts it).
    pub predict_lag: Option<f64>,
    /// Rig-ready: commands shaped so the believed actuator lag
    /// (`predict_lag`) acts as this shorter one (s): the lag inverted down
    /// to it. Needs `predict_lag`.
    pub invert_lag: Option<f64>,
    /// Rig-ready: a model-based observer runs the controller on its
    /// estimate instead of the measurement; this is the process noise σ
    /// (on the accelerations, m/s² and rad/s²) its steady-state gain assumes.
    pub estimator: Option<f64>,
    /// Rig-ready: the observer is an extended Kalman filter (covariance
    /// stepped with the model's Jacobian, encoder readings used for what
    /// they say); any value switches it on. Needs `estimator`.
    pub ekf: Option<f64>,
    /// Rig-ready: the balance point half a count of the joint encoders off
    /// the top, on their cells' edges (link 1 past the vertical, link 2
    /// upright, the joint torque holding link 1's share of gravity), so
    /// that any motion of the links changes a count; any value switches it
    /// on. Needs `enc_counts`.
    pub balance_edge: Option<f64>,
    /// Seed of the input noise (the measurement noise has its own).
    pub seed: u64,
}

impl Default for Realism {
    fn default() -> Self {
        Self {
            u1_max: None,
            u2_max: None,
            rail_half: None,
            noise: None,
            believe: [Belief::Nominal; PARAM_FIELDS.len()],
            control_rate: None,
            delay: None,
            actuator_lag: None,
            u1_noise: None,
            u2_noise: None,
            enc_counts: None,
            enc_cart: None,
            enc_filter: None,
            dlqr: None,
            integral: None,
            friction_ff: None,
            predict_delay: None,
            predict_lag: None,
            invert_lag: None,
            estimator: None,
            ekf: None,
            balance_edge: None,
            seed: 1,
        }
    }
}

/// Velocities are 10× noisier than positions and angles in the one-knob
/// noise (a difference of noisy positions is noisier than they are).
pub const VELOCITY_NOISE: f64 = 10.0;

/// Noise of σ on positions and angles and [`VELOCITY_NOISE`]·σ on velocities.
pub fn noise_of(sigma: f64, seed: u64) -> NoiseSpec {
    let v = VELOCITY_NOISE * sigma;
    NoiseSpec {
        sigma: [sigma, v, sigma, v, sigma, v],
        seed,
    }
}

/// A row over an optional knob: NaN when off, setting switches it on.
macro_rules! optional {
    ($name:literal, $label:literal, $unit:literal, ($lo:expr, $hi:expr), $scale:ident, $on:expr, $help:literal, $f:ident) => {
        Field::<Realism> {
            name: $name,
            label: $label,
            unit: $unit,
            range: ($lo, $hi),
            scale: crate::model::Scale::$scale,
            default: $on,
            help: $help,
            get: |r| r.$f.unwrap_or(f64::NAN),
            set: |r, v| r.$f = Some(v),
        }
    };
}

/// Every realism knob. `default` is the value a knob takes when switched
/// on; `get` is NaN while it is off.
#[rustfmt::skip]
pub const FIELDS: [Field<Realism>; 21] = [
    optional!("u1_max", "u1 limit", "N", (0.5, 500.0), Log, 40.0, "saturate the cart force at ±this", u1_max),
    optional!("u2_max", "u2 limit", "N·m", (0.1, 200.0), Log, 15.0, "saturate the joint torque at ±this", u2_max),
    optional!("rail_half", "rail half-length", "m", (0.001, 5.0), Log, 0.3, "the run stops when the cart reaches an end", rail_half),
    Field {
        name: "noise", label: "noise σ", unit: "m, rad", range: (1e-6, 0.1), scale: crate::model::Scale::Log,
        default: 1e-3, help: "σ on positions and angles the controller sees (velocities 10×)",
        get: |r| r.noise.map_or(f64::NAN, |n| n.sigma[0]),
        set: |r, v| r.noise = Some(noise_of(v, r.noise.map_or(r.seed, |n| n.seed))),
    },
    optional!("control_rate", "control rate", "Hz", (50.0, 1e5), Log, 1000.0, "sample the state and hold the inputs between samples (zero-order hold)", control_rate),
    optional!("delay", "input delay", "s", (1e-5, 0.05), Log, 1e-3, "a sampled command acts this much later", delay),
    optional!("actuator_lag", "actuator lag", "s", (1e-5, 0.05), Log, 1e-3, "first-order lag of both actuators (time constant)", actuator_lag),
    optional!("u1_noise", "u1 noise σ", "N", (1e-3, 50.0), Log, 1.0, "smooth noise added to the cart force", u1_noise),
    optional!("u2_noise", "u2 noise σ", "N·m", (1e-4, 10.0), Log, 0.1, "smooth noise added to the joint torque", u2_noise),
    optional!("enc_counts", "encoder counts", "/rev", (64.0, 1e6), Log, 4096.0, "joint encoders: angles on a grid of 2π/counts", enc_counts),
    optional!("enc_cart", "cart encoder", "m/count", (1e-7, 1e-2), Log, 1e-5, "cart encoder: position on a grid of this", enc_cart),
    optional!("enc_filter", "velocity filter", "Hz", (1.0, 1e4), Log, 200.0, "cut-off of the low-pass on the encoders' backward difference", enc_filter),
    optional!("dlqr", "discrete LQR", "", (1.0, 1.0), Linear, 1.0, "rig-ready: the balancing LQR designed for the sampled plant (discrete Riccati, zero-order hold)", dlqr),
    optional!("integral", "cart integral", "1/(m·s)²", (1e-2, 1e7), Log, 1e5, "rig-ready: integral action on the cart position in the discrete LQR (this weight on ∫x dt)", integral),
    optional!("predict_delay", "predicted delay", "s", (1e-5, 0.05), Log, 1e-3, "rig-ready: the state is predicted this far ahead (the delay the controller believes) with the inputs in flight", predict_delay),
    optional!("predict_lag", "predicted lag", "s", (1e-5, 0.05), Log, 1e-3, "rig-ready: the actuator lag the predictor believes (shapes the inputs in flight in the prediction)", predict_lag),
    optional!("invert_lag", "lag inverted to", "s", (1e-5, 0.05), Log, 1e-3, "rig-ready: each command shaped so the believed actuator lag (predicted lag) acts as this shorter one, as far as the limits allow; needs the predicted lag", invert_lag),
    optional!("estimator", "state observer", "m/s², rad/s²", (1e-5, 1e5), Log, 30.0, "rig-ready: the controller runs on a model-based estimate corrected by the encoders (steady-state Kalman gain for this process noise σ)", estimator),
    optional!("ekf", "extended filter", "", (1.0, 1.0), Linear, 1.0, "rig-ready: the observer's covariance follows the model through the swing-up, and an encoder's reading counts for what it says (a new count: its cell's edge was crossed; the same count: inside the cell); needs the state observer", ekf),
    optional!("balance_edge", "balance on an edge", "", (1.0, 1.0), Linear, 1.0, "rig-ready: the balance point half a count of the joint encoders off the top, on their cells' edges, so that any motion of the links changes a count; needs the joint encoders", balance_edge),
    optional!("friction_ff", "friction feed-forward", "", (0.05, 1.0), Linear, 0.6, "rig-ready: this fraction of the believed cart friction (believe c0, b0) fed forward while LQR balances", friction_ff),
];

/// A rejected realism setting, naming the field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RealismError {
    /// A knob is not a positive finite number.
    #[error("{} must be a positive finite number, got {value}", label(field))]
    NotPositive {
        /// The row's name in [`FIELDS`].
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A noise σ that is negative or not finite.
    #[error("noise σ must be finite and ≥ 0, got {0}")]
    Noise(f64),
    /// The rig-ready LQR could not be designed.
    #[error("the rig-ready LQR could not be designed: {0}")]
    Design(super::LqrError),
    /// A delay, lag or encoder without a sampled controller.
    #[error("{} needs a sampled controller: switch on the {} (a continuous law with it would be a delay-differential equation or have no sample to difference over)", label(.0), label("control_rate"))]
    NeedsRate(&'static str),
    /// A row that refines another without that one on (the row, the one
    /// it needs).
    #[error("{} refines the {}: switch that on too", label(.0), label(.1))]
    Needs(&'static str, &'static str),
}

/// The label people see for realism row `name` (the CLI words its own
/// messages by flag).
fn label(name: &str) -> &str {
    crate::model::field::find(&FIELDS, name).map_or(name, |f| f.label)
}

impl RealismError {
    /// The knob the error is about (a row of [`FIELDS`]).
    pub fn field(&self) -> &'static str {
        match self {
            RealismError::NotPositive { field, .. }
            | RealismError::NeedsRate(field)
            | RealismError::Needs(field, _) => field,
            RealismError::Noise(_) => "noise",
            RealismError::Design(_) => "dlqr",
        }
    }
}

/// Rows that only act on a sampled controller.
const SAMPLED_ONLY: [&str; 14] = [
    "balance_edge",
    "estimator",
    "ekf",
    "invert_lag",
    "predict_delay",
    "predict_lag",
    "delay",
    "actuator_lag",
    "enc_counts",
    "enc_cart",
    "enc_filter",
    "dlqr",
    "integral",
    "friction_ff",
];

impl Realism {
    /// The model the controller believes, given the plant's.
    pub fn believed(&self, plant: &Params) -> Params {
        let mut p = *plant;
        for (f, b) in PARAM_FIELDS.iter().zip(self.believe) {
            match b {
                Belief::Nominal if FRICTION.contains(&f.name) => (f.set)(&mut p, 0.0),
                Belief::Nominal => {}
                Belief::Scale(k) => (f.set)(&mut p, (f.get)(plant) * k),
                Belief::Value(v) => (f.set)(&mut p, v),
            }
        }
        p
    }

    /// Whether the controller's model differs from its nominal one by choice.
    pub fn mismatched(&self) -> bool {
        self.believe.iter().any(|b| *b != Belief::Nominal)
    }

    /// Every optional knob but the noise, by its row's name.
    fn knobs(&self) -> [(&'static str, Option<f64>); 20] {
        [
            ("u1_max", self.u1_max),
            ("u2_max", self.u2_max),
            ("rail_half", self.rail_half),
            ("control_rate", self.control_rate),
            ("delay", self.delay),
            ("actuator_lag", self.actuator_lag),
            ("u1_noise", self.u1_noise),
            ("u2_noise", self.u2_noise),
            ("enc_counts", self.enc_counts),
            ("enc_cart", self.enc_cart),
            ("enc_filter", self.enc_filter),
            ("dlqr", self.dlqr),
            ("integral", self.integral),
            ("friction_ff", self.friction_ff),
            ("predict_delay", self.predict_delay),
            ("predict_lag", self.predict_lag),
            ("invert_lag", self.invert_lag),
            ("estimator", self.estimator),
            ("ekf", self.ekf),
            ("balance_edge", self.balance_edge),
        ]
    }

    /// Switches the optional knob `name` off; false if there is no such row.
    pub fn clear(&mut self, name: &str) -> bool {
        let slot = match name {
            "u1_max" => &mut self.u1_max,
            "u2_max" => &mut self.u2_max,
            "rail_half" => &mut self.rail_half,
            "control_rate" => &mut self.control_rate,
            "delay" => &mut self.delay,
            "actuator_lag" => &mut self.actuator_lag,
            "u1_noise" => &mut self.u1_noise,
            "u2_noise" => &mut self.u2_noise,
            "enc_counts" => &mut self.enc_counts,
            "enc_cart" => &mut self.enc_cart,
            "enc_filter" => &mut self.enc_filter,
            "dlqr" => &mut self.dlqr,
            "integral" => &mut self.integral,
            "friction_ff" => &mut self.friction_ff,
            "predict_delay" => &mut self.predict_delay,
            "predict_lag" => &mut self.predict_lag,
            "invert_lag" => &mut self.invert_lag,
            "estimator" => &mut self.estimator,
            "ekf" => &mut self.ekf,
            "balance_edge" => &mut self.balance_edge,
            "noise" => {
                self.noise = None;
                return true;
            }
            _ => return false,
        };
        *slot = None;
        true
    }

    /// The sampled rig, if the controller is sampled.
    pub fn rig(&self) -> Option<Rig> {
        let rate = self.control_rate?;
        let encoders = (self.enc_counts.is_some() || self.enc_cart.is_some()).then(|| Encoders {
            counts: self.enc_counts.unwrap_or(0.0),
            cart: self.enc_cart.unwrap_or(0.0),
            cutoff: self.enc_filter.unwrap_or(
                crate::model::field::find(&FIELDS, "enc_filter").map_or(200.0, |f| f.default),
            ),
        });
        Some(Rig {
            period: 1.0 / rate,
            delay: self.delay.unwrap_or(0.0),
            lag: self.actuator_lag.unwrap_or(0.0),
            encoders,
        })
    }

    /// The rows that are on, by their table names, in table order (`noise`
    /// and, for a mismatched model, `believe` last): what a method that
    /// honours only some rows checks ([`super::ControllerSpec::refuses`]).
    pub fn rows_on(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.knobs()
            .into_iter()
            .filter_map(|(row, v)| v.map(|_| row))
            .chain(self.noise.map(|_| "noise"))
            .chain(self.mismatched().then_some("believe"))
    }

    /// What the controller is told to redesign for the rig, if any
    /// rig-ready row is on: the LQR sampled at the control rate (with
    /// `dlqr` or `integral`), integral action, friction feed-forward, the
    /// balance point on the encoders' edges.
    pub fn rig_design(&self) -> Option<super::RigDesign> {
        if self.dlqr.is_none()
            && self.integral.is_none()
            && self.friction_ff.is_none()
            && self.balance_edge.is_none()
        {
            return None;
        }
        let discrete = self.dlqr.is_some() || self.integral.is_some();
        Some(super::RigDesign {
            lqr: super::Design {
                period: self.control_rate.filter(|_| discrete).map(|r| 1.0 / r),
                integral: self.integral,
            },
            friction_ff: self.friction_ff,
            u1_max: self.u1_max,
            edge: match (self.balance_edge, self.enc_counts) {
                (Some(_), Some(counts)) => 0.5 * std::f64::consts::TAU / counts,
                _ => 0.0,
            },
        })
    }

    /// Checks every knob (the believed model is checked where it is built,
    /// as a parameter set).
    pub fn validate(&self) -> Result<(), RealismError> {
        for (field, v) in self.knobs() {
            let Some(value) = v else { continue };
            if !(value.is_finite() && value > 0.0) {
                return Err(RealismError::NotPositive { field, value });
            }
            if self.control_rate.is_none() && SAMPLED_ONLY.contains(&field) {
                return Err(RealismError::NeedsRate(field));
            }
        }
        for (row, on, needs, needed) in [
            ("ekf", self.ekf, "estimator", self.estimator),
            (
                "balance_edge",
                self.balance_edge,
                "enc_counts",
                self.enc_counts,
            ),
            (
                "invert_lag",
                self.invert_lag,
                "predict_lag",
                self.predict_lag,
            ),
        ] {
            if on.is_some() && needed.is_none() {
                return Err(RealismError::Needs(row, needs));
            }
        }
        let sigma = self.noise.as_ref().map_or(&[0.0; 6], |n| &n.sigma);
        if let Some(&s) = sigma.iter().find(|s| !(s.is_finite() && **s >= 0.0)) {
            return Err(RealismError::Noise(s));
        }
        Ok(())
    }
}

/// A controller seen through [`Realism`]: the plant's side of the rig
/// (the sensors' noise and encoders, the actuators' noise, delay and lag,
/// the rail) around the controller's own sampled part ([`RigLoop`], what
/// a rig's firmware runs).
#[derive(Clone, Debug)]
pub struct Realistic<C> {
    /// The controller, which sees measured states.
    pub inner: C,
    /// What is made realistic (fixed once built: the noise and the rig are
    /// drawn from it in [`Realistic::new`]).
    realism: Realism,
    /// The noise of `realism.noise`, its tones drawn once.
    noise: Option<Noise>,
    /// Noise on the two inputs.
    input_noise: Option<Noise<2>>,
    /// The sampled rig's clock, delay line and actuators, if the
    /// controller is sampled.
    sampler: Option<Sampler>,
    /// The encoders the sensors read through.
    encoders: Option<Encoders>,
    /// The controller's part of each sample, if it is sampled.
    control: Option<RigLoop>,
    /// What a rig's log holds, sample by sample, once asked to keep it.
    readings: Option<Vec<Reading>>,
    failure: Option<String>,
}

/// What a rig records at one sample ([`Realistic::record_readings`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reading {
    /// The sample's time (s): its index times the period, as the rig's
    /// clock has it.
    pub t: f64,
    /// What the sensors read: encoder positions, or the state with its
    /// noise where no encoders are modelled.
    pub sensed: Sensed,
    /// The command sent: after the actuators' limits, before the input
    /// noise and the delay.
    pub sent: [f64; 2],
}

impl<C: Controller> Realistic<C> {
    /// Fails on a knob that is not positive, a σ that is not ≥ 0, or a
    /// delay, lag or encoder without a control rate.
    pub fn new(mut inner: C, realism: Realism) -> Result<Self, RealismError> {
        let control = RigLoop::configure(&mut inner, &realism)?;
        let input = [realism.u1_noise, realism.u2_noise];
        let rig = realism.rig();
        Ok(Self {
            realism,
            noise: realism.noise.map(|n| Noise::new(n.sigma, n.seed)),
            input_noise: (input != [None; 2])
                .then(|| Noise::new(input.map(|s| s.unwrap_or(0.0)), realism.seed ^ INPUT_SEED)),
            sampler: rig.map(Sampler::new),
            encoders: rig.and_then(|r| r.encoders),
            control,
            inner,
            readings: None,
            failure: None,
        })
    }

    /// From now on keeps every sample's [`Reading`] (a sampled controller
    /// only: a continuous one has no samples to log).
    pub fn record_readings(&mut self) {
        self.readings.get_or_insert_with(Vec::new);
    }

    /// The readings kept since [`Realistic::record_readings`].
    pub fn readings(&self) -> &[Reading] {
        self.readings.as_deref().unwrap_or(&[])
    }

    /// Whether the sensors read rates: without encoders a sample reads the
    /// whole state; with them, positions only.
    pub fn reads_rates(&self) -> bool {
        self.control.as_ref().is_some_and(RigLoop::reads_rates)
    }

    /// The observer's last estimate and its time, with `estimator` on:
    /// compare with the true state to see what the filter does.
    pub fn estimate(&self) -> Option<(f64, State)> {
        self.observer().and_then(|e| e.estimate())
    }

    /// The observer's estimate of the state at `t` ([`super::estimate::Estimator::estimate_at`]),
    /// with `estimator` on.
    pub fn estimate_at(&self, t: f64) -> Option<State> {
        self.observer().and_then(|e| e.estimate_at(t))
    }

    fn observer(&self) -> Option<&super::estimate::Estimator> {
        self.control.as_ref().and_then(RigLoop::estimator)
    }

    /// The estimate's error at `t` against the true state `truth`:
    /// estimate − true, per component [x, ẋ, θ1, θ̇1, θ2, θ̇2], with
    /// `estimator` on. A diagnostic for the simulation's records: the
    /// controller never sees it.
    pub fn estimate_error(&self, t: f64, truth: &State) -> Option<[f64; 6]> {
        let (e, s) = (self.estimate_at(t)?.to_array(), truth.to_array());
        Some(std::array::from_fn(|i| e[i] - s[i]))
    }

    /// The observer's steady-state error covariance after a correction
    /// ([`super::estimate::Estimator::covariance`]), with `estimator` on.
    pub fn estimate_covariance(&self) -> Option<[[f64; 6]; 6]> {
        self.observer().map(|e| e.covariance())
    }

    /// What is made realistic.
    pub fn realism(&self) -> &Realism {
        &self.realism
    }

    fn measured(&self, t: f64, s: &State) -> State {
        match &self.noise {
            Some(n) => n.apply(t, s),
            None => *s,
        }
    }

    /// True if an input is at its limit at (t, s).
    pub fn saturated(&self, t: f64, s: &State) -> [bool; 2] {
        let u = self.output(t, s).u;
        let lim = [self.realism.u1_max, self.realism.u2_max];
        std::array::from_fn(|i| lim[i].is_some_and(|m| u[i].abs() >= m * (1.0 - 1e-12)))
    }

    /// The controller's command at `t` as the actuators apply it: input
    /// noise added, then the actuators' limits.
    fn command(&self, t: f64, mut out: Output) -> Output {
        if let Some(n) = &self.input_noise {
            n.add(t, &mut out.u);
        }
        for (u, lim) in out
            .u
            .iter_mut()
            .zip([self.realism.u1_max, self.realism.u2_max])
        {
            if let Some(m) = lim {
                *u = u.clamp(-m, m);
            }
        }
        out
    }

    /// Samples at `t`: the sensors read the plant, the controller's part
    /// runs on the reading at the rig's clock, and its command enters the
    /// delay line.
    fn sample(&mut self, t: f64, s: &State) {
        let seen = self.measured(t, s);
        let (Some(sampler), Some(control)) = (self.sampler.as_mut(), self.control.as_mut()) else {
            return;
        };
        // The rig's clock: the sample's own instant (t is within 1e-12 s).
        let clock = sampler.next_sample();
        let sensed = match &self.encoders {
            Some(e) => Sensed {
                positions: e.read(&seen),
                rates: None,
            },
            None => Sensed {
                positions: [seen.x, seen.th1, seen.th2],
                rates: Some([seen.xd, seen.th1d, seen.th2d]),
            },
        };
        let c = control.step(&mut self.inner, clock, &sensed);
        if let Some(log) = &mut self.readings {
            log.push(Reading {
                t: clock,
                sensed,
                sent: c.sent,
            });
        }
        let out = self.command(
            t,
            Output {
                u: c.demand,
                law: c.law,
            },
        );
        let sampler = self.sampler.as_mut().expect("checked above");
        sampler.command(t, out.u, out.law);
        sampler.apply_due(t);
    }
}

/// Mixed into the seed of the input noise, so that it differs from the
/// measurement noise of the same seed.
const INPUT_SEED: u64 = 0x9e37_79b9_7f4a_7c15;

impl<C: Controller> Controller for Realistic<C> {
    fn estimate_error(&self, t: f64, truth: &State) -> Option<[f64; 6]> {
        Realistic::estimate_error(self, t, truth)
    }

    fn output(&self, t: f64, s: &State) -> Output {
        if let Some(sampler) = &self.sampler {
            let (u, law) = sampler.applied(t);
            return Output { u, law };
        }
        self.command(t, self.inner.output(t, &self.measured(t, s)))
    }

    /// Without noise the controller sees the plant's state, so the plant's
    /// terms are passed on.
    fn output_given(&self, t: f64, s: &State, plant: &Terms) -> Output {
        match (self.realism.noise, &self.sampler) {
            (None, None) => self.command(t, self.inner.output_given(t, s, plant)),
            _ => self.output(t, s),
        }
    }

    /// A sampled controller switches only at samples: only the rail's
    /// guard is located between them.
    fn guards(&self, t: f64, s: &State) -> [f64; MAX_GUARDS] {
        let mut g = if self.sampler.is_some() {
            [1.0; MAX_GUARDS]
        } else {
            self.inner.guards(t, &self.measured(t, s))
        };
        if let Some(r) = self.realism.rail_half {
            g[MAX_GUARDS - 1] = r - s.x.abs();
        }
        g
    }

    /// Sampled, the controller's part starts the controller at its first
    /// sample; continuous, it starts on what the sensors see now.
    fn start(&mut self, t: f64, s: &State) {
        if self.sampler.is_some() {
            self.sample(t, s);
        } else {
            let m = self.measured(t, s);
            self.inner.start(t, &m);
        }
    }

    /// Sampled, the inner controller acts only at samples; continuous,
    /// its own breakpoints (recorded inputs' rows) end the steps.
    fn breakpoint(&self) -> f64 {
        self.sampler
            .as_ref()
            .map_or_else(|| self.inner.breakpoint(), Sampler::breakpoint)
    }

    fn update(&mut self, t: f64, s: &State) -> bool {
        if let Some(r) = self.realism.rail_half.filter(|r| s.x.abs() >= *r) {
            self.failure.get_or_insert_with(|| {
                format!("the cart hit the end of the rail (|x| = {r} m) at t = {t:.4} s")
            });
            return false;
        }
        let Some(sampler) = self.sampler.as_mut() else {
            let m = self.measured(t, s);
            return self.inner.update(t, &m);
        };
        // A delayed command may take effect between samples.
        let mut changed = sampler.apply_due(t);
        if sampler.sample_due(t) {
            self.sample(t, s);
            changed = true;
        }
        changed
    }

    fn mode(&self) -> ModeId {
        self.inner.mode()
    }

    fn failure(&self) -> Option<&str> {
        self.failure.as_deref().or(self.inner.failure())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tabulated_noise_follows_the_sum_of_its_tones() {
        let noise = Noise::<2>::new([1.0, 0.0], 7);
        let norm = (2.0 / TONES as f64).sqrt();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut worst: f64 = 0.0;
        let mut t = 0.0;
        for _ in 0..20_000 {
            // Forward in small steps, with a jump back now and then.
            t += 2e-4 * (rng.next_u64() % 8) as f64;
            if rng.next_u64() % 50 == 0 {
                t = (t - 0.05).max(0.0);
            }
            let mut a = [0.0; 2];
            noise.add(t, &mut a);
            let exact: f64 = noise.tones[0]
                .iter()
                .map(|&(w, ph)| libm::sin(w * t + ph))
                .sum::<f64>()
                * norm;
            worst = worst.max((a[0] - exact).abs());
            assert_eq!(a[1], 0.0, "a component of zero σ is untouched");
        }
        // 12 tones, each within (ωh)⁴/384 ≤ 1.04e-5 of itself, times norm.
        assert!(worst < 5.2e-5, "worst {worst:e}");
        assert!(worst > 0.0, "tabulated, not summed");
    }

    /// Equal noises: the same σ and seed (so the same tones), whatever
    /// their caches hold; either differing makes them differ. `apply` adds
    /// to the state what `add` adds to its array.
    #[test]
    fn a_noise_is_its_sigma_and_seed() {
        let sigma = [1e-3, 1e-2, 1e-3, 1e-2, 1e-3, 1e-2];
        let a = Noise::new(sigma, 5);
        let s = State::from_array([0.1, 0.2, 1.0, -0.5, 0.3, 2.0]);
        let noisy = a.apply(0.37, &s);
        let b = Noise::new(sigma, 5);
        assert_eq!(a, b, "a cache filled on one side only");
        assert_ne!(a, Noise::new(sigma, 6));
        assert_ne!(a, Noise::new([2e-3; 6], 5));
        let mut arr = s.to_array();
        b.add(0.37, &mut arr);
        assert_eq!(noisy.to_array(), arr);
        assert!(noisy
            .to_array()
            .iter()
            .zip(s.to_array())
            .all(|(n, v)| n != &v));
    }

    /// Every knob but the noise clears by its row's name to off, the noise
    /// too; an unknown name clears nothing.
    #[test]
    fn every_row_clears_by_its_name() {
        for f in &FIELDS {
            let mut r = Realism::default();
            (f.set)(&mut r, f.default);
            assert!(!(f.get)(&r).is_nan(), "{} on", f.name);
            assert!(r.clear(f.name), "{}", f.name);
            assert!((f.get)(&r).is_nan(), "{} off", f.name);
            assert_eq!(r, Realism::default(), "{}", f.name);
            assert!(!r.clear("nope"));
        }
    }

    /// A nominal model leaves the friction rows out (it believes 0), keeps
    /// every other row; a belief set by choice is a mismatch. Errors name
    /// the row by the label people see.
    #[test]
    fn the_nominal_model_leaves_friction_out() {
        let mut plant = Params::paper();
        for f in PARAM_FIELDS.iter().filter(|f| FRICTION.contains(&f.name)) {
            (f.set)(&mut plant, 0.5);
        }
        let r = Realism::default();
        assert!(!r.mismatched());
        let believed = r.believed(&plant);
        for f in &PARAM_FIELDS {
            let want = if FRICTION.contains(&f.name) {
                0.0
            } else {
                (f.get)(&plant)
            };
            assert_eq!((f.get)(&believed), want, "{}", f.name);
        }
        let mut scaled = Realism::default();
        scaled.believe[0] = Belief::Scale(1.1);
        assert!(scaled.mismatched());
        let e = RealismError::NotPositive {
            field: "u1_max",
            value: -1.0,
        };
        assert_eq!(
            e.to_string(),
            "u1 limit must be a positive finite number, got -1"
        );
        assert_eq!(label("nope"), "nope");
    }

    /// The sampled rig a realism describes: none without a rate; encoders
    /// when either kind is on (the other's resolution 0, the filter at its
    /// row's default unless set); delay and lag 0 unless set.
    #[test]
    fn the_rig_has_encoders_when_either_kind_is_on() {
        let mut r = Realism {
            enc_counts: Some(4096.0),
            ..Realism::default()
        };
        assert_eq!(r.rig(), None, "not sampled");
        r.control_rate = Some(500.0);
        let rig = r.rig().unwrap();
        assert_eq!((rig.period, rig.delay, rig.lag), (1.0 / 500.0, 0.0, 0.0));
        let enc = rig.encoders.unwrap();
        assert_eq!((enc.counts, enc.cart, enc.cutoff), (4096.0, 0.0, 200.0));
        r.enc_counts = None;
        r.enc_cart = Some(1e-5);
        r.enc_filter = Some(50.0);
        let enc = r.rig().unwrap().encoders.unwrap();
        assert_eq!((enc.counts, enc.cart, enc.cutoff), (0.0, 1e-5, 50.0));
        r.enc_cart = None;
        assert_eq!(r.rig().unwrap().encoders, None);
    }

    /// What the controller is told to redesign: nothing without a
    /// rig-ready row; the LQR sampled at the rate only with `dlqr` or
    /// `integral`; the integral's weight, the friction share and the force
    /// limit passed on; the balance point half a joint count (π/counts)
    /// off the top only with both `balance_edge` and the encoders.
    #[test]
    fn the_rig_design_follows_its_rows() {
        let mut r = Realism {
            control_rate: Some(400.0),
            u1_max: Some(20.0),
            enc_counts: Some(2048.0),
            ..Realism::default()
        };
        assert_eq!(r.rig_design(), None);
        for row in ["dlqr", "integral", "friction_ff", "balance_edge"] {
            let mut one = r;
            let f = FIELDS.iter().find(|f| f.name == row).unwrap();
            (f.set)(&mut one, f.default);
            let d = one.rig_design().unwrap_or_else(|| panic!("{row}"));
            let discrete = row == "dlqr" || row == "integral";
            assert_eq!(d.lqr.period, discrete.then_some(1.0 / 400.0), "{row}");
            assert_eq!(d.lqr.integral, (row == "integral").then_some(f.default));
            assert_eq!(d.friction_ff, (row == "friction_ff").then_some(f.default));
            assert_eq!(d.u1_max, Some(20.0));
            let edge = if row == "balance_edge" {
                std::f64::consts::PI / 2048.0
            } else {
                0.0
            };
            assert!((d.edge - edge).abs() < 1e-15, "{row}: {}", d.edge);
        }
        r.balance_edge = Some(1.0);
        r.enc_counts = None;
        assert_eq!(r.rig_design().unwrap().edge, 0.0, "no encoders, no edge");
    }

    /// Every knob must be positive and finite (0 and ∞ refused, by row),
    /// a noise σ finite and ≥ 0; rows of a sampled controller need a rate,
    /// refinements the row they refine.
    #[test]
    fn validate_names_the_row_it_refuses() {
        let ok = Realism {
            u1_max: Some(1e-3),
            ..Realism::default()
        };
        assert_eq!(ok.validate(), Ok(()));
        for bad in [0.0, -1.0, f64::INFINITY, f64::NAN] {
            let r = Realism {
                u2_max: Some(bad),
                ..Realism::default()
            };
            match r.validate() {
                Err(RealismError::NotPositive {
                    field: "u2_max",
                    value,
                }) => {
                    assert!(value == bad || value.is_nan())
                }
                e => panic!("{bad}: {e:?}"),
            }
        }
        let r = Realism {
            delay: Some(1e-3),
            ..Realism::default()
        };
        assert_eq!(r.validate(), Err(RealismError::NeedsRate("delay")));
        let r = Realism {
            control_rate: Some(1e3),
            ekf: Some(1.0),
            ..Realism::default()
        };
        assert_eq!(r.validate(), Err(RealismError::Needs("ekf", "estimator")));
        for s in [f64::INFINITY, -1e-3] {
            let r = Realism {
                noise: Some(noise_of(s, 1)),
                ..Realism::default()
            };
            assert!(matches!(r.validate(), Err(RealismError::Noise(_))), "{s}");
        }
        let r = Realism {
            noise: Some(noise_of(0.0, 1)),
            ..Realism::default()
        };
        assert_eq!(r.validate(), Ok(()));
    }

    /// The wrapper's own part around an open loop: the limits clamp and
    /// read as saturated only at the limit; sampled, each sample is logged
    /// with the command sent (clamped), its time the rig's clock, and the
    /// sensors read rates only without encoders; the rail's guard is its
    /// distance to the end, and reaching it is the run's failure.
    #[test]
    fn the_wrapper_limits_samples_logs_and_ends_on_the_rail() {
        use super::super::Constant;
        let r = Realism {
            u1_max: Some(40.0),
            rail_half: Some(0.5),
            ..Realism::default()
        };
        let s = State::from_array([0.2, 0.0, 1.0, 0.0, 0.0, 0.0]);
        let w = Realistic::new(Constant { u1: 50.0, u2: 0.3 }, r).unwrap();
        assert_eq!(w.realism(), &r);
        assert_eq!(w.output(0.0, &s).u, [40.0, 0.3]);
        assert_eq!(w.saturated(0.0, &s), [true, false]);
        let under = Realistic::new(Constant { u1: 39.9, u2: 0.3 }, r).unwrap();
        assert_eq!(under.saturated(0.0, &s), [false, false]);
        let below = Realistic::new(Constant { u1: -50.0, u2: 0.3 }, r).unwrap();
        assert_eq!(below.output(0.0, &s).u, [-40.0, 0.3]);
        assert!((w.guards(0.0, &s)[MAX_GUARDS - 1] - 0.3).abs() < 1e-15);
        let mut w = w;
        assert!(!w.update(0.1, &s) && w.failure().is_none());
        let end = State::from_array([-0.5, 0.0, 1.0, 0.0, 0.0, 0.0]);
        assert!(!w.update(0.2, &end));
        assert!(
            w.failure().unwrap().contains("end of the rail"),
            "{:?}",
            w.failure()
        );

        let sampled = Realism {
            control_rate: Some(100.0),
            ..r
        };
        let mut w = Realistic::new(Constant { u1: 50.0, u2: 0.3 }, sampled).unwrap();
        w.record_readings();
        w.start(0.0, &s);
        assert!(w.reads_rates());
        assert_eq!(w.breakpoint(), 0.01);
        assert!(w.update(0.01, &s));
        let log = w.readings();
        assert_eq!(log.len(), 2);
        assert_eq!((log[0].t, log[1].t), (0.0, 0.01));
        assert_eq!(log[1].sent, [40.0, 0.3]);
        assert_eq!(log[1].sensed.rates, Some([0.0; 3]));
        let enc = Realism {
            enc_counts: Some(4096.0),
            ..sampled
        };
        let w = Realistic::new(Constant::default(), enc).unwrap();
        assert!(!w.reads_rates());
    }

    /// With the observer on, the wrapper shows its estimate (at the last
    /// sample, near the plant read through the encoders), the estimate at
    /// a later instant, its error against a true state (estimate − true, as
    /// the trait reports it too) and the covariance; without, none of them.
    #[test]
    fn the_wrapper_shows_the_observers_estimate() {
        let rig = Realism {
            control_rate: Some(1000.0),
            enc_counts: Some(4096.0),
            enc_cart: Some(1e-5),
            ..Realism::default()
        };
        let s = State::paper_initial();
        // The method as the simulation runs it: behind the supervisor,
        // which tells the observer the model it believes.
        let input = super::super::ControllerInput::paper(s);
        let kind = super::super::ControllerKind::SWING_UP;
        let swing = || super::super::Supervisor::new(kind, &input).unwrap();
        let mut w = Realistic::new(
            swing(),
            Realism {
                estimator: Some(30.0),
                ..rig
            },
        )
        .unwrap();
        w.start(0.0, &s);
        for k in 1..=3 {
            assert!(w.update(k as f64 * 1e-3, &s));
        }
        let (t, est) = w.estimate().expect("an estimate");
        assert_eq!(t, 3e-3);
        let off = est
            .to_array()
            .iter()
            .zip(s.to_array())
            .map(|(e, v)| (e - v).abs())
            .fold(0.0, f64::max);
        assert!(off < 0.05, "{est:?}");
        let later = w.estimate_at(3.5e-3).expect("ahead");
        let truth = State::from_array([0.01, 0.2, 1.4, -0.3, 0.1, 0.5]);
        let want: [f64; 6] = std::array::from_fn(|i| later.to_array()[i] - truth.to_array()[i]);
        assert_eq!(w.estimate_error(3.5e-3, &truth), Some(want));
        assert_eq!(Controller::estimate_error(&w, 3.5e-3, &truth), Some(want));
        let p = w.estimate_covariance().expect("a covariance");
        for (i, row) in p.iter().enumerate() {
            assert!(row[i] > 0.0, "{p:?}");
            assert!(
                row.iter().enumerate().all(|(j, v)| *v == p[j][i]),
                "symmetric"
            );
        }
        let mut plain = Realistic::new(swing(), rig).unwrap();
        plain.start(0.0, &s);
        assert!(plain.estimate().is_none() && plain.estimate_at(0.0).is_none());
        assert!(plain.estimate_error(0.0, &s).is_none() && plain.estimate_covariance().is_none());
    }
}
