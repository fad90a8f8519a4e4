//! "The controller, live", in the Status panel: eq. (17), (19), (21), (22)
//! with the current numbers plugged in, the last manoeuvre's measured gain
//! against both predictions, and the paper's misprints with their
//! corrected forms.

use eframe::egui;

use crate::model::{impulse, Params, State};

use crate::app::session::live::Live;

use super::table;

/// The misprints of the paper (docs/design.md §3) and what the app uses instead.
const ERRATA: [&str; 7] = [
    "eq. (4), b1: the link-2 term is −m2 d2 C12 (θ̇1 + θ̇2)², not θ̇2² (checked against the Lagrangian).",
    "eq. (6): the term ℓ1 θ̇1² S2 has the wrong sign; it is +.",
    "eq. (7): d2 (θ̇1 + θ̇2) C2 should be d2 (θ̈1 + θ̈2) C2; eq. (8) and (11) are right.",
    "eq. (29), N4: the divider is 1/a12, not 1/a22; the app solves the 2×2 system directly.",
    "eq. (22) is a lower bound; the impulse model gives ½ m2 l1² (θ̇1(-))² (k1 + m2 d2² C2² / (I2 + m2 d2²)).",
    "The printed E2T = 0.615087 J is not m2 g (l1 + d2) = 0.619992 J; the app computes it (the printed value is a preset).",
    "The printed peaks (22.3 N, 6.35 N·m) cannot come from k3 = 1000 braking: true peaks are hundreds; a 10 ms sampled plot shows single digits.",
];

pub fn show(ui: &mut egui::Ui, live: &Live, p: &Params, s: &State) {
    let method = live.controller().chosen();
    let Some(k1) = method.manoeuvre_gain() else {
        ui.label(format!(
            "This method ({}) makes no rest-to-rest manoeuvres and no impulsive brakes: switch the controller to swing-up to follow eq. (17)–(22).",
            live.controller().kind().spec().title
        ));
        return;
    };
    table::table(ui, "controller, live", |line| {
        line(
            "θ̇1 now (θ̇1(-) if it stopped)",
            format!("{:+.4} rad/s", s.th1d),
        );
        line(
            "(17) θ̇2(+) after an instant stop",
            format!("{:+.4} rad/s", impulse::theta2d_after_stop(p, s)),
        );
        line(
            "(19) ΔE2 of that stop",
            format!("{:+.5} J", impulse::stop_energy_change(p, s)),
        );
        line(
            "(21) Case I makes F = m2 (1 + k1) ℓ1 θ̈1, with k1",
            format!("{k1}"),
        );
        line(
            "(22) bound on the gain so far",
            format!("{:.5} J", impulse::maneuver_gain_bound(p, s, k1)),
        );
        line(
            "impulse model's gain so far",
            format!("{:.5} J", impulse::maneuver_gain(p, s, k1)),
        );
    });
    if let Some(m) = method
        .maneuvers()
        .iter()
        .rev()
        .find(|m| !m.e2_after.is_nan())
    {
        ui.label(format!(
            "Last finished manoeuvre (t = {:.3} s): measured gain {:.5} J; eq. (22) bound {:.5} J; impulse model {:.5} J.",
            m.t_start,
            m.e2_after - m.e2_before,
            m.gain_bound_eq22,
            m.gain_impulse_model
        ));
    }
    egui::CollapsingHeader::new("The paper's misprints, corrected here")
        .default_open(false)
        .show(ui, |ui| {
            for (i, e) in ERRATA.iter().enumerate() {
                ui.label(format!("{}. {e}", i + 1));
            }
        });
}
