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

#[cfg(test)]
mod tests {
    use super::*;

    /// Draws are uniform on [0, 1) at full resolution (mean ½, variance
    /// 1/12, nearly all distinct), the same for a seed; signs are ±1 alike.
    #[test]
    fn draws_are_uniform_and_signs_even() {
        let n = 100_000;
        let mut u = Uniform::new(3);
        let v: Vec<f64> = (0..n).map(|_| u.draw()).collect();
        assert!(v.iter().all(|x| (0.0..1.0).contains(x)));
        let mean = v.iter().sum::<f64>() / n as f64;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 0.005, "{mean}");
        assert!((var - 1.0 / 12.0).abs() < 0.002, "{var}");
        let mut sorted = v.clone();
        sorted.sort_by(f64::total_cmp);
        sorted.dedup();
        assert!(sorted.len() > n - 10, "{} distinct", sorted.len());
        assert_eq!(Uniform::new(3).draw(), v[0]);
        let signs: Vec<f64> = (0..n).map(|_| u.sign()).collect();
        assert!(signs.iter().all(|s| s.abs() == 1.0));
        let sum: f64 = signs.iter().sum();
        assert!(sum.abs() < 0.02 * n as f64, "{sum}");
    }

    /// A seed's draws are ChaCha8's words as documented (the top 53 bits a
    /// draw, the lowest bit 1 a +1), so a seeded study repeats across
    /// versions as across targets.
    #[test]
    fn a_seeds_draws_are_its_chacha8_words() {
        let mut words = ChaCha8Rng::seed_from_u64(11);
        let mut u = Uniform::new(11);
        for _ in 0..100 {
            let w = words.next_u64();
            assert_eq!(u.draw(), (w >> 11) as f64 * 2f64.powi(-53));
            let w = words.next_u64();
            assert_eq!(u.sign(), if w & 1 == 1 { 1.0 } else { -1.0 });
        }
    }

    /// `mix` is SplitMix64's output: its first from seed 0 is the reference
    /// implementation's 0xe220a8397b1dcdaf; nearby inputs differ in about
    /// half their bits.
    #[test]
    fn mix_is_splitmix64() {
        assert_eq!(mix(0), 0xe220_a839_7b1d_cdaf);
        for z in 0..64u64 {
            let d = (mix(z) ^ mix(z + 1)).count_ones();
            assert!((16..=48).contains(&d), "{z}: {d} bits");
        }
    }
}
