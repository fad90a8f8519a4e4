//! Recorded inputs: a command sequence (t, u1, u2), each row's inputs held
//! until the next row's time (zero-order hold), zero before the first row;
//! open loop, or with a stated cart-centring PD on the measured cart
//! position added to u1 (`dipc excite`'s files: a bench plays the rows and
//! runs the PD). `dipc simulate --inputs FILE` plays an excitation (or a
//! rig's logged commands) through it, so it can be simulated and logged as
//! a rig would log it.

use std::sync::Arc;

use super::mode::{ModeSpec, Role};
use super::open_loop::OpenLoop;
use super::{Controller, ControllerSpec, Law, MethodError, ModeId, Output};
use crate::model::State;

/// The method's id: `--controller`, the link's `strategy`, its modes' method.
const ID: &str = "inputs";

/// The recorded inputs' one mode.
pub static MODE: ModeSpec = ModeSpec {
    method: ID,
    name: "inputs",
    caption: "recorded inputs: a logged command sequence plays",
    role: Role::OpenLoop,
};

/// Rows closer than this to `t` (s) are due at `t` (as the sampler's).
const DUE: f64 = 1e-12;

/// A validated command sequence: times finite and strictly increasing,
/// inputs finite.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Commands {
    rows: Vec<[f64; 3]>,
    /// The stated PD (kp N/m, kd N·s/m): u1 += −kp·x − kd·ẋ on the
    /// measured cart position and its rate.
    pd: Option<[f64; 2]>,
}

impl Commands {
    /// The sequence of `rows` (t s, u1 N, u2 N·m), or the first row that
    /// breaks a rule, counted from 1.
    pub fn new(rows: Vec<[f64; 3]>) -> Result<Self, String> {
        if rows.is_empty() {
            return Err("no command rows".into());
        }
        for (i, r) in rows.iter().enumerate() {
            if let Some(c) = (0..3).find(|&c| !r[c].is_finite()) {
                let name = ["t", "u1", "u2"][c];
                return Err(format!("row {}: {name} is {}", i + 1, r[c]));
            }
            if i > 0 && r[0] <= rows[i - 1][0] {
                return Err(format!(
                    "row {}: t = {} does not come after {}",
                    i + 1,
                    r[0],
                    rows[i - 1][0]
                ));
            }
        }
        Ok(Self { rows, pd: None })
    }

    /// With the stated cart-centring PD `[kp, kd]` (finite, ≥ 0).
    pub fn with_pd(mut self, pd: [f64; 2]) -> Result<Self, String> {
        if let Some(v) = pd.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
            return Err(format!(
                "the cart-centring PD's gains must be finite and ≥ 0, got {v}"
            ));
        }
        self.pd = Some(pd);
        Ok(self)
    }

    /// The rows (t, u1, u2).
    pub fn rows(&self) -> &[[f64; 3]] {
        &self.rows
    }

    /// The stated cart-centring PD, if any.
    pub fn pd(&self) -> Option<[f64; 2]> {
        self.pd
    }

    /// The index of the row held at `t` (`None` before the first).
    fn held_at(&self, t: f64) -> Option<usize> {
        self.rows
            .partition_point(|r| r[0] <= t + DUE)
            .checked_sub(1)
    }
}

/// The open loop playing [`Commands`]: the row held at the current
/// instant, advanced only in [`Controller::update`] (at each row's time,
/// which is a breakpoint, so the solver restarts on the new inputs).
#[derive(Clone, Debug)]
pub struct Playback {
    commands: Arc<Commands>,
    /// The row being applied (`None`: before the first row, no input).
    row: Option<usize>,
}

impl Playback {
    /// Plays `commands`.
    pub fn new(commands: Arc<Commands>) -> Self {
        Self {
            commands,
            row: None,
        }
    }
}

impl Controller for Playback {
    fn output(&self, _t: f64, s: &State) -> Output {
        let mut u = self.row.map_or([0.0; 2], |i| {
            let r = self.commands.rows[i];
            [r[1], r[2]]
        });
        if let Some([kp, kd]) = self.commands.pd {
            u[0] -= kp * s.x + kd * s.xd;
        }
        Output {
            u,
            law: Law::RECORDED,
        }
    }

    fn start(&mut self, t: f64, _s: &State) {
        self.row = self.commands.held_at(t);
    }

    fn breakpoint(&self) -> f64 {
        let next = self.row.map_or(0, |i| i + 1);
        self.commands.rows.get(next).map_or(f64::INFINITY, |r| r[0])
    }

    fn update(&mut self, t: f64, _s: &State) -> bool {
        let row = self.commands.held_at(t);
        let changed = row != self.row;
        self.row = row;
        changed
    }

    fn mode(&self) -> ModeId {
        ModeId::RECORDED
    }
}

/// Recorded inputs, as a method (`inputs`): the scenario's `commands`.
pub const RECORDED: ControllerSpec = ControllerSpec {
    id: ID,
    modes: std::slice::from_ref(&MODE),
    laws: &[],
    title: "recorded inputs",
    help: "recorded inputs (--inputs FILE: t,u1,u2, held between rows)",
    gains: &[],
    aims_at_e2: false,
    refuses: &[],
    not_realtime: None,
    prepare: None,
    rules: |_| Ok(()),
    build: |i| {
        let commands = i.commands.clone().ok_or(MethodError::NoCommands)?;
        Ok(Box::new(OpenLoop::new(
            Playback::new(commands),
            i.gains,
            "the next recorded row",
        )))
    },
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_held_until_the_next_and_bad_rows_are_named() {
        let c = Arc::new(Commands::new(vec![[0.1, 1.0, 2.0], [0.2, -1.0, 0.0]]).unwrap());
        let mut p = Playback::new(c);
        let s = State::hanging();
        p.start(0.0, &s);
        assert_eq!(p.output(0.05, &s).u, [0.0, 0.0]);
        assert_eq!(p.breakpoint(), 0.1);
        assert!(p.update(0.1, &s));
        assert_eq!(p.output(0.15, &s).u, [1.0, 2.0]);
        assert_eq!(p.breakpoint(), 0.2);
        assert!(!p.update(0.15, &s));
        assert!(p.update(0.2, &s));
        assert_eq!(p.output(9.0, &s).u, [-1.0, 0.0]);
        assert_eq!(p.breakpoint(), f64::INFINITY);
        let e = Commands::new(vec![[0.0, 0.0, 0.0], [0.0, 1.0, 1.0]]).unwrap_err();
        assert!(e.starts_with("row 2: t = 0"), "{e}");
        let e = Commands::new(vec![[0.0, f64::NAN, 0.0]]).unwrap_err();
        assert!(e.starts_with("row 1: u1 is NaN"), "{e}");
        // The stated PD acts on the state the controller is given.
        let c = Commands::new(vec![[0.0, 1.0, 0.0]])
            .unwrap()
            .with_pd([10.0, 2.0])
            .unwrap();
        let mut p = Playback::new(Arc::new(c));
        let s = State::from_array([0.1, 0.25, 0.0, 0.0, 0.0, 0.0]);
        p.start(0.0, &s);
        assert_eq!(p.output(0.0, &s).u, [1.0 - 10.0 * 0.1 - 2.0 * 0.25, 0.0]);
        assert_eq!(p.commands.pd(), Some([10.0, 2.0]));
        assert_eq!(Commands::new(vec![[0.0; 3]]).unwrap().pd(), None);
        assert!(Commands::new(vec![[0.0; 3]])
            .unwrap()
            .with_pd([-1.0, 0.0])
            .is_err());
    }

    /// The method as the CLI and the app build it (the playback behind the
    /// open-loop wrapper): started mid-sequence it holds that row, ends its
    /// steps at the next row's time and switches there; the rows read back.
    #[test]
    fn the_built_method_plays_from_where_it_starts() {
        let rows = vec![[0.1, 1.0, 2.0], [0.2, -1.0, 0.0]];
        let mut input = super::super::ControllerInput::paper(State::hanging());
        let kind = super::super::ControllerKind::RECORDED;
        assert_eq!(kind.build(&input).unwrap_err(), MethodError::NoCommands);
        input.commands = Some(Arc::new(Commands::new(rows.clone()).unwrap()));
        assert_eq!(input.commands.as_ref().unwrap().rows(), &rows[..]);
        let mut c = kind.build(&input).unwrap();
        let s = State::hanging();
        c.start(0.15, &s);
        assert_eq!(c.output(0.15, &s).u, [1.0, 2.0]);
        assert_eq!(c.breakpoint(), 0.2);
        assert!(!c.update(0.19, &s));
        assert!(c.update(0.2, &s));
        assert_eq!(c.output(0.2, &s).u, [-1.0, 0.0]);
        assert_eq!(c.mode(), ModeId::RECORDED);
        assert_eq!(c.next_switch(), "the next recorded row");
    }
}
