//! What both plots share: the frame's time axis and samples, the 1–2–10
//! grid and its labels, the decimated series (a long run's spikes kept),
//! the ghost's colour and the marks of pushes and drags.

use std::cell::RefCell;
use std::ops::Range;

use eframe::egui;
use egui::Color32;
use egui_plot::{uniform_grid_spacer, Plot, Span, VLine};

use crate::sim::Trace;

use crate::app::session::marks::Mark;

use super::pyramid::{Pyramids, Value};
use super::series::Series;
use super::ticks;

/// What both plots share this frame: the time axis, the samples on it,
/// their height and the series hidden (as at the frame's start, so a
/// click on a legend shows next frame in both plots alike).
pub struct Frame<'a> {
    pub t0: f64,
    pub t_now: f64,
    /// The time axis's right end (a rolling window's is ahead of `t_now`).
    pub x_max: f64,
    /// The time axis's label (it says what the trace no longer holds).
    pub t_label: String,
    /// The live trace and the run-wide indices of its samples in view.
    pub live: (&'a Trace, Range<usize>),
    /// The ghost's (None: no ghost).
    pub ghost: Option<(&'a Trace, Range<usize>)>,
    /// The series' decimation, kept between frames.
    pub pyramids: RefCell<Pyramids>,
    pub perturbations: &'a [Mark],
    pub height: f32,
    pub hidden: Vec<&'static str>,
}

impl Frame<'_> {
    pub fn on(&self, name: &str) -> bool {
        !self.hidden.contains(&name)
    }

    /// The live run's series `name` in view, decimated.
    pub fn series(&self, name: &'static str, value: Value, color: Color32) -> Series {
        let (trace, span) = &self.live;
        let mut p = self.pyramids.borrow_mut();
        Series::new(
            name,
            &p.points((false, name), trace, span.clone(), value),
            color,
        )
    }

    /// The ghost's, if a ghost runs and is not hidden.
    pub fn ghost_series(&self, name: &'static str, value: Value) -> Option<Series> {
        let (trace, span) = self.ghost.as_ref().filter(|_| self.on("ghost"))?;
        let mut p = self.pyramids.borrow_mut();
        let points = p.points((true, name), trace, span.clone(), value);
        Some(Series::new(format!("{name} (ghost)"), &points, faint()))
    }

    /// A plot of this frame's height on the shared time axis.
    pub fn plot(&self, id: &str) -> Plot<'static> {
        Plot::new(id.to_owned())
            .height(self.height)
            .x_grid_spacer(uniform_grid_spacer(ticks::nice_steps))
            .y_grid_spacer(Box::new(ticks::y_ticks))
            .grid_spacing(ticks::GRID_PX..=300.0)
            .x_axis_formatter(ticks::label)
            .custom_y_axes(vec![ticks::y_axis()])
            .link_axis(egui::Id::unique("dipc-plots"), [true, false])
            .x_axis_label(self.t_label.clone())
    }
}

/// Pushes and drags, in both plots.
pub const PUSH: Color32 = Color32::from_rgb(0xc8, 0x3c, 0xc8);

/// Pushes (a line) and drags (a band) inside `t0..=t1`.
pub fn perturbation_marks(p: &mut egui_plot::PlotUi, marks: &[Mark], t0: f64, t1: f64) {
    for m in marks.iter().filter(|m| m.t1 >= t0 && m.t0 <= t1) {
        if m.kind == "push" {
            p.vline(VLine::new("push", m.t0).color(PUSH.gamma_multiply(0.8)));
        } else {
            p.span(Span::new("drag", m.t0..=m.t1.max(m.t0 + 1e-3)).fill(PUSH.gamma_multiply(0.2)));
        }
    }
}

/// The ghost's colour in both plots.
pub fn faint() -> Color32 {
    Color32::GRAY.gamma_multiply(0.6)
}
