//! Soak test of the paper network: `cargo bench -p rrl-core --bench soak`.
//!
//! 10^7 steps (set `RRL_SOAK_STEPS` to shorten) of the paper's network (22 inputs ×
//! 250 features × 6 actions) on noisy, MODEL.md §2-shaped inputs with occasional finite
//! spikes (one step in 1000, one input multiplied by a uniform factor in
//! [1, `RRL_SOAK_SPIKE`], default 5), rewarded by policy 3B (a bumper → -1.0, otherwise +0.8), with a new
//! episode (`reset_traces`) every 5000 steps. Every 10^4 steps the MODEL.md §1.2
//! invariants are checked (`state().validate(config())`, and 0 < M_j ≤ 1); a counting
//! global allocator shows that the steps allocate nothing, and VmRSS from
//! `/proc/self/status` that memory stays flat. Exits non-zero on any failure.
#![allow(unsafe_code)] // the counting allocator: a GlobalAlloc impl is unsafe by definition

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use rrl_core::coding::SensorCoding;
use rrl_core::{Network, NetworkConfig, NoiseRng};

/// Counts every allocation (`alloc`, `alloc_zeroed`, `realloc`) made in the process.
struct Counting;
static ALLOCS: AtomicU64 = AtomicU64::new(0);

// SAFETY: every call is passed unchanged to the system allocator, which upholds
// GlobalAlloc's contract; the only addition is a relaxed atomic counter.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract for `alloc` is forwarded as is.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract for `alloc_zeroed` is forwarded as is.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from this allocator (hence from `System`) with `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract for `realloc` is forwarded as is.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Steps between two invariant checks.
const CHECK_EVERY: u64 = 10_000;
/// Steps per episode (`reset_traces` between them).
const EPISODE: u64 = 5_000;
/// Probability per step of a spike: one input multiplied by a factor in
/// [1, `RRL_SOAK_SPIKE`] (finite, NaN-free).
const P_SPIKE: f32 = 1e-3;
/// The default largest spike factor. With factors up to 100 the TD predictor (B.5)
/// diverges and the state overflows after about 3.6·10^5 steps (docs/ROBUSTNESS.md).
const DEFAULT_SPIKE: f32 = 5.0;

/// A kB field (`VmRSS`, `VmHWM`) of `/proc/self/status`, if the platform has one.
fn proc_status_kb(field: &str) -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// A car wandering in a room: five sonar ranges doing a bounded random walk in
/// [0, d_max], a bumper when a front or rear range falls below 0.15 m.
struct Sensors {
    rng: NoiseRng,
    coding: SensorCoding,
    range: [f32; 5],
    inputs: Vec<f32>,
    spike: f32,
}

impl Sensors {
    fn new(spike: f32) -> Self {
        let coding = SensorCoding::default();
        Self {
            rng: NoiseRng::seed_from_u64(0x50a4),
            coding,
            range: [1.5; 5],
            inputs: vec![0.0; coding.n_inputs()],
            spike,
        }
    }

    /// The next input vector (noisy coding, maybe a spike) and whether it is a hit.
    fn next(&mut self) -> (&[f32], bool) {
        let d_max = self.coding.d_max;
        for d in self.range.iter_mut() {
            *d = (*d + self.rng.symmetric(0.2)).clamp(0.0, d_max);
        }
        let front = self.range[1] < 0.15;
        let rear = self.range[4] < 0.15;
        self.coding
            .encode(front, rear, &self.range, &mut self.inputs)
            .expect("ranges are finite and non-negative");
        for x in self.inputs[2..].iter_mut() {
            *x = (*x + self.rng.symmetric(0.05)).max(0.0);
        }
        if self.rng.bernoulli(P_SPIKE) {
            let i = self.rng.index(self.inputs.len());
            self.inputs[i] *= 1.0 + (self.spike - 1.0) * self.rng.unit();
        }
        (&self.inputs, front || rear)
    }
}

fn main() {
    let steps: u64 = std::env::var("RRL_SOAK_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000_000);
    let spike: f32 = std::env::var("RRL_SOAK_SPIKE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(DEFAULT_SPIKE);
    let cfg = NetworkConfig::paper();
    let mut net = Network::new(cfg, 2026).expect("the paper's config is valid");
    let mut sensors = Sensors::new(spike);
    let rss_before = proc_status_kb("VmRSS:");
    println!(
        "soak: {steps} steps of step/paper ({} × {} × {}), spikes up to ×{spike}, \
         checks every {CHECK_EVERY}",
        cfg.n_inputs, cfg.n_features, cfg.n_actions
    );

    let (mut checks, mut failures, mut step_errors, mut hits) = (0u64, 0u64, 0u64, 0u64);
    let mut loop_allocs = 0u64;
    let mut reward = None;
    let mut action_counts = [0u64; 6];
    let start = Instant::now();
    let mut t = 0u64;
    while t < steps {
        let block = CHECK_EVERY.min(steps - t);
        // Only the steps are counted; the check below allocates by design.
        let allocs_before = ALLOCS.load(Ordering::Relaxed);
        for _ in 0..block {
            if t.is_multiple_of(EPISODE) && t > 0 {
                net.reset_traces();
                reward = None;
            }
            let (inputs, hit) = sensors.next();
            match net.step(inputs, reward) {
                Ok(report) => action_counts[report.action] += 1,
                Err(_) => step_errors += 1,
            }
            hits += u64::from(hit);
            reward = Some(if hit { -1.0 } else { 0.8 });
            t += 1;
        }
        loop_allocs += ALLOCS.load(Ordering::Relaxed) - allocs_before;
        checks += 1;
        let state_ok = net.state().validate(net.config());
        let m_ok = net.plasticity().iter().all(|&m| m > 0.0 && m <= 1.0);
        if state_ok.is_err() || !m_ok {
            failures += 1;
            if failures <= 5 {
                println!("  step {t}: invariant broken: {state_ok:?}, 0 < M <= 1: {m_ok}");
            }
        }
    }
    let secs = start.elapsed().as_secs_f64();
    let rss_after = proc_status_kb("VmRSS:");
    let hwm = proc_status_kb("VmHWM:");

    println!(
        "steps/s: {:.0} ({:.3} µs/step, {secs:.1} s)",
        steps as f64 / secs,
        1e6 * secs / steps as f64
    );
    println!("invariant checks passed: {}/{checks}", checks - failures);
    println!("step errors: {step_errors}; hits: {hits}; actions: {action_counts:?}");
    println!("allocations during the steps: {loop_allocs}");
    let kb = |v: Option<u64>| v.map_or("n/a".to_owned(), |k| format!("{k} kB"));
    println!(
        "VmRSS before: {}, after: {}; VmHWM: {}",
        kb(rss_before),
        kb(rss_after),
        kb(hwm)
    );
    let rss_grew = match (rss_before, rss_after) {
        (Some(a), Some(b)) => b > a + 1024, // more than 1 MB of growth
        _ => false,
    };
    if failures > 0 || step_errors > 0 || loop_allocs > 0 || rss_grew {
        println!("SOAK FAILED");
        std::process::exit(1);
    }
    println!("SOAK PASSED");
}
