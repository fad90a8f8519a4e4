//! The left panel: presets, the controller, every parameter and gain, the
//! realism toggles, the LQR weights and the initial state, each a slider with its unit and a typed field.

use eframe::egui;

use super::scenario::{Preset, RealismChoice, Scenario};
use crate::control::{EnergyTarget, Strategy};

/// Whether the reason `why` a scenario is not simulated is about the
/// field shown as `label` (the messages start with the field's name).
fn about(why: &str, label: &str) -> bool {
    let why = why.strip_prefix("ghost: ").map_or(why, |w| w);
    let label = label.strip_prefix("ghost ").unwrap_or(label);
    let code = match label {
        "α" => "alpha",
        "kv margin" => "kv_margin",
        "catch angle" => "catch_angle",
        "remove gain" => "remove_gain",
        "remove margin" => "remove_margin",
        "catch rail" => "catch_rail",
        other => other,
    };
    [label, code].iter().any(|name| {
        why.strip_prefix(name)
            .is_some_and(|rest| rest.starts_with([' ', '`', ',', ':']))
    })
}

/// The reason under the field it is about.
fn flag(ui: &mut egui::Ui, why: Option<&str>, label: &str) {
    if let Some(why) = why.filter(|w| about(w, label)) {
        ui.add(
            egui::Label::new(
                egui::RichText::new(format!("not simulated: {why}"))
                    .color(ui.visuals().error_fg_color),
            )
            .wrap(),
        );
    }
}

/// One slider row, with the reason under it if the scenario is not
/// simulated because of this field; returns true if the value changed.
#[allow(clippy::too_many_arguments)]
fn row(
    ui: &mut egui::Ui,
    why: Option<&str>,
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
    let changed = ui.add(s).on_hover_text(help).changed();
    flag(ui, why, label);
    changed
}

/// The controller choice; returns true if it changed.
fn strategy(ui: &mut egui::Ui, id: &str, v: &mut Strategy) -> bool {
    let before = *v;
    egui::ComboBox::from_label(id)
        .selected_text(v.as_str())
        .show_ui(ui, |ui| {
            for s in Strategy::ALL {
                ui.selectable_value(v, s, s.as_str());
            }
        });
    *v != before
}

/// The ghost run's scenario (None: no ghost); its initial state and realism
/// always follow the live run's. Returns true if it changed.
pub fn ghost(
    ui: &mut egui::Ui,
    ghost: &mut Option<Scenario>,
    live: &Scenario,
    why: Option<&str>,
) -> bool {
    let why = why.filter(|w| w.starts_with("ghost: "));
    let mut changed = false;
    egui::CollapsingHeader::new("Ghost comparison")
        .default_open(false)
        .show(ui, |ui| {
            let mut on = ghost.is_some();
            if ui
                .checkbox(&mut on, "ghost run")
                .on_hover_text(
                    "A second controller, gain or parameter set from the same start, drawn translucent",
                )
                .changed()
            {
                *ghost = on.then_some(*live);
                changed = true;
            }
            let Some(scn) = ghost.as_mut() else { return };
            changed |= strategy(ui, "ghost method", &mut scn.strategy);
            let g = &mut scn.gains;
            let gains: [(&mut f64, std::ops::RangeInclusive<f64>, &str, &str, bool); 5] = [
                (&mut g.k1, 0.05..=10.0, "ghost k1", "", true),
                (&mut g.k2, 0.1..=20.0, "ghost k2", "1/s", true),
                (&mut g.k3, 10.0..=1e5, "ghost k3", "1/s", true),
                (&mut g.alpha, 0.02..=1.2, "ghost α", "rad", false),
                (&mut g.kd, 0.1..=500.0, "ghost kd", "", true),
            ];
            for (v, range, label, unit, log) in gains {
                changed |= row(ui, why, v, range, label, unit, "the ghost run's value", log);
            }
            let p = &mut scn.params;
            for (v, label) in [(&mut p.m0, "ghost m0"), (&mut p.m1, "ghost m1"), (&mut p.m2, "ghost m2")] {
                changed |= row(ui, why, v, 0.01..=5.0, label, "kg", "the ghost plant's mass", true);
            }
        });
    changed
}

/// An optional value behind a checkbox; returns true if either changed.
#[allow(clippy::too_many_arguments)]
fn toggle(
    ui: &mut egui::Ui,
    why: Option<&str>,
    v: &mut Option<f64>,
    default: f64,
    range: std::ops::RangeInclusive<f64>,
    label: &str,
    unit: &str,
    help: &str,
) -> bool {
    let mut on = v.is_some();
    let mut changed = ui.checkbox(&mut on, label).on_hover_text(help).changed();
    if changed {
        *v = on.then_some(default);
    }
    if let Some(x) = v.as_mut() {
        changed |= row(ui, why, x, range, label, unit, help, true);
    }
    changed
}

/// Saturation, rail, noise and model mismatch; returns true if changed.
fn realism(ui: &mut egui::Ui, r: &mut RealismChoice, why: Option<&str>) -> bool {
    let mut changed = false;
    egui::CollapsingHeader::new("Realism")
        .default_open(false)
        .show(ui, |ui| {
            changed |= toggle(
                ui,
                why,
                &mut r.u1_max,
                40.0,
                0.5..=500.0,
                "u1 limit",
                "N",
                "saturate the cart force at ±this",
            );
            changed |= toggle(
                ui,
                why,
                &mut r.u2_max,
                15.0,
                0.1..=200.0,
                "u2 limit",
                "N·m",
                "saturate the joint torque at ±this",
            );
            changed |= toggle(
                ui,
                why,
                &mut r.rail_half,
                0.3,
                0.001..=5.0,
                "rail half-length",
                "m",
                "the run stops when the cart reaches an end",
            );
            let mut on = r.noise.is_some();
            if ui
                .checkbox(&mut on, "measurement noise")
                .on_hover_text("seeded noise on the states the controller sees (velocities 10×)")
                .changed()
            {
                r.noise = on.then_some((1e-3, 1));
                changed = true;
            }
            if let Some((sigma, seed)) = r.noise.as_mut() {
                changed |= row(
                    ui,
                    why,
                    sigma,
                    1e-6..=0.1,
                    "noise σ",
                    "m, rad",
                    "σ on positions and angles",
                    true,
                );
                changed |= ui.add(egui::DragValue::new(seed).prefix("seed ")).changed();
            }
            let mut on = r.believe.is_some();
            if ui
                .checkbox(&mut on, "model mismatch")
                .on_hover_text("the controller believes other masses than the plant has")
                .changed()
            {
                r.believe = on.then_some([1.0, 1.0, 1.2]);
                changed = true;
            }
            if let Some(f) = r.believe.as_mut() {
                for (v, label) in
                    f.iter_mut()
                        .zip(["believed m0 ×", "believed m1 ×", "believed m2 ×"])
                {
                    changed |= row(
                        ui,
                        why,
                        v,
                        0.2..=5.0,
                        label,
                        "",
                        "believed mass / plant mass",
                        true,
                    );
                }
            }
        });
    changed
}

/// The impulse-momentum swing-up's gains; returns true if changed.
fn swing_up_gains(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&str>) -> bool {
    let mut changed = false;
    egui::CollapsingHeader::new("Swing-up gains")
        .default_open(true)
        .show(ui, |ui| {
            let g = &mut scn.gains;
            changed |= row(
                ui,
                why,
                &mut g.k1,
                0.05..=10.0,
                "k1",
                "",
                "eq. (21): link 1's acceleration ratio in Case I",
                true,
            );
            changed |= row(
                ui,
                why,
                &mut g.k2,
                0.1..=20.0,
                "k2",
                "1/s",
                "eq. (23): cart velocity decay",
                true,
            );
            changed |= row(
                ui,
                why,
                &mut g.k3,
                10.0..=1e5,
                "k3",
                "1/s",
                "eq. (31): braking decay of link 1",
                true,
            );
            changed |= row(
                ui,
                why,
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
            changed |= recovery_gains(ui, g, why);
        });
    changed
}

/// The recovery's gains (docs/design.md §5), folded away: the paper's
/// scenario never uses them.
fn recovery_gains(ui: &mut egui::Ui, g: &mut crate::control::Gains, why: Option<&str>) -> bool {
    let mut changed = false;
    egui::CollapsingHeader::new("Recovery (after a push)")
        .default_open(false)
        .show(ui, |ui| {
            changed |= row(
                ui,
                why,
                &mut g.remove_gain,
                0.1..=10.0,
                "remove gain",
                "",
                "removal runs Case I with k1 = −(1 + this): E2 only falls",
                true,
            );
            changed |= row(
                ui,
                why,
                &mut g.remove_margin,
                0.01..=0.5,
                "remove margin",
                "",
                "removal starts this fraction of E2T above the target",
                false,
            );
            changed |= row(
                ui,
                why,
                &mut g.catch_rail,
                0.05..=2.0,
                "catch rail",
                "m",
                "LQR catches only if it keeps |x| within 80 % of this",
                false,
            );
        });
    changed
}

/// The cart-energy baseline's gains; returns true if changed.
fn baseline_gains(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&str>) -> bool {
    let mut changed = false;
    egui::CollapsingHeader::new("Baseline gains (cart-energy)")
        .default_open(true)
        .show(ui, |ui| {
            let g = &mut scn.gains;
            changed |= row(
                ui,
                why,
                &mut g.kx,
                0.01..=500.0,
                "kx",
                "",
                "weight of x² in V",
                true,
            );
            changed |= row(
                ui,
                why,
                &mut g.kd,
                0.1..=500.0,
                "kd",
                "",
                "V decays as kd·ẋ²",
                true,
            );
            changed |= row(
                ui,
                why,
                &mut g.kv_margin,
                1.001..=10.0,
                "kv margin",
                "",
                "kv over its no-singularity bound (> 1)",
                true,
            );
            changed |= row(
                ui,
                why,
                &mut g.catch_angle,
                0.01..=1.0,
                "catch angle",
                "rad",
                "both links this close to vertical: LQR takes over",
                false,
            );
        });
    changed
}

/// The plant's parameters; returns true if changed.
fn plant(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&str>) -> bool {
    let mut changed = false;
    if let Some(w) = why.filter(|w| w.starts_with("the mass matrix")) {
        ui.colored_label(ui.visuals().error_fg_color, format!("not simulated: {w}"));
    }
    egui::CollapsingHeader::new("Plant")
        .default_open(true)
        .show(ui, |ui| {
            let p = &mut scn.params;
            changed |= row(
                ui,
                why,
                &mut p.m0,
                0.05..=5.0,
                "m0",
                "kg",
                "cart mass",
                true,
            );
            changed |= row(
                ui,
                why,
                &mut p.m1,
                0.01..=2.0,
                "m1",
                "kg",
                "link 1 mass",
                true,
            );
            changed |= row(
                ui,
                why,
                &mut p.m2,
                0.01..=2.0,
                "m2",
                "kg",
                "link 2 mass",
                true,
            );
            changed |= row(
                ui,
                why,
                &mut p.l1,
                0.05..=1.5,
                "l1",
                "m",
                "link 1 length (pivot to joint 2)",
                false,
            );
            changed |= row(
                ui,
                why,
                &mut p.l2,
                0.05..=1.5,
                "l2",
                "m",
                "link 2 length (drawing only)",
                false,
            );
            changed |= row(
                ui,
                why,
                &mut p.d1,
                0.01..=1.5,
                "d1",
                "m",
                "pivot to link 1's centre of mass (≤ l1)",
                false,
            );
            changed |= row(
                ui,
                why,
                &mut p.d2,
                0.01..=1.5,
                "d2",
                "m",
                "joint 2 to link 2's centre of mass (≤ l2)",
                false,
            );
            changed |= row(
                ui,
                why,
                &mut p.i1,
                1e-5..=0.1,
                "I1",
                "kg·m²",
                "link 1 inertia about its centre of mass",
                true,
            );
            changed |= row(
                ui,
                why,
                &mut p.i2,
                1e-5..=0.1,
                "I2",
                "kg·m²",
                "link 2 inertia about its centre of mass",
                true,
            );
            changed |= row(ui, why, &mut p.g, 0.0..=20.0, "g", "m/s²", "gravity", false);
        });
    changed
}

/// The LQR weights and the initial state; returns true if changed.
fn lqr_and_start(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&str>) -> bool {
    let mut changed = false;
    egui::CollapsingHeader::new("LQR weights")
        .default_open(false)
        .show(ui, |ui| {
            if let Some(w) = why.filter(|w| w.starts_with("LQR")) {
                ui.colored_label(ui.visuals().error_fg_color, format!("not simulated: {w}"));
            }
            let w = &mut scn.gains.lqr;
            let names = ["q_x", "q_xd", "q_th1", "q_th1d", "q_th2", "q_th2d"];
            for (v, name) in w.q.iter_mut().zip(names) {
                changed |= row(
                    ui,
                    why,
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
                    why,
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
            changed |= row(
                ui,
                why,
                &mut s.x,
                -1.0..=1.0,
                "x0",
                "m",
                "cart position",
                false,
            );
            changed |= row(
                ui,
                why,
                &mut s.xd,
                -3.0..=3.0,
                "xdot0",
                "m/s",
                "cart velocity",
                false,
            );
            changed |= row(
                ui,
                why,
                &mut s.th1,
                -tau..=tau,
                "th1_0",
                "rad",
                "link 1 angle from +X (π/2 is up)",
                false,
            );
            changed |= row(
                ui,
                why,
                &mut s.th1d,
                -10.0..=10.0,
                "th1dot0",
                "rad/s",
                "link 1 angular velocity",
                false,
            );
            changed |= row(
                ui,
                why,
                &mut s.th2,
                -tau..=tau,
                "th2_0",
                "rad",
                "link 2 angle relative to link 1",
                false,
            );
            changed |= row(
                ui,
                why,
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

/// Shows the panel, with `why` (the reason the edited scenario is not
/// simulated) at the field it is about; returns true if `scn` changed.
pub fn show(ui: &mut egui::Ui, scn: &mut Scenario, why: Option<&str>) -> bool {
    let mut changed = false;
    let why = why.filter(|w| !w.starts_with("ghost: "));
    ui.horizontal_wrapped(|ui| {
        for p in Preset::ALL {
            if ui.button(p.label()).clicked() {
                *scn = Scenario::preset(p);
                changed = true;
            }
        }
    });
    changed |= strategy(ui, "swing-up method", &mut scn.strategy);
    changed |= plant(ui, scn, why);
    // Each method shows its own gains only.
    match scn.strategy {
        Strategy::SwingUp => changed |= swing_up_gains(ui, scn, why),
        Strategy::CartEnergy => changed |= baseline_gains(ui, scn, why),
    }
    changed |= realism(ui, &mut scn.realism, why);
    changed |= lqr_and_start(ui, scn, why);
    // Also at the end (nothing above moves), for reasons without a field.
    if let Some(w) = why {
        ui.colored_label(ui.visuals().error_fg_color, format!("Not simulated: {w}"));
    }
    changed
}
