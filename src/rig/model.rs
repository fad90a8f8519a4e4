//! From a fit to a model: the six combinations and the user's scale and
//! ruler (m2 and one of m1, d1) give every mass, length and inertia; the
//! friction rows are the fitted ones. A combination the log did not excite
//! is not invented: it keeps the scenario's value, said so by name.

use super::identify::Fit;
use super::regressor::{Combos, Fix, COMBOS, FRICTION};
use crate::control::Belief;
use crate::model::{Params, PARAM_FIELDS};
use crate::sim::Scenario;

/// What the user measured directly (`--fix m2=0.1,d1=0.312`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Fixes {
    /// Link 2's mass (kg).
    pub m2: Option<f64>,
    /// Link 1's mass (kg); give this or `d1`.
    pub m1: Option<f64>,
    /// Pivot to link 1's centre of mass (m).
    pub d1: Option<f64>,
    /// Link 2's length (m): drawing only, and the bound on d2.
    pub l2: Option<f64>,
}

impl Fixes {
    /// Parses `m2=0.1,d1=0.312` (names m2, m1, d1, l2).
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut f = Self::default();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (name, value) = item
                .split_once('=')
                .ok_or_else(|| format!("--fix: `{item}` is not NAME=VALUE"))?;
            let v: f64 = value
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite() && *v > 0.0)
                .ok_or_else(|| format!("--fix {name}: `{value}` is not a positive number"))?;
            match name {
                "m2" => f.m2 = Some(v),
                "m1" => f.m1 = Some(v),
                "d1" => f.d1 = Some(v),
                "l2" => f.l2 = Some(v),
                _ => {
                    return Err(format!(
                        "--fix: `{name}` cannot be fixed (m2, and m1 or d1; l2)"
                    ))
                }
            }
        }
        if f.m1.is_some() && f.d1.is_some() {
            return Err("--fix: give m1 or d1, not both (the other follows from m1·d1)".into());
        }
        Ok(f)
    }
}

/// The model a fit gives.
#[derive(Clone, Debug, PartialEq)]
pub struct Identified {
    /// Every parameter: the fitted equations of motion.
    pub params: Params,
    /// The combinations (indices into [`COMBOS`]) kept from the scenario.
    pub kept: Vec<usize>,
    /// Friction rows whose interval holds zero: set to 0.
    pub zeroed: Vec<&'static str>,
    /// Friction rows the log does not determine (the cart's, when it never
    /// moved fast enough): kept from the scenario.
    pub kept_friction: Vec<&'static str>,
}

impl Identified {
    /// Which combinations the log excited, in a sentence (lower case, no
    /// full stop): every one, or those kept from the scenario.
    pub fn excitation(&self) -> String {
        if self.kept.is_empty() {
            return "every combination excited (relative 95 % interval ≤ 10 %)".into();
        }
        let names: Vec<String> = self
            .kept
            .iter()
            .map(|&i| format!("{} ({})", COMBOS[i], super::regressor::COMBO_MEANING[i]))
            .collect();
        format!(
            "not excited by this log (relative 95 % interval > 10 %): {}; kept from the scenario, not fitted",
            names.join(", ")
        )
    }
}

/// The model of `fit` over `base` (its g, and its m2, d1 and l2 unless
/// fixed).
pub fn model(fit: &Fit, base: &Params, fixes: &Fixes) -> Result<Identified, String> {
    let mut combos = Combos::of(base);
    let mut kept = Vec::new();
    for i in 0..COMBOS.len() {
        if fit.excited(i) {
            combos.0[i] = fit.theta[i].value;
        } else {
            kept.push(i);
        }
    }
    let mut from = *base;
    if let Some(l2) = fixes.l2 {
        from.l2 = l2;
    }
    let mut zeroed = Vec::new();
    let mut kept_friction = Vec::new();
    for (j, name) in FRICTION.iter().enumerate() {
        let e = fit.theta[COMBOS.len() + j];
        let v = if !e.half.is_finite() {
            kept_friction.push(*name);
            base.get(name).expect("a friction row")
        } else if e.value.abs() <= e.half {
            // Not told from zero by the log: none (the model's default),
            // not a value the noise drew.
            zeroed.push(*name);
            0.0
        } else if e.value > 0.0 {
            e.value
        } else {
            return Err(format!(
                "{name} = {:.4e} ± {:.1e}: a negative friction; the model does not fit the log (a delay or lag not modelled?)",
                e.value, e.half
            ));
        };
        from.set(name, v).expect("a friction row");
    }
    let m2 = fixes.m2.unwrap_or(base.m2);
    let fix = match (fixes.m1, fixes.d1) {
        (Some(m1), _) => Fix::M1(m1),
        (None, Some(d1)) => Fix::D1(d1),
        (None, None) => Fix::D1(base.d1),
    };
    let params = combos
        .params(&from, m2, fix)
        .map_err(|e| format!("the fit gives an unphysical model: {e}"))?;
    Ok(Identified {
        params,
        kept,
        zeroed,
        kept_friction,
    })
}

/// The rows a fit sets: every mass, length and inertia, and the friction.
const FITTED: [&str; 12] = [
    "m0", "m1", "m2", "l1", "d1", "d2", "I1", "I2", "b0", "c0", "b1", "b2",
];

/// `scn` with `id` as its plant and as the model its controller believes
/// (the friction believed at its fitted values: a nominal belief would
/// leave it out).
pub fn apply(scn: &Scenario, id: &Identified) -> Scenario {
    let mut out = scn.clone();
    out.params = id.params;
    for (f, b) in PARAM_FIELDS.iter().zip(out.realism.believe.iter_mut()) {
        if FITTED.contains(&f.name) {
            *b = if FRICTION.contains(&f.name) {
                Belief::Value((f.get)(&id.params))
            } else {
                Belief::Nominal
            };
        }
    }
    out
}

/// The model as `--believe` flags, every fitted row.
pub fn believe_args(p: &Params) -> String {
    FITTED
        .iter()
        .map(|n| format!("--believe {n}={}", p.get(n).expect("a parameter")))
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
#[path = "model_tests.rs"]
mod tests;
