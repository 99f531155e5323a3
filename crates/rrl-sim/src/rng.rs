//! The world's seeded generator and the draws it makes (uniform, Gaussian).

use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// The generator every world owns; cloned into snapshots.
pub type SimRng = Xoshiro256PlusPlus;

/// A generator seeded from a `u64` (SplitMix64 expansion).
pub(crate) fn seeded(seed: u64) -> SimRng {
    SimRng::seed_from_u64(seed)
}

/// Uniform in `[0, 1)`, 24 bits of resolution.
pub(crate) fn uniform(rng: &mut SimRng) -> f32 {
    (rng.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// Uniform in `[lo, hi]`.
pub(crate) fn uniform_in(rng: &mut SimRng, lo: f32, hi: f32) -> f32 {
    lo + (hi - lo) * uniform(rng)
}

/// Uniform index in `0..n` (`n > 0`), by multiply-shift.
pub(crate) fn index(rng: &mut SimRng, n: usize) -> usize {
    ((u64::from(rng.next_u32()) * n as u64) >> 32) as usize
}

/// Standard normal draw by Box–Muller (libm, so bit-identical across platforms).
pub(crate) fn gaussian(rng: &mut SimRng) -> f32 {
    let u1 = 1.0 - uniform(rng); // in (0, 1]
    let u2 = uniform(rng);
    libm::sqrtf(-2.0 * libm::logf(u1)) * libm::cosf(core::f32::consts::TAU * u2)
}
