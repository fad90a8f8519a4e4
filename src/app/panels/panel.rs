//! What every panel beside the scene (or drawer over it) is, as
//! egui_demo_lib's `Demo` and `View` are: a name and its
//! contents drawn from what the frame hands it. A new panel is one struct
//! owning its state and one line in `Panels`.

use eframe::egui;

use crate::app::pool::Pool;
use crate::app::session::Session;
use crate::app::view::frame_stats::FrameStats;

/// What a panel is handed each frame.
pub struct PanelCtx<'a> {
    /// The run: read it, and change it only through its methods.
    pub session: &'a mut Session,
    /// How long the frames take (the Status panel's About).
    pub stats: &'a FrameStats,
    /// Where the sweep's cells, the scorecard's runs and the search's
    /// parts go.
    pub pool: &'a mut Pool,
}

/// A panel: its title and its contents.
pub trait Panel {
    /// Its toggle's and drawer's title (and, in lower case, its egui id).
    fn name(&self) -> &'static str;

    /// Its contents.
    fn show(&mut self, ui: &mut egui::Ui, cx: &mut PanelCtx<'_>);

    /// Once per frame, open or not: books what the pool answered (and may
    /// ask it more about the running `session`).
    fn work_frame(&mut self, _ctx: &egui::Context, _pool: &mut Pool, _session: &Session) {}
}
