//! The robustness window: the core's scorecard ([`robustness::Card`]) on
//! the live scenario, its runs done by the worker pool off the UI thread
//! (cancel any time), shown as one bar per criterion and a total as they
//! arrive; the worst failing run can be loaded into the live view.

use eframe::egui;

use crate::study::robustness::{self, Card, Criterion, Job, JobResult, Score};
use crate::study::work::{Reply, Request};

use crate::app::pool::batch::Batch;
use crate::app::pool::run_bar::{Progress, RunBar};
use crate::app::pool::{Owner, Pool};
use crate::app::scenario::Scenario;

use super::panel::{Panel, PanelCtx};

/// Most seeded runs per level the panel offers (the card's default is
/// [`robustness::RUNS`]).
const MAX_RUNS: usize = 16;

/// Scorecard settings and the running or finished card.
pub struct RobustnessPanel {
    seed: u64,
    runs: usize,
    /// Which criteria the card tests, per [`Criterion::ALL`]: all by
    /// default, fewer for a quicker card.
    include: [bool; Criterion::ALL.len()],
    /// The card being run or last run, and its jobs in order.
    card: Option<Card>,
    jobs: Vec<Job>,
    /// The finished jobs, in the card's order (as one thread would have
    /// run them, so the worst case is the same).
    results: Vec<(Job, JobResult)>,
    /// Replies so far by job index, and the run (keyed by job index).
    arrived: Vec<Option<JobResult>>,
    batch: Option<Batch<usize>>,
}

impl Default for RobustnessPanel {
    fn default() -> Self {
        Self {
            seed: 1,
            runs: robustness::RUNS,
            include: [true; Criterion::ALL.len()],
            card: None,
            jobs: Vec::new(),
            results: Vec::new(),
            arrived: Vec::new(),
            batch: None,
        }
    }
}

impl Panel for RobustnessPanel {
    fn name(&self) -> &'static str {
        "Robustness"
    }

    fn width(&self) -> f32 {
        360.0
    }

    fn show(&mut self, ui: &mut egui::Ui, cx: &mut PanelCtx<'_>) {
        if let Some(scn) = self.ui(ui, cx.session.scenario(), cx.pool) {
            cx.session.load(scn);
        }
    }

    /// Books what arrived (whether the panel is open or not).
    fn work_frame(&mut self, _ctx: &egui::Context, pool: &mut Pool) {
        let Some(batch) = self.batch.as_mut() else {
            return;
        };
        let mut arrived = false;
        for (k, reply) in batch.receive(pool) {
            let result = match reply {
                Ok(Reply::Jobs(mut r)) if r.len() == 1 => r.remove(0),
                Ok(_) => JobResult::failed("a worker answered another request".to_owned()),
                Err(e) => JobResult::failed(e),
            };
            self.arrived[k] = Some(result);
            arrived = true;
        }
        if arrived {
            self.results = self
                .jobs
                .iter()
                .zip(&self.arrived)
                .filter_map(|(j, r)| Some((j.clone(), r.clone()?)))
                .collect();
        }
    }
}

impl RobustnessPanel {
    /// The card of the chosen criteria and runs on `scn`.
    fn card(&self, scn: &Scenario) -> Card {
        let mut card = Card::new(scn.clone(), self.seed);
        card.runs = self.runs;
        card.ladders.retain(|l| {
            Criterion::ALL
                .iter()
                .zip(self.include)
                .any(|(c, on)| on && *c == l.criterion)
        });
        card
    }

    fn running(&self) -> bool {
        self.batch.as_ref().is_some_and(Batch::running)
    }

    /// The settings: runs per level, seed and the criteria.
    fn settings(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.add(
                egui::DragValue::new(&mut self.runs)
                    .update_while_editing(false)
                    .range(1..=MAX_RUNS)
                    .prefix("runs/level "),
            )
            .on_hover_text("seeded runs at each level of each criterion");
            ui.add(
                egui::DragValue::new(&mut self.seed)
                    .update_while_editing(false)
                    .prefix("seed "),
            )
            .on_hover_text("the same seed gives the same card, bit for bit");
        });
        ui.horizontal_wrapped(|ui| {
            for (c, on) in Criterion::ALL.iter().zip(self.include.iter_mut()) {
                ui.checkbox(on, c.label()).on_hover_text(c.help());
            }
        });
    }

    /// Run scorecard, or Cancel and the progress while it runs.
    fn run_bar(&mut self, ui: &mut egui::Ui, scn: &Scenario, pool: &mut Pool) {
        let (done, total) = (self.results.len(), self.jobs.len());
        let running = (self.batch.as_mut())
            .filter(|b| b.running())
            .map(|b| (b, Progress::new(done, total, "runs")));
        let start = RunBar::new("Run scorecard")
            .enabled(self.include.contains(&true))
            .show(ui, pool, running, |_| {});
        if start {
            let card = self.card(scn);
            self.jobs = card.jobs();
            self.results.clear();
            self.arrived = vec![None; self.jobs.len()];
            let mut batch = Batch::new(Owner::Robustness, pool);
            for (k, job) in self.jobs.iter().enumerate() {
                batch.submit(pool, &Request::Jobs(vec![job.clone()]), k);
            }
            self.batch = Some(batch);
            self.card = Some(card);
        }
    }

    /// The panel's contents; returns the scenario to load into the live
    /// view, if "Load worst case" was clicked.
    fn ui(&mut self, ui: &mut egui::Ui, scn: &Scenario, pool: &mut Pool) -> Option<Scenario> {
        ui.add(
            egui::Label::new(format!(
                "Scores the live scenario ({}): per criterion a ladder of \
                 imperfections, gentle to hard, each level run with several seeds \
                 for {} s; a run passes if it ends balanced.",
                scn.controller.as_str(),
                robustness::HORIZON
            ))
            .wrap(),
        );
        self.settings(ui);
        self.run_bar(ui, scn, pool);
        let card = self.card.as_ref()?;
        let (scores, total) = robustness::score(card, &self.results);
        bars(ui, &scores);
        let total = if total.is_nan() {
            "—".to_owned()
        } else {
            format!("{total:.2}")
        };
        let so_far = if self.running() { ", so far" } else { "" };
        ui.strong(format!(
            "Total score: {total} (the mean of the criteria's{so_far})"
        ));
        if card.base != *scn {
            ui.label(
                egui::RichText::new("(scored: the live scenario when Run was pressed)").weak(),
            );
        }
        let worst = robustness::worst(&self.results)?;
        let clicked = ui
            .button("Load worst case")
            .on_hover_text(worst_text(card, worst))
            .clicked();
        clicked.then(|| worst.scenario.clone())
    }
}

/// One bar per criterion: its score from 0 to 1, the fraction of passing
/// runs per level on hover.
fn bars(ui: &mut egui::Ui, scores: &[Score]) {
    egui::Grid::new("robustness bars")
        .num_columns(2)
        .show(ui, |ui| {
            for s in scores {
                ui.label(s.criterion.label());
                // A criterion not run yet: an empty bar (no fill at all).
                let (fill, text) = if s.score.is_nan() {
                    (ui.visuals().extreme_bg_color, "not run yet".to_owned())
                } else {
                    (score_colour(s.score), format!("{:.2}", s.score))
                };
                let score = if s.score.is_nan() { 0.0 } else { s.score };
                ui.add(
                    egui::ProgressBar::new(score as f32)
                        .fill(fill)
                        .text(text)
                        .desired_width(220.0),
                )
                .on_hover_text(levels_text(s));
                ui.end_row();
            }
        });
}

/// Red at 0 through amber to green at 1.
fn score_colour(score: f64) -> egui::Color32 {
    let f = score.clamp(0.0, 1.0) as f32;
    egui::Color32::from_rgb(
        (200.0 * (1.0 - f) + 40.0 * f) as u8,
        (60.0 + 110.0 * f) as u8,
        60,
    )
}

/// What a criterion varies and, per level, the fraction of runs that
/// ended balanced.
fn levels_text(s: &Score) -> String {
    let unit = s.criterion.unit();
    let lines = s.levels.iter().zip(&s.fractions).map(|(l, f)| {
        let f = if f.is_nan() {
            "not run yet".to_owned()
        } else {
            format!("{:.0} % passed", 100.0 * f)
        };
        format!("L = {l} {unit}: {f}")
    });
    std::iter::once(s.criterion.help().to_owned())
        .chain(lines)
        .collect::<Vec<_>>()
        .join("\n")
}

/// Which run of `card` "Load worst case" loads, and what it cannot carry
/// over.
fn worst_text(card: &Card, job: &Job) -> String {
    let level = card
        .ladders
        .iter()
        .find(|l| l.criterion == job.criterion)
        .and_then(|l| l.levels.get(job.level))
        .map_or(String::new(), |l| {
            format!(" (L = {l} {})", job.criterion.unit())
        });
    let mut text = format!(
        "{}, level {}{level}, run {}: the first failing run at the lowest failing \
         level of the lowest-scoring criterion. What it changed: {}",
        job.criterion.label(),
        job.level + 1,
        job.run + 1,
        job.criterion.help()
    );
    for p in &job.scenario.perturbations {
        text += &format!("\nIt replays its perturbation: {p}");
    }
    text
}
