//! The page's title and the one-line caption over the scene: what to
//! watch in the mode on screen.

use crate::model::{impulse, Params, State};

/// The title over the scene.
pub const TITLE: &str = "Double inverted pendulum on a cart";
/// Its second half, on screens wide enough.
pub const SUBTITLE: &str = "impulse-momentum swing-up";

/// The lesson's line, shown paused just before a brake at state `s`.
pub fn brake_lesson(p: &Params, s: &State) -> String {
    format!(
        "Next: a brake. Link 1 turns at θ̇1 = {:+.3} rad/s and is about to be stopped. \
         Eq. (19) predicts link 2 loses {:.4} J and eq. (17) that its relative speed jumps \
         to θ̇2(+) = {:+.3} rad/s. Press Play and watch E2 drop by that much.",
        s.th1d,
        -impulse::stop_energy_change(p, s),
        impulse::theta2d_after_stop(p, s),
    )
}

/// What to watch while the controller is in `mode` (a mode string of the
/// swing-up supervisor or of the cart-energy baseline).
pub fn caption(mode: &str) -> String {
    let known = match mode {
        "raise" => "raise: link 1 is lifted into the window about the upright",
        "hold" => "hold: link 1 waits at rest until a manoeuvre can pump link 2",
        "pump+" | "pump-" => "link 1 pumps energy into link 2: watch E2 climb to the E2T line",
        "brake" => "brake: link 1 stops, E2 jumps (eq. 19)",
        "remove" => {
            "removing energy: link 2 has more than E2T, each stop of link 1 takes some out (eq. 19)"
        }
        "final" => "final: E2 is at E2T, link 2 swings up to the top",
        "lqr" => "LQR: balancing upright (drag a body or Push to disturb it)",
        "stop" => {
            "re-catching: link 1 and the cart brake where they are, then the swing-up resumes"
        }
        "energy" => "cart-energy baseline: the cart alone pumps the total energy towards E*",
        _ => return format!("mode {mode}: see the Status panel for what ends it"),
    };
    known.to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_mode_has_a_caption_and_unknown_modes_fall_back() {
        for m in [
            "raise", "hold", "pump+", "pump-", "brake", "final", "lqr", "energy",
        ] {
            assert!(!caption(m).starts_with("mode "), "{m}");
        }
        assert!(caption("remove").starts_with("removing energy"));
        assert!(caption("stop").starts_with("re-catching"));
        assert!(caption("brake").contains("eq. 19"));
        assert!(caption("something new").starts_with("mode something new"));
    }
}
