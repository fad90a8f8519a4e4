//! How flag values are read: the core's lists (presets, controllers,
//! solvers, objectives) as possible values with their help, and the
//! NAME=VALUE, state and ladder forms. Errors say what was expected.

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};

use dipc::control::{ControllerKind, EnergyTarget, Gains};
use dipc::model::{Field, Params, State};
use dipc::sim::{Perturbation, Preset};
use dipc::solver::Scheme;
use dipc::study::robustness::Criterion;
use dipc::study::tune::Objective;

/// `name — help (unit)` for every row of a table, one per line.
pub fn table_help<T>(title: &str, fields: &[Field<T>]) -> String {
    let rows: Vec<String> = fields
        .iter()
        .map(|f| {
            let unit = if f.unit.is_empty() {
                String::new()
            } else {
                format!(" ({})", f.unit)
            };
            format!("  {:<15} {}{unit}, default {}", f.name, f.help, f.default)
        })
        .collect();
    format!("{title}:\n{}", rows.join("\n"))
}

/// `--preset`: the core's presets, by name.
pub fn preset() -> impl TypedValueParser<Value = Preset> {
    PossibleValuesParser::new(Preset::ALL.map(|p| PossibleValue::new(p.name()).help(p.help())))
        .map(|s| Preset::parse(&s).expect("a listed preset"))
}

/// `--controller`: the open loops and the swing-up controllers, by id.
pub fn controller() -> impl TypedValueParser<Value = ControllerKind> {
    let values = ControllerKind::OPEN_LOOP
        .into_iter()
        .chain(ControllerKind::ALL)
        .map(|m| PossibleValue::new(m.as_str()).help(m.spec().help));
    PossibleValuesParser::new(values)
        .map(|s| ControllerKind::parse(&s).expect("a listed controller"))
}

/// `--solver`: the adaptive Runge–Kutta pairs, by name.
pub fn solver() -> impl TypedValueParser<Value = Scheme> {
    let help = |m: Scheme| match m {
        Scheme::Dopri5 => "Dormand–Prince 5(4): the default, cheapest per step",
        Scheme::Dop853 => "Dormand–Prince 8(5,3): fewer evaluations below rtol ≈ 1e-10",
    };
    PossibleValuesParser::new(Scheme::ALL.map(|m| PossibleValue::new(m.name()).help(help(m))))
        .map(|s| Scheme::parse(&s).expect("a listed solver"))
}

/// `--objective`: the search's objectives, by their metric's key.
pub fn objective() -> impl TypedValueParser<Value = Objective> {
    PossibleValuesParser::new(Objective::ALL.map(|o| PossibleValue::new(o.name()).help(o.help())))
        .map(|s| {
            Objective::ALL
                .into_iter()
                .find(|o| o.name() == s)
                .expect("a listed objective")
        })
}

/// A perturbation flag's parser: the error names the flag and the reason.
pub fn perturbation(kind: &'static str) -> impl Fn(&str) -> Result<Perturbation, String> + Clone {
    move |s| Perturbation::parse(kind, s)
}

pub fn parse_state(s: &str) -> Result<State, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| {
            x.trim()
                .parse::<f64>()
                .map_err(|_| format!("`{x}` is not a number"))
        })
        .collect::<Result<_, _>>()?;
    let arr: [f64; 6] = v
        .try_into()
        .map_err(|v: Vec<f64>| format!("expected 6 comma-separated values, got {}", v.len()))?;
    let state = State::from_array(arr);
    if state.is_finite() {
        Ok(state)
    } else {
        Err("every component must be finite".into())
    }
}

pub fn parse_state_sigma(s: &str) -> Result<[f64; 6], String> {
    parse_state(s).map(|st| st.to_array())
}

fn parse_pair(s: &str) -> Result<(String, f64), String> {
    let (name, value) = s.split_once('=').ok_or("expected NAME=VALUE")?;
    let value: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("`{value}` is not a number"))?;
    Ok((name.trim().to_owned(), value))
}

pub fn parse_param(s: &str) -> Result<(String, f64), String> {
    let (name, value) = parse_pair(s)?;
    Params::paper().get(&name).map_err(|e| e.to_string())?;
    Ok((name, value))
}

pub fn parse_gain(s: &str) -> Result<(String, f64), String> {
    let (name, value) = parse_pair(s)?;
    Gains::default().get(&name).map_err(|e| e.to_string())?;
    Ok((name, value))
}

pub fn parse_ladder(s: &str) -> Result<(Criterion, Vec<f64>), String> {
    let (name, values) = s.split_once('=').ok_or("expected CRITERION=L1,L2,...")?;
    let names = Criterion::ALL.map(Criterion::name).join(", ");
    let c = Criterion::parse(name.trim())
        .ok_or_else(|| format!("unknown criterion `{}` (known: {names})", name.trim()))?;
    let levels = values
        .split(',')
        .map(|v| {
            let l: f64 = v
                .trim()
                .parse()
                .map_err(|_| format!("`{v}` is not a number"))?;
            c.check(l).map(|()| l)
        })
        .collect::<Result<Vec<f64>, String>>()?;
    Ok((c, levels))
}

pub fn parse_target(s: &str) -> Result<EnergyTarget, String> {
    EnergyTarget::parse(s)
}
