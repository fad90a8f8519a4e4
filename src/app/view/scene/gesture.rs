//! The hand's gesture: dragging a body with the hand's spring while the
//! button is held (the plots' marks and the names are in `marks`).

use eframe::egui;

use crate::model::kinematics::{self, Body};
use crate::model::{Params, State};

use crate::app::session::Session;

/// A drag grabs the nearest body point within this distance (m).
const GRAB_RADIUS: f64 = 0.08;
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
    /// A flick (press, move and release within one slow frame) pulled this
    /// body over the frame: it lets go at the next one.
    flicked: Option<Body>,
    /// Where the primary button went down, while it is.
    down: Option<egui::Pos2>,
}

/// Follows the primary button through this frame's events from `down`
/// (where it went down, kept between frames): a release further than a
/// click may move (`max_click`, points) from its press is a flick, and
/// its press and release points are returned.
fn flick(
    i: &egui::InputState,
    down: &mut Option<egui::Pos2>,
    max_click: f32,
) -> Option<(egui::Pos2, egui::Pos2)> {
    let mut out = None;
    for e in &i.raw.events {
        if let egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            ..
        } = *e
        {
            if pressed {
                *down = Some(pos);
            } else if let Some(d) = down.take() {
                out = (d.distance(pos) > max_click).then_some((d, pos));
            }
        }
    }
    out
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
        if let Some(body) = self.flicked.take() {
            session.release(body);
        }
        // On a slow machine a quick drag's moves and release can fall
        // between two frames, after the frame of its press: egui then sees
        // neither a drag nor a click, and the gesture was lost. The body
        // under the press (in the frame the user saw) is pulled towards
        // the release point for one frame.
        let max_click = ui.ctx().options(|o| o.input_options.max_click_dist);
        let flicked = ui.input(|i| flick(i, &mut self.down, max_click));
        let seen = self.pressed_on.or(drawn);
        if let (Some((down, up)), Some(seen), None) = (flicked, seen, self.held) {
            if rect.contains(down) && !scrubbing {
                if let Some(body) = grab(&p, &seen.state, seen.world_of(down)) {
                    session.pull(body, to_world(map, rect, up));
                    self.flicked = Some(body);
                    return;
                }
            }
        }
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
