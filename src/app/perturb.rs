//! Perturbations by the user: dragging a body with a spring while the
//! button is held, and a reproducible push for demos.

use eframe::egui;

use crate::model::{kinematics, State};

/// A drag grabs the nearest body point within this distance (m).
const GRAB_RADIUS: f64 = 0.08;
/// Drag spring (N/m) and its force limit (N).
const DRAG_SPRING: f64 = 30.0;
const DRAG_MAX: f64 = 20.0;
/// The push: this horizontal force (N) at link 2's tip for this long (s),
/// an impulse of 0.05 N·s.
const PUSH_FORCE: f64 = 1.0;
const PUSH_TIME: f64 = 0.05;

impl super::DipcApp {
    /// Dragging the cart, joint 2 or link 2's tip pulls it towards the
    /// pointer with a spring while the button is held.
    pub(super) fn drag_to_perturb(
        &mut self,
        ui: &egui::Ui,
        resp: &egui::Response,
        map: &crate::render::Scene,
        rect: egui::Rect,
        state: &State,
    ) {
        let p = self.running.params;
        let world = |pos: egui::Pos2| {
            let w = map.from_rect(
                glam::Vec2::new(pos.x - rect.left(), pos.y - rect.top()),
                rect.width(),
                rect.height(),
            );
            [w.x as f64, w.y as f64]
        };
        let pointer = resp.interact_pointer_pos().map(world);
        if resp.drag_started() && self.scrub.is_none() {
            if let Some(at) = pointer {
                let pts = kinematics::points(&p, state);
                let d = |q: [f64; 2]| (q[0] - at[0]).hypot(q[1] - at[1]);
                let grab = [
                    (kinematics::Body::Cart, d(pts.cart)),
                    (kinematics::Body::Joint2, d(pts.joint2)),
                    (kinematics::Body::Tip2, d(pts.tip2)),
                ]
                .into_iter()
                .filter(|(_, dist)| *dist < GRAB_RADIUS)
                .min_by(|a, b| a.1.total_cmp(&b.1));
                self.drag = grab.map(|(b, _)| (b, at));
                if self.drag.is_some() {
                    let t = self.live.t();
                    self.log_perturbation("drag", t, t);
                }
            }
        }
        if let (Some((body, _)), Some(at)) = (self.drag, pointer) {
            self.drag = Some((body, at));
        }
        if resp.drag_stopped() || self.scrub.is_some() {
            if self.drag.take().is_some() {
                self.live.set_disturbance([0.0; 3]);
            }
            return;
        }
        let Some((body, at)) = self.drag else { return };
        if let Some(last) = self.perturbations.back_mut() {
            last.t1 = self.live.t();
        }
        let pts = kinematics::points(&p, state);
        let q = match body {
            kinematics::Body::Cart => pts.cart,
            kinematics::Body::Joint2 => pts.joint2,
            kinematics::Body::Tip2 => pts.tip2,
        };
        let mut f = [DRAG_SPRING * (at[0] - q[0]), DRAG_SPRING * (at[1] - q[1])];
        let norm = f[0].hypot(f[1]);
        if norm > DRAG_MAX {
            f = [f[0] * DRAG_MAX / norm, f[1] * DRAG_MAX / norm];
        }
        self.live
            .set_disturbance(kinematics::generalized_force(&p, state, body, f));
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

    /// The reproducible demo push: a horizontal impulse at link 2's tip.
    pub(super) fn push(&mut self) {
        let s = *self.live.state();
        let f = [PUSH_FORCE, 0.0];
        let d = kinematics::generalized_force(&self.running.params, &s, kinematics::Body::Tip2, f);
        self.live.push(d, PUSH_TIME);
        let t = self.live.t();
        self.log_perturbation("push", t, t + PUSH_TIME);
    }

    /// Remembers a push or drag for the plots' markers (bounded).
    fn log_perturbation(&mut self, kind: &'static str, t0: f64, t1: f64) {
        if self.perturbations.len() == super::consts::PERTURB_LOG {
            self.perturbations.pop_front();
        }
        self.perturbations
            .push_back(super::Perturbation { kind, t0, t1 });
    }
}
