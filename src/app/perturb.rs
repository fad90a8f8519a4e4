//! Perturbations by the user: dragging a body with the hand's spring while
//! the button is held, and a reproducible push for demos; and the marks
//! the plots draw for them, read from the running scenario's list.

use eframe::egui;

use crate::model::kinematics::{self, Body};
use crate::model::{Params, State};
use crate::sim::Perturbation;

use super::session::Session;

/// A drag grabs the nearest body point within this distance (m).
const GRAB_RADIUS: f64 = 0.08;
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

/// What a drawn frame showed: the world box mapped onto its rectangle and
/// the pendulum's state. A press is hit-tested against the frame the user
/// saw when pressing, not the one drawn after it.
#[derive(Clone, Copy)]
struct Drawn {
    bounds: (glam::Vec2, glam::Vec2),
    rect: egui::Rect,
    state: State,
}

impl Drawn {
    fn map(&self) -> crate::render::Scene {
        crate::render::Scene {
            shapes: Vec::new(),
            bounds: self.bounds,
        }
    }

    fn world_of(&self, pos: egui::Pos2) -> [f64; 2] {
        to_world(&self.map(), self.rect, pos)
    }
}

fn to_world(map: &crate::render::Scene, rect: egui::Rect, pos: egui::Pos2) -> [f64; 2] {
    let w = map.from_rect(
        glam::Vec2::new(pos.x - rect.left(), pos.y - rect.top()),
        rect.width(),
        rect.height(),
    );
    [w.x as f64, w.y as f64]
}

fn to_screen(map: &crate::render::Scene, rect: egui::Rect, w: [f64; 2]) -> egui::Pos2 {
    let v = map.to_rect(
        glam::Vec2::new(w[0] as f32, w[1] as f32),
        rect.width(),
        rect.height(),
    );
    rect.min + egui::vec2(v.x, v.y)
}

/// The body held, where the pointer was on screen and its world target.
#[derive(Clone, Copy)]
struct Held {
    body: Body,
    screen: egui::Pos2,
    target: [f64; 2],
}

/// The gesture's own state, kept by the scene from one frame to the next.
#[derive(Default)]
pub struct Drag {
    held: Option<Held>,
    /// The frame drawn last, and the one on screen when the button went
    /// down (for the press's hit test).
    drawn: Option<Drawn>,
    pressed_on: Option<Drawn>,
}

impl Drag {
    /// Whether a body is held (then dragging does not pan the view, and
    /// the view stands still so the target stays under the pointer).
    pub fn is_held(&self) -> bool {
        self.held.is_some()
    }

    /// Dragging the cart, joint 2 or link 2's tip pulls it towards the
    /// pointer with the hand's spring while the button is held. The grab
    /// is decided where the button went down (a quick drag whose press
    /// and move arrive in one slow frame still grabs); the target is the
    /// pointer's world point, unchanged while the pointer stands still on
    /// screen. While held: the line from the body to the pointer and the
    /// spring's force.
    #[allow(clippy::too_many_arguments)]
    pub fn ui(
        &mut self,
        ui: &egui::Ui,
        resp: &egui::Response,
        map: &crate::render::Scene,
        rect: egui::Rect,
        state: &State,
        session: &mut Session,
    ) {
        let p = session.scenario().params;
        let drawn = self.drawn.replace(Drawn {
            bounds: map.bounds,
            rect,
            state: *state,
        });
        if ui.input(|i| i.pointer.primary_pressed()) {
            self.pressed_on = drawn;
        }
        let scrubbing = session.scrubbed().is_some();
        if resp.drag_started() && !scrubbing && self.held.is_none() {
            let origin = ui.input(|i| i.pointer.press_origin());
            if let Some(o) = origin.or(resp.interact_pointer_pos()) {
                // What the user saw when pressing: the frame before the
                // press (the drag may start frames later).
                let seen = self.pressed_on.or(drawn).unwrap_or(Drawn {
                    bounds: map.bounds,
                    rect,
                    state: *state,
                });
                let at = seen.world_of(o);
                if let Some(body) = grab(&p, &seen.state, at) {
                    let pos = resp.interact_pointer_pos().unwrap_or(o);
                    self.held = Some(Held {
                        body,
                        screen: pos,
                        target: to_world(map, rect, pos),
                    });
                }
            }
        }
        let released = resp.drag_stopped() || !resp.dragged() || scrubbing;
        if released {
            if let Some(h) = self.held.take() {
                session.release(h.body);
            }
            return;
        }
        let Some(h) = self.held.as_mut() else { return };
        if let Some(pos) = resp.interact_pointer_pos() {
            if pos != h.screen {
                h.screen = pos;
                h.target = to_world(map, rect, pos);
            }
        }
        let h = *h;
        session.pull(h.body, h.target);
        let q = h.body.at(&kinematics::points(&p, state));
        let force = hand_force(session, h.body, q, h.target);
        let (a, b) = (to_screen(map, rect, q), to_screen(map, rect, h.target));
        let painter = ui.painter_at(rect);
        let color = ui.visuals().warn_fg_color;
        painter.line_segment([a, b], egui::Stroke::new(2.0, color));
        painter.circle_stroke(b, 4.0, egui::Stroke::new(1.5, color));
        painter.text(
            a + (b - a) * 0.5 + egui::vec2(0.0, -6.0),
            egui::Align2::CENTER_BOTTOM,
            format!("{force:.1} N"),
            egui::FontId::proportional(14.0),
            color,
        );
    }
}

/// The hand's pull on `body` (N): what the simulation applies now, or,
/// before the segment begins, the spring's force from `q` to `target`.
fn hand_force(session: &Session, body: Body, q: [f64; 2], target: [f64; 2]) -> f64 {
    let acting = session
        .forces()
        .into_iter()
        .filter(|(b, _, _)| *b == body)
        .map(|(_, _, f)| f[0].hypot(f[1]))
        .next_back();
    acting.unwrap_or_else(|| {
        let to = if body == Body::Cart {
            [target[0], q[1]]
        } else {
            target
        };
        let f = crate::sim::perturb::spring(q, to);
        f[0].hypot(f[1])
    })
}

/// The body point nearest `at` within [`GRAB_RADIUS`], if any.
fn grab(p: &Params, state: &State, at: [f64; 2]) -> Option<Body> {
    let pts = kinematics::points(p, state);
    let d = |q: [f64; 2]| (q[0] - at[0]).hypot(q[1] - at[1]);
    Body::ALL
        .into_iter()
        .map(|b| (b, d(b.at(&pts))))
        .filter(|(_, dist)| *dist < GRAB_RADIUS)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(b, _)| b)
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
