//! Why a run ended early, in words a reader of the app understands: the
//! caption's line and the sentence over the scene, from the core's error.

use crate::sim::SimError;

/// How a run ended early.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FailureKind {
    /// The state left its physical bounds (or the solver gave up on it):
    /// what is on screen is no longer physics.
    Diverged,
    /// The controller stopped the run (the cart reached the rail's end).
    Stopped,
}

/// Why a run ended early, in words a reader of the app understands.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    pub kind: FailureKind,
    /// When (s).
    pub t: f64,
    /// What happened, e.g. "θ̇1 exceeded 10 000 rad/s".
    pub what: String,
}

impl Failure {
    /// The failure of a step that started at `t` with the error `e`.
    pub fn of(e: &SimError, t: f64) -> Self {
        match e {
            SimError::Diverged { t, why } => Self {
                kind: FailureKind::Diverged,
                t: *t,
                what: diverged_words(why),
            },
            SimError::Solver(s) => Self {
                kind: FailureKind::Diverged,
                t,
                what: format!("the solver could not go on ({s})"),
            },
            SimError::Stopped(why) => Self {
                kind: FailureKind::Stopped,
                t,
                what: why.clone(),
            },
            other => Self {
                kind: FailureKind::Stopped,
                t,
                what: other.to_string(),
            },
        }
    }

    /// The caption's line: "diverged: …" or "stopped: …".
    pub fn caption(&self) -> String {
        match self.kind {
            FailureKind::Diverged => format!(
                "diverged at t = {:.2} s: the state is no longer physics",
                self.t
            ),
            FailureKind::Stopped => format!("stopped at t = {:.2} s: {}", self.t, self.what),
        }
    }
}

/// The sentence shown over the scene and in the status.
impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let verb = match self.kind {
            FailureKind::Diverged => "diverged",
            FailureKind::Stopped => "stopped",
        };
        write!(
            f,
            "The run {verb} at t = {:.2} s: {}. Change a setting or press Reset.",
            self.t, self.what
        )
    }
}

/// The core's reason for a divergence ("|θ̇1| = 1.03e4 exceeds 1e4", "x
/// became NaN") in words, with the limit's unit and its digits grouped.
fn diverged_words(why: &str) -> String {
    let unit = |name: &str| match name {
        "x" => "m",
        "ẋ" => "m/s",
        n if n.starts_with("θ̇") => "rad/s",
        _ => "rad",
    };
    if let Some((name, rest)) = why.strip_prefix('|').and_then(|w| w.split_once('|')) {
        if let Some(limit) = rest
            .split_once("exceeds ")
            .and_then(|(_, l)| l.trim().parse::<f64>().ok())
        {
            return format!("{name} exceeded {} {}", grouped(limit), unit(name));
        }
    }
    if let Some((name, value)) = why.split_once(" became ") {
        let value = match value.trim() {
            "NaN" => "not a number",
            v if v.contains("inf") => "infinite",
            v => v,
        };
        return format!("{name} became {value}");
    }
    why.to_owned()
}

/// `v` rounded, its digits in groups of three ("10 000").
pub fn grouped(v: f64) -> String {
    let digits = format!("{:.0}", v.abs());
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(' ');
        }
        out.push(c);
    }
    if v < 0.0 {
        out.insert(0, '-');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_divergence_is_said_in_words() {
        let e = SimError::Diverged {
            t: 2.3123,
            why: "|θ̇1| = 1.0289120241785236e4 exceeds 1e4".into(),
        };
        let f = Failure::of(&e, 2.3);
        assert_eq!(
            f.to_string(),
            "The run diverged at t = 2.31 s: θ̇1 exceeded 10 000 rad/s. Change a setting or press Reset."
        );
        assert!(f.caption().starts_with("diverged"));
        let nan = SimError::Diverged {
            t: 1.0,
            why: "x became NaN".into(),
        };
        assert_eq!(Failure::of(&nan, 1.0).what, "x became not a number");
        assert_eq!(grouped(1e6), "1 000 000");
        assert_eq!(grouped(-999.6), "-1 000");
    }
}
