//! W, e, W' and e' as the step keeps them, with the work the last step left pending:
//! the one place from which MODEL.md §1.1's dense arrays are built and written back.

use crate::kernel::deferred::Deferred;
use crate::kernel::layout::Layout;
use crate::kernel::output::Output;
use crate::kernel::simd::Kernel;
use crate::kernel::synapses::Synapses;
use crate::{Error, NetworkConfig, NetworkState};

/// The step's own layouts of the four matrices (`Network::state` writes them back).
#[derive(Debug, Clone)]
pub(crate) struct Weights {
    /// W and e (dense blocks or packed, `synapses`).
    pub(crate) synapses: Synapses,
    /// What the last step left to apply to `synapses` (eq. 12's scale, eq. 14).
    pub(crate) deferred: Deferred,
    /// W' and e' (action-major).
    pub(crate) output: Output,
}

impl Weights {
    /// From a state's dense arrays, with W and e in the layout chosen for `kernel` (or
    /// in `layout` when one is given); nothing pending.
    pub(crate) fn from_state(
        config: &NetworkConfig,
        state: &NetworkState,
        kernel: Kernel,
        layout: Option<Layout>,
    ) -> Result<Self, Error> {
        let (n_in, n_feat) = (config.n_inputs, config.n_features);
        let (w, e, mask) = (&state.w_in, &state.elig_in, &state.mask_in);
        let synapses = match layout {
            Some(l) => Synapses::new_in(l, w, e, mask, n_in)?,
            None => Synapses::new(w, e, mask, n_in, kernel)?,
        };
        let (w, e, mask) = (&state.w_out, &state.elig_out, &state.mask_out);
        Ok(Self {
            synapses,
            deferred: Deferred::new(n_in, n_feat)?,
            output: Output::from_dense(w, e, mask, n_feat, config.kappa_out())?,
        })
    }

    /// Writes W, e (with what the last step deferred; eq. 14 over the state's `g`,
    /// non-zero only at `nonzero`, with `kappa`), W' and e' (with the pending eq. 15
    /// over the same `g`) into the dense arrays of `s`, which have their MODEL.md §1.1
    /// sizes.
    pub(crate) fn write_dense(&self, s: &mut NetworkState, nonzero: &[u32], kappa: f32) {
        let d = &self.deferred;
        let (inv, trace) = (d.pending_scale(), d.pending_trace(&s.g, nonzero, kappa));
        self.synapses
            .write_dense(inv, trace, &mut s.w_in, &mut s.elig_in);
        self.output.to_dense(&s.g, &mut s.w_out, &mut s.elig_out);
    }

    /// e and e' become 0 (`reset_traces`); W's pending scale stays.
    pub(crate) fn reset_traces(&mut self) {
        self.synapses.reset_traces();
        self.deferred.drop_trace();
        self.output.reset_traces();
    }
}
