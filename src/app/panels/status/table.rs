//! The Status panel's tables: striped, their columns an equal share of
//! the panel so long text wraps instead of widening it.

use eframe::egui;

/// Widest a column of `n` may get: an equal share of the room, so the
/// table never overflows its panel (longer text wraps).
pub fn col_width(ui: &egui::Ui, n: usize) -> f32 {
    let gaps = ui.spacing().item_spacing.x * (n as f32 - 1.0) + 2.0;
    ((ui.available_width() - gaps) / n as f32).max(40.0)
}

/// A striped two-column table; `rows` gets a function adding one row.
pub fn table(ui: &mut egui::Ui, id: &str, rows: impl FnOnce(&mut dyn FnMut(&str, String))) {
    egui::Grid::new(id)
        .num_columns(2)
        .striped(true)
        .max_col_width(col_width(ui, 2))
        .show(ui, |ui| {
            rows(&mut |k: &str, v: String| {
                ui.add(egui::Label::new(k).wrap());
                ui.add(egui::Label::new(v).wrap());
                ui.end_row();
            })
        });
}
