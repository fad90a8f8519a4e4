//! The eframe application: controls, parameters, status, the wgpu scene
//! and live plots. It reads the simulation and never computes physics.

mod camera;
mod caption;
mod central;
mod consts;
mod controls;
mod files;
mod instant;
mod live;
mod method;
mod pace;
mod panels;
mod params_panel;
mod perturb;
mod plots;
mod scenario;
mod scene_view;
pub mod share;
mod status;
mod sweep_panel;
mod timeline;
mod top_bar;
#[cfg(target_arch = "wasm32")]
pub mod web;

use eframe::egui;

pub use caption::caption;
pub use instant::{Scrub, Shown};
pub use live::Live;
pub use scenario::{Preset, RealismChoice, Scenario};

use crate::model::kinematics;
use consts::{DEFAULT_SPEED, FRAME_STATS, NARROW, PLOT_WINDOW, SPEED_RANGE};
use plots::PlotOptions;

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
}

impl Default for StartOptions {
    fn default() -> Self {
        Self {
            speed: DEFAULT_SPEED,
            whole_run: false,
            link: None,
            panic_test: false,
            export_dir: None,
        }
    }
}

/// The panel beside the scene on the right (one at a time).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Status,
    Sweep,
}

/// Where the user disturbed the run (plot markers): start and end (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Perturbation {
    pub kind: &'static str,
    pub t0: f64,
    pub t1: f64,
}

/// Screen rectangles of what the browser test checks (points).
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    pub title: egui::Rect,
    pub caption: egui::Rect,
    pub scene: egui::Rect,
    /// The plots' data areas.
    pub plots: Vec<egui::Rect>,
}

impl Default for Layout {
    fn default() -> Self {
        Self {
            title: egui::Rect::NOTHING,
            caption: egui::Rect::NOTHING,
            scene: egui::Rect::NOTHING,
            plots: Vec::new(),
        }
    }
}

/// Top-level app state.
pub struct DipcApp {
    /// What the sliders show (may be invalid).
    edit: Scenario,
    /// The scenario being simulated (always valid).
    running: Scenario,
    /// Why `edit` is not simulated, if it is invalid.
    invalid: Option<String>,
    live: Live,
    playing: bool,
    speed: f64,
    pace: pace::Pace,
    plot: PlotOptions,
    show_params: bool,
    side: Option<Side>,
    /// The graphics backend wgpu chose (WebGPU, WebGL2/GL, Vulkan, …).
    backend: String,
    /// CPU time of recent frames (s), newest last, for the About line.
    frame_cpu: std::collections::VecDeque<f32>,
    frames: u64,
    sweep: sweep_panel::SweepPanel,
    /// The ghost's scenario (None: off) and the run itself.
    ghost_scn: Option<Scenario>,
    ghost: Option<Live>,
    /// What a share link could not restore (shown until dismissed).
    notice: Vec<String>,
    /// The scrubbed instant shown instead of the live one (paused).
    scrub: Option<Scrub>,
    /// The body being dragged and the pointer's world position (m).
    drag: Option<(kinematics::Body, [f64; 2])>,
    perturbations: std::collections::VecDeque<Perturbation>,
    camera: camera::Camera,
    /// Lesson mode: pause before each brake and explain it.
    lesson: bool,
    lesson_note: Option<String>,
    panic_test: bool,
    /// An imported trajectory, replayed as the ghost from t = 0.
    recorded: Option<crate::sim::Trace>,
    /// What the last export or import did.
    file_note: Option<String>,
    export_dir: Option<std::path::PathBuf>,
    /// Screenshots and dropped files' contents arrive here (the browser
    /// delivers both asynchronously).
    inbox: files::Inbox,
    layout: Layout,
}

impl DipcApp {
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
        let backend = if info.name.is_empty() {
            format!("{:?}", info.backend)
        } else {
            format!("{:?} ({})", info.backend, info.name)
        };
        let defaults = share::Shared {
            speed: start.speed.clamp(*SPEED_RANGE.start(), *SPEED_RANGE.end()),
            ..share::Shared::default()
        };
        let (shared, notice) = match &start.link {
            Some(link) => share::decode(link, defaults),
            None => (defaults, Vec::new()),
        };
        let scn = shared.scenario;
        let live = Live::new(&scn).map_err(StartError::Scenario)?;
        Ok(Self {
            edit: scn,
            running: scn,
            invalid: None,
            live,
            playing: true,
            speed: shared.speed,
            pace: pace::Pace::default(),
            plot: PlotOptions {
                window: (!start.whole_run).then_some(PLOT_WINDOW),
                ..PlotOptions::default()
            },
            show_params: true,
            side: Some(Side::Status),
            backend,
            frame_cpu: std::collections::VecDeque::with_capacity(FRAME_STATS),
            frames: 0,
            sweep: sweep_panel::SweepPanel::default(),
            ghost_scn: None,
            ghost: None,
            notice,
            scrub: None,
            drag: None,
            perturbations: std::collections::VecDeque::new(),
            camera: camera::Camera::default(),
            lesson: false,
            lesson_note: None,
            panic_test: start.panic_test,
            recorded: None,
            file_note: None,
            export_dir: start.export_dir,
            inbox: files::Inbox::default(),
            layout: Layout::default(),
        })
    }

    /// The scenario being simulated.
    pub fn scenario(&self) -> &Scenario {
        &self.running
    }

    /// The scenario the controls show (it may be invalid, and then differs
    /// from [`DipcApp::scenario`]).
    pub fn edited(&self) -> &Scenario {
        &self.edit
    }

    /// The running simulation (for tests and exports).
    pub fn live(&self) -> &Live {
        &self.live
    }

    pub fn is_playing(&self) -> bool {
        self.playing
    }

    /// The chosen playback speed.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// The instant on screen (the scrubbed sample or the live state).
    pub fn shown(&self) -> Shown {
        Shown::of(&self.live, self.scrub)
    }

    /// Where the title, caption, scene and plots were drawn last frame.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Pushes and drags so far (plot markers).
    pub fn perturbations(&self) -> impl Iterator<Item = &Perturbation> {
        self.perturbations.iter()
    }

    /// Median CPU time of the recent frames (ms), as eframe measures it.
    pub fn frame_cpu_ms(&self) -> Option<f64> {
        let mut v: Vec<f32> = self.frame_cpu.iter().copied().collect();
        v.sort_by(f32::total_cmp);
        v.get(v.len() / 2).map(|s| *s as f64 * 1e3)
    }

    /// Why the edited scenario is not simulated, if it is invalid.
    pub fn invalid_reason(&self) -> Option<&str> {
        self.invalid.as_deref()
    }

    /// The ghost run, if one is on.
    pub fn ghost(&self) -> Option<&Live> {
        self.ghost.as_ref()
    }

    /// Restarts the live run (and the ghost, from the same start). An
    /// invalid scenario is not simulated: the old run pauses, greyed out.
    fn restart(&mut self) {
        self.scrub = None;
        self.pace.reset();
        self.perturbations.clear();
        let was_invalid = self.invalid.is_some();
        match Live::new(&self.edit) {
            Ok(live) => {
                self.live = live;
                self.running = self.edit;
                self.invalid = None;
                if was_invalid {
                    self.playing = true;
                }
                #[cfg(target_arch = "wasm32")]
                web::publish_link(&self.link());
            }
            Err(e) => {
                self.invalid = Some(e);
                self.playing = false;
            }
        }
        self.ghost = self.ghost_scn.and_then(|g| {
            let scn = Scenario {
                initial: self.running.initial,
                realism: self.running.realism,
                ..g
            };
            match Live::new(&scn) {
                Ok(l) => Some(l),
                Err(e) => {
                    self.invalid = Some(format!("ghost: {e}"));
                    self.playing = false;
                    None
                }
            }
        });
    }

    /// "Continue from here": the live run (and the ghost) re-simulate from
    /// the scrubbed instant, the live one with the edited gains.
    fn continue_here(&mut self) {
        let Some(s) = self.scrub.take() else { return };
        self.pace.reset();
        match self.live.continue_from(s.t, Some(self.edit.gains)) {
            Ok(()) => {
                self.running.gains = self.edit.gains;
                if let Some(g) = self.ghost.as_mut() {
                    let _ = g.continue_from(s.t, None);
                }
                self.perturbations.retain(|p| p.t0 <= s.t);
                self.playing = true;
            }
            Err(e) => self.invalid = Some(e),
        }
    }

    /// The last recorded sample before the first brake onset after `t`
    /// (the trace keeps the old mode's row at each switch), if one started.
    fn brake_onset_after(&self, t: f64) -> Option<crate::sim::Sample> {
        let new: Vec<_> = self.live.trace().between(t, f64::INFINITY).collect();
        new.windows(2)
            .find(|w| w[1].mode == "brake" && w[0].mode != "brake")
            .map(|w| *w[0])
    }

    fn shared(&self) -> share::Shared {
        share::Shared {
            scenario: self.running,
            speed: self.speed,
        }
    }

    /// The share link's fragment for the running scenario and speed.
    pub fn link(&self) -> String {
        share::encode(&self.shared())
    }

    /// The scrubbed instant, if the timeline is away from the live run.
    pub fn scrubbed(&self) -> Option<f64> {
        self.scrub.map(|s| s.t)
    }

    /// Messages from restoring a share link.
    pub fn notice(&self) -> &[String] {
        &self.notice
    }

    /// Advances the live run (and the ghost) by one frame of `wall_dt`.
    fn play(&mut self, wall_dt: f64, wall_now: f64) {
        let t_before = self.live.trace().last().map_or(0.0, |s| s.t);
        self.live.advance(pace::sim_dt(wall_dt, self.speed));
        self.pace.record(wall_now, self.live.t());
        if self.lesson {
            if let Some(onset) = self.brake_onset_after(t_before) {
                // Show the instant just before the brake: link 1 still moves.
                self.playing = false;
                self.scrub = Some(Scrub {
                    t: onset.t,
                    old_side: true,
                });
                self.lesson_note = Some(caption::brake_lesson(&self.running.params, &onset.state));
            }
        }
        if let Some(g) = self.ghost.as_mut() {
            // Keep the ghost on the live run's clock.
            let lag = self.live.t() - g.t();
            g.advance(lag);
        }
        if self.live.failure.is_some() {
            self.playing = false;
        }
    }

    fn frame_stats(&mut self, ui: &egui::Ui, frame: &eframe::Frame) {
        if let Some(cpu) = frame.info().cpu_usage {
            if self.frame_cpu.len() == FRAME_STATS {
                self.frame_cpu.pop_front();
            }
            self.frame_cpu.push_back(cpu);
        }
        if self.frames == 0 && ui.ctx().content_rect().width() < NARROW {
            self.show_params = false;
            self.side = None;
        }
        self.frames += 1;
        assert!(
            !(self.panic_test && self.frames == 10),
            "deliberate panic requested by ?panic-test=1"
        );
    }
}

impl eframe::App for DipcApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.frame_stats(ui, frame);
        self.files_in(ui.ctx());
        let (dt, now) = ui.input(|i| (i.stable_dt as f64, i.time));
        if self.playing {
            self.play(dt, now);
            ui.ctx().request_repaint();
        } else {
            self.pace.reset();
        }
        let narrow = ui.ctx().content_rect().width() < NARROW;
        egui::Panel::top("controls").show(ui, |ui| self.top_bar(ui, narrow));
        egui::Panel::bottom("timeline").show(ui, |ui| self.timeline(ui, narrow));
        if narrow {
            let area = ui.available_rect_before_wrap();
            egui::CentralPanel::default().show(ui, |ui| self.central(ui, narrow));
            self.drawers(ui.ctx(), area);
        } else {
            self.side_panels(ui);
            egui::CentralPanel::default().show(ui, |ui| self.central(ui, narrow));
        }
        self.sweep.work_frame(ui.ctx());
        #[cfg(target_arch = "wasm32")]
        web::publish_stats(&web::Stats {
            frames: self.frames,
            frame_cpu_ms: self.frame_cpu_ms(),
            sim_t: self.live.t(),
            trace_len: self.live.trace().len(),
            mode: self.shown().mode,
            caption: caption(self.shown().mode),
            layout: &self.layout,
            overlays: web::overlay_rects(ui.ctx()),
            ppp: ui.ctx().pixels_per_point(),
        });
    }
}
