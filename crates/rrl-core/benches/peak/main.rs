//! What the passes over W, e, W' and e' cost at this core's peak: `cargo bench -p rrl-core
//! --bench peak` (x86_64; prints a Markdown table).
//!
//! The step's passes over the synapses (eq. 1, 12, 14 and 24 over W and e; eq. 4, 13, 15
//! and 25 over W' and e') do a fixed list of vector operations per lane, pinned by
//! MODEL.md §1.2 (no fused multiply-add, no reordered sum, the flushes of
//! DEVIATIONS.md). This bench runs that list alone, fused into one loop per pass over
//! arrays held in L1, with nothing else of the step around it: no per-block loads of G,
//! 1/s or the rates (broadcast constants here), no block bookkeeping, no other pass
//! competing for the core. The times it prints are therefore floors for those passes
//! on this core, not a second implementation: the values it computes are not the
//! rule's (their bits are not checked), only their operations are.
//!
//! - `packed AVX2`: the 24 operations of one 8-lane half-row of `packed_avx2`
//!   (`net_input_half` with the pending eq. 12 and eq. 14, its 3-register lookup, then
//!   `learn_half` without the cut-off), over the half-rows of the paper's mask (seed 0);
//!   `packed SSE2` the same at 4 lanes, each lane's input a scalar load (SSE2 has no
//!   variable permute), a layout the portable kernel does not have.
//! - `dense`: the 16 operations of one vector of `dense` (eq. 12 and eq. 1; eq. 14,
//!   eq. 24 and the column sum), 8 lanes (AVX2) or 4 (SSE2, the portable kernel),
//!   over 22 × 256 pairs (W and e) or 256 × 6 (W' and e', two more operations for the
//!   votes of eq. 4).
//! - The clock, from a chain of dependent one-cycle integer adds, before and after; and
//!   the latency of an f32 add, what each term of an ordered sum (B.7, eq. 4) costs.
//!
//! BENCHMARKS.md ("What the ratios to numpy ask of this core") compares these floors
//! with the time per step that a given speed-up over `benches/numpy_step.py` leaves.
#![cfg_attr(not(target_arch = "x86_64"), allow(dead_code, unused_imports))]

use rrl_core::{Network, NetworkConfig};
use std::hint::black_box;
use std::time::Instant;

/// The paper's network at `n_feat` features (μ scaled as in `step.rs`).
fn sized(n_feat: usize) -> NetworkConfig {
    let mut cfg = NetworkConfig::with_sizes(22, n_feat, 6);
    cfg.mu = 0.01 * 250.0 / n_feat as f32;
    cfg
}

/// Half-rows of 8 lanes the packed layout of `cfg`'s mask takes (seed 0): features sorted
/// by fan-in, blocks of 16, each as many rows as its largest fan-in (`packed`'s layout).
fn half_rows(cfg: NetworkConfig) -> usize {
    let net = Network::new(cfg, 0).expect("valid config");
    let (n_in, n_feat) = (cfg.n_inputs, cfg.n_features);
    let mask = &net.state().mask_in;
    let mut fan: Vec<usize> = (0..n_feat)
        .map(|j| (0..n_in).filter(|&i| mask[i * n_feat + j]).count())
        .collect();
    fan.sort_unstable_by(|a, b| b.cmp(a));
    2 * fan.chunks(16).map(|b| b[0]).sum::<usize>()
}

/// The fastest of `rounds` timings of `f`, each the mean over `reps` calls, in µs.
fn fastest(rounds: usize, reps: usize, mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..rounds {
        let t0 = Instant::now();
        for _ in 0..reps {
            f();
        }
        best = best.min(t0.elapsed().as_secs_f64() * 1e6 / reps as f64);
    }
    black_box(best)
}

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod x86;

fn main() {
    #[cfg(target_arch = "x86_64")]
    x86::report();
    #[cfg(not(target_arch = "x86_64"))]
    println!("peak: x86_64 only (the passes it models are the x86 kernels)");
}
