//! The timeline under the plots: a scrubber over the recorded run, steps
//! backward and forward by one recorded sample or to the previous or next
//! mode switch, and "continue from here" with the current gains.

use eframe::egui;

use crate::sim::Trace;

use crate::app::session::live::Live;
use crate::app::session::Session;

/// What the user asked for this frame.
#[derive(Default)]
struct Action {
    /// Show this instant instead of the live one (None: back to live).
    scrub: Option<Option<f64>>,
    /// Re-simulate from the scrubbed instant with the current gains.
    continue_here: bool,
}

/// The previous (`dir` < 0) or next mode switch from `t` in `trace`.
fn switch_from(trace: &Trace, t: f64, dir: f64) -> Option<f64> {
    let samples: Vec<_> = trace.iter().collect();
    let switch_at =
        |i: usize| (i > 0 && samples[i].mode != samples[i - 1].mode).then(|| samples[i].t);
    if dir > 0.0 {
        (1..samples.len())
            .filter(|&i| samples[i].t > t)
            .find_map(switch_at)
    } else {
        (1..samples.len())
            .rev()
            .filter(|&i| samples[i].t < t)
            .find_map(switch_at)
    }
}

/// The timeline's row (two when narrow), applied to the session.
pub fn show(ui: &mut egui::Ui, session: &mut Session, narrow: bool) {
    let act = requests(ui, session.live(), session.scrubbed(), narrow);
    if let Some(scrub) = act.scrub {
        session.scrub_to(scrub);
    }
    if act.continue_here {
        session.continue_here();
    }
}

/// The buttons and the scrubber over `live`'s recording, `scrub` the
/// instant shown if it is not the live one.
fn requests(ui: &mut egui::Ui, live: &Live, scrub: Option<f64>, narrow: bool) -> Action {
    let (trace, t_live, earliest) = (live.trace(), live.t(), live.earliest_restart());
    let mut act = Action::default();
    let t0 = trace.iter().next().map_or(0.0, |s| s.t);
    let at = scrub.unwrap_or(t_live);
    let go = |to: Option<f64>| to.map(|to| Some(to.clamp(t0, t_live)));
    let mut jump = None;
    ui.horizontal(|ui| {
        if ui
            .button(if narrow { "|<" } else { "|< switch" })
            .on_hover_text("previous mode switch")
            .clicked()
        {
            jump = go(switch_from(trace, at, -1.0));
        }
        if ui
            .button(if narrow { "<" } else { "< sample" })
            .on_hover_text("one recorded sample back")
            .clicked()
        {
            jump = go(trace.iter().rev().find(|s| s.t < at).map(|s| s.t));
        }
        if ui
            .button(if narrow { ">" } else { "sample >" })
            .on_hover_text("one recorded sample on")
            .clicked()
        {
            jump = go(trace.after(at).map(|s| s.t));
        }
        if ui
            .button(if narrow { ">|" } else { "switch >|" })
            .on_hover_text("next mode switch")
            .clicked()
        {
            jump = go(switch_from(trace, at, 1.0));
        }
        // Always laid out (greyed while live), so the row and the
        // scrubber keep their places when scrubbing begins.
        let can = scrub.is_some_and(|t| t >= earliest);
        if ui
            .add_enabled(
                can,
                egui::Button::new(if narrow {
                    "Continue"
                } else {
                    "Continue from here"
                }),
            )
            .on_hover_text("re-simulate from this instant with the current gains")
            .on_disabled_hover_text(if scrub.is_some() {
                format!("snapshots reach back to {earliest:.2} s")
            } else {
                "scrub the timeline to an earlier instant first".to_owned()
            })
            .clicked()
        {
            act.continue_here = true;
        }
        if ui
            .add_enabled(scrub.is_some(), egui::Button::new("Live"))
            .on_hover_text("back to the live run")
            .clicked()
        {
            act.scrub = Some(None);
        }
        if !narrow {
            slider(ui, &mut act, at, t0, t_live);
        }
    });
    if narrow {
        ui.horizontal(|ui| slider(ui, &mut act, at, t0, t_live));
    }
    if let Some(j) = jump {
        act.scrub = Some(j);
    }
    act
}

/// The scrubber itself, as wide as the room left in the row.
fn slider(ui: &mut egui::Ui, act: &mut Action, at: f64, t0: f64, t_live: f64) {
    let mut t = at;
    ui.spacing_mut().slider_width = (ui.available_width() - 130.0).max(80.0);
    let r = ui.add(
        egui::Slider::new(&mut t, t0..=t_live.max(t0 + 1e-9))
            .text("timeline")
            .suffix(" s")
            .max_decimals(4)
            .update_while_editing(false),
    );
    // Only the user's own moves scrub: the slider may also report a
    // change when it rounds or clamps the live time it displays.
    if r.changed() && (r.dragged() || r.clicked() || r.has_focus()) {
        act.scrub = Some(Some(t));
    }
    if act.continue_here || act.scrub == Some(None) {
        // A focused slider would scrub again on the next frame.
        r.surrender_focus();
    }
}
