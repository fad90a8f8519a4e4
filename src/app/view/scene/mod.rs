//! The scene: the pendulum (and the ghost) at the instant shown, the part
//! of the world in view (fitted to the pendulum's reach; zoom, pan and
//! Fit), the hand's drag on it and the warnings over its corner.

use eframe::egui;
use glam::Vec2;

use crate::app::consts::{NARROW, RAIL_HALF};
use crate::app::session::failure::FailureKind;
use crate::app::session::instant::Shown;
use crate::app::session::Session;
use crate::render::Overlay;

use camera::{Bounds, Camera};
use gesture::Drag;

mod camera;
mod gesture;
mod paint;

/// The scene's own state from frame to frame: the view and a drag.
#[derive(Default)]
pub struct SceneView {
    camera: Camera,
    drag: Drag,
}

impl SceneView {
    /// Whether the view is the automatic fit (not zoomed or panned).
    pub fn is_auto(&self) -> bool {
        self.camera.is_auto()
    }

    /// The pendulum (and the ghost) at the instant shown in `rect`, with
    /// the drag, zoom and pan on it and the active limits flagged; returns
    /// where the cart, joint 2 and link 2's tip were drawn.
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        rect: egui::Rect,
        shown: &Shown,
        session: &mut Session,
        narrow: bool,
    ) -> [egui::Pos2; 3] {
        let resp = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let running = session.scenario().clone();
        let overlay = overlay(session, shown);
        let ghost_state = session.ghost_pose(shown);
        let rail_half = running.realism.rail_half.unwrap_or(RAIL_HALF);
        let target = fit_target(
            session,
            shown,
            ghost_state.as_ref().map(|g| &g.1),
            rail_half,
        );
        let dt = ui.input(|i| i.stable_dt);
        let diverged = session
            .live()
            .failure
            .as_ref()
            .is_some_and(|f| f.kind == FailureKind::Diverged && shown.live);
        let still = self.drag.is_held() || diverged;
        let bounds = self.camera.bounds(target, dt, still);
        let ghost = ghost_state.as_ref().map(|(p, s)| (p, s));
        let view = paint::View {
            rect,
            bounds,
            rail_half,
        };
        let map = paint::show(ui, &view, &running.params, &shown.state, &overlay, ghost);
        let pts = crate::model::kinematics::points(&running.params, &shown.state);
        let bodies = [pts.cart, pts.joint2, pts.tip2].map(|w| {
            let v = map.to_rect(
                Vec2::new(w[0] as f32, w[1] as f32),
                rect.width(),
                rect.height(),
            );
            rect.min + egui::vec2(v.x, v.y)
        });
        self.drag.ui(ui, &resp, &map, rect, &shown.state, session);
        self.zoom_and_pan(ui, &resp, &map, rect);
        flags(ui, rect, &bodies, shown, session, narrow);
        bodies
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

/// The bounds the automatic view fits now: the bodies over the last
/// [`camera::FIT_WINDOW`] seconds up to the instant shown, and the ghost,
/// near the rail of half-length `rail_half` (m).
fn fit_target(
    session: &Session,
    shown: &Shown,
    ghost: Option<&crate::model::State>,
    rail_half: f64,
) -> Bounds {
    let p = &session.scenario().params;
    let recent: Vec<_> = session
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
    camera::reach(p, rail_half, states)
}

/// What the scene draws over the pendulum: the inputs' arrows (scaled to
/// the run's peaks), the swing-up's window and link 2's recent trail.
fn overlay(session: &Session, shown: &Shown) -> Overlay {
    let running = session.scenario();
    let p = running.params;
    let trail: Vec<[f64; 2]> = {
        let recent: Vec<_> = session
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
    let m = session.live().metrics();
    Overlay {
        u: shown.u,
        u_scale: [m.max_abs_u1.clamp(5.0, 50.0), m.max_abs_u2.clamp(1.0, 10.0)],
        // The α window is drawn for methods that brake link 1 into it.
        alpha: if running.controller.spec().aims_at_e2 {
            running.gains.alpha
        } else {
            0.0
        },
        trail,
    }
}

/// The warnings over the scene's top right corner: active limits, the
/// achieved speed (narrow screens, which have no room for it in the top
/// bar) and the scrubbed instant.
fn flags(
    ui: &egui::Ui,
    rect: egui::Rect,
    bodies: &[egui::Pos2; 3],
    shown: &Shown,
    session: &Session,
    narrow: bool,
) {
    let mut flags = shown.flags(&session.scenario().realism);
    if narrow || ui.ctx().content_rect().width() < NARROW {
        if session.guided() {
            flags.push("slowed to show each switch".into());
        } else if let Some(a) = session.off_pace() {
            flags.push(format!("achieved {a:.2}× (chosen {:.2}×)", session.speed()));
        }
    }
    if !shown.live {
        flags.push(format!("t = {:.3} s (timeline)", shown.t));
    }
    if flags.is_empty() {
        return;
    }
    let painter = ui.painter_at(rect);
    let color = ui.visuals().warn_fg_color;
    let font = egui::FontId::proportional(14.0);
    let galleys: Vec<_> = flags
        .into_iter()
        .map(|f| painter.layout_no_wrap(f, font.clone(), color))
        .collect();
    let size = egui::vec2(
        galleys.iter().map(|g| g.size().x).fold(0.0, f32::max),
        FLAG_ROW * galleys.len() as f32,
    );
    // The first corner whose block covers neither link (on a phone the
    // upright link 2 reaches the top right); else the top right.
    let links = egui::Rect::from_points(bodies).expand(8.0);
    let inner = rect.shrink(8.0);
    let corners = [
        egui::Align2::RIGHT_TOP,
        egui::Align2::LEFT_TOP,
        egui::Align2::RIGHT_BOTTOM,
        egui::Align2::LEFT_BOTTOM,
    ];
    let (align, block) = corners
        .into_iter()
        .map(|a| (a, a.align_size_within_rect(size, inner)))
        .find(|(_, b)| !b.intersects(links))
        .unwrap_or_else(|| {
            let a = egui::Align2::RIGHT_TOP;
            (a, a.align_size_within_rect(size, inner))
        });
    for (i, g) in galleys.into_iter().enumerate() {
        let row = block.top() + FLAG_ROW * i as f32;
        let x = if align.x() == egui::Align::Max {
            block.right() - g.size().x
        } else {
            block.left()
        };
        painter.galley(egui::pos2(x, row), g, color);
    }
}

/// The height of one flag's line (points).
const FLAG_ROW: f32 = 16.0;
