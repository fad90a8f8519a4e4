//! The left panel: presets, the method, every parameter and gain, the
//! realism toggles, the LQR weights and the initial state. Every slider is
//! a row of a core field table (name, label, unit, range, scale, help), so
//! a new parameter appears here without an edit.

use eframe::egui;

use super::scenario::{self, Preset, Scenario};
use crate::control::{EnergyTarget, GainGroup, Gains, Realism, Strategy, GAIN_FIELDS};
use crate::model::{Field, Scale, PARAM_FIELDS, STATE_FIELDS};

/// Whether the reason `why` a scenario is not simulated is about the
/// field called `name` (core errors start with the field's name).
fn about(why: &str, name: &str) -> bool {
    let why = why.strip_prefix("ghost: ").unwrap_or(why);
    why.strip_prefix(name)
        .is_some_and(|rest| rest.starts_with([' ', '`', ',', ':']))
}

/// The reason under the field it is about.
fn flag(ui: &mut egui::Ui, why: Option<&str>, name: &str) {
    if let Some(why) = why.filter(|w| about(w, name)) {
        ui.add(
            egui::Label::new(
                egui::RichText::new(format!("not simulated: {why}"))
                    .color(ui.visuals().error_fg_color),
            )
            .wrap(),
        );
    }
}

/// How a slider shows: its label and hover text (a ghost's differ).
#[derive(Clone, Copy)]
struct Look<'a> {
    label: &'a str,
    help: &'a str,
}

/// One slider for `v` over the range of `f`; the reason under it if the
/// scenario is not simulated because of this field. True if it changed.
fn slider<T>(ui: &mut egui::Ui, why: Option<&str>, v: &mut f64, f: &Field<T>, look: Look) -> bool {
    let mut s = egui::Slider::new(v, f.range.0..=f.range.1)
        .text(look.label)
        .clamping(egui::SliderClamping::Never);
    if !f.unit.is_empty() {
        s = s.suffix(format!(" {}", f.unit));
    }
    if f.scale == Scale::Log {
        s = s.logarithmic(true).smallest_positive(1e-6);
    }
    let changed = ui.add(s).on_hover_text(look.help).changed();
    flag(ui, why, f.name);
    changed
}

/// The slider of table row `f` inside `obj`; true if it changed.
fn row<T>(ui: &mut egui::Ui, why: Option<&str>, obj: &mut T, f: &Field<T>) -> bool {
    let mut v = (f.get)(obj);
    let look = Look {
        label: f.label,
        help: f.help,
    };
    let changed = slider(ui, why, &mut v, f, look);
    if changed {
        (f.set)(obj, v);
    }
    changed
}

/// The sliders of every row of `fields` that `keep` selects.
fn rows<T>(
    ui: &mut egui::Ui,
    why: Option<&str>,
    obj: &mut T,
    fields: &[Field<T>],
    keep: impl Fn(&Field<T>) -> bool,
) -> bool {
    let mut changed = false;
    for f in fields.iter().filter(|f| keep(f)) {
        changed |= row(ui, why, obj, f);
    }
    changed
}

/// The gain row called `name` (method specs list names of the gain table).
fn gain(name: &str) -> &'static Field<Gains> {
    Gains::field(name).expect("method specs list gain-table names")
}

/// The method choice; returns true if it changed.
fn method(ui: &mut egui::Ui, id: &str, v: &mut Strategy) -> bool {
    let before = *v;
    egui::ComboBox::from_label(id)
        .selected_text(v.as_str())
        .show_ui(ui, |ui| {
            for s in Strategy::ALL {
                ui.selectable_value(v, s, s.as_str())
                    .on_hover_text(s.spec().help);
            }
        });
    *v != before
}

/// The ghost's gains and masses: a few rows of the tables, labelled as the ghost's.
const GHOST_GAINS: [&str; 5] = ["k1", "k2", "k3", "alpha", "kd"];
const GHOST_PARAMS: [&str; 3] = ["m0", "m1", "m2"];

/// The ghost run's scenario (None: no ghost); its initial state and realism
/// always follow the live run's. Returns true if it changed.
pub fn ghost(
    ui: &mut egui::Ui,
    ghost: &mut Option<Scenario>,
    live: &Scenario,
    why: Option<&str>,
) -> bool {
    let why = why.filter(|w| w.starts_with("ghost: "));
    let mut changed = false;
    egui::CollapsingHeader::new("Ghost comparison")
        .default_open(false)
        .show(ui, |ui| {
            let mut on = ghost.is_some();
            if ui
                .checkbox(&mut on, "ghost run")
                .on_hover_text(
                    "A second controller, gain or parameter set from the same start, drawn translucent",
                )
                .changed()
            {
                *ghost = on.then_some(*live);
                changed = true;
            }
            let Some(scn) = ghost.as_mut() else { return };
            changed |= method(ui, "ghost method", &mut scn.method);
            for f in GAIN_FIELDS.iter().filter(|f| GHOST_GAINS.contains(&f.name)) {
                changed |= ghost_row(ui, why, &mut scn.gains, f, "the ghost run's value");
            }
            for f in PARAM_FIELDS.iter().filter(|f| GHOST_PARAMS.contains(&f.name)) {
                changed |= ghost_row(ui, why, &mut scn.params, f, "the ghost plant's mass");
            }
        });
    changed
}

/// A row labelled `ghost …`.
fn ghost_row<T>(
    ui: &mut egui::Ui,
    why: Option<&str>,
    obj: &mut T,
    f: &Field<T>,
    help: &str,
) -> bool {
    let mut v = (f.get)(obj);
    let label = format!("ghost {}", f.label);
    let changed = slider(
        ui,
        why,
        &mut v,
        f,
        Look {
            label: &label,
            help,
        },
    );
    if changed {
        (f.set)(obj, v);
    }
    changed
}

/// A realism limit behind a checkbox: the slider's row (its default is
/// the value it starts at when switched on) and where the limit lives.
struct Limit {
    field: Field<f64>,
    slot: fn(&mut Realism) -> &mut Option<f64>,
}

/// The realism limits; keys as the core's realism errors name them.
#[rustfmt::skip]
const LIMITS: [Limit; 3] = [
    Limit {
        field: crate::field!(f64, "u1_max", "u1 limit", "N", (0.5, 500.0), Log, 40.0, "saturate the cart force at ±this", |v| *v),
        slot: |r| &mut r.u1_max,
    },
    Limit {
        field: crate::field!(f64, "u2_max", "u2 limit", "N·m", (0.1, 200.0), Log, 15.0, "saturate the joint torque at ±this", |v| *v),
        slot: |r| &mut r.u2_max,
    },
    Limit {
        field: crate::field!(f64, "rail_half", "rail half-length", "m", (0.001, 5.0), Log, 0.3, "the run stops when the cart reaches an end", |v| *v),
        slot: |r| &mut r.rail_half,
    },
];

/// An optional value behind a checkbox; returns true if either changed.
fn toggle(ui: &mut egui::Ui, why: Option<&str>, r: &mut Realism, l: &Limit) -> bool {
    let f = &l.field;
    let v = (l.slot)(r);
    let mut on = v.is_some();
    let mut changed = ui
        .checkbox(&mut on, f.label)
        .on_hover_text(f.help)
        .changed();
    if changed {
        *v = on.then_some(f.default);
    }
    if let Some(x) = v.as_mut() {
        changed |= row(ui, why, x, f);
    }
    changed
}

/// The noise σ and the mismatch factors, as slider rows.
#[rustfmt::skip]
const NOISE_SIGMA: Field<f64> = crate::field!(f64, "noise", "noise σ", "m, rad", (1e-6, 0.1), Log, 1e-3, "σ on positions and angles", |v| *v);
#[rustfmt::skip]
const MASS_FACTOR: Field<f64> = crate::field!(f64, "believe", "believed m ×", "", (0.2, 5.0), Log, 1.0, "believed mass / plant mass", |v| *v);

/// Noise and model mismatch; returns true if changed.
fn noise_and_mismatch(ui: &mut egui::Ui, r: &mut Realism, why: Option<&str>) -> bool {
    let mut changed = false;
    let mut on = r.noise.is_some();
    if ui
        .checkbox(&mut on, "measurement noise")
        .on_hover_text("seeded noise on the states the controller sees (velocities 10×)")
        .changed()
    {
        r.noise = on.then(|| scenario::noise(NOISE_SIGMA.default, 1));
        changed = true;
    }
    if let Some(n) = r.noise.as_mut() {
        let mut sigma = scenario::noise_sigma(n);
        let look = Look {
            label: NOISE_SIGMA.label,
            help: NOISE_SIGMA.help,
        };
        let mut seed = n.seed;
        let moved = slider(ui, why, &mut sigma, &NOISE_SIGMA, look);
        let reseeded = ui
            .add(egui::DragValue::new(&mut seed).prefix("seed "))
            .changed();
        if moved || reseeded {
            *n = scenario::noise(sigma, seed);
            changed = true;
        }
    }
    let mut factors = scenario::mass_factors(r);
    let mut on = factors.is_some();
    if ui
        .checkbox(&mut on, "model mismatch")
        .on_hover_text("the controller believes other masses than the plant has")
        .changed()
    {
        factors = on.then_some([1.0, 1.0, 1.2]);
        changed = true;
    }
    if let Some(f) = factors.as_mut() {
        for (v, label) in f
            .iter_mut()
            .zip(["believed m0 ×", "believed m1 ×", "believed m2 ×"])
        {
            let look = Look {
                label,
                help: MASS_FACTOR.help,
            };
            changed |= slider(ui, why, v, &MASS_FACTOR, look);
        }
    }
    if changed {
        scenario::set_mass_factors(r, factors);
    }
    changed
}

/// Saturation, rail, noise and model mismatch; returns true if changed.
fn realism(ui: &mut egui::Ui, r: &mut Realism, why: Option<&str>) -> bool {
    let mut changed = false;
    egui::CollapsingHeader::new("Realism")
        .default_open(false)
        .show(ui, |ui| {
            for l in &LIMITS {
                changed |= toggle(ui, why, r, l);
            }
            changed |= noise_and_mismatch(ui, r, why);
        });
    changed
}

/// The printed-E2T checkbox; true if it changed.
fn printed_target(ui: &mut egui::Ui, g: &mut Gains) -> bool {
    let printed = matches!(g.e2_target, EnergyTarget::Printed);
    let mut want = printed;
    ui.checkbox(&mut want, "use the printed E2T = 0.615087 J")
        .on_hover_text("Default: E2T = m2·g·(l1 + d2) from the parameters");
    if want != printed {
        g.e2_target = if want {
            EnergyTarget::Printed
        } else {
            EnergyTarget::Computed
        };
    }
    want != printed
}

/// A group's sliders.
fn group_rows(ui: &mut egui::Ui, why: Option<&str>, g: &mut Gains, group: &GainGroup) -> bool {
    let mut changed = false;
    for name in group.names {
        changed |= row(ui, why, g, gain(name));
    }
    changed
}

/// The method's own gains, as its spec groups them: the first group open,
/// the others folded inside it. Returns true if changed.
fn method_gains(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&str>) -> bool {
    let spec = scn.method.spec();
    let Some((first, rest)) = spec.gains.split_first() else {
        return false;
    };
    let mut changed = false;
    egui::CollapsingHeader::new(first.heading)
        .default_open(first.open)
        .show(ui, |ui| {
            let g = &mut scn.gains;
            changed |= group_rows(ui, why, g, first);
            if spec.aims_at_e2 {
                changed |= printed_target(ui, g);
            }
            for group in rest {
                egui::CollapsingHeader::new(group.heading)
                    .default_open(group.open)
                    .show(ui, |ui| changed |= group_rows(ui, why, g, group));
            }
        });
    changed
}

/// The plant's parameters; returns true if changed.
fn plant(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&str>) -> bool {
    let mut changed = false;
    if let Some(w) = why.filter(|w| w.starts_with("the mass matrix")) {
        ui.colored_label(ui.visuals().error_fg_color, format!("not simulated: {w}"));
    }
    egui::CollapsingHeader::new("Plant")
        .default_open(true)
        .show(ui, |ui| {
            changed |= rows(ui, why, &mut scn.params, &PARAM_FIELDS, |_| true);
        });
    changed
}

/// Whether a gain is an LQR weight (every method shares them).
fn is_lqr_weight(f: &Field<Gains>) -> bool {
    f.name.starts_with("q_") || f.name.starts_with("r_")
}

/// The LQR weights and the initial state; returns true if changed.
fn lqr_and_start(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&str>) -> bool {
    let mut changed = false;
    egui::CollapsingHeader::new("LQR weights")
        .default_open(false)
        .show(ui, |ui| {
            if let Some(w) = why.filter(|w| w.starts_with("LQR")) {
                ui.colored_label(ui.visuals().error_fg_color, format!("not simulated: {w}"));
            }
            changed |= rows(ui, why, &mut scn.gains, &GAIN_FIELDS, is_lqr_weight);
        });
    egui::CollapsingHeader::new("Initial state")
        .default_open(false)
        .show(ui, |ui| {
            changed |= rows(ui, why, &mut scn.initial, &STATE_FIELDS, |_| true);
        });
    changed
}

/// Shows the panel, with `why` (the reason the edited scenario is not
/// simulated) at the field it is about; returns true if `scn` changed.
pub fn show(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&str>) -> bool {
    let mut changed = false;
    let why = why.filter(|w| !w.starts_with("ghost: "));
    ui.horizontal_wrapped(|ui| {
        for p in Preset::ALL {
            if ui.button(p.label()).clicked() {
                *scn = p.scenario();
                changed = true;
            }
        }
    });
    changed |= method(ui, "swing-up method", &mut scn.method);
    changed |= plant(ui, scn, why);
    // Each method shows its own gains only.
    changed |= method_gains(ui, scn, why);
    changed |= realism(ui, &mut scn.realism, why);
    changed |= lqr_and_start(ui, scn, why);
    // Also at the end (nothing above moves), for reasons without a field.
    if let Some(w) = why {
        ui.colored_label(ui.visuals().error_fg_color, format!("Not simulated: {w}"));
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reasons_are_matched_to_their_field_by_name() {
        assert!(about("k3 must be positive, got 0", "k3"));
        assert!(about("ghost: m2 must be positive, got 0", "m2"));
        assert!(about(
            "u1_max must be a positive finite number, got 0",
            "u1_max"
        ));
        assert!(!about("k3 must be positive, got 0", "k"));
        assert!(!about("believed model: m2 must be positive", "m2"));
    }
}
