//! The Status panel's table of the instant on screen: what the controller
//! is doing and why it will switch next, the energies, the run's peaks so
//! far, and which realism limits are active right now.

use eframe::egui;

use crate::model::{energy, impulse, Params};

use crate::app::scenario::Scenario;
use crate::app::session::instant::Shown;
use crate::app::session::live::Live;
use crate::app::session::marks::body_name;
use crate::control::Realism;
use crate::sim::metric_table::{named, MetricRow};
use crate::sim::Outcome;

use super::super::metric_name;
use super::table::{col_width, unsigned_zero};

/// The results of each run up to the instant, side by side (keys of the
/// metric table): how fast, how hard, how far the cart went, what it cost.
const SO_FAR: [&str; 6] = [
    "t_lqr",
    "max_abs_u1",
    "max_abs_u2",
    "max_abs_x_swingup",
    "max_abs_x",
    "energy",
];

/// A row: key, value, and the ghost's value in a third column.
type Line<'a> = dyn FnMut(&str, String, Option<String>) + 'a;

/// The instant on screen (and the ghost's at the same instant, in a third
/// column): mode, energies, the eq. 19 prediction, peaks up to now; then
/// what ends the mode, the hands, the realism on and the limits hit.
pub fn show(
    ui: &mut egui::Ui,
    live: &Live,
    shown: &Shown,
    ghost: Option<&Shown>,
    running: &Scenario,
) {
    let columns = if ghost.is_some() { 3 } else { 2 };
    egui::Grid::new("status")
        .num_columns(columns)
        .striped(true)
        .max_col_width(col_width(ui, columns))
        .show(ui, |ui| {
            let mut line = |k: &str, v: String, g: Option<String>| {
                ui.add(egui::Label::new(k).wrap());
                ui.add(egui::Label::new(unsigned_zero(v)).wrap());
                if let Some(g) = g {
                    let g = unsigned_zero(g);
                    ui.add(egui::Label::new(egui::RichText::new(g).weak()).wrap());
                }
                ui.end_row();
            };
            rows(&mut line, live, shown, ghost, &running.params);
        });
    // A fixed height (scrolled when longer), so the rows below never move
    // under a pointer as a line comes and goes.
    let h = NOTE_LINES * ui.text_style_height(&egui::TextStyle::Body);
    ui.allocate_ui(egui::vec2(ui.available_width(), h), |ui| {
        ui.set_min_height(h);
        egui::ScrollArea::vertical()
            .id_salt("status notes")
            .max_height(h)
            .show(ui, |ui| notes(ui, live, shown, running));
    });
}

/// The table's rows: the instant, the controller and its mode, the
/// energies its method aims at, the peaks and the catch.
fn rows(line: &mut Line<'_>, live: &Live, shown: &Shown, ghost: Option<&Shown>, p: &Params) {
    let c = live.controller();
    let gv = |f: &dyn Fn(&Shown) -> String| ghost.map(f);
    if ghost.is_some() {
        line("", "live".into(), Some("ghost".into()));
    }
    let at = if shown.live { "t" } else { "t (timeline)" };
    line(at, format!("{:.3} s", shown.t), None);
    line(
        "controller",
        shown.controller.as_str().to_owned(),
        gv(&|g| g.controller.as_str().to_owned()),
    );
    line("mode", shown.mode.to_string(), gv(&|g| g.mode.to_string()));
    match (c.chosen().e2_target(), c.chosen().total_energy_target()) {
        (Some(e2t), _) => {
            line(
                "manoeuvres",
                shown.maneuvers.to_string(),
                gv(&|g| g.maneuvers.to_string()),
            );
            line(
                "E2",
                format!("{:.4} J", shown.e2),
                gv(&|g| format!("{:.4} J", g.e2)),
            );
            line("E2T", format!("{e2t:.4} J"), None);
            line(
                "stop loss (eq. 19)",
                format!("{:.4} J", -impulse::stop_energy_change(p, &shown.state)),
                None,
            );
        }
        (None, target) => {
            if let Some(e_star) = target {
                line(
                    "E (total)",
                    format!("{:.4} J", energy::total(p, &shown.state)),
                    None,
                );
                line("E* (upright at rest)", format!("{e_star:.4} J"), None);
            }
            line(
                "E2",
                format!("{:.4} J", shown.e2),
                gv(&|g| format!("{:.4} J", g.e2)),
            );
        }
    }
    peaks(line, shown, ghost);
}

/// The results so far ([`SO_FAR`], named as the metric table names them)
/// and the latest catch.
fn peaks(line: &mut Line<'_>, shown: &Shown, ghost: Option<&Shown>) {
    for m in SO_FAR.map(named) {
        let value = |s: &Shown| result(m, &s.so_far);
        line(metric_name(m), value(shown), ghost.map(value));
    }
    let lqr = |s: &Shown| s.t_lqr.map_or("—".to_owned(), |t| format!("{t:.3} s"));
    line("LQR since", lqr(shown), ghost.map(lqr));
}

/// A result with its unit, to the digits its size needs ("—" before
/// the run got there: no catch yet).
fn result(m: &MetricRow, o: &Outcome) -> String {
    let digits = match m.unit {
        "s" | "m" => 3,
        "J" => 2,
        _ => 1,
    };
    (m.get)(o).map_or("—".to_owned(), |v| format!("{v:.digits$} {}", m.unit))
}

/// Lines of text the notes under the table are given.
const NOTE_LINES: f32 = 5.0;

/// Under the table: what ends the mode, the hands on the pendulum, the
/// realism on, the limits hit and why the run ended.
fn notes(ui: &mut egui::Ui, live: &Live, shown: &Shown, running: &Scenario) {
    ui.add(egui::Label::new(egui::RichText::new(format!("Next: {}", shown.next)).italics()).wrap());
    if shown.live {
        for line in hands(live) {
            ui.colored_label(ui.visuals().warn_fg_color, line);
        }
    }
    let active = realism_summary(&running.realism);
    if !active.is_empty() {
        ui.add(egui::Label::new(format!("Realism on: {active}")).wrap());
    }
    for f in shown.flags(&running.realism) {
        ui.colored_label(ui.visuals().warn_fg_color, f);
    }
    if let Some(f) = &live.failure {
        ui.colored_label(ui.visuals().error_fg_color, f.to_string());
    }
}

/// What acts on the pendulum now, one line each: "hand on tip 2: 12.3 N"
/// (a drag or hold) or "push on tip 2: 1.0 N".
pub fn hands(live: &Live) -> Vec<String> {
    let t = live.sim_t();
    // The simulation lists the acting ones in the order of its list.
    let acting = live.perturbations().iter().filter(|p| {
        let (t0, t1) = p.span();
        t0 <= t && t < t1
    });
    acting
        .zip(live.external_forces())
        .map(|(p, (body, _, f))| {
            let who = match p {
                crate::sim::Perturbation::Push { .. } => "push on",
                _ => "hand on",
            };
            format!("{who} {}: {:.1} N", body_name(body), f[0].hypot(f[1]))
        })
        .collect()
}

fn realism_summary(r: &Realism) -> String {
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
    if r.mismatched() {
        on.push("model mismatch");
    }
    let rate;
    if let Some(hz) = r.control_rate {
        rate = format!("sampled at {hz} Hz");
        on.push(&rate);
    }
    for (set, name) in [
        (r.delay.is_some(), "delay"),
        (r.actuator_lag.is_some(), "actuator lag"),
        (r.u1_noise.is_some() || r.u2_noise.is_some(), "input noise"),
        (r.enc_counts.is_some() || r.enc_cart.is_some(), "encoders"),
        (
            r.dlqr.is_some() || r.integral.is_some() || r.friction_ff.is_some(),
            "rig-ready LQR",
        ),
        (
            r.predict_delay.is_some() || r.predict_lag.is_some(),
            "prediction",
        ),
        (r.estimator.is_some() && r.ekf.is_none(), "observer"),
        (r.ekf.is_some(), "extended filter"),
        (r.balance_edge.is_some(), "balance on the encoders' edges"),
    ] {
        if set {
            on.push(name);
        }
    }
    on.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flags_after(realism: Realism, t: f64) -> Vec<String> {
        let scn = Scenario {
            realism,
            ..Scenario::default()
        };
        let mut live = Live::new(&scn).unwrap();
        let mut seen = Vec::new();
        while live.t() < t && live.failure.is_none() {
            live.advance(0.005);
            seen.extend(Shown::of(&live, None).flags(&realism));
        }
        seen
    }

    #[test]
    fn saturation_and_the_rail_end_are_flagged() {
        let none = flags_after(Realism::default(), 1.0);
        assert!(none.is_empty(), "{none:?}");
        let sat = Realism {
            u2_max: Some(0.05),
            ..Realism::default()
        };
        assert!(flags_after(sat, 0.5)
            .iter()
            .any(|f| f.starts_with("u2 saturated")));
        let rail = Realism {
            rail_half: Some(0.01),
            ..Realism::default()
        };
        assert!(flags_after(rail, 6.0)
            .iter()
            .any(|f| f.contains("rail's end")));
    }

    #[test]
    fn the_realism_summary_names_the_rigs_parts() {
        let rig = crate::sim::Preset::Rig.scenario().realism;
        assert_eq!(
            realism_summary(&rig),
            "saturation, model mismatch, sampled at 1000 Hz, delay, encoders, rig-ready LQR, prediction, extended filter, balance on the encoders' edges"
        );
        assert_eq!(realism_summary(&Realism::default()), "");
    }
}
