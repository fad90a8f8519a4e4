//! Physical parameters of the DIPC, with units, defaults and validation.

use super::field::{self, Field};
use crate::field;

/// Masses, lengths and inertias of cart and links, and gravity (SI units).
///
/// The default is the paper's Section VI set (from Rubi et al., see
/// [`FIELDS`] for every value). The paper does not print l2; only drawing
/// uses it, and the default is l2 = 2·d2.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Params {
    /// Cart mass m0 (kg).
    pub m0: f64,
    /// Link 1 mass m1 (kg).
    pub m1: f64,
    /// Link 2 mass m2 (kg).
    pub m2: f64,
    /// Link 1 length l1, cart pivot to joint 2 (m); the paper's garbled
    /// "I2 = 0.395 m".
    pub l1: f64,
    /// Link 2 length l2 (m), for drawing only.
    pub l2: f64,
    /// Distance from the cart pivot to link 1's centre of mass d1 (m).
    pub d1: f64,
    /// Distance from joint 2 to link 2's centre of mass d2 (m).
    pub d2: f64,
    /// Link 1 inertia about its centre of mass I1 (kg·m²).
    pub i1: f64,
    /// Link 2 inertia about its centre of mass I2 (kg·m²).
    pub i2: f64,
    /// Gravitational acceleration g (m/s²), acting along −Y.
    pub g: f64,
    /// Viscous friction of the cart on its rail b0 (N·s/m): a force −b0·ẋ.
    pub b0: f64,
    /// Coulomb friction of the cart c0 (N), smoothed: −c0·tanh(ẋ / V_C).
    pub c0: f64,
    /// Viscous friction of joint 1 (cart–link 1) b1 (N·m·s): −b1·θ̇1.
    pub b1: f64,
    /// Viscous friction of joint 2 (link 1–link 2) b2 (N·m·s): −b2·θ̇2.
    pub b2: f64,
}

/// Friction rows: the controllers' model leaves them out unless told
/// (`--believe b0=…`), as a rig's model usually does.
pub const FRICTION: [&str; 4] = ["b0", "c0", "b1", "b2"];

impl Default for Params {
    fn default() -> Self {
        Self::paper()
    }
}

/// Why a parameter set was rejected. Each variant names the field and the rule.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// A name not in [`FIELDS`] (a typo in `--param` or a link).
    #[error("unknown parameter `{0}` (known: {names})", names = Params::NAMES.join(", "))]
    Unknown(String),
    /// A NaN or infinite value.
    #[error("{field} must be a finite number, got {value}")]
    NotFinite {
        /// The parameter's name in [`FIELDS`].
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A mass, length or inertia ≤ 0.
    #[error("{field} must be positive, got {value}")]
    NotPositive {
        /// The parameter's name in [`FIELDS`].
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// g or a friction below zero (they may be zero: no gravity, no friction).
    #[error("{field} must not be negative, got {value}")]
    Negative {
        /// `g` or a [`FRICTION`] row.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// d1 > l1 or d2 > l2: a centre of mass beyond its link's end.
    #[error("{d} = {dv} must not exceed {l} = {lv} (the centre of mass lies on the link)")]
    ComOutsideLink {
        /// `d1` or `d2`.
        d: &'static str,
        /// Its value (m).
        dv: f64,
        /// `l1` or `l2`.
        l: &'static str,
        /// Its value (m).
        lv: f64,
    },
    /// det A / (a11·a22·a33) ≤ 1e-12 at some sampled θ: A⁻¹, and so every
    /// acceleration, would be rounding noise.
    #[error("the mass matrix is not positive definite (determinant ratio {0:e}); masses and inertias are too disparate")]
    NotPositiveDefinite(f64),
}

impl ParamError {
    /// The parameter the error is about (a row of [`FIELDS`]); `None` for
    /// an unknown name or the mass matrix as a whole.
    pub fn field(&self) -> Option<&'static str> {
        match self {
            ParamError::NotFinite { field, .. }
            | ParamError::NotPositive { field, .. }
            | ParamError::Negative { field, .. } => Some(field),
            ParamError::ComOutsideLink { d, .. } => Some(d),
            ParamError::Unknown(_) | ParamError::NotPositiveDefinite(_) => None,
        }
    }
}

/// Every parameter: key, label, unit, slider range, scale, default, help.
/// The defaults are the paper's Section VI set (from Rubi et al.).
#[rustfmt::skip]
pub const FIELDS: [Field<Params>; 14] = [
    field!(Params, "m0", "m0", "kg", (0.05, 5.0), Log, 1.1, "cart mass", |p| p.m0),
    field!(Params, "m1", "m1", "kg", (0.01, 2.0), Log, 0.2, "link 1 mass", |p| p.m1),
    field!(Params, "m2", "m2", "kg", (0.01, 2.0), Log, 0.1, "link 2 mass", |p| p.m2),
    field!(Params, "l1", "ℓ1", "m", (0.05, 1.5), Linear, 0.395, "link 1 length (pivot to joint 2)", |p| p.l1),
    field!(Params, "l2", "ℓ2", "m", (0.05, 1.5), Linear, 2.0 * 0.237, "link 2 length (drawing only)", |p| p.l2),
    field!(Params, "d1", "d1", "m", (0.01, 1.5), Linear, 0.312, "pivot to link 1's centre of mass (≤ ℓ1)", |p| p.d1),
    field!(Params, "d2", "d2", "m", (0.01, 1.5), Linear, 0.237, "joint 2 to link 2's centre of mass (≤ ℓ2)", |p| p.d2),
    field!(Params, "I1", "I1", "kg·m²", (1e-5, 0.1), Log, 0.0028392, "link 1 inertia about its centre of mass", |p| p.i1),
    field!(Params, "I2", "I2", "kg·m²", (1e-5, 0.1), Log, 0.00166427, "link 2 inertia about its centre of mass", |p| p.i2),
    field!(Params, "g", "g", "m/s²", (0.0, 20.0), Linear, 9.81, "gravity", |p| p.g),
    field!(Params, "b0", "b0", "N·s/m", (0.0, 20.0), Linear, 0.0, "cart viscous friction: a force −b0·ẋ on the cart", |p| p.b0),
    field!(Params, "c0", "c0", "N", (0.0, 5.0), Linear, 0.0, "cart Coulomb friction: −c0·tanh(ẋ / 1 cm/s) on the cart", |p| p.c0),
    field!(Params, "b1", "b1", "N·m·s", (0.0, 0.05), Linear, 0.0, "joint 1 viscous friction: a torque −b1·θ̇1 on link 1", |p| p.b1),
    field!(Params, "b2", "b2", "N·m·s", (0.0, 0.05), Linear, 0.0, "joint 2 viscous friction: a torque −b2·θ̇2 between the links", |p| p.b2),
];

impl Params {
    /// Names accepted by [`Params::set`] and the CLI's `--param NAME=VALUE`.
    pub const NAMES: [&'static str; FIELDS.len()] = field::names(&FIELDS);

    /// The paper's Section VI parameters: every [`FIELDS`] default.
    pub fn paper() -> Self {
        let zero = Self {
            m0: 0.0,
            m1: 0.0,
            m2: 0.0,
            l1: 0.0,
            l2: 0.0,
            d1: 0.0,
            d2: 0.0,
            i1: 0.0,
            i2: 0.0,
            g: 0.0,
            b0: 0.0,
            c0: 0.0,
            b1: 0.0,
            b2: 0.0,
        };
        field::defaults(zero, &FIELDS)
    }

    /// The table row of `name` (`i1`/`i2` also accepted for I1/I2).
    pub fn field(name: &str) -> Result<&'static Field<Params>, ParamError> {
        let canonical = match name {
            "i1" => "I1",
            "i2" => "I2",
            n => n,
        };
        field::find(&FIELDS, canonical).ok_or_else(|| ParamError::Unknown(name.to_owned()))
    }

    /// The field called `name` (as in [`Params::NAMES`]; `i1`/`i2` also accepted).
    pub fn get(&self, name: &str) -> Result<f64, ParamError> {
        Ok((Self::field(name)?.get)(self))
    }

    /// Sets the field called `name`. Does not validate the whole set: call
    /// [`Params::validate`] once all fields are set.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        (Self::field(name)?.set)(self, value);
        Ok(())
    }

    /// Checks every field's own rule (the mass matrix's is
    /// [`Params::validate`]'s, beside the matrix in `dynamics`).
    pub(crate) fn validate_fields(&self) -> Result<(), ParamError> {
        for name in Self::NAMES {
            let value = self.get(name).expect("NAMES are all known");
            if !value.is_finite() {
                return Err(ParamError::NotFinite { field: name, value });
            }
            // Gravity and friction may be switched off; nothing may be negative.
            let may_be_zero = name == "g" || FRICTION.contains(&name);
            if may_be_zero && value < 0.0 {
                return Err(ParamError::Negative { field: name, value });
            }
            if !may_be_zero && value <= 0.0 {
                return Err(ParamError::NotPositive { field: name, value });
            }
        }
        for (d, dv, l, lv) in [
            ("d1", self.d1, "l1", self.l1),
            ("d2", self.d2, "l2", self.l2),
        ] {
            if dv > lv {
                return Err(ParamError::ComOutsideLink { d, dv, l, lv });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_set_is_valid() {
        Params::paper().validate().unwrap();
    }

    #[test]
    fn every_rule_is_enforced_and_names_its_field() {
        let cases: [(&str, f64, &str); 6] = [
            ("m1", 0.0, "m1 must be positive"),
            ("I2", -1e-3, "I2 must be positive"),
            ("l1", f64::NAN, "l1 must be a finite number"),
            ("d1", 0.5, "d1 = 0.5 must not exceed l1"),
            ("g", -9.81, "g must not be negative"),
            ("d2", f64::INFINITY, "d2 must be a finite number"),
        ];
        for (name, value, message) in cases {
            let mut p = Params::paper();
            p.set(name, value).unwrap();
            let err = p.validate().unwrap_err().to_string();
            assert!(err.starts_with(message), "{name}={value}: {err}");
        }
    }

    #[test]
    fn unknown_names_are_rejected() {
        let mut p = Params::paper();
        assert_eq!(p.set("m3", 1.0), Err(ParamError::Unknown("m3".to_owned())));
        assert!(p.get("k1").is_err());
    }

    #[test]
    fn get_and_set_round_trip_every_name() {
        let mut p = Params::paper();
        for (i, name) in Params::NAMES.iter().enumerate() {
            p.set(name, 1.0 + i as f64).unwrap();
            assert_eq!(p.get(name).unwrap(), 1.0 + i as f64);
        }
    }
}
