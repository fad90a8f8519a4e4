//! The Tune window: the core's gain search ([`tune::Search`]) on the live
//! scenario under the rig's limits, a few runs per frame (the page stays
//! responsive; cancel any time), the best set so far as the ghost against
//! the live gains, and Apply to load it.

use eframe::egui;

use crate::control::Gains;
use crate::sim::tune::{self, Limits, Objective, Search, Trial, Tune};

use super::chunked;
use super::scenario::Scenario;

/// Least wall time (s) between two ghost updates while a search runs: each
/// update restarts both runs on screen.
const GHOST_EVERY_S: f64 = 1.5;

/// What the panel asks of the session.
pub enum TuneAction {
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
    search: Option<Search>,
    running: bool,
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
            budget: 400,
            seed: 1,
            search: None,
            running: false,
            error: None,
            ghosted: None,
            clock: 0.0,
        }
    }
}

impl TunePanel {
    /// Runs this frame's share of the search (whether the panel is open or
    /// not) and asks for the next frame while runs remain.
    pub fn work_frame(&mut self, ctx: &egui::Context) {
        let dt = ctx.input(|i| i.unstable_dt as f64);
        self.clock += dt;
        if !self.running {
            return;
        }
        let Some(search) = self.search.as_mut() else {
            self.running = false;
            return;
        };
        let mut more = true;
        chunked::within_budget(dt, || {
            more = search.step(1).unwrap_or(false);
            more
        });
        self.running = more;
        ctx.request_repaint();
    }

    /// The gains of `scn`'s method, the first group ticked, kept across
    /// frames while the method stays.
    fn sync_free(&mut self, scn: &Scenario) {
        let names: Vec<&'static str> = scn
            .method
            .spec()
            .gains
            .iter()
            .flat_map(|g| g.names.iter().copied())
            .collect();
        if self.free.iter().map(|f| f.0).ne(names.iter().copied()) {
            let first = scn.method.spec().gains.first().map_or(&[][..], |g| g.names);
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
                ui.checkbox(on, *name);
            }
        });
        ui.horizontal_wrapped(|ui| {
            egui::ComboBox::from_id_salt("tune objective")
                .selected_text(self.objective.name())
                .show_ui(ui, |ui| {
                    for o in Objective::ALL {
                        ui.selectable_value(&mut self.objective, o, o.name())
                            .on_hover_text(o.help());
                    }
                })
                .response
                .on_hover_text("minimised among the runs that settle within the limits");
            ui.add(
                egui::DragValue::new(&mut self.budget)
                    .range(10..=5000)
                    .prefix("budget "),
            )
            .on_hover_text("runs allowed");
            ui.add(egui::DragValue::new(&mut self.seed).prefix("seed "))
                .on_hover_text("the same seed gives the same search");
        });
    }

    /// The search the settings describe on `scn`.
    fn tune(&self, scn: &Scenario) -> Tune {
        let limit = |i: usize| self.limits[i].0.then_some(self.limits[i].1);
        Tune {
            base: *scn,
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
    fn run_bar(&mut self, ui: &mut egui::Ui, scn: &Scenario) {
        ui.horizontal_wrapped(|ui| {
            if self.running {
                if ui.button("Cancel").clicked() {
                    self.running = false;
                }
                let done = self.search.as_ref().map_or(0, Search::evaluations);
                ui.add(
                    egui::ProgressBar::new(done as f32 / self.budget.max(1) as f32)
                        .text(format!("{done}/{} runs", self.budget)),
                );
            } else if ui.button("Start").clicked() {
                match Search::new(self.tune(scn)) {
                    Ok(s) => {
                        self.search = Some(s);
                        self.running = true;
                        self.ghosted = None;
                        self.error = None;
                    }
                    Err(e) => {
                        self.search = None;
                        self.error = Some(e.to_string());
                    }
                }
            }
        });
        if let Some(e) = &self.error {
            ui.colored_label(ui.visuals().error_fg_color, e);
        }
    }

    /// The panel's contents; what the session should do, if anything.
    pub fn ui(&mut self, ui: &mut egui::Ui, scn: &Scenario) -> Option<TuneAction> {
        self.sync_free(scn);
        ui.add(
            egui::Label::new(format!(
                "Searches the ticked gains of {} (Nelder–Mead) for the best {} \
                 among runs that settle {} s before the horizon within the limits. \
                 The best so far runs as the ghost.",
                scn.method.as_str(),
                self.objective.name(),
                tune::SETTLED_FOR
            ))
            .wrap(),
        );
        self.settings(ui);
        self.run_bar(ui, scn);
        let search = self.search.as_ref()?;
        let best = search.best();
        ui.separator();
        best_text(ui, &best, search);
        let base = search.tune().base;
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
            g != best.gains && (!self.running || self.clock - at >= GHOST_EVERY_S)
        });
        if due && best.metrics.is_some() {
            self.ghosted = Some((best.gains, self.clock));
            return Some(TuneAction::Ghost(best_scn));
        }
        None
    }
}

/// The best trial: cost, feasibility, the run's peaks and the gains.
fn best_text(ui: &mut egui::Ui, best: &Trial, search: &Search) {
    let verdict = if best.feasible {
        "within the limits"
    } else {
        "not within the limits yet"
    };
    ui.strong(format!(
        "Best of {} runs: {} {:.4} ({verdict})",
        search.evaluations(),
        search.tune().objective.name(),
        best.cost
    ));
    if let Some(m) = &best.metrics {
        let t = m.t_lqr.map_or("—".into(), |t| format!("{t:.3} s"));
        ui.label(format!(
            "LQR at {t}, |u1| {:.1} N, |u2| {:.1} N·m, |x| {:.3} m",
            m.max_abs_u1, m.max_abs_u2, m.max_abs_x
        ));
    }
    let free = &search.tune().free;
    ui.label(tune::gains_arg(free, &best.gains));
}
