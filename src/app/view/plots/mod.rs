//! Live plots (egui_plot): E2 against E2T with the mode switches marked,
//! and the states or the inputs, with pushes and drags marked. Legends sit
//! above the plots (a click hides a series), never over the data. Drawing
//! is decimated to a bounded number of points from min/max pyramids kept
//! up as the run goes (`pyramid`), so a frame costs the points it draws,
//! however long the run and whatever its control rate.

use eframe::egui;
use egui::Color32;

use crate::sim::Trace;

use crate::app::consts::PLOT_WINDOW;
use crate::app::session::live::Live;
use crate::app::session::marks::Mark;

use energy::{energy_legend, energy_plot};
use frame::{faint, Frame};
pub use second::Second;
use second::{second_plot, second_series};

mod energy;
mod frame;
mod pyramid;
mod second;
mod series;
mod ticks;

/// User choices for the plots.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotOptions {
    /// Rolling window width (s); `None` shows the whole run.
    pub window: Option<f64>,
    pub second: Second,
    /// Clip the input plot to ±this (N, N·m); `None` shows the true peaks.
    pub clip_inputs: Option<f64>,
    /// Series hidden by a click on their legend entry.
    pub hidden: Vec<&'static str>,
}

impl Default for PlotOptions {
    fn default() -> Self {
        Self {
            window: Some(PLOT_WINDOW),
            second: Second::States,
            clip_inputs: None,
            hidden: Vec::new(),
        }
    }
}

/// A legend row above a plot: a colour chip and name per entry; a click
/// hides or shows that series.
fn legend(ui: &mut egui::Ui, entries: &[(&'static str, Color32)], hidden: &mut Vec<&'static str>) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 4.0;
        for &(name, color) in entries.iter().filter(|e| !e.0.is_empty()) {
            let off = hidden.contains(&name);
            let (chip, _) = ui.allocate_exact_size(egui::vec2(10.0, 10.0), egui::Sense::hover());
            let c = if off {
                color.gamma_multiply(0.25)
            } else {
                color
            };
            ui.painter().rect_filled(chip, 2.0, c);
            let mut text = egui::RichText::new(name).small();
            if off {
                text = text.weak().strikethrough();
            }
            let r = ui
                .add(egui::Label::new(text).sense(egui::Sense::click()))
                .on_hover_text("click to hide or show");
            if r.clicked() {
                if off {
                    hidden.retain(|h| *h != name);
                } else {
                    hidden.push(name);
                }
            }
            ui.add_space(6.0);
        }
    });
}

/// The plots' options: the window, the second plot, the input clip (shown
/// for both plots, enabled for the inputs, so the row never changes). The
/// row wraps on a narrow screen: one that does not widened the column and
/// pushed the plots past a phone's right edge.
pub fn bar(ui: &mut egui::Ui, opts: &mut PlotOptions) {
    let last = format!("last {PLOT_WINDOW} s");
    ui.horizontal_wrapped(|ui| {
        egui::ComboBox::from_id_salt("plot window")
            .selected_text(match opts.window {
                Some(_) => last.as_str(),
                None => "whole run",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut opts.window, Some(PLOT_WINDOW), last.as_str());
                ui.selectable_value(&mut opts.window, None, "whole run");
            })
            .response
            .on_hover_text("plot window");
        ui.selectable_value(&mut opts.second, Second::States, "states");
        ui.selectable_value(&mut opts.second, Second::Inputs, "inputs");
        ui.selectable_value(&mut opts.second, Second::Estimate, "estimate error")
            .on_hover_text("the observer's estimate − the true state: what the filter gets wrong (recorded, never fed to the controller)");
        let mut clip = opts.clip_inputs.is_some();
        ui.add_enabled(
            opts.second == Second::Inputs,
            egui::Checkbox::new(&mut clip, "clip ±20"),
        );
        opts.clip_inputs = clip.then_some(20.0);
    });
}

/// What the plots mark besides the data: the ghost and the perturbations.
pub struct Extras<'a> {
    pub ghost: Option<&'a Trace>,
    pub perturbations: &'a [Mark],
}

/// The plots up to `t_now`; returns their data areas.
pub fn show(
    ui: &mut egui::Ui,
    live: &Live,
    extras: &Extras<'_>,
    opts: &mut PlotOptions,
    t_now: f64,
) -> Vec<egui::Rect> {
    let t0 = opts.window.map_or(0.0, |w| (t_now - w).max(0.0));
    let legend_h = 2.0 * ui.spacing().interact_size.y;
    let trace = live.trace();
    let pyramids_id = egui::Id::unique("dipc-plot-pyramids");
    let frame = Frame {
        t0,
        t_now,
        x_max: opts.window.map_or(t_now.max(1.0), |w| t0 + w),
        t_label: time_label(trace, t0),
        live: (trace, trace.span(t0, t_now)),
        ghost: extras.ghost.map(|g| (g, g.span(t0, t_now))),
        pyramids: ui
            .data_mut(|d| d.remove_temp::<pyramid::Pyramids>(pyramids_id))
            .unwrap_or_default()
            .into(),
        perturbations: extras.perturbations,
        height: ((ui.available_height() - 2.0 * legend_h) * 0.5 - 6.0).max(60.0),
        hidden: opts.hidden.clone(),
    };
    legend(ui, &energy_legend(live, &frame), &mut opts.hidden);
    let energy = energy_plot(ui, live, &frame);
    let series = second_series(opts.second);
    let mut entries: Vec<_> = series.iter().map(|(n, c, _)| (*n, *c)).collect();
    if frame.ghost.is_some() {
        entries.push(("ghost", faint()));
    }
    legend(ui, &entries, &mut opts.hidden);
    let second = second_plot(ui, &frame, opts.second, opts.clip_inputs, &series);
    ui.data_mut(|d| d.insert_temp(pyramids_id, frame.pyramids.into_inner()));
    vec![energy, second]
}

/// The time axis's label: "t (s)", and where the view reaches back past
/// what the trace still holds, from when it holds the run.
fn time_label(trace: &Trace, t0: f64) -> String {
    match trace.iter().next().filter(|_| trace.dropped() > 0) {
        Some(first) if t0 < first.t => format!(
            "t (s): from {:.1} s, the {} samples before over the {}-sample memory budget",
            first.t,
            trace.dropped(),
            trace.capacity()
        ),
        _ => "t (s)".to_owned(),
    }
}
