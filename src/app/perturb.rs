//! Perturbations by the user: dragging a body with a spring while the
//! button is held, and a reproducible push for demos; and the log of both
//! that the plots mark.

use std::collections::VecDeque;

use eframe::egui;

use crate::model::{kinematics, Params, State};

use super::consts::PERTURB_LOG;
use super::session::Session;

/// A drag grabs the nearest body point within this distance (m).
const GRAB_RADIUS: f64 = 0.08;
/// The push: this horizontal impulse (N·s) at link 2's tip, over 0.05 s.
pub const PUSH_J: f64 = 0.05;

/// Where the user disturbed the run (plot markers): start and end (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Perturbation {
    pub kind: &'static str,
    pub t0: f64,
    pub t1: f64,
}

/// The pushes and drags of the run, the latest [`PERTURB_LOG`] of them:
/// bounded, so a long session of pushes cannot grow without end.
#[derive(Clone, Debug, Default)]
pub struct Log(VecDeque<Perturbation>);

impl Log {
    /// Remembers a push or drag, forgetting the oldest when full.
    pub fn add(&mut self, kind: &'static str, t0: f64, t1: f64) {
        if self.0.len() == PERTURB_LOG {
            self.0.pop_front();
        }
        self.0.push_back(Perturbation { kind, t0, t1 });
    }

    /// A drag still held lasts until `t`.
    pub fn extend_last(&mut self, t: f64) {
        if let Some(last) = self.0.back_mut() {
            last.t1 = t;
        }
    }

    /// Forgets what started after `t` (the run re-simulates from there).
    pub fn keep_until(&mut self, t: f64) {
        self.0.retain(|p| p.t0 <= t);
    }

    /// Forgets every mark (the run restarts).
    pub fn clear(&mut self) {
        self.0.clear();
    }

    /// The marks, oldest first.
    pub fn iter(&self) -> impl Iterator<Item = &Perturbation> {
        self.0.iter()
    }
}

/// The body being dragged and the pointer's world position (m): the
/// gesture's own state, kept by the scene from one frame to the next.
#[derive(Default)]
pub struct Drag {
    held: Option<(kinematics::Body, [f64; 2])>,
}

impl Drag {
    /// Whether a body is held (then dragging does not pan the view).
    pub fn is_held(&self) -> bool {
        self.held.is_some()
    }

    /// Dragging the cart, joint 2 or link 2's tip pulls it towards the
    /// pointer with a spring while the button is held.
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
        let world = |pos: egui::Pos2| {
            let w = map.from_rect(
                glam::Vec2::new(pos.x - rect.left(), pos.y - rect.top()),
                rect.width(),
                rect.height(),
            );
            [w.x as f64, w.y as f64]
        };
        let pointer = resp.interact_pointer_pos().map(world);
        let scrubbing = session.scrubbed().is_some();
        if resp.drag_started() && !scrubbing {
            if let Some(at) = pointer {
                self.held = grab(&p, state, at).map(|b| (b, at));
                if self.held.is_some() {
                    session.grab();
                }
            }
        }
        if let (Some((body, _)), Some(at)) = (self.held, pointer) {
            self.held = Some((body, at));
        }
        if resp.drag_stopped() || scrubbing {
            if let Some((body, _)) = self.held.take() {
                session.release(body);
            }
            return;
        }
        let Some((body, at)) = self.held else { return };
        let q = body.at(&kinematics::points(&p, state));
        session.pull(body, at);
        let to_screen = |w: [f64; 2]| {
            let v = map.to_rect(
                glam::Vec2::new(w[0] as f32, w[1] as f32),
                rect.width(),
                rect.height(),
            );
            rect.min + egui::vec2(v.x, v.y)
        };
        ui.painter_at(rect).line_segment(
            [to_screen(q), to_screen(at)],
            egui::Stroke::new(2.0, ui.visuals().warn_fg_color),
        );
    }
}

/// The body point nearest `at` within [`GRAB_RADIUS`], if any.
fn grab(p: &Params, state: &State, at: [f64; 2]) -> Option<kinematics::Body> {
    let pts = kinematics::points(p, state);
    let d = |q: [f64; 2]| (q[0] - at[0]).hypot(q[1] - at[1]);
    kinematics::Body::ALL
        .into_iter()
        .map(|b| (b, d(b.at(&pts))))
        .filter(|(_, dist)| *dist < GRAB_RADIUS)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(b, _)| b)
}
