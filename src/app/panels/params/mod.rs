//! The left panel: presets, the method, every parameter and gain, every
//! realism knob (a toggle and a slider, in groups), the LQR weights and the
//! initial state. Every slider is a row of a core field table (name, label,
//! unit, range, scale, help), so a new parameter or knob appears here
//! without an edit.

use eframe::egui;

use crate::app::scenario::{Preset, Scenario};
use crate::control::{Belief, EnergyTarget, GainGroup, Gains, Realism, GAIN_FIELDS};
use crate::model::{Field, FRICTION, PARAM_FIELDS, STATE_FIELDS};

use crate::app::session::{Invalid, Session};

use super::panel::{Panel, PanelCtx};
use ghost::ghost;
use realism::realism;
use widgets::{controller, row, rows};

mod ghost;
mod realism;
mod widgets;

/// The left panel. It keeps no state of its own: it edits the session's
/// scenario and ghost.
pub struct ParamsPanel;

impl Panel for ParamsPanel {
    fn name(&self) -> &'static str {
        "Parameters"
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
    session.edit_ghost(|g, edit| ghost(ui, g, edit, invalid.as_ref()));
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

/// The gain row called `name` (controller specs list names of the gain table).
fn gain(name: &str) -> &'static Field<Gains> {
    Gains::field(name).expect("controller specs list gain-table names")
}

/// A group's sliders.
fn group_rows(ui: &mut egui::Ui, why: Option<&Invalid>, g: &mut Gains, group: &GainGroup) -> bool {
    let mut changed = false;
    for name in group.names {
        changed |= row(ui, why, g, gain(name), None);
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
    // The presets as one menu, each with its one-line help: a row of
    // buttons would wrap and move every widget under it as presets grow.
    egui::ComboBox::from_label("preset")
        .selected_text("load a preset…")
        .show_ui(ui, |ui| {
            for p in Preset::ALL {
                if ui
                    .selectable_label(false, p.label())
                    .on_hover_text(p.help())
                    .clicked()
                {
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
    use crate::control::{GAIN_FIELDS, REALISM_FIELDS};
    use crate::model::{PARAM_FIELDS, STATE_FIELDS};

    /// A label whose glyph is missing would show as a box.
    #[test]
    fn every_label_has_its_glyphs_in_the_default_fonts() {
        let ctx = egui::Context::default();
        // Fonts exist once a frame has run.
        let mut out = ctx.run_ui(Default::default(), |_| {});
        out.textures_delta.clear();
        let labels = (PARAM_FIELDS.iter().map(|f| f.label))
            .chain(GAIN_FIELDS.iter().map(|f| f.label))
            .chain(REALISM_FIELDS.iter().map(|f| f.label))
            .chain(STATE_FIELDS.iter().map(|f| f.label));
        let font = egui::FontId::proportional(14.0);
        for label in labels {
            assert!(
                ctx.fonts_mut(|f| f.has_glyphs(&font, label)),
                "{label} has a glyph the default fonts lack"
            );
        }
    }
}
