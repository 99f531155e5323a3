//! `step` allocates nothing: a counting global allocator sees zero allocations over
//! many steps, learning and not. Only the test's own thread is counted: the test
//! harness's main thread allocates now and then while a test runs (about one run in
//! three saw 4 such allocations before this was done).
#![allow(unsafe_code)] // a GlobalAlloc impl is unsafe by definition

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use rrl_core::{Network, NetworkConfig};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Whether allocations on this thread are counted (const-initialised, no destructor:
    /// reading it allocates nothing).
    static COUNTED: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if COUNTED.with(Cell::get) {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
    }
}

// SAFETY: defers every call to the system allocator unchanged; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn step_act_and_reset_do_not_allocate() {
    let mut net = Network::new(NetworkConfig::paper(), 5).unwrap();
    let inputs: Vec<Vec<f32>> = (0..8)
        .map(|k| (0..22).map(|i| ((i * 7 + k) % 10) as f32 / 10.0).collect())
        .collect();
    COUNTED.with(|c| c.set(true));
    let before = ALLOCS.load(Ordering::SeqCst);
    let mut sum = 0usize;
    for t in 0..2_000 {
        let r = if t % 5 == 0 { -1.0 } else { 0.8 };
        sum += net.step(&inputs[t % 8], Some(r)).unwrap().action;
        if t % 500 == 499 {
            net.reset_traces();
        }
        sum += net.act(&inputs[(t + 3) % 8]).unwrap().action;
        // MODEL.md §1.3's demonstrated step.
        sum += net
            .demonstrate(&inputs[t % 8], Some(r), t % 6, 0.5)
            .unwrap()
            .action;
    }
    // Errors do not allocate either.
    assert!(net.step(&inputs[0][..5], None).is_err());
    assert!(net.demonstrate(&inputs[0], None, 6, 0.5).is_err());
    let after = ALLOCS.load(Ordering::SeqCst);
    COUNTED.with(|c| c.set(false));
    assert_eq!(after - before, 0, "step allocated {} times", after - before);
    assert!(sum > 0);
}
