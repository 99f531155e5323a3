//! Dense or packed W and e, by density and kernel: `cargo bench -p rrl-core --bench layout`.
//!
//! 100 inputs × 1,000 features × 6 actions, `p_in` from 0.05 to 0.35, each layout
//! forced with `RRL_LAYOUT` and each kernel with `RRL_KERNEL` (both are read when a
//! network is built). The break-even densities in `synapses.rs` (`Layout::choose`)
//! come from these ids: `layout/<kernel>/<layout>/<p_in>`. Results are the same bits in
//! every cell; only the time differs.
#![allow(unsafe_code)] // `std::env::set_var`, before any other thread exists

use criterion::{Criterion, criterion_group, criterion_main};
use rrl_core::{Network, NetworkConfig};
use std::hint::black_box;

mod common;
use common::inputs;

/// A network built under the given kernel and layout, warmed up for 500 steps.
fn built(kernel: &str, layout: &str, p_in: f32) -> Network {
    // SAFETY: criterion runs the benches on this one thread; nothing reads the
    // environment concurrently.
    unsafe {
        std::env::set_var("RRL_KERNEL", kernel);
        std::env::set_var("RRL_LAYOUT", layout);
    }
    let mut cfg = NetworkConfig::with_sizes(100, 1_000, 6);
    cfg.p_in = p_in;
    cfg.mu = 0.01 * 250.0 / 1_000.0; // as `step/1k` (see step.rs)
    let mut net = Network::new(cfg, 1).expect("valid config");
    let xs = inputs(100);
    for t in 0..500usize {
        let r = if t.is_multiple_of(7) { -1.0 } else { 0.8 };
        net.step(&xs[t % xs.len()], Some(r)).expect("finite");
    }
    assert_eq!(net.layout().name(), layout);
    net
}

fn layouts(c: &mut Criterion) {
    let xs = inputs(100);
    for kernel in ["portable", "avx2", "avx512"] {
        for p_in in [0.05f32, 0.1, 0.2, 0.35] {
            for layout in ["dense", "packed"] {
                let mut net = built(kernel, layout, p_in);
                let mut t = 0usize;
                let id = format!("layout/{kernel}/{layout}/{p_in}");
                c.bench_function(&id, |b| {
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
            }
        }
    }
    // SAFETY: as above.
    unsafe {
        std::env::remove_var("RRL_KERNEL");
        std::env::remove_var("RRL_LAYOUT");
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(2));
    targets = layouts
}
criterion_main!(benches);
