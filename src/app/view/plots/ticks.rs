//! The plots' ticks and their labels. The time axis steps on a nested
//! 1–2–10 ladder; a y axis has one step for all its ticks, chosen from the
//! plot's height so that at least three labelled ticks fall in its range
//! (egui_plot's own ladder, and the nested one, left a short E2 plot with
//! a single label, "0").

use std::ops::RangeInclusive;

use egui_plot::{AxisHints, GridInput, GridMark};

/// egui_plot's finest grid line spacing (px), set on every plot: a
/// [`GridInput::base_step_size`] is this many pixels of the axis.
pub const GRID_PX: f32 = 8.0;

/// A y label's height (px) with a little air: labelled ticks closer than
/// this are not drawn by egui_plot (and would touch).
const LABEL_PX: f64 = 18.0;

/// Steps of the y ladder within a decade: 2.5 bridges 2 and 5, so a step
/// is never more than twice the smallest that would do.
const LADDER: [f64; 4] = [1.0, 2.0, 2.5, 5.0];

/// Grid steps on a nested 1–2–10 ladder for the time axis: egui_plot's
/// default jumps by 10×. Nested, so the labels of two levels never collide
/// (a 5 between 2 and 10 would put 0.5 beside 0.6).
pub fn nice_steps(input: GridInput) -> [f64; 3] {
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

/// The y axis's hints: its labels fully drawn from [`LABEL_PX`] apart (the
/// ticks are chosen that far apart, see [`y_ticks`]).
pub fn y_axis() -> AxisHints<'static> {
    AxisHints::new_y()
        .formatter(label)
        .label_spacing(GRID_PX..=LABEL_PX as f32)
}

/// The y axis's ticks: multiples of one step of the 1–2–2.5–5 ladder, the
/// smallest at least [`LABEL_PX`] apart, finer only if fewer than three
/// would fall in the range.
pub fn y_ticks(input: GridInput) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    let px = input.base_step_size / f64::from(GRID_PX);
    if !(hi > lo && px > 0.0 && (hi - lo).is_finite()) {
        return Vec::new();
    }
    let count = |s: f64| (hi / s).floor() - (lo / s).ceil() + 1.0;
    let mut i = ladder_index(px * LABEL_PX);
    while count(step(i)) < 3.0 {
        i -= 1;
    }
    let s = step(i);
    let first = (lo / s).ceil() as i64;
    (0..count(s) as i64)
        .map(|k| GridMark {
            value: (first + k) as f64 * s,
            step_size: s,
        })
        .collect()
}

/// The `i`th step of the ladder: 1, 2, 2.5, 5 times 10^(i div 4).
fn step(i: i64) -> f64 {
    LADDER[i.rem_euclid(4) as usize] * 10f64.powi(i.div_euclid(4) as i32)
}

/// The index of the smallest ladder step ≥ `min`.
fn ladder_index(min: f64) -> i64 {
    let mut i = 4 * min.log10().floor() as i64;
    while step(i) < min * (1.0 - 1e-9) {
        i += 1;
    }
    i
}

/// A tick label with the decimals its step needs (0.5 steps print "0.5",
/// 0.25 steps "0.25").
pub fn label(mark: GridMark, _range: &RangeInclusive<f64>) -> String {
    let s = mark.step_size.abs().max(1e-12);
    let decimals = (0..12)
        .find(|&d| {
            let scaled = s * 10f64.powi(d);
            (scaled - scaled.round()).abs() < 1e-6 * scaled
        })
        .unwrap_or(12) as usize;
    let v = if mark.value.abs() < s * 1e-6 {
        0.0
    } else {
        mark.value
    };
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The y ticks of a plot spanning `lo..hi` over `height` px, as
    /// egui_plot asks for them.
    fn ticks(lo: f64, hi: f64, height: f64) -> Vec<GridMark> {
        y_ticks(GridInput {
            bounds: (lo, hi),
            base_step_size: (hi - lo) / height * f64::from(GRID_PX),
        })
    }

    #[test]
    fn every_e2_range_gets_three_labelled_ticks() {
        // The E2 plot spans 0 (or the lowest E2, below 0 when link 2
        // hangs) to at least 0.1 J, egui_plot adding 5 % either side; a
        // zoom can show any part. Down to 80 px of data (the window's
        // shortest plots).
        let mut ranges = vec![(0.0, 0.05), (0.0, 4.0), (0.0, 0.1), (-0.62, 0.68)];
        for k in 0..200 {
            let hi = 0.05 * 1.03f64.powi(k);
            ranges.push((-0.05 * hi, 1.05 * hi));
            ranges.push((-0.7 * hi, hi));
        }
        for (lo, hi) in ranges {
            for height in [80.0, 97.0, 120.0, 150.0, 230.0, 400.0] {
                let t = ticks(lo, hi, height);
                let label_px = t[0].step_size / (hi - lo) * height;
                assert!(t.len() >= 3, "{lo}..{hi} J over {height} px: {t:?}");
                assert!(
                    label_px >= 16.0,
                    "{lo}..{hi} over {height} px: {label_px} px"
                );
                assert!(t.iter().all(|m| m.value >= lo && m.value <= hi));
                let labels: Vec<_> = t.iter().map(|m| label(*m, &(lo..=hi))).collect();
                let mut distinct = labels.clone();
                distinct.dedup();
                assert_eq!(distinct, labels, "labels tell the ticks apart");
            }
        }
        // The cases of the issue, over a short plot.
        let labels = |lo, hi| -> Vec<String> {
            ticks(lo, hi, 80.0)
                .iter()
                .map(|m| label(*m, &(lo..=hi)))
                .collect()
        };
        assert_eq!(labels(0.0, 0.05), ["0.00", "0.02", "0.04"]);
        assert_eq!(labels(0.0, 4.0), ["0", "1", "2", "3", "4"]);
        assert_eq!(labels(-0.034, 0.714), ["0.0", "0.2", "0.4", "0.6"]);
    }

    #[test]
    fn labels_have_the_decimals_of_their_step() {
        let l = |value, step_size| label(GridMark { value, step_size }, &(0.0..=1.0));
        assert_eq!(l(0.5, 0.5), "0.5");
        assert_eq!(l(0.75, 0.25), "0.75");
        assert_eq!(l(0.075, 0.025), "0.075");
        assert_eq!(l(20.0, 10.0), "20");
        assert_eq!(l(1e-17, 0.2), "0.0");
    }
}
