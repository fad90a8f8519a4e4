//! The user's perturbations as the app names them: the plots' marks (a
//! push is a line, a drag or hold a band; the segments of one gesture are
//! one band), the bodies' names, and the Push button's impulse.

use crate::model::kinematics::Body;
use crate::sim::Perturbation;

/// The push: this horizontal impulse (N·s) at link 2's tip, over 0.05 s.
pub const PUSH_J: f64 = 0.05;

/// Where a perturbation acted (plot markers): kind, start and end (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mark {
    /// `push` (a line), `drag` or `hold` (a band).
    pub kind: &'static str,
    pub t0: f64,
    pub t1: f64,
}

/// The marks of `list` up to `t_now`: a drag still held ends at `t_now`,
/// and the segments of one gesture (each starts where the last ended, on
/// the same body) are one band.
pub fn marks(list: &[Perturbation], t_now: f64) -> Vec<Mark> {
    let mut out: Vec<(Mark, Option<Body>)> = Vec::new();
    for p in list {
        let (t0, t1) = p.span();
        let t1 = if t1.is_finite() { t1 } else { t_now.max(t0) };
        let body = matches!(p, Perturbation::Drag { .. }).then(|| p.body());
        if let Some((last, b)) = out.last_mut() {
            if body.is_some() && *b == body && last.t1 == t0 {
                last.t1 = t1;
                continue;
            }
        }
        let kind = p.kind();
        out.push((Mark { kind, t0, t1 }, body));
    }
    out.into_iter().map(|(m, _)| m).collect()
}

/// "tip 2", "joint 2", "cart": a body as the status and the scene name it.
pub fn body_name(b: Body) -> &'static str {
    match b {
        Body::Cart => "cart",
        Body::Joint2 => "joint 2",
        Body::Tip2 => "tip 2",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_segments_of_one_drag_are_one_band_and_a_held_one_ends_now() {
        let drag = |t0: f64, t1: f64, x: f64| Perturbation::Drag {
            body: Body::Tip2,
            t0,
            t1,
            x,
            y: 0.5,
        };
        let push = Perturbation::Push {
            body: Body::Tip2,
            t: 1.0,
            j: 0.05,
        };
        let list = [
            push,
            drag(2.0, 2.5, 0.1),
            drag(2.5, 3.0, 0.2),
            drag(4.0, f64::INFINITY, 0.3),
        ];
        let m = marks(&list, 4.25);
        assert_eq!(
            m,
            vec![
                Mark {
                    kind: "push",
                    t0: 1.0,
                    t1: 1.05
                },
                Mark {
                    kind: "drag",
                    t0: 2.0,
                    t1: 3.0
                },
                Mark {
                    kind: "drag",
                    t0: 4.0,
                    t1: 4.25
                },
            ]
        );
    }
}
