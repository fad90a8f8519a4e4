//! The controller's part of a sampled loop: what a rig's firmware runs at
//! each sample, between reading its sensors and sending its commands. The
//! simulation calls it with what its modelled sensors read
//! ([`super::Realistic`]); the C ABI (`src/ffi`) calls the same code with a
//! rig's readings, so a scenario scored here sends the same commands there,
//! to the last bit.
//!
//! At a sample: velocities from the encoders' filtered backward difference
//! (or the rates the sensors read), the observer's estimate, the state
//! predicted to the instant the command acts, the method's update and law,
//! the command shaped against the believed lag and held within the
//! actuators' limits. It sees nothing of the plant: no true state, no
//! noise, no perturbation.

use super::estimate::Estimator;
use super::predict::Predictor;
use super::{Controller, Law, ModeId, Realism, RealismError, Supervisor};
use crate::model::{Params, State};

/// What the sensors read at one sample: positions (m, rad, rad), and the
/// rates (m/s, rad/s, rad/s) where they read rates (no encoders).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensed {
    /// x, θ1, θ2.
    pub positions: [f64; 3],
    /// ẋ, θ̇1, θ̇2; `None` with encoders (the controller differences the
    /// positions itself).
    pub rates: Option<[f64; 3]>,
}

/// One sample's commands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Commands {
    /// What the law asks for, shaped, before the limits (the simulation's
    /// actuator adds its noise to this, then saturates).
    pub demand: [f64; 2],
    /// What is sent: the demand within the actuators' limits.
    pub sent: [f64; 2],
    /// The law that produced them.
    pub law: Law,
}

/// The encoders' velocity estimate: a first-order low-pass of the backward
/// difference of the positions, over the sample period.
#[derive(Clone, Debug)]
struct VelocityFilter {
    /// The low-pass's step response over one period, 1 − e^(−2π f T).
    beta: f64,
    period: f64,
    /// The last positions and velocity estimate, after the first sample.
    last: Option<([f64; 3], [f64; 3])>,
}

impl VelocityFilter {
    fn new(cutoff: f64, period: f64) -> Self {
        Self {
            beta: 1.0 - libm::exp(-std::f64::consts::TAU * cutoff * period),
            period,
            last: None,
        }
    }

    /// The velocities at these positions (zero at the first sample).
    fn update(&mut self, q: [f64; 3]) -> [f64; 3] {
        let v = match self.last {
            None => [0.0; 3],
            Some((q0, v0)) => {
                std::array::from_fn(|i| v0[i] + self.beta * ((q[i] - q0[i]) / self.period - v0[i]))
            }
        };
        self.last = Some((q, v));
        v
    }
}

/// The running state of a sampled controller's own part (the method is
/// passed in: the simulation and the ABI hold it in their own ways).
#[derive(Clone, Debug)]
pub struct RigLoop {
    period: f64,
    /// With encoders: velocities from the positions.
    filter: Option<VelocityFilter>,
    /// The state at the instant the command acts (`predict_delay`, `predict_lag`).
    predictor: Option<Predictor>,
    /// The model-based observer (`estimator`).
    estimator: Option<Estimator>,
    limits: [Option<f64>; 2],
    /// The method has seen its first sample.
    started: bool,
}

impl RigLoop {
    /// The loop `realism` describes around `inner` (redesigned for the rig
    /// first, if a rig-ready row asks); `None` if the controller is not
    /// sampled. Fails on a knob that is not valid or a design that fails.
    pub fn configure<C: Controller>(
        inner: &mut C,
        realism: &Realism,
    ) -> Result<Option<Self>, RealismError> {
        realism.validate()?;
        if let Some(d) = realism.rig_design() {
            inner.design_for(&d).map_err(RealismError::Design)?;
        }
        let Some(rig) = realism.rig() else {
            return Ok(None);
        };
        let model: Option<Params> = inner.model();
        let (delay, lag) = (
            realism.predict_delay.unwrap_or(0.0),
            realism.predict_lag.unwrap_or(0.0),
        );
        let predictor = match model {
            Some(p) if realism.predict_delay.is_some() || realism.predict_lag.is_some() => Some(
                Predictor::new(p, rig.period, delay, lag, realism.invert_lag),
            ),
            _ => None,
        };
        let estimator = match (model, realism.estimator) {
            (Some(p), Some(sigma)) => {
                let res = rig.encoders.map_or([0.0; 3], |e| e.resolution());
                let e =
                    Estimator::new(p, rig.period, res, delay, lag, sigma, realism.ekf.is_some());
                Some(e.ok_or(RealismError::Design(super::LqrError::NoConvergence))?)
            }
            _ => None,
        };
        Ok(Some(Self {
            period: rig.period,
            filter: rig
                .encoders
                .map(|e| VelocityFilter::new(e.cutoff, rig.period)),
            predictor,
            estimator,
            limits: [realism.u1_max, realism.u2_max],
            started: false,
        }))
    }

    /// The sample period (s).
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Whether a sample reads rates: without encoders it reads the whole
    /// state; with them, positions only.
    pub fn reads_rates(&self) -> bool {
        self.filter.is_none()
    }

    /// The observer, with `estimator` on.
    pub fn estimator(&self) -> Option<&Estimator> {
        self.estimator.as_ref()
    }

    /// The sample at `t` (s): `inner` reads what the sensors `sensed` and
    /// may switch mode; the commands to send. The first sample starts it.
    pub fn step<C: Controller>(&mut self, inner: &mut C, t: f64, sensed: &Sensed) -> Commands {
        let q = sensed.positions;
        let v = match (&mut self.filter, sensed.rates) {
            (Some(f), _) => f.update(q),
            (None, Some(r)) => r,
            (None, None) => [0.0; 3],
        };
        let mut m = State::from_array([q[0], v[0], q[1], v[1], q[2], v[2]]);
        if let Some(e) = &mut self.estimator {
            m = e.update(t, q);
        }
        // With a predictor the law runs on the state, and at the time, its
        // command will act.
        let mut at = t;
        if let Some(p) = &mut self.predictor {
            m = p.predict(t, &m);
            at = t + p.horizon();
        }
        if !std::mem::replace(&mut self.started, true) {
            inner.start(at, &m);
        }
        inner.update(at, &m);
        let mut law = inner.output(at, &m);
        if let Some(p) = &self.predictor {
            law.u = p.shape(t, law.u);
        }
        let sent =
            std::array::from_fn(|i| self.limits[i].map_or(law.u[i], |l| law.u[i].clamp(-l, l)));
        if let Some(p) = &mut self.predictor {
            p.sent(t, sent);
        }
        if let Some(e) = &mut self.estimator {
            e.sent(t, sent);
        }
        Commands {
            demand: law.u,
            sent,
            law: law.law,
        }
    }
}

/// A sampled controller on its own, as a rig runs it (the C ABI's): the
/// method behind its supervisor, and the loop around it.
#[derive(Clone, Debug)]
pub struct Firmware {
    /// The method and its hand watch.
    pub inner: Supervisor,
    part: RigLoop,
}

impl Firmware {
    /// The loop `realism` describes around `inner`, ready for real time
    /// (nothing allocated by a step). `None` if the realism samples nothing.
    pub fn new(mut inner: Supervisor, realism: &Realism) -> Result<Option<Self>, RealismError> {
        let Some(part) = RigLoop::configure(&mut inner, realism)? else {
            return Ok(None);
        };
        inner.realtime();
        Ok(Some(Self { inner, part }))
    }

    /// The loop's own part (period, what it reads).
    pub fn part(&self) -> &RigLoop {
        &self.part
    }

    /// One sample ([`RigLoop::step`]).
    pub fn step(&mut self, t: f64, sensed: &Sensed) -> Commands {
        self.part.step(&mut self.inner, t, sensed)
    }

    /// The mode now.
    pub fn mode(&self) -> ModeId {
        self.inner.mode()
    }

    /// Why ([`Supervisor::reason`]).
    pub fn reason(&self) -> &'static str {
        self.inner.reason()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_velocity_filter_passes_a_difference_and_starts_at_zero() {
        // A filter far above the sample rate passes the difference itself.
        let mut f = VelocityFilter::new(1e6, 0.01);
        assert_eq!(f.update([0.1, 1.0, -2.0]), [0.0; 3], "no difference yet");
        let v = f.update([0.101, 1.01, -2.0]);
        for (got, want) in v.iter().zip([0.1, 1.0, 0.0]) {
            assert!((got - want).abs() < 1e-9, "{v:?}");
        }
        // At 200 Hz and 1 kHz a step of rate is reached by 1 − e^(−2π·0.2)
        // in one sample.
        let mut f = VelocityFilter::new(200.0, 1e-3);
        f.update([0.0; 3]);
        let v = f.update([1e-3, 0.0, 0.0])[0];
        let beta = 1.0 - (-std::f64::consts::TAU * 0.2f64).exp();
        assert!((v - beta).abs() < 1e-12, "{v} against {beta}");
        // Then v ← v + β((q − q_prev)/T − v): towards the new difference.
        let v2 = f.update([1.5e-3, 0.0, 0.0])[0];
        let want = beta + beta * (0.5 - beta);
        assert!((v2 - want).abs() < 1e-12, "{v2} against {want}");
    }

    /// A method that asks for [40 N, −3 N·m] and keeps what it was shown.
    #[derive(Default)]
    struct Spy {
        starts: Vec<(f64, State)>,
        updates: Vec<(f64, State)>,
    }

    impl Controller for Spy {
        fn output(&self, _t: f64, _s: &State) -> super::super::Output {
            super::super::Output {
                u: [40.0, -3.0],
                law: Law::CONSTANT,
            }
        }
        fn start(&mut self, t: f64, s: &State) {
            self.starts.push((t, *s));
        }
        fn update(&mut self, t: f64, s: &State) -> bool {
            self.updates.push((t, *s));
            false
        }
        fn mode(&self) -> ModeId {
            ModeId::CONSTANT
        }
        fn model(&self) -> Option<Params> {
            Some(Params::paper())
        }
    }

    fn sensed(k: usize) -> Sensed {
        let x = 1e-3 * k as f64;
        Sensed {
            positions: [x, 1.5 + x, -x],
            rates: Some([0.1, 0.2, -0.3]),
        }
    }

    #[test]
    fn a_sample_runs_the_method_on_the_reading_at_its_instant_within_the_limits() {
        let realism = Realism {
            control_rate: Some(1000.0),
            u1_max: Some(25.0),
            ..Realism::default()
        };
        let mut spy = Spy::default();
        let mut part = RigLoop::configure(&mut spy, &realism).unwrap().unwrap();
        assert_eq!(part.period(), 1e-3);
        assert!(part.reads_rates() && part.estimator().is_none());
        for k in 0..3 {
            let c = part.step(&mut spy, k as f64 * 1e-3, &sensed(k));
            assert_eq!(c.demand, [40.0, -3.0]);
            assert_eq!(c.sent, [25.0, -3.0], "within ±25 N");
        }
        assert_eq!(spy.starts.len(), 1, "started once, at the first sample");
        assert_eq!(spy.starts[0].0, 0.0);
        for (k, (t, s)) in spy.updates.iter().enumerate() {
            let r = sensed(k);
            assert_eq!(*t, k as f64 * 1e-3);
            let want = [
                r.positions[0],
                0.1,
                r.positions[1],
                0.2,
                r.positions[2],
                -0.3,
            ];
            assert_eq!(s.to_array(), want, "the reading itself");
        }
        // Not sampled: no loop.
        assert!(RigLoop::configure(&mut Spy::default(), &Realism::default())
            .unwrap()
            .is_none());
    }

    #[test]
    fn with_a_predictor_the_method_runs_at_the_instant_its_command_acts() {
        let realism = Realism {
            control_rate: Some(1000.0),
            predict_delay: Some(2e-3),
            delay: Some(2e-3),
            ..Realism::default()
        };
        let mut spy = Spy::default();
        let mut part = RigLoop::configure(&mut spy, &realism).unwrap().unwrap();
        let mut own = Predictor::new(Params::paper(), 1e-3, 2e-3, 0.0, None);
        for k in 0..4 {
            let t = k as f64 * 1e-3;
            let r = sensed(k);
            let m = State::from_array([
                r.positions[0],
                0.1,
                r.positions[1],
                0.2,
                r.positions[2],
                -0.3,
            ]);
            let want = own.predict(t, &m);
            part.step(&mut spy, t, &r);
            own.sent(t, [40.0, -3.0]);
            let (at, s) = spy.updates[k];
            assert_eq!(at, t + 2e-3, "sample {k}");
            assert_eq!(
                s, want,
                "sample {k}: the state predicted with the commands in flight"
            );
            if k >= 2 {
                assert_ne!(s, m, "the commands sent are in flight");
            }
        }
    }

    #[test]
    fn with_encoders_and_an_observer_the_method_runs_on_the_estimate() {
        let realism = Realism {
            control_rate: Some(1000.0),
            enc_counts: Some(4096.0),
            enc_cart: Some(1e-5),
            estimator: Some(30.0),
            ..Realism::default()
        };
        let mut spy = Spy::default();
        let mut part = RigLoop::configure(&mut spy, &realism).unwrap().unwrap();
        assert!(!part.reads_rates());
        let mut own = Estimator::new(
            Params::paper(),
            1e-3,
            [
                1e-5,
                std::f64::consts::TAU / 4096.0,
                std::f64::consts::TAU / 4096.0,
            ],
            0.0,
            0.0,
            30.0,
            false,
        )
        .unwrap();
        for k in 0..4 {
            let t = k as f64 * 1e-3;
            let q = sensed(k).positions;
            let want = own.update(t, q);
            part.step(
                &mut spy,
                t,
                &Sensed {
                    positions: q,
                    rates: None,
                },
            );
            own.sent(t, [40.0, -3.0]);
            assert_eq!(spy.updates[k].1, want, "sample {k}");
        }
        assert_eq!(
            part.estimator().map(|e| e.estimate().unwrap().1),
            Some(spy.updates[3].1)
        );
    }
}
