//! The Status panel: a dropped rig log's fit (while there is one), the
//! instant on screen (and the ghost's) with the achieved speed, "The
//! controller, live" with lesson mode, and About (the version, the
//! graphics backend and the frame time).

use eframe::egui;

use crate::app::pool::Pool;
use crate::app::session::Session;
use crate::app::view::frame_stats::FrameStats;

use super::panel::{Panel, PanelCtx};

mod balance;
mod controller;
mod instant;
mod maneuvers;
mod rig_fit;
mod table;

/// The Status panel's own state: what it reports about the machine, and
/// the largest push the balance takes.
pub struct StatusPanel {
    /// The graphics backend wgpu chose (WebGPU, WebGL2/GL, Vulkan, …).
    backend: String,
    balance: balance::Balance,
    maneuvers: maneuvers::Maneuvers,
    rig_fit: rig_fit::RigFitView,
}

impl Panel for StatusPanel {
    fn name(&self) -> &'static str {
        "Status"
    }

    fn show(&mut self, ui: &mut egui::Ui, cx: &mut PanelCtx<'_>) {
        self.ui(ui, cx.session, cx.stats);
    }

    /// The largest push follows the running scenario.
    fn work_frame(&mut self, _ctx: &egui::Context, pool: &mut Pool, session: &Session) {
        self.balance.work_frame(pool, session);
    }
}

impl StatusPanel {
    /// A panel naming `backend` in its About section.
    pub fn new(backend: String) -> Self {
        Self {
            backend,
            balance: balance::Balance::default(),
            maneuvers: maneuvers::Maneuvers::default(),
            rig_fit: rig_fit::RigFitView::default(),
        }
    }

    /// The panel's contents (lesson mode and the rig fit's use are what
    /// it changes).
    fn ui(&mut self, ui: &mut egui::Ui, session: &mut Session, stats: &FrameStats) {
        self.rig_fit.show(ui, session);
        let shown = session.shown();
        let ghost = session.ghost_shown();
        instant::show(
            ui,
            session.live(),
            &shown,
            ghost.as_ref(),
            session.scenario(),
        );
        // Always one line, so the rows below never move under a pointer
        // when the pace changes.
        let chosen = session.speed();
        let (pace, warn) = if !session.is_playing() {
            (format!("paused (chosen speed {chosen:.2}×)"), false)
        } else if session.guided() {
            (
                format!("slowed to show each switch (chosen {chosen:.2}×)"),
                true,
            )
        } else if let Some(a) = session.off_pace() {
            (format!("playing at {a:.2}× (chosen {chosen:.2}×)"), true)
        } else {
            (format!("playing at {chosen:.2}×"), false)
        };
        let color = if warn {
            ui.visuals().warn_fg_color
        } else {
            ui.visuals().weak_text_color()
        };
        ui.colored_label(color, pace);
        ui.separator();
        egui::CollapsingHeader::new("The controller, live")
            .default_open(false)
            .show(ui, |ui| {
                let p = &session.scenario().params;
                controller::show(ui, session.live(), p, &shown.state);
                let mut lesson = session.lesson();
                ui.checkbox(&mut lesson, "lesson: pause before each brake")
                    .on_hover_text(
                        "Pauses just before a brake starts, with a one-line explanation",
                    );
                session.set_lesson(lesson);
                egui::CollapsingHeader::new("Manoeuvres: eq. (19) and (22) beside the measured")
                    .default_open(false)
                    .show(ui, |ui| self.maneuvers.show(ui, session));
            });
        egui::CollapsingHeader::new("The balance under a push")
            .default_open(false)
            .show(ui, |ui| self.balance.show(ui, session));
        ui.separator();
        self.about(ui, stats);
    }

    /// Closed by default: the backend and timings differ from machine to
    /// machine (and stay out of UI snapshots).
    fn about(&self, ui: &mut egui::Ui, stats: &FrameStats) {
        egui::CollapsingHeader::new("About")
            .default_open(false)
            .show(ui, |ui| {
                ui.label(format!("dipc v{}", crate::VERSION));
                ui.label(format!("Graphics: {}", self.backend));
                if let Some(ms) = stats.median_ms() {
                    ui.label(format!(
                        "Frame CPU: {ms:.2} ms (median of {})",
                        stats.measured()
                    ));
                }
                ui.label("Impulse-momentum swing-up of a double inverted pendulum on a cart.");
            });
    }
}
