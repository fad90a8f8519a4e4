//! The sweep window: a grid over two gains or physical parameters, its
//! cells run by the worker pool off the UI thread (cancel any time), shown
//! as a heat map of one metric with a legend as they arrive; hover shows a
//! cell's numbers, a click loads its values into the live view.

use eframe::egui;

use crate::control::{GAIN_FIELDS, REALISM_FIELDS};
use crate::model::field::find;
use crate::model::{State, PARAM_FIELDS};
use crate::study::basin::StartBox;
use crate::study::sweep::{self, Axis, Cell};
use crate::study::work::{Reply, Request};

use crate::app::pool::batch::Batch;
use crate::app::pool::run_bar::{Progress, RunBar};
use crate::app::pool::{Owner, Pool};
use crate::app::scenario::Scenario;

use super::panel::{Panel, PanelCtx};

/// The metric the heat map shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    SwingUpTime,
    PeakU1,
    PeakU2,
    CartTravel,
    Maneuvers,
}

impl Metric {
    const ALL: [Metric; 5] = [
        Metric::SwingUpTime,
        Metric::PeakU1,
        Metric::PeakU2,
        Metric::CartTravel,
        Metric::Maneuvers,
    ];

    fn label(self) -> &'static str {
        match self {
            Metric::SwingUpTime => "swing-up time (s)",
            Metric::PeakU1 => "peak |u1| (N)",
            Metric::PeakU2 => "peak |u2| (N·m)",
            Metric::CartTravel => "max cart travel (m)",
            Metric::Maneuvers => "manoeuvres",
        }
    }

    /// The value of a cell; `None` if it failed or never handed over.
    fn of(self, c: &Cell) -> Option<f64> {
        let m = c.metrics.as_ref().filter(|_| c.error.is_none())?;
        match self {
            Metric::SwingUpTime => m.t_lqr,
            Metric::PeakU1 => Some(m.max_abs_u1),
            Metric::PeakU2 => Some(m.max_abs_u2),
            Metric::CartTravel => Some(m.max_abs_x),
            Metric::Maneuvers => Some(c.n_maneuvers as f64),
        }
    }
}

/// What an axis can sweep: the method's own gains, the LQR weights, the
/// physical parameters (not l2, which only draws), every realism knob (an
/// axis switches it on at each cell's value) and the initial state, all
/// read from the core's tables.
fn axis_names(scn: &Scenario) -> Vec<&'static str> {
    let own = scn
        .controller
        .spec()
        .gains
        .iter()
        .flat_map(|g| g.names.iter().copied());
    let lqr = GAIN_FIELDS
        .iter()
        .map(|f| f.name)
        .filter(|n| n.starts_with("q_") || n.starts_with("r_"));
    let plant = PARAM_FIELDS.iter().map(|f| f.name).filter(|n| *n != "l2");
    let realism = REALISM_FIELDS.iter().map(|f| f.name);
    own.chain(lqr)
        .chain(plant)
        .chain(realism)
        .chain(State::NAMES)
        .collect()
}

/// Simulated time per cell (s), as `dipc sweep`'s default.
const SWEEP_T_END: f64 = crate::sim::PAPER_T_END;

/// Cells per request: each is a few milliseconds of work, so a worker's
/// messages cost little beside it and Cancel stays prompt.
const CELLS_PER_REQUEST: usize = 4;

/// Sweep settings and the running or finished grid.
pub struct SweepPanel {
    x: Axis,
    y: Axis,
    metric: Metric,
    grid: Option<Grid>,
}

/// Where a sweep is, for the browser tests (`window.__dipc.sweep`).
#[cfg(target_arch = "wasm32")]
pub struct SweepStatus {
    pub done: usize,
    pub total: usize,
    /// Wall time (s), once finished.
    pub took: Option<f64>,
    pub workers: usize,
    /// FNV-1a of the cells' bytes once all are in: equal sweeps, equal bits.
    pub fingerprint: Option<u64>,
}

/// A sweep being run or last run: its axes, its cells as they arrive, and
/// how long it took.
struct Grid {
    x: Axis,
    y: Axis,
    /// Row-major, x fastest; `None` until the cell's reply arrives.
    cells: Vec<Option<Cell>>,
    done: usize,
    /// The run, each request keyed by its first cell and count.
    batch: Batch<(usize, usize)>,
    /// The sweep's wall time once finished (s).
    took: Option<f64>,
    /// FNV-1a of the cells' bytes once all are in: equal sweeps, equal bits.
    fingerprint: Option<u64>,
}

impl Default for SweepPanel {
    fn default() -> Self {
        Self {
            x: Axis {
                name: "k1".into(),
                from: 0.5,
                to: 2.0,
                n: 12,
            },
            y: Axis {
                name: "alpha".into(),
                from: 0.08,
                to: 0.3,
                n: 12,
            },
            metric: Metric::SwingUpTime,
            grid: None,
        }
    }
}

/// A new axis's range: the basin's recovery box for an initial-state
/// component (angles all round), ½× … 2× the scenario's value otherwise
/// (of the value a realism knob takes when switched on, if it is off).
fn default_range(scn: &Scenario, name: &str) -> (f64, f64) {
    let b = StartBox::default();
    let half = match name {
        "x0" => b.x,
        "xdot0" => b.xd,
        "th1_0" | "th2_0" => std::f64::consts::PI,
        "th1dot0" => b.th1d,
        "th2dot0" => b.th2d,
        _ => {
            let v = scn.get(name).unwrap_or(1.0);
            let v = match find(&REALISM_FIELDS, name) {
                Some(f) if v.is_nan() => f.default,
                _ => v,
            };
            return (0.5 * v, 2.0 * v);
        }
    };
    (-half, half)
}

/// One axis row; picking a new name resets its range (see
/// [`default_range`]).
fn axis_ui(ui: &mut egui::Ui, id: &str, a: &mut Axis, scn: &Scenario) {
    ui.horizontal_wrapped(|ui| {
        let before = a.name.clone();
        egui::ComboBox::from_label(format!("{id} axis"))
            .selected_text(a.name.clone())
            .show_ui(ui, |ui| {
                // The initial state's components too: the basin as a map.
                for n in axis_names(scn) {
                    ui.selectable_value(&mut a.name, n.to_owned(), n);
                }
            });
        if a.name != before {
            (a.from, a.to) = default_range(scn, &a.name);
        }
        let speed = 0.01 * a.from.abs().max(a.to.abs()).max(1e-3);
        ui.add(
            egui::DragValue::new(&mut a.from)
                .speed(speed)
                .prefix("from "),
        );
        ui.add(egui::DragValue::new(&mut a.to).speed(speed).prefix("to "));
        ui.add(egui::DragValue::new(&mut a.n).range(1..=50).prefix("n "));
    });
}

impl Grid {
    /// Queues every cell of `base` over the axes, a few per request.
    fn start(base: &Scenario, x: &Axis, y: &Axis, pool: &mut Pool) -> Grid {
        let total = x.n * y.n;
        let mut batch = Batch::new(Owner::Sweep, pool);
        for first in (0..total).step_by(CELLS_PER_REQUEST) {
            let count = CELLS_PER_REQUEST.min(total - first);
            let scenarios = (first..first + count)
                .map(|k| sweep::cell_scenario(base, x, k % x.n, y, k / x.n))
                .collect();
            batch.submit(pool, &Request::Outcomes(scenarios), (first, count));
        }
        Grid {
            x: x.clone(),
            y: y.clone(),
            cells: vec![None; total],
            done: 0,
            batch,
            took: None,
            fingerprint: None,
        }
    }

    fn running(&self) -> bool {
        self.batch.running()
    }

    /// Books the replies that arrived.
    fn receive(&mut self, pool: &mut Pool) {
        for ((first, count), reply) in self.batch.receive(pool) {
            let outcomes = match reply {
                Ok(Reply::Outcomes(o)) if o.len() == count => Ok(o),
                Ok(_) => Err("a worker answered another request".to_owned()),
                Err(e) => Err(e),
            };
            for k in first..first + count {
                let (x, y) = (self.x.value(k % self.x.n), self.y.value(k / self.x.n));
                self.cells[k] = Some(match &outcomes {
                    Ok(o) => Cell::new(x, y, o[k - first].clone()),
                    Err(e) => Cell {
                        x,
                        y,
                        metrics: None,
                        n_maneuvers: 0,
                        t_energy: None,
                        error: Some(e.clone()),
                    },
                });
                self.done += 1;
            }
        }
        if self.done == self.cells.len() && self.took.is_none() {
            let took = self.batch.elapsed();
            self.took = Some(took);
            let bytes = crate::study::work::encode(0, &self.cells);
            self.fingerprint = Some(bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
                (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
            }));
            log::info!(
                "sweep: {} cells in {took:.3} s on {}",
                self.done,
                self.batch.ran_on()
            );
        }
    }
}

impl Panel for SweepPanel {
    fn name(&self) -> &'static str {
        "Sweep"
    }

    fn width(&self) -> f32 {
        470.0
    }

    fn show(&mut self, ui: &mut egui::Ui, cx: &mut PanelCtx<'_>) {
        if let Some(scn) = self.ui(ui, cx.session.scenario(), cx.pool) {
            cx.session.load(scn);
        }
    }

    /// Books what arrived (whether the panel is open or not).
    fn work_frame(&mut self, _ctx: &egui::Context, pool: &mut Pool) {
        if let Some(g) = self.grid.as_mut() {
            g.receive(pool);
        }
    }
}

impl SweepPanel {
    /// The last or running sweep's progress.
    #[cfg(target_arch = "wasm32")]
    pub fn status(&self) -> Option<SweepStatus> {
        let g = self.grid.as_ref()?;
        Some(SweepStatus {
            done: g.done,
            total: g.cells.len(),
            took: g.took,
            workers: g.batch.workers(),
            fingerprint: g.fingerprint,
        })
    }

    fn running(&self) -> bool {
        self.grid.as_ref().is_some_and(Grid::running)
    }

    /// The panel's contents; returns the scenario to load into the live
    /// view, if a cell was clicked.
    fn ui(&mut self, ui: &mut egui::Ui, scn: &Scenario, pool: &mut Pool) -> Option<Scenario> {
        ui.add(
            egui::Label::new(format!(
                "Controller: {} (as in the live view; switch it there to compare). \
                 The cells use the live view's realism; a realism axis switches \
                 its knob on at each cell's value.",
                scn.controller.as_str()
            ))
            .wrap(),
        );
        let running = self.running();
        ui.add_enabled_ui(!running, |ui| {
            axis_ui(ui, "x", &mut self.x, scn);
            axis_ui(ui, "y", &mut self.y, scn);
        });
        let running = (self.grid.as_mut()).filter(|g| g.running()).map(|g| {
            let total = g.cells.len();
            let progress = Progress::new(g.done, total, "cells").on(&g.batch.ran_on());
            (&mut g.batch, progress)
        });
        let metric = &mut self.metric;
        let start = RunBar::new("Run sweep").show(ui, pool, running, |ui| {
            egui::ComboBox::from_label("metric")
                .selected_text(metric.label())
                .show_ui(ui, |ui| {
                    for m in Metric::ALL {
                        ui.selectable_value(metric, m, m.label());
                    }
                });
        });
        if start && self.x.name != self.y.name {
            // Every cell is the live scenario (realism included) over 6 s.
            let base = Scenario {
                t_end: SWEEP_T_END,
                ..scn.clone()
            };
            self.grid = Some(Grid::start(&base, &self.x, &self.y, pool));
        }
        if self.x.name == self.y.name {
            ui.colored_label(ui.visuals().error_fg_color, "choose two different names");
        }
        match &self.grid {
            Some(g) => {
                if let (Some(took), Some(f)) = (g.took, g.fingerprint) {
                    ui.label(format!(
                        "{} cells in {took:.2} s on {}.",
                        g.cells.len(),
                        g.batch.ran_on()
                    ))
                    .on_hover_text(format!(
                        "fingerprint of the results {f:016x}: a sweep of the same \
                         scenario gives the same one on any number of workers"
                    ));
                }
                g.heat_map(ui, scn, self.metric)
            }
            None => {
                ui.label("Each cell is a full 6 s swing-up of the current scenario.");
                None
            }
        }
    }
}

impl Grid {
    fn heat_map(&self, ui: &mut egui::Ui, scn: &Scenario, metric: Metric) -> Option<Scenario> {
        // Cells not yet run are left out (and out of the colour range).
        let values: Vec<Option<Option<f64>>> = self
            .cells
            .iter()
            .map(|c| c.as_ref().map(|c| metric.of(c)))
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
        let (cw, ch) = (
            rect.width() / self.x.n as f32,
            rect.height() / self.y.n as f32,
        );
        let color = |v: Option<f64>| match v {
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
        };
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
        let lines = self.k3_period_lines(&painter, rect);
        colour_bar(ui, lo, hi, &color);
        ui.label(format!(
            "{}: {:.3} (blue) … {:.3} (red); grey: failed or no hand-over. x: {}, y: {} (up).{}",
            metric.label(),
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
        let pos = resp.hover_pos()?;
        let i = (((pos.x - rect.left()) / cw) as usize).min(self.x.n - 1);
        let j = (((rect.bottom() - pos.y) / ch) as usize).min(self.y.n - 1);
        let cell = self.cells.get(j * self.x.n + i)?.as_ref()?;
        let m = cell.metrics.as_ref();
        resp.clone().on_hover_text(format!(
            "{} = {:.4}, {} = {:.4}\nstabilised: {}\nswing-up time: {}\npeak |u1| {:.1} N, |u2| {:.1} N·m\ncart travel {:.3} m, manoeuvres {}{}\nclick to load",
            self.x.name, cell.x, self.y.name, cell.y,
            m.is_some_and(|m| m.stabilised()),
            m.and_then(|m| m.t_lqr).map_or("—".into(), |t| format!("{t:.3} s")),
            m.map_or(f64::NAN, |m| m.max_abs_u1), m.map_or(f64::NAN, |m| m.max_abs_u2),
            m.map_or(f64::NAN, |m| m.max_abs_x), cell.n_maneuvers,
            cell.error.as_ref().map_or(String::new(), |e| format!("\n{e}")),
        ));
        if resp.clicked() {
            let mut out = scn.clone();
            for (name, v) in [(&self.x.name, cell.x), (&self.y.name, cell.y)] {
                // The names are axis_names', all known to the scenario.
                let _ = out.set(name, v);
            }
            return Some(out);
        }
        None
    }
}

impl Grid {
    /// Over a control_rate × k3 map (either way round), the lines
    /// k3·T = 2 and, dashed, k3·T = 1 (T = 1/rate), clipped to the map:
    /// a brake −k3·θ̇1 held for a sample changes θ̇1 by 1 − k3·T, so above
    /// them it oscillates and then diverges. True if either shows.
    fn k3_period_lines(&self, painter: &egui::Painter, map: egui::Rect) -> bool {
        let (x, y) = (self.x.name.as_str(), self.y.name.as_str());
        // The line k3·T = c as y of x on this map.
        let y_of: fn(f64, f64) -> f64 = match (x, y) {
            ("control_rate", "k3") => |x, c| c * x,
            ("k3", "control_rate") => |x, c| x / c,
            _ => return false,
        };
        let (Some(sx), Some(sy)) = (
            Screen::of(&self.x, map.width()),
            Screen::of(&self.y, map.height()),
        ) else {
            return false;
        };
        let at = |vx: f64, vy: f64| egui::pos2(map.left() + sx.pos(vx), map.bottom() - sy.pos(vy));
        let (left, right) = (sx.value(0.0), sx.value(map.width()));
        let white = egui::Color32::WHITE;
        let mut drawn = false;
        for (c, dashed) in [(2.0, false), (1.0, true)] {
            let ends = (at(left, y_of(left, c)), at(right, y_of(right, c)));
            let Some((a, b)) = clip(ends.0, ends.1, map) else {
                continue;
            };
            if dashed {
                painter.extend(egui::Shape::dashed_line(&[a, b], (1.5, white), 6.0, 4.0));
            } else {
                painter.line_segment([a, b], (2.0, white));
            }
            line_label(painter, map, a.lerp(b, 0.5), &format!("k3·T = {c}"));
            drawn = true;
        }
        drawn
    }
}

/// A small label on a dark box centred at `at`, moved inside `map`.
fn line_label(painter: &egui::Painter, map: egui::Rect, at: egui::Pos2, text: &str) {
    let white = egui::Color32::WHITE;
    let galley = painter.layout_no_wrap(text.to_owned(), egui::FontId::proportional(11.0), white);
    let r = egui::Align2::CENTER_CENTER.anchor_size(at, galley.size());
    let shift = egui::vec2(
        (map.left() - r.left()).max(0.0) + (map.right() - r.right()).min(0.0),
        (map.top() - r.top()).max(0.0) + (map.bottom() - r.bottom()).min(0.0),
    );
    let r = r.translate(shift);
    painter.rect_filled(r.expand(2.0), 2.0, egui::Color32::from_black_alpha(160));
    painter.galley(r.min, galley, white);
}

/// How an axis's values map to points along the map (from its low edge):
/// each cell is centred on its value, as the cells are drawn.
#[derive(Clone, Copy)]
struct Screen {
    from: f64,
    /// Value per point.
    per_point: f64,
    /// Points from the edge to the first cell's centre.
    half_cell: f64,
}

impl Screen {
    /// None for an axis of one value or of an empty range.
    fn of(a: &Axis, len: f32) -> Option<Screen> {
        let cell = f64::from(len) / a.n as f64;
        let step = (a.to - a.from) / (a.n as f64 - 1.0);
        (a.n > 1 && step != 0.0 && step.is_finite()).then_some(Screen {
            from: a.from,
            per_point: step / cell,
            half_cell: 0.5 * cell,
        })
    }

    /// Points from the low edge to value v.
    fn pos(self, v: f64) -> f32 {
        (self.half_cell + (v - self.from) / self.per_point) as f32
    }

    /// The value `p` points from the low edge.
    fn value(self, p: f32) -> f64 {
        self.from + (f64::from(p) - self.half_cell) * self.per_point
    }
}

/// The part of the segment a–b inside `r` (Liang–Barsky), if any.
fn clip(a: egui::Pos2, b: egui::Pos2, r: egui::Rect) -> Option<(egui::Pos2, egui::Pos2)> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0_f32, 1.0_f32);
    for (p, q) in [
        (-d.x, a.x - r.left()),
        (d.x, r.right() - a.x),
        (-d.y, a.y - r.top()),
        (d.y, r.bottom() - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else if p < 0.0 {
            t0 = t0.max(q / p);
        } else {
            t1 = t1.min(q / p);
        }
    }
    (t0 <= t1).then(|| (a + d * t0, a + d * t1))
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

impl Grid {
    /// Tick values under and left of the heat map, and the axes' names.
    fn axes(&self, ui: &egui::Ui, outer: egui::Rect, map: egui::Rect) {
        let painter = ui.painter_at(outer);
        let (font, color) = (egui::FontId::proportional(11.0), ui.visuals().text_color());
        let (cw, ch) = (
            map.width() / self.x.n as f32,
            map.height() / self.y.n as f32,
        );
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

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(name: &str, from: f64, to: f64, n: usize) -> Axis {
        Axis {
            name: name.into(),
            from,
            to,
            n,
        }
    }

    #[test]
    fn every_realism_knob_is_an_axis_ranged_about_its_on_value() {
        let scn = Scenario::default();
        let names = axis_names(&scn);
        for f in &REALISM_FIELDS {
            assert!(names.contains(&f.name), "{}", f.name);
            assert!(scn.get(f.name).unwrap().is_nan(), "{} is off", f.name);
            assert_eq!(
                default_range(&scn, f.name),
                (0.5 * f.default, 2.0 * f.default)
            );
        }
        let mut on = scn;
        on.set("control_rate", 400.0).unwrap();
        assert_eq!(default_range(&on, "control_rate"), (200.0, 800.0));
    }

    #[test]
    fn the_screen_map_centres_each_cell_on_its_value() {
        let a = axis("k3", 100.0, 1200.0, 12);
        let s = Screen::of(&a, 240.0).unwrap();
        for i in 0..a.n {
            let centre = (i as f32 + 0.5) * 20.0;
            assert!((s.pos(a.value(i)) - centre).abs() < 1e-3, "cell {i}");
            assert!((s.value(centre) - a.value(i)).abs() < 1e-9);
        }
        assert!(Screen::of(&axis("k3", 1.0, 1.0, 5), 100.0).is_none());
        assert!(Screen::of(&axis("k3", 1.0, 2.0, 1), 100.0).is_none());
    }

    #[test]
    fn lines_are_clipped_to_the_map() {
        let r = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(10.0, 10.0));
        let (a, b) = clip(egui::pos2(-10.0, 5.0), egui::pos2(20.0, 5.0), r).unwrap();
        assert_eq!((a, b), (egui::pos2(0.0, 5.0), egui::pos2(10.0, 5.0)));
        let (a, b) = clip(egui::pos2(-5.0, 15.0), egui::pos2(15.0, -5.0), r).unwrap();
        assert!((a - egui::pos2(0.0, 10.0)).length() < 1e-5, "{a:?}");
        assert!((b - egui::pos2(10.0, 0.0)).length() < 1e-5, "{b:?}");
        assert_eq!(
            clip(egui::pos2(-5.0, 20.0), egui::pos2(20.0, 30.0), r),
            None
        );
    }
}
