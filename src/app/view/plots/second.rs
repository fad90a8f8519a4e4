//! The second plot: the states, the inputs (clipped if asked) or the
//! observer's estimate error, with the ghost's and the perturbations marked.

use eframe::egui;
use egui::Color32;

use crate::model::wrap_pi;
use crate::sim::Sample;

use super::frame::{perturbation_marks, Frame};
use super::pyramid::Value;

/// The smallest half-span of the y axis: at rest the data are rounding
/// noise (1e-9), which must not fill the axis.
const STATE_FLOOR: f64 = 0.1;
const INPUT_FLOOR: f64 = 1.0;
/// In mm and mrad: a tenth of a 4096-count encoder's step is 0.15 mrad.
const ESTIMATE_FLOOR: f64 = 0.1;

/// Said in place of the estimate error when no observer runs.
pub const NO_OBSERVER: &str = "No estimate to compare: this run's controller reads its sensors directly. Switch on the state observer (Realism › Rig-ready controller) or pick the rig preset.";

/// Which second plot is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Second {
    States,
    Inputs,
    /// The observer's estimate − the truth (recorded, never fed back).
    Estimate,
}

/// Component `i` of a sample's estimate error, scaled by 1000 (mm, mrad);
/// 0 without an observer (then the plot says so instead of drawing).
fn error_milli(s: &Sample, i: usize) -> f64 {
    s.estimate_error.map_or(0.0, |e| 1e3 * e[i])
}

/// θ1 − π/2 in (−3π/2, π/2]: upright 0, hanging −π, the cut at link 1
/// pointing left, where neither rest lies (wrapping about the upright put
/// the cut at hanging, and a pendulum at rest drew a ±π square wave).
fn th1_rel(s: &Sample) -> f64 {
    wrap_pi(s.state.th1) - std::f64::consts::FRAC_PI_2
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
        Second::Estimate => [
            ("x error (mm)", Color32::from_rgb(0x3d, 0x9b, 0xd0), |s| {
                error_milli(s, 0)
            }),
            (
                "θ1 error (mrad)",
                Color32::from_rgb(0xe0, 0xa0, 0x30),
                |s| error_milli(s, 2),
            ),
            (
                "θ2 error (mrad)",
                Color32::from_rgb(0x9a, 0x6c, 0xd8),
                |s| error_milli(s, 4),
            ),
        ],
    }
}

/// The states, the inputs or the estimate error (`series`), the inputs
/// clipped to ±`clip` if asked, with the perturbations marked; returns the
/// data area. A run without an observer gets a line saying how to get one.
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
        Second::Estimate => ("mm, mrad", ESTIMATE_FLOOR),
    };
    let observed = f
        .live
        .0
        .iter()
        .next_back()
        .is_some_and(|s| s.estimate_error.is_some());
    if which == Second::Estimate && !observed {
        ui.label(NO_OBSERVER);
    }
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
            let drawn = which != Second::Estimate || observed;
            for (name, color, value) in series_spec.iter().filter(|s| drawn && !s.0.is_empty()) {
                if f.on(name) {
                    p.add(f.series(name, *value, *color));
                }
                if let Some(ghost) = f.ghost_series(name, *value) {
                    p.add(ghost);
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
    use crate::control::{Law, ModeId};
    use crate::model::State;

    fn at(th1: f64) -> Sample {
        Sample {
            t: 0.0,
            state: State::from_array([0.0, 0.0, th1, 0.0, 0.0, 0.0]),
            u: [0.0; 2],
            e2: 0.0,
            mode: ModeId::PASSIVE,
            law: Law::NONE,
            estimate_error: None,
        }
    }

    #[test]
    fn link_1_hanging_reads_minus_pi_on_both_sides_of_the_bottom() {
        // Wrapped about the upright, hanging sat on the cut: a rest with
        // a hair of noise drew a ±π square wave.
        let pi = std::f64::consts::PI;
        for d in [-1e-9, 0.0, 1e-9] {
            let v = th1_rel(&at(-pi / 2.0 + d));
            assert!((v + pi).abs() < 1e-6, "{d}: {v}");
        }
        assert!(th1_rel(&at(pi / 2.0)).abs() < 1e-12, "upright reads 0");
    }
}
