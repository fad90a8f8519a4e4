//! Where the panels go. Wide: Parameters on the left, Status, Sweep,
//! Robustness or Tune on the right, all four of one fixed width, so
//! switching between them never resizes the scene (content wraps;
//! opening a section never widens a panel). Narrow: each is a drawer over
//! the scene, one at a time, with a Close button, so the scene keeps its
//! size. Each panel is a [`Panel`] owning its own state.

use eframe::egui;

use crate::app::pool::Pool;
use crate::app::session::Session;
use crate::app::view::frame_stats::FrameStats;

use panel::{Panel, PanelCtx};
use params::ParamsPanel;
use robustness::RobustnessPanel;
use status::StatusPanel;
use sweep::SweepPanel;
use tune::TunePanel;

mod panel;
mod params;
mod robustness;
mod status;
pub mod sweep;
mod tune;

/// A metric's name as the app's fonts draw it: the metric table's label
/// up to its formula ("actuators' work"; egui's fonts have no dotted ẋ
/// or θ̇, which came out as boxes).
pub fn metric_name(m: &crate::sim::metric_table::MetricRow) -> &'static str {
    m.label.split(" ∫").next().unwrap_or(m.label)
}

/// The Parameters panel's width on a wide screen (points).
const LEFT_WIDTH: f32 = 270.0;
/// Every right panel's width on a wide screen (points): the sweep's heat
/// map and the scorecard's bars fit it, and the scene keeps its size
/// whichever is open.
const RIGHT_WIDTH: f32 = 360.0;

/// The panel beside the scene on the right (one at a time).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    Status,
    Sweep,
    Robustness,
    Tune,
}

impl Side {
    /// Every side panel, in the top bar's order.
    const ALL: [Side; 4] = [Side::Status, Side::Sweep, Side::Robustness, Side::Tune];
}

/// One of the panels, wherever it goes.
#[derive(Clone, Copy)]
enum Slot {
    Parameters,
    Right(Side),
}

/// The panels around the scene: which are open, each panel's own state,
/// and the pool their runs go to.
pub struct Panels {
    params_open: bool,
    side: Option<Side>,
    params: ParamsPanel,
    status: StatusPanel,
    sweep: SweepPanel,
    robustness: RobustnessPanel,
    tune: TunePanel,
    /// Where the sweep's, the scorecard's and the search's runs go.
    pool: Pool,
}

impl Panels {
    /// Parameters and Status open, as a wide screen starts; the Status
    /// panel names the graphics `backend`.
    pub fn new(
        backend: String,
        ctx: &egui::Context,
        workers: Option<usize>,
        software: bool,
    ) -> Self {
        Self {
            pool: Pool::new(ctx, workers, software),
            params_open: true,
            side: Some(Side::Status),
            params: ParamsPanel,
            status: StatusPanel::new(backend),
            sweep: SweepPanel::default(),
            robustness: RobustnessPanel::default(),
            tune: TunePanel::default(),
        }
    }

    /// The panel in `slot`, and the pool beside it.
    fn split(&mut self, slot: Slot) -> (&mut dyn Panel, &mut Pool) {
        let panel: &mut dyn Panel = match slot {
            Slot::Parameters => &mut self.params,
            Slot::Right(Side::Status) => &mut self.status,
            Slot::Right(Side::Sweep) => &mut self.sweep,
            Slot::Right(Side::Robustness) => &mut self.robustness,
            Slot::Right(Side::Tune) => &mut self.tune,
        };
        (panel, &mut self.pool)
    }

    /// The name of the panel in `slot`.
    fn name(&mut self, slot: Slot) -> &'static str {
        self.split(slot).0.name()
    }

    /// Every panel closed (a narrow screen starts so, and Close does it).
    pub fn close(&mut self) {
        self.params_open = false;
        self.side = None;
    }

    /// Status opened (a rig log's fit is in it); on a narrow screen the
    /// only drawer.
    pub fn show_status(&mut self, narrow: bool) {
        self.side = Some(Side::Status);
        if narrow {
            self.params_open = false;
        }
    }

    /// The panel toggles; on a narrow screen opening one closes the others
    /// (they are drawers over the scene).
    pub fn toggles(&mut self, ui: &mut egui::Ui, narrow: bool) {
        let mut params = self.params_open;
        if ui
            .toggle_value(&mut params, self.name(Slot::Parameters))
            .changed()
        {
            self.params_open = params;
            if narrow && params {
                self.side = None;
            }
        }
        for side in Side::ALL {
            let mut on = self.side == Some(side);
            if ui
                .toggle_value(&mut on, self.name(Slot::Right(side)))
                .changed()
            {
                self.side = on.then_some(side);
                if narrow && on {
                    self.params_open = false;
                }
            }
        }
    }

    /// The open panels beside the scene (wide screens).
    pub fn beside(&mut self, ui: &mut egui::Ui, session: &mut Session, stats: &FrameStats) {
        if self.params_open {
            let (id, width) = self.place(Slot::Parameters);
            egui::Panel::left(id)
                .resizable(false)
                .exact_size(width)
                .show(ui, |ui| {
                    self.contents(Slot::Parameters, &mut fixed(ui), session, stats)
                });
        }
        if let Some(side) = self.side {
            let (id, width) = self.place(Slot::Right(side));
            egui::Panel::right(id)
                .resizable(false)
                .exact_size(width)
                .show(ui, |ui| {
                    self.contents(Slot::Right(side), &mut fixed(ui), session, stats)
                });
        }
    }

    /// The egui id and the wide screen's width of the panel in `slot`.
    fn place(&mut self, slot: Slot) -> (String, f32) {
        let width = match slot {
            Slot::Parameters => LEFT_WIDTH,
            Slot::Right(_) => RIGHT_WIDTH,
        };
        (self.name(slot).to_lowercase(), width)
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
        let slot = match (self.params_open, self.side) {
            (true, _) => Slot::Parameters,
            (false, Some(side)) => Slot::Right(side),
            (false, None) => return,
        };
        let title = self.name(slot);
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
                    self.contents(slot, ui, session, stats);
                });
            });
        if close {
            self.close();
        }
    }

    /// Hands the sweep's, the scorecard's and the search's replies back to
    /// them and their new requests to the pool, open or not, and the
    /// session's plans (a costly method's, made off this thread).
    pub fn work_frame(&mut self, ctx: &egui::Context, session: &mut Session) {
        // Replies first, so the panels take them this frame (and the next
        // frame, which the pool asks for, draws them).
        self.pool.pump(ctx);
        session.plan_frame(&mut self.pool);
        for side in Side::ALL {
            let (panel, pool) = self.split(Slot::Right(side));
            panel.work_frame(ctx, pool, session);
        }
    }

    /// The frame period the pool asks for now, if any ([`Pool::pace`]).
    pub fn pace(&self) -> Option<std::time::Duration> {
        self.pool.pace()
    }

    /// The sweep's progress, for the browser tests.
    #[cfg(target_arch = "wasm32")]
    pub fn sweep_status(&self) -> Option<crate::app::pool::batch::Status> {
        self.sweep.status()
    }

    /// A panel's contents in a scroll area as wide as the panel.
    fn contents(
        &mut self,
        slot: Slot,
        ui: &mut egui::Ui,
        session: &mut Session,
        stats: &FrameStats,
    ) {
        let w = content_width(ui);
        let (panel, pool) = self.split(slot);
        let mut cx = PanelCtx {
            session,
            stats,
            pool,
        };
        egui::ScrollArea::vertical()
            .auto_shrink([false, false])
            .max_width(w)
            .show(ui, |ui| panel.show(ui, &mut cx));
    }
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
