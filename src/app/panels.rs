//! Where the panels go. Wide: Parameters on the left, Status or Sweep on
//! the right, each of a fixed width (content wraps; opening a section never
//! widens a panel). Narrow: each is a drawer over the scene, one at a time,
//! with a Close button, so the scene keeps its size. The timeline is at the
//! bottom (two rows when narrow).

use eframe::egui;

use super::{params_panel, timeline, DipcApp, Side};

/// Panel widths (points) on a wide screen.
const PARAMS_WIDTH: f32 = 270.0;
const STATUS_WIDTH: f32 = 270.0;
const SWEEP_WIDTH: f32 = 470.0;

/// The width of a panel's scroll area: the panel's (a fixed scroll bar
/// would appear beside the content once it scrolls and widen the panel).
fn content_width(ui: &mut egui::Ui) -> f32 {
    // Floating bars are drawn over the content's edge and take no room.
    ui.spacing_mut().scroll = egui::style::ScrollStyle::floating();
    ui.available_width()
}

/// A child filling the panel whose size the panel never sees: egui lets
/// a collapsing section's body reach a few points past its parent, which
/// would otherwise widen (and shift) a fixed-width panel.
fn fixed(ui: &mut egui::Ui) -> egui::Ui {
    ui.new_child(egui::UiBuilder::new().max_rect(ui.available_rect_before_wrap()))
}

impl DipcApp {
    pub(super) fn side_panels(&mut self, ui: &mut egui::Ui) {
        if self.show_params {
            egui::Panel::left("parameters")
                .resizable(false)
                .exact_size(PARAMS_WIDTH)
                .show(ui, |ui| self.params_panel(&mut fixed(ui)));
        }
        match self.side {
            Some(Side::Status) => {
                egui::Panel::right("status")
                    .resizable(false)
                    .exact_size(STATUS_WIDTH)
                    .show(ui, |ui| self.status_panel(&mut fixed(ui)));
            }
            Some(Side::Sweep) => {
                egui::Panel::right("sweep")
                    .resizable(false)
                    .exact_size(SWEEP_WIDTH)
                    .show(ui, |ui| self.sweep_panel(&mut fixed(ui)));
            }
            None => {}
        }
    }

    /// The open drawer (narrow screens), over `area` (the space between
    /// the top bar and the timeline).
    pub(super) fn drawers(&mut self, ctx: &egui::Context, area: egui::Rect) {
        let which = if self.show_params {
            "Parameters"
        } else {
            match self.side {
                Some(Side::Status) => "Status",
                Some(Side::Sweep) => "Sweep",
                None => return,
            }
        };
        let width = area.width().min(420.0);
        let mut close = false;
        egui::Area::new(egui::Id::unique("drawer"))
            .order(egui::Order::Foreground)
            .fixed_pos(area.min)
            .show(ctx, |ui| {
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    let inner = area.height() - 2.0 * ui.spacing().window_margin.topf() - 4.0;
                    ui.set_width(width - 16.0);
                    ui.set_height(inner);
                    ui.horizontal(|ui| {
                        ui.strong(which);
                        close = ui.button("Close").clicked();
                    });
                    ui.separator();
                    match which {
                        "Parameters" => self.params_panel(ui),
                        "Status" => self.status_panel(ui),
                        _ => self.sweep_panel(ui),
                    }
                });
            });
        if close {
            self.show_params = false;
            self.side = None;
        }
    }

    fn sweep_panel(&mut self, ui: &mut egui::Ui) {
        let w = content_width(ui);
        let load = egui::ScrollArea::vertical()
            .auto_shrink([false, false])
            .max_width(w)
            .show(ui, |ui| self.sweep.ui(ui, self.session.scenario()))
            .inner;
        if let Some(scn) = load {
            self.session.load(scn);
        }
    }

    fn params_panel(&mut self, ui: &mut egui::Ui) {
        let w = content_width(ui);
        egui::ScrollArea::vertical()
            .auto_shrink([false, false])
            .max_width(w)
            .show(ui, |ui| {
                let s = &mut self.session;
                let invalid = s.invalid_reason().map(str::to_owned);
                s.edit_scenario(|scn| params_panel::show(ui, scn, invalid.as_deref()));
                if s.scrubbed().is_some() && s.edited() != s.scenario() {
                    ui.colored_label(
                        ui.visuals().warn_fg_color,
                        "Scrubbing: new gains apply with Continue from here (other changes with Reset).",
                    );
                }
                s.edit_ghost(|ghost, edit| {
                    params_panel::ghost(ui, ghost, edit, invalid.as_deref())
                });
            });
    }

    fn status_panel(&mut self, ui: &mut egui::Ui) {
        let w = content_width(ui);
        egui::ScrollArea::vertical()
            .auto_shrink([false, false])
            .max_width(w)
            .show(ui, |ui| self.status.ui(ui, &mut self.session, &self.stats));
    }

    pub(super) fn timeline(&mut self, ui: &mut egui::Ui, narrow: bool) {
        let s = &mut self.session;
        let live = s.live();
        let act = timeline::show(
            ui,
            live.trace(),
            s.scrubbed(),
            live.t(),
            live.earliest_restart(),
            narrow,
        );
        if let Some(scrub) = act.scrub {
            s.scrub_to(scrub);
        }
        if act.continue_here {
            s.continue_here();
        }
    }
}
