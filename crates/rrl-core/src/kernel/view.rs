//! MODEL.md §1.1's state as the user reads it, brought up to date only when it is read.
//!
//! The step keeps some arrays in layouts of its own (W' and e' action-major, see
//! `output`), so the dense arrays of [`NetworkState`] fall behind after a step.
//! [`StateView::try_get`] writes them back the first time the state is read after a step:
//! the step pays nothing for a state nobody reads, and `Network::state` still returns
//! a plain `&NetworkState`. Until the first read they are not even allocated, so a
//! network on a robot that never reads its state holds one copy of each matrix.
//!
//! The refresh happens behind a shared reference, so this module holds `unsafe` code
//! (one of the sites the crate doc lists): a cell that is filled at most once
//! between two mutable accesses, guarded by an atomic flag (the pattern of `std::sync::OnceLock`,
//! which `no_std` lacks, with buffers that are reused rather than reallocated).
#![allow(unsafe_code)]

use core::cell::UnsafeCell;
use core::sync::atomic::{AtomicU8, Ordering};

use crate::NetworkState;

/// The dense arrays are behind the step's own; `get` must refresh them.
const STALE: u8 = 0;
/// A caller of `get` is refreshing them; the others wait.
const BUSY: u8 = 1;
/// The dense arrays are current.
const FRESH: u8 = 2;

/// A [`NetworkState`] whose dense copies of the step's own layouts may be stale.
pub(crate) struct StateView {
    state: UnsafeCell<NetworkState>,
    flag: AtomicU8,
}

// SAFETY: shared access only ever reads the state, except the one refresh in `get`,
// which the flag makes exclusive (a single caller moves it STALE → BUSY, the others
// wait for FRESH before they read) and which runs only while no `&NetworkState`
// handed out by `get` exists (those exist only while the flag is FRESH, and the flag
// leaves FRESH only through `&mut self`). `NetworkState` itself is `Sync`.
unsafe impl Sync for StateView {}

impl StateView {
    /// A view of a state whose dense arrays are current.
    pub(crate) fn new(state: NetworkState) -> Self {
        Self {
            state: UnsafeCell::new(state),
            flag: AtomicU8::new(FRESH),
        }
    }

    /// A view of a state whose dense arrays are stale (or empty) and must be written by
    /// the first `get`.
    pub(crate) fn stale(state: NetworkState) -> Self {
        Self {
            state: UnsafeCell::new(state),
            flag: AtomicU8::new(STALE),
        }
    }

    /// The state for the step to change; its dense copies are marked stale.
    pub(crate) fn get_mut(&mut self) -> &mut NetworkState {
        *self.flag.get_mut() = STALE;
        self.state.get_mut()
    }

    /// The state for a change that keeps the dense copies current (`set_state`,
    /// `reset_traces` after the step's own arrays were brought along).
    pub(crate) fn get_mut_fresh(&mut self) -> &mut NetworkState {
        self.state.get_mut()
    }

    /// The state, after `refresh` has brought its dense copies up to date if they
    /// were stale. `refresh` must write only those copies; if it fails (it could not
    /// allocate them) they stay stale, and the next call refreshes them again.
    pub(crate) fn try_get<E>(
        &self,
        refresh: impl FnOnce(&mut NetworkState) -> Result<(), E>,
    ) -> Result<&NetworkState, E> {
        loop {
            match self.flag.load(Ordering::Acquire) {
                FRESH => break,
                STALE => {
                    let won = self.flag.compare_exchange(
                        STALE,
                        BUSY,
                        Ordering::Acquire,
                        Ordering::Acquire,
                    );
                    if won.is_ok() {
                        let guard = Unbusy(&self.flag);
                        // SAFETY: this caller moved the flag STALE → BUSY, so it is the
                        // only one writing, and no `&NetworkState` exists (see `Sync`).
                        let done = refresh(unsafe { &mut *self.state.get() });
                        core::mem::forget(guard);
                        if let Err(e) = done {
                            self.flag.store(STALE, Ordering::Release);
                            return Err(e);
                        }
                        self.flag.store(FRESH, Ordering::Release);
                        break;
                    }
                }
                _ => core::hint::spin_loop(),
            }
        }
        // SAFETY: the flag is FRESH (acquired above, after the refresh's release), and
        // nothing writes the state until `&mut self` ends every shared borrow.
        Ok(unsafe { &*self.state.get() })
    }
}

/// Puts the flag back to STALE if a refresh unwinds, so that other readers retry
/// instead of waiting forever.
struct Unbusy<'a>(&'a AtomicU8);

impl Drop for Unbusy<'_> {
    fn drop(&mut self) {
        self.0.store(STALE, Ordering::Release);
    }
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use crate::{Network, NetworkConfig};

    const fn send_and_sync<T: Send + Sync>() {}
    const _: () = send_and_sync::<Network>();

    #[test]
    fn readers_on_several_threads_see_the_same_refreshed_state() {
        let mut net = Network::new(NetworkConfig::paper(), 3).unwrap();
        let x = [0.5f32; 22];
        for _ in 0..20 {
            net.step(&x, Some(0.8)).unwrap();
        }
        let expected = net.clone().state().clone();
        for _ in 0..3 {
            net.step(&x, Some(-1.0)).unwrap();
        }
        let later = net.clone().state().clone();
        assert_ne!(expected.elig_out, later.elig_out);
        let net = &net;
        std::thread::scope(|s| {
            let readers: Vec<_> = (0..4).map(|_| s.spawn(|| net.state().clone())).collect();
            for r in readers {
                assert_eq!(r.join().unwrap(), later);
            }
        });
    }
}
