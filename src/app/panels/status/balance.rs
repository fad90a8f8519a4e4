//! "The balance under a push": the Push button's size, and the largest
//! push on tip 2 the running scenario's balance takes (found in the pool,
//! `study::push_margin`, once the section has been opened, and again
//! whenever the scenario changes).

use eframe::egui;

use crate::app::pool::batch::Batch;
use crate::app::pool::{Owner, Pool};
use crate::app::session::{Session, PUSH_RANGE};
use crate::model::kinematics::Body;
use crate::sim::Scenario;
use crate::study::push_margin::{PushMargin, RESOLUTION};
use crate::study::work::{Reply, Request};

/// What the section knows of the largest push.
#[derive(Default)]
pub struct Balance {
    /// The scenario (without perturbations) last asked about.
    asked: Option<Scenario>,
    /// Its search in the pool, while it runs.
    batch: Option<Batch<()>>,
    /// Its answer.
    found: Option<Result<PushMargin, String>>,
    /// The section has been shown: keep the answer up to date.
    wanted: bool,
}

/// The running scenario as far as its balance goes: its perturbations
/// (the user's pushes and drags) left out.
fn balance_of(session: &Session) -> Scenario {
    Scenario {
        perturbations: Vec::new(),
        ..session.scenario().clone()
    }
}

impl Balance {
    /// Books the pool's answer; asks again when the scenario changed.
    pub fn work_frame(&mut self, pool: &mut Pool, session: &Session) {
        if !self.wanted {
            return;
        }
        let scn = balance_of(session);
        if self.asked.as_ref() != Some(&scn) {
            if let Some(b) = self.batch.as_mut() {
                b.cancel(pool);
            }
            let mut batch = Batch::new(Owner::PushMargin, pool);
            batch.submit(
                pool,
                &Request::PushMargin(Box::new(scn.clone()), Body::Tip2),
                (),
            );
            (self.asked, self.batch, self.found) = (Some(scn), Some(batch), None);
        }
        let Some(batch) = self.batch.as_mut() else {
            return;
        };
        for ((), reply) in batch.receive(pool) {
            self.found = Some(match reply {
                Ok(Reply::PushMargin(r)) => r,
                Ok(_) => Err("a worker answered another request".to_owned()),
                Err(e) => Err(e),
            });
        }
        if !batch.running() {
            self.batch = None;
        }
    }

    /// The section's rows: the push size (the one thing it changes) and
    /// the largest push found.
    pub fn show(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        self.wanted = true;
        ui.horizontal(|ui| {
            let mut j = session.push_size();
            let label = ui.label("Push size");
            let r = ui
                .add(
                    egui::DragValue::new(&mut j)
                        .range(PUSH_RANGE)
                        .speed(0.005)
                        .max_decimals(3)
                        .suffix(" N·s")
                        .update_while_editing(false),
                )
                .labelled_by(label.id)
                .on_hover_text("the impulse the Push button gives tip 2, sideways over 50 ms");
            if r.changed() {
                session.set_push_size(j);
            }
        });
        let line = match &self.found {
            None => "largest push on tip 2 the balance takes: finding…".to_owned(),
            Some(Ok(m)) => match m.refused {
                Some(_) => format!(
                    "largest push on tip 2 the balance takes: {:.2} N·s (to {RESOLUTION} N·s)",
                    m.taken
                ),
                None => format!(
                    "the balance takes every push on tip 2 up to {:.0} N·s",
                    m.taken
                ),
            },
            Some(Err(e)) => format!("largest push on tip 2: none ({e})"),
        };
        let why = match &self.found {
            Some(Ok(m)) => format!(
                "pushed at rest ({:.2} s) from copies of the run; a push is taken when the \
                 balance answers it without leaving its mode and is back upright 10 s later. \
                 The next larger one: {}",
                m.at,
                m.why.as_deref().unwrap_or("none refused")
            ),
            _ => {
                "the scenario is run until it rests balanced, then pushed harder and harder".into()
            }
        };
        ui.label(line).on_hover_text(why);
    }
}
