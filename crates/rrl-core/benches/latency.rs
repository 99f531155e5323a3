//! Tail latency and memory of the network: `cargo bench -p rrl-core --bench latency`.
//!
//! 1. `step/paper`: 10^6 steps (set `RRL_LATENCY_STEPS` to change), each timed alone
//!    with `std::time::Instant`, after 10^4 warm-up steps; prints p50, p90, p99,
//!    p99.9, p99.99 and max, and the cost of an empty `Instant` pair for scale.
//! 2. Memory: the heap bytes that `Network::new` leaves allocated (a counting global
//!    allocator), beside the bytes MODEL.md §1.1's state needs by its shapes, for the paper
//!    size and fields of 1k, 10k and 100k features; with the median step time there.
#![allow(unsafe_code)] // the counting allocator: a GlobalAlloc impl is unsafe by definition

use std::alloc::{GlobalAlloc, Layout, System};
use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use rrl_core::{Network, NetworkConfig};

/// Tracks the bytes currently allocated and their peak.
struct Counting;
static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grow(n: usize) {
    let now = LIVE.fetch_add(n, Ordering::Relaxed) + n;
    PEAK.fetch_max(now, Ordering::Relaxed);
}

// SAFETY: every call is passed unchanged to the system allocator, which upholds
// GlobalAlloc's contract; the only addition is relaxed atomic byte counters.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        grow(layout.size());
        // SAFETY: the caller's contract for `alloc` is forwarded as is.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        grow(layout.size());
        // SAFETY: the caller's contract for `alloc_zeroed` is forwarded as is.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        // SAFETY: `ptr` came from this allocator (hence from `System`) with `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        grow(new_size);
        // SAFETY: the caller's contract for `realloc` is forwarded as is.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

mod common;
use common::inputs;

/// Policy 3B-like rewards on a fixed schedule.
fn reward(t: usize) -> Option<f32> {
    Some(if t.is_multiple_of(7) { -1.0 } else { 0.8 })
}

/// Per-step latencies in nanoseconds, sorted, after `warm_up` untimed steps.
fn step_latencies(cfg: NetworkConfig, warm_up: usize, n: usize) -> Vec<u64> {
    let xs = inputs(cfg.n_inputs);
    let mut net = Network::new(cfg, 1).expect("valid config");
    for t in 0..warm_up {
        net.step(&xs[t % 64], reward(t)).expect("finite");
    }
    let mut ns = Vec::with_capacity(n);
    for t in 0..n {
        let x = &xs[t % 64];
        let r = reward(t);
        let t0 = Instant::now();
        let a = net.step(black_box(x), r).expect("finite").action;
        let dt = t0.elapsed();
        black_box(a);
        ns.push(dt.as_nanos() as u64);
    }
    ns.sort_unstable();
    ns
}

fn quantile(sorted: &[u64], q: f64) -> u64 {
    let i = ((sorted.len() as f64 - 1.0) * q).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

/// The bytes MODEL.md §1.1's arrays need by their shapes: W, e (f32) and the mask (bool)
/// for the input and output projections, five f32 vectors over the field, 3 scalars.
fn state_bytes(c: &NetworkConfig) -> usize {
    let (s_in, s_out) = (c.n_synapses_in(), c.n_synapses_out());
    (4 + 4 + 1) * (s_in + s_out) + 5 * 4 * c.n_features + 4 + 1 + 4
}

fn main() {
    let n: usize = std::env::var("RRL_LATENCY_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);

    // The clock's own cost, for scale.
    let mut empty: Vec<u64> = (0..100_000)
        .map(|_| {
            let t0 = Instant::now();
            t0.elapsed().as_nanos() as u64
        })
        .collect();
    empty.sort_unstable();

    let ns = step_latencies(NetworkConfig::paper(), 10_000, n);
    let mean = ns.iter().sum::<u64>() as f64 / ns.len() as f64;
    println!("step/paper, {n} steps timed one by one (ns):");
    println!("| mean | p50 | p90 | p99 | p99.9 | p99.99 | max |");
    println!("|---|---|---|---|---|---|---|");
    println!(
        "| {mean:.0} | {} | {} | {} | {} | {} | {} |",
        quantile(&ns, 0.5),
        quantile(&ns, 0.9),
        quantile(&ns, 0.99),
        quantile(&ns, 0.999),
        quantile(&ns, 0.9999),
        ns[ns.len() - 1]
    );
    println!(
        "(an empty Instant::now/elapsed pair: p50 {} ns, p99 {} ns)",
        quantile(&empty, 0.5),
        quantile(&empty, 0.99)
    );
    drop(ns);

    println!();
    println!("memory of Network::new and median step time by size:");
    println!(
        "| size | n_in × n_feat × n_act | heap after new (B) | peak during new (B) | \
         MODEL.md §1.1 state by shape (B) | heap / state | p50 step (µs) |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (id, n_feat, steps) in [
        ("paper", 250, 10_000),
        ("1k", 1_000, 10_000),
        ("10k", 10_000, 2_000),
        ("100k", 100_000, 200),
    ] {
        let mut cfg = NetworkConfig::with_sizes(22, n_feat, 6);
        // As benches/step.rs: μ scaled by 250/n_feat keeps large fields finite.
        cfg.mu = 0.01 * 250.0 / n_feat as f32;
        let base = LIVE.load(Ordering::Relaxed);
        PEAK.store(base, Ordering::Relaxed);
        let net = Network::new(cfg, 1).expect("valid config");
        let heap = LIVE.load(Ordering::Relaxed) - base;
        let peak = PEAK.load(Ordering::Relaxed) - base;
        drop(black_box(net));
        let state = state_bytes(&cfg);
        let lat = step_latencies(cfg, 100, steps);
        println!(
            "| {id} | 22 × {n_feat} × 6 | {heap} | {peak} | {state} | {:.2} | {:.1} |",
            heap as f64 / state as f64,
            quantile(&lat, 0.5) as f64 / 1e3
        );
    }
}
