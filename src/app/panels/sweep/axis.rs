//! What a sweep axis can be (the method's gains, the LQR weights, the
//! plant, every realism knob, the initial state) and its row in the panel:
//! a name, a range that starts sensible for that name, and a count.

use eframe::egui;

use crate::control::{GAIN_FIELDS, REALISM_FIELDS};
use crate::model::field::find;
use crate::model::{Field, State, PARAM_FIELDS, STATE_FIELDS};
use crate::study::basin::StartBox;
use crate::study::sweep::Axis;

use crate::app::scenario::Scenario;

use super::ticks::sig;

/// What an axis can sweep: the method's own gains, the LQR weights, the
/// physical parameters (not l2, which only draws), every realism knob (an
/// axis switches it on at each cell's value) and the initial state, all
/// read from the core's tables.
fn axis_names(scn: &Scenario) -> Vec<&'static str> {
    let own = scn
        .controller
        .spec()
        .gains
        .iter()
        .flat_map(|g| g.names.iter().copied());
    let lqr = GAIN_FIELDS
        .iter()
        .map(|f| f.name)
        .filter(|n| n.starts_with("q_") || n.starts_with("r_"));
    let plant = PARAM_FIELDS.iter().map(|f| f.name).filter(|n| *n != "l2");
    let realism = REALISM_FIELDS.iter().map(|f| f.name);
    own.chain(lqr)
        .chain(plant)
        .chain(realism)
        .chain(State::NAMES)
        .collect()
}

/// The label and unit the core's tables give the axis called `name`.
fn label_unit(name: &str) -> Option<(&'static str, &'static str)> {
    fn row<T>(fields: &[Field<T>], name: &str) -> Option<(&'static str, &'static str)> {
        find(fields, name).map(|f| (f.label, f.unit))
    }
    row(&PARAM_FIELDS, name)
        .or_else(|| row(&GAIN_FIELDS, name))
        .or_else(|| row(&REALISM_FIELDS, name))
        .or_else(|| row(&STATE_FIELDS, name))
}

/// An axis's name for people: its label and, if it has one, its unit
/// ("α (rad)").
pub fn title(name: &str) -> String {
    match label_unit(name) {
        Some((label, "")) => label.to_owned(),
        Some((label, unit)) => format!("{label} ({unit})"),
        None => name.to_owned(),
    }
}

/// A cell's value on the axis called `name`, labelled ("α = 0.2 rad").
pub fn value_text(name: &str, v: f64) -> String {
    let (label, unit) = label_unit(name).unwrap_or((name, ""));
    format!("{label} = {} {unit}", sig(v, 4))
        .trim_end()
        .to_owned()
}

/// A new axis's range: the basin's recovery box for an initial-state
/// component (angles all round), ½× … 2× the scenario's value otherwise
/// (of the value a realism knob takes when switched on, if it is off).
fn default_range(scn: &Scenario, name: &str) -> (f64, f64) {
    let b = StartBox::default();
    let half = match name {
        "x0" => b.x,
        "xdot0" => b.xd,
        "th1_0" | "th2_0" => std::f64::consts::PI,
        "th1dot0" => b.th1d,
        "th2dot0" => b.th2d,
        _ => {
            let v = scn.get(name).unwrap_or(1.0);
            let v = match find(&REALISM_FIELDS, name) {
                Some(f) if v.is_nan() => f.default,
                _ => v,
            };
            return (0.5 * v, 2.0 * v);
        }
    };
    (-half, half)
}

/// One axis row; picking a new name resets its range (see
/// [`default_range`]).
pub fn axis_ui(ui: &mut egui::Ui, id: &str, a: &mut Axis, scn: &Scenario) {
    ui.horizontal_wrapped(|ui| {
        let before = a.name.clone();
        egui::ComboBox::from_label(format!("{id} axis"))
            .selected_text(title(&a.name))
            .show_ui(ui, |ui| {
                // The initial state's components too: the basin as a map.
                for n in axis_names(scn) {
                    ui.selectable_value(&mut a.name, n.to_owned(), title(n));
                }
            });
        if a.name != before {
            (a.from, a.to) = default_range(scn, &a.name);
        }
        let speed = 0.01 * a.from.abs().max(a.to.abs()).max(1e-3);
        ui.add(
            egui::DragValue::new(&mut a.from)
                .update_while_editing(false)
                .speed(speed)
                .prefix("from "),
        );
        ui.add(
            egui::DragValue::new(&mut a.to)
                .update_while_editing(false)
                .speed(speed)
                .prefix("to "),
        );
        ui.add(
            egui::DragValue::new(&mut a.n)
                .update_while_editing(false)
                .range(1..=50)
                .prefix("n "),
        );
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_realism_knob_is_an_axis_ranged_about_its_on_value() {
        let scn = Scenario::default();
        let names = axis_names(&scn);
        for f in &REALISM_FIELDS {
            assert!(names.contains(&f.name), "{}", f.name);
            assert!(scn.get(f.name).unwrap().is_nan(), "{} is off", f.name);
            assert_eq!(
                default_range(&scn, f.name),
                (0.5 * f.default, 2.0 * f.default)
            );
        }
        let mut on = scn;
        on.set("control_rate", 400.0).unwrap();
        assert_eq!(default_range(&on, "control_rate"), (200.0, 800.0));
    }
}
