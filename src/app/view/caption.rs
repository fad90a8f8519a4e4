//! The page's title and the one-line caption over the scene: what to
//! watch in the mode on screen.

use crate::control::ModeId;

/// The title over the scene.
pub const TITLE: &str = "Double inverted pendulum on a cart";

/// What to watch while the controller is in `mode`: its method's words.
pub fn caption(mode: ModeId) -> String {
    mode.caption().to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::lqr::CAPTION as LQR;
    use crate::control::{EnergyMode, Mode};

    #[test]
    fn every_mode_has_its_own_caption_except_the_shared_lqr() {
        let mut seen = std::collections::HashSet::new();
        for m in ModeId::all() {
            let c = caption(m);
            assert!(
                seen.insert(c.clone()) || c == LQR || m == Mode::PumpCw.id(),
                "{m}: {c}"
            );
        }
        assert!(caption(Mode::Remove.id()).starts_with("removing energy"));
        assert!(caption(Mode::Stop.id()).starts_with("re-catching"));
        assert!(caption(Mode::Brake.id()).contains("eq. 19"));
    }

    #[test]
    fn the_captions_say_what_the_equations_predict_and_when_nothing_happens() {
        // Eq. (19) is a loss: the brake's caption said "E2 jumps".
        let brake = caption(Mode::Brake.id());
        assert!(
            brake.contains("E2 drops (eq. 19)") && !brake.contains("E2 jumps"),
            "{brake}"
        );
        assert!(brake.contains("θ̇2 jumps (eq. 17)"), "{brake}");
        // From rest hanging the baseline never starts: the caption says so.
        let pump = caption(EnergyMode::Pump.id());
        assert!(pump.contains("from rest hanging it never starts"), "{pump}");
    }
}
