//! The Parameters panel's ghost section: a second controller, gain or
//! mass set run from the same start, drawn translucent beside the live one.

use eframe::egui;

use crate::app::scenario::Scenario;
use crate::app::session::Invalid;
use crate::control::GAIN_FIELDS;
use crate::model::{Field, PARAM_FIELDS};

use super::widgets::{controller, slider, Look};

/// The ghost's gains and masses: a few rows of the tables, labelled as the ghost's.
const GHOST_GAINS: [&str; 5] = ["k1", "k2", "k3", "alpha", "kd"];

const GHOST_PARAMS: [&str; 3] = ["m0", "m1", "m2"];

/// The ghost run's scenario (None: no ghost); its initial state and realism
/// always follow the live run's. Returns true if it changed.
pub fn ghost(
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
            named_by: None,
        },
    );
    if changed {
        (f.set)(obj, v);
    }
    changed
}
