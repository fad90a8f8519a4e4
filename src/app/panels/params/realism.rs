//! The Parameters panel's Realism section: every realism knob of the
//! core's table as a toggle and a slider in its group (what a group needs,
//! such as a control rate, said at its heading), the brake's k3·T, and
//! model mismatch as factors on the masses.

use eframe::egui;

use crate::app::scenario::{self, Scenario};
use crate::app::session::Invalid;
use crate::control::{Realism, RealismError, REALISM_FIELDS};
use crate::model::Field;

use super::widgets::{row, slider, Look};

/// The realism rows in the groups the panel shows them in, by name. A
/// row of [`REALISM_FIELDS`] no group names is shown under "Other", so a
/// new knob appears without an edit here.
const REALISM_GROUPS: [(&str, &[&str]); 5] = [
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
    (
        "Rig-ready controller",
        &[
            "dlqr",
            "integral",
            "friction_ff",
            "predict_delay",
            "predict_lag",
            "invert_lag",
            "estimator",
            "ekf",
            "balance_edge",
        ],
    ),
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
    let check = ui.checkbox(&mut on, f.label).on_hover_text(help);
    let changed = check.changed();
    if changed {
        if on {
            (f.set)(r, f.default);
        } else {
            r.clear(f.name);
        }
    }
    // An off knob has no slider: a core error names only knobs that are on;
    // a switch (a row whose range is one value, such as dlqr) has none either.
    let switch = f.range.0 == f.range.1;
    let moved = on && !switch && row(ui, why, r, f, Some(check.id));
    changed || moved
}

/// The noise's seed, beside its σ (the table's `set` keeps it).
fn noise_seed(ui: &mut egui::Ui, r: &mut Realism) -> bool {
    let Some(n) = r.noise.as_mut() else {
        return false;
    };
    ui.add(
        egui::DragValue::new(&mut n.seed)
            .update_while_editing(false)
            .prefix("seed "),
    )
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
                named_by: None,
            };
            changed |= slider(ui, why, v, &MASS_FACTOR, look);
        }
    }
    if changed {
        scenario::set_mass_factors(r, factors);
    }
    changed
}

/// Every realism knob and model mismatch; returns true if changed.
pub fn realism(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&Invalid>) -> bool {
    let mut changed = false;
    egui::CollapsingHeader::new("Realism")
        .default_open(false)
        .show(ui, |ui| {
            changed |= knobs(ui, scn, why);
            changed |= mismatch(ui, &mut scn.realism, why);
        });
    changed
}

#[cfg(test)]
mod tests {
    use super::*;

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
                "enc_filter",
                "dlqr",
                "integral",
                "predict_delay",
                "predict_lag",
                "invert_lag",
                "estimator",
                "ekf",
                "balance_edge",
                "friction_ff"
            ]
        );
        // Every knob has its group (none falls to "Other" today).
        for f in &REALISM_FIELDS {
            let n = REALISM_GROUPS.iter().filter(|(_, g)| g.contains(&f.name));
            assert_eq!(n.count(), 1, "{}", f.name);
        }
    }
}
