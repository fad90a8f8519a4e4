//! A plotted series, drawn as egui_plot's `Line` draws a dense solid one:
//! one band point per pixel column, the column's extremes widened by the
//! stroke's width (a polyline where the points are sparser than the
//! pixels). Two things differ, neither visible: fewer copies of the points
//! a frame (`Line` collects them into runs of runs, then into band points),
//! and the columns a straight edge passes within [`TOLERANCE`] of are left
//! out of the band's outline. At balance most of a long run is flat, and its
//! outline carried a point per pixel that changed nothing drawn, each one
//! tessellated every frame (the plots were half the app's frame).

use eframe::egui;
use egui::epaint::{BandPoint, BandShape};
use egui::{Color32, Pos2, Shape, Stroke, Ui};
use egui_plot::{
    ClosestElem, PlotBounds, PlotGeometry, PlotItem, PlotItemBase, PlotPoint, PlotTransform,
};

/// egui_plot's default line width (px).
const WIDTH: f32 = 1.5;

/// How far (px) a left-out column's edge may lie from the straight edge
/// drawn in its place.
const TOLERANCE: f32 = 0.05;

/// A named series of points in time order, in one colour.
pub struct Series {
    base: PlotItemBase,
    points: Vec<PlotPoint>,
    color: Color32,
}

impl Series {
    pub fn new(name: impl Into<String>, points: &[[f64; 2]], color: Color32) -> Self {
        Self {
            base: PlotItemBase::new(name.into()),
            points: points.iter().map(|&p| p.into()).collect(),
            color,
        }
    }
}

impl PlotItem for Series {
    fn shapes(&self, ui: &Ui, transform: &PlotTransform, shapes: &mut Vec<Shape>) {
        let clip = ui.clip_rect();
        let x0 = transform.value_from_position(clip.min).x;
        let x1 = transform.value_from_position(clip.max).x;
        let (x0, x1) = (x0.min(x1), x0.max(x1));
        let screen = affine(transform);
        let mut run: Vec<Pos2> = Vec::with_capacity(self.points.len());
        // Runs of segments that cross the clip rect, as `Line` cuts them.
        let mut prev: Option<(PlotPoint, Pos2)> = None;
        for &b in &self.points {
            let pb = screen(b);
            if let Some((a, pa)) = prev {
                let crosses_x = a.x.min(b.x) <= x1 && x0 <= a.x.max(b.x);
                if crosses_x && clip.intersects(egui::Rect::from_two_pos(pa, pb)) {
                    if run.last() != Some(&pa) {
                        run.push(pa);
                    }
                    run.push(pb);
                } else if !run.is_empty() {
                    self.draw(&run, shapes);
                    run.clear();
                }
            }
            prev = Some((b, pb));
        }
        if let [only] = self.points.as_slice() {
            let p = screen(*only);
            if clip.contains(p) {
                run.push(p);
            }
        }
        if !run.is_empty() {
            self.draw(&run, shapes);
        }
    }

    fn initialize(&mut self, _x_range: std::ops::RangeInclusive<f64>) {}

    fn color(&self) -> Color32 {
        self.color
    }

    fn geometry(&self) -> PlotGeometry<'_> {
        PlotGeometry::Points(&self.points)
    }

    fn bounds(&self) -> PlotBounds {
        let mut b = PlotBounds::NOTHING;
        for p in &self.points {
            b.extend_with(p);
        }
        b
    }

    fn base(&self) -> &PlotItemBase {
        &self.base
    }

    fn base_mut(&mut self) -> &mut PlotItemBase {
        &mut self.base
    }

    /// The nearer end of the nearest segment, as `Line` hovers.
    fn find_closest(&self, point: Pos2, transform: &PlotTransform) -> Option<ClosestElem> {
        let at = |i: usize| transform.position_from_point(&self.points[i]);
        if self.points.len() <= 1 {
            return (!self.points.is_empty()).then(|| ClosestElem {
                index: 0,
                dist_sq: point.distance_sq(at(0)),
            });
        }
        (0..self.points.len() - 1)
            .map(|i| {
                let (p0, p1) = (at(i), at(i + 1));
                let index = if point.distance_sq(p0) <= point.distance_sq(p1) {
                    i
                } else {
                    i + 1
                };
                ClosestElem {
                    index,
                    dist_sq: dist_sq_to_segment(point, p0, p1),
                }
            })
            .min_by(|a, b| a.dist_sq.total_cmp(&b.dist_sq))
    }
}

impl Series {
    /// One run in screen space: a band if it has more points than pixel
    /// columns, else the polyline.
    fn draw(&self, run: &[Pos2], shapes: &mut Vec<Shape>) {
        let mut columns = columns(run);
        if 1 < columns.len() && columns.len() < run.len() && run.is_sorted_by(|a, b| a.x <= b.x) {
            for c in &mut columns {
                c.y = c.y.expand(0.5 * WIDTH);
            }
            shapes.push(BandShape::filled(simplify(&columns), self.color).into());
        } else if let [only] = run {
            shapes.push(Shape::circle_filled(*only, 0.5 * WIDTH, self.color));
        } else {
            shapes.push(Shape::line(run.to_vec(), Stroke::new(WIDTH, self.color)));
        }
    }
}

/// `transform` as one multiply-add an axis (it is affine, its bounds' ends
/// map to the frame's edges, swapped if an axis is inverted), inlined: the
/// points are thousands a frame.
fn affine(transform: &PlotTransform) -> impl Fn(PlotPoint) -> Pos2 {
    let (min, max) = (transform.bounds().min(), transform.bounds().max());
    let lo = transform.position_from_point(&PlotPoint::new(min[0], min[1]));
    let hi = transform.position_from_point(&PlotPoint::new(max[0], max[1]));
    let axis = |i: usize, lo: f32, hi: f32| {
        let scale = (f64::from(hi) - f64::from(lo)) / (max[i] - min[i]);
        move |v: f64| (f64::from(lo) + (v - min[i]) * scale) as f32
    };
    let (x, y) = (axis(0, lo.x, hi.x), axis(1, lo.y, hi.y));
    move |p| Pos2::new(x(p.x), y(p.y))
}

/// The run's points merged into columns a pixel wide from their first
/// point, as egui_plot's band: each column's extremes, at its middle (the
/// first at its start, the last at the run's last point).
fn columns(run: &[Pos2]) -> Vec<BandPoint> {
    let mut out: Vec<BandPoint> = Vec::with_capacity(run.len());
    let Some(&first) = run.first() else {
        return out;
    };
    // The open column, in registers: updating it in the vector each point
    // waited on the store before.
    let (mut x, mut lo, mut hi) = (first.x, first.y, first.y);
    for &p in &run[1..] {
        let open = x.is_finite() && lo.is_finite() && hi.is_finite() && p.is_finite();
        if open && x <= p.x && p.x - x <= 1.0 {
            lo = lo.min(p.y);
            hi = hi.max(p.y);
        } else {
            out.push(BandPoint::new(x, lo..=hi));
            (x, lo, hi) = (p.x, p.y, p.y);
        }
    }
    out.push(BandPoint::new(x, lo..=hi));
    for c in out.iter_mut().skip(1) {
        c.x += 0.5;
    }
    if let (Some(c), Some(p)) = (out.last_mut(), run.last()) {
        c.x = p.x;
    }
    out
}

/// The band points a straight outline needs: a point is left out where
/// both its edges lie within [`TOLERANCE`] of the edges drawn from the
/// last point kept to the next kept one. Each kept segment satisfies every
/// point it spans (a cone of slopes from its start, narrowed by each
/// point passed), so the error never adds up along a slow curve.
fn simplify(points: &[BandPoint]) -> Vec<BandPoint> {
    let Some(&first) = points.first() else {
        return Vec::new();
    };
    let open = [f32::NEG_INFINITY, f32::INFINITY];
    let mut out = vec![first];
    let mut anchor = 0;
    // Allowed slopes from the anchor, of the lower edge and the upper one.
    let (mut lo, mut hi) = (open, open);
    for (i, &p) in points.iter().enumerate().skip(1) {
        let dx = p.x - points[anchor].x;
        if !(dx > 0.0 && p.is_finite() && points[anchor].is_finite()) {
            // No slope to it, or a gap in the band: kept, and a new start.
            if i - 1 > anchor {
                out.push(points[i - 1]);
            }
            out.push(p);
            (anchor, lo, hi) = (i, open, open);
            continue;
        }
        let a = points[anchor];
        let fits = (lo[0]..=lo[1]).contains(&((p.y.min - a.y.min) / dx))
            && (hi[0]..=hi[1]).contains(&((p.y.max - a.y.max) / dx));
        if !fits {
            // The segment ends at the point before (it fitted: the cones
            // are open right after an anchor); this one starts the next.
            out.push(points[i - 1]);
            (anchor, lo, hi) = (i - 1, open, open);
        }
        let a = points[anchor];
        let dx = p.x - a.x;
        lo = narrow(
            lo,
            (p.y.min - TOLERANCE - a.y.min) / dx,
            (p.y.min + TOLERANCE - a.y.min) / dx,
        );
        hi = narrow(
            hi,
            (p.y.max - TOLERANCE - a.y.max) / dx,
            (p.y.max + TOLERANCE - a.y.max) / dx,
        );
    }
    if anchor != points.len() - 1 {
        out.push(points[points.len() - 1]);
    }
    out
}

/// The slope interval `[a, b]` intersected with `[min(s, t), max(s, t)]`.
fn narrow([a, b]: [f32; 2], s: f32, t: f32) -> [f32; 2] {
    [a.max(s.min(t)), b.min(s.max(t))]
}

/// The squared distance from `p` to the segment `a`–`b`.
fn dist_sq_to_segment(p: Pos2, a: Pos2, b: Pos2) -> f32 {
    let ab = b - a;
    let len_sq = ab.length_sq();
    if len_sq == 0.0 {
        return p.distance_sq(a);
    }
    let t = (ab.dot(p - a) / len_sq).clamp(0.0, 1.0);
    p.distance_sq(a + t * ab)
}

#[cfg(test)]
mod tests {
    use super::*;
    use egui::Rangef;

    /// A band of `n` columns a pixel apart, edges `f(x)` ± 1.
    fn band(n: usize, f: impl Fn(f32) -> f32) -> Vec<BandPoint> {
        (0..n)
            .map(|i| {
                let x = i as f32;
                BandPoint::new(x, (f(x) - 1.0)..=(f(x) + 1.0))
            })
            .collect()
    }

    /// The edges of `kept` at `x`, linearly between its points.
    fn edges_at(kept: &[BandPoint], x: f32) -> (f32, f32) {
        let j = kept.partition_point(|p| p.x < x).clamp(1, kept.len() - 1);
        let (a, b) = (kept[j - 1], kept[j]);
        let t = (x - a.x) / (b.x - a.x);
        let lerp = |p: f32, q: f32| p + t * (q - p);
        (lerp(a.y.min, b.y.min), lerp(a.y.max, b.y.max))
    }

    /// Every left-out column within the tolerance (and a rounding's
    /// worth) of the outline drawn in its place.
    fn assert_close(all: &[BandPoint], kept: &[BandPoint]) {
        assert_eq!(kept.first().map(|p| p.x), all.first().map(|p| p.x));
        assert_eq!(kept.last().map(|p| p.x), all.last().map(|p| p.x));
        for p in all {
            let (lo, hi) = edges_at(kept, p.x);
            let err = (lo - p.y.min).abs().max((hi - p.y.max).abs());
            assert!(err <= TOLERANCE * 1.01 + 1e-4, "x {}: off by {err} px", p.x);
        }
    }

    #[test]
    fn a_flat_band_is_its_two_ends_and_a_spike_survives() {
        let flat = band(600, |_| 100.0);
        assert_eq!(simplify(&flat).len(), 2);
        let spike = band(600, |x| if x == 300.0 { 40.0 } else { 100.0 });
        let kept = simplify(&spike);
        assert!(kept.iter().any(|p| p.x == 300.0 && p.y.min == 39.0));
        assert_close(&spike, &kept);
    }

    #[test]
    fn a_slow_curve_does_not_drift_and_a_fast_one_is_kept_whole() {
        // Each column is within the tolerance of the chord of its
        // neighbours here: a greedy test against those would drift.
        let slow = band(2000, |x| 1e-4 * (x - 1000.0).powi(2));
        let kept = simplify(&slow);
        assert_close(&slow, &kept);
        assert!(
            kept.len() < slow.len() / 4,
            "{} of {}",
            kept.len(),
            slow.len()
        );
        let fast = band(600, |x| 50.0 * (x * 0.7).sin());
        let kept = simplify(&fast);
        assert_close(&fast, &kept);
        assert!(kept.len() > 550, "{}", kept.len());
    }

    #[test]
    fn gaps_and_vertical_steps_are_kept() {
        let mut b = band(100, |x| if x < 70.0 { 10.0 } else { 15.0 });
        b[50].y = Rangef::new(f32::NAN, f32::NAN);
        b[70].x = b[69].x;
        let kept = simplify(&b);
        assert!(kept.iter().any(|p| !p.is_finite()), "the gap is kept");
        let step: Vec<_> = kept
            .iter()
            .filter(|p| p.x == 69.0)
            .map(|p| p.y.min)
            .collect();
        assert_eq!(step, [9.0, 14.0], "both sides of the step");
        assert!(kept.len() < 12, "{}", kept.len());
    }
}

/// Drawn through wgpu on lavapipe, as egui_plot's `Line` draws the same
/// points: the pixels agree.
#[cfg(all(test, not(target_arch = "wasm32")))]
mod rendered {
    use super::*;
    use egui_kittest::Harness;
    use egui_plot::{Line, Plot};

    /// The plot of `series` drawn with `Line`s or with [`Series`].
    fn render(series: &[Vec<[f64; 2]>], ours: bool) -> Vec<u8> {
        let series = series.to_vec();
        let mut h = Harness::builder()
            .with_size(egui::vec2(640.0, 360.0))
            .wgpu()
            .build_ui(move |ui| {
                Plot::new("p").show(ui, |p| {
                    for (k, pts) in series.iter().enumerate() {
                        let color = Color32::from_rgb(200, 40 * k as u8, 90);
                        let name = format!("s{k}");
                        if ours {
                            p.add(Series::new(name, pts, color));
                        } else {
                            p.line(Line::new(name, pts.clone()).color(color));
                        }
                    }
                });
            });
        h.run();
        h.render().expect("render").into_raw()
    }

    #[test]
    fn dense_sparse_flat_and_spiky_series_look_as_lines_do() {
        let n = 1200;
        let t = |i: usize| i as f64 / n as f64 * 60.0;
        let series = vec![
            // Swing-up then balance, with one spike.
            (0..n)
                .map(|i| {
                    let (t, spike) = (t(i), if i == 900 { 1.5 } else { 0.0 });
                    [t, (3.0 * t).sin() * (-t / 4.0).exp() + spike]
                })
                .collect(),
            // Fast, above it: many samples a pixel column.
            (0..n)
                .map(|i| [t(i), 3.0 + 0.5 * (40.0 * t(i)).cos()])
                .collect(),
            // Sparse, below: a polyline.
            (0..40)
                .map(|i| [i as f64 * 1.5, -2.0 + 0.02 * i as f64])
                .collect::<Vec<_>>(),
        ];
        let (a, b) = (render(&series, false), render(&series, true));
        assert_eq!(a.len(), b.len());
        let diffs: Vec<u8> = a
            .chunks(4)
            .zip(b.chunks(4))
            .map(|(p, q)| (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0))
            .filter(|&d| d > 0)
            .collect();
        let worst = diffs.iter().copied().max().unwrap_or(0);
        // Anti-aliasing's rounding at a few edge pixels, never a missing
        // or moved stroke (that would differ by most of 255).
        assert!(worst <= 32, "a pixel differs by {worst}");
        assert!(
            diffs.len() < a.len() / 4 / 100,
            "{} pixels differ",
            diffs.len()
        );
    }
}
