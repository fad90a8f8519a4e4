//! The JSON forms of a run's metrics and of a scenario, written once for
//! `dipc simulate --json` and the app's export, and the scenario read back
//! ([`read_scenario`], for `dipc simulate --scenario` and the app's
//! import). Keys are a contract; the parameter, gain, state and realism
//! keys come from their tables.

use serde_json::{json, Map, Value};

use super::metric_table::METRICS;
use super::perturb::KINDS;
use super::{Outcome, Perturbation, Scenario};
use crate::control::{
    Belief, ControllerKind, EnergyTarget, NoiseSpec, Realism, GAIN_FIELDS, REALISM_FIELDS,
};
use crate::model::kinematics::Body;
use crate::model::{Field, State, PARAM_FIELDS, STATE_FIELDS};
use crate::solver::{Options, Scheme};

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

/// The metrics' keys: every row of the metric table
/// ([`super::metric_table::METRICS`], by its JSON key; null where the run
/// never got there), the LQR catches' times, the peak grid's spacing, and
/// whether the run stabilised with the tolerance and settling time that
/// word means.
pub fn metrics(o: &Outcome) -> Map<String, Value> {
    let mut out = Map::new();
    for row in &METRICS {
        let v = match (row.get)(o) {
            Some(v) if row.count => json!(v as u64),
            v => opt(v),
        };
        out.insert(row.json_key.to_owned(), v);
    }
    if let Some(m) = &o.metrics {
        out.insert(
            "catches".into(),
            m.catches.iter().map(|&t| num(t)).collect(),
        );
        out.insert("peak_sample_dt".into(), num(m.sample_dt));
        out.insert("stabilised".into(), json!(m.stabilised()));
    }
    // What "stabilised" means, beside it (docs/cli.md).
    out.insert("stable_tol".into(), num(super::metrics::STABLE_TOL));
    out.insert("settled_for".into(), num(super::metrics::SETTLED_FOR));
    out
}

/// The scenario's keys: `method`, `params` and `gains` (objects keyed by
/// their tables' names), `E2T` (`computed`, `printed` or J), `initial` (the
/// state as an array, in state order), `initial_named` (the same keyed by
/// the sweep's names), `inputs`, `realism`, `solver`, `t_end`, `peak_dt`
/// and `perturbations`. Every field of the [`Scenario`] is written, so
/// [`read_scenario`] gives it back bit for bit (docs/cli.md lists the keys).
pub fn scenario(s: &Scenario) -> Map<String, Value> {
    let table = |rows: Vec<(&str, f64)>| -> Value {
        Value::Object(
            rows.into_iter()
                .map(|(k, v)| (k.to_owned(), num(v)))
                .collect(),
        )
    };
    let mut o = Map::new();
    o.insert("method".into(), json!(s.controller.as_str()));
    // A custom E2T is a number in the JSON, the names are strings.
    let e2t = match s.gains.e2_target {
        EnergyTarget::Custom(v) => num(v),
        t => json!(t.spelling()),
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
    // Only a run of recorded inputs has them (other files stay as they were).
    if let Some(c) = &s.commands {
        let rows = c.rows().iter().map(|r| json!(r.map(num))).collect();
        o.insert("commands".into(), Value::Array(rows));
        if let Some(pd) = c.pd() {
            o.insert("commands_pd".into(), json!(pd.map(num)));
        }
    }
    o.insert("realism".into(), realism(&s.realism));
    let opts = &s.solver;
    o.insert(
        "solver".into(),
        json!({"method": opts.scheme.name(), "rtol": num(opts.rtol), "atol": num(opts.atol), "h_max": num(opts.h_max),
               "h_min": num(opts.h_min), "max_steps": opts.max_steps}),
    );
    o.insert("t_end".into(), num(s.t_end));
    o.insert("peak_dt".into(), num(s.peak_dt));
    let list = s.perturbations.iter().map(perturbation).collect();
    o.insert("perturbations".into(), Value::Array(list));
    o
}

/// Every row of the realism table (null when off; `noise` as its σ per
/// state component and its seed), the believed parameters that differ,
/// and the input noise's `seed`.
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
    let mut o: Map<String, Value> = REALISM_FIELDS
        .iter()
        .map(|f| {
            let v = if f.name == NOISE {
                r.noise.map_or(
                    Value::Null,
                    |n| json!({"sigma": n.sigma.map(num), "seed": n.seed}),
                )
            } else {
                num((f.get)(r))
            };
            (f.name.to_owned(), v)
        })
        .collect();
    o.insert("believe".into(), Value::Object(believe));
    o.insert("seed".into(), json!(r.seed));
    Value::Object(o)
}

/// The realism row whose value is an object (σ per component and seed).
const NOISE: &str = "noise";

/// A perturbation as `{"kind": "hold", "body": "tip2", "t0": 3.0, "t1":
/// 8.0}`: its kind, then its serde fields; an open end (t1 = ∞) is null.
pub fn perturbation(p: &Perturbation) -> Value {
    let mut o = Map::new();
    o.insert("kind".into(), json!(p.kind()));
    // serde_json writes non-finite numbers as null.
    if let Ok(Value::Object(tagged)) = serde_json::to_value(p) {
        for (_, fields) in tagged {
            if let Value::Object(fields) = fields {
                o.extend(fields);
            }
        }
    }
    Value::Object(o)
}

/// The keys of a `dipc simulate --json` output and of an app export that
/// are not the scenario's: they are skipped when reading.
const APP_KEYS: [&str; 4] = ["app", "version", "link", "metrics"];

/// The scenario's top-level keys, as [`scenario`] writes them.
const KEYS: [&str; 14] = [
    "method",
    "E2T",
    "params",
    "gains",
    "initial",
    "initial_named",
    "inputs",
    "commands",
    "commands_pd",
    "realism",
    "solver",
    "t_end",
    "peak_dt",
    "perturbations",
];

/// Reads a scenario back from what [`scenario`] wrote, in any of three
/// wrappings: a `dipc simulate --json` output (the object under its
/// `scenario` key; the run's metrics beside it are not read), an app
/// export (the scenario's keys beside `app`, `version`, `link` and
/// `metrics`), or the bare scenario object.
///
/// A key that is missing keeps the value it has in the paper preset
/// ([`Scenario::default`]), or, in an app export, in the export's share
/// link (`link`), so files written before a key existed still read; a
/// `realism.believe` object lists every believed parameter (the others are
/// nominal). `initial` and `initial_named` may both be given only if they
/// agree. A drag's or hold's `t1` of null is an open end (∞).
///
/// Refused, with a message naming the line: text that is not JSON (or is
/// truncated), JSON that is not a scenario object, an unknown key (named
/// with its path), a value of the wrong type. The scenario is not
/// validated here ([`Scenario::validate`] does that).
pub fn read_scenario(text: &str) -> Result<Scenario, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("not valid JSON: {e}"))?;
    let Value::Object(top) = &v else {
        return Err(format!(
            "not a scenario: expected a JSON object (a `dipc simulate --json` output, an app export or a scenario), got {}",
            kind_of(&v)
        ));
    };
    let reader = Reader { text };
    if let Some(inner) = top.get("scenario") {
        let Value::Object(inner) = inner else {
            return Err(reader.at(&["scenario"], "expected an object".into()));
        };
        let mut scn = Scenario::default();
        reader.scenario(inner, &["scenario"], &[], &mut scn)?;
        return Ok(scn);
    }
    let mut scn = Scenario::default();
    if let Some(link) = top.get("link") {
        let link = link
            .as_str()
            .ok_or_else(|| reader.at(&["link"], "expected a string (a share link)".into()))?;
        let (shared, messages) = super::share::decode(link, super::share::Shared::default());
        if let Some(m) = messages.first() {
            return Err(reader.at(&["link"], m.clone()));
        }
        scn = shared.scenario;
    }
    if !top.keys().any(|k| KEYS.contains(&k.as_str())) {
        let known = KEYS.join(", ");
        return Err(format!(
            "not a scenario: none of its keys ({known}, or `scenario` holding them) is here"
        ));
    }
    reader.scenario(top, &[], &APP_KEYS, &mut scn)?;
    Ok(scn)
}

/// "an array", "a number", … for messages.
fn kind_of(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// Where in `text` (valid JSON) the key or element at `path` is: the
/// position of its key (of the element for an array index), or of the
/// deepest part of the path found.
fn locate(text: &str, path: Path) -> usize {
    let Some(mut open) = text.find(['{', '[']) else {
        return 0;
    };
    let mut pos = open;
    for seg in path {
        let Some((at, value)) = child(text, open, seg) else {
            break;
        };
        pos = at;
        open = value;
    }
    pos
}

/// In the object or array opening at `open`, the member `seg` (a key, or
/// an index into an array): where it starts and where its value starts;
/// none if there is no such member or `open` holds neither.
fn child(text: &str, open: usize, seg: &str) -> Option<(usize, usize)> {
    let b = text.as_bytes();
    let index = match b.get(open)? {
        b'[' => Some(seg.parse::<usize>().ok()?),
        b'{' => None,
        // A number, string, boolean or null: no members (the path went past it).
        _ => return None,
    };
    let value_after = |i: usize| i + (text.len() - i - text[i..].trim_start().len());
    let (mut depth, mut count, mut i) = (0usize, 0usize, open);
    let mut element_start = true;
    while i < b.len() {
        let c = b[i];
        if depth == 1 && element_start && !c.is_ascii_whitespace() {
            element_start = false;
            if index == Some(count) {
                return Some((i, i));
            }
        }
        match c {
            b'"' => {
                let start = i;
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
                let is_key = text[(i + 1).min(text.len())..]
                    .trim_start()
                    .starts_with(':');
                if depth == 1 && index.is_none() && is_key {
                    let key: Option<String> = serde_json::from_str(&text[start..=i]).ok();
                    if key.as_deref() == Some(seg) {
                        let colon = i + 1 + text[i + 1..].find(':')?;
                        return Some((start, value_after(colon + 1)));
                    }
                }
            }
            b'{' | b'[' => depth += 1,
            b'}' | b']' => {
                depth -= 1;
                if depth == 0 {
                    return None;
                }
            }
            b',' if depth == 1 => {
                count += 1;
                element_start = true;
            }
            _ => {}
        }
        i += 1;
    }
    None
}

/// Reads the parts of a scenario, naming the key's path and line on errors.
struct Reader<'a> {
    text: &'a str,
}

/// A path segment: an object's key or an array's index.
type Path<'p> = &'p [&'p str];

impl Reader<'_> {
    /// `line N: PATH: why`, PATH dotted, N the line of PATH's last key (or
    /// element) in the text.
    fn at(&self, path: Path, why: String) -> String {
        let pos = locate(self.text, path);
        let line = self.text[..pos].matches('\n').count() + 1;
        let dotted = path.join(".");
        if dotted.is_empty() {
            format!("line {line}: {why}")
        } else {
            format!("line {line}: `{dotted}`: {why}")
        }
    }

    fn unknown(&self, path: Path, known: &[&str]) -> String {
        self.at(
            path,
            format!("unknown field (known here: {})", known.join(", ")),
        )
    }

    fn number(&self, v: &Value, path: Path) -> Result<f64, String> {
        v.as_f64()
            .ok_or_else(|| self.at(path, format!("expected a number, got {}", kind_of(v))))
    }

    /// A number, or null for off.
    fn optional(&self, v: &Value, path: Path) -> Result<Option<f64>, String> {
        if v.is_null() {
            Ok(None)
        } else {
            self.number(v, path).map(Some)
        }
    }

    fn integer(&self, v: &Value, path: Path) -> Result<u64, String> {
        v.as_u64()
            .ok_or_else(|| self.at(path, format!("expected an integer ≥ 0, got {}", v)))
    }

    fn object<'v>(&self, v: &'v Value, path: Path) -> Result<&'v Map<String, Value>, String> {
        v.as_object()
            .ok_or_else(|| self.at(path, format!("expected an object, got {}", kind_of(v))))
    }

    fn numbers<const N: usize>(&self, v: &Value, path: Path) -> Result<[f64; N], String> {
        let items = v
            .as_array()
            .filter(|a| a.len() == N)
            .ok_or_else(|| self.at(path, format!("expected an array of {N} numbers")))?;
        let mut out = [0.0; N];
        for (o, item) in out.iter_mut().zip(items) {
            *o = self.number(item, path)?;
        }
        Ok(out)
    }

    /// `o`'s scenario keys into `scn`; keys in `skip` are not read.
    fn scenario(
        &self,
        o: &Map<String, Value>,
        at: Path,
        skip: &[&str],
        scn: &mut Scenario,
    ) -> Result<(), String> {
        let path = |k: &'static str| -> Vec<&str> { at.iter().copied().chain([k]).collect() };
        let mut initial: Option<State> = None;
        let mut pd: Option<[f64; 2]> = None;
        let mut named: Option<&Map<String, Value>> = None;
        for (k, v) in o {
            let key: Vec<&str> = at.iter().copied().chain([k.as_str()]).collect();
            let key = &key[..];
            match k.as_str() {
                k if skip.contains(&k) => {}
                "method" => {
                    let id = v.as_str().unwrap_or_default();
                    scn.controller = ControllerKind::parse(id).ok_or_else(|| {
                        let known: Vec<&str> = ControllerKind::ALL
                            .into_iter()
                            .chain(ControllerKind::OPEN_LOOP)
                            .map(ControllerKind::as_str)
                            .collect();
                        self.at(
                            key,
                            format!("unknown method {v} (known: {})", known.join(", ")),
                        )
                    })?;
                }
                "E2T" => {
                    scn.gains.e2_target = match v.as_str().map(EnergyTarget::parse) {
                        Some(Ok(t)) if !matches!(t, EnergyTarget::Custom(_)) => t,
                        _ if v.is_number() => EnergyTarget::Custom(self.number(v, key)?),
                        _ => {
                            return Err(self.at(
                                key,
                                format!(
                                    "expected \"computed\", \"printed\" or a number (J), got {v}"
                                ),
                            ))
                        }
                    }
                }
                "params" => self.table(v, key, &PARAM_FIELDS, &mut scn.params)?,
                "gains" => self.table(v, key, &GAIN_FIELDS, &mut scn.gains)?,
                "initial" => initial = Some(State::from_array(self.numbers(v, key)?)),
                "initial_named" => named = Some(self.object(v, key)?),
                "inputs" => scn.inputs = self.numbers(v, key)?,
                "commands" => {
                    let items = v.as_array().ok_or_else(|| {
                        self.at(key, format!("expected an array, got {}", kind_of(v)))
                    })?;
                    let mut rows = Vec::with_capacity(items.len());
                    for (i, item) in items.iter().enumerate() {
                        let i = i.to_string();
                        let at: Vec<&str> = key.iter().copied().chain([i.as_str()]).collect();
                        rows.push(self.numbers(item, &at)?);
                    }
                    let commands = crate::control::recorded::Commands::new(rows)
                        .map_err(|e| self.at(key, e))?;
                    scn.commands = Some(std::sync::Arc::new(commands));
                }
                "commands_pd" => pd = Some(self.numbers::<2>(v, key)?),
                "realism" => self.realism(v, key, &mut scn.realism)?,
                "solver" => self.solver(v, key, &mut scn.solver)?,
                "t_end" => scn.t_end = self.number(v, key)?,
                "peak_dt" => scn.peak_dt = self.number(v, key)?,
                "perturbations" => {
                    let items = v.as_array().ok_or_else(|| {
                        self.at(key, format!("expected an array, got {}", kind_of(v)))
                    })?;
                    scn.perturbations = Vec::with_capacity(items.len());
                    for (i, item) in items.iter().enumerate() {
                        let i = i.to_string();
                        let at: Vec<&str> = key.iter().copied().chain([i.as_str()]).collect();
                        scn.perturbations.push(self.perturbation(item, &at)?);
                    }
                }
                _ => {
                    let mut known: Vec<&str> = KEYS.to_vec();
                    known.extend(skip);
                    return Err(self.unknown(key, &known));
                }
            }
        }
        let mut state = initial.unwrap_or(scn.initial);
        if let Some(named) = named {
            let at = path("initial_named");
            let mut fields = State::default();
            self.table(
                &Value::Object(named.clone()),
                &at,
                &STATE_FIELDS,
                &mut fields,
            )?;
            for f in &STATE_FIELDS {
                let Some(v) = named.get(f.name) else { continue };
                let v = self.number(v, &at)?;
                if initial.is_some() && (f.get)(&state).to_bits() != v.to_bits() {
                    let key: Vec<&str> = at.iter().copied().chain([f.name]).collect();
                    return Err(self.at(
                        &key,
                        format!("{v} disagrees with `initial` ({})", (f.get)(&state)),
                    ));
                }
                (f.set)(&mut state, v);
            }
        }
        scn.initial = state;
        if let Some(pd) = pd {
            let key = path("commands_pd");
            let commands = scn
                .commands
                .take()
                .ok_or_else(|| self.at(&key, "a stated PD without `commands`".into()))?;
            let with = (*commands)
                .clone()
                .with_pd(pd)
                .map_err(|e| self.at(&key, e))?;
            scn.commands = Some(std::sync::Arc::new(with));
        }
        Ok(())
    }

    /// An object keyed by a table's names, each a number.
    fn table<T>(
        &self,
        v: &Value,
        at: Path,
        fields: &[Field<T>],
        into: &mut T,
    ) -> Result<(), String> {
        for (k, v) in self.object(v, at)? {
            let key: Vec<&str> = at.iter().copied().chain([k.as_str()]).collect();
            let f = fields.iter().find(|f| f.name == k).ok_or_else(|| {
                let known: Vec<&str> = fields.iter().map(|f| f.name).collect();
                self.unknown(&key, &known)
            })?;
            (f.set)(into, self.number(v, &key)?);
        }
        Ok(())
    }

    fn realism(&self, v: &Value, at: Path, r: &mut Realism) -> Result<(), String> {
        let known = || -> Vec<&str> {
            REALISM_FIELDS
                .iter()
                .map(|f| f.name)
                .chain(["believe", "seed"])
                .collect()
        };
        for (k, v) in self.object(v, at)? {
            let key: Vec<&str> = at.iter().copied().chain([k.as_str()]).collect();
            let key = &key[..];
            match k.as_str() {
                "seed" => r.seed = self.integer(v, key)?,
                "believe" => {
                    r.believe = [Belief::Nominal; PARAM_FIELDS.len()];
                    for (name, b) in self.object(v, key)? {
                        let at: Vec<&str> = key.iter().copied().chain([name.as_str()]).collect();
                        let i = PARAM_FIELDS
                            .iter()
                            .position(|f| f.name == name)
                            .ok_or_else(|| {
                                let names: Vec<&str> =
                                    PARAM_FIELDS.iter().map(|f| f.name).collect();
                                self.unknown(&at, &names)
                            })?;
                        let b = self.object(b, &at)?;
                        if let Some(k) =
                            b.keys().find(|k| !["scale", "value"].contains(&k.as_str()))
                        {
                            let key: Vec<&str> = at.iter().copied().chain([k.as_str()]).collect();
                            return Err(self.unknown(&key, &["scale", "value"]));
                        }
                        r.believe[i] = match (b.len(), b.get("scale"), b.get("value")) {
                            (1, Some(k), None) => Belief::Scale(self.number(k, &at)?),
                            (1, None, Some(v)) => Belief::Value(self.number(v, &at)?),
                            _ => {
                                return Err(self.at(
                                    &at,
                                    "expected {\"scale\": FACTOR} or {\"value\": VALUE}".into(),
                                ))
                            }
                        };
                    }
                }
                NOISE => {
                    r.noise = if v.is_null() {
                        None
                    } else {
                        let mut spec = NoiseSpec {
                            sigma: [0.0; 6],
                            seed: r.noise.map_or(r.seed, |n| n.seed),
                        };
                        let o = self.object(v, key)?;
                        for (k, v) in o {
                            let at: Vec<&str> = key.iter().copied().chain([k.as_str()]).collect();
                            match k.as_str() {
                                "sigma" => spec.sigma = self.numbers(v, &at)?,
                                "seed" => spec.seed = self.integer(v, &at)?,
                                _ => return Err(self.unknown(&at, &["sigma", "seed"])),
                            }
                        }
                        if !o.contains_key("sigma") {
                            return Err(self.at(key, "missing `sigma`".into()));
                        }
                        Some(spec)
                    }
                }
                name => {
                    let f = REALISM_FIELDS
                        .iter()
                        .find(|f| f.name == name)
                        .ok_or_else(|| self.unknown(key, &known()))?;
                    match self.optional(v, key)? {
                        Some(x) => (f.set)(r, x),
                        None => {
                            r.clear(name);
                        }
                    }
                }
            }
        }
        Ok(())
    }

    fn solver(&self, v: &Value, at: Path, opts: &mut Options) -> Result<(), String> {
        const KNOWN: [&str; 6] = ["method", "rtol", "atol", "h_max", "h_min", "max_steps"];
        for (k, v) in self.object(v, at)? {
            let key: Vec<&str> = at.iter().copied().chain([k.as_str()]).collect();
            let key = &key[..];
            match k.as_str() {
                "method" => {
                    opts.scheme = v.as_str().and_then(Scheme::parse).ok_or_else(|| {
                        let names: Vec<&str> = Scheme::ALL.iter().map(|m| m.name()).collect();
                        self.at(
                            key,
                            format!("unknown solver {v} (known: {})", names.join(", ")),
                        )
                    })?
                }
                "rtol" => opts.rtol = self.number(v, key)?,
                "atol" => opts.atol = self.number(v, key)?,
                "h_max" => opts.h_max = self.number(v, key)?,
                "h_min" => opts.h_min = self.number(v, key)?,
                "max_steps" => {
                    opts.max_steps = if v.is_null() {
                        None
                    } else {
                        Some(self.integer(v, key)?)
                    }
                }
                _ => return Err(self.unknown(key, &KNOWN)),
            }
        }
        Ok(())
    }

    /// What [`perturbation`] wrote: the kind's serde form, t1 null for ∞.
    fn perturbation(&self, v: &Value, at: Path) -> Result<Perturbation, String> {
        let mut fields = self.object(v, at)?.clone();
        let kind = match fields.remove("kind") {
            Some(Value::String(k)) if KINDS.contains(&k.as_str()) => k,
            other => {
                let key: Vec<&str> = at.iter().copied().chain(["kind"]).collect();
                return Err(self.at(
                    &key,
                    format!(
                        "expected `kind` {}, got {}",
                        KINDS.join(", "),
                        other.map_or("nothing".to_owned(), |v| v.to_string())
                    ),
                ));
            }
        };
        if let Some(body) = fields.get("body") {
            if body.as_str().and_then(Body::parse).is_none() {
                let key: Vec<&str> = at.iter().copied().chain(["body"]).collect();
                let known: Vec<&str> = Body::ALL.iter().map(|b| b.as_str()).collect();
                return Err(self.at(
                    &key,
                    format!("unknown body {body} (known: {})", known.join(", ")),
                ));
            }
        }
        let open = fields.get("t1").is_some_and(Value::is_null);
        if open {
            fields.insert("t1".into(), json!(0.0));
        }
        let given: Vec<String> = fields.keys().cloned().collect();
        let mut p: Perturbation = serde_json::from_value(json!({ kind.as_str(): fields }))
            .map_err(|e| self.at(at, format!("{kind}: {e}")))?;
        // serde ignores keys a kind does not have: refuse them.
        if let Value::Object(o) = perturbation(&p) {
            if let Some(extra) = given.iter().find(|k| !o.contains_key(*k)) {
                let key: Vec<&str> = at.iter().copied().chain([extra.as_str()]).collect();
                let known: Vec<&str> = o.keys().map(String::as_str).collect();
                return Err(self.unknown(&key, &known));
            }
        }
        if open {
            match &mut p {
                Perturbation::Drag { t1, .. } | Perturbation::Hold { t1, .. } => {
                    *t1 = f64::INFINITY
                }
                Perturbation::Push { .. } => unreachable!("a push has no t1"),
            }
        }
        Ok(p)
    }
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
        assert_eq!((opt(Some(1.5)), opt(None)), (json!(1.5), Value::Null));
        assert_eq!(opt(Some(f64::INFINITY)), Value::Null);
        let o = crate::sim::Outcome {
            metrics: Some(crate::sim::Metrics::new(0.01)),
            n_maneuvers: 3,
            t_energy: None,
            e2_target: f64::NAN,
            end: None,
            error: None,
        };
        let m = metrics(&o);
        assert_eq!(m["t_lqr"], Value::Null);
        assert_eq!(m["max_E2"], Value::Null, "−∞ before any sample");
        assert_eq!(m["n_maneuvers"], json!(3), "a count is written whole");
        assert_eq!(m["stable_since"], Value::Null, "t_stab under its JSON key");
        assert!(m.get("t_stab").is_none());
    }

    /// E2T is "computed", "printed" or a number: a number in a string, or
    /// another type, is refused with what it may be.
    #[test]
    fn e2t_is_a_name_or_a_number() {
        let read = |v: &str| read_scenario(&format!("{{\"E2T\": {v}}}"));
        assert_eq!(
            read("0.7").unwrap().gains.e2_target,
            EnergyTarget::Custom(0.7)
        );
        assert_eq!(
            read("\"printed\"").unwrap().gains.e2_target,
            EnergyTarget::parse("printed").unwrap()
        );
        for bad in ["\"0.7\"", "true"] {
            let e = read(bad).unwrap_err();
            assert!(
                e.contains("expected \"computed\", \"printed\" or a number (J)"),
                "{bad}: {e}"
            );
        }
    }

    /// Recorded inputs and their PD survive a scenario's round trip.
    #[test]
    fn commands_and_their_pd_round_trip() {
        use crate::control::recorded::Commands;
        let mut s = Scenario::default();
        let rows = vec![[0.0, 1.0, -0.5], [0.25, 2.0, 0.125]];
        let c = Commands::new(rows).unwrap().with_pd([10.0, 2.0]).unwrap();
        s.commands = Some(std::sync::Arc::new(c));
        let text = serde_json::to_string(&Value::Object(scenario(&s))).unwrap();
        let back = read_scenario(&text).unwrap();
        assert_eq!(back.commands, s.commands);
    }

    /// A JSON value of up to `depth` levels whose strings and keys hold
    /// what a scanner could trip on: quotes, escapes, brackets, commas and
    /// colons.
    fn random_value(rng: &mut impl rand_chacha::rand_core::RngCore, depth: u32) -> Value {
        const WORDS: [&str; 8] = ["a", "b\\\"c", "{x}", "[1,2]", "k: v", "\\", "é ,", ""];
        let word = |rng: &mut dyn rand_chacha::rand_core::RngCore| {
            WORDS[rng.next_u32() as usize % WORDS.len()].to_string()
                + &(rng.next_u32() % 9).to_string()
        };
        match rng.next_u32() % if depth == 0 { 3 } else { 5 } {
            0 => json!(rng.next_u32() % 1000),
            1 => Value::String(word(rng)),
            2 => Value::Null,
            3 => Value::Array(
                (0..rng.next_u32() % 4)
                    .map(|_| random_value(rng, depth - 1))
                    .collect(),
            ),
            _ => Value::Object(
                (0..rng.next_u32() % 4)
                    .map(|_| (word(rng), random_value(rng, depth - 1)))
                    .collect(),
            ),
        }
    }

    /// Every path to a member of `v`, with the member.
    fn paths(v: &Value, prefix: &[String], out: &mut Vec<(Vec<String>, Value)>) {
        let mut visit = |seg: String, m: &Value| {
            let mut path = prefix.to_vec();
            path.push(seg);
            out.push((path.clone(), m.clone()));
            paths(m, &path, out);
        };
        match v {
            Value::Array(a) => a
                .iter()
                .enumerate()
                .for_each(|(i, m)| visit(i.to_string(), m)),
            Value::Object(o) => o.iter().for_each(|(k, m)| visit(k.clone(), m)),
            _ => {}
        }
    }

    /// `locate` finds every member of random documents, compact, pretty
    /// and spaced: at a key, the text there is that key (as JSON); at an array
    /// index, the text there parses as that element. A path that leaves
    /// the document stops at the deepest member found.
    #[test]
    fn locate_finds_every_member_of_a_document() {
        use rand_chacha::rand_core::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(41);
        let mut checked = 0;
        for _ in 0..200 {
            let doc = Value::Object(
                (0..3)
                    .map(|i| (format!("k{i}"), random_value(&mut rng, 3)))
                    .collect(),
            );
            let mut all = Vec::new();
            paths(&doc, &[], &mut all);
            // Compact, pretty, and with space before and after each colon.
            let compact = serde_json::to_string(&doc).unwrap();
            let spaced = compact.replace("\":", "\" :  ");
            assert_eq!(serde_json::from_str::<Value>(&spaced).unwrap(), doc);
            for text in [compact, serde_json::to_string_pretty(&doc).unwrap(), spaced] {
                for (path, member) in &all {
                    let segs: Vec<&str> = path.iter().map(String::as_str).collect();
                    let at = locate(&text, &segs);
                    let seg = segs.last().unwrap();
                    let parent = &all.iter().find(|(p, _)| p[..] == path[..path.len() - 1]);
                    let in_array = match parent {
                        Some((_, v)) => v.is_array(),
                        None => false,
                    };
                    if in_array {
                        let mut read =
                            serde_json::Deserializer::from_str(&text[at..]).into_iter::<Value>();
                        assert_eq!(read.next().unwrap().unwrap(), *member, "{path:?} in {text}");
                    } else {
                        let key = serde_json::to_string(seg).unwrap();
                        assert!(text[at..].starts_with(&key), "{path:?} at {at} in {text}");
                    }
                    let mut beyond = segs.clone();
                    beyond.push("no such key");
                    assert_eq!(locate(&text, &beyond), at, "{path:?} in {text}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 2000, "{checked}");
    }
}
