//! The energy plot: E2 against E2T with the mode switches marked, and the
//! legend of what it marks (recovery's and re-planning's entries only when
//! the run has them). Marks follow the modes' roles: a planned swing-up's
//! hand-over to LQR is marked as the paper's is.

use eframe::egui;
use egui::Color32;
use egui_plot::{HLine, VLine};

use crate::control::Role;

use crate::app::session::live::Live;

use super::frame::{faint, perturbation_marks, Frame, PUSH};

/// The smallest top of the y axis: at rest E2 is rounding noise (1e-9),
/// which must not fill the axis.
const ENERGY_FLOOR: f64 = 0.1;

const E2_COLOR: Color32 = Color32::from_rgb(0xd9, 0x53, 0x4f);
const MANOEUVRE: Color32 = Color32::from_rgb(0x2e, 0x9e, 0x4f);
const BRAKE: Color32 = Color32::from_rgb(0xe0, 0x6c, 0x20);
const LQR: Color32 = Color32::from_rgb(0x3d, 0x7b, 0xe0);
/// Recovery: a removal manoeuvre starts, or a stop after LQR lost the state.
const REMOVAL: Color32 = Color32::from_rgb(0x9b, 0x59, 0xb6);
const RECATCH: Color32 = Color32::from_rgb(0x7f, 0x8c, 0x8d);
/// A planned swing-up starts again from where the run is (the balance
/// was lost, or a hand let go).
const REPLAN: Color32 = Color32::from_rgb(0x16, 0xa0, 0x85);

/// The energy plot's legend: the paper's entries, recovery's when the
/// run has them, and the ghost's.
pub fn energy_legend(live: &Live, frame: &Frame<'_>) -> Vec<(&'static str, Color32)> {
    let mut entries = vec![
        ("E2", E2_COLOR),
        ("E2T", Color32::GRAY),
        ("manoeuvre", MANOEUVRE),
        ("brake", BRAKE),
        ("LQR", LQR),
        ("push, drag", PUSH),
    ];
    // Recovery markers only when the run has them: the paper's legend stays.
    let events = live.controller().chosen().events();
    if events.iter().any(|e| e.to.role() == Role::Removal) {
        entries.push(("removal", REMOVAL));
    }
    if events.iter().any(|e| e.to.role() == Role::Recatch) {
        entries.push(("re-catch", RECATCH));
    }
    if events.iter().any(|e| e.to.role() == Role::Track) {
        entries.push(("re-plan", REPLAN));
    }
    if frame.ghost.is_some() {
        entries.push(("ghost", faint()));
    }
    entries
}

/// E2 against E2T, with the mode switches and the perturbations marked;
/// returns the data area.
pub fn energy_plot(ui: &mut egui::Ui, live: &Live, f: &Frame<'_>) -> egui::Rect {
    let e2t = live.e2_target();
    let r = f
        .plot("energy")
        .y_axis_label("J")
        .include_y(0.0)
        .include_y((e2t * 1.1).max(ENERGY_FLOOR))
        .show(ui, |p| {
            p.set_plot_bounds_x(f.t0..=f.x_max);
            if f.on("E2T") {
                p.hline(HLine::new("E2T", e2t).color(Color32::GRAY));
            }
            if f.on("E2") {
                p.add(f.series("E2", |s| s.e2, E2_COLOR));
            }
            if let Some(ghost) = f.ghost_series("E2", |s| s.e2) {
                p.add(ghost);
            }
            let events = live.controller().chosen().events();
            if let Some(t) = live
                .metrics()
                .t_lqr
                .filter(|_| events.is_empty() && f.on("LQR"))
            {
                p.vline(VLine::new("LQR", t).color(LQR));
            }
            for e in events.iter().filter(|e| e.t >= f.t0 && e.t <= f.t_now) {
                let (name, color) = match e.to.role() {
                    Role::Pump => ("manoeuvre", MANOEUVRE),
                    Role::Brake => ("brake", BRAKE),
                    Role::Balance => ("LQR", LQR),
                    Role::Removal => ("removal", REMOVAL),
                    Role::Recatch => ("re-catch", RECATCH),
                    Role::Track => ("re-plan", REPLAN),
                    _ => continue,
                };
                if f.on(name) {
                    p.vline(VLine::new(name, e.t).color(color.gamma_multiply(0.6)));
                }
            }
            if f.on("push, drag") {
                perturbation_marks(p, f.perturbations, f.t0, f.t_now);
            }
        });
    *r.transform.frame()
}
