//! The rig around a sampled controller: read at a fixed rate, its command
//! held until the next sample (zero-order hold), delayed, and passed
//! through a first-order actuator lag; positions read by encoders (the
//! controller's own part, velocities from the readings included, is
//! [`super::rig_loop`]).
//!
//! Between two breakpoints (a sample, or a delayed command taking effect)
//! the applied input is an explicit function of time: constant, or
//! `c + (u0 − c)·exp(−(t − t0)/τ)` through the lag. The simulation ends its
//! steps at every breakpoint ([`super::Controller::breakpoint`]) and
//! restarts the solver there, so each held segment is integrated exactly
//! and nothing smears the hold.

use std::collections::VecDeque;

use super::Law;
use crate::model::State;

/// What the rig does between the controller and the plant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rig {
    /// Sample period T (s).
    pub period: f64,
    /// Pure delay between a sample and its command reaching the actuator (s).
    pub delay: f64,
    /// Time constant of the actuators' first-order lag (s); 0: none.
    pub lag: f64,
    /// Encoders, if positions are quantised and velocities estimated.
    pub encoders: Option<Encoders>,
}

/// Samples a velocity estimated from encoders takes to settle from its
/// start at zero, at least (a difference needs two readings, and the
/// observer corrects over several).
const SETTLE_SAMPLES: f64 = 10.0;
/// Time constants of the velocity filter it takes, at least.
const SETTLE_TAUS: f64 = 5.0;

impl Rig {
    /// How long after the start the velocities the controller sees are
    /// still settling (s): 0 where the sensors read them; with encoders,
    /// [`SETTLE_SAMPLES`] periods or [`SETTLE_TAUS`] of the filter's time
    /// constants, whichever is longer.
    pub fn settle(&self) -> f64 {
        self.encoders.map_or(0.0, |e| {
            let tau = 1.0 / (std::f64::consts::TAU * e.cutoff);
            (SETTLE_SAMPLES * self.period).max(SETTLE_TAUS * tau)
        })
    }
}

/// Encoder resolution and the velocity estimate's filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Encoders {
    /// Counts per revolution of both joint encoders (0: angles exact).
    pub counts: f64,
    /// Cart position per count (m; 0: position exact).
    pub cart: f64,
    /// Cut-off of the first-order low-pass on the backward difference (Hz).
    pub cutoff: f64,
}

impl Encoders {
    /// One count of each axis: x (m), θ1, θ2 (rad); 0 where exact.
    pub fn resolution(&self) -> [f64; 3] {
        let angle = if self.counts > 0.0 {
            std::f64::consts::TAU / self.counts
        } else {
            0.0
        };
        [self.cart, angle, angle]
    }

    /// `v` on the grid of resolution `res` (unchanged if `res` is 0).
    fn quantise(v: f64, res: f64) -> f64 {
        if res > 0.0 {
            libm::round(v / res) * res
        } else {
            v
        }
    }

    /// The positions the encoders read: x on the cart's grid, θ1 and θ2 on
    /// the angle grid (2π / counts).
    pub fn read(&self, s: &State) -> [f64; 3] {
        let res = self.resolution();
        [
            Self::quantise(s.x, res[0]),
            Self::quantise(s.th1, res[1]),
            Self::quantise(s.th2, res[2]),
        ]
    }
}

/// A command on its way to the actuator.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Command {
    /// When it takes effect (s).
    at: f64,
    u: [f64; 2],
    law: Law,
}

/// The rig's running state.
#[derive(Debug)]
pub struct Sampler {
    rig: Rig,
    /// Index of the next sample; its time is `next · period` (multiplied,
    /// never accumulated, so sample times do not drift).
    next: u64,
    /// Commands sampled but not yet applied (the delay line), oldest first.
    queue: VecDeque<Command>,
    /// The command being applied since `since`: the lag's target.
    target: Command,
    /// The actuators' output at `since`.
    from: [f64; 2],
    since: f64,
}

impl Clone for Sampler {
    /// Keeps the delay line's capacity, so a copy allocates nothing more
    /// while it runs.
    fn clone(&self) -> Self {
        let mut queue = VecDeque::with_capacity(self.queue.capacity());
        queue.extend(self.queue.iter().copied());
        Self { queue, ..*self }
    }

    /// Keeps the delay line's allocation: a predictor copies its mirror
    /// into the same scratch at every sample.
    fn clone_from(&mut self, source: &Self) {
        let mut queue = std::mem::take(&mut self.queue);
        queue.clone_from(&source.queue);
        *self = Self { queue, ..*source };
    }
}

/// Breakpoints closer than this to `t` (s) are due at `t`.
const DUE: f64 = 1e-12;

impl Sampler {
    /// Nothing applied yet: the actuators start at rest. The delay line
    /// holds every command in flight without growing.
    pub fn new(rig: Rig) -> Self {
        let in_flight = libm::ceil(rig.delay / rig.period) as usize + 2;
        Self {
            rig,
            next: 0,
            queue: VecDeque::with_capacity(in_flight),
            target: Command {
                at: 0.0,
                u: [0.0; 2],
                law: Law::NONE,
            },
            from: [0.0; 2],
            since: 0.0,
        }
    }

    /// The time of the next sample.
    pub fn next_sample(&self) -> f64 {
        self.next as f64 * self.rig.period
    }

    /// The next instant the applied input changes its law.
    pub fn breakpoint(&self) -> f64 {
        let sample = self.next_sample();
        self.queue.front().map_or(sample, |c| c.at.min(sample))
    }

    /// Whether a sample is due at `t`.
    pub fn sample_due(&self, t: f64) -> bool {
        t >= self.next_sample() - DUE
    }

    /// The applied input and its law at `t` (between breakpoints).
    pub fn applied(&self, t: f64) -> ([f64; 2], Law) {
        let c = &self.target;
        if self.rig.lag <= 0.0 {
            return (c.u, c.law);
        }
        let decay = libm::exp(-(t - self.since) / self.rig.lag);
        let u = std::array::from_fn(|i| c.u[i] + (self.from[i] - c.u[i]) * decay);
        (u, c.law)
    }

    /// When the oldest command in flight takes effect (∞: none in flight).
    pub fn next_arrival(&self) -> f64 {
        self.queue.front().map_or(f64::INFINITY, |c| c.at)
    }

    /// Records the command sampled at `t`; it takes effect after the delay.
    /// Advances to the next sample.
    pub fn command(&mut self, t: f64, u: [f64; 2], law: Law) {
        self.queue.push_back(Command {
            at: t + self.rig.delay,
            u,
            law,
        });
        self.next += 1;
    }

    /// Applies every command due at `t`; true if the applied law changed.
    pub fn apply_due(&mut self, t: f64) -> bool {
        let mut changed = false;
        while let Some(c) = self.queue.front().copied().filter(|c| c.at <= t + DUE) {
            self.from = self.applied(t).0;
            self.since = t;
            self.target = c;
            self.queue.pop_front();
            changed = true;
        }
        changed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rig(delay: f64, lag: f64) -> Rig {
        Rig {
            period: 0.01,
            delay,
            lag,
            encoders: None,
        }
    }

    #[test]
    fn a_command_waits_for_its_delay_then_holds() {
        let mut s = Sampler::new(rig(0.025, 0.0));
        s.command(0.0, [1.0, 2.0], crate::control::SwingUp::CASE1);
        assert_eq!(s.breakpoint(), 0.01);
        assert!(!s.apply_due(0.01));
        assert_eq!(s.applied(0.02).0, [0.0, 0.0]);
        assert!(s.apply_due(0.025));
        assert_eq!(
            s.applied(0.03),
            ([1.0, 2.0], crate::control::SwingUp::CASE1)
        );
    }

    #[test]
    fn the_lag_approaches_the_command_exponentially() {
        let mut s = Sampler::new(rig(0.0, 0.02));
        s.command(0.0, [1.0, -1.0], Law::LQR);
        s.apply_due(0.0);
        let u = s.applied(0.02).0;
        let want = 1.0 - (-1.0f64).exp();
        assert!((u[0] - want).abs() < 1e-15 && (u[1] + want).abs() < 1e-15);
        // A new command starts from where the actuator is.
        s.command(0.02, [0.0, 0.0], Law::LQR);
        s.apply_due(0.02);
        assert_eq!(s.applied(0.02).0, u);
    }

    #[test]
    fn encoder_velocities_settle_in_ten_samples_or_five_filter_time_constants() {
        assert_eq!(rig(0.0, 0.0).settle(), 0.0, "rates read: nothing to settle");
        let with = |period: f64, cutoff: f64| Rig {
            period,
            encoders: Some(Encoders {
                counts: 4096.0,
                cart: 0.0,
                cutoff,
            }),
            ..rig(0.0, 0.0)
        };
        // 1 kHz, 200 Hz: ten samples (10 ms) beat 5 × 0.80 ms.
        assert!((with(1e-3, 200.0).settle() - 0.01).abs() < 1e-15);
        // 10 kHz, 200 Hz: five time constants (3.98 ms) beat ten samples.
        let tau = 1.0 / (std::f64::consts::TAU * 200.0);
        assert!((with(1e-4, 200.0).settle() - 5.0 * tau).abs() < 1e-15);
    }

    #[test]
    fn encoders_read_on_their_grid() {
        let enc = Encoders {
            counts: 4096.0,
            cart: 1e-4,
            cutoff: 1e6,
        };
        let a = State::from_array([0.123456, 9.0, 1.0, 9.0, -2.0, 9.0]);
        let [x, th1, th2] = enc.read(&a);
        let res = std::f64::consts::TAU / 4096.0;
        for (v, r) in [(x, 1e-4), (th1, res), (th2, res)] {
            assert!(((v / r) - (v / r).round()).abs() < 1e-9, "{v} on {r}");
        }
        assert!((x - 0.123456).abs() <= 0.5e-4 && (th1 - 1.0).abs() <= 0.5 * res);
        // A cart encoder alone: the angles exact.
        let cart_only = Encoders { counts: 0.0, ..enc };
        assert_eq!(cart_only.resolution(), [1e-4, 0.0, 0.0]);
        assert_eq!(cart_only.read(&a)[1..], [1.0, -2.0]);
        // Rounded to the nearest count, not truncated, on both sides of 0.
        for (v, count) in [
            (0.49, 0.0),
            (0.51, 1.0),
            (-0.49, 0.0),
            (-0.51, -1.0),
            (2.6, 3.0),
        ] {
            let s = State::from_array([v * 1e-4, 0.0, v * res, 0.0, -v * res, 0.0]);
            let [x, th1, th2] = enc.read(&s);
            assert_eq!(
                [x, th1, th2],
                [count * 1e-4, count * res, -count * res],
                "{v} counts"
            );
        }
    }
}
