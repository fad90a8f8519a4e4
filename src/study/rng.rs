//! The studies' seeded randomness: one generator and one way to draw, so a
//! seed gives the same draws on every target.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Uniform draws in [0, 1) from a 64-bit seed (ChaCha8; 53 bits a draw).
#[derive(Clone, Debug)]
pub struct Uniform(ChaCha8Rng);

impl Uniform {
    /// The generator seeded with `seed`.
    pub fn new(seed: u64) -> Uniform {
        Uniform(ChaCha8Rng::seed_from_u64(seed))
    }

    /// The next draw in [0, 1).
    pub fn draw(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// −1 or +1, from one draw's lowest bit.
    pub fn sign(&mut self) -> f64 {
        if self.0.next_u64() & 1 == 0 {
            -1.0
        } else {
            1.0
        }
    }
}

/// A 64-bit mix (SplitMix64's finaliser): nearby inputs give unrelated
/// seeds, identically on every target.
pub fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}
