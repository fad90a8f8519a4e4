//! Perturbations as part of a scenario: timed force laws on a body point,
//! evaluated inside the right-hand side, so the solver integrates a spring
//! as a spring whatever the frame rate (a force held constant over a frame
//! pumps energy at 3 fps). The controller is never told about them.
//!
//! Spelling (CLI flags, share links): `push BODY:T:J`, `drag
//! BODY:T0:T1:X:Y`, `hold BODY:T0:T1`, BODY one of `cart`, `joint2`, `tip2`.

use crate::model::kinematics::{self, Body};
use crate::model::{Params, State};

/// The hand's spring (N/m): the app's drag, and every drag and hold.
pub const DRAG_SPRING: f64 = 30.0;
/// The most the hand's spring pulls (N).
pub const DRAG_MAX: f64 = 20.0;
/// How long a push's constant force lasts (s).
pub const PUSH_TIME: f64 = 0.05;

/// One timed perturbation. Times in s, positions in m (y up, the origin at
/// the rail's centre), impulses in N·s.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Perturbation {
    /// A horizontal impulse `j` at `body`: a constant force j / [`PUSH_TIME`]
    /// from `t` for [`PUSH_TIME`].
    Push {
        /// Where it acts.
        body: Body,
        /// When it starts (s).
        t: f64,
        /// The impulse (N·s); its sign is the direction along x.
        j: f64,
    },
    /// From `t0` to `t1` the hand's spring pulls `body` towards (x, y)
    /// (the cart, which runs on its rail, towards x).
    Drag {
        /// Where it acts.
        body: Body,
        /// Start (s).
        t0: f64,
        /// End (s); infinite while a drag in the app is still held.
        t1: f64,
        /// The target's x (m).
        x: f64,
        /// The target's y (m).
        y: f64,
    },
    /// From `t0` to `t1` the spring pulls `body` towards where it was at
    /// `t0`: a hand holding it still.
    Hold {
        /// Where it acts.
        body: Body,
        /// Start (s).
        t0: f64,
        /// End (s).
        t1: f64,
    },
}

/// The CLI flag (and link word) of each kind.
pub const KINDS: [&str; 3] = ["push", "drag", "hold"];

impl Perturbation {
    /// `push`, `drag` or `hold`.
    pub fn kind(&self) -> &'static str {
        match self {
            Perturbation::Push { .. } => "push",
            Perturbation::Drag { .. } => "drag",
            Perturbation::Hold { .. } => "hold",
        }
    }

    /// The body it acts on.
    pub fn body(&self) -> Body {
        match *self {
            Perturbation::Push { body, .. }
            | Perturbation::Drag { body, .. }
            | Perturbation::Hold { body, .. } => body,
        }
    }

    /// When it acts: [t0, t1).
    pub fn span(&self) -> (f64, f64) {
        match *self {
            Perturbation::Push { t, .. } => (t, t + PUSH_TIME),
            Perturbation::Drag { t0, t1, .. } | Perturbation::Hold { t0, t1, .. } => (t0, t1),
        }
    }

    /// Parses the flag `--KIND`'s value, e.g. `parse("hold", "tip2:3:8")`.
    /// The error is one line naming the flag, the value and the reason.
    pub fn parse(kind: &str, text: &str) -> Result<Perturbation, String> {
        let fail = |why: String| format!("--{kind} {text}: {why}");
        let usage = match kind {
            "push" => "BODY:T:J",
            "drag" => "BODY:T0:T1:X:Y",
            "hold" => "BODY:T0:T1",
            _ => return Err(format!("`{kind}` is not a perturbation (push, drag, hold)")),
        };
        let mut parts = text.split(':');
        let name = parts.next().unwrap_or_default();
        let body = Body::parse(name).ok_or_else(|| {
            fail(format!(
                "unknown body `{name}` (cart, joint2, tip2); expected {usage}"
            ))
        })?;
        let nums = parts
            .map(|p| {
                p.trim()
                    .parse::<f64>()
                    .map_err(|_| fail(format!("`{p}` is not a number; expected {usage}")))
            })
            .collect::<Result<Vec<f64>, String>>()?;
        let want = usage.split(':').count() - 1;
        if nums.len() != want {
            return Err(fail(format!(
                "expected {usage} ({want} numbers after the body, got {})",
                nums.len()
            )));
        }
        let p = match kind {
            "push" => Perturbation::Push {
                body,
                t: nums[0],
                j: nums[1],
            },
            "drag" => Perturbation::Drag {
                body,
                t0: nums[0],
                t1: nums[1],
                x: nums[2],
                y: nums[3],
            },
            _ => Perturbation::Hold {
                body,
                t0: nums[0],
                t1: nums[1],
            },
        };
        p.validate().map_err(fail)?;
        Ok(p)
    }

    /// Why it cannot run, if it cannot: a time before 0, an end not after
    /// the start, a number that is not finite (a drag's end may be infinite).
    pub fn validate(&self) -> Result<(), String> {
        let numbers: &[(&str, f64)] = match *self {
            Perturbation::Push { t, j, .. } => &[("T", t), ("J", j)],
            Perturbation::Drag { t0, x, y, .. } => &[("T0", t0), ("X", x), ("Y", y)],
            Perturbation::Hold { t0, .. } => &[("T0", t0)],
        };
        if let Some((name, v)) = numbers.iter().find(|(_, v)| !v.is_finite()) {
            return Err(format!("{name} must be a finite number, got {v}"));
        }
        let (t0, t1) = self.span();
        if t0 < 0.0 {
            return Err(format!("it starts at {t0} s, before 0"));
        }
        if t1.is_nan() || t1 <= t0 {
            return Err(format!("T1 ({t1} s) must be after T0 ({t0} s)"));
        }
        Ok(())
    }
}

/// The CLI's spelling, which [`Perturbation::parse`] reads back exactly
/// (f64's `Display` is the shortest text that parses to the same bits).
impl std::fmt::Display for Perturbation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let b = self.body().as_str();
        match *self {
            Perturbation::Push { t, j, .. } => write!(f, "push {b}:{t}:{j}"),
            Perturbation::Drag { t0, t1, x, y, .. } => write!(f, "drag {b}:{t0}:{t1}:{x}:{y}"),
            Perturbation::Hold { t0, t1, .. } => write!(f, "hold {b}:{t0}:{t1}"),
        }
    }
}

/// The hand's spring force (N) on a point at `q` towards `at`, limited to
/// [`DRAG_MAX`].
pub fn spring(q: [f64; 2], at: [f64; 2]) -> [f64; 2] {
    let f = [DRAG_SPRING * (at[0] - q[0]), DRAG_SPRING * (at[1] - q[1])];
    let norm = f[0].hypot(f[1]);
    if norm > DRAG_MAX {
        [f[0] * DRAG_MAX / norm, f[1] * DRAG_MAX / norm]
    } else {
        f
    }
}

/// A scenario's perturbations while a simulation runs: the list, where
/// each hold's hand is (found when its start is reached), and which act
/// during the current step.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Forces {
    list: Vec<Perturbation>,
    /// Per entry: the hold's anchor once its start was reached.
    anchors: Vec<Option<[f64; 2]>>,
    /// Entries acting over the current step.
    active: Vec<usize>,
}

impl Forces {
    pub(crate) fn new(list: Vec<Perturbation>) -> Self {
        Self {
            anchors: vec![None; list.len()],
            list,
            active: Vec::new(),
        }
    }

    pub(crate) fn list(&self) -> &[Perturbation] {
        &self.list
    }

    /// Appends one (its start must not be in the past of the run).
    pub(crate) fn push(&mut self, p: Perturbation) {
        self.list.push(p);
        self.anchors.push(None);
    }

    /// A new list; anchors are kept where an entry is unchanged.
    pub(crate) fn replace(&mut self, list: Vec<Perturbation>) {
        let anchors = (0..list.len())
            .map(|i| {
                (self.list.get(i) == Some(&list[i]))
                    .then(|| self.anchors[i])
                    .flatten()
            })
            .collect();
        self.list = list;
        self.anchors = anchors;
    }

    /// Ends drag `i` at `t1` (an open drag of the app, released).
    pub(crate) fn end_drag(&mut self, i: usize, t1: f64) {
        if let Some(Perturbation::Drag { t1: end, .. }) = self.list.get_mut(i) {
            *end = t1;
        }
    }

    /// The first start or end after `t` (∞ if none): steps end there.
    pub(crate) fn boundary_after(&self, t: f64) -> f64 {
        self.list
            .iter()
            .flat_map(|p| {
                let (a, b) = p.span();
                [a, b]
            })
            .filter(|&b| b > t)
            .fold(f64::INFINITY, f64::min)
    }

    /// Chooses what acts over a step starting at `t` (a step never crosses
    /// a boundary) and anchors the holds that start by then at `s`.
    pub(crate) fn begin(&mut self, params: &Params, t: f64, s: &State) {
        self.active.clear();
        for (i, p) in self.list.iter().enumerate() {
            let (t0, t1) = p.span();
            if t0 <= t && t < t1 {
                if let (Perturbation::Hold { body, .. }, None) = (p, self.anchors[i]) {
                    self.anchors[i] = Some(body.at(&kinematics::points(params, s)));
                }
                self.active.push(i);
            }
        }
    }

    /// Whether anything acts over the current step.
    pub(crate) fn any(&self) -> bool {
        !self.active.is_empty()
    }

    /// What acts over the current step at `s`: per entry its body, where
    /// the body is and the force on it (N, world frame).
    pub(crate) fn forces<'a>(
        &'a self,
        params: &'a Params,
        s: &'a State,
    ) -> impl Iterator<Item = (Body, [f64; 2], [f64; 2])> + 'a {
        let pts = kinematics::points(params, s);
        self.active.iter().map(move |&i| {
            let p = &self.list[i];
            let q = p.body().at(&pts);
            let f = match *p {
                Perturbation::Push { j, .. } => [j / PUSH_TIME, 0.0],
                // The rail takes any vertical pull on the cart: only X acts.
                Perturbation::Drag { x, .. } if p.body() == Body::Cart => spring(q, [x, q[1]]),
                Perturbation::Drag { x, y, .. } => spring(q, [x, y]),
                Perturbation::Hold { .. } => spring(q, self.anchors[i].unwrap_or(q)),
            };
            (p.body(), q, f)
        })
    }

    /// The generalized forces (x, θ1, θ2) of what acts now, added to `d`.
    pub(crate) fn add_to(&self, params: &Params, s: &State, d: &mut [f64; 3]) {
        for (body, _, f) in self.forces(params, s) {
            let q = kinematics::generalized_force(params, s, body, f);
            for (d, q) in d.iter_mut().zip(q) {
                *d += q;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hold_keeps_its_anchor_through_a_replace_that_keeps_it() {
        let p = Params::paper();
        let hold = Perturbation::Hold {
            body: Body::Tip2,
            t0: 0.0,
            t1: 1.0,
        };
        let mut f = Forces::new(vec![hold]);
        let mut s = State::hanging();
        f.begin(&p, 0.0, &s);
        let anchor = f.anchors[0].expect("anchored at its start");
        // The body moved on; the same list keeps where the hand took it.
        s.x = 0.2;
        f.replace(vec![hold]);
        assert_eq!(f.anchors[0], Some(anchor));
        let changed = Perturbation::Hold {
            body: Body::Tip2,
            t0: 0.0,
            t1: 2.0,
        };
        f.replace(vec![changed]);
        assert_eq!(f.anchors[0], None);
        f.begin(&p, 0.5, &s);
        assert_ne!(
            f.anchors[0],
            Some(anchor),
            "anchored afresh where it is now"
        );
    }

    #[test]
    fn the_spelling_reads_back_to_the_same_bits() {
        for (kind, text) in [
            ("push", "tip2:3:0.05"),
            ("push", "cart:1.6612345678901234:-4"),
            ("drag", "joint2:0.5:2.25:0.3:0.1"),
            ("hold", "tip2:3:8"),
        ] {
            let p = Perturbation::parse(kind, text).unwrap();
            let shown = p.to_string();
            let (k, rest) = shown.split_once(' ').unwrap();
            assert_eq!(Perturbation::parse(k, rest), Ok(p), "{shown}");
        }
    }

    #[test]
    fn malformed_ones_are_refused_with_the_flag_and_the_reason() {
        for (kind, text, why) in [
            ("hold", "tip3:3:8", "unknown body `tip3`"),
            ("hold", "tip2:8:3", "must be after T0"),
            ("drag", "cart:1:1:0:0", "must be after T0"),
            ("push", "cart:-1:0.5", "before 0"),
            ("push", "cart:1:inf", "J must be a finite number"),
            ("drag", "cart:1:2:NaN:0", "X must be a finite number"),
            ("drag", "cart:1:2:0", "expected BODY:T0:T1:X:Y"),
            ("hold", "tip2:a:8", "`a` is not a number"),
        ] {
            let e = Perturbation::parse(kind, text).unwrap_err();
            assert!(e.starts_with(&format!("--{kind} {text}: ")), "{e}");
            assert!(e.contains(why), "{e}");
        }
    }

    #[test]
    fn the_spring_is_limited() {
        let f = spring([0.0, 0.0], [0.1, 0.0]);
        assert!((f[0] - 3.0).abs() < 1e-12 && f[1] == 0.0, "{f:?}");
        let f = spring([0.0, 0.0], [3.0, 4.0]);
        assert!((f[0].hypot(f[1]) - DRAG_MAX).abs() < 1e-12);
    }

    #[test]
    fn boundaries_and_the_active_set() {
        let p = Params::paper();
        let s = State::paper_initial();
        let mut f = Forces::new(vec![
            Perturbation::parse("hold", "tip2:1:2").unwrap(),
            Perturbation::parse("push", "cart:1.5:0.1").unwrap(),
        ]);
        assert_eq!(f.boundary_after(0.0), 1.0);
        assert_eq!(f.boundary_after(1.0), 1.5);
        assert_eq!(f.boundary_after(1.5), 1.55);
        assert_eq!(f.boundary_after(1.55), 2.0);
        assert_eq!(f.boundary_after(2.0), f64::INFINITY);
        f.begin(&p, 0.5, &s);
        assert!(!f.any());
        f.begin(&p, 1.0, &s);
        // The hold is anchored where the tip is: no force there yet.
        let forces: Vec<_> = f.forces(&p, &s).collect();
        assert_eq!(forces.len(), 1);
        assert_eq!(forces[0].2, [0.0, 0.0]);
        f.begin(&p, 1.5, &s);
        let mut d = [0.0; 3];
        f.add_to(&p, &s, &mut d);
        // A push on the cart moves only x: 0.1 N·s over 0.05 s is 2 N.
        assert!(
            (d[0] - 2.0).abs() < 1e-12 && d[1] == 0.0 && d[2] == 0.0,
            "{d:?}"
        );
    }
}
