//! Headline metrics of a run: JSON (keys are a contract) and a stdout table.

use serde_json::{json, Map, Value};

use dipc::sim::json::{num, opt};

use dipc::control::Controller;
use dipc::sim::{Outcome, Scenario};

use super::args::SimulateArgs;
use super::simulate::{e2_initial, write_file, Finished};

/// The metrics object (the `--json` contract, plus run details).
pub fn metrics_json(args: &SimulateArgs, scn: &Scenario, done: &Finished) -> Value {
    let params = &scn.params;
    let supervisor = &done.sim.controller().inner;
    let method = supervisor.chosen();
    let m = &done.metrics;
    let s = done.sim.state();
    let st = done.sim.stats();
    let mut o = Map::new();
    o.insert("version".into(), json!(dipc::VERSION));
    o.insert("preset".into(), json!(args.base.preset.name()));
    o.insert("controller".into(), json!(supervisor.kind().as_str()));
    // Everything the run was made of, so the file alone reproduces it.
    o.insert(
        "scenario".into(),
        Value::Object(dipc::sim::json::scenario(scn)),
    );
    // Its gain changes, which the scenario cannot hold: as the link that
    // had them (`--scenario` reads them back from it).
    if !done.resumes.is_empty() {
        let shared = dipc::sim::share::Shared {
            scenario: scn.clone(),
            resumes: done.resumes.clone(),
            ..Default::default()
        };
        o.insert("link".into(), json!(dipc::sim::share::encode(&shared)));
    }
    o.insert("t_end".into(), num(done.sim.t()));
    o.insert("E2T".into(), opt(method.e2_target()));
    o.insert("E2_initial".into(), num(e2_initial(params, &done.initial)));
    o.insert("E2_final".into(), num(dipc::model::energy::e2(params, s)));
    let outcome = Outcome::of(supervisor, m.clone(), *s, done.failure.clone());
    o.extend(dipc::sim::json::metrics(&outcome));
    // The scorecard's test under noise, beside the noise-free `stabilised`.
    o.insert("balanced".into(), json!(done.balanced));
    let maneuvers: Vec<Value> = method
        .maneuvers()
        .iter()
        .map(|mv| {
            json!({
                "t_start": num(mv.t_start),
                "direction": if mv.direction > 0 { "ccw" } else { "cw" },
                "kind": if mv.removes { "remove" } else { "pump" },
                "E2_before": num(mv.e2_before),
                "E2_after": num(mv.e2_after),
                "th1dot_before_brake": num(mv.th1d_brake),
                "gain_eq22": num(mv.gain_bound_eq22),
                "gain_impulse_model": num(mv.gain_impulse_model),
                "gain_measured": num(mv.e2_after - mv.e2_before),
            })
        })
        .collect();
    o.insert("maneuvers".into(), Value::Array(maneuvers));
    o.insert(
        "final_state".into(),
        json!({
            "x": num(s.x), "xdot": num(s.xd), "th1": num(s.th1),
            "th1dot": num(s.th1d), "th2": num(s.th2), "th2dot": num(s.th2d),
        }),
    );
    o.insert(
        "final_mode".into(),
        json!(done.sim.controller().mode().as_str()),
    );
    o.insert("steps".into(), json!(st.accepted));
    o.insert("rejected_steps".into(), json!(st.rejected));
    o.insert("evaluations".into(), json!(st.evaluations));
    o.insert("wall_ms".into(), num(done.wall_ms));
    o.insert(
        "failure".into(),
        done.failure.as_ref().map_or(Value::Null, |f| json!(f)),
    );
    Value::Object(o)
}

/// `dipc simulate`: runs, reports, and returns why the run stopped early,
/// if it did (the outputs are still written up to that instant).
pub fn run(args: &SimulateArgs) -> Result<Option<String>, String> {
    let (scn, done) = super::simulate::execute(args, false)?;
    emit(args, &scn, &done)?;
    Ok(done.failure)
}

/// Writes --json and prints the table (unless --quiet).
pub fn emit(args: &SimulateArgs, scn: &Scenario, done: &Finished) -> Result<(), String> {
    let v = metrics_json(args, scn, done);
    if let Some(path) = &args.json {
        let text = serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?;
        write_file(path, format!("{text}\n").as_bytes())?;
    }
    if !args.quiet {
        print_table(&v);
    }
    Ok(())
}

fn print_table(v: &Value) {
    let Value::Object(o) = v else { return };
    let width = o.keys().map(String::len).max().unwrap_or(0);
    for (k, val) in o {
        match val {
            Value::Array(items) => {
                println!("{k:width$}  ({} entries)", items.len());
                for (i, item) in items.iter().enumerate() {
                    println!("{:width$}  #{:<3} {}", "", i + 1, compact(item));
                }
            }
            other => println!("{k:width$}  {}", compact(other)),
        }
    }
}

/// One-line rendering; floats to 6 significant digits.
fn compact(v: &Value) -> String {
    match v {
        Value::Number(n) => match n.as_f64() {
            Some(f) if n.is_f64() => format!("{f:.6}"),
            _ => n.to_string(),
        },
        Value::Object(o) => o
            .iter()
            .map(|(k, v)| match v {
                // A recorded command sequence: its size, not its rows.
                Value::Array(rows) if k == "commands" => format!("{k}=({} rows)", rows.len()),
                v => format!("{k}={}", compact(v)),
            })
            .collect::<Vec<_>>()
            .join(" "),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}
