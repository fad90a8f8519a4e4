//! The status panel: what the controller is doing and why it will switch
//! next, the energies, and the run's peaks so far.

use eframe::egui;

use crate::model::{energy, impulse, Params};

use super::live::Live;

pub fn show(ui: &mut egui::Ui, live: &Live, params: &Params) {
    let c = live.controller();
    let s = live.state();
    let m = live.metrics();
    egui::Grid::new("status")
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            let mut line = |k: &str, v: String| {
                ui.label(k);
                ui.label(v);
                ui.end_row();
            };
            line("t", format!("{:.3} s", live.t()));
            line("mode", c.current().as_str().to_owned());
            line("manoeuvres", c.maneuvers().len().to_string());
            line("E2", format!("{:.4} J", energy::e2(params, s)));
            line("E2T", format!("{:.4} J", c.e2_target()));
            line(
                "lost if link 1 stopped now (eq. 19)",
                format!("{:.4} J", -impulse::stop_energy_change(params, s)),
            );
            line("peak |u1| so far", format!("{:.1} N", m.max_abs_u1));
            line("peak |u2| so far", format!("{:.1} N·m", m.max_abs_u2));
            line("max cart travel", format!("{:.3} m", m.max_abs_x));
            line(
                "LQR since",
                m.t_lqr.map_or("—".to_owned(), |t| format!("{t:.3} s")),
            );
        });
    ui.label(egui::RichText::new(format!("Next: {}", c.next_switch())).italics());
    if let Some(f) = &live.failure {
        ui.colored_label(ui.visuals().error_fg_color, format!("Run paused — {f}"));
    }
}
