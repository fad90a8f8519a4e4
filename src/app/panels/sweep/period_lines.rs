//! The lines k3·T = 2 and k3·T = 1 over a control_rate × k3 sweep: where
//! a sampled brake starts to oscillate and where it diverges.

use eframe::egui;

use crate::study::sweep::Axis;

/// Over a control_rate × k3 map (either way round), the lines
/// k3·T = 2 and, dashed, k3·T = 1 (T = 1/rate), clipped to the map:
/// a brake −k3·θ̇1 held for a sample changes θ̇1 by 1 − k3·T, so above
/// them it oscillates and then diverges. True if either shows.
pub fn k3_period_lines(painter: &egui::Painter, map: egui::Rect, ax: &Axis, ay: &Axis) -> bool {
    let (x, y) = (ax.name.as_str(), ay.name.as_str());
    // The line k3·T = c as y of x on this map.
    let y_of: fn(f64, f64) -> f64 = match (x, y) {
        ("control_rate", "k3") => |x, c| c * x,
        ("k3", "control_rate") => |x, c| x / c,
        _ => return false,
    };
    let (Some(sx), Some(sy)) = (Screen::of(ax, map.width()), Screen::of(ay, map.height())) else {
        return false;
    };
    let at = |vx: f64, vy: f64| egui::pos2(map.left() + sx.pos(vx), map.bottom() - sy.pos(vy));
    let (left, right) = (sx.value(0.0), sx.value(map.width()));
    let white = egui::Color32::WHITE;
    let mut drawn = false;
    for (c, dashed) in [(2.0, false), (1.0, true)] {
        let ends = (at(left, y_of(left, c)), at(right, y_of(right, c)));
        let Some((a, b)) = clip(ends.0, ends.1, map) else {
            continue;
        };
        if dashed {
            painter.extend(egui::Shape::dashed_line(&[a, b], (1.5, white), 6.0, 4.0));
        } else {
            painter.line_segment([a, b], (2.0, white));
        }
        line_label(painter, map, a.lerp(b, 0.5), &format!("k3·T = {c}"));
        drawn = true;
    }
    drawn
}

/// A small label on a dark box centred at `at`, moved inside `map`.
fn line_label(painter: &egui::Painter, map: egui::Rect, at: egui::Pos2, text: &str) {
    let white = egui::Color32::WHITE;
    let galley = painter.layout_no_wrap(text.to_owned(), egui::FontId::proportional(11.0), white);
    let r = egui::Align2::CENTER_CENTER.anchor_size(at, galley.size());
    let shift = egui::vec2(
        (map.left() - r.left()).max(0.0) + (map.right() - r.right()).min(0.0),
        (map.top() - r.top()).max(0.0) + (map.bottom() - r.bottom()).min(0.0),
    );
    let r = r.translate(shift);
    painter.rect_filled(r.expand(2.0), 2.0, egui::Color32::from_black_alpha(160));
    painter.galley(r.min, galley, white);
}

/// How an axis's values map to points along the map (from its low edge):
/// each cell is centred on its value, as the cells are drawn.
#[derive(Clone, Copy)]
pub struct Screen {
    from: f64,
    /// Value per point.
    per_point: f64,
    /// Points from the edge to the first cell's centre.
    half_cell: f64,
}

impl Screen {
    /// None for an axis of one value or of an empty range.
    pub fn of(a: &Axis, len: f32) -> Option<Screen> {
        let cell = f64::from(len) / a.n as f64;
        let step = (a.to - a.from) / (a.n as f64 - 1.0);
        (a.n > 1 && step != 0.0 && step.is_finite()).then_some(Screen {
            from: a.from,
            per_point: step / cell,
            half_cell: 0.5 * cell,
        })
    }

    /// Points from the low edge to value v.
    pub fn pos(self, v: f64) -> f32 {
        (self.half_cell + (v - self.from) / self.per_point) as f32
    }

    /// The value `p` points from the low edge.
    fn value(self, p: f32) -> f64 {
        self.from + (f64::from(p) - self.half_cell) * self.per_point
    }
}

/// The part of the segment a–b inside `r` (Liang–Barsky), if any.
fn clip(a: egui::Pos2, b: egui::Pos2, r: egui::Rect) -> Option<(egui::Pos2, egui::Pos2)> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0_f32, 1.0_f32);
    for (p, q) in [
        (-d.x, a.x - r.left()),
        (d.x, r.right() - a.x),
        (-d.y, a.y - r.top()),
        (d.y, r.bottom() - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else if p < 0.0 {
            t0 = t0.max(q / p);
        } else {
            t1 = t1.min(q / p);
        }
    }
    (t0 <= t1).then(|| (a + d * t0, a + d * t1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(name: &str, from: f64, to: f64, n: usize) -> Axis {
        Axis {
            name: name.into(),
            from,
            to,
            n,
        }
    }

    #[test]
    fn the_screen_map_centres_each_cell_on_its_value() {
        let a = axis("k3", 100.0, 1200.0, 12);
        let s = Screen::of(&a, 240.0).unwrap();
        for i in 0..a.n {
            let centre = (i as f32 + 0.5) * 20.0;
            assert!((s.pos(a.value(i)) - centre).abs() < 1e-3, "cell {i}");
            assert!((s.value(centre) - a.value(i)).abs() < 1e-9);
        }
        assert!(Screen::of(&axis("k3", 1.0, 1.0, 5), 100.0).is_none());
        assert!(Screen::of(&axis("k3", 1.0, 2.0, 1), 100.0).is_none());
    }

    #[test]
    fn lines_are_clipped_to_the_map() {
        let r = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(10.0, 10.0));
        let (a, b) = clip(egui::pos2(-10.0, 5.0), egui::pos2(20.0, 5.0), r).unwrap();
        assert_eq!((a, b), (egui::pos2(0.0, 5.0), egui::pos2(10.0, 5.0)));
        let (a, b) = clip(egui::pos2(-5.0, 15.0), egui::pos2(15.0, -5.0), r).unwrap();
        assert!((a - egui::pos2(0.0, 10.0)).length() < 1e-5, "{a:?}");
        assert!((b - egui::pos2(10.0, 0.0)).length() < 1e-5, "{b:?}");
        assert_eq!(
            clip(egui::pos2(-5.0, 20.0), egui::pos2(20.0, 30.0), r),
            None
        );
    }
}
