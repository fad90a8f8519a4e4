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
use crate::app::session::Session;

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
    /// Per job, the earlier job whose result it takes ([`robustness::twins`]:
    /// the lag's and the delay's runs of a level are one run), as `dipc
    /// robustness` does: they are the card's dearest runs (5 kHz sampled),
    /// and the page ran each three times where the CLI runs it once.
    twin: Vec<Option<usize>>,
    batch: Option<Batch<usize>>,
    /// Wall time (s) from Run to the last result booked.
    took: Option<f64>,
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
            twin: Vec::new(),
            batch: None,
            took: None,
        }
    }
}

impl Panel for RobustnessPanel {
    fn name(&self) -> &'static str {
        "Robustness"
    }

    fn show(&mut self, ui: &mut egui::Ui, cx: &mut PanelCtx<'_>) {
        if let Some(scn) = self.ui(ui, cx.session.scenario(), cx.pool) {
            cx.session.load(scn);
        }
    }

    /// Books what arrived (whether the panel is open or not).
    fn work_frame(&mut self, _ctx: &egui::Context, pool: &mut Pool, _session: &Session) {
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
            book(&mut self.arrived, &self.twin, k, result);
            arrived = true;
        }
        if arrived {
            self.results = self
                .jobs
                .iter()
                .zip(&self.arrived)
                .filter_map(|(j, r)| Some((j.clone(), r.clone()?)))
                .collect();
            if self.results.len() == self.jobs.len() && self.took.is_none() {
                self.took = Some(batch.elapsed());
            }
        }
    }
}

/// Books job `k`'s result for it and for its twins (which run the same
/// scenario and were not sent).
fn book(arrived: &mut [Option<JobResult>], twin: &[Option<usize>], k: usize, r: JobResult) {
    for (i, t) in twin.iter().enumerate() {
        if *t == Some(k) {
            arrived[i] = Some(r.clone());
        }
    }
    arrived[k] = Some(r);
}

impl super::Panels {
    /// The scorecard's progress, for the browser tests.
    #[cfg(target_arch = "wasm32")]
    pub fn robustness_status(&self) -> Option<crate::app::pool::batch::Status> {
        self.robustness.status()
    }
}

impl RobustnessPanel {
    /// The last or running card's progress; once done, its scores as
    /// `dipc robustness`'s summary line prints them.
    #[cfg(target_arch = "wasm32")]
    fn status(&self) -> Option<crate::app::pool::batch::Status> {
        let (card, batch) = (self.card.as_ref()?, self.batch.as_ref()?);
        let summary = self.took.map(|_| {
            let (scores, total) = robustness::score(card, &self.results);
            let per: Vec<String> = scores
                .iter()
                .map(|s| format!("{}={:.3}", s.criterion.name(), s.score))
                .collect();
            format!("score={total:.3} {}", per.join(" "))
        });
        Some(crate::app::pool::batch::Status {
            done: self.results.len(),
            total: self.jobs.len(),
            took: self.took,
            workers: batch.workers(),
            summary,
        })
    }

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
            self.twin = robustness::twins(&self.jobs);
            self.results.clear();
            self.arrived = vec![None; self.jobs.len()];
            self.took = None;
            let mut batch = Batch::new(Owner::Robustness, pool);
            for (k, job) in self.jobs.iter().enumerate() {
                if self.twin[k].is_none() {
                    batch.submit(pool, &Request::Jobs(vec![job.clone()]), k);
                }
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
            "Total score: {total} (the mean of the criteria's scores{so_far})"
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
                bar(ui, s.score).on_hover_text(levels_text(s));
                ui.end_row();
            }
        });
}

/// The bars' length (points).
const BAR_WIDTH: f32 = 200.0;

/// A score's bar: the fill over a track, the score written on it in a
/// colour legible on whichever of the two lies under each letter (a
/// criterion not run yet: the track alone, "not run yet").
fn bar(ui: &mut egui::Ui, score: f64) -> egui::Response {
    let text = if score.is_nan() {
        "not run yet".to_owned()
    } else {
        format!("{score:.2}")
    };
    let size = egui::vec2(BAR_WIDTH, ui.spacing().interact_size.y);
    let (rect, resp) = ui.allocate_exact_size(size, egui::Sense::hover());
    let v = ui.visuals();
    let painter = ui.painter_at(rect);
    let radius = 3.0;
    painter.rect_filled(rect, radius, v.extreme_bg_color);
    let galley = painter.layout_no_wrap(
        text.clone(),
        egui::TextStyle::Body.resolve(ui.style()),
        v.text_color(),
    );
    let at = egui::pos2(rect.left() + 6.0, rect.center().y - 0.5 * galley.size().y);
    let filled = if score.is_nan() {
        rect.with_max_x(rect.left())
    } else {
        rect.with_max_x(rect.left() + rect.width() * score.clamp(0.0, 1.0) as f32)
    };
    let fill = score_colour(score);
    painter.rect_filled(filled, radius, fill);
    (painter.with_clip_rect(rect.with_min_x(filled.right()))).galley_with_override_text_color(
        at,
        galley.clone(),
        v.text_color(),
    );
    (painter.with_clip_rect(filled)).galley_with_override_text_color(at, galley, on(fill));
    resp.widget_info(|| egui::WidgetInfo::labeled(egui::Role::ProgressIndicator, true, &text));
    resp
}

/// Red at 0 through amber to green at 1, each dark enough for white text
/// (contrast ≥ 4.5) and light enough to stand out from a dark track, and
/// as dark from a light one (≥ 3): the same colours in both themes.
fn score_colour(score: f64) -> egui::Color32 {
    const RED: [f32; 3] = [200.0, 40.0, 40.0];
    const AMBER: [f32; 3] = [160.0, 95.0, 0.0];
    const GREEN: [f32; 3] = [30.0, 130.0, 60.0];
    let f = score.clamp(0.0, 1.0) as f32;
    let (a, b, t) = if f < 0.5 {
        (RED, AMBER, 2.0 * f)
    } else {
        (AMBER, GREEN, 2.0 * f - 1.0)
    };
    let c = |k: usize| (a[k] + (b[k] - a[k]) * t).round() as u8;
    egui::Color32::from_rgb(c(0), c(1), c(2))
}

/// The text colour on `fill`: white or black, whichever contrasts more.
fn on(fill: egui::Color32) -> egui::Color32 {
    let (w, k) = (egui::Color32::WHITE, egui::Color32::BLACK);
    if contrast(fill, w) >= contrast(fill, k) {
        w
    } else {
        k
    }
}

/// WCAG's contrast ratio of two colours, 1 to 21.
fn contrast(a: egui::Color32, b: egui::Color32) -> f32 {
    let lum = |c: egui::Color32| {
        let lin = |u: u8| {
            let x = f32::from(u) / 255.0;
            if x <= 0.04045 {
                x / 12.92
            } else {
                ((x + 0.055) / 1.055).powf(2.4)
            }
        };
        0.2126 * lin(c.r()) + 0.7152 * lin(c.g()) + 0.0722 * lin(c.b())
    };
    let (la, lb) = (lum(a), lum(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_levels_twins_are_sent_once_and_all_booked() {
        let mut card = Card::new(Scenario::default(), 1);
        card.ladders.retain(|l| l.criterion == Criterion::Delay);
        let jobs = card.jobs();
        let twin = robustness::twins(&jobs);
        // Nothing random in a delay run: one run a level is sent.
        let sent: Vec<usize> = (0..jobs.len()).filter(|&k| twin[k].is_none()).collect();
        assert_eq!(sent.len(), card.ladders[0].levels.len());
        let mut arrived = vec![None; jobs.len()];
        for &k in &sent {
            let mut r = JobResult::failed(String::new());
            r.max_abs_x = k as f64;
            book(&mut arrived, &twin, k, r);
        }
        for (i, r) in arrived.iter().enumerate() {
            let r = r.as_ref().expect("every job booked");
            assert_eq!(r.max_abs_x, twin[i].unwrap_or(i) as f64, "job {i}");
        }
    }

    #[test]
    fn the_bars_and_their_text_are_legible_in_both_themes() {
        for v in [egui::Visuals::dark(), egui::Visuals::light()] {
            // The score over the empty track, and "not run yet".
            assert!(contrast(v.text_color(), v.extreme_bg_color) >= 4.5);
            for k in 0..=100 {
                let fill = score_colour(f64::from(k) / 100.0);
                let text = contrast(fill, on(fill));
                assert!(text >= 4.5, "score {k}: text on the bar {text:.2}");
                for bg in [v.extreme_bg_color, v.panel_fill] {
                    let c = contrast(fill, bg);
                    assert!(c >= 3.0, "score {k}: bar on {bg:?} {c:.2}");
                }
            }
        }
    }
}
