//! A fixed loop of `step/paper` for instruction counting:
//! `valgrind --tool=callgrind target/release/deps/instructions-* 5000` minus the same
//! run with `0`, divided by 5,000, is the instructions per step (deterministic, unlike
//! wall-clock time on a shared machine). The network and inputs are `step.rs`'s.
//! `RRL_STEP_FEATURES` changes the field size (μ scaled as in `step.rs`).

use rrl_core::{Network, NetworkConfig};
use std::hint::black_box;

mod common;
use common::inputs;

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5_000);
    let mut cfg = NetworkConfig::paper();
    if let Some(n) = std::env::var("RRL_STEP_FEATURES")
        .ok()
        .and_then(|s| s.parse::<usize>().ok())
    {
        cfg = NetworkConfig::with_sizes(22, n, 6);
        cfg.mu = 0.01 * 250.0 / n as f32;
    }
    let xs = inputs(cfg.n_inputs);
    let mut net = Network::new(cfg, 1).expect("valid config");
    for t in 0..500usize {
        let r = if t.is_multiple_of(7) { -1.0 } else { 0.8 };
        net.step(&xs[t % xs.len()], Some(r)).expect("finite");
    }
    let mut sum = 0usize;
    for t in 1..=steps {
        let r = if t.is_multiple_of(7) { -1.0 } else { 0.8 };
        sum += net
            .step(black_box(&xs[t % 64]), Some(r))
            .expect("finite")
            .action;
    }
    println!("{steps} steps, action sum {sum}");
}
