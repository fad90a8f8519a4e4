//! The row that starts a panel's run in the pool, and while it runs its
//! Cancel button and progress bar: one widget for the sweep, the
//! scorecard and the search, so all three start, cancel and report alike.

use eframe::egui;

use super::batch::Batch;
use super::Pool;

/// How far a run is, in its panel's own units ("17/144 cells").
pub struct Progress {
    done: usize,
    total: usize,
    text: String,
    hover: Option<&'static str>,
}

impl Progress {
    /// `done` of `total` `unit`, said "{done}/{total} {unit}".
    pub fn new(done: usize, total: usize, unit: &str) -> Self {
        Self {
            done,
            total,
            text: format!("{done}/{total} {unit}"),
            hover: None,
        }
    }

    /// Adds where it runs: "… on 2 workers" (see [`Batch::ran_on`]).
    pub fn on(mut self, ran_on: &str) -> Self {
        self.text += &format!(" on {ran_on}");
        self
    }

    /// Adds a second count: "…, 40/300 runs".
    pub fn and(mut self, more: &str) -> Self {
        self.text += &format!(", {more}");
        self
    }

    /// What the bar says on hover.
    pub fn hover(mut self, text: &'static str) -> Self {
        self.hover = Some(text);
        self
    }

    fn fraction(&self) -> f32 {
        self.done as f32 / self.total.max(1) as f32
    }
}

/// A start button's label and whether it can be pressed.
pub struct RunBar<'a> {
    start: &'a str,
    can_start: bool,
}

impl<'a> RunBar<'a> {
    /// A bar whose button says `start`.
    pub fn new(start: &'a str) -> Self {
        Self {
            start,
            can_start: true,
        }
    }

    /// Greys the start button out unless `on`.
    pub fn enabled(mut self, on: bool) -> Self {
        self.can_start = on;
        self
    }

    /// One row: while `running` (the batch and how far it is), Cancel
    /// (which cancels the batch in `pool`) and the progress bar; else the
    /// start button. `beside` adds to the same row. True if start was
    /// clicked.
    pub fn show<K>(
        self,
        ui: &mut egui::Ui,
        pool: &mut Pool,
        running: Option<(&mut Batch<K>, Progress)>,
        beside: impl FnOnce(&mut egui::Ui),
    ) -> bool {
        ui.horizontal_wrapped(|ui| {
            let started = match running {
                Some((batch, progress)) => {
                    if ui.button("Cancel").clicked() {
                        batch.cancel(pool);
                    }
                    let bar = egui::ProgressBar::new(progress.fraction()).text(progress.text);
                    let r = ui.add(bar);
                    if let Some(hover) = progress.hover {
                        r.on_hover_text(hover);
                    }
                    false
                }
                None => ui
                    .add_enabled(self.can_start, egui::Button::new(self.start))
                    .clicked(),
            };
            beside(ui);
            started
        })
        .inner
    }
}
