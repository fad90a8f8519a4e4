//! The user's hand as a recording: the app's drags become segments of the
//! scenario's perturbation list, edited while the simulation runs, and a
//! run built with the final list from the start takes the same steps
//! (docs/design.md §11). The app and the tests record through this one
//! type, so what is replayed is what the app recorded.

use crate::control::Controller;
use crate::model::kinematics::Body;

use super::{Perturbation, Simulation};

/// The drag a hand still holds, if any: its index in the list.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Hand {
    open: Option<usize>,
}

/// What [`Hand::drag`] did to the list.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DragEdit {
    /// Nothing: the target did not move.
    None,
    /// The open segment had not begun: changed in place (or dropped, on a
    /// release), as it never acted.
    InPlace,
    /// The open segment ended at the next edit instant (and, unless the
    /// hand let go, the next one began there).
    Segment,
    /// A new drag began.
    Began,
}

impl Hand {
    /// `body` pulled towards `target` (m) from the first instant still
    /// ahead ([`Simulation::next_edit_time`]); `None` lets go. A target
    /// that did not move keeps the segment that runs, so holding still is
    /// one perturbation at any frame rate.
    pub fn drag<C: Controller>(
        &mut self,
        sim: &mut Simulation<C>,
        body: Body,
        target: Option<[f64; 2]>,
    ) -> Result<DragEdit, String> {
        let t = sim.next_edit_time();
        let mut edit = DragEdit::Began;
        if let Some(i) = self.open {
            let Some(&Perturbation::Drag {
                body: b, t0, x, y, ..
            }) = sim.perturbations().get(i)
            else {
                return Err(format!("perturbation {i} is not the open drag"));
            };
            if target == Some([x, y]) && b == body {
                return Ok(DragEdit::None);
            }
            if t0 >= t {
                let mut list = sim.perturbations().to_vec();
                match target {
                    Some([x, y]) if b == body => {
                        list[i] = Perturbation::Drag {
                            body,
                            t0,
                            t1: f64::INFINITY,
                            x,
                            y,
                        };
                        sim.replace_perturbations(list);
                        return Ok(DragEdit::InPlace);
                    }
                    _ => {
                        list.remove(i);
                        sim.replace_perturbations(list);
                        self.open = None;
                        edit = DragEdit::InPlace;
                    }
                }
            } else {
                sim.end_drag(i, t)?;
                self.open = None;
                edit = DragEdit::Segment;
            }
        }
        if let Some([x, y]) = target {
            let p = Perturbation::Drag {
                body,
                t0: t,
                t1: f64::INFINITY,
                x,
                y,
            };
            self.open = Some(sim.add_perturbation(p)?);
        }
        Ok(edit)
    }

    /// Whether a drag is still held.
    pub fn holding(&self) -> bool {
        self.open.is_some()
    }

    /// Lets go without an edit: the list was replaced (a continue), and
    /// the open segment with it.
    pub fn forget(&mut self) {
        self.open = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Scenario;

    #[test]
    fn holding_still_keeps_one_drag_and_another_body_begins_another() {
        let mut sim = Scenario::default().build().unwrap();
        let mut hand = Hand::default();
        let tip = Some([0.1, 0.2]);
        assert_eq!(hand.drag(&mut sim, Body::Tip2, tip), Ok(DragEdit::Began));
        let t0 = sim.perturbations()[0].span().0;
        while sim.next_edit_time() <= t0 {
            sim.step(f64::INFINITY).unwrap();
        }
        // The drag acts now: the same target for the same body is no edit …
        assert_eq!(hand.drag(&mut sim, Body::Tip2, tip), Ok(DragEdit::None));
        assert_eq!(sim.perturbations().len(), 1);
        // … and for another body, the running one ends and a new one begins.
        assert_eq!(
            hand.drag(&mut sim, Body::Joint2, tip),
            Ok(DragEdit::Segment)
        );
        assert_eq!(sim.perturbations().len(), 2);
        assert!(hand.holding());
        // A continue replaces the list: the hand forgets its drag and begins anew.
        sim.replace_perturbations(Vec::new());
        hand.forget();
        assert!(!hand.holding());
        assert_eq!(hand.drag(&mut sim, Body::Tip2, tip), Ok(DragEdit::Began));
    }

    #[test]
    fn a_drag_not_yet_begun_moves_in_place() {
        let mut sim = Scenario::default().build().unwrap();
        let mut hand = Hand::default();
        hand.drag(&mut sim, Body::Tip2, Some([0.1, 0.2])).unwrap();
        let t = sim.next_edit_time();
        let push = Perturbation::Push {
            body: Body::Cart,
            t: t + 1.0,
            j: 0.5,
        };
        sim.add_perturbation(push).unwrap();
        // Another target before it acts: the same drag, where it was.
        let edit = hand.drag(&mut sim, Body::Tip2, Some([0.3, 0.4]));
        assert_eq!(edit, Ok(DragEdit::InPlace));
        let moved = Perturbation::Drag {
            body: Body::Tip2,
            t0: t,
            t1: f64::INFINITY,
            x: 0.3,
            y: 0.4,
        };
        assert_eq!(sim.perturbations(), [moved, push]);
        // Let go before it acts: dropped.
        assert_eq!(hand.drag(&mut sim, Body::Tip2, None), Ok(DragEdit::InPlace));
        assert_eq!(sim.perturbations(), [push]);
        assert!(!hand.holding());
    }
}
