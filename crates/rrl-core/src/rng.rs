//! The network's seeded, portable noise source (xoshiro256++).
//!
//! The same seed gives the same sequence on every platform, with and without `std`.
//! Each 64-bit draw yields two 24-bit uniforms (upper and lower halves), which
//! halves the generator's cost on the step's hot path.

use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::{Rng, SeedableRng};

/// 2^-24: the spacing of the 24-bit uniforms.
const INV_2_24: f32 = 1.0 / 16_777_216.0;

/// A seeded xoshiro256++ generator with a one-value buffer for the split draws.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NoiseRng {
    inner: Xoshiro256PlusPlus,
    /// The lower 32 bits of the last 64-bit draw, if not yet used.
    spare: Option<u32>,
}

impl NoiseRng {
    /// A generator seeded from a `u64` (through SplitMix64, as `rand_core` defines).
    pub fn seed_from_u64(seed: u64) -> Self {
        Self {
            inner: Xoshiro256PlusPlus::seed_from_u64(seed),
            spare: None,
        }
    }

    /// The full generator state: 32 bytes of xoshiro state and the pending half-draw.
    pub fn to_state(&self) -> ([u8; 32], Option<u32>) {
        (self.inner.state(), self.spare)
    }

    /// Restore a generator from [`NoiseRng::to_state`].
    pub fn from_state(bytes: [u8; 32], spare: Option<u32>) -> Self {
        Self {
            inner: Xoshiro256PlusPlus::from_seed(bytes),
            spare,
        }
    }

    /// 32 random bits: the upper half of a fresh draw, or the buffered lower half.
    #[inline]
    fn next_u32(&mut self) -> u32 {
        match self.spare.take() {
            Some(low) => low,
            None => {
                let x = self.inner.next_u64();
                self.spare = Some(x as u32);
                (x >> 32) as u32
            }
        }
    }

    /// A uniform in [0, 1) with 24 bits of resolution.
    #[inline]
    pub fn unit(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * INV_2_24
    }

    /// A uniform in [-gain, +gain): the noise of eq. 1 and eq. 4.
    #[inline]
    pub fn symmetric(&mut self, gain: f32) -> f32 {
        gain * (2.0 * self.unit() - 1.0)
    }

    /// `out_j += symmetric(gain)` for each j in order: the same draws and sums as
    /// calling [`NoiseRng::symmetric`] once per entry. The 32-bit draws go to `bits`
    /// (scratch, at least `out.len()` long) first, so the conversion vectorises.
    #[inline(always)]
    pub(crate) fn add_symmetric(&mut self, gain: f32, out: &mut [f32], bits: &mut [u32]) {
        let bits = &mut bits[..out.len()];
        let start = match (self.spare, bits.first_mut()) {
            (Some(low), Some(first)) => {
                *first = low;
                self.spare = None;
                1
            }
            _ => 0,
        };
        let (pairs, last) = bits[start..].as_chunks_mut::<2>();
        for pair in pairs {
            // [x >> 32, x as u32] (the order `next_u32` would give them), written from
            // the halves of one rotated word, which LLVM stores as one 64-bit store.
            let x = self.inner.next_u64().rotate_left(32);
            *pair = [x as u32, (x >> 32) as u32];
        }
        if let [b] = last {
            *b = self.next_u32();
        }
        for (o, &b) in out.iter_mut().zip(bits.iter()) {
            *o += gain * (2.0 * ((b >> 8) as f32 * INV_2_24) - 1.0);
        }
    }

    /// `true` with probability `p` (for `p` in [0, 1]; `p = 1` is always `true`).
    #[inline]
    pub fn bernoulli(&mut self, p: f32) -> bool {
        self.unit() < p
    }

    /// A uniform index in `0..n` (`n > 0`), by Lemire's multiply-shift.
    #[inline]
    pub fn index(&mut self, n: usize) -> usize {
        ((u64::from(self.next_u32()) * n as u64) >> 32) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_sequence_and_state_round_trips() {
        let mut a = NoiseRng::seed_from_u64(7);
        let mut b = NoiseRng::seed_from_u64(7);
        for _ in 0..5 {
            assert_eq!(a.unit().to_bits(), b.unit().to_bits());
        }
        let (bytes, spare) = a.to_state();
        let mut c = NoiseRng::from_state(bytes, spare);
        for _ in 0..9 {
            assert_eq!(a.unit().to_bits(), c.unit().to_bits());
        }
    }

    #[test]
    fn batched_noise_is_the_same_draws() {
        for (n, skip) in [(0, 0), (1, 0), (5, 1), (6, 0), (250, 1), (251, 0)] {
            let mut a = NoiseRng::seed_from_u64(3);
            for _ in 0..skip {
                a.unit();
            }
            let mut b = a.clone();
            let mut x = alloc::vec![0.5f32; n];
            let mut y = x.clone();
            for v in x.iter_mut() {
                *v += a.symmetric(0.05);
            }
            b.add_symmetric(0.05, &mut y, &mut alloc::vec![0; n]);
            assert_eq!(x, y);
            assert_eq!(a, b);
        }
    }

    #[test]
    fn ranges_hold() {
        let mut r = NoiseRng::seed_from_u64(1);
        for _ in 0..10_000 {
            let u = r.unit();
            assert!((0.0..1.0).contains(&u));
            let s = r.symmetric(0.15);
            assert!((-0.15..0.15).contains(&s));
            assert!(r.index(7) < 7);
        }
        assert!(r.bernoulli(1.0));
        assert!(!r.bernoulli(0.0));
    }
}
