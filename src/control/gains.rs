//! Gains and choices of the swing-up supervisor, each with unit and default.

use super::lqr::LqrWeights;
use crate::field;
use crate::model::field::{self, Field};
use crate::model::{energy, Params};

/// Which E2T the pumping aims at.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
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
    /// The spelling of the CLI, links and JSON: `computed`, `printed`, or
    /// the value in J (shortest round-trip text).
    pub fn spelling(&self) -> String {
        match *self {
            EnergyTarget::Computed => "computed".into(),
            EnergyTarget::Printed => "printed".into(),
            EnergyTarget::Custom(v) => v.to_string(),
        }
    }

    /// Reads [`EnergyTarget::spelling`] back (to the same bits).
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "computed" => Ok(EnergyTarget::Computed),
            "printed" => Ok(EnergyTarget::Printed),
            v => v
                .trim()
                .parse::<f64>()
                .map(EnergyTarget::Custom)
                .map_err(|_| format!("`{v}`: expected computed, printed or a number (J)")),
        }
    }

    /// E2T (J) for the plant `p`: what the pumping aims at.
    pub fn value(&self, p: &Params) -> f64 {
        match *self {
            EnergyTarget::Computed => energy::e2_target(p),
            EnergyTarget::Printed => energy::E2T_PRINTED,
            EnergyTarget::Custom(v) => v,
        }
    }
}

/// Gains of the impulse-momentum swing-up, of the cart-energy baseline, and
/// of their hand-over to LQR. Defaults, ranges and units: [`FIELDS`].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Gains {
    /// k1 of eq. (21) (dimensionless, > 0): link 1's acceleration ratio in
    /// Case I; larger pumps more per maneuver.
    pub k1: f64,
    /// k2 of eq. (23) (1/s, > 0): decay rate of the cart velocity.
    pub k2: f64,
    /// k3 of eq. (31) (1/s, > 0): decay rate of link 1's velocity when
    /// braking; large means impulsive.
    pub k3: f64,
    /// α (rad, 0 < α < π/2): half-width of link 1's window about the upright.
    pub alpha: f64,
    /// The energy the pumping aims at.
    pub e2_target: EnergyTarget,
    /// LQR weights for the stabilisation about the upright.
    pub lqr: LqrWeights,
    /// |θ̇1| (rad/s) under which link 1 counts as at rest after a brake.
    pub rest_speed: f64,
    /// Link 2's absolute angle from the vertical (rad) inside which LQR takes
    /// over.
    pub handover_angle: f64,
    /// Duration of the raise (step 2) manoeuvre (s).
    pub raise_time: f64,
    /// Removal (recovery): manoeuvres that take energy out of link 2 run
    /// Case I with k1 = −(1 + remove_gain) (dimensionless, > 0): link 2 then
    /// loses ½ m2 l1² remove_gain θ̇1² while link 1 speeds up, and the brake
    /// loses eq. (19) on top.
    pub remove_gain: f64,
    /// Removal starts when E2 exceeds its target by this fraction of E2T
    /// (> 0).
    pub remove_margin: f64,
    /// Half-length of the rail the catch respects (m, > 0): LQR takes over
    /// only if its linear prediction keeps |x| within 80 % of it.
    pub catch_rail: f64,
    /// Baseline: weight of the cart position in its Lyapunov function
    /// V = ½(E − E*)² + ½ kv ẋ² + ½ kx x² (J²/m², > 0).
    pub kx: f64,
    /// Baseline: damping of the cart velocity, V̇ = −kd ẋ² (J²·s/m², > 0).
    pub kd: f64,
    /// Baseline: kv as a multiple of its lower bound (E* − E_min)(m0 + m1 +
    /// m2), above which the law has no singularity (> 1).
    pub kv_margin: f64,
    /// Baseline: both links' angles from the vertical (rad) inside which LQR
    /// takes over.
    pub catch_angle: f64,
}

impl Default for Gains {
    /// Every [`FIELDS`] default, aiming at the computed E2T.
    fn default() -> Self {
        let zero = Self {
            k1: 0.0,
            k2: 0.0,
            k3: 0.0,
            alpha: 0.0,
            e2_target: EnergyTarget::Computed,
            lqr: LqrWeights {
                q: [0.0; 6],
                r: [0.0; 2],
            },
            rest_speed: 0.0,
            handover_angle: 0.0,
            raise_time: 0.0,
            remove_gain: 0.0,
            remove_margin: 0.0,
            catch_rail: 0.0,
            kx: 0.0,
            kd: 0.0,
            kv_margin: 0.0,
            catch_angle: 0.0,
        };
        field::defaults(zero, &FIELDS)
    }
}

/// Every gain: key, label, unit, slider range, scale, default, help.
#[rustfmt::skip]
pub const FIELDS: [Field<Gains>; 22] = [
    field!(Gains, "k1", "k1", "", (0.05, 10.0), Log, 1.0, "eq. (21): link 1's acceleration ratio in Case I", |g| g.k1),
    field!(Gains, "k2", "k2", "1/s", (0.1, 20.0), Log, 1.0, "eq. (23): cart velocity decay", |g| g.k2),
    field!(Gains, "k3", "k3", "1/s", (10.0, 1e5), Log, 1000.0, "eq. (31): braking decay of link 1", |g| g.k3),
    field!(Gains, "alpha", "α", "rad", (0.02, 1.2), Linear, 0.2, "half-width of link 1's window about the upright", |g| g.alpha),
    field!(Gains, "rest_speed", "rest speed", "rad/s", (1e-5, 0.1), Log, 1e-3, "|θ̇1| under which link 1 counts as at rest after a brake", |g| g.rest_speed),
    field!(Gains, "handover_angle", "handover angle", "rad", (0.01, 1.0), Linear, 0.1, "link 2 this close to vertical: LQR takes over", |g| g.handover_angle),
    field!(Gains, "raise_time", "raise time", "s", (0.2, 10.0), Log, 2.0, "duration of the raise (step 2)", |g| g.raise_time),
    field!(Gains, "q_x", "Q on x", "", (0.0, 1e4), Log, 10.0, "state weight (diagonal of Q)", |g| g.lqr.q[0]),
    field!(Gains, "q_xd", "Q on x rate", "", (0.0, 1e4), Log, 1.0, "state weight (diagonal of Q)", |g| g.lqr.q[1]),
    field!(Gains, "q_th1", "Q on θ1", "", (0.0, 1e4), Log, 100.0, "state weight (diagonal of Q)", |g| g.lqr.q[2]),
    field!(Gains, "q_th1d", "Q on θ1 rate", "", (0.0, 1e4), Log, 10.0, "state weight (diagonal of Q); 10 damps link 1 enough that a hand holding tip 2 does not start a growing oscillation", |g| g.lqr.q[3]),
    field!(Gains, "q_th2", "Q on θ2", "", (0.0, 1e4), Log, 100.0, "state weight (diagonal of Q)", |g| g.lqr.q[4]),
    field!(Gains, "q_th2d", "Q on θ2 rate", "", (0.0, 1e4), Log, 1.0, "state weight (diagonal of Q)", |g| g.lqr.q[5]),
    field!(Gains, "r_u1", "R on u1", "", (1e-3, 100.0), Log, 1.0, "input weight (diagonal of R)", |g| g.lqr.r[0]),
    field!(Gains, "r_u2", "R on u2", "", (1e-3, 100.0), Log, 1.0, "input weight (diagonal of R)", |g| g.lqr.r[1]),
    field!(Gains, "kx", "kx", "J²/m²", (0.01, 500.0), Log, 1.0, "weight of x² in V", |g| g.kx),
    field!(Gains, "kd", "kd", "J²·s/m²", (0.1, 500.0), Log, 40.0, "V decays as kd·ẋ²", |g| g.kd),
    field!(Gains, "kv_margin", "kv margin", "", (1.001, 10.0), Log, 1.2, "kv over its no-singularity bound (> 1)", |g| g.kv_margin),
    field!(Gains, "catch_angle", "catch angle", "rad", (0.01, 1.0), Linear, 0.4, "both links this close to vertical: LQR takes over", |g| g.catch_angle),
    field!(Gains, "remove_gain", "remove gain", "", (0.1, 10.0), Log, 1.0, "removal runs Case I with k1 = −(1 + this): E2 only falls", |g| g.remove_gain),
    field!(Gains, "remove_margin", "remove margin", "", (0.01, 0.5), Linear, 0.05, "removal starts this fraction of E2T above the target", |g| g.remove_margin),
    field!(Gains, "catch_rail", "catch rail", "m", (0.05, 2.0), Linear, 0.5, "LQR catches only if it keeps |x| within 80 % of this", |g| g.catch_rail),
];

/// A rejected gain, naming the field and the rule.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GainError {
    /// A name not in [`FIELDS`] (a typo in `--gain` or a link).
    #[error("unknown gain `{0}` (known: {names})", names = Gains::NAMES.join(", "))]
    Unknown(String),
    /// A NaN or infinite gain.
    #[error("{field} must be a finite number, got {value}")]
    NotFinite {
        /// The gain's name in [`FIELDS`].
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A gain ≤ 0 (< 0 for the `q_*` weights, which may be zero).
    #[error("{field} must be positive, got {value}")]
    NotPositive {
        /// The gain's name in [`FIELDS`].
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// α ≥ π/2: link 1's window about the upright would reach the horizontal.
    #[error("alpha must lie in (0, π/2), got {0}")]
    AlphaRange(f64),
    /// E2T (computed, printed or custom) is not a positive finite number:
    /// nothing to pump to.
    #[error("E2T must be positive, got {0}")]
    Target(f64),
    /// kv_margin ≤ 1: the baseline's denominator E − E* + kv·(A⁻¹)₀₀ could
    /// reach zero.
    #[error("kv_margin must exceed 1 (below it the baseline's law can divide by zero), got {0}")]
    KvMargin(f64),
}

impl GainError {
    /// The gain the error is about (a row of [`FIELDS`]; `e2_target` for
    /// E2T); `None` for an unknown name.
    pub fn field(&self) -> Option<&'static str> {
        match self {
            GainError::NotFinite { field, .. } | GainError::NotPositive { field, .. } => {
                Some(field)
            }
            GainError::AlphaRange(_) => Some("alpha"),
            GainError::Target(_) => Some("e2_target"),
            GainError::KvMargin(_) => Some("kv_margin"),
            GainError::Unknown(_) => None,
        }
    }
}

impl Gains {
    /// Names accepted by [`Gains::set`] (and the CLI's `--gain NAME=VALUE`).
    pub const NAMES: [&'static str; FIELDS.len()] = field::names(&FIELDS);

    /// The table row of `name`.
    pub fn field(name: &str) -> Result<&'static Field<Gains>, GainError> {
        field::find(&FIELDS, name).ok_or_else(|| GainError::Unknown(name.to_owned()))
    }

    /// The gain called `name`.
    pub fn get(&self, name: &str) -> Result<f64, GainError> {
        Ok((Self::field(name)?.get)(self))
    }

    /// Sets the gain called `name` (validate the set with [`Gains::validate_for`]).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), GainError> {
        (Self::field(name)?.set)(self, value);
        Ok(())
    }

    /// The rows a method of `spec` reads: its own groups and the LQR
    /// weights every method balances with.
    pub fn rows_of(spec: &super::ControllerSpec) -> impl Iterator<Item = &'static str> + '_ {
        spec.gains
            .iter()
            .flat_map(|g| g.names.iter().copied())
            .chain(
                Self::NAMES
                    .into_iter()
                    .filter(|n| n.starts_with("q_") || n.starts_with("r_")),
            )
    }

    /// Checks the rules of what `spec`'s method reads: its rows (finite,
    /// positive; the Q weights may be zero), its E2 target if it aims at
    /// one, and its own rules ([`super::ControllerSpec::rules`]). Another
    /// method's rows are not its business (the JSON keeps them all).
    pub fn validate_for(&self, spec: &super::ControllerSpec, p: &Params) -> Result<(), GainError> {
        self.validate_rows(Self::rows_of(spec))?;
        if spec.aims_at_e2 {
            self.check_target(p)?;
        }
        (spec.rules)(self)
    }

    /// Every row of `names` finite and positive (the Q weights ≥ 0).
    fn validate_rows<'a>(&self, names: impl Iterator<Item = &'a str>) -> Result<(), GainError> {
        for name in names {
            let field = Self::field(name)?;
            let name = field.name;
            let value = (field.get)(self);
            if !value.is_finite() {
                return Err(GainError::NotFinite { field: name, value });
            }
            let may_be_zero = name.starts_with("q_");
            if value < 0.0 || (value == 0.0 && !may_be_zero) {
                return Err(GainError::NotPositive { field: name, value });
            }
        }
        Ok(())
    }

    /// The swing-up's rule: α below π/2.
    pub fn check_alpha(&self) -> Result<(), GainError> {
        if self.alpha >= std::f64::consts::FRAC_PI_2 {
            return Err(GainError::AlphaRange(self.alpha));
        }
        Ok(())
    }

    /// The baseline's rule: kv over its no-singularity bound.
    pub fn check_kv_margin(&self) -> Result<(), GainError> {
        if self.kv_margin <= 1.0 {
            return Err(GainError::KvMargin(self.kv_margin));
        }
        Ok(())
    }

    /// E2T finite and positive.
    fn check_target(&self, p: &Params) -> Result<(), GainError> {
        let e2t = self.e2_target.value(p);
        if !(e2t.is_finite() && e2t > 0.0) {
            return Err(GainError::Target(e2t));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn energy_targets_read_back_from_their_spelling() {
        for t in [
            EnergyTarget::Computed,
            EnergyTarget::Printed,
            EnergyTarget::Custom(0.6123456789012345),
        ] {
            assert_eq!(EnergyTarget::parse(&t.spelling()), Ok(t));
        }
        assert!(EnergyTarget::parse("compute").is_err());
    }

    fn swing_up() -> &'static crate::control::ControllerSpec {
        crate::control::ControllerKind::SWING_UP.spec()
    }

    /// A Q weight may be zero (that state is not penalised); no other row
    /// may, nor be negative.
    #[test]
    fn rows_are_positive_and_only_q_weights_may_be_zero() {
        let p = Params::default();
        let mut g = Gains::default();
        g.lqr.q[2] = 0.0;
        assert_eq!(g.validate_for(swing_up(), &p), Ok(()));
        g.lqr.q[2] = -1e-9;
        assert!(matches!(
            g.validate_for(swing_up(), &p),
            Err(GainError::NotPositive { field: "q_th1", .. })
        ));
        let mut g = Gains::default();
        g.lqr.r[0] = 0.0;
        assert!(matches!(
            g.validate_for(swing_up(), &p),
            Err(GainError::NotPositive { field: "r_u1", .. })
        ));
        let g = Gains {
            k1: f64::INFINITY,
            ..Gains::default()
        };
        assert!(matches!(
            g.validate_for(swing_up(), &p),
            Err(GainError::NotFinite { field: "k1", .. })
        ));
    }

    /// E2T must be a positive finite number, whichever way it is given; a
    /// method that does not aim at E2 does not read it.
    #[test]
    fn the_energy_target_is_positive_and_finite() {
        let p = Params::default();
        for (v, ok) in [(0.5, true), (1e-12, true), (0.0, false), (-0.5, false)]
            .into_iter()
            .chain([(f64::NAN, false), (f64::INFINITY, false)])
        {
            let g = Gains {
                e2_target: EnergyTarget::Custom(v),
                ..Gains::default()
            };
            assert_eq!(g.validate_for(swing_up(), &p).is_ok(), ok, "E2T {v}");
            let cart = crate::control::ControllerKind::CART_ENERGY.spec();
            assert_eq!(g.validate_for(cart, &p), Ok(()), "E2T {v}");
        }
    }
}
