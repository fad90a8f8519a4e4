//! The top bar: one row. Wide: the panel toggles, transport, Push, share
//! and file buttons. Narrow: a menu holding the panels, Push, share and
//! file, then the transport. Nothing in it changes size, so nothing moves.

use eframe::egui;

use super::{DipcApp, Side};

impl DipcApp {
    /// Copy link and reset-to-defaults.
    fn share_bar(&mut self, ui: &mut egui::Ui) {
        if ui
            .button("Copy link")
            .on_hover_text("The whole scenario and speed, encoded in the URL fragment")
            .clicked()
        {
            #[cfg(target_arch = "wasm32")]
            let url = format!("{}{}", super::web::page_url(), self.session.link());
            #[cfg(not(target_arch = "wasm32"))]
            let url = self.session.link();
            ui.ctx().copy_text(url);
        }
        if ui
            .button("Defaults")
            .on_hover_text("Reset every value to the paper's scenario")
            .clicked()
        {
            self.session.reset_to_defaults();
        }
    }

    fn push_button(&mut self, ui: &mut egui::Ui) {
        if ui
            .button("Push")
            .on_hover_text(
                "A 0.05 N·s horizontal impulse at link 2's tip (drag a body for your own)",
            )
            .clicked()
        {
            self.session.push();
        }
    }

    /// The panel toggles; on a narrow screen opening one closes the others
    /// (they are drawers over the scene).
    fn panel_toggles(&mut self, ui: &mut egui::Ui, narrow: bool) {
        let mut params = self.show_params;
        if ui.toggle_value(&mut params, "Parameters").changed() {
            self.show_params = params;
            if narrow && params {
                self.side = None;
            }
        }
        for (side, label) in [(Side::Status, "Status"), (Side::Sweep, "Sweep")] {
            let mut on = self.side == Some(side);
            if ui.toggle_value(&mut on, label).changed() {
                self.side = on.then_some(side);
                if narrow && on {
                    self.show_params = false;
                }
            }
        }
    }

    pub(super) fn top_bar(&mut self, ui: &mut egui::Ui, narrow: bool) {
        ui.horizontal(|ui| {
            if narrow {
                ui.menu_button("Menu", |ui| {
                    self.panel_toggles(ui, narrow);
                    ui.separator();
                    self.push_button(ui);
                    self.share_bar(ui);
                    self.files.ui(ui, &self.session);
                });
            } else {
                ui.strong("dipc");
                ui.separator();
                self.panel_toggles(ui, narrow);
                ui.separator();
            }
            self.transport(ui, narrow);
            if !narrow {
                self.push_button(ui);
                ui.separator();
                self.share_bar(ui);
                ui.separator();
                self.files.ui(ui, &self.session);
            }
        });
        if !self.session.notice().is_empty() {
            let mut dismiss = false;
            ui.horizontal_wrapped(|ui| {
                ui.colored_label(ui.visuals().warn_fg_color, self.session.notice().join("; "));
                dismiss = ui.button("Dismiss").clicked();
            });
            if dismiss {
                self.session.dismiss_notice();
            }
        }
    }

    fn transport(&mut self, ui: &mut egui::Ui, narrow: bool) {
        let s = &mut self.session;
        let r = super::controls::show(ui, s.is_playing(), s.speed(), s.off_pace(), narrow);
        if let Some(speed) = r.speed {
            s.set_speed(speed);
        }
        if r.toggle_play {
            s.toggle_play();
        }
        if r.step {
            s.step();
        }
        if r.reset {
            s.restart();
        }
    }
}
