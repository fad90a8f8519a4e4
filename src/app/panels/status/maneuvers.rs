//! The lesson's table: every manoeuvre of the run so far (kind, start,
//! duration, E2 before and after) with eq. (19)'s predicted loss at its
//! brake beside the measured one and eq. (22)'s bound and the impulse
//! model beside the measured gain; a zoom of E2 around the chosen brake;
//! and "play the swing-up slowly again".

use eframe::egui;
use egui_plot::{HLine, Line, Plot, PlotPoints, VLine};

use crate::app::session::Session;
use crate::control::Maneuver;
use crate::model::{impulse, Params};
use crate::sim::{Sample, Trace};

/// How much of the run the zoom shows about a brake's onset (s).
const ZOOM_BEFORE: f64 = 0.03;
const ZOOM_AFTER: f64 = 0.03;

/// A manoeuvre with what the trace says of its brake.
struct Row {
    m: Maneuver,
    /// The last sample before its brake (None: not braked yet, or the
    /// trace no longer holds it).
    onset: Option<Sample>,
}

impl Row {
    fn of(m: &Maneuver, trace: &Trace) -> Row {
        let pairs = trace.between(m.t_start, f64::INFINITY);
        let mut prev: Option<&Sample> = None;
        let mut onset = None;
        for s in pairs {
            if let Some(p) = prev {
                if s.mode.is_brake() && !p.mode.is_brake() {
                    onset = Some(*p);
                    break;
                }
            }
            prev = Some(s);
        }
        Row { m: *m, onset }
    }
}

/// The section's state: which brake the zoom shows.
#[derive(Default)]
pub struct Maneuvers {
    /// The chosen manoeuvre (None: the latest braked one).
    chosen: Option<usize>,
}

impl Maneuvers {
    pub fn show(&mut self, ui: &mut egui::Ui, session: &mut Session) {
        if ui
            .button("Play the swing-up slowly again")
            .on_hover_text("the same run from t = 0, guided to its catch, at 0.25× at most")
            .clicked()
        {
            session.replay_slowly();
        }
        let live = session.live();
        let method = live.controller().chosen();
        if method.manoeuvre_gain().is_none() {
            ui.label("This method makes no manoeuvres of link 1.");
            return;
        }
        let p = session.scenario().params;
        let rows: Vec<Row> = method
            .maneuvers()
            .iter()
            .map(|m| Row::of(m, live.trace()))
            .collect();
        if rows.is_empty() {
            ui.label("No manoeuvre yet.");
            return;
        }
        egui::ScrollArea::horizontal()
            .id_salt("manoeuvres")
            .show(ui, |ui| self.table(ui, &rows, &p));
        let braked = rows.iter().rposition(|r| r.onset.is_some());
        if let Some(k) = self.chosen.filter(|k| *k < rows.len()).or(braked) {
            zoom(ui, &rows[k], live.trace(), &p, k);
        }
    }

    fn table(&mut self, ui: &mut egui::Ui, rows: &[Row], p: &Params) {
        egui::Grid::new("manoeuvre table")
            .striped(true)
            .show(ui, |ui| {
                for h in [
                    "#",
                    "kind",
                    "start s",
                    "to brake s",
                    "E2 before, after J",
                    "brake ΔE2: eq. 19 / measured J",
                    "gain: eq. 22 / impulse / measured J",
                ] {
                    ui.strong(h);
                }
                ui.end_row();
                for (k, r) in rows.iter().enumerate() {
                    let m = &r.m;
                    let chosen = self.chosen == Some(k);
                    if ui
                        .selectable_label(chosen, format!("#{}", k + 1))
                        .on_hover_text("zoom E2 on this brake")
                        .clicked()
                    {
                        self.chosen = Some(k);
                    }
                    let kind = match (m.removes, m.direction > 0) {
                        (true, _) => "remove",
                        (false, true) => "pump ccw",
                        (false, false) => "pump cw",
                    };
                    ui.label(kind);
                    ui.label(format!("{:.3}", m.t_start));
                    ui.label(
                        r.onset
                            .map_or("—".into(), |o| format!("{:.3}", o.t - m.t_start)),
                    );
                    ui.label(format!("{:.4}, {}", m.e2_before, number(m.e2_after, 4)));
                    ui.label(match r.onset {
                        Some(o) => format!(
                            "{:+.4} / {}",
                            impulse::stop_energy_change(p, &o.state),
                            signed(m.e2_after - o.e2, 4)
                        ),
                        None => "—".into(),
                    });
                    ui.label(format!(
                        "{:.4} / {:.4} / {}",
                        m.gain_bound_eq22,
                        m.gain_impulse_model,
                        signed(m.e2_after - m.e2_before, 4)
                    ));
                    ui.end_row();
                }
            });
    }
}

/// `v` to `d` decimals, "—" while not known (NaN).
fn number(v: f64, d: usize) -> String {
    if v.is_nan() {
        "—".into()
    } else {
        format!("{v:.d$}")
    }
}

/// As [`number`], with its sign.
fn signed(v: f64, d: usize) -> String {
    if v.is_nan() {
        "—".into()
    } else {
        format!("{v:+.d$}")
    }
}

/// E2 about the brake of `row` (manoeuvre `k`), with E2 at the onset and
/// the level eq. (19) predicts after an instant stop.
fn zoom(ui: &mut egui::Ui, row: &Row, trace: &Trace, p: &Params, k: usize) {
    let Some(o) = row.onset else {
        return;
    };
    let predicted = o.e2 + impulse::stop_energy_change(p, &o.state);
    let points: PlotPoints = trace
        .between(o.t - ZOOM_BEFORE, o.t + ZOOM_AFTER)
        .map(|s| [s.t, s.e2])
        .collect();
    ui.label(format!(
        "E2 about brake {} (t = {:.3} s): the dashed line is eq. (19)'s level after an instant stop",
        k + 1,
        o.t
    ));
    Plot::new("brake zoom")
        .height(110.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .x_axis_label("t (s)")
        .y_axis_label("E2 (J)")
        .show(ui, |plot| {
            plot.line(Line::new("E2", points));
            plot.hline(
                HLine::new("eq. (19)", predicted).style(egui_plot::LineStyle::dashed_loose()),
            );
            plot.vline(VLine::new("brake", o.t));
        });
}
