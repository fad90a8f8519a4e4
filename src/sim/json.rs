//! The JSON forms of a run's metrics and of a scenario, written once for
//! `dipc simulate --json` and the app's export. Keys are a contract; the
//! parameter and gain keys come from their tables.

use serde_json::{json, Map, Value};

use super::{Metrics, Scenario};
use crate::control::{Belief, EnergyTarget, Realism, GAIN_FIELDS};
use crate::model::{PARAM_FIELDS, STATE_FIELDS};

/// A number, or null for NaN and infinities (JSON has no form for them).
pub fn num(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

/// An optional number; `None` is null.
pub fn opt(v: Option<f64>) -> Value {
    v.map_or(Value::Null, num)
}

/// The metrics' keys: `t_lqr`, `catches`, `max_E2`, the peaks (true and
/// sampled), the cart's travel, and whether and since when it stabilised.
pub fn metrics(m: &Metrics) -> Map<String, Value> {
    let mut o = Map::new();
    let mut put = |k: &str, v: Value| {
        o.insert(k.to_owned(), v);
    };
    put("t_lqr", opt(m.t_lqr));
    put("catches", m.catches.iter().map(|&t| num(t)).collect());
    put("max_E2", num(m.max_e2));
    put("max_abs_u1", num(m.max_abs_u1));
    put("max_abs_u2", num(m.max_abs_u2));
    put("max_abs_u1_sampled_10ms", num(m.max_abs_u1_sampled));
    put("max_abs_u2_sampled_10ms", num(m.max_abs_u2_sampled));
    put("peak_sample_dt", num(m.sample_dt));
    put("max_abs_x", num(m.max_abs_x));
    put("max_abs_x_swingup", num(m.max_abs_x_swingup));
    put("stabilised", json!(m.stabilised()));
    put("stable_since", opt(m.stable_since));
    o
}

/// The scenario's keys: `method`, `params` and `gains` (objects keyed by
/// their tables' names), `E2T` (`computed`, `printed` or J), `initial` (the
/// state as an array, in state order), `initial_named` (the same keyed by
/// the sweep's names), `inputs`, `realism`, `solver`, `t_end`, `peak_dt`.
pub fn scenario(s: &Scenario) -> Map<String, Value> {
    let table = |rows: Vec<(&str, f64)>| -> Value {
        Value::Object(
            rows.into_iter()
                .map(|(k, v)| (k.to_owned(), num(v)))
                .collect(),
        )
    };
    let mut o = Map::new();
    o.insert("method".into(), json!(s.method.as_str()));
    let e2t = match s.gains.e2_target {
        EnergyTarget::Computed => json!("computed"),
        EnergyTarget::Printed => json!("printed"),
        EnergyTarget::Custom(v) => num(v),
    };
    o.insert("E2T".into(), e2t);
    let params = PARAM_FIELDS.iter().map(|f| (f.name, (f.get)(&s.params)));
    o.insert("params".into(), table(params.collect()));
    let gains = GAIN_FIELDS.iter().map(|f| (f.name, (f.get)(&s.gains)));
    o.insert("gains".into(), table(gains.collect()));
    o.insert("initial".into(), json!(s.initial.to_array().map(num)));
    let named = STATE_FIELDS.iter().map(|f| (f.name, (f.get)(&s.initial)));
    o.insert("initial_named".into(), table(named.collect()));
    o.insert("inputs".into(), json!(s.inputs.map(num)));
    o.insert("realism".into(), realism(&s.realism));
    let opts = &s.solver;
    o.insert(
        "solver".into(),
        json!({"method": opts.method.name(), "rtol": num(opts.rtol), "atol": num(opts.atol), "h_max": num(opts.h_max),
               "h_min": num(opts.h_min), "max_steps": opts.max_steps}),
    );
    o.insert("t_end".into(), num(s.t_end));
    o.insert("peak_dt".into(), num(s.peak_dt));
    o
}

/// Limits (null when off), noise and the believed parameters that differ.
fn realism(r: &Realism) -> Value {
    let believe: Map<String, Value> = PARAM_FIELDS
        .iter()
        .zip(r.believe)
        .filter_map(|(f, b)| match b {
            Belief::Nominal => None,
            Belief::Scale(k) => Some((f.name.to_owned(), json!({"scale": num(k)}))),
            Belief::Value(v) => Some((f.name.to_owned(), json!({"value": num(v)}))),
        })
        .collect();
    json!({
        "u1_max": opt(r.u1_max),
        "u2_max": opt(r.u2_max),
        "rail_half": opt(r.rail_half),
        "noise": r.noise.map(|n| json!({"sigma": n.sigma.map(num), "seed": n.seed})),
        "believe": believe,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_table_row_is_a_key_and_non_finite_numbers_are_null() {
        let s = Scenario::default();
        let o = scenario(&s);
        for f in PARAM_FIELDS {
            assert_eq!(o["params"][f.name], json!((f.get)(&s.params)), "{}", f.name);
        }
        assert_eq!(o["gains"].as_object().unwrap().len(), GAIN_FIELDS.len());
        assert_eq!(o["initial_named"]["th1_0"], json!(1.45));
        assert_eq!(num(f64::NAN), Value::Null);
        let m = metrics(&Metrics::new(0.01));
        assert_eq!(m["t_lqr"], Value::Null);
        assert_eq!(m["max_E2"], Value::Null, "−∞ before any sample");
    }
}
