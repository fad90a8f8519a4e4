//! The sweep's heat map: one cell per grid point coloured by the chosen
//! metric as the cells arrive, its axes, colour bar and legend; hover
//! shows a cell's numbers, a click picks it.

use eframe::egui;

use crate::study::sweep::{Axis, Cell};

use super::axis::{title, value_text};
use super::metric::Metric;
use super::period_lines::{k3_period_lines, Screen};
use super::ticks::{sig, Ticks};

/// A sweep's cells over its two axes, shown as one metric.
pub struct HeatMap<'a> {
    pub x: &'a Axis,
    pub y: &'a Axis,
    /// Row-major, x fastest; `None` until the cell's reply arrives.
    pub cells: &'a [Option<Cell>],
    pub metric: Metric,
    /// Each cell's simulated time (s).
    pub horizon: f64,
}

impl<'a> HeatMap<'a> {
    /// Draws the map with its axes, colour bar and legend; returns the
    /// cell clicked, if any.
    pub fn show(&self, ui: &mut egui::Ui) -> Option<&'a Cell> {
        // Cells not yet run are left out (and out of the colour range).
        let values: Vec<Option<Option<f64>>> = (self.cells.iter())
            .map(|c| c.as_ref().map(|c| self.metric.of(c)))
            .collect();
        let (lo, hi) = values
            .iter()
            .flatten()
            .flatten()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let size = egui::vec2(
            ui.available_width().min(440.0),
            300.0 + AXIS_BOTTOM + AXIS_TOP,
        );
        let (outer, _) = ui.allocate_exact_size(size, egui::Sense::hover());
        let rect = egui::Rect::from_min_max(
            outer.min + egui::vec2(AXIS_LEFT, AXIS_TOP),
            outer.max - egui::vec2(0.0, AXIS_BOTTOM),
        );
        let resp = ui.interact(rect, ui.scope_id().with("heat map"), egui::Sense::click());
        self.axes(ui, outer, rect);
        let painter = ui.painter_at(rect);
        let color = |v: Option<f64>| colour(v, lo, hi);
        self.paint_cells(&painter, rect, &values, &color);
        let lines = k3_period_lines(&painter, rect, self.x, self.y);
        colour_bar(ui, lo, hi, &color);
        self.legend(ui, lo, hi, lines);
        self.picked(&resp, rect)
    }

    /// The size of one cell on `map`.
    fn cell_size(&self, map: egui::Rect) -> (f32, f32) {
        (
            map.width() / self.x.n as f32,
            map.height() / self.y.n as f32,
        )
    }

    /// Fills the cells that arrived with their metric's colour: one mesh of
    /// plain quads, not a feathered rect each (a 50×50 map was 20 000
    /// vertices of anti-aliased edges: 65 ms more CPU a frame for
    /// SwiftShader, +28 %, whose frames share the cores with the workers).
    fn paint_cells(
        &self,
        painter: &egui::Painter,
        rect: egui::Rect,
        values: &[Option<Option<f64>>],
        color: &dyn Fn(Option<f64>) -> egui::Color32,
    ) {
        let (cw, ch) = self.cell_size(rect);
        let mut mesh = egui::Mesh::default();
        for (k, v) in values.iter().enumerate() {
            let Some(v) = v else { continue };
            let (i, j) = (k % self.x.n, k / self.x.n);
            let min = egui::pos2(
                rect.left() + i as f32 * cw,
                rect.bottom() - (j + 1) as f32 * ch,
            );
            let cell = egui::Rect::from_min_size(min, egui::vec2(cw, ch)).shrink(0.5);
            mesh.add_colored_rect(cell, color(*v));
        }
        painter.add(egui::Shape::mesh(mesh));
    }

    /// What the colours and the lines mean.
    fn legend(&self, ui: &mut egui::Ui, lo: f64, hi: f64, lines: bool) {
        let unit = match self.metric.unit() {
            "" => String::new(),
            u => format!(" {u}"),
        };
        ui.label(format!(
            "{}: {}{unit} (dark purple) … {}{unit} (yellow); grey: failed or no hand-over. x: {}, y: {} (up).{}",
            self.metric.label(),
            sig(lo, 3),
            sig(hi, 3),
            title(&self.x.name),
            title(&self.y.name),
            if lines {
                " White: k3·T = 2 (a sampled brake is unstable above it), dashed: k3·T = 1 (it oscillates above)."
            } else {
                ""
            }
        ));
    }

    /// The cell under the pointer: its numbers on hover, itself if clicked.
    fn picked(&self, resp: &egui::Response, rect: egui::Rect) -> Option<&'a Cell> {
        let pos = resp.hover_pos()?;
        let (cw, ch) = self.cell_size(rect);
        let i = (((pos.x - rect.left()) / cw) as usize).min(self.x.n - 1);
        let j = (((rect.bottom() - pos.y) / ch) as usize).min(self.y.n - 1);
        let cell = self.cells.get(j * self.x.n + i)?.as_ref()?;
        resp.clone().on_hover_text(self.cell_text(cell));
        resp.clicked().then_some(cell)
    }

    /// A cell's axis values and numbers.
    fn cell_text(&self, cell: &Cell) -> String {
        let o = &cell.outcome;
        let m = o.metrics.as_ref();
        format!(
            "{}, {}\n{}\nswing-up time: {}\npeak |u1| {:.1} N, |u2| {:.1} N·m\ncart travel {:.3} m, manoeuvres {}{}\nclick to load",
            value_text(&self.x.name, cell.x), value_text(&self.y.name, cell.y),
            verdict(cell, self.horizon),
            m.and_then(|m| m.t_lqr).map_or("—".into(), |t| format!("{t:.3} s")),
            m.map_or(f64::NAN, |m| m.max_abs_u1), m.map_or(f64::NAN, |m| m.max_abs_u2),
            m.map_or(f64::NAN, |m| m.max_abs_x), o.n_maneuvers,
            o.error.as_ref().map_or(String::new(), |e| format!("\n{e}")),
        )
    }

    /// Ticks at round values under and left of the map (labels a screen
    /// reader or test can find), and the axes' names with their units.
    fn axes(&self, ui: &mut egui::Ui, outer: egui::Rect, map: egui::Rect) {
        // A child, so the labels placed over the allocated rect never move
        // the panel's cursor.
        let ui = &mut ui.new_child(egui::UiBuilder::new().max_rect(outer));
        let painter = ui.painter_at(outer);
        let color = ui.visuals().text_color();
        let text = |s: String| {
            egui::Label::new(egui::RichText::new(s).size(TICK_SIZE).color(color))
                .selectable(false)
                .extend()
        };
        for (at, label) in ticks(self.x, map.width(), X_TICKS) {
            let x = map.left() + at;
            painter.line_segment(
                [
                    egui::pos2(x, map.bottom()),
                    egui::pos2(x, map.bottom() + 4.0),
                ],
                (1.0, color),
            );
            let r = egui::Rect::from_center_size(
                egui::pos2(x, map.bottom() + 5.0 + 0.5 * TICK_ROW),
                egui::vec2(AXIS_LEFT * 2.0, TICK_ROW),
            );
            place(
                ui,
                r,
                egui::Layout::top_down(egui::Align::Center),
                text(label),
            );
        }
        for (at, label) in ticks(self.y, map.height(), Y_TICKS) {
            let y = map.bottom() - at;
            painter.line_segment(
                [egui::pos2(map.left() - 4.0, y), egui::pos2(map.left(), y)],
                (1.0, color),
            );
            let r = egui::Rect::from_min_max(
                egui::pos2(outer.left(), y - 0.5 * TICK_ROW),
                egui::pos2(map.left() - 6.0, y + 0.5 * TICK_ROW),
            );
            place(
                ui,
                r,
                egui::Layout::right_to_left(egui::Align::Center),
                text(label),
            );
        }
        let font = egui::FontId::proportional(TICK_SIZE);
        painter.text(
            egui::pos2(map.center().x, outer.bottom()),
            egui::Align2::CENTER_BOTTOM,
            format!("x: {}", title(&self.x.name)),
            font.clone(),
            color,
        );
        painter.text(
            outer.left_top(),
            egui::Align2::LEFT_TOP,
            format!("y: {}", title(&self.y.name)),
            font,
            color,
        );
    }
}

/// Where along an axis `len` points long (from its low edge) its ticks
/// go, and their labels: about `target` round values, or the one value
/// in the middle of a one-cell axis.
fn ticks(a: &Axis, len: f32, target: usize) -> Vec<(f32, String)> {
    let (Some(screen), Some(t)) = (
        Screen::of(a, len),
        Ticks::over(a.value(0), a.value(a.n - 1), target),
    ) else {
        return vec![(0.5 * len, sig(a.from, 3))];
    };
    (t.values.iter())
        .map(|&v| (screen.pos(v), t.label(v)))
        .collect()
}

/// `widget` laid out by `layout` inside `rect`.
fn place(ui: &mut egui::Ui, rect: egui::Rect, layout: egui::Layout, widget: impl egui::Widget) {
    ui.scope_builder(egui::UiBuilder::new().max_rect(rect).layout(layout), |ui| {
        ui.add(widget)
    });
}

/// Viridis (dark purple at `lo` through teal and green to yellow at
/// `hi`): no colour of it is a grey, so the grey of a cell that failed or
/// never handed over stands apart (a blue–red blend went through a
/// mauve grey at mid-range, beside the failed cells' grey).
fn colour(v: Option<f64>, lo: f64, hi: f64) -> egui::Color32 {
    /// Viridis at 0, 1/8, …, 1 (matplotlib's table, rounded).
    const STOPS: [[f32; 3]; 9] = [
        [68.0, 1.0, 84.0],
        [71.0, 44.0, 122.0],
        [59.0, 81.0, 139.0],
        [44.0, 113.0, 142.0],
        [33.0, 144.0, 141.0],
        [39.0, 173.0, 129.0],
        [92.0, 200.0, 99.0],
        [170.0, 220.0, 50.0],
        [253.0, 231.0, 37.0],
    ];
    let Some(v) = v else {
        return FAILED;
    };
    let f = if hi > lo {
        (((v - lo) / (hi - lo)) as f32).clamp(0.0, 1.0)
    } else {
        0.5
    };
    let at = f * (STOPS.len() - 1) as f32;
    let k = (at as usize).min(STOPS.len() - 2);
    let w = at - k as f32;
    let [r, g, b] = std::array::from_fn(|i| STOPS[k][i] + w * (STOPS[k + 1][i] - STOPS[k][i]));
    egui::Color32::from_rgb(r as u8, g as u8, b as u8)
}

/// A cell that failed or never handed over.
const FAILED: egui::Color32 = egui::Color32::from_gray(150);

/// Room for the heat map's tick labels (points): left of it and below;
const AXIS_LEFT: f32 = 46.0;
const AXIS_BOTTOM: f32 = 30.0;
/// Room above it for the y axis's name.
const AXIS_TOP: f32 = 16.0;
/// The tick labels' text size and row height (points).
const TICK_SIZE: f32 = 11.0;
const TICK_ROW: f32 = 14.0;
/// About how many ticks each axis gets (the map is at most 440 × 300).
const X_TICKS: usize = 4;
const Y_TICKS: usize = 5;

/// The metric's colours from `lo` to `hi`, labelled at both ends.
fn colour_bar(ui: &mut egui::Ui, lo: f64, hi: f64, color: &dyn Fn(Option<f64>) -> egui::Color32) {
    ui.horizontal(|ui| {
        ui.label(sig(lo, 3));
        let (bar, _) = ui.allocate_exact_size(egui::vec2(160.0, 12.0), egui::Sense::hover());
        let steps = 32;
        for k in 0..steps {
            let f = k as f64 / (steps - 1) as f64;
            let w = bar.width() / steps as f32;
            let r = egui::Rect::from_min_size(
                bar.min + egui::vec2(k as f32 * w, 0.0),
                egui::vec2(w + 0.5, bar.height()),
            );
            ui.painter()
                .rect_filled(r, 0.0, color(Some(lo + f * (hi - lo))));
        }
        ui.label(sig(hi, 3));
    });
}

/// The cell's verdict with what it means: the CLI's `stabilised` column,
/// judged at the sweep's `horizon` (s), which it names (most "no"s of a
/// short horizon are runs still settling).
fn verdict(cell: &Cell, horizon: f64) -> String {
    use crate::sim::metrics::{SETTLED_FOR, STABLE_TOL};
    let since = cell.outcome.metrics.as_ref().and_then(|m| m.stable_since);
    let yes = cell.stabilised();
    let box_ = format!("within {STABLE_TOL} of upright");
    let end = format!("the sweep's {horizon} s horizon");
    match since {
        Some(t) if yes => format!("stabilised: yes, {box_} from t = {t:.2} s to {end}"),
        Some(t) => format!(
            "stabilised: not by {end}: {box_} only from t = {t:.2} s, under {SETTLED_FOR} s before \
             it (a longer horizon may say yes)"
        ),
        None => format!("stabilised: no, never {box_} to {end}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// How far a colour is from any grey: its largest channel minus its
    /// smallest.
    fn chroma(c: egui::Color32) -> u8 {
        let [r, g, b, _] = c.to_array();
        r.max(g).max(b) - r.min(g).min(b)
    }

    #[test]
    fn no_value_is_drawn_in_a_grey_like_a_failed_cell() {
        // The blue–red blend this replaced reached a chroma of 32 at
        // mid-range (147, 115, 135), beside the failed cells' grey.
        for k in 0..=100 {
            let c = colour(Some(f64::from(k)), 0.0, 100.0);
            assert!(chroma(c) >= 60, "value {k}: {c:?} is nearly grey");
        }
        assert_eq!(chroma(colour(None, 0.0, 1.0)), 0);
        // The ends are the map's ends; out of range stays at them.
        assert_eq!(colour(Some(-5.0), 0.0, 1.0), colour(Some(0.0), 0.0, 1.0));
        assert_eq!(colour(Some(9.0), 0.0, 1.0), colour(Some(1.0), 0.0, 1.0));
    }
}
