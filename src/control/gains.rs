//! Gains and choices of the swing-up supervisor, each with unit and default.

use super::lqr::LqrWeights;
use crate::model::{energy, Params};

/// Which E2T the pumping aims at.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum EnergyTarget {
    /// m2·g·(l1 + d2), from the parameters (default).
    #[default]
    Computed,
    /// The paper's printed 0.615087 J (docs/design.md §3 item 6).
    Printed,
    /// Any value (J).
    Custom(f64),
}

impl EnergyTarget {
    pub fn value(&self, p: &Params) -> f64 {
        match *self {
            EnergyTarget::Computed => energy::e2_target(p),
            EnergyTarget::Printed => energy::E2T_PRINTED,
            EnergyTarget::Custom(v) => v,
        }
    }
}

/// Gains of the impulse-momentum swing-up, of the cart-energy baseline, and
/// of their hand-over to LQR.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// k1 of eq. (21) (dimensionless, > 0): link 1's acceleration ratio in
    /// Case I; larger pumps more per maneuver. Default 1.
    pub k1: f64,
    /// k2 of eq. (23) (1/s, > 0): decay rate of the cart velocity. Default 1.
    pub k2: f64,
    /// k3 of eq. (31) (1/s, > 0): decay rate of link 1's velocity when
    /// braking; large means impulsive. Default 1000.
    pub k3: f64,
    /// α (rad, 0 < α < π/2): half-width of link 1's window about the upright.
    /// Default 0.2.
    pub alpha: f64,
    /// The energy the pumping aims at.
    pub e2_target: EnergyTarget,
    /// LQR weights for the stabilisation about the upright.
    pub lqr: LqrWeights,
    /// |θ̇1| (rad/s) under which link 1 counts as at rest after a brake.
    /// Default 1e-3.
    pub rest_speed: f64,
    /// Link 2's absolute angle from the vertical (rad) inside which LQR takes
    /// over. Default 0.1.
    pub handover_angle: f64,
    /// Duration of the raise (step 2) manoeuvre (s). Default 2.
    pub raise_time: f64,
    /// Removal (recovery): manoeuvres that take energy out of link 2 run
    /// Case I with k1 = −(1 + remove_gain) (dimensionless, > 0): link 2 then
    /// loses ½ m2 l1² remove_gain θ̇1² while link 1 speeds up, and the brake
    /// loses eq. (19) on top. Default 1.
    pub remove_gain: f64,
    /// Removal starts when E2 exceeds its target by this fraction of E2T
    /// (> 0). Default 0.05.
    pub remove_margin: f64,
    /// Half-length of the rail the catch respects (m, > 0): LQR takes over
    /// only if its linear prediction keeps |x| within 80 % of it. Default 0.5.
    pub catch_rail: f64,
    /// Baseline: weight of the cart position in its Lyapunov function
    /// V = ½(E − E*)² + ½ kv ẋ² + ½ kx x² (J²/m², > 0). Default 1.
    pub kx: f64,
    /// Baseline: damping of the cart velocity, V̇ = −kd ẋ² (J²·s/m², > 0).
    /// Default 40.
    pub kd: f64,
    /// Baseline: kv as a multiple of its lower bound (E* − E_min)(m0 + m1 +
    /// m2), above which the law has no singularity (> 1). Default 1.2.
    pub kv_margin: f64,
    /// Baseline: both links' angles from the vertical (rad) inside which LQR
    /// takes over. Default 0.4.
    pub catch_angle: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Self {
            k1: 1.0,
            k2: 1.0,
            k3: 1000.0,
            alpha: 0.2,
            e2_target: EnergyTarget::Computed,
            lqr: LqrWeights::default(),
            rest_speed: 1e-3,
            handover_angle: 0.1,
            raise_time: 2.0,
            remove_gain: 1.0,
            remove_margin: 0.05,
            catch_rail: 0.5,
            kx: 1.0,
            kd: 40.0,
            kv_margin: 1.2,
            catch_angle: 0.4,
        }
    }
}

/// A rejected gain, naming the field and the rule.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GainError {
    #[error("unknown gain `{0}` (known: {names})", names = Gains::NAMES.join(", "))]
    Unknown(String),
    #[error("{field} must be a finite number, got {value}")]
    NotFinite { field: &'static str, value: f64 },
    #[error("{field} must be positive, got {value}")]
    NotPositive { field: &'static str, value: f64 },
    #[error("alpha must lie in (0, π/2), got {0}")]
    AlphaRange(f64),
    #[error("E2T must be positive, got {0}")]
    Target(f64),
    #[error("kv_margin must exceed 1 (below it the baseline's law can divide by zero), got {0}")]
    KvMargin(f64),
}

impl Gains {
    /// Names accepted by [`Gains::set`] (and the CLI's `--gain NAME=VALUE`).
    pub const NAMES: [&'static str; 22] = [
        "k1",
        "k2",
        "k3",
        "alpha",
        "rest_speed",
        "handover_angle",
        "raise_time",
        "q_x",
        "q_xd",
        "q_th1",
        "q_th1d",
        "q_th2",
        "q_th2d",
        "r_u1",
        "r_u2",
        "kx",
        "kd",
        "kv_margin",
        "catch_angle",
        "remove_gain",
        "remove_margin",
        "catch_rail",
    ];

    fn slot(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "k1" => &mut self.k1,
            "k2" => &mut self.k2,
            "k3" => &mut self.k3,
            "alpha" => &mut self.alpha,
            "rest_speed" => &mut self.rest_speed,
            "handover_angle" => &mut self.handover_angle,
            "raise_time" => &mut self.raise_time,
            "q_x" => &mut self.lqr.q[0],
            "q_xd" => &mut self.lqr.q[1],
            "q_th1" => &mut self.lqr.q[2],
            "q_th1d" => &mut self.lqr.q[3],
            "q_th2" => &mut self.lqr.q[4],
            "q_th2d" => &mut self.lqr.q[5],
            "r_u1" => &mut self.lqr.r[0],
            "r_u2" => &mut self.lqr.r[1],
            "kx" => &mut self.kx,
            "kd" => &mut self.kd,
            "kv_margin" => &mut self.kv_margin,
            "catch_angle" => &mut self.catch_angle,
            "remove_gain" => &mut self.remove_gain,
            "remove_margin" => &mut self.remove_margin,
            "catch_rail" => &mut self.catch_rail,
            _ => return None,
        })
    }

    pub fn get(&self, name: &str) -> Result<f64, GainError> {
        let mut g = *self;
        g.slot(name)
            .map(|v| *v)
            .ok_or_else(|| GainError::Unknown(name.to_owned()))
    }

    pub fn set(&mut self, name: &str, value: f64) -> Result<(), GainError> {
        *self
            .slot(name)
            .ok_or_else(|| GainError::Unknown(name.to_owned()))? = value;
        Ok(())
    }

    pub fn validate(&self, p: &Params) -> Result<(), GainError> {
        for name in Self::NAMES {
            let value = self.get(name).expect("NAMES are all known");
            if !value.is_finite() {
                return Err(GainError::NotFinite { field: name, value });
            }
            let may_be_zero = name.starts_with("q_");
            if value < 0.0 || (value == 0.0 && !may_be_zero) {
                return Err(GainError::NotPositive { field: name, value });
            }
        }
        if self.alpha >= std::f64::consts::FRAC_PI_2 {
            return Err(GainError::AlphaRange(self.alpha));
        }
        if self.kv_margin <= 1.0 {
            return Err(GainError::KvMargin(self.kv_margin));
        }
        let e2t = self.e2_target.value(p);
        if !(e2t.is_finite() && e2t > 0.0) {
            return Err(GainError::Target(e2t));
        }
        Ok(())
    }
}
