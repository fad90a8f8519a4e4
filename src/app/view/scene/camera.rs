//! Which part of the world the scene shows. By default it fits the
//! pendulum's reach over the last seconds (eased, so it never jumps); the
//! user can zoom (scroll or pinch) and pan (drag empty space), and "Fit"
//! returns to the automatic view.

use glam::Vec2;

use crate::model::{kinematics, Params, State};

/// Seconds of the recording whose body positions the automatic view fits.
pub const FIT_WINDOW: f64 = 4.0;
/// Room around the bodies (m): above, to the sides, and below the cart
/// (the u1 arrow and its labels).
const MARGIN: f32 = 0.07;
const BELOW_CART: f32 = 0.2;
/// Easing time constants (s): growing is quick, shrinking slow.
const GROW_TAU: f32 = 0.12;
const SHRINK_TAU: f32 = 0.6;

pub type Bounds = (Vec2, Vec2);

/// The box around the cart, joint 2 and link 2's tip at `states`, with
/// room for the cart's labels: what the automatic view fits. States whose
/// cart is more than the pendulum's reach beyond the rail's ends
/// (`rail_half`) are left out: a diverged run does not drag the view out
/// to metres (with none left, the view is the rail's middle).
pub fn reach<'a>(
    params: &Params,
    rail_half: f64,
    states: impl Iterator<Item = &'a State>,
) -> Bounds {
    let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
    let mut cart_y = f32::INFINITY;
    let x_max = rail_half + params.l1 + params.l2;
    for s in states.filter(|s| s.x.abs() <= x_max && s.is_finite()) {
        let p = kinematics::points(params, s);
        for q in [p.cart, p.joint2, p.tip2] {
            let q = Vec2::new(q[0] as f32, q[1] as f32);
            lo = lo.min(q);
            hi = hi.max(q);
        }
        cart_y = cart_y.min(p.cart[1] as f32);
    }
    if !lo.is_finite() || !hi.is_finite() {
        let r = (params.l1 + params.l2) as f32;
        return (Vec2::new(-r, -r), Vec2::new(r, r));
    }
    lo = Vec2::new(lo.x - MARGIN, lo.y.min(cart_y - BELOW_CART) - MARGIN * 0.5);
    (lo, hi + Vec2::splat(MARGIN))
}

#[derive(Clone, Debug, Default)]
pub struct Camera {
    /// The user's own view (zoomed or panned); None: automatic.
    manual: Option<Bounds>,
    /// The automatic view as last shown (eased towards its target).
    eased: Option<Bounds>,
}

impl Camera {
    pub fn is_auto(&self) -> bool {
        self.manual.is_none()
    }

    /// Back to the automatic view, at once.
    pub fn fit(&mut self) {
        self.manual = None;
        self.eased = None;
    }

    /// The bounds to show this frame, `dt` wall seconds after the last;
    /// `still`: the automatic view stays where it is (a body is held, so
    /// the target stays under the pointer; or the run diverged, and the
    /// last good view is kept).
    pub fn bounds(&mut self, target: Bounds, dt: f32, still: bool) -> Bounds {
        if let Some(m) = self.manual {
            return m;
        }
        let b = match self.eased {
            None => target,
            Some(b) if still => b,
            Some((lo, hi)) => {
                let ease = |from: f32, to: f32, grow: bool| {
                    let tau = if grow { GROW_TAU } else { SHRINK_TAU };
                    from + (to - from) * (1.0 - (-dt.max(0.0) / tau).exp())
                };
                (
                    Vec2::new(
                        ease(lo.x, target.0.x, target.0.x < lo.x),
                        ease(lo.y, target.0.y, target.0.y < lo.y),
                    ),
                    Vec2::new(
                        ease(hi.x, target.1.x, target.1.x > hi.x),
                        ease(hi.y, target.1.y, target.1.y > hi.y),
                    ),
                )
            }
        };
        self.eased = Some(b);
        b
    }

    /// Zooms by `factor` (> 1: closer) about the world point `about`,
    /// starting from the bounds on screen.
    pub fn zoom(&mut self, on_screen: Bounds, factor: f32, about: Vec2) {
        let f = factor.clamp(0.2, 5.0);
        let (lo, hi) = on_screen;
        self.manual = Some((about + (lo - about) / f, about + (hi - about) / f));
    }

    /// Moves the view by `world` metres.
    pub fn pan(&mut self, on_screen: Bounds, world: Vec2) {
        let (lo, hi) = self.manual.unwrap_or(on_screen);
        self.manual = Some((lo - world, hi - world));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_automatic_view_fits_an_upright_pendulum_closely() {
        let p = Params::paper();
        let (lo, hi) = reach(&p, 0.6, [State::upright()].iter());
        let reach = (p.l1 + p.l2) as f32;
        // Upright, the links take most of the height.
        assert!(reach / (hi.y - lo.y) > 0.7, "{lo} {hi}");
        assert!(lo.y < -0.15 && hi.y > reach);
        // A cart gone far beyond the rail does not widen the view.
        let far = State {
            x: 6.0,
            ..State::upright()
        };
        let both = [State::upright(), far];
        assert_eq!(super::reach(&p, 0.6, both.iter()), (lo, hi));
    }

    #[test]
    fn easing_approaches_the_target_and_manual_views_stay() {
        let mut c = Camera::default();
        let a = (Vec2::splat(-1.0), Vec2::splat(1.0));
        let b = (Vec2::splat(-0.5), Vec2::splat(0.5));
        assert_eq!(c.bounds(a, 0.016, false), a);
        let mid = c.bounds(b, 0.1, false);
        assert!(mid.1.x < 1.0 && mid.1.x > 0.5);
        assert_eq!(c.bounds(a, 0.1, true), mid, "a still view stays");
        for _ in 0..200 {
            c.bounds(b, 0.05, false);
        }
        assert!((c.bounds(b, 0.05, false).1 - b.1).length() < 1e-3);
        c.zoom(b, 2.0, Vec2::ZERO);
        assert!(!c.is_auto());
        assert_eq!(
            c.bounds(a, 1.0, false),
            (Vec2::splat(-0.25), Vec2::splat(0.25))
        );
        c.fit();
        assert!(c.is_auto());
    }
}
