//! The central area: the title and the caption of the mode on screen, the
//! scene (fitted to the pendulum's reach; zoom, pan and Fit), the plots'
//! options and the plots. An invalid scenario greys all of it out with
//! the reason, and so does a run that diverged (with what and when).

use eframe::egui;
use glam::Vec2;

use super::camera::{self, Bounds, Camera};
use crate::app::consts::{NARROW, PLOT_WINDOW, RAIL_HALF};
use crate::app::session::failure::FailureKind;
use crate::app::session::instant::Shown;
use crate::app::session::Session;

use super::gesture::Drag;
use super::plots::{self, PlotOptions};
use super::{caption, scene};
use crate::render::Overlay;

/// Share of the height below the caption that the scene takes.
const SCENE_SHARE: f32 = 0.5;

/// Screen rectangles of what the browser test checks (points).
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    pub title: egui::Rect,
    pub caption: egui::Rect,
    pub scene: egui::Rect,
    /// The plots' data areas.
    pub plots: Vec<egui::Rect>,
    /// Where the cart, joint 2 and link 2's tip were drawn.
    pub bodies: [egui::Pos2; 3],
}

impl Default for Layout {
    fn default() -> Self {
        Self {
            title: egui::Rect::NOTHING,
            caption: egui::Rect::NOTHING,
            scene: egui::Rect::NOTHING,
            plots: Vec::new(),
            bodies: [egui::Pos2::ZERO; 3],
        }
    }
}

/// The central area's own state, kept from frame to frame: the part of
/// the world in view, a drag in progress, the plots' options, and where
/// everything was drawn.
pub struct CentralView {
    camera: Camera,
    drag: Drag,
    plot: PlotOptions,
    layout: Layout,
}

impl CentralView {
    /// Plots over the last [`PLOT_WINDOW`] seconds, or the whole run.
    pub fn new(whole_run: bool) -> Self {
        Self {
            camera: Camera::default(),
            drag: Drag::default(),
            plot: PlotOptions {
                window: (!whole_run).then_some(PLOT_WINDOW),
                ..PlotOptions::default()
            },
            layout: Layout::default(),
        }
    }

    /// Where the title, caption, scene and plots were drawn last frame.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Whether the scene's view is the automatic fit.
    pub fn view_is_auto(&self) -> bool {
        self.camera.is_auto()
    }

    /// The title, caption, scene and plots of the instant `session` shows;
    /// `narrow` gives the caption two lines.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &mut Session, narrow: bool) {
        let shown = session.shown();
        let top = ui.cursor().min;
        let failure = session.live().failure.clone().filter(|_| shown.live);
        let caption = match &failure {
            Some(f) => f.caption(),
            None => caption::caption(shown.mode),
        };
        self.headline(ui, &caption, narrow);
        let full = ui.available_rect_before_wrap();
        let scene_h = (full.height() * SCENE_SHARE).max(140.0);
        let scene_rect = egui::Rect::from_min_size(full.min, egui::vec2(full.width(), scene_h));
        self.layout.scene = scene_rect;
        self.scene(ui, scene_rect, &shown, session, narrow);
        self.plots(ui, session, shown.t);
        let area = egui::Rect::from_min_max(top, ui.max_rect().max);
        if let Some(why) = session.invalid_reason() {
            let text =
                format!("not simulated: {why}\n(the run shown is the last valid one, paused)");
            stale(ui, area, scene_rect, &text, true);
        } else if let Some(f) = failure {
            // Below the caption: it says "diverged" in plain sight.
            let below = egui::Rect::from_min_max(scene_rect.min, area.max);
            stale(
                ui,
                below,
                scene_rect,
                &f.to_string(),
                f.kind == FailureKind::Diverged,
            );
        }
    }

    /// The title, and the caption of the mode on screen in a box of fixed
    /// height (two lines when narrow), so the scene never moves.
    fn headline(&mut self, ui: &mut egui::Ui, text: &str, narrow: bool) {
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
        let r = ui.scope_builder(
            egui::UiBuilder::new()
                .max_rect(cap_rect)
                .layout(egui::Layout::left_to_right(egui::Align::Min).with_main_wrap(true)),
            |ui| ui.add(egui::Label::new(egui::RichText::new(text).strong()).wrap()),
        );
        self.layout.caption = r.inner.rect;
    }

    /// The plots' options and the plots up to `t`, with the ghost (or the
    /// recording) and the perturbations marked.
    fn plots(&mut self, ui: &mut egui::Ui, session: &Session, t: f64) {
        plots::bar(ui, &mut self.plot);
        let marks = session.marks();
        let extras = plots::Extras {
            ghost: session.ghost_trace(),
            perturbations: &marks,
        };
        self.layout.plots = plots::show(ui, session.live(), &extras, &mut self.plot, t);
    }

    /// The pendulum (and the ghost) at the instant shown, with the drag,
    /// zoom and pan on it and the active limits flagged.
    fn scene(
        &mut self,
        ui: &mut egui::Ui,
        rect: egui::Rect,
        shown: &Shown,
        session: &mut Session,
        narrow: bool,
    ) {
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
        let view = scene::View {
            rect,
            bounds,
            rail_half,
        };
        let map = scene::show(ui, &view, &running.params, &shown.state, &overlay, ghost);
        let pts = crate::model::kinematics::points(&running.params, &shown.state);
        self.layout.bodies = [pts.cart, pts.joint2, pts.tip2].map(|w| {
            let v = map.to_rect(
                Vec2::new(w[0] as f32, w[1] as f32),
                rect.width(),
                rect.height(),
            );
            rect.min + egui::vec2(v.x, v.y)
        });
        self.drag.ui(ui, &resp, &map, rect, &shown.state, session);
        self.zoom_and_pan(ui, &resp, &map, rect);
        flags(ui, rect, shown, session, narrow);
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
fn flags(ui: &egui::Ui, rect: egui::Rect, shown: &Shown, session: &Session, narrow: bool) {
    let mut flags = shown.flags(&session.scenario().realism);
    if narrow || ui.ctx().content_rect().width() < NARROW {
        if let Some(a) = session.off_pace() {
            flags.push(format!("achieved {a:.2}× (chosen {:.2}×)", session.speed()));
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

/// Greys out `area` (if `grey`: a stale or diverged run) and says `text`
/// over the scene (why the edited values are not simulated, or what
/// ended the run).
fn stale(ui: &egui::Ui, area: egui::Rect, scene: egui::Rect, text: &str, grey: bool) {
    let painter = ui.ctx().layer_painter(egui::LayerId::new(
        egui::Order::Middle,
        egui::Id::unique("stale run"),
    ));
    if grey {
        let bg = ui.visuals().panel_fill.gamma_multiply(0.75);
        painter.rect_filled(area, 0.0, bg);
    }
    let galley = painter.layout(
        text.to_owned(),
        egui::FontId::proportional(18.0),
        ui.visuals().error_fg_color,
        (scene.width() - 40.0).max(100.0),
    );
    let pos = scene.center_top() + egui::vec2(-galley.size().x * 0.5, 40.0);
    painter.galley(pos, galley, ui.visuals().error_fg_color);
}
