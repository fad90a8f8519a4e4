//! Delay and lag prediction (Smith-predictor style, docs/rig.md §3): a
//! sampled controller's command acts only after the rig's delay, so the
//! state it is computed from is predicted to that instant by stepping the
//! controller's own model from the measurement with the inputs it already
//! sent and that are still in flight (through the believed actuator lag).
//! It knows only what a rig's controller knows: its measurement, the
//! commands it sent, and the delay and lag it believes.

use super::sampling::{Rig, Sampler};
use super::Law;
use crate::model::{Params, State, Terms};

/// Largest RK4 step (s) of the prediction.
const STEP: f64 = 2.5e-4;

/// The controller's copy of its own actuators: the commands it sent, in
/// flight with the believed delay and lag.
#[derive(Clone, Debug)]
pub struct Predictor {
    /// The controller's model.
    params: Params,
    /// The believed rig (no encoders): what the commands sent do.
    mirror: Sampler,
    /// The mirror copied and run ahead by each prediction (kept, so the
    /// copy at every sample allocates nothing).
    ahead: Sampler,
    /// How far ahead the state is predicted (s): the believed delay. The
    /// believed lag shapes the inputs in flight.
    horizon: f64,
    /// The factor a command's step is scaled by so the believed lag acts as
    /// a shorter one over a sample (1: not inverted).
    lead: f64,
}

impl Predictor {
    /// A predictor on `params` for a rig sampled every `period` s with the
    /// believed `delay` and `lag` (s, 0: none), shaping commands so that
    /// lag acts as `invert` (s) if given.
    pub fn new(params: Params, period: f64, delay: f64, lag: f64, invert: Option<f64>) -> Self {
        // Over a held sample a lag τ moves the output by (1 − e^{−T/τ}) of
        // the step: scale the step so that τ̂ moves it as the target does.
        let reach = |tau: f64| 1.0 - libm::exp(-period / tau);
        let lead = match invert {
            Some(target) if lag > target => reach(target) / reach(lag),
            _ => 1.0,
        };
        let mirror = Sampler::new(Rig {
            period,
            delay,
            lag,
            encoders: None,
        });
        Self {
            params,
            ahead: mirror.clone(),
            mirror,
            horizon: delay,
            lead,
        }
    }

    /// The command to send at `t` for the actuators to move towards `u` as
    /// the shorter lag would: the step from where the believed actuators
    /// will be when it arrives (after the delay), scaled by the lead. `u`
    /// itself when the lag is not inverted.
    pub fn shape(&self, t: f64, u: [f64; 2]) -> [f64; 2] {
        if self.lead == 1.0 {
            return u;
        }
        let mut ahead = self.mirror.clone();
        let arrival = t + self.horizon;
        // Each command in flight takes over at its own arrival, in order.
        while ahead.next_arrival() <= arrival {
            let at = ahead.next_arrival();
            ahead.apply_due(at);
        }
        let y = ahead.applied(arrival).0;
        std::array::from_fn(|i| y[i] + self.lead * (u[i] - y[i]))
    }

    /// How far ahead the state is predicted (s).
    pub fn horizon(&self) -> f64 {
        self.horizon
    }

    /// The state `m` measured at `t`, predicted to `t + horizon` on the
    /// model with the inputs in flight.
    pub fn predict(&mut self, t: f64, m: &State) -> State {
        self.mirror.apply_due(t);
        self.ahead.clone_from(&self.mirror);
        propagate(&self.params, &mut self.ahead, t, t + self.horizon, m)
    }

    /// Records the command sent at `t` (after the actuators' limits).
    pub fn sent(&mut self, t: f64, u: [f64; 2]) {
        self.mirror.command(t, u, Law::NONE);
        self.mirror.apply_due(t);
    }
}

/// `s` at `t0` stepped on the model `params` to `t1` with the inputs of
/// `actuators` (advanced to `t1`: the commands due by then take effect).
pub fn propagate(params: &Params, actuators: &mut Sampler, t0: f64, t1: f64, s: &State) -> State {
    let (mut now, mut s) = (t0, *s);
    while now < t1 - 1e-15 {
        actuators.apply_due(now);
        let seg = actuators.next_arrival().min(t1);
        let n = libm::ceil((seg - now) / STEP).max(1.0);
        let h = (seg - now) / n;
        for _ in 0..n as usize {
            s = rk4(params, actuators, now, h, &s);
            now += h;
        }
        now = seg;
    }
    actuators.apply_due(t1);
    s
}

fn rate(params: &Params, actuators: &Sampler, t: f64, s: &State) -> [f64; 6] {
    let u = actuators.applied(t).0;
    let a = Terms::new(params, s).accel(u[0], u[1]);
    [s.xd, a[0], s.th1d, a[1], s.th2d, a[2]]
}

fn rk4(params: &Params, actuators: &Sampler, t: f64, h: f64, s: &State) -> State {
    let y = s.to_array();
    let at = |k: &[f64; 6], c: f64| State::from_array(std::array::from_fn(|i| y[i] + c * k[i]));
    let k1 = rate(params, actuators, t, s);
    let k2 = rate(params, actuators, t + 0.5 * h, &at(&k1, 0.5 * h));
    let k3 = rate(params, actuators, t + 0.5 * h, &at(&k2, 0.5 * h));
    let k4 = rate(params, actuators, t + h, &at(&k3, h));
    State::from_array(std::array::from_fn(|i| {
        y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    }))
}

/// The Jacobian of the one-sample transition from `s` at `t` over `h` s,
/// with the inputs `actuators` apply at `t` held: e^{Ah} to third order,
/// A the model's rate Jacobian by central differences (the extended
/// filter's F; h is a sample, so |A|h is small).
pub fn transition_jacobian(
    params: &Params,
    actuators: &Sampler,
    t: f64,
    h: f64,
    s: &State,
) -> nalgebra::SMatrix<f64, 6, 6> {
    let y = s.to_array();
    let mut a = nalgebra::SMatrix::<f64, 6, 6>::zeros();
    for j in 0..6 {
        let d = 1e-6 * y[j].abs().max(1.0);
        let shifted = |c: f64| {
            let mut z = y;
            z[j] += c;
            rate(params, actuators, t, &State::from_array(z))
        };
        let (up, down) = (shifted(d), shifted(-d));
        for i in 0..6 {
            a[(i, j)] = (up[i] - down[i]) / (2.0 * d);
        }
    }
    let ah = a * h;
    let ah2 = ah * ah;
    nalgebra::SMatrix::<f64, 6, 6>::identity() + ah + ah2 * 0.5 + ah2 * ah / 6.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shaped_command_moves_the_believed_lag_as_the_target_lag_would() {
        let (period, lag, target) = (1e-3, 0.03, 2e-3);
        // Over the sample after it arrives (the delay later), each command
        // moves the believed actuator as the shorter lag would.
        for delay in [0.0, 2e-3] {
            let mut p = Predictor::new(Params::paper(), period, delay, lag, Some(target));
            let mut y = [0.0; 2];
            for k in 0..20 {
                let t = k as f64 * period;
                let want = [1.0 + 0.1 * k as f64, -2.0];
                let c = p.shape(t, want);
                p.sent(t, c);
                let (arrive, next) = (t + delay, t + delay + period);
                let mut at = p.mirror.clone();
                while at.next_arrival() <= arrive {
                    let a = at.next_arrival();
                    at.apply_due(a);
                }
                if k > 0 {
                    let now = at.applied(arrive).0;
                    assert!(
                        (now[0] - y[0]).abs() < 1e-12 && (now[1] - y[1]).abs() < 1e-12,
                        "delay {delay}, {k}: where the last one left it"
                    );
                }
                at.apply_due(next);
                let got = at.applied(next).0;
                let reach = 1.0 - libm::exp(-period / target);
                for i in 0..2 {
                    let expect = y[i] + (want[i] - y[i]) * reach;
                    assert!(
                        (got[i] - expect).abs() < 1e-12,
                        "delay {delay}, {k} {i}: {} {expect}",
                        got[i]
                    );
                }
                y = got;
            }
        }
        // Not inverted: the command is the law's.
        let q = Predictor::new(Params::paper(), period, 0.0, lag, None);
        assert_eq!(q.shape(0.0, [3.0, 4.0]), [3.0, 4.0]);
    }

    /// The model stepped by RK4 at 1 µs with the input `u(t)`.
    fn fine(p: &Params, s: &State, t0: f64, t1: f64, u: impl Fn(f64) -> [f64; 2]) -> State {
        let n = ((t1 - t0) / 1e-6).round() as usize;
        let h = (t1 - t0) / n as f64;
        let f = |t: f64, y: &[f64; 6]| {
            let u = u(t);
            let a = Terms::new(p, &State::from_array(*y)).accel(u[0], u[1]);
            [y[1], a[0], y[3], a[1], y[5], a[2]]
        };
        let mut y = s.to_array();
        for k in 0..n {
            let t = t0 + k as f64 * h;
            let add = |a: &[f64; 6], b: &[f64; 6], c: f64| std::array::from_fn(|i| a[i] + c * b[i]);
            let k1 = f(t, &y);
            let k2 = f(t + h / 2.0, &add(&y, &k1, h / 2.0));
            let k3 = f(t + h / 2.0, &add(&y, &k2, h / 2.0));
            let k4 = f(t + h, &add(&y, &k3, h));
            y = std::array::from_fn(|i| {
                y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
        }
        State::from_array(y)
    }

    #[test]
    fn the_prediction_is_the_model_run_ahead_with_the_commands_in_flight() {
        let p = Params::paper();
        let (period, delay) = (1e-3, 2e-3);
        let (ua, ub) = ([4.0, -1.0], [-6.0, 2.0]);
        let m = State::from_array([0.01, 0.2, 1.5, -0.3, 0.1, 0.8]);
        for lag in [0.0, 5e-3] {
            let mut pr = Predictor::new(p, period, delay, lag, None);
            pr.sent(0.0, ua);
            pr.sent(period, ub);
            let t = 2.0 * period;
            let got = pr.predict(t, &m);
            assert_eq!(pr.horizon(), delay);
            // ua acts from 2 ms (sent at 0), ub from 3 ms; before: nothing.
            // Through the lag: u = c + (u0 − c)·e^(−(t − t0)/τ).
            let at_3ms = |i: usize| {
                if lag == 0.0 {
                    ua[i]
                } else {
                    ua[i] * (1.0 - (-period / lag).exp())
                }
            };
            // Each segment on its own: a step never straddles an arrival.
            let seg = |c: [f64; 2], u0: [f64; 2], t0: f64| {
                move |s: f64| -> [f64; 2] {
                    std::array::from_fn(|i| {
                        if lag == 0.0 {
                            c[i]
                        } else {
                            c[i] + (u0[i] - c[i]) * (-(s - t0) / lag).exp()
                        }
                    })
                }
            };
            let mid = fine(&p, &m, t, t + period, seg(ua, [0.0; 2], t));
            let at = [at_3ms(0), at_3ms(1)];
            let want = fine(&p, &mid, t + period, t + delay, seg(ub, at, t + period)).to_array();
            let got = got.to_array();
            for i in 0..6 {
                assert!(
                    (got[i] - want[i]).abs() < 1e-9,
                    "lag {lag}: component {i}: {} against {}",
                    got[i],
                    want[i]
                );
            }
        }
    }

    #[test]
    fn the_transition_jacobian_is_the_one_sample_transition_differentiated() {
        let p = Params::paper();
        let h = 1e-3;
        let rig = Rig {
            period: h,
            delay: 0.0,
            lag: 0.0,
            encoders: None,
        };
        let mut held = Sampler::new(rig);
        held.command(0.0, [3.0, -0.5], Law::NONE);
        held.apply_due(0.0);
        for s in [
            State::from_array([0.01, 0.2, 1.5, -0.3, 0.1, 0.8]),
            State::from_array([-0.2, 1.0, -1.2, 4.0, 2.5, -9.0]),
        ] {
            let j = transition_jacobian(&p, &held, 0.0, h, &s);
            let y = s.to_array();
            // Its definition: e^{Ah}, A the rate's Jacobian at s (central
            // differences of a step of the test's own), by a long series.
            let mut a = nalgebra::SMatrix::<f64, 6, 6>::zeros();
            for c in 0..6 {
                let d = 1e-5;
                let nudged = |sign: f64| {
                    let mut z = y;
                    z[c] += sign * d;
                    rate(&p, &held, 0.0, &State::from_array(z))
                };
                let (up, down) = (nudged(1.0), nudged(-1.0));
                for r in 0..6 {
                    a[(r, c)] = (up[r] - down[r]) / (2.0 * d);
                }
            }
            let (mut term, mut e) = (
                nalgebra::SMatrix::<f64, 6, 6>::identity(),
                nalgebra::SMatrix::<f64, 6, 6>::identity(),
            );
            for k in 1..=20 {
                term = term * a * h / k as f64;
                e += term;
            }
            // And what it stands for: the one-sample transition
            // differentiated (A frozen at s: within a thousandth).
            for c in 0..6 {
                let d = 1e-6;
                let step = |sign: f64| {
                    let mut z = y;
                    z[c] += sign * d;
                    propagate(&p, &mut held.clone(), 0.0, h, &State::from_array(z)).to_array()
                };
                let (up, down) = (step(1.0), step(-1.0));
                for r in 0..6 {
                    let exact = (up[r] - down[r]) / (2.0 * d);
                    let (got, series) = (j[(r, c)], e[(r, c)]);
                    assert!(
                        (got - series).abs() < 1e-6 * (1.0 + series.abs()),
                        "{s:?}: J[{r},{c}] {got} against e^(Ah) {series}"
                    );
                    assert!(
                        (got - exact).abs() < 2e-3 * (1.0 + exact.abs()),
                        "{s:?}: J[{r},{c}] {got} against the transition's {exact}"
                    );
                }
            }
        }
    }
}
