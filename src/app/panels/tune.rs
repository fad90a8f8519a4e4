//! The Tune window: the core's gain search ([`tune`]) on the live scenario
//! under the rig's limits, its independent parts run by the worker pool off
//! the UI thread side by side (cancel any time), the best set so far as the
//! ghost against the live gains, and Apply to load it. The parts merge as
//! [`tune::merge`] does, so the result is `dipc tune`'s.

use eframe::egui;

use crate::control::Gains;
use crate::study::tune::{self, Limits, Objective, PartResult, Trial, Tune, STARTS};
use crate::study::work::{Reply, Request};

use crate::app::pool::batch::Batch;
use crate::app::pool::run_bar::{Progress, RunBar};
use crate::app::pool::{Owner, Pool};
use crate::app::scenario::Scenario;
use crate::app::session::Session;

use super::panel::{Panel, PanelCtx};

/// Least wall time (s) between two ghost updates while a search runs: each
/// update restarts both runs on screen.
const GHOST_EVERY_S: f64 = 1.5;

/// What the panel asks of the session.
enum TuneAction {
    /// Show this scenario (the best gains so far) as the ghost.
    Ghost(Scenario),
    /// Load the best gains into the live view.
    Apply(Scenario),
}

/// Search settings and the running or finished search.
pub struct TunePanel {
    limits: [(bool, f64); 3],
    /// Per gain name of the live method's groups: searched or not.
    free: Vec<(&'static str, bool)>,
    objective: Objective,
    budget: usize,
    seed: u64,
    search: Option<Running>,
    /// Why the last Start was refused.
    error: Option<String>,
    /// The best trial shown as the ghost, and when (s of frame time).
    ghosted: Option<(Gains, f64)>,
    clock: f64,
}

impl Default for TunePanel {
    fn default() -> Self {
        Self {
            limits: [(true, 30.0), (true, 10.0), (true, 0.3)],
            free: Vec::new(),
            objective: Objective::default(),
            budget: crate::study::tune::BUDGET,
            seed: 1,
            search: None,
            error: None,
            ghosted: None,
            clock: 0.0,
        }
    }
}

/// What a search's request asks for.
#[derive(Clone, Copy)]
enum Ask {
    /// The starting gains' trial.
    Start,
    /// Part k, from the start's trial.
    Part(usize),
}

/// A search under way or done: the start's trial and its parts, all sent
/// at once (each part runs the start itself, [`Request::TunePartFromStart`]).
struct Running {
    tune: Tune,
    start: Option<Trial>,
    parts: Vec<Option<PartResult>>,
    /// The start's request, then the parts'.
    batch: Batch<Ask>,
    /// Wall time (s) from Start to the last part booked.
    took: Option<f64>,
}

impl Running {
    fn new(tune: Tune, pool: &mut Pool) -> Running {
        let mut batch = Batch::new(Owner::Tune, pool);
        batch.submit(
            pool,
            &Request::TuneStart(Box::new(tune.clone())),
            Ask::Start,
        );
        for k in 0..STARTS {
            let req = Request::TunePartFromStart {
                tune: Box::new(tune.clone()),
                k,
            };
            batch.submit(pool, &req, Ask::Part(k));
        }
        Running {
            tune,
            start: None,
            parts: vec![None; STARTS],
            batch,
            took: None,
        }
    }

    fn running(&self) -> bool {
        self.batch.running()
    }

    /// Books the replies. A failure ends the search with its reason.
    fn receive(&mut self, pool: &mut Pool) -> Result<(), String> {
        for (ask, reply) in self.batch.receive(pool) {
            match (ask, reply?) {
                (Ask::Start, Reply::TuneStart(start)) => self.start = Some(start?),
                (Ask::Part(k), Reply::TunePart(part)) => self.parts[k] = Some(part?),
                _ => return Err("a worker answered another request".to_owned()),
            }
        }
        let done = self.start.is_some() && self.parts.iter().all(Option::is_some);
        if done && self.took.is_none() {
            self.took = Some(self.batch.elapsed());
        }
        Ok(())
    }

    /// Its progress; once done, the best gains as `dipc tune`'s last line
    /// names them.
    #[cfg(target_arch = "wasm32")]
    fn status(&self) -> crate::app::pool::batch::Status {
        let summary = self.took.and_then(|_| {
            let (best, runs) = self.best()?;
            Some(format!(
                "evaluations={runs} gains={}",
                tune::gains_arg(&self.tune.free, &best.gains)
            ))
        });
        crate::app::pool::batch::Status {
            done: self.parts.iter().flatten().count(),
            total: STARTS,
            took: self.took,
            workers: self.batch.workers(),
            summary,
        }
    }

    /// The searches and runs done so far.
    fn progress(&self) -> Progress {
        let parts = self.parts.iter().flatten().count();
        let runs = self.best().map_or(0, |b| b.1);
        Progress::new(parts, STARTS, "searches")
            .and(&format!("{runs}/{} runs", self.tune.budget))
            .hover("the budget's independent searches run side by side")
    }

    /// The best trial and the runs made so far: the parts in, merged as
    /// the whole search merges them.
    fn best(&self) -> Option<(Trial, usize)> {
        let parts: Vec<PartResult> = self.parts.iter().flatten().cloned().collect();
        let tuned = tune::merge(self.start.clone()?, &parts);
        Some((tuned.best, tuned.evaluations))
    }
}

impl Panel for TunePanel {
    fn name(&self) -> &'static str {
        "Tune"
    }

    fn show(&mut self, ui: &mut egui::Ui, cx: &mut PanelCtx<'_>) {
        match self.ui(ui, cx.session.scenario(), cx.pool) {
            Some(TuneAction::Apply(scn)) => cx.session.load(scn),
            Some(TuneAction::Ghost(scn)) => cx.session.edit_ghost(|ghost, _| {
                *ghost = Some(scn);
                true
            }),
            None => {}
        }
    }

    /// Books what arrived (whether the panel is open or not).
    fn work_frame(&mut self, ctx: &egui::Context, pool: &mut Pool, _session: &Session) {
        self.clock += ctx.input(|i| i.unstable_dt as f64);
        let Some(search) = self.search.as_mut() else {
            return;
        };
        if let Err(e) = search.receive(pool) {
            search.batch.cancel(pool);
            self.error = Some(e);
        }
    }
}

impl super::Panels {
    /// The search's progress, for the browser tests.
    #[cfg(target_arch = "wasm32")]
    pub fn tune_status(&self) -> Option<crate::app::pool::batch::Status> {
        self.tune.search.as_ref().map(Running::status)
    }
}

impl TunePanel {
    /// The gains of `scn`'s method, the first group ticked, kept across
    /// frames while the method stays.
    fn sync_free(&mut self, scn: &Scenario) {
        let names: Vec<&'static str> = scn
            .controller
            .spec()
            .gains
            .iter()
            .flat_map(|g| g.names.iter().copied())
            .collect();
        if self.free.iter().map(|f| f.0).ne(names.iter().copied()) {
            let first = scn
                .controller
                .spec()
                .gains
                .first()
                .map_or(&[][..], |g| g.names);
            self.free = names.iter().map(|n| (*n, first.contains(n))).collect();
        }
    }

    /// Limits, free gains, objective, budget and seed.
    fn settings(&mut self, ui: &mut egui::Ui) {
        let rows = [("max |u1|", "N"), ("max |u2|", "N·m"), ("max |x|", "m")];
        egui::Grid::new("tune limits")
            .num_columns(2)
            .show(ui, |ui| {
                for ((label, unit), (on, v)) in rows.iter().zip(self.limits.iter_mut()) {
                    ui.checkbox(on, *label)
                        .on_hover_text("the true peak over the run must stay within it");
                    let speed = 0.05 * v.abs().max(0.01);
                    ui.add_enabled(
                        *on,
                        egui::DragValue::new(v)
                            .update_while_editing(false)
                            .range(1e-3..=1e4)
                            .speed(speed)
                            .suffix(format!(" {unit}")),
                    );
                    ui.end_row();
                }
            });
        ui.horizontal_wrapped(|ui| {
            ui.label("free:");
            for (name, on) in &mut self.free {
                let f = Gains::field(name).ok();
                let r = ui.checkbox(on, f.map_or(*name, |f| f.label));
                if let Some(f) = f {
                    r.on_hover_text(f.help);
                }
            }
        });
        ui.horizontal_wrapped(|ui| {
            egui::ComboBox::from_id_salt("tune objective")
                .selected_text(objective(self.objective))
                .show_ui(ui, |ui| {
                    for o in Objective::ALL {
                        ui.selectable_value(&mut self.objective, o, objective(o))
                            .on_hover_text(o.help());
                    }
                })
                .response
                .on_hover_text("minimised among the runs that settle within the limits");
            ui.add(
                egui::DragValue::new(&mut self.budget)
                    .update_while_editing(false)
                    .range(10..=5000)
                    .prefix("budget "),
            )
            .on_hover_text("runs allowed");
            ui.add(
                egui::DragValue::new(&mut self.seed)
                    .update_while_editing(false)
                    .prefix("seed "),
            )
            .on_hover_text("the same seed gives the same search");
        });
    }

    /// The search the settings describe on `scn`.
    fn tune(&self, scn: &Scenario) -> Tune {
        let limit = |i: usize| self.limits[i].0.then_some(self.limits[i].1);
        Tune {
            base: scn.clone(),
            free: self.free.iter().filter(|f| f.1).map(|f| f.0).collect(),
            limits: Limits {
                u1: limit(0),
                u2: limit(1),
                x: limit(2),
            },
            objective: self.objective,
            budget: self.budget,
            seed: self.seed,
        }
    }

    /// Start, or Cancel and the progress while it runs; a refusal's reason.
    fn run_bar(&mut self, ui: &mut egui::Ui, scn: &Scenario, pool: &mut Pool) {
        let running = (self.search.as_mut()).filter(|s| s.running()).map(|s| {
            let progress = s.progress();
            (&mut s.batch, progress)
        });
        if RunBar::new("Start").show(ui, pool, running, |_| {}) {
            let tune = self.tune(scn);
            match tune.validate() {
                Ok(()) => {
                    self.search = Some(Running::new(tune, pool));
                    self.ghosted = None;
                    self.error = None;
                }
                Err(e) => {
                    self.search = None;
                    self.error = Some(e.to_string());
                }
            }
        }
        if let Some(e) = &self.error {
            ui.colored_label(ui.visuals().error_fg_color, e);
        }
    }

    /// The panel's contents; what the session should do, if anything.
    fn ui(&mut self, ui: &mut egui::Ui, scn: &Scenario, pool: &mut Pool) -> Option<TuneAction> {
        self.sync_free(scn);
        ui.add(
            egui::Label::new(format!(
                "Searches the ticked gains of {} (Nelder–Mead) for the best {} \
                 among runs that settle {} s before the horizon within the limits. \
                 The best so far runs as the ghost.",
                scn.controller.as_str(),
                objective(self.objective),
                crate::sim::metrics::SETTLED_FOR
            ))
            .wrap(),
        );
        self.settings(ui);
        self.run_bar(ui, scn, pool);
        let search = self.search.as_ref()?;
        let (best, runs) = search.best()?;
        ui.separator();
        best_text(ui, &best, runs, &search.tune);
        let base = search.tune.base.clone();
        let best_scn = Scenario {
            gains: best.gains,
            ..base
        };
        if ui
            .add_enabled(best.feasible, egui::Button::new("Apply"))
            .on_hover_text("load the best gains into the live view")
            .on_disabled_hover_text("no run has met the limits yet")
            .clicked()
        {
            return Some(TuneAction::Apply(best_scn));
        }
        let due = self.ghosted.is_none_or(|(g, at)| {
            g != best.gains && (!search.running() || self.clock - at >= GHOST_EVERY_S)
        });
        if due && best.metrics.is_some() {
            self.ghosted = Some((best.gains, self.clock));
            return Some(TuneAction::Ghost(best_scn));
        }
        None
    }
}

/// The best trial: cost, feasibility, the run's peaks and the gains.
fn best_text(ui: &mut egui::Ui, best: &Trial, runs: usize, tune: &Tune) {
    let verdict = if best.feasible {
        "within the limits"
    } else {
        "not within the limits yet"
    };
    // For people: the objective's name and unit; a run outside the limits
    // shows its penalised cost instead of a value it did not earn.
    let value = match (tune.objective.metric(), best.feasible) {
        (Some(m), true) => format!(
            "{}: {}{}",
            super::metric_name(m),
            significant(best.cost, 4),
            unit(m.unit)
        ),
        (None, true) => format!("scorecard score {:.3}", 1.0 - best.cost),
        (_, false) => format!("cost {} (penalised)", significant(best.cost, 4)),
    };
    ui.strong(format!("Best of {runs} runs: {value} ({verdict})"));
    if let Some(m) = &best.metrics {
        let t = m.t_lqr.map_or("—".into(), |t| format!("{t:.3} s"));
        ui.label(format!(
            "LQR at {t}, |u1| {:.1} N, |u2| {:.1} N·m, |x| {:.3} m",
            m.max_abs_u1, m.max_abs_u2, m.max_abs_x
        ));
    }
    let rounded: Vec<String> = tune
        .free
        .iter()
        .map(|n| {
            let (label, u) = Gains::field(n).map_or((*n, ""), |f| (f.label, f.unit));
            format!(
                "{label} = {}{}",
                significant(best.gains.get(n).unwrap_or(f64::NAN), 4),
                unit(u)
            )
        })
        .collect();
    ui.label(rounded.join(", ")).on_hover_text(format!(
        "exactly, as --gain reads it: {}",
        tune::gains_arg(&tune.free, &best.gains)
    ));
}

/// An objective for people: its metric's label ("swing-up time …"), not
/// the CLI's key.
fn objective(o: Objective) -> &'static str {
    o.metric().map_or("robustness score", super::metric_name)
}

/// " unit", or nothing for a count.
fn unit(u: &str) -> String {
    if u.is_empty() {
        String::new()
    } else {
        format!(" {u}")
    }
}

/// `v` to `digits` significant digits, as people write it (no exponent
/// between 1e-4 and 1e6).
fn significant(v: f64, digits: i32) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&magnitude) {
        return format!("{:.*e}", (digits - 1).max(0) as usize, v);
    }
    format!("{:.*}", (digits - 1 - magnitude).max(0) as usize, v)
}

#[cfg(test)]
mod tests {
    use super::significant;

    #[test]
    fn gains_are_shown_to_four_significant_digits() {
        assert_eq!(significant(0.9571739546089734, 4), "0.9572");
        assert_eq!(significant(1078.0266472706871, 4), "1078");
        assert_eq!(significant(0.15717105743796797, 4), "0.1572");
        assert_eq!(significant(1.5025, 4), "1.502");
        assert_eq!(significant(123456.0, 4), "123456");
        assert_eq!(significant(2.5e-7, 3), "2.50e-7");
    }
}
