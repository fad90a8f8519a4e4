//! Live plots (egui_plot): E2 against E2T with the mode switches marked,
//! and the states or the inputs, with pushes and drags marked. Legends sit
//! above the plots (a click hides a series), never over the data. Drawing
//! is decimated to a bounded number of points, so a long run keeps its
//! frame rate.

use eframe::egui;
use egui::Color32;
use egui_plot::{
    uniform_grid_spacer, GridInput, GridMark, HLine, Line, Plot, PlotPoints, Span, VLine,
};

use crate::control::{EnergyMode, Mode, ModeId};
use crate::model::wrap_pi;
use crate::sim::{Sample, Trace};

use crate::app::consts::PLOT_WINDOW;
use crate::app::session::live::Live;
use crate::app::session::marks::Mark;

/// Grid steps on a nested 1–2–10 ladder: egui_plot's default jumps by
/// 10×, which on a short plot leaves a single tick label (the y axis of a
/// 0…0.7 J plot 150 px high showed only "0"). Nested, so the labels of two
/// levels never collide (a 5 between 2 and 10 would put 0.5 beside 0.6).
fn nice_steps(input: GridInput) -> [f64; 3] {
    let b = input.base_step_size.abs().max(1e-12);
    let p = 10f64.powf(b.log10().floor());
    if b <= p * (1.0 + 1e-9) {
        [p, 2.0 * p, 10.0 * p]
    } else if b <= 2.0 * p {
        [2.0 * p, 10.0 * p, 20.0 * p]
    } else {
        [10.0 * p, 20.0 * p, 100.0 * p]
    }
}

/// A tick label with the decimals its step needs (0.5-steps print "0.5").
fn tick_label(mark: GridMark, _range: &std::ops::RangeInclusive<f64>) -> String {
    let decimals = (-(mark.step_size.abs().max(1e-12).log10() + 1e-9).floor()).max(0.0) as usize;
    let v = if mark.value.abs() < mark.step_size * 1e-6 {
        0.0
    } else {
        mark.value
    };
    format!("{v:.decimals$}")
}

/// The smallest half-span of each plot's y axis: at rest the data are
/// rounding noise (1e-9), which must not fill the axis.
const STATE_FLOOR: f64 = 0.1;
const INPUT_FLOOR: f64 = 1.0;
const ENERGY_FLOOR: f64 = 0.1;

/// Points drawn per series at most (two per bucket: see [`series`]).
const MAX_POINTS: usize = 1200;

/// Which second plot is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Second {
    States,
    Inputs,
}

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

/// The points of one series, at most two per bucket of samples: each
/// bucket's minimum and maximum in time order, so a brake's spike survives
/// the decimation however long the run.
fn series(samples: &[&Sample], f: impl Fn(&Sample) -> f64) -> PlotPoints<'static> {
    let bucket = samples.len().div_ceil(MAX_POINTS / 2).max(1);
    let mut pts: Vec<[f64; 2]> = Vec::with_capacity(MAX_POINTS + 1);
    for chunk in samples.chunks(bucket) {
        let first = (0, f(chunk[0]));
        let (mut lo, mut hi) = (first, first);
        for (i, s) in chunk.iter().enumerate().skip(1) {
            let v = f(s);
            if v < lo.1 {
                lo = (i, v);
            }
            if v > hi.1 {
                hi = (i, v);
            }
        }
        let (a, b) = if lo.0 <= hi.0 { (lo, hi) } else { (hi, lo) };
        pts.push([chunk[a.0].t, a.1]);
        if b.0 != a.0 {
            pts.push([chunk[b.0].t, b.1]);
        }
    }
    if let Some(last) = samples
        .last()
        .filter(|l| pts.last().is_some_and(|p| p[0] < l.t))
    {
        pts.push([last.t, f(last)]);
    }
    PlotPoints::new(pts)
}

type Value = fn(&Sample) -> f64;

const E2_COLOR: Color32 = Color32::from_rgb(0xd9, 0x53, 0x4f);
const MANOEUVRE: Color32 = Color32::from_rgb(0x2e, 0x9e, 0x4f);
const BRAKE: Color32 = Color32::from_rgb(0xe0, 0x6c, 0x20);
const LQR: Color32 = Color32::from_rgb(0x3d, 0x7b, 0xe0);
/// Recovery: a removal manoeuvre starts, or a stop after LQR lost the state.
const REMOVAL: Color32 = Color32::from_rgb(0x9b, 0x59, 0xb6);
const RECATCH: Color32 = Color32::from_rgb(0x7f, 0x8c, 0x8d);
const PUSH: Color32 = Color32::from_rgb(0xc8, 0x3c, 0xc8);

fn th1_rel(s: &Sample) -> f64 {
    wrap_pi(s.state.th1 - std::f64::consts::FRAC_PI_2)
}

/// The second plot's series: name, colour, value.
fn second_series(which: Second) -> [(&'static str, Color32, Value); 3] {
    match which {
        Second::States => [
            ("x (m)", Color32::from_rgb(0x3d, 0x9b, 0xd0), |s| s.state.x),
            ("θ1 − π/2", Color32::from_rgb(0xe0, 0xa0, 0x30), th1_rel),
            ("θ2 (wrapped)", Color32::from_rgb(0x9a, 0x6c, 0xd8), |s| {
                wrap_pi(s.state.th2)
            }),
        ],
        Second::Inputs => [
            ("u1 (N)", Color32::from_rgb(0x2e, 0x9e, 0x4f), |s| s.u[0]),
            ("u2 (N·m)", Color32::from_rgb(0x9a, 0x6c, 0xd8), |s| s.u[1]),
            ("", Color32::TRANSPARENT, |_| f64::NAN),
        ],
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
/// for both plots, enabled for the inputs, so the row never changes).
pub fn bar(ui: &mut egui::Ui, opts: &mut PlotOptions) {
    let last = format!("last {PLOT_WINDOW} s");
    ui.horizontal(|ui| {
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

/// Pushes (a line) and drags (a band) inside `t0..=t1`.
fn perturbation_marks(p: &mut egui_plot::PlotUi, marks: &[Mark], t0: f64, t1: f64) {
    for m in marks.iter().filter(|m| m.t1 >= t0 && m.t0 <= t1) {
        if m.kind == "push" {
            p.vline(VLine::new("push", m.t0).color(PUSH.gamma_multiply(0.8)));
        } else {
            p.span(Span::new("drag", m.t0..=m.t1.max(m.t0 + 1e-3)).fill(PUSH.gamma_multiply(0.2)));
        }
    }
}

/// The ghost's colour in both plots.
fn faint() -> Color32 {
    Color32::GRAY.gamma_multiply(0.6)
}

/// What both plots share this frame: the time axis, the samples on it,
/// their height and the series hidden (as at the frame's start, so a
/// click on a legend shows next frame in both plots alike).
struct Frame<'a> {
    t0: f64,
    t_now: f64,
    /// The time axis's right end (a rolling window's is ahead of `t_now`).
    x_max: f64,
    visible: Vec<&'a Sample>,
    /// The ghost's samples in view (None: no ghost).
    ghost: Option<Vec<&'a Sample>>,
    perturbations: &'a [Mark],
    height: f32,
    hidden: Vec<&'static str>,
}

impl Frame<'_> {
    fn on(&self, name: &str) -> bool {
        !self.hidden.contains(&name)
    }

    /// A plot of this frame's height on the shared time axis.
    fn plot(&self, id: &str) -> Plot<'static> {
        Plot::new(id.to_owned())
            .height(self.height)
            .x_grid_spacer(uniform_grid_spacer(nice_steps))
            .y_grid_spacer(uniform_grid_spacer(nice_steps))
            .x_axis_formatter(tick_label)
            .y_axis_formatter(tick_label)
            .link_axis(egui::Id::unique("dipc-plots"), [true, false])
            .x_axis_label("t (s)")
    }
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
    let frame = Frame {
        t0,
        t_now,
        x_max: opts.window.map_or(t_now.max(1.0), |w| t0 + w),
        visible: live.trace().between(t0, t_now).collect(),
        ghost: extras.ghost.map(|g| g.between(t0, t_now).collect()),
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
    let second = second_plot(ui, &frame, opts, &series);
    vec![energy, second]
}

/// The energy plot's legend: the paper's entries, recovery's when the
/// run has them, and the ghost's.
fn energy_legend(live: &Live, frame: &Frame<'_>) -> Vec<(&'static str, Color32)> {
    let mut entries = vec![
        ("E2", E2_COLOR),
        ("E2T", Color32::GRAY),
        ("manoeuvre", MANOEUVRE),
        ("brake", BRAKE),
        ("LQR", LQR),
        ("push, drag", PUSH),
    ];
    // Recovery markers only when the run has them: the paper's legend stays.
    let events = live.controller().chosen().events();
    if events.iter().any(|e| e.to == ModeId::SwingUp(Mode::Remove)) {
        entries.push(("removal", REMOVAL));
    }
    if events.iter().any(|e| e.to == ModeId::SwingUp(Mode::Stop)) {
        entries.push(("re-catch", RECATCH));
    }
    if frame.ghost.is_some() {
        entries.push(("ghost", faint()));
    }
    entries
}

/// E2 against E2T, with the mode switches and the perturbations marked;
/// returns the data area.
fn energy_plot(ui: &mut egui::Ui, live: &Live, f: &Frame<'_>) -> egui::Rect {
    let e2t = live.e2_target();
    let r = f
        .plot("energy")
        .y_axis_label("J")
        .include_y(0.0)
        .include_y((e2t * 1.1).max(ENERGY_FLOOR))
        .show(ui, |p| {
            p.set_plot_bounds_x(f.t0..=f.x_max);
            if f.on("E2T") {
                p.hline(HLine::new("E2T", e2t).color(Color32::GRAY));
            }
            if f.on("E2") {
                p.line(Line::new("E2", series(&f.visible, |s| s.e2)).color(E2_COLOR));
            }
            if let Some(ghost) = f.ghost.as_ref().filter(|_| f.on("ghost")) {
                p.line(Line::new("E2 (ghost)", series(ghost, |s| s.e2)).color(faint()));
            }
            let events = live.controller().chosen().events();
            if let Some(t) = live
                .metrics()
                .t_lqr
                .filter(|_| events.is_empty() && f.on("LQR"))
            {
                p.vline(VLine::new("LQR", t).color(LQR));
            }
            for e in events.iter().filter(|e| e.t >= f.t0 && e.t <= f.t_now) {
                let (name, color) = match e.to {
                    ModeId::SwingUp(Mode::PumpCcw | Mode::PumpCw) => ("manoeuvre", MANOEUVRE),
                    ModeId::SwingUp(Mode::Brake) => ("brake", BRAKE),
                    ModeId::SwingUp(Mode::Lqr) | ModeId::CartEnergy(EnergyMode::Lqr) => {
                        ("LQR", LQR)
                    }
                    ModeId::SwingUp(Mode::Remove) => ("removal", REMOVAL),
                    ModeId::SwingUp(Mode::Stop) => ("re-catch", RECATCH),
                    _ => continue,
                };
                if f.on(name) {
                    p.vline(VLine::new(name, e.t).color(color.gamma_multiply(0.6)));
                }
            }
            if f.on("push, drag") {
                perturbation_marks(p, f.perturbations, f.t0, f.t_now);
            }
        });
    *r.transform.frame()
}

/// The states or the inputs (`series`), clipped if asked, with the
/// perturbations marked; returns the data area.
fn second_plot(
    ui: &mut egui::Ui,
    f: &Frame<'_>,
    opts: &PlotOptions,
    series_spec: &[(&'static str, Color32, Value)],
) -> egui::Rect {
    let (unit, floor) = match opts.second {
        Second::States => ("m, rad", STATE_FLOOR),
        Second::Inputs => ("N, N·m", INPUT_FLOOR),
    };
    let r = f
        .plot("second")
        .y_axis_label(unit)
        .include_y(-floor)
        .include_y(floor)
        .show(ui, |p| {
            p.set_plot_bounds_x(f.t0..=f.x_max);
            if let (Some(c), Second::Inputs) = (opts.clip_inputs, opts.second) {
                p.set_plot_bounds_y(-c..=c);
            }
            for (name, color, value) in series_spec.iter().filter(|s| !s.0.is_empty()) {
                if f.on(name) {
                    p.line(Line::new(*name, series(&f.visible, value)).color(*color));
                }
                if let Some(ghost) = f.ghost.as_ref().filter(|_| f.on("ghost")) {
                    let g = format!("{name} (ghost)");
                    p.line(Line::new(g, series(ghost, value)).color(faint()));
                }
            }
            if f.on("push, drag") {
                perturbation_marks(p, f.perturbations, f.t0, f.t_now);
            }
        });
    *r.transform.frame()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::Law;
    use crate::model::State;

    #[test]
    fn decimation_keeps_spikes_and_bounds_the_points() {
        let samples: Vec<Sample> = (0..100_000)
            .map(|i| Sample {
                t: i as f64 * 1e-3,
                state: State::default(),
                u: [
                    if i == 43_210 {
                        500.0
                    } else {
                        (i as f64 * 0.01).sin()
                    },
                    0.0,
                ],
                e2: 0.0,
                mode: ModeId::SwingUp(Mode::Hold),
                law: Law::Case2,
            })
            .collect();
        let refs: Vec<&Sample> = samples.iter().collect();
        let pts = series(&refs, |s| s.u[0]).points().to_vec();
        assert!(pts.len() <= MAX_POINTS + 1, "{}", pts.len());
        assert!(pts.iter().any(|p| p.y == 500.0), "the spike survives");
        assert!(pts.windows(2).all(|w| w[0].x <= w[1].x), "time order");
        assert_eq!(pts.last().unwrap().x, samples.last().unwrap().t);
    }
}
