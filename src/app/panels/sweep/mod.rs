//! The sweep window: a grid over two gains or physical parameters, its
//! cells run by the worker pool off the UI thread (cancel any time), shown
//! as a heat map of one metric with a legend as they arrive; hover shows a
//! cell's numbers, a click loads its values into the live view.

use eframe::egui;

use crate::study::sweep::Axis;

use crate::app::pool::run_bar::{Progress, RunBar};
use crate::app::pool::Pool;
use crate::app::scenario::Scenario;
use crate::app::session::Session;

use super::panel::{Panel, PanelCtx};
use axis::axis_ui;
use grid::Grid;
use heat_map::HeatMap;
use metric::Metric;

mod axis;
mod grid;
mod heat_map;
mod metric;
mod period_lines;
mod ticks;

/// Simulated time per cell (s), as `dipc sweep`'s default.
const SWEEP_T_END: f64 = crate::sim::PAPER_T_END;
/// The horizons a sweep may run (s).
const HORIZON_RANGE: std::ops::RangeInclusive<f64> = 1.0..=120.0;

/// Sweep settings and the running or finished grid.
pub struct SweepPanel {
    x: Axis,
    y: Axis,
    metric: Metric,
    /// Each cell's simulated time (s).
    horizon: f64,
    grid: Option<Grid>,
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
            metric: Metric::default(),
            horizon: SWEEP_T_END,
            grid: None,
        }
    }
}

impl Panel for SweepPanel {
    fn name(&self) -> &'static str {
        "Sweep"
    }

    fn show(&mut self, ui: &mut egui::Ui, cx: &mut PanelCtx<'_>) {
        if let Some(scn) = self.ui(ui, cx.session.scenario(), cx.pool) {
            cx.session.load(scn);
        }
    }

    /// Books what arrived (whether the panel is open or not).
    fn work_frame(&mut self, _ctx: &egui::Context, pool: &mut Pool, _session: &Session) {
        if let Some(g) = self.grid.as_mut() {
            g.receive(pool);
        }
    }
}

impl SweepPanel {
    /// The last or running sweep's progress; once done, its summary is the
    /// FNV-1a of the cells' bytes in hex (equal sweeps, equal bits).
    #[cfg(target_arch = "wasm32")]
    pub fn status(&self) -> Option<crate::app::pool::batch::Status> {
        let g = self.grid.as_ref()?;
        Some(crate::app::pool::batch::Status {
            done: g.done,
            total: g.cells.len(),
            took: g.took,
            workers: g.batch.workers(),
            summary: g.fingerprint.map(|f| format!("{f:016x}")),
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
            ui.horizontal(|ui| {
                let label = ui.label("horizon");
                ui.add(
                    egui::DragValue::new(&mut self.horizon)
                        .range(HORIZON_RANGE)
                        .speed(0.1)
                        .max_decimals(1)
                        .suffix(" s"),
                )
                .labelled_by(label.id)
                .on_hover_text(
                    "each cell's simulated time: a cell is stabilised if it is within \
                     1e-2 of the upright for its last 0.5 s",
                );
            });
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
                    for m in Metric::all() {
                        ui.selectable_value(metric, m, m.label());
                    }
                });
        });
        if start && self.x.name != self.y.name {
            // Every cell is the live scenario (realism included) over the
            // horizon.
            let base = Scenario {
                t_end: self.horizon,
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
                let map = HeatMap {
                    x: &g.x,
                    y: &g.y,
                    cells: &g.cells,
                    metric: self.metric,
                    horizon: g.horizon,
                };
                let cell = map.show(ui)?;
                let mut out = scn.clone();
                for (name, v) in [(&g.x.name, cell.x), (&g.y.name, cell.y)] {
                    // The names are axis_names', all known to the scenario.
                    let _ = out.set(name, v);
                }
                Some(out)
            }
            None => {
                ui.label(format!(
                    "Each cell is a full {} s run of the current scenario.",
                    self.horizon
                ));
                None
            }
        }
    }
}
