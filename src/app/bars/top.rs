//! The top bar: one row. Wide: the panel toggles, transport, Push, share
//! and file buttons. Narrow: a menu holding the panels, Push, share and
//! file, then the transport. Nothing in it changes size, so nothing moves.
//! Under it, what a share link or an import could not restore.

use eframe::egui;

use crate::app::io::files::FilesMenu;
use crate::app::panels::Panels;
use crate::app::session::Session;

use super::transport;

/// The bar and the notice under it. It keeps no state: the toggles are
/// the panels', the File menu its own.
pub fn show(
    ui: &mut egui::Ui,
    narrow: bool,
    session: &mut Session,
    panels: &mut Panels,
    files: &mut FilesMenu,
) {
    ui.horizontal(|ui| {
        if narrow {
            ui.menu_button("Menu", |ui| {
                panels.toggles(ui, narrow);
                ui.separator();
                push_button(ui, session);
                share_bar(ui, session);
                files.ui(ui, session);
            });
        } else {
            ui.strong("dipc");
            ui.separator();
            panels.toggles(ui, narrow);
            ui.separator();
        }
        transport(ui, session, narrow);
        if !narrow {
            push_button(ui, session);
            ui.separator();
            share_bar(ui, session);
            ui.separator();
            files.ui(ui, session);
        }
    });
    notice(ui, session);
}

/// Copy link and reset-to-defaults.
fn share_bar(ui: &mut egui::Ui, session: &mut Session) {
    if ui
        .button("Copy link")
        .on_hover_text("The whole scenario and speed, encoded in the URL fragment")
        .clicked()
    {
        #[cfg(target_arch = "wasm32")]
        let url = format!("{}{}", crate::app::io::page::page_url(), session.link());
        #[cfg(not(target_arch = "wasm32"))]
        let url = session.link();
        ui.ctx().copy_text(url);
    }
    if ui
        .button("Defaults")
        .on_hover_text("Reset every value to the paper's scenario")
        .clicked()
    {
        session.reset_to_defaults();
    }
}

fn push_button(ui: &mut egui::Ui, session: &mut Session) {
    if ui
        .button("Push")
        .on_hover_text("A 0.05 N·s horizontal impulse at link 2's tip (drag a body for your own)")
        .clicked()
    {
        session.push();
    }
}

/// Play/pause, step, reset and speed, applied to the session.
fn transport(ui: &mut egui::Ui, session: &mut Session, narrow: bool) {
    let (playing, speed) = (session.is_playing(), session.speed());
    let pace = (session.off_pace(), session.guided());
    let r = transport::show(ui, playing, speed, pace, narrow);
    if let Some(speed) = r.speed {
        session.set_speed(speed);
    }
    if r.toggle_play {
        session.toggle_play();
    }
    if r.step {
        session.step();
    }
    if r.reset {
        session.reset();
    }
}

/// What a share link or an import could not restore, until dismissed.
fn notice(ui: &mut egui::Ui, session: &mut Session) {
    if session.notice().is_empty() {
        return;
    }
    let mut dismiss = false;
    ui.horizontal_wrapped(|ui| {
        ui.colored_label(ui.visuals().warn_fg_color, session.notice().join("; "));
        dismiss = ui.button("Dismiss").clicked();
    });
    if dismiss {
        session.dismiss_notice();
    }
}
