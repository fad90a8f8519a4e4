//! Where the panels go. Wide: Parameters on the left, Status, Sweep,
//! Robustness or Tune on the right, each of a fixed width (content wraps; opening a section never
//! widens a panel). Narrow: each is a drawer over the scene, one at a time,
//! with a Close button, so the scene keeps its size.

use eframe::egui;

use super::frame_stats::FrameStats;
use super::params_panel;
use super::pool::Pool;
use super::robustness_panel::RobustnessPanel;
use super::session::Session;
use super::status_panel::StatusPanel;
use super::sweep_panel::SweepPanel;
use super::tune_panel::{TuneAction, TunePanel};

/// Panel widths (points) on a wide screen.
const PARAMS_WIDTH: f32 = 270.0;
const STATUS_WIDTH: f32 = 270.0;
const SWEEP_WIDTH: f32 = 470.0;
const ROBUSTNESS_WIDTH: f32 = 360.0;
const TUNE_WIDTH: f32 = 360.0;

/// The panel beside the scene on the right (one at a time).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Status,
    Sweep,
    Robustness,
    Tune,
}

impl Side {
    /// Every side panel, in the top bar's order.
    const ALL: [Side; 4] = [Side::Status, Side::Sweep, Side::Robustness, Side::Tune];

    /// Its toggle's and drawer's title.
    fn label(self) -> &'static str {
        match self {
            Side::Status => "Status",
            Side::Sweep => "Sweep",
            Side::Robustness => "Robustness",
            Side::Tune => "Tune",
        }
    }

    /// Its egui id and width on a wide screen.
    fn panel(self) -> (&'static str, f32) {
        match self {
            Side::Status => ("status", STATUS_WIDTH),
            Side::Sweep => ("sweep", SWEEP_WIDTH),
            Side::Robustness => ("robustness", ROBUSTNESS_WIDTH),
            Side::Tune => ("tune", TUNE_WIDTH),
        }
    }
}

/// One of the panels, wherever it goes.
#[derive(Clone, Copy)]
enum Panel {
    Parameters,
    Right(Side),
}

/// The panels around the scene: which are open, and those with state of
/// their own (the Parameters panel edits the session only).
pub struct Panels {
    params: bool,
    side: Option<Side>,
    status: StatusPanel,
    sweep: SweepPanel,
    robustness: RobustnessPanel,
    tune: TunePanel,
    /// Where the sweep's, the scorecard's and the search's runs go.
    pool: Pool,
}

impl Panels {
    /// Parameters and Status open, as a wide screen starts.
    pub fn new(status: StatusPanel, ctx: &egui::Context, workers: Option<usize>) -> Self {
        Self {
            pool: Pool::new(ctx, workers),
            params: true,
            side: Some(Side::Status),
            status,
            sweep: SweepPanel::default(),
            robustness: RobustnessPanel::default(),
            tune: TunePanel::default(),
        }
    }

    /// Every panel closed (a narrow screen starts so, and Close does it).
    pub fn close(&mut self) {
        self.params = false;
        self.side = None;
    }

    /// The panel toggles; on a narrow screen opening one closes the others
    /// (they are drawers over the scene).
    pub fn toggles(&mut self, ui: &mut egui::Ui, narrow: bool) {
        let mut params = self.params;
        if ui.toggle_value(&mut params, "Parameters").changed() {
            self.params = params;
            if narrow && params {
                self.side = None;
            }
        }
        for side in Side::ALL {
            let mut on = self.side == Some(side);
            if ui.toggle_value(&mut on, side.label()).changed() {
                self.side = on.then_some(side);
                if narrow && on {
                    self.params = false;
                }
            }
        }
    }

    /// The open panels beside the scene (wide screens).
    pub fn beside(&mut self, ui: &mut egui::Ui, session: &mut Session, stats: &FrameStats) {
        if self.params {
            egui::Panel::left("parameters")
                .resizable(false)
                .exact_size(PARAMS_WIDTH)
                .show(ui, |ui| {
                    self.contents(Panel::Parameters, &mut fixed(ui), session, stats)
                });
        }
        if let Some(side) = self.side {
            let (id, width) = side.panel();
            egui::Panel::right(id)
                .resizable(false)
                .exact_size(width)
                .show(ui, |ui| {
                    self.contents(Panel::Right(side), &mut fixed(ui), session, stats)
                });
        }
    }

    /// The open drawer (narrow screens), over `area` (the space between
    /// the top bar and the timeline).
    pub fn drawer(
        &mut self,
        ctx: &egui::Context,
        area: egui::Rect,
        session: &mut Session,
        stats: &FrameStats,
    ) {
        let (panel, title) = match (self.params, self.side) {
            (true, _) => (Panel::Parameters, "Parameters"),
            (false, Some(side)) => (Panel::Right(side), side.label()),
            (false, None) => return,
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
                        ui.strong(title);
                        close = ui.button("Close").clicked();
                    });
                    ui.separator();
                    self.contents(panel, ui, session, stats);
                });
            });
        if close {
            self.close();
        }
    }

    /// Hands the sweep's, the scorecard's and the search's replies back to
    /// them and their new requests to the pool, open or not.
    pub fn work_frame(&mut self, ctx: &egui::Context) {
        self.sweep.work_frame(&mut self.pool);
        self.robustness.work_frame(&mut self.pool);
        self.tune.work_frame(ctx, &mut self.pool);
        self.pool.pump(ctx);
    }

    /// The sweep's progress, for the browser tests.
    #[cfg(target_arch = "wasm32")]
    pub fn sweep_status(&self) -> Option<super::sweep_panel::SweepStatus> {
        self.sweep.status()
    }

    /// A panel's contents in a scroll area as wide as the panel.
    fn contents(
        &mut self,
        panel: Panel,
        ui: &mut egui::Ui,
        session: &mut Session,
        stats: &FrameStats,
    ) {
        let w = content_width(ui);
        egui::ScrollArea::vertical()
            .auto_shrink([false, false])
            .max_width(w)
            .show(ui, |ui| match panel {
                Panel::Parameters => parameters(ui, session),
                Panel::Right(Side::Status) => self.status.ui(ui, session, stats),
                Panel::Right(Side::Sweep) => {
                    if let Some(scn) = self.sweep.ui(ui, session.scenario(), &mut self.pool) {
                        session.load(scn);
                    }
                }
                Panel::Right(Side::Robustness) => {
                    if let Some(scn) = self.robustness.ui(ui, session.scenario(), &mut self.pool) {
                        session.load(scn);
                    }
                }
                Panel::Right(Side::Tune) => {
                    match self.tune.ui(ui, session.scenario(), &mut self.pool) {
                        Some(TuneAction::Apply(scn)) => session.load(scn),
                        Some(TuneAction::Ghost(scn)) => session.edit_ghost(|ghost, _| {
                            *ghost = Some(scn);
                            true
                        }),
                        None => {}
                    }
                }
            });
    }
}

/// The Parameters panel: the edited scenario, then the ghost's.
fn parameters(ui: &mut egui::Ui, session: &mut Session) {
    let invalid = session.invalid().cloned();
    session.edit_scenario(|scn| params_panel::show(ui, scn, invalid.as_ref()));
    if session.scrubbed().is_some() && session.edited() != session.scenario() {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            "Scrubbing: new gains apply with Continue from here (other changes with Reset).",
        );
    }
    session.edit_ghost(|ghost, edit| params_panel::ghost(ui, ghost, edit, invalid.as_ref()));
}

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
