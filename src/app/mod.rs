//! The eframe application: panels around the wgpu scene. It reads the
//! simulation and never computes physics itself.

mod scene_view;
#[cfg(target_arch = "wasm32")]
pub mod web;

use eframe::egui;

use crate::model::{Params, State};
use crate::render::SceneRenderer;

/// Why the app could not start.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    #[error("dipc needs the wgpu renderer, but eframe started without it")]
    NoWgpu,
}

/// Top-level app state.
pub struct DipcApp {
    params: Params,
    state: State,
    /// Half-length of the drawn rail (m).
    rail_half: f64,
    /// The graphics backend wgpu chose (WebGPU, WebGL2/GL, Vulkan, …).
    backend: String,
}

impl DipcApp {
    pub fn new(cc: &eframe::CreationContext<'_>) -> Result<Self, StartError> {
        let render_state = cc.wgpu_render_state.as_ref().ok_or(StartError::NoWgpu)?;
        SceneRenderer::install(render_state);
        let info = render_state.adapter.get_info();
        let backend = if info.name.is_empty() {
            format!("{:?}", info.backend)
        } else {
            format!("{:?} ({})", info.backend, info.name)
        };
        Ok(Self {
            params: Params::default(),
            state: State::paper_initial(),
            rail_half: 0.6,
            backend,
        })
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        ui.heading("dipc");
        ui.label("Double inverted pendulum on a cart");
        ui.separator();
        ui.add(
            egui::Slider::new(&mut self.state.x, -self.rail_half..=self.rail_half)
                .text("cart x")
                .suffix(" m"),
        );
        ui.separator();
        egui::CollapsingHeader::new("About")
            .default_open(true)
            .show(ui, |ui| {
                ui.label(format!("dipc v{}", crate::VERSION));
                ui.label(format!("Graphics: {}", self.backend));
            });
    }
}

impl eframe::App for DipcApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(240.0)
            .show(ui, |ui| self.controls(ui));
        egui::CentralPanel::default().show(ui, |ui| {
            scene_view::show(ui, &self.params, &self.state, self.rail_half);
        });
    }
}
