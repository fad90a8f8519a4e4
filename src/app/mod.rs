//! The eframe application: controls, parameters, status, the wgpu scene
//! and live plots. It reads the simulation and never computes physics.

mod controls;
mod files;
mod live;
mod method;
mod params_panel;
mod perturb;
mod plots;
mod scenario;
mod scene_view;
pub mod share;
mod status;
mod sweep_panel;
mod timeline;
#[cfg(target_arch = "wasm32")]
pub mod web;

use eframe::egui;

pub use live::Live;
pub use scenario::{Preset, RealismChoice, Scenario};

use crate::model::{kinematics, State};
use crate::render::{Overlay, SceneRenderer};
use plots::{PlotOptions, Second};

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
    /// Playback speed (simulated seconds per second), 0.05 to 4. Default 0.5.
    pub speed: f64,
    /// Show the whole run in the plots instead of the last 10 s.
    pub whole_run: bool,
    /// A share link's fragment (`#v1&…`) to restore; it overrides `speed`.
    pub link: Option<String>,
    /// Panic on the tenth frame (`?panic-test=1`): lets the browser test
    /// check that a panic is shown in the page.
    pub panic_test: bool,
}

impl Default for StartOptions {
    fn default() -> Self {
        Self {
            speed: 0.5,
            whole_run: false,
            link: None,
            panic_test: false,
        }
    }
}

/// Half-length of the drawn rail (m) when the rail is not finite.
const RAIL_HALF: f64 = 0.6;
/// Frame times beyond this (s) are treated as a pause (tab in background).
const MAX_FRAME_DT: f64 = 0.1;
/// Frames in the CPU-time median.
const FRAME_STATS: usize = 120;
/// Below this width (points) the side panels start collapsed.
const NARROW: f32 = 800.0;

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
    plot: PlotOptions,
    show_params: bool,
    show_status: bool,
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
    scrub: Option<f64>,
    /// The body being dragged and the pointer's world position (m).
    drag: Option<(kinematics::Body, [f64; 2])>,
    /// Lesson mode: pause at each brake and explain it.
    lesson: bool,
    lesson_note: Option<String>,
    panic_test: bool,
    /// An imported trajectory, replayed as the ghost from t = 0.
    recorded: Option<crate::sim::Trace>,
    /// What the last export or import did.
    file_note: Option<String>,
    /// Screenshots and dropped files' contents arrive here (the browser
    /// delivers both asynchronously).
    inbox: files::Inbox,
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
        SceneRenderer::install(render_state);
        let info = render_state.adapter.get_info();
        let backend = if info.name.is_empty() {
            format!("{:?}", info.backend)
        } else {
            format!("{:?} ({})", info.backend, info.name)
        };
        let defaults = share::Shared {
            speed: start.speed.clamp(0.05, 4.0),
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
            plot: PlotOptions {
                window: if start.whole_run { None } else { Some(10.0) },
                ..PlotOptions::default()
            },
            show_params: true,
            show_status: true,
            backend,
            frame_cpu: std::collections::VecDeque::with_capacity(FRAME_STATS),
            frames: 0,
            sweep: sweep_panel::SweepPanel::default(),
            ghost_scn: None,
            ghost: None,
            notice,
            scrub: None,
            drag: None,
            lesson: false,
            lesson_note: None,
            panic_test: start.panic_test,
            recorded: None,
            file_note: None,
            inbox: files::Inbox::default(),
        })
    }

    /// The scenario being simulated.
    pub fn scenario(&self) -> &Scenario {
        &self.running
    }

    /// The running simulation (for tests and exports).
    pub fn live(&self) -> &Live {
        &self.live
    }

    pub fn is_playing(&self) -> bool {
        self.playing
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

    /// Restarts the live run (and the ghost, from the same start).
    fn restart(&mut self) {
        self.scrub = None;
        match Live::new(&self.edit) {
            Ok(live) => {
                self.live = live;
                self.running = self.edit;
                self.invalid = None;
                #[cfg(target_arch = "wasm32")]
                web::publish_link(&self.link());
            }
            Err(e) => self.invalid = Some(e),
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
                    None
                }
            }
        });
    }

    /// "Continue from here": the live run (and the ghost) re-simulate from
    /// the scrubbed instant, the live one with the edited gains.
    fn continue_here(&mut self) {
        let Some(t) = self.scrub.take() else { return };
        match self.live.continue_from(t, Some(self.edit.gains)) {
            Ok(()) => {
                self.running.gains = self.edit.gains;
                if let Some(g) = self.ghost.as_mut() {
                    let _ = g.continue_from(t, None);
                }
                self.playing = true;
            }
            Err(e) => self.invalid = Some(e),
        }
    }

    /// The state at the first brake onset recorded after `t` (the trace
    /// keeps the old mode's row at each switch), if a brake started.
    fn brake_onset_after(&self, t: f64) -> Option<State> {
        let new: Vec<_> = self.live.trace().iter().filter(|s| s.t >= t).collect();
        new.windows(2)
            .find(|w| w[1].mode == "brake" && w[0].mode != "brake")
            .map(|w| w[0].state)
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
        self.scrub
    }

    /// Messages from restoring a share link.
    pub fn notice(&self) -> &[String] {
        &self.notice
    }

    /// Copy link and reset-to-defaults; the link notice, if any.
    fn share_bar(&mut self, ui: &mut egui::Ui) {
        if ui
            .button("Copy link")
            .on_hover_text("The whole scenario and speed, encoded in the URL fragment")
            .clicked()
        {
            #[cfg(target_arch = "wasm32")]
            let url = format!("{}{}", web::page_url(), self.link());
            #[cfg(not(target_arch = "wasm32"))]
            let url = self.link();
            ui.ctx().copy_text(url);
        }
        if ui
            .button("Defaults")
            .on_hover_text("Reset every value to the paper's scenario")
            .clicked()
        {
            self.edit = Scenario::default();
            self.ghost_scn = None;
            self.speed = StartOptions::default().speed;
            self.restart();
        }
    }

    fn top_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.strong("dipc");
            ui.toggle_value(&mut self.show_params, "Parameters");
            ui.toggle_value(&mut self.show_status, "Status");
            ui.toggle_value(&mut self.sweep.open, "Sweep");
            ui.separator();
            let r = controls::show(ui, self.playing, &mut self.speed);
            if r.toggle_play || r.step {
                self.lesson_note = None;
            }
            if r.toggle_play {
                // Play while scrubbing goes back to the live run.
                self.playing = !self.playing || self.scrub.is_some();
                self.scrub = None;
            }
            if r.step {
                self.playing = false;
                self.live.step();
                if let Some(g) = self.ghost.as_mut() {
                    let dt = self.live.t() - g.t();
                    g.advance(dt);
                }
            }
            if r.reset {
                self.restart();
            }
            if ui
                .button("Push")
                .on_hover_text(
                    "A 0.05 N·s horizontal impulse at link 2's tip (drag a body for your own)",
                )
                .clicked()
            {
                self.scrub = None;
                self.push();
            }
            ui.separator();
            self.share_bar(ui);
            ui.separator();
            self.file_menu(ui);
            ui.separator();
            egui::ComboBox::from_label("plot window")
                .selected_text(match self.plot.window {
                    Some(_) => "last 10 s",
                    None => "whole run",
                })
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut self.plot.window, Some(10.0), "last 10 s");
                    ui.selectable_value(&mut self.plot.window, None, "whole run");
                });
            ui.selectable_value(&mut self.plot.second, Second::States, "states");
            ui.selectable_value(&mut self.plot.second, Second::Inputs, "inputs");
            if self.plot.second == Second::Inputs {
                let mut clip = self.plot.clip_inputs.is_some();
                ui.checkbox(&mut clip, "clip ±20");
                self.plot.clip_inputs = clip.then_some(20.0);
            }
        });
    }

    fn params_panel(&mut self, ui: &mut egui::Ui) {
        egui::ScrollArea::vertical().show(ui, |ui| {
            if params_panel::show(ui, &mut self.edit) && self.scrub.is_none() {
                self.restart();
            }
            if self.scrub.is_some() && self.edit != self.running {
                ui.colored_label(
                    ui.visuals().warn_fg_color,
                    "Scrubbing: new gains apply with Continue from here (other changes with Reset).",
                );
            }
            if params_panel::ghost(ui, &mut self.ghost_scn, &self.edit) {
                self.restart();
            }
            if let Some(why) = &self.invalid {
                ui.colored_label(ui.visuals().error_fg_color, format!("Not simulated: {why}"));
            }
        });
    }

    fn status_panel(&mut self, ui: &mut egui::Ui) {
        egui::ScrollArea::vertical().show(ui, |ui| {
            status::show(ui, &self.live, &self.running.params, &self.running.realism);
            ui.separator();
            egui::CollapsingHeader::new("The method, live")
                .default_open(false)
                .show(ui, |ui| {
                    let (_, state, _) = self.shown();
                    method::show(ui, &self.live, &self.running.params, &state);
                    ui.checkbox(&mut self.lesson, "lesson: pause at each brake")
                        .on_hover_text("Pauses when a brake starts, with a one-line explanation");
                });
            if let Some(msg) = &self.lesson_note {
                ui.colored_label(ui.visuals().warn_fg_color, msg);
            }
            ui.separator();
            egui::CollapsingHeader::new("About")
                .default_open(true)
                .show(ui, |ui| {
                    ui.label(format!("dipc v{}", crate::VERSION));
                    ui.label(format!("Graphics: {}", self.backend));
                    if let Some(ms) = self.frame_cpu_ms() {
                        ui.label(format!(
                            "Frame CPU: {ms:.2} ms (median of {})",
                            self.frame_cpu.len()
                        ));
                    }
                    ui.label("Impulse-momentum swing-up of a double inverted pendulum on a cart.");
                });
        });
    }

    /// The instant shown: the scrubbed sample, or the live state.
    fn shown(&self) -> (f64, State, [f64; 2]) {
        match self.scrub.and_then(|t| self.live.trace().at_or_before(t)) {
            Some(s) => (s.t, s.state, s.u),
            None => (self.live.t(), *self.live.state(), self.live.inputs()),
        }
    }

    fn central(&mut self, ui: &mut egui::Ui) {
        let full = ui.available_rect_before_wrap();
        let scene_h = (full.height() * 0.5).max(120.0);
        let scene_rect = egui::Rect::from_min_size(full.min, egui::vec2(full.width(), scene_h));
        let resp = ui.allocate_rect(scene_rect, egui::Sense::drag());
        let p = self.running.params;
        let (t_show, state, u) = self.shown();
        let trail: Vec<[f64; 2]> = {
            let recent: Vec<_> = self
                .live
                .trace()
                .iter()
                .rev()
                .skip_while(|s| s.t > t_show)
                .take_while(|s| s.t >= t_show - 1.5)
                .collect();
            let stride = recent.len().div_ceil(60).max(1);
            recent
                .iter()
                .rev()
                .step_by(stride)
                .map(|s| kinematics::points(&p, &s.state).tip2)
                .collect()
        };
        let m = self.live.metrics();
        let overlay = Overlay {
            u,
            u_scale: [m.max_abs_u1.clamp(5.0, 50.0), m.max_abs_u2.clamp(1.0, 10.0)],
            alpha: match self.running.strategy {
                crate::control::Strategy::SwingUp => self.running.gains.alpha,
                crate::control::Strategy::CartEnergy => 0.0,
            },
            trail,
        };
        let ghost_state = match (&self.ghost, &self.recorded) {
            (Some(g), _) => {
                let s = self.scrub.and_then(|t| g.trace().at_or_before(t));
                Some((g.params(), s.map_or(*g.state(), |s| s.state)))
            }
            (None, Some(rec)) => rec
                .at_or_before(t_show)
                .map(|s| (&self.running.params, s.state)),
            (None, None) => None,
        };
        let ghost = ghost_state.as_ref().map(|(p, s)| (*p, s));
        let rail = self.running.realism.rail_half.unwrap_or(RAIL_HALF);
        let map = scene_view::show(ui, scene_rect, &p, &state, rail, &overlay, ghost);
        self.drag_to_perturb(ui, &resp, &map, scene_rect, &state);
        let flags = status::flags(&self.live, &self.running.realism);
        let painter = ui.painter_at(scene_rect);
        for (i, f) in flags.iter().enumerate() {
            painter.text(
                scene_rect.right_top() + egui::vec2(-8.0, 8.0 + 16.0 * i as f32),
                egui::Align2::RIGHT_TOP,
                f,
                egui::FontId::proportional(14.0),
                ui.visuals().warn_fg_color,
            );
        }
        let ghost_trace = self
            .ghost
            .as_ref()
            .map(Live::trace)
            .or(self.recorded.as_ref());
        plots::show(ui, &self.live, ghost_trace, &self.plot, t_show);
    }
}

impl eframe::App for DipcApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        if let Some(cpu) = frame.info().cpu_usage {
            if self.frame_cpu.len() == FRAME_STATS {
                self.frame_cpu.pop_front();
            }
            self.frame_cpu.push_back(cpu);
        }
        if self.frames == 0 && ui.ctx().content_rect().width() < NARROW {
            self.show_params = false;
            self.show_status = false;
        }
        self.frames += 1;
        assert!(
            !(self.panic_test && self.frames == 10),
            "deliberate panic requested by ?panic-test=1"
        );
        self.files_in(ui.ctx());
        #[cfg(target_arch = "wasm32")]
        web::publish_stats(
            self.frames,
            self.frame_cpu_ms(),
            self.live.t(),
            self.live.trace().len(),
        );
        let dt = ui.input(|i| i.stable_dt as f64).min(MAX_FRAME_DT);
        if self.playing {
            let t_before = self.live.trace().last().map_or(0.0, |s| s.t);
            self.live.advance(dt * self.speed);
            if self.lesson {
                if let Some(onset) = self.brake_onset_after(t_before) {
                    self.playing = false;
                    self.lesson_note = Some(method::brake_lesson(&self.running.params, &onset));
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
            ui.ctx().request_repaint();
        }
        egui::Panel::top("controls").show(ui, |ui| {
            self.top_bar(ui);
            if !self.notice.is_empty() {
                let mut dismiss = false;
                ui.horizontal_wrapped(|ui| {
                    ui.colored_label(ui.visuals().warn_fg_color, self.notice.join("; "));
                    dismiss = ui.button("Dismiss").clicked();
                });
                if dismiss {
                    self.notice.clear();
                }
            }
        });
        if self.show_params {
            egui::Panel::left("parameters")
                .resizable(true)
                .default_size(270.0)
                .show(ui, |ui| self.params_panel(ui));
        }
        egui::Panel::bottom("timeline").show(ui, |ui| {
            let act = timeline::show(
                ui,
                self.live.trace(),
                self.scrub,
                self.live.t(),
                self.live.earliest_restart(),
            );
            if let Some(scrub) = act.scrub {
                self.scrub = scrub;
                if scrub.is_some() {
                    self.playing = false;
                }
            }
            if act.continue_here {
                self.continue_here();
            }
        });
        if self.show_status {
            egui::Panel::right("status")
                .resizable(true)
                .default_size(250.0)
                .show(ui, |ui| self.status_panel(ui));
        }
        egui::CentralPanel::default().show(ui, |ui| self.central(ui));
        if let Some(scn) = self.sweep.show(ui.ctx(), &self.running) {
            self.edit = scn;
            self.restart();
        }
    }
}
