//! The left panel: presets, every parameter and gain, the LQR weights and
//! the initial state, each a slider with its unit and a typed field.

use eframe::egui;

use super::scenario::{Preset, Scenario};
use crate::control::EnergyTarget;

/// One slider row; returns true if the value changed.
fn row(
    ui: &mut egui::Ui,
    v: &mut f64,
    range: std::ops::RangeInclusive<f64>,
    label: &str,
    unit: &str,
    help: &str,
    log: bool,
) -> bool {
    let mut s = egui::Slider::new(v, range)
        .text(label)
        .clamping(egui::SliderClamping::Never);
    if !unit.is_empty() {
        s = s.suffix(format!(" {unit}"));
    }
    if log {
        s = s.logarithmic(true).smallest_positive(1e-6);
    }
    ui.add(s).on_hover_text(help).changed()
}

/// The ghost run's gains (None: no ghost); returns true if they changed.
pub fn ghost(
    ui: &mut egui::Ui,
    ghost: &mut Option<crate::control::Gains>,
    live: &crate::control::Gains,
) -> bool {
    let mut changed = false;
    egui::CollapsingHeader::new("Ghost comparison")
        .default_open(false)
        .show(ui, |ui| {
            let mut on = ghost.is_some();
            if ui
                .checkbox(&mut on, "ghost run")
                .on_hover_text("A second gain set from the same start, drawn translucent")
                .changed()
            {
                *ghost = on.then_some(*live);
                changed = true;
            }
            if let Some(g) = ghost.as_mut() {
                changed |= row(
                    ui,
                    &mut g.k1,
                    0.05..=10.0,
                    "ghost k1",
                    "",
                    "k1 of the ghost run",
                    true,
                );
                changed |= row(
                    ui,
                    &mut g.k2,
                    0.1..=20.0,
                    "ghost k2",
                    "1/s",
                    "k2 of the ghost run",
                    true,
                );
                changed |= row(
                    ui,
                    &mut g.k3,
                    10.0..=1e5,
                    "ghost k3",
                    "1/s",
                    "k3 of the ghost run",
                    true,
                );
                changed |= row(
                    ui,
                    &mut g.alpha,
                    0.02..=1.2,
                    "ghost α",
                    "rad",
                    "α of the ghost run",
                    false,
                );
            }
        });
    changed
}

/// Shows the panel; returns true if anything in `scn` changed.
pub fn show(ui: &mut egui::Ui, scn: &mut Scenario) -> bool {
    let mut changed = false;
    ui.horizontal_wrapped(|ui| {
        for p in Preset::ALL {
            if ui.button(p.label()).clicked() {
                *scn = Scenario::preset(p);
                changed = true;
            }
        }
    });
    egui::CollapsingHeader::new("Plant")
        .default_open(true)
        .show(ui, |ui| {
            let p = &mut scn.params;
            changed |= row(ui, &mut p.m0, 0.05..=5.0, "m0", "kg", "cart mass", true);
            changed |= row(ui, &mut p.m1, 0.01..=2.0, "m1", "kg", "link 1 mass", true);
            changed |= row(ui, &mut p.m2, 0.01..=2.0, "m2", "kg", "link 2 mass", true);
            changed |= row(
                ui,
                &mut p.l1,
                0.05..=1.5,
                "l1",
                "m",
                "link 1 length (pivot to joint 2)",
                false,
            );
            changed |= row(
                ui,
                &mut p.l2,
                0.05..=1.5,
                "l2",
                "m",
                "link 2 length (drawing only)",
                false,
            );
            changed |= row(
                ui,
                &mut p.d1,
                0.01..=1.5,
                "d1",
                "m",
                "pivot to link 1's centre of mass (≤ l1)",
                false,
            );
            changed |= row(
                ui,
                &mut p.d2,
                0.01..=1.5,
                "d2",
                "m",
                "joint 2 to link 2's centre of mass (≤ l2)",
                false,
            );
            changed |= row(
                ui,
                &mut p.i1,
                1e-5..=0.1,
                "I1",
                "kg·m²",
                "link 1 inertia about its centre of mass",
                true,
            );
            changed |= row(
                ui,
                &mut p.i2,
                1e-5..=0.1,
                "I2",
                "kg·m²",
                "link 2 inertia about its centre of mass",
                true,
            );
            changed |= row(ui, &mut p.g, 0.0..=20.0, "g", "m/s²", "gravity", false);
        });
    egui::CollapsingHeader::new("Swing-up gains")
        .default_open(true)
        .show(ui, |ui| {
            let g = &mut scn.gains;
            changed |= row(
                ui,
                &mut g.k1,
                0.05..=10.0,
                "k1",
                "",
                "eq. (21): link 1's acceleration ratio in Case I",
                true,
            );
            changed |= row(
                ui,
                &mut g.k2,
                0.1..=20.0,
                "k2",
                "1/s",
                "eq. (23): cart velocity decay",
                true,
            );
            changed |= row(
                ui,
                &mut g.k3,
                10.0..=1e5,
                "k3",
                "1/s",
                "eq. (31): braking decay of link 1",
                true,
            );
            changed |= row(
                ui,
                &mut g.alpha,
                0.02..=1.2,
                "α",
                "rad",
                "half-width of link 1's window about the upright",
                false,
            );
            let printed = matches!(g.e2_target, EnergyTarget::Printed);
            let mut want = printed;
            ui.checkbox(&mut want, "use the printed E2T = 0.615087 J")
                .on_hover_text("Default: E2T = m2·g·(l1 + d2) from the parameters");
            if want != printed {
                g.e2_target = if want {
                    EnergyTarget::Printed
                } else {
                    EnergyTarget::Computed
                };
                changed = true;
            }
        });
    egui::CollapsingHeader::new("LQR weights")
        .default_open(false)
        .show(ui, |ui| {
            let w = &mut scn.gains.lqr;
            let names = ["q_x", "q_xd", "q_th1", "q_th1d", "q_th2", "q_th2d"];
            for (v, name) in w.q.iter_mut().zip(names) {
                changed |= row(
                    ui,
                    v,
                    0.0..=1e4,
                    name,
                    "",
                    "state weight (diagonal of Q)",
                    true,
                );
            }
            for (v, name) in w.r.iter_mut().zip(["r_u1", "r_u2"]) {
                changed |= row(
                    ui,
                    v,
                    1e-3..=100.0,
                    name,
                    "",
                    "input weight (diagonal of R)",
                    true,
                );
            }
        });
    egui::CollapsingHeader::new("Initial state")
        .default_open(false)
        .show(ui, |ui| {
            let s = &mut scn.initial;
            let tau = std::f64::consts::TAU;
            changed |= row(ui, &mut s.x, -1.0..=1.0, "x0", "m", "cart position", false);
            changed |= row(
                ui,
                &mut s.xd,
                -3.0..=3.0,
                "xdot0",
                "m/s",
                "cart velocity",
                false,
            );
            changed |= row(
                ui,
                &mut s.th1,
                -tau..=tau,
                "th1_0",
                "rad",
                "link 1 angle from +X (π/2 is up)",
                false,
            );
            changed |= row(
                ui,
                &mut s.th1d,
                -10.0..=10.0,
                "th1dot0",
                "rad/s",
                "link 1 angular velocity",
                false,
            );
            changed |= row(
                ui,
                &mut s.th2,
                -tau..=tau,
                "th2_0",
                "rad",
                "link 2 angle relative to link 1",
                false,
            );
            changed |= row(
                ui,
                &mut s.th2d,
                -20.0..=20.0,
                "th2dot0",
                "rad/s",
                "link 2 relative angular velocity",
                false,
            );
        });
    changed
}
