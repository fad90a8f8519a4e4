//! The central area: the title and the caption of the mode on screen, the
//! scene (fitted to the pendulum's reach; zoom, pan and Fit), the plots'
//! options and the plots. An invalid scenario greys all of it out with
//! the reason.

use eframe::egui;
use glam::Vec2;

use super::camera::{self, Bounds};
use super::consts::{NARROW, RAIL_HALF};
use super::{caption, plots, scene_view, DipcApp, Shown};
use crate::render::Overlay;

/// Share of the height below the caption that the scene takes.
const SCENE_SHARE: f32 = 0.5;

impl DipcApp {
    pub(super) fn central(&mut self, ui: &mut egui::Ui, narrow: bool) {
        let shown = self.shown();
        let top = ui.cursor().min;
        ui.horizontal(|ui| {
            let r = ui.heading(caption::TITLE);
            self.layout.title = r.rect;
            if ui.available_width() > 220.0 {
                ui.label(egui::RichText::new(caption::SUBTITLE).weak());
            }
        });
        let lines = if narrow { 2.0 } else { 1.0 };
        let line_h = ui.text_style_height(&egui::TextStyle::Body) + 2.0;
        let (cap_rect, _) = ui.allocate_exact_size(
            egui::vec2(ui.available_width(), lines * line_h),
            egui::Sense::hover(),
        );
        let text = caption::caption(shown.mode);
        let r = ui.scope_builder(
            egui::UiBuilder::new()
                .max_rect(cap_rect)
                .layout(egui::Layout::left_to_right(egui::Align::Min).with_main_wrap(true)),
            |ui| ui.add(egui::Label::new(egui::RichText::new(&text).strong()).wrap()),
        );
        self.layout.caption = r.inner.rect;
        let full = ui.available_rect_before_wrap();
        let scene_h = (full.height() * SCENE_SHARE).max(140.0);
        let scene_rect = egui::Rect::from_min_size(full.min, egui::vec2(full.width(), scene_h));
        self.layout.scene = scene_rect;
        self.scene(ui, scene_rect, &shown, narrow);
        plots::bar(ui, &mut self.plot);
        let marks: Vec<_> = self.session.perturbations().copied().collect();
        let extras = plots::Extras {
            ghost: self.session.ghost_trace(),
            perturbations: &marks,
        };
        let live = self.session.live();
        self.layout.plots = plots::show(ui, live, &extras, &mut self.plot, shown.t);
        if let Some(why) = self.session.invalid_reason() {
            let area = egui::Rect::from_min_max(top, ui.max_rect().max);
            stale(ui, area, scene_rect, why);
        }
    }

    /// The bounds the automatic view fits now: the bodies over the last
    /// [`camera::FIT_WINDOW`] seconds up to the instant shown, and the ghost.
    fn fit_target(&self, shown: &Shown, ghost: Option<&crate::model::State>) -> Bounds {
        let p = &self.session.scenario().params;
        let recent: Vec<_> = self
            .session
            .live()
            .trace()
            .between(shown.t - camera::FIT_WINDOW, shown.t)
            .collect();
        let stride = recent.len().div_ceil(400).max(1);
        let states = recent
            .iter()
            .step_by(stride)
            .map(|s| &s.state)
            .chain([&shown.state])
            .chain(ghost);
        camera::reach(p, states)
    }

    fn scene(&mut self, ui: &mut egui::Ui, rect: egui::Rect, shown: &Shown, narrow: bool) {
        let resp = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let running = *self.session.scenario();
        let p = running.params;
        let trail: Vec<[f64; 2]> = {
            let recent: Vec<_> = self
                .session
                .live()
                .trace()
                .between(shown.t - 1.5, shown.t)
                .collect();
            let stride = recent.len().div_ceil(60).max(1);
            recent
                .iter()
                .step_by(stride)
                .map(|s| crate::model::kinematics::points(&p, &s.state).tip2)
                .collect()
        };
        let m = self.session.live().metrics();
        let overlay = Overlay {
            u: shown.u,
            u_scale: [m.max_abs_u1.clamp(5.0, 50.0), m.max_abs_u2.clamp(1.0, 10.0)],
            alpha: match running.strategy {
                crate::control::Strategy::SwingUp => running.gains.alpha,
                crate::control::Strategy::CartEnergy => 0.0,
            },
            trail,
        };
        let ghost_state = self.session.ghost_pose(shown);
        let target = self.fit_target(shown, ghost_state.as_ref().map(|g| &g.1));
        let dt = ui.input(|i| i.stable_dt);
        let bounds = self.camera.bounds(target, dt);
        let ghost = ghost_state.as_ref().map(|(p, s)| (p, s));
        let rail = running.realism.rail_half.unwrap_or(RAIL_HALF);
        let view = scene_view::View {
            rect,
            bounds,
            rail_half: rail,
        };
        let map = scene_view::show(ui, &view, &p, &shown.state, &overlay, ghost);
        self.drag
            .ui(ui, &resp, &map, rect, &shown.state, &mut self.session);
        self.zoom_and_pan(ui, &resp, &map, rect);
        let mut flags = shown.flags(&running.realism);
        if narrow || ui.ctx().content_rect().width() < NARROW {
            if let Some(a) = self.session.off_pace() {
                flags.push(format!(
                    "achieved {a:.2}× (chosen {:.2}×)",
                    self.session.speed()
                ));
            }
        }
        if !shown.live {
            flags.push(format!("t = {:.3} s (timeline)", shown.t));
        }
        let painter = ui.painter_at(rect);
        for (i, f) in flags.iter().enumerate() {
            painter.text(
                rect.right_top() + egui::vec2(-8.0, 8.0 + 16.0 * i as f32),
                egui::Align2::RIGHT_TOP,
                f,
                egui::FontId::proportional(14.0),
                ui.visuals().warn_fg_color,
            );
        }
    }

    /// Scroll or pinch zooms about the pointer, dragging empty space pans,
    /// Fit returns to the automatic view.
    fn zoom_and_pan(
        &mut self,
        ui: &mut egui::Ui,
        resp: &egui::Response,
        map: &crate::render::Scene,
        rect: egui::Rect,
    ) {
        let (w, h) = (rect.width(), rect.height());
        let world = |pos: egui::Pos2| {
            map.from_rect(Vec2::new(pos.x - rect.left(), pos.y - rect.top()), w, h)
        };
        let visible = {
            let (a, b) = (world(rect.left_bottom()), world(rect.right_top()));
            (a, b)
        };
        if let Some(pos) = resp.hover_pos() {
            let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            let factor = zoom * (scroll / 300.0).exp();
            if (factor - 1.0).abs() > 1e-4 {
                self.camera.zoom(visible, factor, world(pos));
            }
        }
        if resp.dragged() && !self.drag.is_held() {
            let d = resp.drag_delta();
            let m_per_px = (visible.1.x - visible.0.x) / w.max(1.0);
            self.camera.pan(visible, Vec2::new(d.x, -d.y) * m_per_px);
        }
        let fit = egui::Rect::from_min_size(
            rect.right_bottom() - egui::vec2(48.0, 28.0),
            egui::vec2(40.0, 20.0),
        );
        let auto = self.camera.is_auto();
        if ui
            .put(fit, egui::Button::new("Fit").selected(auto))
            .on_hover_text(
                "fit the view to the pendulum's reach (scroll to zoom, drag empty space to pan)",
            )
            .clicked()
        {
            self.camera.fit();
        }
    }
}

/// Greys out `area` (the stale run) and says over the scene why the
/// edited values are not simulated.
fn stale(ui: &egui::Ui, area: egui::Rect, scene: egui::Rect, why: &str) {
    let painter = ui.ctx().layer_painter(egui::LayerId::new(
        egui::Order::Middle,
        egui::Id::unique("stale run"),
    ));
    let bg = ui.visuals().panel_fill.gamma_multiply(0.75);
    painter.rect_filled(area, 0.0, bg);
    let galley = painter.layout(
        format!("not simulated: {why}\n(the run shown is the last valid one, paused)"),
        egui::FontId::proportional(18.0),
        ui.visuals().error_fg_color,
        (scene.width() - 40.0).max(100.0),
    );
    let pos = scene.center_top() + egui::vec2(-galley.size().x * 0.5, 40.0);
    painter.galley(pos, galley, ui.visuals().error_fg_color);
}
