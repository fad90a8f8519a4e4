//! The sweep's heat map: one cell per grid point coloured by the chosen
//! metric as the cells arrive, its axes, colour bar and legend; hover
//! shows a cell's numbers, a click picks it.

use eframe::egui;

use crate::study::sweep::{Axis, Cell};

use super::metric::Metric;
use super::period_lines::k3_period_lines;

/// A sweep's cells over its two axes, shown as one metric.
pub struct HeatMap<'a> {
    pub x: &'a Axis,
    pub y: &'a Axis,
    /// Row-major, x fastest; `None` until the cell's reply arrives.
    pub cells: &'a [Option<Cell>],
    pub metric: Metric,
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

    /// Fills the cells that arrived with their metric's colour.
    fn paint_cells(
        &self,
        painter: &egui::Painter,
        rect: egui::Rect,
        values: &[Option<Option<f64>>],
        color: &dyn Fn(Option<f64>) -> egui::Color32,
    ) {
        let (cw, ch) = self.cell_size(rect);
        for (k, v) in values.iter().enumerate() {
            let Some(v) = v else { continue };
            let (i, j) = (k % self.x.n, k / self.x.n);
            let min = egui::pos2(
                rect.left() + i as f32 * cw,
                rect.bottom() - (j + 1) as f32 * ch,
            );
            painter.rect_filled(
                egui::Rect::from_min_size(min, egui::vec2(cw, ch)).shrink(0.5),
                0.0,
                color(*v),
            );
        }
    }

    /// What the colours and the lines mean.
    fn legend(&self, ui: &mut egui::Ui, lo: f64, hi: f64, lines: bool) {
        let unit = match self.metric.unit() {
            "" => String::new(),
            u => format!(" {u}"),
        };
        ui.label(format!(
            "{}: {:.3}{unit} (blue) … {:.3}{unit} (red); grey: failed or no hand-over. x: {}, y: {} (up).{}",
            self.metric.label(),
            lo,
            hi,
            self.x.name,
            self.y.name,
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
            "{} = {:.4}, {} = {:.4}\nstabilised: {}\nswing-up time: {}\npeak |u1| {:.1} N, |u2| {:.1} N·m\ncart travel {:.3} m, manoeuvres {}{}\nclick to load",
            self.x.name, cell.x, self.y.name, cell.y,
            cell.stabilised(),
            m.and_then(|m| m.t_lqr).map_or("—".into(), |t| format!("{t:.3} s")),
            m.map_or(f64::NAN, |m| m.max_abs_u1), m.map_or(f64::NAN, |m| m.max_abs_u2),
            m.map_or(f64::NAN, |m| m.max_abs_x), o.n_maneuvers,
            o.error.as_ref().map_or(String::new(), |e| format!("\n{e}")),
        )
    }

    /// Tick values under and left of the map, and the axes' names.
    fn axes(&self, ui: &egui::Ui, outer: egui::Rect, map: egui::Rect) {
        let painter = ui.painter_at(outer);
        let (font, color) = (egui::FontId::proportional(11.0), ui.visuals().text_color());
        let (cw, ch) = self.cell_size(map);
        for i in tick_cells(self.x.n) {
            let x = map.left() + (i as f32 + 0.5) * cw;
            painter.line_segment(
                [
                    egui::pos2(x, map.bottom()),
                    egui::pos2(x, map.bottom() + 4.0),
                ],
                (1.0, color),
            );
            painter.text(
                egui::pos2(x, map.bottom() + 5.0),
                egui::Align2::CENTER_TOP,
                tick(self.x.value(i)),
                font.clone(),
                color,
            );
        }
        for j in tick_cells(self.y.n) {
            let y = map.bottom() - (j as f32 + 0.5) * ch;
            painter.line_segment(
                [egui::pos2(map.left() - 4.0, y), egui::pos2(map.left(), y)],
                (1.0, color),
            );
            painter.text(
                egui::pos2(map.left() - 6.0, y),
                egui::Align2::RIGHT_CENTER,
                tick(self.y.value(j)),
                font.clone(),
                color,
            );
        }
        painter.text(
            egui::pos2(map.center().x, outer.bottom()),
            egui::Align2::CENTER_BOTTOM,
            format!("x: {}", self.x.name),
            font.clone(),
            color,
        );
        painter.text(
            outer.left_top(),
            egui::Align2::LEFT_TOP,
            format!("y: {}", self.y.name),
            font,
            color,
        );
    }
}

/// Blue at `lo` to red at `hi`; grey for a cell that failed or never
/// handed over.
fn colour(v: Option<f64>, lo: f64, hi: f64) -> egui::Color32 {
    match v {
        None => egui::Color32::from_gray(90),
        Some(v) => {
            let f = if hi > lo {
                ((v - lo) / (hi - lo)) as f32
            } else {
                0.5
            };
            egui::Color32::from_rgb(
                (40.0 + 215.0 * f) as u8,
                (170.0 - 110.0 * f) as u8,
                (230.0 - 190.0 * f) as u8,
            )
        }
    }
}

/// Room for the heat map's tick labels (points): left of it and below;
const AXIS_LEFT: f32 = 46.0;
const AXIS_BOTTOM: f32 = 30.0;
/// Room above it for the y axis's name.
const AXIS_TOP: f32 = 16.0;

/// A tick value with four significant digits.
fn tick(v: f64) -> String {
    let s = format!("{v:.4}");
    if v != 0.0 && (v.abs() >= 1e4 || v.abs() < 1e-3) {
        format!("{v:.2e}")
    } else if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// The cells a few ticks label: first, middle and last.
fn tick_cells(n: usize) -> Vec<usize> {
    let mut v = vec![0, n / 2, n.saturating_sub(1)];
    v.dedup();
    v
}

/// The metric's colours from `lo` to `hi`, labelled at both ends.
fn colour_bar(ui: &mut egui::Ui, lo: f64, hi: f64, color: &dyn Fn(Option<f64>) -> egui::Color32) {
    ui.horizontal(|ui| {
        ui.label(tick(lo));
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
        ui.label(tick(hi));
    });
}
