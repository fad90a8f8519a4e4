//! The scene: hands the current geometry to the wgpu paint callback and
//! labels the input arrows and the rail with egui text on top.

use eframe::egui;
use glam::Vec2;

use crate::model::{kinematics, Params, State};
use crate::render::scene::{CART_SIZE, FORCE_ARROW, FORCE_HEAD, FORCE_ROW};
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
    let map = Scene {
        shapes: Vec::new(),
        bounds: scene.bounds,
    };
    let at = |world: Vec2| {
        let p = map.to_rect(world, w, h);
        rect.min + egui::vec2(p.x, p.y)
    };
    let cart = kinematics::points(params, state).cart;
    let cart = Vec2::new(cart[0] as f32, cart[1] as f32);
    let inputs = [
        format!("u1 = {} N", signed(overlay.u[0])),
        format!("u2 = {} N·m", signed(overlay.u[1])),
    ];
    let rail = format!(
        "rail {:.2} m (±{rail_half:.2}), ticks 0.1 m",
        2.0 * rail_half
    );
    let callback = SceneCallback {
        scene,
        size_px: [w * ppp, h * ppp],
    };
    let painter = ui.painter_at(rect);
    painter.add(egui_wgpu::Callback::new_paint_callback(rect, callback));
    let color = ui.visuals().text_color();
    let font = egui::FontId::proportional(13.0);
    let rail_at = rect.left_bottom() + egui::vec2(8.0, -20.0);
    painter.text(rail_at, egui::Align2::LEFT_TOP, rail, font.clone(), color);
    let galleys = inputs
        .clone()
        .map(|t| painter.layout_no_wrap(t, font.clone(), color));
    let size = egui::vec2(
        galleys[0].size().x.max(galleys[1].size().x),
        galleys[0].size().y + galleys[1].size().y,
    ) + egui::vec2(2.0 * PAD, 2.0 * PAD);
    let boxed = inputs_box(rect, &at, cart, size);
    let fill = ui.visuals().extreme_bg_color.gamma_multiply(0.85);
    painter.rect_filled(boxed, 3.0, fill);
    // Labels (not painted text), so they can be read out and found.
    let mut inner = ui.new_child(
        egui::UiBuilder::new()
            .id_salt("input labels")
            .max_rect(boxed.shrink(PAD))
            .layout(egui::Layout::top_down(egui::Align::Center)),
    );
    inner.spacing_mut().item_spacing.y = 0.0;
    for text in inputs {
        let text = egui::RichText::new(text).font(font.clone()).color(color);
        inner.add(
            egui::Label::new(text)
                .selectable(false)
                .wrap_mode(egui::TextWrapMode::Extend),
        );
    }
    map
}

/// Space around the inputs' labels in their box (px).
const PAD: f32 = 3.0;

/// A value with its sign: a minus sign (U+2212, as wide as the plus; a
/// hyphen is lost on the arrow's bar), and none on a value that rounds to
/// zero.
fn signed(v: f64) -> String {
    let text = format!("{:.2}", v.abs());
    if text.bytes().all(|b| b == b'0' || b == b'.') {
        text
    } else if v < 0.0 {
        format!("\u{2212}{text}")
    } else {
        format!("+{text}")
    }
}

/// Where the inputs' labels go (a box of `size` px in `rect`, `at` mapping
/// the world to the screen): under the u1 arrow's head, or, where the
/// scene ends first (a cart low in the view), beside the arrow at its
/// height past its full length, on the side with room. Either way clear of
/// the cart, the arrow and the u2 arc, whichever way the inputs point
/// (unless the scene is too narrow for the arrow and the box side by side:
/// then the box keeps to its left edge).
fn inputs_box(
    rect: egui::Rect,
    at: &impl Fn(Vec2) -> egui::Pos2,
    cart: Vec2,
    size: egui::Vec2,
) -> egui::Rect {
    const GAP: f32 = 4.0;
    // The rail's label and the Fit button hold the scene's bottom row.
    let bottom = rect.bottom() - 28.0;
    let head = FORCE_HEAD + 0.006;
    let below = at(cart + Vec2::new(0.0, FORCE_ROW - head)) + egui::vec2(0.0, GAP);
    if below.y + size.y <= bottom {
        let x = (below.x - 0.5 * size.x).clamp(rect.left() + GAP, rect.right() - GAP - size.x);
        return egui::Rect::from_min_size(egui::pos2(x, below.y), size);
    }
    let reach = FORCE_ARROW + 0.006;
    let row = at(cart + Vec2::new(0.0, FORCE_ROW)).y;
    let y = (row - 0.25 * size.y).clamp(rect.top() + GAP, bottom - size.y);
    let left = at(cart - Vec2::new(reach, 0.0)).x - GAP - size.x;
    let right = at(cart + Vec2::new(reach.max(0.5 * CART_SIZE.x), 0.0)).x + GAP;
    let x = if left >= rect.left() + GAP || right + size.x > rect.right() - GAP {
        left.max(rect.left() + GAP)
    } else {
        right
    };
    egui::Rect::from_min_size(egui::pos2(x, y), size)
}
