//! The central area: the title and the caption of the mode on screen, the
//! scene, the plots' options and the plots. An invalid scenario greys all
//! of it out with the reason, and so does a run that diverged (with what
//! and when), and a run waiting for its plan (with how far it is).

use eframe::egui;

use crate::app::consts::PLOT_WINDOW;
use crate::app::session::failure::FailureKind;
use crate::app::session::Session;

use super::caption;
use super::plots::{self, PlotOptions};
use super::scene::SceneView;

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

/// The central area's own state, kept from frame to frame: the scene's
/// view and drag, the plots' options, and where everything was drawn.
pub struct CentralView {
    scene: SceneView,
    plot: PlotOptions,
    layout: Layout,
}

impl CentralView {
    /// Plots over the last [`PLOT_WINDOW`] seconds, or the whole run.
    pub fn new(whole_run: bool) -> Self {
        Self {
            scene: SceneView::default(),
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
        self.scene.is_auto()
    }

    /// The title, caption, scene and plots of the instant `session` shows;
    /// `narrow` gives the caption two lines.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &mut Session, narrow: bool) {
        let shown = session.shown();
        let top = ui.cursor().min;
        let failure = session.live().failure.clone().filter(|_| shown.live);
        let caption = match &failure {
            Some(f) => f.caption(),
            None => caption::caption(session.caption_mode(&shown)),
        };
        let subtitle = session.scenario().controller.spec().title;
        self.headline(ui, &caption, subtitle, narrow);
        let full = ui.available_rect_before_wrap();
        let scene_h = (full.height() * SCENE_SHARE).max(140.0);
        let scene_rect = egui::Rect::from_min_size(full.min, egui::vec2(full.width(), scene_h));
        self.layout.scene = scene_rect;
        self.layout.bodies = self.scene.show(ui, scene_rect, &shown, session, narrow);
        self.plots(ui, session, shown.t);
        if let Some(note) = session.lesson_note() {
            lesson_box(ui, scene_rect, self.layout.bodies, note);
        }
        let area = egui::Rect::from_min_max(top, ui.max_rect().max);
        let error = ui.visuals().error_fg_color;
        if let Some((done, whose)) = session.planning() {
            let text = format!(
                "planning {whose}… {:.0} %\n(on a worker; the run shown waits, paused)",
                100.0 * done
            );
            stale(
                ui,
                area,
                scene_rect,
                &text,
                true,
                ui.visuals().strong_text_color(),
            );
        } else if let Some(why) = session.invalid_reason() {
            let text =
                format!("not simulated: {why}\n(the run shown is the last valid one, paused)");
            stale(ui, area, scene_rect, &text, true, error);
        } else if let Some(f) = failure {
            // Below the caption: it says "diverged" in plain sight.
            let below = egui::Rect::from_min_max(scene_rect.min, area.max);
            stale(
                ui,
                below,
                scene_rect,
                &f.to_string(),
                f.kind == FailureKind::Diverged,
                error,
            );
        }
    }

    /// The title with the running method's `subtitle`, and the caption
    /// `text` of the mode on screen in a box of fixed height (two lines
    /// when narrow), so the scene never moves.
    fn headline(&mut self, ui: &mut egui::Ui, text: &str, subtitle: &str, narrow: bool) {
        ui.horizontal(|ui| {
            // Strong: the heading style alone is thin and grey in both themes.
            let r = ui.label(egui::RichText::new(caption::TITLE).heading().strong());
            self.layout.title = r.rect;
            if ui.available_width() > 220.0 {
                ui.label(egui::RichText::new(subtitle).weak());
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
}

/// Greys out `area` (if `grey`: a stale or diverged run) and says `text`
/// in `color` over the scene (why the edited values are not simulated,
/// what ended the run, or how far its plan is).
fn stale(
    ui: &egui::Ui,
    area: egui::Rect,
    scene: egui::Rect,
    text: &str,
    grey: bool,
    color: egui::Color32,
) {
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
        color,
        (scene.width() - 40.0).max(100.0),
    );
    let pos = scene.center_top() + egui::vec2(-galley.size().x * 0.5, 40.0);
    painter.galley(pos, galley, color);
}

/// Lesson mode's note, over the top of the scene where the eye already is
/// (it was a line at the bottom of the status panel, easily missed).
/// The lesson's note in the widest strip of the scene beside, above or
/// below the links as they are drawn at the pause (`bodies`: the cart's
/// pivot, joint 2 and tip 2 on screen): it never covers them, and it is
/// gone with Play, before link 2 jumps. Without room for it (a phone),
/// under the scene.
fn lesson_box(ui: &egui::Ui, scene: egui::Rect, bodies: [egui::Pos2; 3], note: &str) {
    const MARGIN: f32 = 12.0;
    const MIN_WIDTH: f32 = 160.0;
    let id = egui::Id::unique("lesson note");
    let busy = egui::Rect::from_points(&bodies).expand(12.0);
    let inner = scene.shrink(MARGIN);
    // Last frame's height (a first frame guesses; the box is sized then).
    let height = ui
        .ctx()
        .memory(|m| m.area_rect(id))
        .map_or(140.0, |r| r.height());
    let strips = [
        egui::Rect::from_x_y_ranges(inner.left()..=busy.left(), inner.y_range()),
        egui::Rect::from_x_y_ranges(busy.right()..=inner.right(), inner.y_range()),
        egui::Rect::from_x_y_ranges(inner.x_range(), inner.top()..=busy.top()),
        egui::Rect::from_x_y_ranges(inner.x_range(), busy.bottom()..=inner.bottom()),
    ];
    let room = strips
        .into_iter()
        .filter(|r| r.width() >= MIN_WIDTH && r.height() >= height.min(inner.height()))
        .max_by(|a, b| a.area().total_cmp(&b.area()));
    let (pos, width) = room.map_or(
        (
            scene.left_bottom() + egui::vec2(MARGIN, 4.0),
            scene.width() - 2.0 * MARGIN,
        ),
        |r| (r.left_top(), r.width().min(420.0)),
    );
    egui::Area::new(id)
        .fixed_pos(pos)
        .order(egui::Order::Foreground)
        .show(ui.ctx(), |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.set_max_width(width - 16.0);
                ui.label(egui::RichText::new("Lesson").strong());
                ui.label(note);
                ui.small("Play goes on; untick lesson mode to stop these pauses.");
            });
        });
}
