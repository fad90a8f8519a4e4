//! The controls every section of the Parameters panel shares: a slider per
//! row of a core field table, with the reason under it when the core names
//! that field, and the controller's combo box.

use eframe::egui;

use crate::app::session::Invalid;
use crate::control::ControllerKind;
use crate::model::{Field, Scale};

/// Whether the reason a scenario is not simulated is about the field
/// called `name` (the core names the field it rejects).
pub fn about(why: &Invalid, name: &str) -> bool {
    why.field == Some(name)
}

/// The reason under the field it is about.
pub fn flag(ui: &mut egui::Ui, why: Option<&Invalid>, name: &str) {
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
pub struct Look<'a> {
    pub label: &'a str,
    pub help: &'a str,
    /// The widget that names the slider, if one above it does (a realism
    /// knob's checkbox): then no label is drawn beside it, which left the
    /// longer knobs' rows no room (cut at the panel's edge).
    pub named_by: Option<egui::Id>,
}

/// One slider for `v` over the range of `f`; the reason under it if the
/// scenario is not simulated because of this field. True if it changed.
pub fn slider<T>(
    ui: &mut egui::Ui,
    why: Option<&Invalid>,
    v: &mut f64,
    f: &Field<T>,
    look: Look,
) -> bool {
    // A typed value applies on Enter or when the field loses focus: typing
    // 0.15 must not run 0 and 0.1 on the way.
    let mut s = egui::Slider::new(v, f.range.0..=f.range.1)
        .clamping(egui::SliderClamping::Never)
        .update_while_editing(false);
    if look.named_by.is_none() {
        s = s.text(look.label);
    }
    if !f.unit.is_empty() {
        s = s.suffix(format!(" {}", f.unit));
    }
    if f.scale == Scale::Log {
        s = s.logarithmic(true).smallest_positive(1e-6);
    }
    let mut resp = fitted(ui, look.label, s);
    if let Some(name) = look.named_by {
        resp = resp.labelled_by(name);
    }
    let changed = resp.on_hover_text(look.help).changed();
    flag(ui, why, f.name);
    changed
}

/// The narrowest a slider's track gets to make room for its value, unit
/// and label (points).
const MIN_TRACK: f32 = 40.0;

/// `slider` with a track short enough that the row (track, value with
/// its unit, label) fits the panel instead of running past its edge and
/// being clipped: what the row overflowed by is taken off the track in
/// the next frame (remembered per row, redrawn at once).
fn fitted(ui: &mut egui::Ui, label: &str, slider: egui::Slider<'_>) -> egui::Response {
    let id = egui::Id::unique(("slider track", label));
    let full = ui.spacing().slider_width;
    let track = ui.data(|d| d.get_temp::<f32>(id)).unwrap_or(full);
    // Read before the row is added: a row running past it widens it.
    let right = ui.max_rect().right();
    let resp = ui
        .scope(|ui| {
            ui.spacing_mut().slider_width = track;
            ui.add(slider)
        })
        .inner;
    let room = right - resp.rect.right();
    let fits = (track + room).clamp(MIN_TRACK.min(full), full);
    if (fits - track).abs() > 0.5 {
        ui.data_mut(|d| d.insert_temp(id, fits));
        ui.ctx()
            .request_discard("a slider row made to fit its panel");
    }
    resp
}

/// The slider of table row `f` inside `obj`, named by the widget
/// `named_by` if one is (else by its own label); true if it changed.
pub fn row<T>(
    ui: &mut egui::Ui,
    why: Option<&Invalid>,
    obj: &mut T,
    f: &Field<T>,
    named_by: Option<egui::Id>,
) -> bool {
    let mut v = (f.get)(obj);
    let look = Look {
        label: f.label,
        help: f.help,
        named_by,
    };
    let changed = slider(ui, why, &mut v, f, look);
    if changed {
        (f.set)(obj, v);
    }
    changed
}

/// The sliders of every row of `fields` that `keep` selects.
pub fn rows<T>(
    ui: &mut egui::Ui,
    why: Option<&Invalid>,
    obj: &mut T,
    fields: &[Field<T>],
    keep: impl Fn(&Field<T>) -> bool,
) -> bool {
    let mut changed = false;
    for f in fields.iter().filter(|f| keep(f)) {
        changed |= row(ui, why, obj, f, None);
    }
    changed
}

/// The controller choice; returns true if it changed.
pub fn controller(ui: &mut egui::Ui, id: &str, v: &mut ControllerKind) -> bool {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::scenario::Scenario;
    use crate::control::Belief;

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
}
