//! The eframe application: controls, parameters, status, the wgpu scene
//! and live plots. It reads the simulation and never computes physics.
//!
//! `DipcApp` lays the parts out around one `Session` (the model: the run
//! every part reads and steers): `bars/` above and below, `io/` for files
//! and the browser page, `panels/` beside the scene (each a `Panel` owning
//! its state), `view/` in the middle, `session/` itself, and `pool/` for
//! the work off the UI thread. In that order each folder imports only
//! folders after it.

pub mod bare;
mod bars;
mod consts;
mod io;
mod panels;
mod pool;
pub mod scenario;
mod session;
mod view;
#[cfg(target_arch = "wasm32")]
pub mod web;

use eframe::egui;

/// The share links' codec lives in the core (`dipc simulate --scenario` reads links too).
pub use crate::sim::share;
pub use scenario::{Preset, Scenario};
pub use session::instant::{Scrub, Shown};
pub use session::live::Live;
pub use session::marks::Mark;
pub use view::caption::caption;
pub use view::Layout;

use bars::{timeline, top};
use consts::{DEFAULT_SPEED, NARROW, SPEED_RANGE};
use io::files::FilesMenu;
use panels::Panels;
use session::Session;
use view::frame_stats::FrameStats;
use view::CentralView;

/// Why the app could not start.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    #[error("dipc needs the wgpu renderer, but eframe started without it")]
    NoWgpu,
    #[error("the default scenario is invalid: {0}")]
    Scenario(String),
}

/// Start-up choices.
#[derive(Clone, Debug, PartialEq)]
pub struct StartOptions {
    /// Playback speed (simulated seconds per second), clamped to
    /// `consts::SPEED_RANGE`; default `consts::DEFAULT_SPEED`.
    pub speed: f64,
    /// Show the whole run in the plots instead of the last
    /// `consts::PLOT_WINDOW` seconds.
    pub whole_run: bool,
    /// A share link's fragment (`#v1&…`) to restore; it overrides `speed`.
    pub link: Option<String>,
    /// Panic on the tenth frame (`?panic-test=1`): lets the browser test
    /// check that a panic is shown in the page.
    pub panic_test: bool,
    /// Where native exports are written (None: the working directory).
    /// The native entry reads `DIPC_EXPORT_DIR` once, before the app starts.
    pub export_dir: Option<std::path::PathBuf>,
    /// At most this many workers for sweeps, scorecards and searches
    /// (`?workers=N`; 0: on the UI thread; None: one per core).
    pub workers: Option<usize>,
    /// Guide the first swing-up: every switch held on screen with its
    /// caption (`?guide=0` turns it off).
    pub guide: bool,
}

impl Default for StartOptions {
    fn default() -> Self {
        Self {
            speed: DEFAULT_SPEED,
            whole_run: false,
            link: None,
            panic_test: false,
            export_dir: None,
            workers: None,
            guide: true,
        }
    }
}

/// Top-level app state, laid out as egui's demos are: the run is one
/// `Session` that every part reads and steers, and each panel is a struct
/// owning only its own state.
pub struct DipcApp {
    session: Session,
    /// The panels beside the scene (or drawers over it) and their toggles.
    panels: Panels,
    central: CentralView,
    files: FilesMenu,
    stats: FrameStats,
    /// Panic on the tenth frame (see [`StartOptions::panic_test`]).
    panic_test: bool,
    /// The last frame asked for the next one after a gap ([`pool::Pool::pace`]).
    paced: bool,
}

impl DipcApp {
    /// The app with the default start-up choices.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Result<Self, StartError> {
        Self::with_options(cc, StartOptions::default())
    }

    /// As [`DipcApp::new`], with start-up choices (the web page reads them
    /// from its query string, e.g. `?speed=4&window=all`).
    pub fn with_options(
        cc: &eframe::CreationContext<'_>,
        start: StartOptions,
    ) -> Result<Self, StartError> {
        let render_state = cc.wgpu_render_state.as_ref().ok_or(StartError::NoWgpu)?;
        crate::render::SceneRenderer::install(render_state);
        let info = render_state.adapter.get_info();
        // SwiftShader, llvmpipe: every frame is drawn on the CPU.
        let software = info.device_type == egui_wgpu::wgpu::DeviceType::Cpu;
        let mut backend = if info.name.is_empty() {
            format!("{:?}", info.backend)
        } else {
            format!("{:?} ({})", info.backend, info.name)
        };
        if software {
            backend.push_str(", a software rasteriser: while runs are out, frames are paced");
        }
        let speed = start.speed.clamp(*SPEED_RANGE.start(), *SPEED_RANGE.end());
        let mut session =
            Session::new(start.link.as_deref(), speed).map_err(StartError::Scenario)?;
        if start.guide {
            session.guide_first_swing_up();
        }
        Ok(Self {
            session,
            panels: Panels::new(backend, &cc.egui_ctx, start.workers, software),
            stats: FrameStats::default(),
            central: CentralView::new(start.whole_run),
            panic_test: start.panic_test,
            paced: false,
            files: FilesMenu::new(start.export_dir),
        })
    }

    /// The scenario being simulated.
    pub fn scenario(&self) -> &Scenario {
        self.session.scenario()
    }

    /// The scenario the controls show (it may be invalid, and then differs
    /// from [`DipcApp::scenario`]).
    pub fn edited(&self) -> &Scenario {
        self.session.edited()
    }

    /// The running simulation (for tests and exports).
    pub fn live(&self) -> &Live {
        self.session.live()
    }

    /// Whether the run plays (it pauses at a failure, a scrub or a lesson).
    pub fn is_playing(&self) -> bool {
        self.session.is_playing()
    }

    /// The chosen playback speed.
    pub fn speed(&self) -> f64 {
        self.session.speed()
    }

    /// The instant on screen (the scrubbed sample or the live state).
    pub fn shown(&self) -> Shown {
        self.session.shown()
    }

    /// Where the title, caption, scene and plots were drawn last frame.
    pub fn layout(&self) -> &Layout {
        self.central.layout()
    }

    /// The running scenario's perturbations: its own and the user's pushes
    /// and drags (a drag still held has an infinite end).
    pub fn perturbations(&self) -> &[crate::sim::Perturbation] {
        self.session.perturbations()
    }

    /// The perturbations as the plots mark them.
    pub fn marks(&self) -> Vec<Mark> {
        self.session.marks()
    }

    /// Whether the scene's view is the automatic fit (not zoomed or panned).
    pub fn view_is_auto(&self) -> bool {
        self.central.view_is_auto()
    }

    /// Median CPU time of the recent frames (ms), as eframe measures it.
    pub fn frame_cpu_ms(&self) -> Option<f64> {
        self.stats.median_ms()
    }

    /// Why the edited scenario is not simulated, if it is invalid.
    pub fn invalid_reason(&self) -> Option<&str> {
        self.session.invalid_reason()
    }

    /// The ghost run, if one is on.
    pub fn ghost(&self) -> Option<&Live> {
        self.session.ghost()
    }

    /// The ghost's scenario, if a ghost is on.
    pub fn ghost_scenario(&self) -> Option<&Scenario> {
        self.session.ghost_scenario()
    }

    /// The share link's fragment for the running scenario and speed.
    pub fn link(&self) -> String {
        self.session.link()
    }

    /// The scrubbed instant, if the timeline is away from the live run.
    pub fn scrubbed(&self) -> Option<f64> {
        self.session.scrubbed()
    }

    /// While a start waits for its method's plan (made on a worker): how
    /// far it is (0–1) and whose it is ("the optimal swing-up").
    pub fn planning(&self) -> Option<(f64, String)> {
        self.session.planning()
    }

    /// Wall time (s) the last start waited for its plan, if it waited.
    pub fn planned_in(&self) -> Option<f64> {
        self.session.planned_in()
    }

    /// Messages from restoring a share link.
    pub fn notice(&self) -> &[String] {
        self.session.notice()
    }

    /// Loads a `.json` scenario, replays a `.csv` trajectory or fits a
    /// rig log, as a drop does; returns what happened, or why not (naming
    /// the key, or the row and column).
    pub fn import_file(&mut self, name: &str, bytes: &[u8]) -> String {
        io::files::open(&mut self.session, name, bytes).note
    }

    /// The imported trajectory being replayed, if any.
    pub fn recording(&self) -> Option<&crate::sim::Trace> {
        self.session.recording()
    }

    /// Counts the frame (a narrow screen starts with every panel closed).
    fn frame_stats(&mut self, ui: &egui::Ui, frame: &eframe::Frame) {
        if self.stats.frames() == 0 && ui.ctx().content_rect().width() < NARROW {
            self.panels.close();
        }
        self.stats.record(frame);
        assert!(
            !(self.panic_test && self.stats.frames() == 10),
            "deliberate panic requested by ?panic-test=1"
        );
    }
}

/// Frames run before the first picture is on screen.
const UNSEEN_FRAMES: u64 = 2;

impl eframe::App for DipcApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.frame_stats(ui, frame);
        if self.files.receive(ui.ctx(), &mut self.session) {
            self.panels
                .show_status(ui.ctx().content_rect().width() < NARROW);
        }
        // After a paced gap egui's stable dt is its guess of a display
        // frame; the time that passed is the unstable one.
        let paced = std::mem::take(&mut self.paced);
        let (dt, now) = ui.input(|i| {
            (
                if paced { i.unstable_dt } else { i.stable_dt } as f64,
                i.time,
            )
        });
        // The clock starts with the first painted frame: the first frame's
        // time and the next one's (which spans its painting) pass unseen.
        let dt = if self.stats.frames() > UNSEEN_FRAMES {
            dt
        } else {
            0.0
        };
        if self.session.advance_frame(dt, now) {
            match self.panels.pace() {
                Some(gap) => {
                    ui.ctx().request_repaint_after(gap);
                    self.paced = true;
                }
                None => ui.ctx().request_repaint(),
            }
        }
        let narrow = ui.ctx().content_rect().width() < NARROW;
        let s = &mut self.session;
        egui::Panel::top("controls").show(ui, |ui| {
            top::show(ui, narrow, s, &mut self.panels, &mut self.files)
        });
        egui::Panel::bottom("timeline").show(ui, |ui| timeline::show(ui, s, narrow));
        if narrow {
            let area = ui.available_rect_before_wrap();
            egui::CentralPanel::default().show(ui, |ui| self.central.ui(ui, s, narrow));
            self.panels.drawer(ui.ctx(), area, s, &self.stats);
        } else {
            self.panels.beside(ui, s, &self.stats);
            egui::CentralPanel::default().show(ui, |ui| self.central.ui(ui, s, narrow));
        }
        self.panels.work_frame(ui.ctx(), s);
        #[cfg(target_arch = "wasm32")]
        self.publish(ui.ctx());
    }
}

#[cfg(target_arch = "wasm32")]
impl DipcApp {
    /// The page's address shows the running scenario's link, and
    /// `window.__dipc` what the browser tests read.
    fn publish(&mut self, ctx: &egui::Context) {
        if let Some(link) = self.session.take_new_link() {
            io::page::publish_link(&link);
        }
        io::page::publish_stats(&io::page::Stats {
            frames: self.stats.frames(),
            frame_cpu_ms: self.frame_cpu_ms(),
            sim_t: self.session.live().t(),
            trace_len: self.session.live().trace().len(),
            mode: self.shown().mode.as_str(),
            // What the headline says: a failure's caption over the mode's.
            caption: match self.session.live().failure.as_ref() {
                Some(f) if self.shown().live => f.caption(),
                _ => caption(self.session.caption_mode(&self.shown())),
            },
            layout: self.central.layout(),
            overlays: io::page::overlay_rects(ctx),
            ppp: ctx.pixels_per_point(),
            sweep: self.panels.sweep_status(),
            robustness: self.panels.robustness_status(),
            tune: self.panels.tune_status(),
            file_note: self.files.note(),
            notice: self.session.notice(),
            rig_fit: (self.session.rig_fit()).map(|r| (r.seconds, self.session.comparing_rig())),
            planning: self.session.planning().map(|(done, _)| done),
            planned_in: self.session.planned_in(),
            invalid: self.session.invalid_reason(),
            ghost: (self.session.ghost()).map(|g| (g.controller().kind().as_str(), g.t())),
        });
    }
}
