//! The status panel: what the controller is doing and why it will switch
//! next, the energies, the run's peaks so far, and which realism limits are
//! active right now.

use eframe::egui;

use crate::control::{Controller, Supervisor};
use crate::model::{energy, impulse, Params, State};

use super::live::Live;
use super::scenario::RealismChoice;

/// Warnings for the limits active at this instant (shown in the panel and
/// over the scene).
pub fn flags(live: &Live, realism: &RealismChoice) -> Vec<String> {
    let mut out = Vec::new();
    let sat = live.saturated();
    if let (true, Some(m)) = (sat[0], realism.u1_max) {
        out.push(format!("u1 saturated at ±{m} N"));
    }
    if let (true, Some(m)) = (sat[1], realism.u2_max) {
        out.push(format!("u2 saturated at ±{m} N·m"));
    }
    if let Some(r) = realism.rail_half {
        let room = r - live.state().x.abs();
        if room < 0.1 * r {
            out.push(format!("cart {room:.3} m from the rail's end"));
        }
    }
    out
}

/// A striped two-column table; `rows` gets a function adding one row.
pub fn table(ui: &mut egui::Ui, id: &str, rows: impl FnOnce(&mut dyn FnMut(&str, String))) {
    egui::Grid::new(id)
        .num_columns(2)
        .striped(true)
        .show(ui, |ui| {
            rows(&mut |k: &str, v: String| {
                ui.label(k);
                ui.label(v);
                ui.end_row();
            })
        });
}

pub fn show(ui: &mut egui::Ui, live: &Live, params: &Params, realism: &RealismChoice) {
    let c = live.controller();
    let s = live.state();
    let m = live.metrics();
    table(ui, "status", |line| {
        line("t", format!("{:.3} s", live.t()));
        line("controller", c.strategy().as_str().to_owned());
        line("mode", c.mode().to_owned());
        energy_lines(line, c, params, s);
        line("peak |u1| so far", format!("{:.1} N", m.max_abs_u1));
        line("peak |u2| so far", format!("{:.1} N·m", m.max_abs_u2));
        line("max cart travel", format!("{:.3} m", m.max_abs_x));
        line(
            "LQR since",
            m.t_lqr.map_or("—".to_owned(), |t| format!("{t:.3} s")),
        );
    });
    ui.label(egui::RichText::new(format!("Next: {}", c.next_switch())).italics());
    let active = realism_summary(realism);
    if !active.is_empty() {
        ui.label(format!("Realism on: {active}"));
    }
    for f in flags(live, realism) {
        ui.colored_label(ui.visuals().warn_fg_color, f);
    }
    if let Some(f) = &live.failure {
        ui.colored_label(ui.visuals().error_fg_color, format!("Run paused — {f}"));
    }
}

fn energy_lines(line: &mut dyn FnMut(&str, String), c: &Supervisor, p: &Params, s: &State) {
    match c.e2_target() {
        Some(e2t) => {
            line("manoeuvres", c.maneuvers().len().to_string());
            line("E2", format!("{:.4} J", energy::e2(p, s)));
            line("E2T", format!("{e2t:.4} J"));
            line(
                "lost if link 1 stopped now (eq. 19)",
                format!("{:.4} J", -impulse::stop_energy_change(p, s)),
            );
        }
        None => {
            let e_star = energy::potential(p, &State::upright());
            line("E (total)", format!("{:.4} J", energy::total(p, s)));
            line("E* (upright at rest)", format!("{e_star:.4} J"));
        }
    }
}

fn realism_summary(r: &RealismChoice) -> String {
    let mut on = Vec::new();
    if r.u1_max.is_some() || r.u2_max.is_some() {
        on.push("saturation");
    }
    if r.rail_half.is_some() {
        on.push("finite rail");
    }
    if r.noise.is_some() {
        on.push("noise");
    }
    if r.believe.is_some() {
        on.push("model mismatch");
    }
    on.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::Scenario;

    fn flags_after(realism: RealismChoice, t: f64) -> Vec<String> {
        let scn = Scenario {
            realism,
            ..Scenario::default()
        };
        let mut live = Live::new(&scn).unwrap();
        let mut seen = Vec::new();
        while live.t() < t && live.failure.is_none() {
            live.advance(0.005);
            seen.extend(flags(&live, &realism));
        }
        seen
    }

    #[test]
    fn saturation_and_the_rail_end_are_flagged() {
        let none = flags_after(RealismChoice::default(), 1.0);
        assert!(none.is_empty(), "{none:?}");
        let sat = RealismChoice {
            u2_max: Some(0.05),
            ..RealismChoice::default()
        };
        assert!(flags_after(sat, 0.5)
            .iter()
            .any(|f| f.starts_with("u2 saturated")));
        let rail = RealismChoice {
            rail_half: Some(0.01),
            ..RealismChoice::default()
        };
        assert!(flags_after(rail, 6.0)
            .iter()
            .any(|f| f.contains("rail's end")));
    }
}
