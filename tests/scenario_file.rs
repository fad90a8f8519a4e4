//! The JSON scenario (`sim::json::scenario` written, `read_scenario` read):
//! every field of a [`Scenario`] comes back bit for bit, in each of the
//! three wrappings (`dipc simulate --json`, the app's export, bare);
//! missing keys keep the preset's values; malformed, foreign and unknown
//! input is refused with the field and the line.

use dipc::control::{Belief, ControllerKind, EnergyTarget, NoiseSpec, REALISM_FIELDS};
use dipc::model::{State, PARAM_FIELDS};
use dipc::sim::json::{read_scenario, scenario};
use dipc::sim::share::{self, Shared};
use dipc::sim::{Perturbation, Scenario};
use dipc::solver::{Options, Scheme};
use serde_json::{json, Value};

fn p(kind: &str, text: &str) -> Perturbation {
    Perturbation::parse(kind, text).unwrap()
}

/// Every optional realism knob on, noise on, mismatch of both kinds,
/// max_steps set, and several perturbations of each kind.
fn full() -> Scenario {
    let mut s = Scenario {
        // The swing-up: it honours every realism row (the baseline refuses
        // the rig-ready redesign rows).
        controller: ControllerKind::SWING_UP,
        initial: State::from_array([0.01, -0.02, 1.4, 0.3, -2.0, 0.4]),
        inputs: [0.5, -0.25],
        t_end: 7.5,
        peak_dt: 0.005,
        solver: Options {
            rtol: 1e-9,
            atol: 1e-11,
            h_max: 0.02,
            h_min: 1e-13,
            max_steps: Some(123_456),
            scheme: Scheme::Dop853,
        },
        perturbations: vec![
            p("push", "tip2:1:0.05"),
            p("drag", "tip2:1.5:2.5:0.3:0.4"),
            p("hold", "joint2:3:3.5"),
            p("push", "cart:4:-0.2"),
            p("drag", "cart:4.5:5:-0.1:0"),
            p("hold", "tip2:6:7"),
        ],
        ..Scenario::default()
    };
    s.gains.e2_target = EnergyTarget::Custom(0.62);
    for (i, f) in REALISM_FIELDS.iter().enumerate() {
        (f.set)(&mut s.realism, f.default * (1.0 + 0.01 * i as f64));
    }
    s.realism.noise = Some(NoiseSpec {
        sigma: [1e-3, 2e-2, 3e-3, 4e-2, 5e-3, 6e-2],
        seed: 42,
    });
    s.realism.seed = 99;
    s.realism.believe[0] = Belief::Scale(1.1);
    s.realism.believe[2] = Belief::Value(0.12);
    s
}

/// Changes every number of `v` (each leaf differently, and away from its
/// value), keeping integers integers.
fn vary(v: &mut Value, i: &mut u64) {
    match v {
        Value::Number(n) => {
            *i += 1;
            let new = if let Some(u) = n.as_u64().filter(|_| !n.is_f64()) {
                json!(u + *i)
            } else {
                let f = n.as_f64().unwrap();
                json!(f * 1.5 + 1e-3 * *i as f64)
            };
            assert_ne!(*v, new, "leaf {i} did not change");
            *v = new;
        }
        Value::Array(a) => a.iter_mut().for_each(|x| vary(x, i)),
        Value::Object(o) => o.values_mut().for_each(|x| vary(x, i)),
        _ => {}
    }
}

/// `s` written by the writer, pretty, as `dipc simulate --json` does.
fn simulate_json(s: &Scenario) -> String {
    let o = json!({"version": "0.1.0", "t_end": 1.0, "max_E2": 0.5,
                   "scenario": Value::Object(scenario(s))});
    serde_json::to_string_pretty(&o).unwrap()
}

#[test]
fn every_field_round_trips_through_each_wrapping() {
    let base = full();
    let mut tree = serde_json::to_value(&base).unwrap();
    let mut leaves = 0;
    vary(&mut tree, &mut leaves);
    let varied: Scenario = serde_json::from_value(tree).unwrap();
    assert!(leaves > 60, "{leaves} numbers varied");
    for s in [base, varied] {
        let bare = serde_json::to_string_pretty(&Value::Object(scenario(&s))).unwrap();
        assert_eq!(read_scenario(&bare).as_ref(), Ok(&s), "bare");
        assert_eq!(
            read_scenario(&simulate_json(&s)).as_ref(),
            Ok(&s),
            "simulate"
        );
        // The app's export: its link, then the scenario's keys beside it.
        let mut export = serde_json::Map::new();
        export.insert("app".into(), json!("dipc"));
        export.insert("version".into(), json!("0.1.0"));
        let shared = Shared {
            scenario: s.clone(),
            speed: 1.0,
            ..Shared::default()
        };
        export.insert("link".into(), json!(share::encode(&shared)));
        export.extend(scenario(&s));
        export.insert("metrics".into(), json!({"t": 1.0}));
        let text = serde_json::to_string(&Value::Object(export)).unwrap();
        assert_eq!(read_scenario(&text).as_ref(), Ok(&s), "export");
    }
    // The method key, away from its default.
    let baseline = Scenario {
        controller: ControllerKind::CART_ENERGY,
        ..Scenario::default()
    };
    let bare = serde_json::to_string_pretty(&Value::Object(scenario(&baseline))).unwrap();
    assert_eq!(read_scenario(&bare), Ok(baseline));
}

#[test]
fn an_open_drag_and_an_open_hold_survive_as_null() {
    let s = Scenario {
        perturbations: vec![
            p("drag", "tip2:1:inf:0.3:0.4"),
            Perturbation::Hold {
                body: dipc::model::kinematics::Body::Cart,
                t0: 2.0,
                t1: f64::INFINITY,
            },
        ],
        ..Scenario::default()
    };
    let o = scenario(&s);
    assert_eq!(o["perturbations"][0]["t1"], Value::Null);
    assert_eq!(o["perturbations"][0]["kind"], json!("drag"));
    assert_eq!(o["perturbations"][0]["body"], json!("tip2"));
    let text = serde_json::to_string(&Value::Object(o)).unwrap();
    assert_eq!(read_scenario(&text), Ok(s));
}

#[test]
fn the_realism_object_has_a_key_per_table_row_null_when_off() {
    let o = scenario(&Scenario::default());
    let r = o["realism"].as_object().unwrap();
    for f in &REALISM_FIELDS {
        assert_eq!(r[f.name], Value::Null, "{}", f.name);
    }
    assert_eq!(r["seed"], json!(1));
    assert_eq!(r.len(), REALISM_FIELDS.len() + 2, "rows, believe, seed");
    let full = scenario(&self::full());
    for f in &REALISM_FIELDS {
        assert!(!full["realism"][f.name].is_null(), "{}", f.name);
    }
}

#[test]
fn missing_keys_keep_the_paper_presets_values() {
    let s = read_scenario(r#"{"t_end": 3, "realism": {"delay": null, "u1_max": 40}}"#).unwrap();
    let mut want = Scenario {
        t_end: 3.0,
        ..Scenario::default()
    };
    want.realism.u1_max = Some(40.0);
    assert_eq!(s, want);
    // A file written before the newer keys existed (no perturbations, no
    // sampled rig): the preset's values, so it runs as it did.
    let mut old = scenario(&Scenario::default());
    let realism = old["realism"].as_object_mut().unwrap();
    for k in [
        "control_rate",
        "delay",
        "actuator_lag",
        "u1_noise",
        "u2_noise",
    ] {
        realism.remove(k);
    }
    for k in ["enc_counts", "enc_cart", "enc_filter", "seed"] {
        realism.remove(k);
    }
    old.remove("perturbations");
    let text = serde_json::to_string(&json!({ "scenario": old })).unwrap();
    assert_eq!(read_scenario(&text), Ok(Scenario::default()));
}

/// The line (1-based) of the first `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    text[..text.find(needle).unwrap()].matches('\n').count() + 1
}

#[test]
fn bad_files_are_refused_naming_the_field_and_the_line() {
    let text = simulate_json(&full());
    // Truncated.
    let e = read_scenario(&text[..text.len() / 2]).unwrap_err();
    assert!(e.starts_with("not valid JSON: EOF while parsing"), "{e}");
    assert!(e.contains(" line "), "{e}");
    // Not JSON, not a scenario.
    assert!(read_scenario("#v1&k1=2")
        .unwrap_err()
        .starts_with("not valid JSON"));
    for other in ["[1, 2]", "3", "{}", r#"{"card": {"score": 0.7}}"#] {
        let e = read_scenario(other).unwrap_err();
        assert!(e.starts_with("not a scenario"), "{other}: {e}");
    }
    // Unknown keys at every level, named with their path and line.
    for (from, to, path) in [
        ("\"peak_dt\"", "\"peak_dT\"", "scenario.peak_dT"),
        ("\"enc_cart\"", "\"enc_kart\"", "scenario.realism.enc_kart"),
        ("\"h_min\"", "\"h_mn\"", "scenario.solver.h_mn"),
        ("\"m2\"", "\"m3\"", "scenario.params.m3"),
        ("\"k3\"", "\"k4\"", "scenario.gains.k4"),
        ("\"th2_0\"", "\"th3_0\"", "scenario.initial_named.th3_0"),
        ("\"sigma\"", "\"sigmas\"", "scenario.realism.noise.sigmas"),
        (
            "\"scale\"",
            "\"factor\"",
            "scenario.realism.believe.m0.factor",
        ),
    ] {
        let bad = text.replacen(from, to, 1);
        let e = read_scenario(&bad).unwrap_err();
        let line = line_of(&bad, to);
        assert!(
            e.starts_with(&format!("line {line}: `{path}`: ")),
            "{to}: {e}"
        );
    }
    // A key a perturbation's kind does not have, in the right element.
    let second = text.match_indices("\"kind\": \"push\"").nth(1).unwrap().0;
    let bad = format!("{}\"t0\": 2, {}", &text[..second], &text[second..]);
    let e = read_scenario(&bad).unwrap_err();
    let line = line_of(&text, &text[second..]);
    assert!(
        e.starts_with(&format!(
            "line {line}: `scenario.perturbations.3.t0`: unknown field (known here: body, j, kind, t)"
        )),
        "{e}"
    );
    // Wrong types and values.
    for (from, to, says) in [
        (
            "\"t_end\": 7.5",
            "\"t_end\": \"7.5\"",
            "`scenario.t_end`: expected a number, got a string",
        ),
        (
            "\"method\": \"swing-up\"",
            "\"method\": \"swing\"",
            "unknown method \"swing\"",
        ),
        (
            "\"kind\": \"hold\"",
            "\"kind\": \"grab\"",
            "`scenario.perturbations.2.kind`: expected `kind` push, drag, hold",
        ),
        (
            "\"body\": \"cart\"",
            "\"body\": \"tip3\"",
            "`scenario.perturbations.3.body`: unknown body \"tip3\" (known: cart, joint2, tip2)",
        ),
        (
            "\"seed\": 99",
            "\"seed\": -1",
            "`scenario.realism.seed`: expected an integer",
        ),
    ] {
        let bad = text.replacen(from, to, 1);
        assert_ne!(bad, text, "{from}");
        let e = read_scenario(&bad).unwrap_err();
        assert!(e.contains(says), "{to}: {e}");
        assert!(
            e.starts_with(&format!("line {}: ", line_of(&bad, to))),
            "{e}"
        );
    }
}

#[test]
fn initial_and_initial_named_must_agree() {
    let mut o = scenario(&Scenario::default());
    o["initial_named"]["th1_0"] = json!(1.0);
    let text = serde_json::to_string_pretty(&Value::Object(o.clone())).unwrap();
    let e = read_scenario(&text).unwrap_err();
    assert!(
        e.contains("`initial_named.th1_0`: 1 disagrees with `initial` (1.45)"),
        "{e}"
    );
    o.remove("initial");
    let text = serde_json::to_string(&Value::Object(o)).unwrap();
    assert_eq!(read_scenario(&text).unwrap().initial.th1, 1.0);
}

#[test]
fn a_believe_object_lists_every_believed_parameter() {
    let mut s = Scenario::default();
    s.realism.believe[1] = Belief::Value(0.3);
    let mut o = scenario(&s);
    assert_eq!(
        o["realism"]["believe"],
        json!({PARAM_FIELDS[1].name: {"value": 0.3}})
    );
    o["realism"]["believe"] = json!({});
    let text = serde_json::to_string(&Value::Object(o)).unwrap();
    assert_eq!(
        read_scenario(&text).unwrap().realism.believe[1],
        Belief::Nominal
    );
}
