//! Scene geometry: a list of rounded boxes in world metres, and the view that
//! maps them onto the callback's pixel rectangle at the right aspect ratio.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec2};

use crate::model::{kinematics, Params, State};

/// One instanced rounded box, laid out as the shader's vertex attributes.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct Shape {
    pub center: [f32; 2],
    pub half_size: [f32; 2],
    /// Rotation (rad, counter-clockwise) and corner radius (m).
    pub angle_radius: [f32; 2],
    /// sRGB colour, straight alpha.
    pub color: [f32; 4],
}

impl Shape {
    /// An axis-aligned box centred at `center`.
    pub fn rect(center: Vec2, size: Vec2, radius: f32, color: [f32; 4]) -> Self {
        Self {
            center: center.into(),
            half_size: (size * 0.5).into(),
            angle_radius: [0.0, radius],
            color,
        }
    }

    /// A bar of the given thickness from `a` to `b` with round ends.
    pub fn bar(a: Vec2, b: Vec2, thickness: f32, color: [f32; 4]) -> Self {
        let d = b - a;
        let half = thickness * 0.5;
        Self {
            center: ((a + b) * 0.5).into(),
            half_size: [d.length() * 0.5 + half, half],
            angle_radius: [d.y.atan2(d.x), half],
            color,
        }
    }

    /// A filled disc.
    pub fn disc(center: Vec2, radius: f32, color: [f32; 4]) -> Self {
        Self::rect(center, Vec2::splat(2.0 * radius), radius, color)
    }
}

/// Scene colours, one set per egui theme.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Palette {
    pub force: [f32; 4],
    pub torque: [f32; 4],
    pub window: [f32; 4],
    pub trail: [f32; 4],
    pub com: [f32; 4],
    pub rail: [f32; 4],
    pub tick: [f32; 4],
    pub cart: [f32; 4],
    pub link1: [f32; 4],
    pub link2: [f32; 4],
    pub joint: [f32; 4],
}

impl Palette {
    /// The same colours, translucent: for a ghost run drawn behind the live one.
    pub fn ghost(mut self) -> Self {
        for c in [
            &mut self.force,
            &mut self.torque,
            &mut self.window,
            &mut self.trail,
            &mut self.com,
            &mut self.rail,
            &mut self.tick,
            &mut self.cart,
            &mut self.link1,
            &mut self.link2,
            &mut self.joint,
        ] {
            c[3] *= 0.3;
        }
        self
    }

    /// The cart colour, also looked for by the browser smoke test.
    pub const CART_RGB: [u8; 3] = [0x3d, 0x7b, 0xe0];

    pub fn for_theme(dark: bool) -> Self {
        let [r, g, b] = Self::CART_RGB.map(|c| c as f32 / 255.0);
        let cart = [r, g, b, 1.0];
        if dark {
            Self {
                force: [0.30, 0.80, 0.45, 1.0],
                torque: [0.75, 0.45, 0.95, 1.0],
                window: [0.55, 0.56, 0.60, 0.35],
                trail: [0.85, 0.33, 0.31, 0.5],
                com: [0.10, 0.10, 0.12, 1.0],
                rail: [0.55, 0.56, 0.60, 1.0],
                tick: [0.40, 0.41, 0.45, 1.0],
                cart,
                link1: [0.91, 0.64, 0.24, 1.0],
                link2: [0.85, 0.33, 0.31, 1.0],
                joint: [0.95, 0.95, 0.97, 1.0],
            }
        } else {
            Self {
                force: [0.10, 0.55, 0.25, 1.0],
                torque: [0.50, 0.20, 0.70, 1.0],
                window: [0.35, 0.36, 0.40, 0.30],
                trail: [0.75, 0.22, 0.20, 0.45],
                com: [0.98, 0.98, 1.0, 1.0],
                rail: [0.35, 0.36, 0.40, 1.0],
                tick: [0.60, 0.61, 0.65, 1.0],
                cart,
                link1: [0.80, 0.52, 0.10, 1.0],
                link2: [0.75, 0.22, 0.20, 1.0],
                joint: [0.15, 0.15, 0.18, 1.0],
            }
        }
    }
}

/// What to draw and which part of the world must stay in view.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    pub shapes: Vec<Shape>,
    /// Lower-left and upper-right corners (m) that the view always contains.
    pub bounds: (Vec2, Vec2),
}

/// Cart body size (m): drawing only, the model has a point-mass cart.
pub const CART_SIZE: Vec2 = Vec2::new(0.24, 0.10);

/// What is drawn on top of the pendulum: inputs, the α window, the trail.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overlay {
    /// Cart force (N) and joint-1 torque (N·m).
    pub u: [f64; 2],
    /// Full-scale |u1| (N) and |u2| (N·m): arrows are clipped there.
    pub u_scale: [f64; 2],
    /// Half-width of link 1's window about the upright (rad); 0: not drawn.
    pub alpha: f64,
    /// Recent positions of link 2's tip, oldest first (m).
    pub trail: Vec<[f64; 2]>,
}

/// A continuous arc of radius `r` about `c` from angle `a0` to `a1` (rad),
/// as overlapping round-ended bars.
fn arc(c: Vec2, r: f32, a0: f32, a1: f32, thickness: f32, color: [f32; 4]) -> Vec<Shape> {
    let n = (((a1 - a0) * r / 0.01).ceil() as usize).clamp(1, 120);
    let at = |i: usize| c + Vec2::from_angle(a0 + (a1 - a0) * i as f32 / n as f32) * r;
    (0..n)
        .map(|i| Shape::bar(at(i), at(i + 1), thickness, color))
        .collect()
}

/// Arrow lengths (m) at full scale.
pub const FORCE_ARROW: f32 = 0.30;
/// The u1 arrow's height (m): under the rail, clear of the cart.
pub const FORCE_ROW: f32 = -0.09;
/// Half the height of the u1 arrow's head (m).
pub const FORCE_HEAD: f32 = 0.025;
const TORQUE_ARC: f32 = 2.5;

impl Scene {
    /// The pendulum at `state` on a rail of half-length `rail_half` (m).
    pub fn pendulum(params: &Params, state: &State, rail_half: f32, palette: &Palette) -> Self {
        let p = kinematics::points(params, state);
        let v = |xy: [f64; 2]| Vec2::new(xy[0] as f32, xy[1] as f32);
        let reach = (params.l1 + params.l2) as f32;
        let mut shapes = Vec::with_capacity(32);
        shapes.push(Shape::rect(
            Vec2::ZERO,
            Vec2::new(2.0 * rail_half, 0.012),
            0.006,
            palette.rail,
        ));
        // Ticks every 0.1 m, longer every 0.5 m, so cart travel can be read off.
        let ticks = (rail_half / 0.1).round() as i32;
        for i in -ticks..=ticks {
            let major = i % 5 == 0;
            let h = if major { 0.05 } else { 0.025 };
            shapes.push(Shape::rect(
                Vec2::new(i as f32 * 0.1, -0.006 - h * 0.5),
                Vec2::new(0.004, h),
                0.002,
                palette.tick,
            ));
        }
        // End stops, so the rail's length reads at a glance.
        for end in [-rail_half, rail_half] {
            shapes.push(Shape::rect(
                Vec2::new(end, 0.02),
                Vec2::new(0.012, 0.07),
                0.004,
                palette.rail,
            ));
        }
        let cart = v(p.cart);
        shapes.push(Shape::rect(cart, CART_SIZE, 0.02, palette.cart));
        let thickness = 0.028;
        shapes.push(Shape::bar(cart, v(p.joint2), thickness, palette.link1));
        shapes.push(Shape::bar(v(p.joint2), v(p.tip2), thickness, palette.link2));
        for joint in [cart, v(p.joint2)] {
            shapes.push(Shape::disc(joint, 0.011, palette.joint));
        }
        let margin = 0.12;
        let bounds = (
            Vec2::new(-rail_half - margin, -reach - margin),
            Vec2::new(rail_half + margin, reach + margin),
        );
        Self { shapes, bounds }
    }

    /// The pendulum with the overlay drawn under and over it.
    pub fn with_overlay(
        params: &Params,
        state: &State,
        rail_half: f32,
        palette: &Palette,
        overlay: &Overlay,
    ) -> Self {
        let mut scene = Self::pendulum(params, state, rail_half, palette);
        let p = kinematics::points(params, state);
        let v = |xy: [f64; 2]| Vec2::new(xy[0] as f32, xy[1] as f32);
        let cart = v(p.cart);
        let mut under = Vec::new();
        // The α window: two rays from joint 1 at π/2 ± α, joined by an arc.
        let reach = (params.l1 * 1.15) as f32;
        let alpha = overlay.alpha as f32;
        if alpha > 0.0 {
            for a in [alpha, -alpha] {
                let dir = Vec2::from_angle(std::f32::consts::FRAC_PI_2 + a);
                under.push(Shape::bar(cart, cart + dir * reach, 0.006, palette.window));
            }
            let up = std::f32::consts::FRAC_PI_2;
            under.extend(arc(
                cart,
                reach,
                up - alpha,
                up + alpha,
                0.006,
                palette.window,
            ));
        }
        // Trail of link 2's tip, fading towards the past.
        let n = overlay.trail.len().max(1) as f32;
        for (i, xy) in overlay.trail.iter().enumerate() {
            let mut c = palette.trail;
            c[3] *= (i as f32 + 1.0) / n;
            under.push(Shape::disc(v(*xy), 0.006, c));
        }
        scene.shapes.splice(0..0, under);
        // Centres of mass.
        for com in [p.com1, p.com2] {
            scene.shapes.push(Shape::disc(v(com), 0.008, palette.com));
        }
        // u1: a horizontal arrow at the cart, clipped at full scale.
        let f = (overlay.u[0] / overlay.u_scale[0].max(1e-9)).clamp(-1.0, 1.0) as f32;
        if f.abs() > 1e-3 {
            let a = Vec2::new(cart.x, FORCE_ROW);
            let b = a + Vec2::X * f * FORCE_ARROW;
            scene.shapes.push(Shape::bar(a, b, 0.012, palette.force));
            let back = -Vec2::X * f.signum() * 0.035;
            for s in [1.0f32, -1.0] {
                scene.shapes.push(Shape::bar(
                    b,
                    b + back + Vec2::Y * s * FORCE_HEAD,
                    0.012,
                    palette.force,
                ));
            }
        }
        // u2: an arc around joint 1 with an arrowhead, counter-clockwise for
        // u2 > 0, its sweep proportional to |u2| (clipped at full scale).
        let t = (overlay.u[1] / overlay.u_scale[1].max(1e-9)).clamp(-1.0, 1.0) as f32;
        if t.abs() > 1e-3 {
            let (r, start) = (0.07, state.th1 as f32);
            let end = start + t * TORQUE_ARC;
            scene.shapes.extend(arc(
                cart,
                r,
                start.min(end),
                start.max(end),
                0.01,
                palette.torque,
            ));
            let tip = cart + Vec2::from_angle(end) * r;
            let along = Vec2::from_angle(end + t.signum() * std::f32::consts::FRAC_PI_2);
            let radial = Vec2::from_angle(end);
            for s in [1.0f32, -1.0] {
                let wing = tip - along * 0.028 + radial * s * 0.02;
                scene
                    .shapes
                    .push(Shape::bar(tip, wing, 0.01, palette.torque));
            }
        }
        scene
    }

    /// Where world point `w` lands inside a `rect` of the given size
    /// (any unit, y down), with the same fit as [`Scene::view`].
    pub fn to_rect(&self, w: Vec2, width: f32, height: f32) -> Vec2 {
        let (proj, _) = self.view(width, height);
        let c = proj.project_point3(w.extend(0.0));
        Vec2::new((c.x + 1.0) * 0.5 * width, (1.0 - c.y) * 0.5 * height)
    }

    /// The world point shown at `p` inside a `rect` of the given size: the
    /// inverse of [`Scene::to_rect`].
    pub fn from_rect(&self, p: Vec2, width: f32, height: f32) -> Vec2 {
        let (proj, _) = self.view(width, height);
        let ndc = Vec2::new(p.x / width * 2.0 - 1.0, 1.0 - p.y / height * 2.0);
        proj.inverse().project_point3(ndc.extend(0.0)).truncate()
    }

    /// Orthographic projection that fits `bounds` into a `width`×`height`
    /// pixel viewport with square pixels, and the size of one pixel (m).
    pub fn view(&self, width: f32, height: f32) -> (Mat4, f32) {
        let (lo, hi) = self.bounds;
        let centre = (lo + hi) * 0.5;
        let extent = (hi - lo).max(Vec2::splat(1e-3));
        let (w, h) = (width.max(1.0), height.max(1.0));
        let m_per_px = (extent.x / w).max(extent.y / h);
        let half = Vec2::new(w, h) * 0.5 * m_per_px;
        let proj = Mat4::orthographic_rh(
            centre.x - half.x,
            centre.x + half.x,
            centre.y - half.y,
            centre.y + half.y,
            -1.0,
            1.0,
        );
        (proj, m_per_px)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn view_keeps_pixels_square_and_bounds_visible() {
        let scene = Scene {
            shapes: vec![],
            bounds: (Vec2::new(-1.0, -0.5), Vec2::new(1.0, 0.5)),
        };
        for (w, h) in [(800.0, 400.0), (300.0, 900.0), (1920.0, 200.0)] {
            let (proj, m_per_px) = scene.view(w, h);
            for corner in [Vec2::new(-1.0, -0.5), Vec2::new(1.0, 0.5)] {
                let c = proj.project_point3(corner.extend(0.0));
                assert!(c.x.abs() <= 1.0 + 1e-5 && c.y.abs() <= 1.0 + 1e-5, "{c}");
            }
            // One metre spans the same number of pixels horizontally and vertically.
            let ex = proj.project_point3(glam::Vec3::X).x * w * 0.5;
            let ey = proj.project_point3(glam::Vec3::Y).y * h * 0.5;
            assert!((ex - ey).abs() < 1e-3 * ex, "{ex} vs {ey}");
            assert!((ex - 1.0 / m_per_px).abs() < 1e-3 * ex);
            let w0 = Vec2::new(0.3, -0.2);
            let back = scene.from_rect(scene.to_rect(w0, w, h), w, h);
            assert!((back - w0).length() < 1e-5, "{back}");
        }
    }

    #[test]
    fn bar_spans_its_endpoints() {
        let s = Shape::bar(Vec2::new(0.0, 0.0), Vec2::new(0.0, 1.0), 0.1, [1.0; 4]);
        assert!((s.angle_radius[0] - std::f32::consts::FRAC_PI_2).abs() < 1e-6);
        assert!((s.half_size[0] - 0.55).abs() < 1e-6);
        assert_eq!(s.center, [0.0, 0.5]);
    }
}
