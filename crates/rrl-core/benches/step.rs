//! Per-step latency of the network: `cargo bench -p rrl-core --bench step`.
//!
//! Two regimes, on the inputs and rewards of a recorded closed-loop run (the paper's
//! collision experiment, `data/`, made by `benches/record_step_fixture.py`):
//!
//! - `step/paper`: forward + learning at the paper's size (22 inputs × 250 features ×
//!   6 actions), the mean over the first 2000 steps of fresh networks, the length of
//!   the paper's runs (an iteration is one step; whole 2000-step runs are timed, each
//!   from a network made outside the timing); `step/1k` the same with 1,000 features.
//! - `step/paper-frozen`, `step/1k-frozen`: after 10^6 steps (the recording replayed
//!   over and over), when most features have frozen, M is at its floor and eq. 24-25's
//!   cut-off path runs in nearly every block.
//!
//! `step/paper-warm`, `forward/paper` (the forward pass alone, `Network::act`),
//! `step/10k`, `step/100k`: a network warmed up for 500 steps on synthetic inputs
//! (what `step/paper` measured before 2026-12-20), the larger fields showing cost
//! linear in the synapse count.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rrl_core::{Network, NetworkConfig};
use std::hint::black_box;
use std::time::{Duration, Instant};

mod common;
use common::{Recorded, inputs, recorded};

/// Steps of one recorded run.
const RUN: usize = 2000;

/// The paper's network at `n_feat` features (μ scaled as in [`scaling`]).
fn sized(n_feat: usize) -> NetworkConfig {
    if n_feat == 250 {
        return NetworkConfig::paper();
    }
    let mut cfg = NetworkConfig::with_sizes(22, n_feat, 6);
    cfg.mu = 0.01 * 250.0 / n_feat as f32;
    cfg
}

/// `step/<id>`: the mean step over whole 2000-step runs of fresh networks.
fn bench_fresh(c: &mut Criterion, id: &str, cfg: NetworkConfig, rec: &Recorded) {
    let mut group = c.benchmark_group("step");
    group.throughput(Throughput::Elements(cfg.n_synapses_in() as u64));
    group.bench_function(BenchmarkId::from_parameter(id), |b| {
        b.iter_custom(|iters| {
            let runs = (iters as usize).div_ceil(RUN);
            let mut total = Duration::ZERO;
            for _ in 0..runs {
                let mut net = Network::new(cfg, 0).expect("valid config");
                let t0 = Instant::now();
                for (x, &r) in rec.inputs.iter().zip(&rec.rewards) {
                    black_box(net.step(black_box(x), r).expect("finite").action);
                }
                total += t0.elapsed();
            }
            total.mul_f64(iters as f64 / (runs * RUN) as f64)
        })
    });
    group.finish();
}

/// A network after `steps` steps of the recording replayed from its start, over and
/// over (the rewards as recorded).
fn replayed(cfg: NetworkConfig, rec: &Recorded, steps: usize) -> Network {
    let mut net = Network::new(cfg, 0).expect("valid config");
    for t in 0..steps {
        let r = rec.rewards[t % RUN].or(Some(0.8));
        net.step(&rec.inputs[t % RUN], r).expect("finite");
    }
    net
}

/// `step/<id>-frozen`: steps after 10^6 (`RRL_FROZEN_STEPS` to change it).
fn bench_frozen(c: &mut Criterion, id: &str, cfg: NetworkConfig, rec: &Recorded) {
    let warm = std::env::var("RRL_FROZEN_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let mut group = c.benchmark_group("step");
    group.throughput(Throughput::Elements(cfg.n_synapses_in() as u64));
    let name = format!("{id}-frozen");
    // Build the network only when this id is selected (10^6 steps take seconds).
    let full = format!("step/{name}");
    let wanted = filters()
        .iter()
        .all(|f| full.contains(f.trim_start_matches('^').trim_end_matches('$')));
    if !wanted {
        return;
    }
    let mut net = replayed(cfg, rec, warm);
    let mut t = warm;
    group.bench_function(BenchmarkId::from_parameter(name), |b| {
        b.iter(|| {
            t += 1;
            let r = rec.rewards[t % RUN].or(Some(0.8));
            black_box(
                net.step(black_box(&rec.inputs[t % RUN]), r)
                    .expect("finite")
                    .action,
            )
        })
    });
    group.finish();
}

/// The positional arguments (criterion's filters), without the options and their values.
fn filters() -> Vec<String> {
    const WITH_VALUE: [&str; 8] = [
        "--warm-up-time",
        "--measurement-time",
        "--sample-size",
        "--profile-time",
        "--save-baseline",
        "--baseline",
        "--output-format",
        "--color",
    ];
    let mut out = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if WITH_VALUE.contains(&a.as_str()) {
            args.next();
        } else if !a.starts_with('-') {
            out.push(a);
        }
    }
    out
}

/// Both regimes at the paper's size and at 1k features; first checks that the paper's
/// network replays the recorded run's actions exactly (the fixture is what it says).
fn regimes(c: &mut Criterion) {
    let rec = recorded();
    let mut net = Network::new(NetworkConfig::paper(), 0).expect("valid config");
    for (t, (x, &r)) in rec.inputs.iter().zip(&rec.rewards).enumerate() {
        let a = net.step(x, r).expect("finite").action;
        assert_eq!(
            a,
            usize::from(rec.actions[t]),
            "step {t} departs from the recording"
        );
    }
    for n_feat in [250, 1_000] {
        let id = if n_feat == 250 { "paper" } else { "1k" };
        bench_fresh(c, id, sized(n_feat), &rec);
        bench_frozen(c, id, sized(n_feat), &rec);
    }
}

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
    bench_step(c, "paper-warm", NetworkConfig::paper());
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
    for (id, n_feat) in [("10k", 10_000), ("100k", 100_000)] {
        bench_step(c, id, sized(n_feat));
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = regimes, paper, scaling
}
criterion_main!(benches);
