//! A scenario as a URL fragment, `#v1&strategy=swing-up&m0=1.1&…`, so a
//! link restores it (the app's Copy link; `dipc simulate --scenario` reads
//! a file holding one). Every value is written with Rust's shortest
//! round-trip float format, so decode(encode(s)) == s exactly. Decoding
//! never fails: a bad key or value keeps that field's default, a wrong
//! version or an invalid combination falls back to the defaults, and each
//! case is reported in the returned messages.
//!
//! A link carries the method, every parameter and gain, E2T, the initial
//! state, every realism knob, the perturbations (one item per
//! perturbation, in list order: `push=tip2:2:0.05`, `drag=tip2:1:inf:0.3:0.4`,
//! `hold=tip2:3:8`, spelled as the CLI's flags) and the playback speed. It
//! does not carry the horizon, the solver options, the peak grid or the
//! constant open-loop inputs: those keep the defaults' values.

use std::ops::RangeInclusive;

use crate::control::{
    Belief, ControllerKind, EnergyTarget, Gains, NoiseSpec, Realism, REALISM_FIELDS,
};
use crate::model::{Params, STATE_FIELDS};

use super::perturb::KINDS;
use super::{Perturbation, Scenario};

/// Noise of σ on positions and angles, ten times it on velocities: the
/// one-knob form a link writes.
pub use crate::control::noise_of as noise;

/// Playback speeds (simulated seconds per wall-clock second) a link may
/// carry; the app's slider uses the same range.
pub const SPEED_RANGE: RangeInclusive<f64> = 0.05..=4.0;
/// The playback speed of [`Shared::default`] (the app's start-up speed).
pub const DEFAULT_SPEED: f64 = 0.5;

/// Rows of the parameter table the mismatch factors scale: m0, m1, m2.
const MASSES: std::ops::Range<usize> = 0..3;

/// The one-knob σ of `n` (its position σ).
pub fn noise_sigma(n: &NoiseSpec) -> f64 {
    n.sigma[0]
}

/// The believed masses as factors of the plant's (1 where unchanged), or
/// `None` when the controller believes the plant.
pub fn mass_factors(r: &Realism) -> Option<[f64; 3]> {
    r.mismatched().then(|| {
        std::array::from_fn(|i| match r.believe[MASSES.start + i] {
            Belief::Scale(f) => f,
            _ => 1.0,
        })
    })
}

/// Sets (or, with `None`, clears) the believed masses as factors.
pub fn set_mass_factors(r: &mut Realism, factors: Option<[f64; 3]>) {
    r.believe = [Belief::Nominal; crate::model::PARAM_FIELDS.len()];
    if let Some(f) = factors {
        for (b, f) in r.believe[MASSES].iter_mut().zip(f) {
            *b = Belief::Scale(f);
        }
    }
}

/// The format's version, the fragment's first item.
pub const VERSION: &str = "v1";

/// Realism rows v1 wrote in its own way (`rail`, `noise=SIGMA,SEED`).
const V1_REALISM: [&str; 4] = ["u1_max", "u2_max", "rail_half", "noise"];

/// The initial state's keys as v1 spells them (the sweep's names, in
/// [`STATE_FIELDS`], are also read).
const STATE: [&str; 6] = ["x0", "xd0", "th1_0", "th1d0", "th2_0", "th2d0"];

/// A scenario plus the playback speed: what a link carries.
#[derive(Clone, Debug, PartialEq)]
pub struct Shared {
    /// The scenario (see the module's documentation for what a link keeps).
    pub scenario: Scenario,
    /// The app's playback speed, in [`SPEED_RANGE`].
    pub speed: f64,
}

/// `#v1&…` for `s`.
pub fn encode(s: &Shared) -> String {
    let scn = &s.scenario;
    let mut out = vec![VERSION.to_owned()];
    let mut put = |k: &str, v: String| out.push(format!("{k}={v}"));
    put("strategy", scn.controller.as_str().to_owned());
    for name in Params::NAMES {
        put(
            name,
            scn.params.get(name).expect("NAMES are known").to_string(),
        );
    }
    for name in Gains::NAMES {
        put(
            name,
            scn.gains.get(name).expect("NAMES are known").to_string(),
        );
    }
    put("e2t", scn.gains.e2_target.spelling());
    for (k, v) in STATE.iter().zip(scn.initial.to_array()) {
        put(k, v.to_string());
    }
    let r = &scn.realism;
    let opt = |v: Option<f64>| v.map_or("off".to_owned(), |v| v.to_string());
    put("u1_max", opt(r.u1_max));
    put("u2_max", opt(r.u2_max));
    put("rail", opt(r.rail_half));
    let num = |v: f64| (!v.is_nan()).then_some(v);
    put(
        "noise",
        r.noise
            .map_or("off".into(), |n| format!("{},{}", noise_sigma(&n), n.seed)),
    );
    put(
        "believe",
        mass_factors(r).map_or("off".into(), |[a, b, c]| format!("{a},{b},{c}")),
    );
    // Knobs added since v1 began, by their table names (NaN: off).
    for f in REALISM_FIELDS
        .iter()
        .filter(|f| !V1_REALISM.contains(&f.name))
    {
        put(f.name, opt(num((f.get)(r))));
    }
    put("seed", r.seed.to_string());
    for p in &scn.perturbations {
        let shown = p.to_string();
        let (kind, value) = shown.split_once(' ').expect("`KIND VALUE`");
        put(kind, value.to_owned());
    }
    put("speed", s.speed.to_string());
    format!("#{}", out.join("&"))
}

fn number(v: &str) -> Result<f64, String> {
    v.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| format!("`{v}` is not a finite number"))
}

fn optional(v: &str) -> Result<Option<f64>, String> {
    if v == "off" {
        Ok(None)
    } else {
        number(v).map(Some)
    }
}

/// Applies one `key=value` to `s`.
fn apply(s: &mut Shared, key: &str, v: &str) -> Result<(), String> {
    let scn = &mut s.scenario;
    let legacy = STATE.iter().position(|k| *k == key);
    let state = legacy
        .map(|i| &STATE_FIELDS[i])
        .or_else(|| STATE_FIELDS.iter().find(|f| f.name == key));
    if let Some(f) = state {
        (f.set)(&mut scn.initial, number(v)?);
        return Ok(());
    }
    if Params::NAMES.contains(&key) {
        return scn.params.set(key, number(v)?).map_err(|e| e.to_string());
    }
    if Gains::NAMES.contains(&key) {
        return scn.gains.set(key, number(v)?).map_err(|e| e.to_string());
    }
    let r = &mut scn.realism;
    if let Some(f) = REALISM_FIELDS.iter().find(|f| f.name == key) {
        if !V1_REALISM.contains(&key) {
            match optional(v)? {
                Some(x) => (f.set)(r, x),
                None => {
                    r.clear(key);
                }
            }
            return Ok(());
        }
    }
    match key {
        "seed" => {
            r.seed = v
                .parse::<u64>()
                .map_err(|_| format!("`{v}` is not a seed"))?
        }
        "strategy" => {
            scn.controller = ControllerKind::ALL
                .into_iter()
                .find(|st| st.as_str() == v)
                .ok_or_else(|| format!("unknown method `{v}`"))?;
        }
        "e2t" => scn.gains.e2_target = EnergyTarget::parse(v)?,
        "u1_max" => r.u1_max = optional(v)?,
        "u2_max" => r.u2_max = optional(v)?,
        "rail" => r.rail_half = optional(v)?,
        "noise" => {
            r.noise = match v.split_once(',') {
                _ if v == "off" => None,
                Some((sigma, seed)) => Some(noise(
                    number(sigma)?,
                    seed.parse::<u64>()
                        .map_err(|_| format!("`{seed}` is not a seed"))?,
                )),
                None => return Err("expected SIGMA,SEED or off".into()),
            }
        }
        "believe" => {
            let factors = if v == "off" {
                None
            } else {
                let f: Vec<f64> = v.split(',').map(number).collect::<Result<_, _>>()?;
                Some(
                    f.try_into()
                        .map_err(|_| "expected three factors".to_owned())?,
                )
            };
            set_mass_factors(r, factors);
        }
        "speed" => {
            let x = number(v)?;
            if !SPEED_RANGE.contains(&x) {
                return Err(format!("speed must lie in 0.05…4, got {x}"));
            }
            s.speed = x;
        }
        kind if KINDS.contains(&kind) => {
            // The flag's own words, without its `--KIND VALUE: ` prefix.
            let p = Perturbation::parse(kind, v).map_err(|e| {
                let prefix = format!("--{kind} {v}: ");
                e.strip_prefix(&prefix).map_or(e.clone(), str::to_owned)
            })?;
            scn.perturbations.push(p);
        }
        _ => return Err("unknown key".into()),
    }
    Ok(())
}

/// The scenario in `fragment` (with or without the leading `#`), starting
/// from `defaults`, and a message for everything that could not be used.
pub fn decode(fragment: &str, defaults: Shared) -> (Shared, Vec<String>) {
    let body = fragment.strip_prefix('#').unwrap_or(fragment);
    if body.is_empty() {
        return (defaults, Vec::new());
    }
    let mut items = body.split('&');
    let version = items.next().unwrap_or_default();
    if version != VERSION {
        let shown: String = version.chars().take(20).collect();
        return (
            defaults,
            vec![format!(
                "link format `{shown}` is not {VERSION}: defaults loaded"
            )],
        );
    }
    let mut out = defaults.clone();
    // A link holds all its perturbations (none: none).
    out.scenario.perturbations.clear();
    let mut messages = Vec::new();
    for item in items.filter(|i| !i.is_empty()) {
        let shown: String = item.chars().take(40).collect();
        let Some((key, value)) = item.split_once('=') else {
            messages.push(format!("link item `{shown}`: expected KEY=VALUE, ignored"));
            continue;
        };
        if let Err(e) = apply(&mut out, key, value) {
            messages.push(format!("link item `{shown}`: {e}, ignored"));
        }
    }
    if let Err(e) = out.scenario.supervisor() {
        messages.push(format!(
            "the linked scenario is invalid ({e}): defaults loaded"
        ));
        out = defaults;
    }
    (out, messages)
}

/// The paper's scenario at [`DEFAULT_SPEED`].
impl Default for Shared {
    fn default() -> Self {
        Self {
            scenario: Scenario::default(),
            speed: DEFAULT_SPEED,
        }
    }
}

/// The share link in `text`: a line starting `#v1&`, or a URL (or any
/// line) containing `#v1&`, from its `#` to the end of the line.
pub fn find_link(text: &str) -> Option<&str> {
    let marker = format!("#{VERSION}&");
    text.lines()
        .find_map(|l| l.find(&marker).map(|i| l[i..].trim_end()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_knob_forms_read_back() {
        let n = noise(2e-3, 9);
        assert_eq!((noise_sigma(&n), n.sigma[3], n.seed), (2e-3, 2e-2, 9));
        let mut r = Realism::default();
        assert_eq!(mass_factors(&r), None);
        set_mass_factors(&mut r, Some([1.0, 0.5, 2.0]));
        assert_eq!(mass_factors(&r), Some([1.0, 0.5, 2.0]));
        let p = r.believed(&crate::model::Params::paper());
        assert_eq!((p.m1, p.m2), (0.1, 0.2));
        set_mass_factors(&mut r, None);
        assert!(!r.mismatched());
    }

    #[test]
    fn links_are_found_in_a_file() {
        let link = "#v1&strategy=swing-up";
        assert_eq!(find_link(&format!("{link}\n")), Some(link));
        let url = format!("see http://127.0.0.1:8080/?speed=1{link}  \n");
        assert_eq!(find_link(&url), Some(link));
        assert_eq!(find_link("#v2&x=1\n{}"), None);
    }
}
