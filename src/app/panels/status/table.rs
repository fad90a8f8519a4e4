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
                ui.add(egui::Label::new(unsigned_zero(v)).wrap());
                ui.end_row();
            })
        });
}

/// A number that rounded to zero, shown without a sign: "−0.0000 J" and
/// "+0.0000 rad/s" read as a value of some sign where there is none.
pub fn unsigned_zero(v: String) -> String {
    let Some(rest) = v.strip_prefix(['-', '+']) else {
        return v;
    };
    let number = rest.split(' ').next().unwrap_or("");
    let all_zero = !number.is_empty() && number.chars().all(|c| c == '0' || c == '.');
    if all_zero {
        rest.to_owned()
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::unsigned_zero;

    #[test]
    fn a_rounded_zero_loses_its_sign_and_nothing_else_does() {
        assert_eq!(unsigned_zero("-0.0000 J".into()), "0.0000 J");
        assert_eq!(unsigned_zero("+0.00 rad/s".into()), "0.00 rad/s");
        assert_eq!(unsigned_zero("-0.0001 J".into()), "-0.0001 J");
        assert_eq!(unsigned_zero("+1.5 rad/s".into()), "+1.5 rad/s");
        assert_eq!(unsigned_zero("-".into()), "-");
        assert_eq!(unsigned_zero("swing-up".into()), "swing-up");
    }
}
