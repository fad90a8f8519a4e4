//! The eframe application: controls, parameters, status, the wgpu scene
//! and live plots. It reads the simulation and never computes physics.

mod controls;
mod live;
mod params_panel;
mod plots;
mod scenario;
mod scene_view;
mod status;
mod sweep_panel;
#[cfg(target_arch = "wasm32")]
pub mod web;

use eframe::egui;

pub use live::Live;
pub use scenario::{Preset, RealismChoice, Scenario};

use crate::model::kinematics;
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
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StartOptions {
    /// Playback speed (simulated seconds per second), 0.05 to 4. Default 0.5.
    pub speed: f64,
    /// Show the whole run in the plots instead of the last 10 s.
    pub whole_run: bool,
}

impl Default for StartOptions {
    fn default() -> Self {
        Self {
            speed: 0.5,
            whole_run: false,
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
        let scn = Scenario::default();
        let live = Live::new(&scn).map_err(StartError::Scenario)?;
        Ok(Self {
            edit: scn,
            running: scn,
            invalid: None,
            live,
            playing: true,
            speed: start.speed.clamp(0.05, 4.0),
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
        match Live::new(&self.edit) {
            Ok(live) => {
                self.live = live;
                self.running = self.edit;
                self.invalid = None;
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

    fn top_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.strong("dipc");
            ui.toggle_value(&mut self.show_params, "Parameters");
            ui.toggle_value(&mut self.show_status, "Status");
            ui.toggle_value(&mut self.sweep.open, "Sweep");
            ui.separator();
            let r = controls::show(ui, self.playing, &mut self.speed);
            if r.toggle_play {
                self.playing = !self.playing;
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
            if params_panel::show(ui, &mut self.edit) {
                self.restart();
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

    fn central(&mut self, ui: &mut egui::Ui) {
        let full = ui.available_rect_before_wrap();
        let scene_h = (full.height() * 0.5).max(120.0);
        let scene_rect = egui::Rect::from_min_size(full.min, egui::vec2(full.width(), scene_h));
        ui.allocate_rect(scene_rect, egui::Sense::hover());
        let p = self.running.params;
        let trail: Vec<[f64; 2]> = {
            let t = self.live.t();
            let recent: Vec<_> = self
                .live
                .trace()
                .iter()
                .rev()
                .take_while(|s| s.t >= t - 1.5)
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
            u: self.live.inputs(),
            u_scale: [m.max_abs_u1.clamp(5.0, 50.0), m.max_abs_u2.clamp(1.0, 10.0)],
            alpha: match self.running.strategy {
                crate::control::Strategy::SwingUp => self.running.gains.alpha,
                crate::control::Strategy::CartEnergy => 0.0,
            },
            trail,
        };
        let ghost = self.ghost.as_ref().map(|g| (g.params(), g.state()));
        let rail = self.running.realism.rail_half.unwrap_or(RAIL_HALF);
        scene_view::show(ui, scene_rect, &p, self.live.state(), rail, &overlay, ghost);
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
        plots::show(ui, &self.live, self.ghost.as_ref(), &self.plot);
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
        #[cfg(target_arch = "wasm32")]
        web::publish_stats(
            self.frames,
            self.frame_cpu_ms(),
            self.live.t(),
            self.live.trace().len(),
        );
        let dt = ui.input(|i| i.stable_dt as f64).min(MAX_FRAME_DT);
        if self.playing {
            self.live.advance(dt * self.speed);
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
        egui::Panel::top("controls").show(ui, |ui| self.top_bar(ui));
        if self.show_params {
            egui::Panel::left("parameters")
                .resizable(true)
                .default_size(270.0)
                .show(ui, |ui| self.params_panel(ui));
        }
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
