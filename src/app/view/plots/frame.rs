//! What both plots share: the frame's time axis and samples, the 1–2–10
//! grid and its labels, the decimation that keeps a long run's spikes,
//! the ghost's colour and the marks of pushes and drags.

use eframe::egui;
use egui::Color32;
use egui_plot::{uniform_grid_spacer, GridInput, GridMark, Plot, PlotPoints, Span, VLine};

use crate::sim::Sample;

use crate::app::session::marks::Mark;

/// What both plots share this frame: the time axis, the samples on it,
/// their height and the series hidden (as at the frame's start, so a
/// click on a legend shows next frame in both plots alike).
pub struct Frame<'a> {
    pub t0: f64,
    pub t_now: f64,
    /// The time axis's right end (a rolling window's is ahead of `t_now`).
    pub x_max: f64,
    pub visible: Vec<&'a Sample>,
    /// The ghost's samples in view (None: no ghost).
    pub ghost: Option<Vec<&'a Sample>>,
    pub perturbations: &'a [Mark],
    pub height: f32,
    pub hidden: Vec<&'static str>,
}

impl Frame<'_> {
    pub fn on(&self, name: &str) -> bool {
        !self.hidden.contains(&name)
    }

    /// A plot of this frame's height on the shared time axis.
    pub fn plot(&self, id: &str) -> Plot<'static> {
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

/// Points drawn per series at most (two per bucket: see [`series`]).
pub const MAX_POINTS: usize = 1200;

/// The points of one series, at most two per bucket of samples: each
/// bucket's minimum and maximum in time order, so a brake's spike survives
/// the decimation however long the run.
pub fn series(samples: &[&Sample], f: impl Fn(&Sample) -> f64) -> PlotPoints<'static> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{Law, Mode, ModeId};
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
                estimate_error: None,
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
