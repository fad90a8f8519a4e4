//! Transport controls: play/pause, single step, reset, speed; and their
//! keyboard shortcuts (space, R, →). Every widget keeps its size whatever
//! it shows, so nothing after it moves (Pause and Play share one width).

use eframe::egui;

use crate::app::consts::SPEED_RANGE;

/// What the user asked for this frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Requests {
    pub toggle_play: bool,
    pub step: bool,
    pub reset: bool,
    /// The speed the slider was moved to.
    pub speed: Option<f64>,
}

/// Width of the Play/Pause button (points): fits either word.
const PLAY_WIDTH: f32 = 56.0;
/// Width kept for the achieved-speed note, shown or not.
const ACHIEVED_WIDTH: f32 = 96.0;

/// Why the achieved speed is off: the machine.
const BEHIND: &str = "the simulation cannot keep up with the chosen speed here";
/// Why it is off: guided playback.
const GUIDED: &str = "guided: the view stops at each mode switch until its caption has been seen \
     and spreads each manoeuvre over several frames (lesson mode, or the first swing-up until \
     the catch); the run itself is the same";

/// `speed`: the chosen one; `achieved`: the measured speed when it
/// differs from the chosen one; `guided`: slowed on purpose.
pub fn show(
    ui: &mut egui::Ui,
    playing: bool,
    mut speed: f64,
    pace: (Option<f64>, bool),
    narrow: bool,
) -> Requests {
    let (achieved, guided) = pace;
    let mut r = Requests::default();
    let label = if playing { "Pause" } else { "Play" };
    let size = egui::vec2(PLAY_WIDTH, ui.spacing().interact_size.y);
    r.toggle_play |= ui
        .add_sized(size, egui::Button::new(label))
        .on_hover_text("space")
        .clicked();
    r.step |= ui
        .button("Step")
        .on_hover_text("right arrow key: one integrator step")
        .clicked();
    r.reset |= ui
        .button("Reset")
        .on_hover_text("R: back to the initial state")
        .clicked();
    ui.spacing_mut().slider_width = if narrow { 40.0 } else { 100.0 };
    let s = egui::Slider::new(&mut speed, SPEED_RANGE)
        .logarithmic(true)
        .suffix("×")
        .max_decimals(2)
        .update_while_editing(false)
        .text("speed");
    let moved = ui
        .add(s)
        .on_hover_text("simulated seconds per wall-clock second")
        .changed();
    r.speed = moved.then_some(speed);
    if !narrow {
        let (rect, _) =
            ui.allocate_exact_size(egui::vec2(ACHIEVED_WIDTH, size.y), egui::Sense::hover());
        let note = match (guided, achieved) {
            (true, _) => Some(("slowed".to_owned(), GUIDED)),
            (false, Some(a)) => Some((format!("achieved {a:.2}×"), BEHIND)),
            (false, None) => None,
        };
        if let Some((text, why)) = note {
            let text = egui::RichText::new(text).color(ui.visuals().warn_fg_color);
            ui.put(rect, egui::Label::new(text)).on_hover_text(why);
        }
    }
    if !ui.ctx().egui_wants_keyboard_input() {
        ui.input(|i| {
            r.toggle_play |= i.key_pressed(egui::Key::Space);
            r.reset |= i.key_pressed(egui::Key::R);
            r.step |= i.key_pressed(egui::Key::ArrowRight);
        });
    }
    r
}
