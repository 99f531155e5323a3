//! What the benches share: the same inputs for every timing.

use rrl_core::NoiseRng;

/// 64 input vectors shaped like MODEL.md §2's coding: bumpers 0/1, Gaussian units in (0, 1].
pub fn inputs(n_in: usize) -> Vec<Vec<f32>> {
    let mut rng = NoiseRng::seed_from_u64(42);
    (0..64)
        .map(|_| {
            (0..n_in)
                .map(|i| {
                    if i < 2 {
                        f32::from(u8::from(rng.bernoulli(0.1)))
                    } else {
                        rng.unit()
                    }
                })
                .collect()
        })
        .collect()
}
