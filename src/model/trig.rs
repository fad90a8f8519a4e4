//! Sines and cosines of a configuration, computed once per evaluation.
//!
//! All trigonometry in the core goes through the `libm` crate rather than the
//! platform's maths library, so a run is bit-identical natively and in wasm.

/// S1, C1, S2, C2, S12, C12 of the paper's nomenclature.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trig {
    /// S1 = sin θ1.
    pub s1: f64,
    /// C1 = cos θ1.
    pub c1: f64,
    /// S2 = sin θ2.
    pub s2: f64,
    /// C2 = cos θ2.
    pub c2: f64,
    /// S12 = sin(θ1 + θ2): link 2's absolute direction.
    pub s12: f64,
    /// C12 = cos(θ1 + θ2).
    pub c12: f64,
}

impl Trig {
    /// From θ1 and θ2 (relative); S12 and C12 by the addition formulas, which
    /// saves a third sin/cos pair and stays within a few ulp of the direct one.
    #[inline]
    pub fn new(th1: f64, th2: f64) -> Self {
        let (s1, c1) = libm::sincos(th1);
        let (s2, c2) = libm::sincos(th2);
        Self {
            s1,
            c1,
            s2,
            c2,
            s12: s1 * c2 + c1 * s2,
            c12: c1 * c2 - s1 * s2,
        }
    }
}

/// Wraps an angle into (−π, π].
#[inline]
pub fn wrap_pi(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    // std's floor: exact on every target, one instruction in wasm.
    let w = a - TAU * ((a + PI) / TAU).floor();
    if w <= -PI {
        w + TAU
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn addition_formulas_match_direct_evaluation() {
        for i in 0..200 {
            let a = -7.0 + 0.07 * i as f64;
            let b = 5.0 - 0.053 * i as f64;
            let t = Trig::new(a, b);
            assert!((t.s12 - libm::sin(a + b)).abs() < 1e-14);
            assert!((t.c12 - libm::cos(a + b)).abs() < 1e-14);
        }
    }

    #[test]
    fn wrap_pi_lands_in_range_and_preserves_angle() {
        for i in -100..100 {
            let a = 0.37 * i as f64;
            let w = wrap_pi(a);
            assert!(w > -std::f64::consts::PI && w <= std::f64::consts::PI);
            assert!((libm::sin(w) - libm::sin(a)).abs() < 1e-12);
            assert!((libm::cos(w) - libm::cos(a)).abs() < 1e-12);
        }
    }
}
