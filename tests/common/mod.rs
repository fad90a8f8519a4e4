//! Helpers shared by the integration tests (native and wasm).
#![allow(dead_code)]

#[cfg(not(target_arch = "wasm32"))]
pub mod cli;

use dipc::control::{Controller, Mode, ModeId, Output, SwingUp};
use dipc::model::{Params, State, Terms};
use dipc::sim::Sample;

/// SplitMix64: a tiny deterministic generator, so every run and every target
/// tests the same "random" states.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

/// An oracle brake, written here independently of the controllers in
/// `dipc::control`: imposes ẍ = 0 and θ̈1 = −k3 θ̇1 by solving the first
/// two rows of q̈ = A⁻¹U + h (eq. 27) for (u1, u2) with Cramer's rule.
/// Simulated, it measures what stopping link 1 does, with no formula of
/// the impulse model in between.
pub struct HardBrake {
    pub params: Params,
    pub k3: f64,
}

impl Controller for HardBrake {
    fn output(&self, _t: f64, s: &State) -> Output {
        let t = Terms::new(&self.params, s);
        let m = t.ainv;
        let r0 = -t.h[0];
        let r1 = -self.k3 * s.th1d - t.h[1];
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        Output {
            u: [
                (r0 * m[1][1] - m[0][1] * r1) / det,
                (m[0][0] * r1 - m[1][0] * r0) / det,
            ],
            law: SwingUp::CASE2,
        }
    }

    fn mode(&self) -> ModeId {
        Mode::Brake.id()
    }
}

/// The state after braking link 1 from `s0` on plant `p` with the oracle
/// [`HardBrake`] for 40/k3 s (link 1 then rests to e⁻⁴⁰), at a tight
/// tolerance.
pub fn hard_stop(p: &Params, s0: &State, k3: f64) -> State {
    use dipc::sim::Simulation;
    use dipc::solver::Options;
    let opts = Options {
        rtol: 1e-11,
        atol: 1e-12,
        ..Options::default()
    };
    let mut sim = Simulation::new(*p, HardBrake { params: *p, k3 }, *s0, opts).unwrap();
    sim.run_until(40.0 / k3, |_, _| {}).unwrap();
    *sim.state()
}

/// Largest |x| the linearised closed loop can reach from the catch state
/// `s`: V = eᵀPe never rises under LQR, and the largest x on the ellipsoid
/// eᵀPe ≤ V is √(V·(P⁻¹)₀₀).
pub fn lyapunov_travel_bound(c: &SwingUp, s: &State) -> f64 {
    let e = nalgebra::SVector::<f64, 6>::from(s.upright_error());
    let p = c.lqr().p;
    let v = (e.transpose() * p * e)[0];
    (v * p.try_inverse().unwrap()[(0, 0)]).sqrt()
}

/// Checks every LQR stretch of `rows` (after each catch) against
/// [`lyapunov_travel_bound`] at its catch, with 20 % for the nonlinearity;
/// returns the number of catches.
pub fn assert_lqr_travel_bounded(name: &str, c: &SwingUp, rows: &[Sample]) -> usize {
    let mut bound: Option<f64> = None;
    let mut catches = 0;
    for s in rows {
        if s.mode == Mode::Lqr.id() {
            let b = *bound.get_or_insert_with(|| {
                catches += 1;
                lyapunov_travel_bound(c, &s.state)
            });
            assert!(
                s.state.x.abs() <= 1.2 * b,
                "{name}: t = {}: |x| = {} beyond the LQR bound {b}",
                s.t,
                s.state.x.abs()
            );
        } else {
            bound = None;
        }
    }
    catches
}
