//! "Rig fit": what `dipc identify` says of the last rig log dropped on the
//! window (the fitted and held-out parts, the table of combinations and
//! friction rows with their intervals, what the log did not excite, the
//! equations' error and the held-out prediction error, the model), the
//! log against the model's windowed replay, and the one button that makes
//! the fit the plant and the believed model.

use eframe::egui;
use egui_plot::{Legend, Line, Plot};

use crate::app::session::rig::{RigFit, WINDOW};
use crate::app::session::Session;
use crate::model::{COULOMB_SPEED, PARAM_FIELDS};
use crate::rig::identify::{Estimate, MOVING};
use crate::rig::regressor::{COMBOS, COMBO_MEANING, COMBO_UNITS, FRICTION};

/// The coordinates the figure can show: name, unit.
const COORDINATES: [(&str, &str); 3] = [("x", "m"), ("θ1", "rad"), ("θ2", "rad")];

/// The section's own state: the figure's coordinate.
#[derive(Default)]
pub struct RigFitView {
    /// Index into [`COORDINATES`].
    coordinate: usize,
}

impl RigFitView {
    /// The section, if a rig log has been fitted.
    pub fn show(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        let comparing = session.comparing_rig();
        let Some(rig) = session.rig_fit() else { return };
        let mut chosen = None;
        egui::CollapsingHeader::new("Rig fit")
            .default_open(true)
            .show(ui, |ui| {
                summary(ui, rig);
                table(ui, rig);
                notes(ui, rig);
                self.figure(ui, rig);
                chosen = buttons(ui, comparing);
            });
        match chosen {
            Some(Choice::Use) => session.use_rig_fit(),
            Some(Choice::Close) => session.close_rig_fit(),
            None => {}
        }
        ui.separator();
    }

    /// The log and the model's replay in windows, one coordinate at a time.
    fn figure(&mut self, ui: &mut egui::Ui, rig: &RigFit) {
        let fig = &rig.figure;
        if fig.model[0].is_empty() {
            return;
        }
        ui.label(format!(
            "The log against the model in {WINDOW} s windows, each from the log's filtered state:"
        ));
        ui.horizontal(|ui| {
            for (i, (name, _)) in COORDINATES.iter().enumerate() {
                ui.selectable_value(&mut self.coordinate, i, *name);
            }
        });
        let c = self.coordinate;
        let (name, unit) = COORDINATES[c];
        Plot::new("rig fit figure")
            .height(130.0)
            .legend(Legend::default())
            .allow_drag(false)
            .allow_zoom(false)
            .allow_scroll(false)
            .x_axis_label("t (s)")
            .y_axis_label(format!("{name} ({unit})"))
            .show(ui, |plot| {
                plot.line(Line::new("log", fig.log[c].clone()).color(egui::Color32::GRAY));
                let model = egui::Color32::from_rgb(0xe0, 0x50, 0x40);
                for w in &fig.model[c] {
                    plot.line(Line::new("model", w.clone()).color(model));
                }
            });
    }
}

/// What the log holds, which parts were fitted and held out, the delay.
fn summary(ui: &mut egui::Ui, rig: &RigFit) {
    let f = &rig.fit;
    let t = |k: usize| rig.times[k.min(rig.times.len() - 1)];
    let held = if f.held_range.0 < f.held_range.1 {
        format!(
            ", held out {:.2}–{:.2} s",
            t(f.held_range.0),
            t(f.held_range.1)
        )
    } else {
        String::new()
    };
    ui.label(format!(
        "{}: {} samples at {:.0} Hz; fitted {:.2}–{:.2} s{held}; delay {} ms (the scenario's). \
         Fitted in {:.2} s.",
        rig.name,
        rig.times.len(),
        1.0 / f.period,
        t(f.fit_range.0),
        t(f.fit_range.1),
        1e3 * f.delay,
        rig.seconds
    ));
}

/// The combinations and friction rows: value, 95 % interval (absolute,
/// then relative with what it says: excited or not, for a combination).
fn table(ui: &mut egui::Ui, rig: &RigFit) {
    let f = &rig.fit;
    let percent = |e: &Estimate| format!("{:.2} %", 100.0 * e.relative());
    egui::Grid::new("rig fit")
        .num_columns(4)
        .striped(true)
        .show(ui, |ui| {
            for h in ["", "value", "± 95 %", "relative"] {
                ui.strong(h);
            }
            ui.end_row();
            for i in 0..COMBOS.len() {
                let e = f.theta[i];
                let excited = if f.excited(i) {
                    "excited"
                } else {
                    "NOT EXCITED"
                };
                ui.label(format!("{} ({})", COMBOS[i], COMBO_UNITS[i]))
                    .on_hover_text(COMBO_MEANING[i]);
                ui.label(format!("{:.6}", e.value));
                ui.label(format!("{:.2e}", e.half));
                ui.label(format!("{}, {excited}", percent(&e)));
                ui.end_row();
            }
            for (j, name) in FRICTION.iter().enumerate() {
                let e = f.theta[COMBOS.len() + j];
                let field = PARAM_FIELDS.iter().find(|p| p.name == *name);
                let note = match e.friction_note() {
                    Some("imprecise") => format!("{}, imprecise", percent(&e)),
                    Some(note) => note.to_owned(),
                    None => percent(&e),
                };
                ui.label(format!("{name} ({})", field.map_or("", |p| p.unit)))
                    .on_hover_text(field.map_or("", |p| p.help));
                ui.label(format!("{:.5}", e.value));
                ui.label(format!("{:.2e}", e.half));
                ui.label(note);
                ui.end_row();
            }
        });
}

/// What was kept or zeroed, the equations' error, the held-out
/// prediction, and the model.
fn notes(ui: &mut egui::Ui, rig: &RigFit) {
    let (f, id) = (&rig.fit, &rig.model);
    let mut excitation = id.excitation();
    excitation[..1].make_ascii_uppercase();
    ui.label(excitation + ".");
    if !id.kept_friction.is_empty() {
        ui.label(format!(
            "Not determined (the cart never moved faster than {} m/s for long): {}; kept from the scenario.",
            MOVING * COULOMB_SPEED,
            id.kept_friction.join(", ")
        ));
    }
    if !id.zeroed.is_empty() {
        ui.label(format!(
            "Fitted below zero within its interval, set to 0: {}.",
            id.zeroed.join(", ")
        ));
    }
    let r = f.residual;
    let held = f.holdout_residual.map_or(String::new(), |h| {
        format!(
            "; held out {:.2e} N, {:.2e} N·m, {:.2e} N·m",
            h[0], h[1], h[2]
        )
    });
    ui.label(format!(
        "Equation error (RMS), cart, joint 1, joint 2: fitted part {:.2e} N, {:.2e} N·m, {:.2e} N·m{held}.",
        r[0], r[1], r[2]
    ));
    prediction(ui, rig);
    let p = &id.params;
    ui.label(format!(
        "Model, given the scenario's m2 = {} kg and d1 = {} m: m0 = {:.4} kg, m1 = {:.4} kg, \
         l1 = {:.4} m, d2 = {:.4} m, I1 = {:.3e} kg·m², I2 = {:.3e} kg·m², b0 = {:.4} N·s/m, \
         c0 = {:.4} N, b1 = {:.2e} N·m·s, b2 = {:.2e} N·m·s.",
        p.m2, p.d1, p.m0, p.m1, p.l1, p.d2, p.i1, p.i2, p.b0, p.c0, p.b1, p.b2
    ));
}

/// The held-out part replayed on the model in windows, each from the
/// log's filtered state: median and worst RMS error per coordinate.
fn prediction(ui: &mut egui::Ui, rig: &RigFit) {
    let w = &rig.held;
    if w.is_empty() {
        ui.label("No held-out part to predict: the log is too short.");
        return;
    }
    let mut lines = vec![format!(
        "Prediction of the held-out part ({} windows of {WINDOW} s, each from the log's filtered state), RMS error:",
        w.len()
    )];
    let names = [("x", "m"), ("θ1", "rad"), ("θ2", "rad")];
    let sum = crate::rig::replay::summary(w).expect("not empty");
    for (c, ((name, unit), (median, worst))) in names.iter().zip(sum).enumerate() {
        lines.push(format!(
            "  {name}: median {median:.2e} {unit}, worst {:.2e} {unit} ({:.2}–{:.2} s)",
            worst.rms[c], worst.t.0, worst.t.1
        ));
    }
    ui.label(lines.join("\n"));
}

/// What the user chose.
enum Choice {
    Use,
    Close,
}

/// While compared: what is on screen, "Use as plant and believed model"
/// and Close (back to the scenario from before); once in use, Close.
fn buttons(ui: &mut egui::Ui, comparing: bool) -> Option<Choice> {
    let mut chosen = None;
    if comparing {
        ui.label(
            "On screen: the log is the ghost; the live run is the fitted model playing the \
             log's commands from the log's first state (a swinging double pendulum is \
             chaotic: the two part within seconds, the windows above show the prediction).",
        );
        ui.horizontal(|ui| {
            if ui
                .button("Use as plant and believed model")
                .on_hover_text(
                    "The scenario from before the drop, its controller and realism kept, with \
                     the fit as its plant and as the model its controller believes: the \
                     scorecard, Tune and the sweeps then run on this rig",
                )
                .clicked()
            {
                chosen = Some(Choice::Use);
            }
            if ui
                .button("Close")
                .on_hover_text("Back to the scenario from before the drop")
                .clicked()
            {
                chosen = Some(Choice::Close);
            }
        });
    } else {
        ui.label("In use: the running scenario's plant and believed model.");
        if ui.button("Close").clicked() {
            chosen = Some(Choice::Close);
        }
    }
    chosen
}
