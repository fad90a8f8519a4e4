//! `dipc identify LOG`: the plant's combinations and friction fitted to a
//! rig's log (`dipc::rig`), with intervals, the ones not excited named,
//! the prediction error on a held-out part, and the model as a scenario
//! (`--json`) or as `--believe` flags (`--believe-args`).

use std::fmt::Write as _;
use std::path::Path;

use dipc::rig::identify::{identify, Fit, FitOptions, Prepared};
use dipc::rig::model::{self, Fixes, Identified};
use dipc::rig::regressor::{COMBOS, COMBO_MEANING, COMBO_UNITS, FRICTION};
use dipc::rig::replay::{self, Window};
use dipc::rig::{ColumnMap, RigLog};
use dipc::sim::json;

use super::args::IdentifyArgs;
use super::plot::{draw, Panel, Series};

/// The friction rows' units.
const FRICTION_UNITS: [&str; 4] = ["N·s/m", "N", "N·m·s", "N·m·s"];

/// Reads a rig log through the map, or says why not in one line.
pub fn read_log(path: &Path, map: &ColumnMap) -> Result<RigLog, String> {
    let bytes =
        std::fs::read(path).map_err(|e| format!("{}: cannot read it: {e}", path.display()))?;
    RigLog::read(&bytes, map).map_err(|e| format!("{}: {e}", path.display()))
}

pub fn run(args: &IdentifyArgs) -> Result<(), String> {
    let scn = args.base.scenario(None)?;
    let map = match &args.columns {
        Some(text) => ColumnMap::parse(text)?,
        None => ColumnMap::default(),
    };
    let fixes = match &args.fix {
        Some(text) => Fixes::parse(text)?,
        None => Fixes::default(),
    };
    let log = read_log(&args.log, &map)?;
    let opts = FitOptions {
        g: scn.params.g,
        cutoff: args.cutoff,
        state_cutoff: args.state_cutoff,
        delay: (!args.fit_delay).then(|| scn.realism.delay.unwrap_or(0.0)),
        max_delay: args.max_delay,
        holdout: args.holdout,
    };
    let fit = identify(&log, &opts)?;
    let id = model::model(&fit, &scn.params, &fixes)?;
    let prep = Prepared::new(&log, args.cutoff, args.state_cutoff)?;
    let held = (fit.held_range.0 < fit.held_range.1).then(|| {
        replay::windows(
            &id.params,
            &log,
            &prep,
            fit.delay,
            fit.held_range,
            args.window,
        )
    });
    let mut out = String::new();
    report(&mut out, args, &log, &fit, &id, &fixes, held.as_deref());
    if let Some(path) = &args.validate {
        let other = read_log(path, &map)?;
        let p2 = Prepared::new(&other, args.cutoff, args.state_cutoff)?;
        let range = (p2.settle, other.len() - p2.settle);
        let w = replay::windows(&id.params, &other, &p2, fit.delay, range, args.window);
        let _ = writeln!(
            out,
            "\nvalidation on {} ({} windows of {} s, each from the log's filtered state):",
            path.display(),
            w.len(),
            args.window
        );
        windows_table(&mut out, &w);
        if let Some(png) = &args.png {
            figure(png, &other, &p2, &id, fit.delay, range, args.window, path)?;
            let _ = writeln!(out, "wrote {}", png.display());
        }
    } else if let Some(png) = &args.png {
        let range = if held.is_some() {
            fit.held_range
        } else {
            fit.fit_range
        };
        figure(
            png,
            &log,
            &prep,
            &id,
            fit.delay,
            range,
            args.window,
            &args.log,
        )?;
        let _ = writeln!(out, "wrote {}", png.display());
    }
    if let Some(path) = &args.json {
        let fitted = model::apply(&scn, &id);
        let mut o = serde_json::Map::new();
        o.insert(
            "scenario".into(),
            serde_json::Value::Object(json::scenario(&fitted)),
        );
        o.insert("identified".into(), identified_json(&fit, &id));
        let text = serde_json::to_string_pretty(&serde_json::Value::Object(o))
            .map_err(|e| e.to_string())?;
        super::simulate::write_file(path, text.as_bytes())?;
        let _ = writeln!(
            out,
            "wrote {} (the scenario with the fit as plant and believed model)",
            path.display()
        );
    }
    if args.believe_args {
        eprint!("{out}");
        println!("{}", model::believe_args(&id.params));
    } else {
        print!("{out}");
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn report(
    out: &mut String,
    args: &IdentifyArgs,
    log: &RigLog,
    fit: &Fit,
    id: &Identified,
    fixes: &Fixes,
    held: Option<&[Window]>,
) {
    let rate = 1.0 / fit.period;
    let t = |k: usize| log.t[k.min(log.len() - 1)];
    let _ = writeln!(
        out,
        "identified from {}: {} samples at {:.6} Hz; fitted {:.3}–{:.3} s ({} rows after filtering at {} Hz){}",
        args.log.display(),
        log.len(),
        rate,
        t(fit.fit_range.0),
        t(fit.fit_range.1),
        fit.rows,
        args.cutoff,
        if fit.held_range.0 < fit.held_range.1 {
            format!(", held out {:.3}–{:.3} s", t(fit.held_range.0), t(fit.held_range.1))
        } else {
            String::new()
        }
    );
    let _ = writeln!(
        out,
        "delay between command and actuator: {:.4} ms ({})",
        1e3 * fit.delay,
        if fit.delay_fitted {
            format!("fitted on a grid of {:.4} ms", 1e3 * fit.delay_step)
        } else {
            "the scenario's; --fit-delay fits it".into()
        }
    );
    let _ = writeln!(
        out,
        "\n{:<4} {:<18} {:>14} {:>12} {:>9}",
        "", "combination", "value", "± 95 %", "relative"
    );
    for i in 0..COMBOS.len() {
        let e = fit.theta[i];
        let _ = writeln!(
            out,
            "{:<4} {:<18} {:>14} {:>12} {:>8.2} %  {}",
            COMBOS[i],
            COMBO_MEANING[i],
            format!("{:.6} {}", e.value, COMBO_UNITS[i]),
            format!("{:.2e}", e.half),
            100.0 * e.relative(),
            if fit.excited(i) {
                "excited"
            } else {
                "NOT EXCITED"
            }
        );
    }
    for (j, name) in FRICTION.iter().enumerate() {
        let e = fit.theta[COMBOS.len() + j];
        let note = e.friction_note().unwrap_or_default();
        let _ = writeln!(
            out,
            "{:<4} {:<18} {:>14} {:>12} {:>9}  {note}",
            name,
            "friction",
            format!("{:.5} {}", e.value, FRICTION_UNITS[j]),
            format!("{:.2e}", e.half),
            if e.value - e.half > 0.0 && e.half.is_finite() {
                format!("{:.2} %", 100.0 * e.relative())
            } else {
                String::new()
            },
        );
    }
    let _ = writeln!(out, "\n{}", id.excitation());
    if !id.kept_friction.is_empty() {
        let _ = writeln!(
            out,
            "not determined (the cart never moved faster than {} m/s for long): {}; kept from the scenario",
            dipc::rig::identify::MOVING * dipc::model::COULOMB_SPEED,
            id.kept_friction.join(", ")
        );
    }
    if !id.zeroed.is_empty() {
        let _ = writeln!(
            out,
            "consistent with 0 (its interval holds it), set to 0: {}",
            id.zeroed.join(", ")
        );
    }
    let r = fit.residual;
    let _ = write!(
        out,
        "equation error (RMS) on the fitted part: cart {:.3e} N, joint 1 {:.3e} N·m, joint 2 {:.3e} N·m",
        r[0], r[1], r[2]
    );
    match fit.holdout_residual {
        Some(h) => {
            let _ = writeln!(
                out,
                "; held out: {:.3e} N, {:.3e} N·m, {:.3e} N·m",
                h[0], h[1], h[2]
            );
        }
        None => {
            let _ = writeln!(out);
        }
    }
    if let Some(w) = held {
        let _ = writeln!(
            out,
            "prediction on the held-out part ({} windows of {} s, each from the log's filtered state):",
            w.len(),
            args.window
        );
        windows_table(out, w);
    }
    let p = &id.params;
    let fixed = format!(
        "m2 = {} kg{}, {}",
        p.m2,
        if fixes.m2.is_some() {
            " (--fix)"
        } else {
            " (the scenario's; --fix m2=… from a scale)"
        },
        match (fixes.m1, fixes.d1) {
            (Some(m1), _) => format!("m1 = {m1} kg (--fix)"),
            (None, Some(d1)) => format!("d1 = {d1} m (--fix)"),
            (None, None) => format!("d1 = {} m (the scenario's; --fix d1=… or m1=…)", p.d1),
        }
    );
    let _ = writeln!(
        out,
        "\nmodel, given {fixed}:\n  m0 = {:.6} kg, m1 = {:.6} kg, l1 = {:.6} m, d1 = {:.6} m, d2 = {:.6} m, I1 = {:.6e} kg·m², I2 = {:.6e} kg·m²\n  b0 = {:.5} N·s/m, c0 = {:.5} N, b1 = {:.3e} N·m·s, b2 = {:.3e} N·m·s",
        p.m0, p.m1, p.l1, p.d1, p.d2, p.i1, p.i2, p.b0, p.c0, p.b1, p.b2
    );
}

/// Median and worst RMS over windows, per coordinate.
fn windows_table(out: &mut String, w: &[Window]) {
    let Some(sum) = replay::summary(w) else {
        let _ = writeln!(out, "  no window fits (a shorter --window?)");
        return;
    };
    let names = [("x", "m"), ("th1", "rad"), ("th2", "rad")];
    for (c, ((name, unit), (median, worst))) in names.iter().zip(sum).enumerate() {
        let _ = writeln!(
            out,
            "  {name:<4} RMS error: median {median:.3e} {unit}, worst {:.3e} {unit} ({:.2}–{:.2} s)",
            worst.rms[c], worst.t.0, worst.t.1
        );
    }
}

fn identified_json(fit: &Fit, id: &Identified) -> serde_json::Value {
    let mut o = serde_json::Map::new();
    for (i, name) in COMBOS.iter().chain(FRICTION.iter()).enumerate() {
        let e = fit.theta[i];
        o.insert(
            (*name).into(),
            serde_json::json!({"value": json::num(e.value), "half_95": json::num(e.half),
                "excited": if i < COMBOS.len() { serde_json::json!(fit.excited(i)) } else { serde_json::Value::Null }}),
        );
    }
    serde_json::json!({
        "theta": o,
        "delay": json::num(fit.delay),
        "delay_fitted": fit.delay_fitted,
        "kept": id.kept.iter().map(|&i| COMBOS[i]).collect::<Vec<_>>(),
        "residual": fit.residual.map(json::num),
        "holdout_residual": fit.holdout_residual.map(|r| r.map(json::num)),
    })
}

/// The log's positions against the model's replay in windows.
#[allow(clippy::too_many_arguments)]
fn figure(
    png: &Path,
    log: &RigLog,
    prep: &Prepared,
    id: &Identified,
    delay: f64,
    range: (usize, usize),
    window: f64,
    name: &Path,
) -> Result<(), String> {
    let n = ((window / prep.period).round() as usize).max(2);
    // At most ten windows, so the lines can be told apart.
    let last = range.1.min(range.0 + 10 * n);
    let mut model: [Vec<(f64, f64)>; 3] = Default::default();
    for k0 in (range.0..last).step_by(n).filter(|k| k + n <= last) {
        let sim = replay::replay(
            &id.params,
            log,
            prep.period,
            delay,
            prep.state(k0),
            (k0, k0 + n),
        );
        for (i, q) in sim.iter().enumerate() {
            for c in 0..3 {
                model[c].push((log.t[k0 + i], q[c]));
            }
        }
        for m in &mut model {
            m.push((f64::NAN, f64::NAN));
        }
    }
    let measured = |c: usize| {
        (range.0..last)
            .map(|k| (log.t[k], log.q[c][k]))
            .collect::<Vec<_>>()
    };
    let titles = [
        ("cart position x", "m"),
        ("link 1 angle θ1", "rad"),
        ("link 2 angle θ2", "rad"),
    ];
    let panels: Vec<Panel> = titles
        .iter()
        .enumerate()
        .map(|(c, (title, unit))| Panel {
            title,
            unit,
            series: vec![
                Series {
                    name: "log".into(),
                    color: plotters::style::BLUE,
                    points: measured(c),
                },
                Series {
                    name: format!("model, {window} s windows"),
                    color: plotters::style::RED,
                    points: std::mem::take(&mut model[c])
                        .into_iter()
                        .filter(|p| p.0.is_finite())
                        .collect(),
                },
            ],
            clip: None,
        })
        .collect();
    let title = format!(
        "dipc {} — {} against the fitted model",
        dipc::VERSION,
        name.display()
    );
    draw(png, &title, &panels, (3, 1)).map_err(|e| format!("drawing {}: {e}", png.display()))?;
    Ok(())
}
