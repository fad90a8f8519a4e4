//! The scene: hands the current geometry to the wgpu paint callback and
//! labels the input arrows and the rail with egui text on top.

use eframe::egui;
use glam::Vec2;

use crate::model::{kinematics, Params, State};
use crate::render::{Overlay, Palette, Scene, SceneCallback};

/// Where the scene goes and what part of the world it shows.
pub struct View {
    pub rect: egui::Rect,
    /// The world box (m) that must be in view (see [`Scene::view`]).
    pub bounds: (Vec2, Vec2),
    /// Half-length of the drawn rail (m).
    pub rail_half: f64,
}

/// Draws the pendulum at `state`; returns the scene's bounds (no shapes)
/// for mapping the pointer back to world coordinates.
pub fn show(
    ui: &mut egui::Ui,
    view: &View,
    params: &Params,
    state: &State,
    overlay: &Overlay,
    ghost: Option<(&Params, &State)>,
) -> Scene {
    let (rect, rail_half) = (view.rect, view.rail_half);
    let palette = Palette::for_theme(ui.visuals().dark_mode);
    let mut scene = Scene::with_overlay(params, state, rail_half as f32, &palette, overlay);
    if let Some((gp, gs)) = ghost {
        let g = Scene::pendulum(gp, gs, rail_half as f32, &palette.ghost());
        // Links and cart of the ghost only (its rail would double the live one).
        let skip = g.shapes.len() - 5;
        scene.shapes.splice(0..0, g.shapes[skip..].iter().copied());
    }
    scene.bounds = view.bounds;
    let ppp = ui.ctx().pixels_per_point();
    let (w, h) = (rect.width(), rect.height());
    let at = |world: Vec2| {
        let p = scene.to_rect(world, w, h);
        rect.min + egui::vec2(p.x, p.y)
    };
    let cart = kinematics::points(params, state).cart;
    let cart = Vec2::new(cart[0] as f32, cart[1] as f32);
    // Labels stay inside the scene whatever the zoom.
    let inside = |p: egui::Pos2| {
        egui::pos2(
            p.x.clamp(rect.left() + 60.0, rect.right() - 60.0),
            p.y.clamp(rect.top() + 4.0, rect.bottom() - 50.0),
        )
    };
    // Under the u1 arrow (at 0.09 m below the rail), whatever the zoom.
    let under_arrow = inside(at(cart + Vec2::new(0.0, -0.09)) + egui::vec2(0.0, 12.0));
    let labels = [
        (under_arrow, format!("u1 = {:+.2} N", overlay.u[0])),
        (
            under_arrow + egui::vec2(0.0, 16.0),
            format!("u2 = {:+.2} N·m", overlay.u[1]),
        ),
        (
            rect.left_bottom() + egui::vec2(8.0, -20.0),
            format!(
                "rail {:.2} m (±{rail_half:.2}), ticks 0.1 m",
                2.0 * rail_half
            ),
        ),
    ];
    let map = Scene {
        shapes: Vec::new(),
        bounds: scene.bounds,
    };
    let callback = SceneCallback {
        scene,
        size_px: [w * ppp, h * ppp],
    };
    let painter = ui.painter_at(rect);
    painter.add(egui_wgpu::Callback::new_paint_callback(rect, callback));
    let color = ui.visuals().text_color();
    for (i, (pos, text)) in labels.into_iter().enumerate() {
        let align = if i == 2 {
            egui::Align2::LEFT_TOP
        } else {
            egui::Align2::CENTER_TOP
        };
        painter.text(pos, align, text, egui::FontId::proportional(13.0), color);
    }
    map
}
