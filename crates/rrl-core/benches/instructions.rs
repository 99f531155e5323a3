//! A fixed loop of steps for instruction counting:
//! `valgrind --tool=callgrind target/release/deps/instructions-* 2000` minus the same
//! run with `0`, divided by 2,000, is the instructions per step (deterministic, unlike
//! wall-clock time on a shared machine). Or count the loop alone:
//! `valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*measured*' ...`.
//!
//! `RRL_REGIME` chooses the regime, as `step.rs` names them:
//! - `warm` (default): `step/paper-warm`'s network (500 steps on synthetic inputs) and inputs;
//! - `fresh`: `step/paper`'s, the recorded run replayed from a fresh network (at most
//!   2000 steps);
//! - `frozen`: `step/paper-frozen`'s, after `RRL_FROZEN_STEPS` (default 10^6) steps of
//!   the recording;
//! - `forward`: `forward/paper`'s, `Network::act` alone on the `warm` network.
//!
//! `RRL_STEP_FEATURES` changes the field size (μ scaled as in `step.rs`).

use rrl_core::{Network, NetworkConfig};
use std::hint::black_box;

mod common;
use common::{inputs, recorded};

/// The counted loop: `steps` steps of `inputs` and `rewards`, from `t0` on.
#[inline(never)]
fn measured(
    net: &mut Network,
    xs: &[Vec<f32>],
    rewards: &dyn Fn(usize) -> Option<f32>,
    t0: usize,
    steps: usize,
) -> usize {
    let mut sum = 0usize;
    for t in t0..t0 + steps {
        sum += net
            .step(black_box(&xs[t % xs.len()]), rewards(t))
            .expect("finite")
            .action;
    }
    sum
}

/// The counted loop of the `forward` regime: `steps` calls of `act`.
#[inline(never)]
fn measured_act(net: &mut Network, xs: &[Vec<f32>], steps: usize) -> usize {
    let mut sum = 0usize;
    for t in 0..steps {
        sum += net
            .act(black_box(&xs[t % xs.len()]))
            .expect("finite")
            .action;
    }
    sum
}

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(2_000);
    let mut cfg = NetworkConfig::paper();
    if let Some(n) = std::env::var("RRL_STEP_FEATURES")
        .ok()
        .and_then(|s| s.parse::<usize>().ok())
    {
        cfg = NetworkConfig::with_sizes(22, n, 6);
        cfg.mu = 0.01 * 250.0 / n as f32;
    }
    let regime = std::env::var("RRL_REGIME").unwrap_or_else(|_| "warm".into());
    let sum = match regime.as_str() {
        "warm" | "forward" => {
            let xs = inputs(cfg.n_inputs);
            let mut net = Network::new(cfg, 1).expect("valid config");
            let synthetic = |t: usize| Some(if t.is_multiple_of(7) { -1.0 } else { 0.8 });
            for t in 0..500usize {
                net.step(&xs[t % xs.len()], synthetic(t)).expect("finite");
            }
            match regime.as_str() {
                "forward" => measured_act(&mut net, &xs[..64], steps),
                _ => measured(&mut net, &xs[..64], &synthetic, 1, steps),
            }
        }
        "fresh" | "frozen" => {
            let rec = recorded();
            let mut net = Network::new(cfg, 0).expect("valid config");
            let n = rec.rewards.len();
            let r = |t: usize| rec.rewards[t % n].or(Some(0.8));
            let warm = if regime == "fresh" {
                assert!(steps <= n, "the fresh regime is at most {n} steps");
                0
            } else {
                std::env::var("RRL_FROZEN_STEPS")
                    .ok()
                    .and_then(|s| s.parse().ok())
                    .unwrap_or(1_000_000)
            };
            let first = |t: usize| if t == 0 { None } else { r(t) };
            for t in 0..warm {
                net.step(&rec.inputs[t % n], first(t)).expect("finite");
            }
            measured(&mut net, &rec.inputs, &first, warm, steps)
        }
        other => panic!("RRL_REGIME={other}: expected warm, fresh, frozen or forward"),
    };
    println!("{regime}: {steps} steps, action sum {sum}");
}
