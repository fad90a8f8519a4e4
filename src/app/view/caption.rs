//! The page's title and the one-line caption over the scene: what to
//! watch in the mode on screen.

use crate::control::{EnergyMode, Mode, ModeId};

/// The title over the scene.
pub const TITLE: &str = "Double inverted pendulum on a cart";

/// What to watch while the controller is in `mode`. The match is
/// exhaustive: a new mode does not compile until it has a caption.
pub fn caption(mode: ModeId) -> String {
    let text = match mode {
        ModeId::Passive => "no input: the pendulum swings freely",
        ModeId::Constant => "constant inputs: the cart force and joint torque never change",
        ModeId::Recorded => "recorded inputs: a logged command sequence plays, open loop",
        ModeId::SwingUp(m) => match m {
            Mode::Raise => "raise: link 1 is lifted into the window about the upright",
            Mode::Hold => "hold: link 1 waits at rest until a manoeuvre can pump link 2",
            Mode::PumpCcw | Mode::PumpCw => {
                "link 1 pumps energy into link 2: watch E2 climb to the E2T line"
            }
            Mode::Brake => "brake: link 1 stops, θ̇2 jumps (eq. 17) and E2 drops (eq. 19)",
            Mode::Remove => {
                "removing energy: link 2 has more than E2T, each stop of link 1 takes some out (eq. 19)"
            }
            Mode::Final => "final: E2 is at E2T, link 2 swings up to the top",
            Mode::Lqr => LQR,
            Mode::Stop => {
                "re-catching: link 1 and the cart brake where they are, then the swing-up resumes"
            }
        },
        ModeId::CartEnergy(EnergyMode::Pump) => {
            "cart-energy baseline: the cart alone pumps the total energy towards E* \
             (from rest hanging it never starts, the bottom is its equilibrium: push or drag it)"
        }
        ModeId::CartEnergy(EnergyMode::Lqr) => LQR,
        ModeId::Held => {
            "held: a hand holds the pendulum; the controller yields (no pumping) until it lets go"
        }
    };
    text.to_owned()
}

/// Both methods balance with the same LQR.
const LQR: &str = "LQR: balancing upright (drag a body or Push to disturb it)";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_mode_has_its_own_caption_except_the_shared_lqr() {
        let mut seen = std::collections::HashSet::new();
        for m in ModeId::ALL {
            let c = caption(m);
            assert!(
                seen.insert(c.clone()) || c == LQR || m == ModeId::SwingUp(Mode::PumpCw),
                "{m}: {c}"
            );
        }
        assert!(caption(ModeId::SwingUp(Mode::Remove)).starts_with("removing energy"));
        assert!(caption(ModeId::SwingUp(Mode::Stop)).starts_with("re-catching"));
        assert!(caption(ModeId::SwingUp(Mode::Brake)).contains("eq. 19"));
    }

    #[test]
    fn the_captions_say_what_the_equations_predict_and_when_nothing_happens() {
        // Eq. (19) is a loss: the brake's caption said "E2 jumps".
        let brake = caption(ModeId::SwingUp(Mode::Brake));
        assert!(
            brake.contains("E2 drops (eq. 19)") && !brake.contains("E2 jumps"),
            "{brake}"
        );
        assert!(brake.contains("θ̇2 jumps (eq. 17)"), "{brake}");
        // From rest hanging the baseline never starts: the caption says so.
        let pump = caption(ModeId::CartEnergy(EnergyMode::Pump));
        assert!(pump.contains("from rest hanging it never starts"), "{pump}");
    }
}
