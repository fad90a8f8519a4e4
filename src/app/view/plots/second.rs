//! The second plot: the states or the inputs, clipped if asked, with the
//! ghost's and the perturbations marked.

use eframe::egui;
use egui::Color32;
use egui_plot::Line;

use crate::model::wrap_pi;
use crate::sim::Sample;

use super::frame::{faint, perturbation_marks, Frame};
use super::pyramid::Value;

/// The smallest half-span of the y axis: at rest the data are rounding
/// noise (1e-9), which must not fill the axis.
const STATE_FLOOR: f64 = 0.1;
const INPUT_FLOOR: f64 = 1.0;

/// Which second plot is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Second {
    States,
    Inputs,
}

fn th1_rel(s: &Sample) -> f64 {
    wrap_pi(s.state.th1 - std::f64::consts::FRAC_PI_2)
}

/// The second plot's series: name, colour, value.
pub fn second_series(which: Second) -> [(&'static str, Color32, Value); 3] {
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

/// The states or the inputs (`series`), the inputs clipped to ±`clip`
/// if asked, with the perturbations marked; returns the data area.
pub fn second_plot(
    ui: &mut egui::Ui,
    f: &Frame<'_>,
    which: Second,
    clip: Option<f64>,
    series_spec: &[(&'static str, Color32, Value)],
) -> egui::Rect {
    let (unit, floor) = match which {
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
            if let (Some(c), Second::Inputs) = (clip, which) {
                p.set_plot_bounds_y(-c..=c);
            }
            for (name, color, value) in series_spec.iter().filter(|s| !s.0.is_empty()) {
                if f.on(name) {
                    p.line(Line::new(*name, f.series(name, *value)).color(*color));
                }
                if let Some(ghost) = f.ghost_series(name, *value) {
                    p.line(Line::new(format!("{name} (ghost)"), ghost).color(faint()));
                }
            }
            if f.on("push, drag") {
                perturbation_marks(p, f.perturbations, f.t0, f.t_now);
            }
        });
    *r.transform.frame()
}
