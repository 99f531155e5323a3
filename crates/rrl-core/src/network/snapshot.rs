//! Reading, copying and replacing the state of MODEL.md §1.1: the dense arrays are
//! written back from the step's own layouts (`kernel::weights`) when they are read.

use alloc::vec::Vec;

use super::Network;
use crate::kernel::view::StateView;
use crate::kernel::weights::Weights;
use crate::memory::{self, SYNAPSES_IN, SYNAPSES_OUT};
use crate::{Error, NetworkState};

impl Network {
    /// The state, under MODEL.md §1.1's names. The first read after a step writes MODEL.md
    /// §1.1's dense W, e, W', e' back from the step's layouts (allocating them on the
    /// first read of all); [`Network::try_state`] returns `TooLarge` where this would
    /// abort because that memory cannot be had.
    pub fn state(&self) -> &NetworkState {
        match self.view.try_get(|s| self.refresh(s, false)) {
            Ok(s) => s,
            Err(_) => unreachable!("an infallible refresh failed"),
        }
    }

    /// [`Network::state`], or `TooLarge` when MODEL.md §1.1's dense arrays cannot be
    /// allocated (the network is unchanged then, and a later read tries again).
    pub fn try_state(&self) -> Result<&NetworkState, Error> {
        self.view.try_get(|s| self.refresh(s, true))
    }

    /// Sizes the dense W, e, W', e' of `s` (reserving them fallibly when `fallible`,
    /// which is then the only way this fails) and writes them from `weights`.
    fn refresh(&self, s: &mut NetworkState, fallible: bool) -> Result<(), Error> {
        let (syn_in, syn_out) = (self.config.n_synapses_in(), self.config.n_synapses_out());
        for (v, n, what) in [
            (&mut s.w_in, syn_in, SYNAPSES_IN),
            (&mut s.elig_in, syn_in, SYNAPSES_IN),
            (&mut s.w_out, syn_out, SYNAPSES_OUT),
            (&mut s.elig_out, syn_out, SYNAPSES_OUT),
        ] {
            if fallible {
                memory::reserve(v, n.saturating_sub(v.len()), what)?;
            }
            v.resize(n, 0.0);
        }
        let nonzero = &self.scratch.active_prev[..self.scratch.n_active_prev];
        self.weights.write_dense(s, nonzero, self.kappa);
        Ok(())
    }

    /// An independent copy that continues exactly as this network would (as `clone`),
    /// or `TooLarge` when the memory cannot be had, where `clone` aborts.
    pub fn try_clone(&self) -> Result<Self, Error> {
        let state = self.try_state()?.try_clone()?;
        let mut net = Self::assemble(self.config, state, self.rng.clone(), self.kernel)?;
        (net.r_internal, net.prediction) = (self.r_internal, self.prediction);
        (net.learned, net.last_action) = (self.learned, self.last_action);
        net.reported = self.reported;
        let (to, from) = (&mut net.scratch, &self.scratch);
        to.z.copy_from_slice(&from.z);
        to.f.copy_from_slice(&from.f);
        to.winners.copy_from_slice(&from.winners);
        to.g_new.copy_from_slice(&from.g_new);
        to.votes.copy_from_slice(&from.votes);
        Ok(net)
    }

    /// Replace the state after checking its shapes and invariants; on error nothing changes.
    pub fn set_state(&mut self, state: NetworkState) -> Result<(), Error> {
        state.validate(&self.config)?;
        let weights = Weights::from_state(&self.config, &state, self.kernel, None)?;
        // Nothing below can fail.
        self.scratch.derive(&self.config, &state);
        self.weights = weights;
        self.view = StateView::stale(without_step_copies(state));
        self.reported = false; // the last report described the old state
        Ok(())
    }
}

/// `state` without the dense W, e, W' and e' (the step keeps its own copies, and
/// `Network::state` writes them back, allocating them on the first read).
pub(super) fn without_step_copies(mut state: NetworkState) -> NetworkState {
    for v in [
        &mut state.w_in,
        &mut state.elig_in,
        &mut state.w_out,
        &mut state.elig_out,
    ] {
        *v = Vec::new();
    }
    state
}

impl Clone for Network {
    fn clone(&self) -> Self {
        Self {
            config: self.config,
            view: StateView::new(self.state().clone()),
            weights: self.weights.clone(),
            rng: self.rng.clone(),
            kappa: self.kappa,
            r_internal: self.r_internal,
            prediction: self.prediction,
            learned: self.learned,
            last_action: self.last_action,
            reported: self.reported,
            scratch: self.scratch.clone(),
            kernel: self.kernel,
        }
    }
}
