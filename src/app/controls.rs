//! Transport controls: play/pause, single step, reset, speed; and their
//! keyboard shortcuts (space, R, →).

use eframe::egui;

/// What the user asked for this frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Requests {
    pub toggle_play: bool,
    pub step: bool,
    pub reset: bool,
}

pub fn show(ui: &mut egui::Ui, playing: bool, speed: &mut f64) -> Requests {
    let mut r = Requests::default();
    ui.horizontal_wrapped(|ui| {
        let label = if playing { "Pause" } else { "Play" };
        r.toggle_play |= ui.button(label).on_hover_text("space").clicked();
        r.step |= ui
            .button("Step")
            .on_hover_text("→: one integrator step")
            .clicked();
        r.reset |= ui
            .button("Reset")
            .on_hover_text("R: back to the initial state")
            .clicked();
        ui.add(
            egui::Slider::new(speed, 0.05..=4.0)
                .logarithmic(true)
                .text("speed")
                .suffix("×"),
        );
    });
    if !ui.ctx().egui_wants_keyboard_input() {
        ui.input(|i| {
            r.toggle_play |= i.key_pressed(egui::Key::Space);
            r.reset |= i.key_pressed(egui::Key::R);
            r.step |= i.key_pressed(egui::Key::ArrowRight);
        });
    }
    r
}
