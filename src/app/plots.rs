//! Live plots (egui_plot): E2 against E2T with the mode switches marked,
//! and the states or the inputs. Drawing is decimated to a bounded number
//! of points, so a long run keeps its frame rate.

use eframe::egui;
use egui_plot::{uniform_grid_spacer, GridInput, HLine, Legend, Line, Plot, PlotPoints, VLine};

use crate::control::Mode;
use crate::model::wrap_pi;
use crate::sim::{Sample, Trace};

use super::live::Live;

/// Grid steps on a 1–2–10 ladder: egui_plot's default jumps by 10×, which
/// on a short plot leaves a single tick label (the y axis of a 0…0.7 J plot
/// 150 px high showed only "0"). No 5s: the default label formatter picks
/// its decimals by rounding log10(step), which prints 0.5-steps as integers.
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

/// Points drawn per series at most (two per bucket: see [`series`]).
const MAX_POINTS: usize = 1200;

/// Which second plot is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Second {
    States,
    Inputs,
}

/// User choices for the plots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlotOptions {
    /// Rolling window width (s); `None` shows the whole run.
    pub window: Option<f64>,
    pub second: Second,
    /// Clip the input plot to ±this (N, N·m); `None` shows the true peaks.
    pub clip_inputs: Option<f64>,
}

impl Default for PlotOptions {
    fn default() -> Self {
        Self {
            window: Some(10.0),
            second: Second::States,
            clip_inputs: None,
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

/// The plots up to `t_now`; `ghost` is the ghost run's or a recording's trace.
pub fn show(ui: &mut egui::Ui, live: &Live, ghost: Option<&Trace>, opts: &PlotOptions, t_now: f64) {
    let t0 = opts.window.map_or(0.0, |w| (t_now - w).max(0.0));
    let visible: Vec<&Sample> = live.trace().between(t0, t_now).collect();
    let ghost_visible: Vec<&Sample> = ghost
        .map(|g| g.between(t0, t_now).collect())
        .unwrap_or_default();
    let faint = egui::Color32::GRAY.gamma_multiply(0.6);
    let link = egui::Id::unique("dipc-plots");
    let x_max = opts.window.map_or(t_now.max(1.0), |w| t0 + w);
    let h = (ui.available_height() * 0.5 - 6.0).max(80.0);
    let e2t = live.e2_target();
    Plot::new("energy")
        .height(h)
        .x_grid_spacer(uniform_grid_spacer(nice_steps))
        .y_grid_spacer(uniform_grid_spacer(nice_steps))
        .legend(Legend::default())
        .link_axis(link, [true, false])
        .x_axis_label("t (s)")
        .y_axis_label("J")
        .include_y(0.0)
        .include_y(e2t * 1.1)
        .show(ui, |p| {
            p.set_plot_bounds_x(t0..=x_max);
            p.hline(HLine::new("E2T", e2t).color(egui::Color32::GRAY));
            p.line(
                Line::new("E2", series(&visible, |s| s.e2))
                    .color(egui::Color32::from_rgb(0xd9, 0x53, 0x4f)),
            );
            if ghost.is_some() {
                p.line(Line::new("E2 (ghost)", series(&ghost_visible, |s| s.e2)).color(faint));
            }
            let events = live.controller().swing_up().map_or(&[][..], |c| c.events());
            if let Some(t) = live.metrics().t_lqr.filter(|_| events.is_empty()) {
                p.vline(VLine::new("LQR", t).color(egui::Color32::from_rgb(0x3d, 0x7b, 0xe0)));
            }
            for e in events.iter().filter(|e| e.t >= t0 && e.t <= t_now) {
                let (name, color) = match e.to {
                    Mode::PumpCcw | Mode::PumpCw => {
                        ("manoeuvre", egui::Color32::from_rgb(0x2e, 0x9e, 0x4f))
                    }
                    Mode::Brake => ("brake", egui::Color32::from_rgb(0xe0, 0x6c, 0x20)),
                    Mode::Lqr => ("LQR", egui::Color32::from_rgb(0x3d, 0x7b, 0xe0)),
                    _ => continue,
                };
                p.vline(VLine::new(name, e.t).color(color.gamma_multiply(0.6)));
            }
        });
    let plot = Plot::new("second")
        .height(h)
        .x_grid_spacer(uniform_grid_spacer(nice_steps))
        .y_grid_spacer(uniform_grid_spacer(nice_steps))
        .legend(Legend::default())
        .link_axis(link, [true, false])
        .x_axis_label("t (s)");
    match opts.second {
        Second::States => {
            plot.y_axis_label("m, rad").show(ui, |p| {
                p.set_plot_bounds_x(t0..=x_max);
                p.line(Line::new("x (m)", series(&visible, |s| s.state.x)));
                p.line(Line::new(
                    "θ1 − π/2",
                    series(&visible, |s| {
                        wrap_pi(s.state.th1 - std::f64::consts::FRAC_PI_2)
                    }),
                ));
                p.line(Line::new(
                    "θ2 (wrapped)",
                    series(&visible, |s| wrap_pi(s.state.th2)),
                ));
                if ghost.is_some() {
                    let rel = |s: &Sample| wrap_pi(s.state.th1 - std::f64::consts::FRAC_PI_2);
                    p.line(Line::new("θ1 − π/2 (ghost)", series(&ghost_visible, rel)).color(faint));
                    p.line(
                        Line::new("x (ghost)", series(&ghost_visible, |s| s.state.x)).color(faint),
                    );
                }
            });
        }
        Second::Inputs => {
            plot.y_axis_label("N, N·m").show(ui, |p| {
                p.set_plot_bounds_x(t0..=x_max);
                if let Some(c) = opts.clip_inputs {
                    p.set_plot_bounds_y(-c..=c);
                }
                p.line(Line::new("u1 (N)", series(&visible, |s| s.u[0])));
                p.line(Line::new("u2 (N·m)", series(&visible, |s| s.u[1])));
                if ghost.is_some() {
                    p.line(
                        Line::new("u1 (ghost)", series(&ghost_visible, |s| s.u[0])).color(faint),
                    );
                    p.line(
                        Line::new("u2 (ghost)", series(&ghost_visible, |s| s.u[1])).color(faint),
                    );
                }
            });
        }
    }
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
                mode: "hold",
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
