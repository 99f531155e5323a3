//! Per-step latency of the network: `cargo bench -p rrl-core --bench step`.
//!
//! `step/paper` is forward + learning at the paper's size (22 inputs × 250 features ×
//! 6 actions); `forward/paper` the forward pass alone (`Network::act`); `step/1k`,
//! `step/10k`, `step/100k` grow the field to show cost linear in the synapse count.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rrl_core::{Network, NetworkConfig};
use std::hint::black_box;

mod common;
use common::inputs;

/// A network warmed up for 500 steps, so that traces and weights are not trivial.
fn warmed(cfg: NetworkConfig, xs: &[Vec<f32>]) -> Network {
    let mut net = Network::new(cfg, 1).expect("valid config");
    for t in 0..500usize {
        let r = if t.is_multiple_of(7) { -1.0 } else { 0.8 };
        net.step(&xs[t % xs.len()], Some(r)).expect("finite");
    }
    net
}

fn bench_step(c: &mut Criterion, id: &str, cfg: NetworkConfig) {
    let xs = inputs(cfg.n_inputs);
    let mut net = warmed(cfg, &xs);
    let mut group = c.benchmark_group("step");
    group.throughput(Throughput::Elements(cfg.n_synapses_in() as u64));
    let mut t = 0usize;
    group.bench_function(BenchmarkId::from_parameter(id), |b| {
        b.iter(|| {
            t += 1;
            let r = if t.is_multiple_of(7) { -1.0 } else { 0.8 };
            black_box(
                net.step(black_box(&xs[t % 64]), Some(r))
                    .expect("finite")
                    .action,
            )
        })
    });
    group.finish();
}

fn paper(c: &mut Criterion) {
    bench_step(c, "paper", NetworkConfig::paper());
    let xs = inputs(22);
    let mut net = warmed(NetworkConfig::paper(), &xs);
    let mut t = 0usize;
    c.bench_function("forward/paper", |b| {
        b.iter(|| {
            t += 1;
            black_box(net.act(black_box(&xs[t % 64])).expect("finite").action)
        })
    });
}

/// Larger fields with the paper's parameters, except μ scaled by 250/n_features: B.5's
/// step is not normalised by the activity, and with μ = 0.01 the predictor diverges on
/// fields of 10k features (see DEVIATIONS.md). The cost per step does not depend on μ.
fn scaling(c: &mut Criterion) {
    for (id, n_feat) in [("1k", 1_000), ("10k", 10_000), ("100k", 100_000)] {
        let mut cfg = NetworkConfig::with_sizes(22, n_feat, 6);
        cfg.mu = 0.01 * 250.0 / n_feat as f32;
        bench_step(c, id, cfg);
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = paper, scaling
}
criterion_main!(benches);
