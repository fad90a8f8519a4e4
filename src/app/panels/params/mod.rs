//! The left panel: presets, the method, every parameter and gain, every
//! realism knob (a toggle and a slider, in groups), the LQR weights and the
//! initial state. Every slider is a row of a core field table (name, label,
//! unit, range, scale, help), so a new parameter or knob appears here
//! without an edit.

use eframe::egui;

use crate::app::scenario::{self, Preset, Scenario};
use crate::control::{
    Belief, ControllerKind, EnergyTarget, GainGroup, Gains, Realism, RealismError, GAIN_FIELDS,
    REALISM_FIELDS,
};
use crate::model::{Field, Scale, FRICTION, PARAM_FIELDS, STATE_FIELDS};

use crate::app::session::{Invalid, Session};

use super::panel::{Panel, PanelCtx};

/// The left panel. It keeps no state of its own: it edits the session's
/// scenario and ghost.
pub struct ParamsPanel;

impl Panel for ParamsPanel {
    fn name(&self) -> &'static str {
        "Parameters"
    }

    fn width(&self) -> f32 {
        270.0
    }

    fn show(&mut self, ui: &mut egui::Ui, cx: &mut PanelCtx<'_>) {
        parameters(ui, cx.session);
    }
}

/// The edited scenario, then the ghost's.
fn parameters(ui: &mut egui::Ui, session: &mut Session) {
    let invalid = session.invalid().cloned();
    session.edit_scenario(|scn| show(ui, scn, invalid.as_ref()));
    if session.scrubbed().is_some() && session.edited() != session.scenario() {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            "Scrubbing: new gains apply with Continue from here (other changes with Reset).",
        );
    }
    session.edit_ghost(|ghost, edit| self::ghost(ui, ghost, edit, invalid.as_ref()));
}

/// Whether the reason a scenario is not simulated is about the field
/// called `name` (the core names the field it rejects).
fn about(why: &Invalid, name: &str) -> bool {
    why.field == Some(name)
}

/// The reason under the field it is about.
fn flag(ui: &mut egui::Ui, why: Option<&Invalid>, name: &str) {
    if let Some(why) = why.filter(|w| about(w, name)).map(|w| &w.why) {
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
fn slider<T>(
    ui: &mut egui::Ui,
    why: Option<&Invalid>,
    v: &mut f64,
    f: &Field<T>,
    look: Look,
) -> bool {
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
fn row<T>(ui: &mut egui::Ui, why: Option<&Invalid>, obj: &mut T, f: &Field<T>) -> bool {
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
    why: Option<&Invalid>,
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

/// The gain row called `name` (controller specs list names of the gain table).
fn gain(name: &str) -> &'static Field<Gains> {
    Gains::field(name).expect("controller specs list gain-table names")
}

/// The controller choice; returns true if it changed.
fn controller(ui: &mut egui::Ui, id: &str, v: &mut ControllerKind) -> bool {
    let before = *v;
    egui::ComboBox::from_label(id)
        .selected_text(v.as_str())
        .show_ui(ui, |ui| {
            for s in ControllerKind::ALL {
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
fn ghost(
    ui: &mut egui::Ui,
    ghost: &mut Option<Scenario>,
    live: &Scenario,
    why: Option<&Invalid>,
) -> bool {
    let why = why.filter(|w| w.ghost);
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
                *ghost = on.then(|| live.clone());
                changed = true;
            }
            let Some(scn) = ghost.as_mut() else { return };
            changed |= controller(ui, "ghost controller", &mut scn.controller);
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
    why: Option<&Invalid>,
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

/// The realism rows in the groups the panel shows them in, by name. A
/// row of [`REALISM_FIELDS`] no group names is shown under "Other", so a
/// new knob appears without an edit here.
const REALISM_GROUPS: [(&str, &[&str]); 4] = [
    (
        "Actuators",
        &["u1_max", "u2_max", "u1_noise", "u2_noise", "actuator_lag"],
    ),
    (
        "Sampled control",
        &[
            "control_rate",
            "delay",
            "enc_counts",
            "enc_cart",
            "enc_filter",
        ],
    ),
    ("Sensors", &["noise"]),
    ("Rail", &["rail_half"]),
];

/// Whether realism row `f` only acts on a sampled controller: asked of
/// the core's own check (that knob alone, switched on, without a control
/// rate), so the panel cannot disagree with it.
fn needs_rate(f: &Field<Realism>) -> bool {
    let mut r = Realism::default();
    (f.set)(&mut r, f.default);
    matches!(r.validate(), Err(RealismError::NeedsRate(_)))
}

/// A realism knob: a checkbox (on: the row's default; off: cleared) and,
/// while on, its slider with the reason under it if the scenario is not
/// simulated because of it. True if either changed.
fn knob(ui: &mut egui::Ui, why: Option<&Invalid>, r: &mut Realism, f: &Field<Realism>) -> bool {
    let mut on = !(f.get)(r).is_nan();
    let help = if needs_rate(f) {
        format!(
            "{} (needs a sampled controller: switch on the control rate)",
            f.help
        )
    } else {
        f.help.to_owned()
    };
    let changed = ui.checkbox(&mut on, f.label).on_hover_text(help).changed();
    if changed {
        if on {
            (f.set)(r, f.default);
        } else {
            r.clear(f.name);
        }
    }
    // An off knob has no slider: a core error names only knobs that are on.
    let moved = on && row(ui, why, r, f);
    changed || moved
}

/// The noise's seed, beside its σ (the table's `set` keeps it).
fn noise_seed(ui: &mut egui::Ui, r: &mut Realism) -> bool {
    let Some(n) = r.noise.as_mut() else {
        return false;
    };
    ui.add(egui::DragValue::new(&mut n.seed).prefix("seed "))
        .on_hover_text("the same seed gives the same noise")
        .changed()
}

/// k3·T of a sampled swing-up: link 1's brake θ̈1 = −k3·θ̇1 is held over a
/// sample of T = 1/rate, so θ̇1 changes by the factor 1 − k3·T per sample
/// (forward Euler): it alternates in sign above 1 and grows above 2.
fn k3_period(ui: &mut egui::Ui, scn: &Scenario) {
    let uses_k3 = scn
        .controller
        .spec()
        .gains
        .iter()
        .any(|g| g.names.contains(&"k3"));
    let Some(rate) = scn.realism.control_rate.filter(|_| uses_k3) else {
        return;
    };
    let k3t = scn.gains.k3 / rate;
    let text = format!("k3·T = {k3t:.2} (brake oscillates above 1, unstable above 2)");
    let v = ui.visuals();
    let color = if k3t > 2.0 {
        v.error_fg_color
    } else if k3t > 1.0 {
        v.warn_fg_color
    } else {
        v.weak_text_color()
    };
    ui.add(egui::Label::new(egui::RichText::new(text).color(color)).wrap())
        .on_hover_text(
            "the brake's −k3·θ̇1 is held for a sample T = 1/rate: θ̇1 changes by 1 − k3·T per sample",
        );
}

/// A group's heading, and what the group's knobs need if it is unmet.
fn group_heading(ui: &mut egui::Ui, heading: &str, names: &[&str], r: &Realism) {
    ui.add_space(4.0);
    ui.strong(heading);
    let sampled: Vec<&str> = REALISM_FIELDS
        .iter()
        .filter(|f| names.contains(&f.name) && needs_rate(f))
        .map(|f| f.label)
        .collect();
    if r.control_rate.is_none() && !sampled.is_empty() {
        let note = format!("{}: only with a control rate", sampled.join(", "));
        ui.add(egui::Label::new(egui::RichText::new(note).weak().small()).wrap());
    }
}

/// Every realism knob, in its group; returns true if any changed.
fn knobs(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&Invalid>) -> bool {
    let grouped = |f: &&Field<Realism>| REALISM_GROUPS.iter().any(|(_, g)| g.contains(&f.name));
    let others: Vec<&str> = REALISM_FIELDS
        .iter()
        .filter(|f| !grouped(f))
        .map(|f| f.name)
        .collect();
    let mut changed = false;
    let groups = REALISM_GROUPS
        .iter()
        .copied()
        .chain((!others.is_empty()).then_some(("Other", others.as_slice())));
    for (heading, names) in groups {
        group_heading(ui, heading, names, &scn.realism);
        for name in names {
            let Some(f) = crate::model::field::find(&REALISM_FIELDS, name) else {
                continue;
            };
            changed |= knob(ui, why, &mut scn.realism, f);
            match f.name {
                "noise" => changed |= noise_seed(ui, &mut scn.realism),
                "control_rate" => k3_period(ui, scn),
                _ => {}
            }
        }
    }
    changed
}

/// The believed masses' factor, as a slider row.
#[rustfmt::skip]
const MASS_FACTOR: Field<f64> = crate::field!(f64, "believe", "believed m ×", "", (0.2, 5.0), Log, 1.0, "believed mass / plant mass", |v| *v);

/// Model mismatch as factors on the masses; returns true if changed.
fn mismatch(ui: &mut egui::Ui, r: &mut Realism, why: Option<&Invalid>) -> bool {
    ui.add_space(4.0);
    ui.strong("Controller's model");
    let mut changed = false;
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

/// Width of the realism sliders (points), so that "control rate" and
/// "input delay" fit beside theirs in the fixed-width panel.
const REALISM_SLIDER_WIDTH: f32 = 80.0;

/// Every realism knob and model mismatch; returns true if changed.
fn realism(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&Invalid>) -> bool {
    let mut changed = false;
    egui::CollapsingHeader::new("Realism")
        .default_open(false)
        .show(ui, |ui| {
            // Narrower sliders: the knobs' labels are longer than most.
            ui.spacing_mut().slider_width = REALISM_SLIDER_WIDTH;
            changed |= knobs(ui, scn, why);
            changed |= mismatch(ui, &mut scn.realism, why);
        });
    changed
}

/// The printed-E2T checkbox; true if it changed.
fn printed_target(ui: &mut egui::Ui, g: &mut Gains) -> bool {
    let printed = matches!(g.e2_target, EnergyTarget::Printed);
    let mut want = printed;
    let label = format!(
        "use the printed E2T = {} J",
        crate::model::energy::E2T_PRINTED
    );
    ui.checkbox(&mut want, label)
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
fn group_rows(ui: &mut egui::Ui, why: Option<&Invalid>, g: &mut Gains, group: &GainGroup) -> bool {
    let mut changed = false;
    for name in group.names {
        changed |= row(ui, why, g, gain(name));
    }
    changed
}

/// The method's own gains, as its spec groups them: the first group open,
/// the others folded inside it. Returns true if changed.
fn method_gains(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&Invalid>) -> bool {
    let spec = scn.controller.spec();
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
fn plant(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&Invalid>) -> bool {
    let mut changed = false;
    if let Some(w) = why
        .filter(|w| w.field.is_none() && w.why.starts_with("the mass matrix"))
        .map(|w| &w.why)
    {
        ui.colored_label(ui.visuals().error_fg_color, format!("not simulated: {w}"));
    }
    egui::CollapsingHeader::new("Plant")
        .default_open(true)
        .show(ui, |ui| {
            changed |= rows(ui, why, &mut scn.params, &PARAM_FIELDS, |_| true);
            friction_note(ui, &scn.realism);
        });
    changed
}

/// Says that friction is the plant's alone: the controllers compensate
/// only what their model holds, and a nominal model leaves friction out.
fn friction_note(ui: &mut egui::Ui, r: &Realism) {
    let believed = PARAM_FIELDS
        .iter()
        .zip(r.believe)
        .any(|(f, b)| FRICTION.contains(&f.name) && b != Belief::Nominal);
    let note = if believed {
        "The controller's model holds friction as believed (model mismatch)."
    } else {
        "Friction acts on the plant only: the controller's model leaves it out."
    };
    ui.add(egui::Label::new(egui::RichText::new(note).weak().small()).wrap())
        .on_hover_text(format!("friction rows: {}", FRICTION.join(", ")));
}

/// Whether a gain is an LQR weight (every method shares them).
fn is_lqr_weight(f: &Field<Gains>) -> bool {
    f.name.starts_with("q_") || f.name.starts_with("r_")
}

/// The LQR weights and the initial state; returns true if changed.
fn lqr_and_start(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&Invalid>) -> bool {
    let mut changed = false;
    egui::CollapsingHeader::new("LQR weights")
        .default_open(false)
        .show(ui, |ui| {
            if let Some(w) = why
                .filter(|w| w.field.is_none() && w.why.starts_with("LQR"))
                .map(|w| &w.why)
            {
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
fn show(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&Invalid>) -> bool {
    let mut changed = false;
    let why = why.filter(|w| !w.ghost);
    ui.horizontal_wrapped(|ui| {
        for p in Preset::ALL {
            if ui.button(p.label()).clicked() {
                *scn = p.scenario();
                changed = true;
            }
        }
    });
    changed |= controller(ui, "swing-up controller", &mut scn.controller);
    changed |= plant(ui, scn, why);
    // Each controller shows its own gains only.
    changed |= method_gains(ui, scn, why);
    changed |= realism(ui, scn, why);
    changed |= lqr_and_start(ui, scn, why);
    // Also at the end (nothing above moves), for reasons without a field.
    if let Some(w) = why {
        ui.colored_label(
            ui.visuals().error_fg_color,
            format!("Not simulated: {}", w.why),
        );
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reasons_are_matched_to_their_field_by_name() {
        // Each invalid scenario's reason goes under the control of the
        // field the core names, and under no other.
        let invalid = |name: &str, v: f64| {
            let mut scn = Scenario::default();
            scn.set(name, v).unwrap();
            Invalid {
                why: String::new(),
                field: scn.validate().unwrap_err().field(),
                ghost: false,
            }
        };
        assert!(about(&invalid("k3", 0.0), "k3"));
        assert!(!about(&invalid("k3", 0.0), "k"));
        assert!(about(&invalid("m2", 0.0), "m2"));
        assert!(about(&invalid("u1_max", 0.0), "u1_max"));
        let mut scn = Scenario::default();
        scn.realism.believe[2] = Belief::Scale(-1.0);
        let believed = Invalid {
            why: String::new(),
            field: scn.validate().unwrap_err().field(),
            ghost: false,
        };
        assert!(!about(&believed, "m2"), "the mismatch is to blame");
    }

    #[test]
    fn sampled_only_knobs_are_told_apart_by_the_cores_check() {
        let sampled: Vec<&str> = REALISM_FIELDS
            .iter()
            .filter(|f| needs_rate(f))
            .map(|f| f.name)
            .collect();
        assert_eq!(
            sampled,
            [
                "delay",
                "actuator_lag",
                "enc_counts",
                "enc_cart",
                "enc_filter"
            ]
        );
        // Every knob has its group (none falls to "Other" today).
        for f in &REALISM_FIELDS {
            let n = REALISM_GROUPS.iter().filter(|(_, g)| g.contains(&f.name));
            assert_eq!(n.count(), 1, "{}", f.name);
        }
    }
}
