//! The central panel: hands the current geometry to the wgpu paint callback.

use eframe::egui;

use crate::model::{Params, State};
use crate::render::{Palette, Scene, SceneCallback};

/// Fills the available space with the scene.
pub fn show(ui: &mut egui::Ui, params: &Params, state: &State, rail_half: f64) {
    let rect = ui.available_rect_before_wrap();
    ui.allocate_rect(rect, egui::Sense::hover());
    let palette = Palette::for_theme(ui.visuals().dark_mode);
    let scene = Scene::pendulum(params, state, rail_half as f32, &palette);
    let ppp = ui.ctx().pixels_per_point();
    let callback = SceneCallback {
        scene,
        size_px: [rect.width() * ppp, rect.height() * ppp],
    };
    ui.painter()
        .add(egui_wgpu::Callback::new_paint_callback(rect, callback));
}
