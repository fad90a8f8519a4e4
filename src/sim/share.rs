//! A scenario as a URL fragment, `#v1&strategy=swing-up&m0=1.1&…`, so a
//! link restores it (the app's Copy link; `dipc simulate --scenario` reads
//! a file holding one). Every value is written with Rust's shortest
//! round-trip float format, so decode(encode(s)) == s exactly. Decoding
//! never fails: a bad key or value keeps that field's default, a wrong
//! version or an invalid combination falls back to the defaults, and each
//! case is reported in the returned messages.
//!
//! A link carries the method, every parameter and gain, E2T, the initial
//! state, every realism knob, the believed model (`believe=F0,F1,F2`, the
//! masses' factors; `believed=c0:1,b0:2,l1:x1.1` when more is believed
//! otherwise: values, `x` factors), the perturbations (one item per
//! perturbation, in list order: `push=tip2:2:0.05`, `drag=tip2:1:inf:0.3:0.4`,
//! `hold=tip2:3:8`, spelled as the CLI's flags), the playback speed, and
//! what the run needs besides: the horizon (`t_end`: the app writes the
//! simulated time on screen), the solver (`solver=dopri5`, `rtol`, `atol`,
//! `h_max`, `h_min`, `max_steps`), the peak grid (`peak_dt`) and the
//! constant open-loop inputs (`inputs=U1,U2`). Links written before those
//! items existed keep the defaults' values for them.
//!
//! For the app's screen it also carries lesson mode (`lesson=on`), the
//! ghost run (`ghost=on`, then `ghost.KEY=VALUE` for each method, parameter
//! or gain where the ghost differs from the live run, and its own
//! perturbations as `ghost.push=…`; its start and realism are the live
//! run's) and every "Continue from here" since t = 0 (`continue=T` or
//! `continue=T:k1=2:alpha=0.3`, the gains changed there): the run is the
//! link's scenario with its gains until the first `continue`, then each
//! entry's from its instant, so the link replays what was on screen.
//! Links without these items read as before: no ghost, no lesson, one run.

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
/// `None` when the controller believes the plant's masses (whatever else
/// it believes otherwise: the `believed` item carries that).
pub fn mass_factors(r: &Realism) -> Option<[f64; 3]> {
    r.believe[MASSES]
        .iter()
        .any(|b| *b != Belief::Nominal)
        .then(|| {
            std::array::from_fn(|i| match r.believe[MASSES.start + i] {
                Belief::Scale(f) => f,
                _ => 1.0,
            })
        })
}

/// The `believed` item: every row the controller believes otherwise than
/// the plant, `name:F` for a value and `name:xF` for a factor, when the
/// mass factors of `believe` cannot say it (a believed friction, a
/// length); `off` when they can.
fn believed_item(r: &Realism) -> String {
    let says = |i: usize, b: &Belief| {
        *b == Belief::Nominal || (MASSES.contains(&i) && matches!(b, Belief::Scale(_)))
    };
    if r.believe.iter().enumerate().all(|(i, b)| says(i, b)) {
        return "off".into();
    }
    let rows = crate::model::PARAM_FIELDS.iter().zip(&r.believe);
    rows.filter_map(|(f, b)| match b {
        Belief::Nominal => None,
        Belief::Scale(k) => Some(format!("{}:x{k}", f.name)),
        Belief::Value(v) => Some(format!("{}:{v}", f.name)),
    })
    .collect::<Vec<_>>()
    .join(",")
}

/// Reads a `believed` item: the whole believed model (rows not named are
/// the plant's).
fn set_believed(r: &mut Realism, v: &str) -> Result<(), String> {
    if v == "off" {
        return Ok(());
    }
    let mut believe = [Belief::Nominal; crate::model::PARAM_FIELDS.len()];
    for row in v.split(',') {
        let (name, b) = row
            .split_once(':')
            .ok_or_else(|| format!("expected NAME:VALUE or NAME:xFACTOR, got `{row}`"))?;
        let i = crate::model::PARAM_FIELDS
            .iter()
            .position(|f| f.name == name)
            .ok_or_else(|| format!("`{name}` is not a parameter"))?;
        believe[i] = match b.strip_prefix('x') {
            Some(k) => Belief::Scale(number(k)?),
            None => Belief::Value(number(b)?),
        };
    }
    r.believe = believe;
    Ok(())
}

/// Sets (or, with `None`, clears) the believed masses as factors; the
/// rest of the believed model (a friction, a length) stays as it is.
pub fn set_mass_factors(r: &mut Realism, factors: Option<[f64; 3]>) {
    let masses = &mut r.believe[MASSES];
    match factors {
        None => masses.fill(Belief::Nominal),
        Some(f) => {
            for (b, f) in masses.iter_mut().zip(f) {
                *b = Belief::Scale(f);
            }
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

/// A scenario plus the app's screen around it: what a link carries.
#[derive(Clone, Debug, PartialEq)]
pub struct Shared {
    /// The scenario (see the module's documentation for what a link
    /// keeps), with the gains it starts with.
    pub scenario: Scenario,
    /// The app's playback speed, in [`SPEED_RANGE`].
    pub speed: f64,
    /// The ghost run's scenario (None: no ghost); it starts from the
    /// scenario's initial state with its realism.
    pub ghost: Option<Scenario>,
    /// Each "Continue from here", in time order.
    pub resumes: Vec<Resume>,
    /// The app's lesson mode.
    pub lesson: bool,
}

/// "Continue from here" at `t`: the run (and the ghost) goes on from the
/// instant `t` with `gains`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resume {
    /// The instant (s).
    pub t: f64,
    /// The gains from `t` on.
    pub gains: Gains,
}

/// The ghost's keys are the live run's with this prefix.
const GHOST: &str = "ghost.";

/// Every gain by its key, E2T as `e2t`.
fn gain_items(g: &Gains) -> Vec<(&'static str, String)> {
    let mut out: Vec<_> = Gains::NAMES
        .iter()
        .map(|&n| (n, g.get(n).expect("NAMES are known").to_string()))
        .collect();
    out.push(("e2t", g.e2_target.spelling()));
    out
}

/// What a ghost may differ in: the method, the parameters and the gains.
fn ghost_items(scn: &Scenario) -> Vec<(&'static str, String)> {
    let mut out = vec![("strategy", scn.controller.as_str().to_owned())];
    out.extend(
        Params::NAMES
            .iter()
            .map(|&n| (n, scn.params.get(n).expect("NAMES are known").to_string())),
    );
    out.extend(gain_items(&scn.gains));
    out
}

/// Whether the ghost may set `key` (see [`ghost_items`]).
fn ghost_key(key: &str) -> bool {
    ["strategy", "e2t"].contains(&key)
        || Params::NAMES.contains(&key)
        || Gains::NAMES.contains(&key)
        || KINDS.contains(&key)
}

/// `KIND=VALUE` of each perturbation, `prefix` before the kind.
fn perturbation_items(list: &[Perturbation], prefix: &str) -> Vec<String> {
    list.iter()
        .map(|p| {
            let shown = p.to_string();
            let (kind, value) = shown.split_once(' ').expect("`KIND VALUE`");
            format!("{prefix}{kind}={value}")
        })
        .collect()
}

/// `#v1&…` for `s`.
pub fn encode(s: &Shared) -> String {
    let scn = &s.scenario;
    let mut out = vec![VERSION.to_owned()];
    let mut put = |k: &str, v: String| out.push(format!("{k}={v}"));
    let mine = ghost_items(scn);
    for (k, v) in &mine {
        put(k, v.clone());
    }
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
    put("believed", believed_item(r));
    // Knobs added since v1 began, by their table names (NaN: off).
    for f in REALISM_FIELDS
        .iter()
        .filter(|f| !V1_REALISM.contains(&f.name))
    {
        put(f.name, opt(num((f.get)(r))));
    }
    put("seed", r.seed.to_string());
    put("t_end", scn.t_end.to_string());
    let o = &scn.solver;
    put("solver", o.scheme.name().to_owned());
    put("rtol", o.rtol.to_string());
    put("atol", o.atol.to_string());
    put("h_max", o.h_max.to_string());
    put("h_min", o.h_min.to_string());
    put(
        "max_steps",
        o.max_steps.map_or("off".into(), |n| n.to_string()),
    );
    put("peak_dt", scn.peak_dt.to_string());
    put("inputs", format!("{},{}", scn.inputs[0], scn.inputs[1]));
    out.extend(perturbation_items(&scn.perturbations, ""));
    out.push(format!("speed={}", s.speed));
    out.push(format!("lesson={}", if s.lesson { "on" } else { "off" }));
    match &s.ghost {
        None => out.push("ghost=off".into()),
        Some(g) => {
            out.push("ghost=on".into());
            for ((k, v), (_, own)) in ghost_items(g).into_iter().zip(&mine) {
                if v != *own {
                    out.push(format!("{GHOST}{k}={v}"));
                }
            }
            out.extend(perturbation_items(&g.perturbations, GHOST));
        }
    }
    let mut before = gain_items(&scn.gains);
    for r in &s.resumes {
        let now = gain_items(&r.gains);
        let mut item = format!("continue={}", r.t);
        for ((k, v), (_, was)) in now.iter().zip(&before) {
            if v != was {
                item += &format!(":{k}={v}");
            }
        }
        out.push(item);
        before = now;
    }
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

fn on_off(v: &str) -> Result<bool, String> {
    match v {
        "on" => Ok(true),
        "off" => Ok(false),
        _ => Err(format!("`{v}`: expected on or off")),
    }
}

/// Applies one `ghost.KEY=value` to the ghost's scenario.
fn apply_ghost(ghost: &mut Scenario, key: &str, v: &str) -> Result<(), String> {
    if !ghost_key(key) {
        return Err("not a ghost's setting".into());
    }
    let mut s = Shared {
        scenario: std::mem::take(ghost),
        ..Shared::default()
    };
    let done = apply(&mut s, key, v);
    *ghost = s.scenario;
    done
}

/// `T[:NAME=VALUE]…` of a `continue` item: the gains after `before`'s
/// changed from `T` on.
fn resume(v: &str, before: &Gains) -> Result<Resume, String> {
    let mut parts = v.split(':');
    let t = number(parts.next().unwrap_or_default())?;
    if t < 0.0 {
        return Err(format!("the instant {t} is before the start"));
    }
    let mut gains = *before;
    for change in parts {
        let (name, value) = change
            .split_once('=')
            .ok_or_else(|| format!("`{change}`: expected GAIN=VALUE"))?;
        if name == "e2t" {
            gains.e2_target = EnergyTarget::parse(value)?;
        } else if Gains::NAMES.contains(&name) {
            gains.set(name, number(value)?).map_err(|e| e.to_string())?;
        } else {
            return Err(format!("`{name}` is not a gain"));
        }
    }
    Ok(Resume { t, gains })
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
        "believed" => set_believed(r, v)?,
        "t_end" => scn.t_end = number(v)?,
        "peak_dt" => scn.peak_dt = number(v)?,
        "solver" => {
            scn.solver.scheme = crate::solver::Scheme::parse(v)
                .ok_or_else(|| format!("unknown solver `{v}` (dopri5 or dop853)"))?
        }
        "rtol" => scn.solver.rtol = number(v)?,
        "atol" => scn.solver.atol = number(v)?,
        "h_max" => scn.solver.h_max = number(v)?,
        "h_min" => scn.solver.h_min = number(v)?,
        "max_steps" => {
            scn.solver.max_steps = match v {
                "off" => None,
                _ => Some(
                    v.parse::<u64>()
                        .map_err(|_| format!("`{v}` is not a step count"))?,
                ),
            }
        }
        "inputs" => {
            let (u1, u2) = v
                .split_once(',')
                .ok_or_else(|| "expected U1,U2".to_owned())?;
            scn.inputs = [number(u1)?, number(u2)?];
        }
        "lesson" => s.lesson = on_off(v)?,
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
    // A link holds all its perturbations and resumes (none: none).
    out.scenario.perturbations.clear();
    out.resumes.clear();
    let mut messages = Vec::new();
    let shown = |item: &str| item.chars().take(40).collect::<String>();
    // The ghost's and the resumes' items build on the live run's, read first.
    let (mut ghost_on, mut later) = (None, Vec::new());
    for item in items.filter(|i| !i.is_empty()) {
        let Some((key, value)) = item.split_once('=') else {
            let item = shown(item);
            messages.push(format!("link item `{item}`: expected KEY=VALUE, ignored"));
            continue;
        };
        let done = match key {
            "ghost" => on_off(value).map(|on| ghost_on = Some(on)),
            k if k == "continue" || k.starts_with(GHOST) => {
                later.push(item);
                Ok(())
            }
            _ => apply(&mut out, key, value),
        };
        if let Err(e) = done {
            let item = shown(item);
            messages.push(format!("link item `{item}`: {e}, ignored"));
        }
    }
    if let Some(on) = ghost_on {
        out.ghost = on.then(|| Scenario {
            perturbations: Vec::new(),
            ..out.scenario.clone()
        });
    }
    let mut gains = out.scenario.gains;
    for item in later {
        let (key, value) = item.split_once('=').expect("split above");
        let done = match (key.strip_prefix(GHOST), out.ghost.as_mut()) {
            (Some(_), None) => Err("the link's ghost is off".into()),
            (Some(k), Some(g)) => apply_ghost(g, k, value),
            (None, _) => resume(value, &gains).and_then(|r| {
                let after = out.resumes.last().map_or(0.0, |p| p.t);
                let scn = Scenario {
                    gains: r.gains,
                    ..out.scenario.clone()
                };
                if r.t < after {
                    Err(format!("{} s is before the previous continue", r.t))
                } else if let Err(e) = scn.check() {
                    Err(format!("invalid gains ({e})"))
                } else {
                    gains = r.gains;
                    out.resumes.push(r);
                    Ok(())
                }
            }),
        };
        if let Err(e) = done {
            let item = shown(item);
            messages.push(format!("link item `{item}`: {e}, ignored"));
        }
    }
    if let Err(e) = out.scenario.check() {
        messages.push(format!(
            "the linked scenario is invalid ({e}): defaults loaded"
        ));
        return (defaults, messages);
    }
    if let Some(Err(e)) = out.ghost.as_ref().map(Scenario::check) {
        messages.push(format!("the linked ghost is invalid ({e}): no ghost"));
        out.ghost = None;
    }
    (out, messages)
}

/// The paper's scenario at [`DEFAULT_SPEED`], no ghost, no lesson.
impl Default for Shared {
    fn default() -> Self {
        Self {
            scenario: Scenario::default(),
            speed: DEFAULT_SPEED,
            ghost: None,
            resumes: Vec::new(),
            lesson: false,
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

    /// The `believed` item says what the mass factors cannot: off for
    /// nominal rows and mass factors; a factor on another row, or a value
    /// on a mass, by name.
    #[test]
    fn the_believed_item_says_what_the_mass_factors_cannot() {
        let mut r = Realism::default();
        assert_eq!(believed_item(&r), "off");
        r.believe[0] = Belief::Scale(2.0);
        assert_eq!(believed_item(&r), "off", "a mass factor");
        let l1 = crate::model::PARAM_FIELDS
            .iter()
            .position(|f| f.name == "l1")
            .unwrap();
        assert!(!MASSES.contains(&l1));
        r.believe[l1] = Belief::Scale(1.1);
        assert_eq!(believed_item(&r), "m0:x2,l1:x1.1");
        let mut v = Realism::default();
        v.believe[1] = Belief::Value(0.3);
        assert_eq!(
            believed_item(&v),
            format!("{}:0.3", crate::model::PARAM_FIELDS[1].name)
        );
    }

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

    /// The app's mass factors leave the rest of the belief alone: on the
    /// rig preset (believed friction, the plant's masses) they read as
    /// off, and setting or clearing them keeps the friction.
    #[test]
    fn the_mass_factors_keep_a_believed_friction() {
        let mut r = crate::sim::Preset::Rig.scenario().realism;
        let friction = r.believe;
        assert_eq!(mass_factors(&r), None);
        set_mass_factors(&mut r, Some([1.0, 1.0, 1.2]));
        let p = r.believed(&crate::model::Params::paper());
        assert_eq!((p.m2, p.c0, p.b0), (0.1 * 1.2, 1.0, 2.0));
        set_mass_factors(&mut r, None);
        assert_eq!(r.believe, friction);
    }

    /// A `continue` at the start itself is one; before it, refused.
    #[test]
    fn a_continue_may_be_at_the_start_not_before_it() {
        let g = Gains::default();
        let r = resume("0:k1=2.5", &g).unwrap();
        assert_eq!((r.t, r.gains.k1), (0.0, 2.5));
        assert_ne!(g.k1, 2.5);
        let e = resume("-0.001", &g).unwrap_err();
        assert_eq!(e, "the instant -0.001 is before the start");
    }

    /// A key that is no setting and no perturbation is refused as unknown,
    /// not read as a perturbation.
    #[test]
    fn an_unknown_key_is_refused_as_one() {
        let mut s = Shared::default();
        assert_eq!(
            apply(&mut s, "nudge", "tip2:2:0.05"),
            Err("unknown key".into())
        );
        assert!(apply(&mut s, "push", "tip2:2:0.05").is_ok());
        assert_eq!(s.scenario.perturbations.len(), 1);
    }

    /// The ghost is the live run without its perturbations; continues are
    /// checked with their own gains and may share an instant.
    #[test]
    fn the_ghost_has_no_pushes_and_continues_are_checked_with_their_gains() {
        let (s, messages) = decode(
            "#v1&push=tip2:2:0.05&ghost=on&continue=1:k1=2.5&continue=1:alpha=0.3&continue=2:k1=-1",
            Shared::default(),
        );
        assert_eq!(s.scenario.perturbations.len(), 1);
        assert!(s.ghost.as_ref().unwrap().perturbations.is_empty());
        let at: Vec<f64> = s.resumes.iter().map(|r| r.t).collect();
        assert_eq!(at, [1.0, 1.0], "{messages:?}");
        assert_eq!(messages.len(), 1, "{messages:?}");
        assert!(
            messages[0].starts_with("link item `continue=2:k1=-1`: invalid gains"),
            "{messages:?}"
        );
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
