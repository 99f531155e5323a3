//! The part of a step's work on W and e that is left to the next step's passes.
//!
//! MODEL.md §1.2 ends a step with eq. 12 (divide each column of W by its sum) and eq. 14
//! (e ← κ·e + (1-κ)·I·G·W with that W). Done in place, that is a third pass over W and
//! e, after eq. 1's and eq. 24's. Nothing reads W or e between the end of one step and
//! eq. 1 of the next, so the step records what is pending instead, and the next step
//! applies it where it passes over them anyway: eq. 1's pass first divides W
//! (`dense::net_input`), and eq. 24's pass first updates e (`dense::learn_in`); the
//! AVX2 packed pass of eq. 1 updates e too, from the inputs it kept (`looked`).
//! Every synapse gets the same operations in the same order as before, so results are
//! bit-identical; the step makes two passes over W and e instead of three.
//!
//! [`Deferred`] holds both halves of that: what is pending, and the values it needs
//! (the scratch of eq. 24, whose column sums end as the 1/s_j of eq. 12). Everything
//! that reads W or e from outside sees the pending work applied: the dense state is
//! written through [`write_dense`]; `reset_traces` drops the pending trace (it sets e
//! to 0) and keeps the pending scale; `set_state` clears both.

use alloc::vec::Vec;

use crate::kernel::blocks::Blocked;
use crate::kernel::learn_scratch::LearnScratch;
use crate::rule::eligibility::{self, Trace};
use crate::rule::hebbian::normalize;

/// What the last step left to apply to W and e, with the values it needs.
#[derive(Debug, Clone)]
pub(crate) struct Deferred {
    /// The scratch of eq. 24 on W; after a step its `inverse()` holds the 1/s_j of the
    /// pending eq. 12.
    pub(crate) learn: LearnScratch,
    /// W is to be multiplied by the 1/s_j in `learn`.
    scale: bool,
    /// e is to take eq. 14 with `inputs`, the state's `g` and κ.
    trace: bool,
    /// The inputs of the step whose eq. 14 is pending.
    inputs: Vec<f32>,
}

impl Deferred {
    /// Nothing pending, for `n_in` inputs and `n_feat` features.
    pub(crate) fn new(n_in: usize, n_feat: usize) -> Result<Self, crate::Error> {
        Ok(Self {
            learn: LearnScratch::new(n_feat)?,
            scale: false,
            trace: false,
            inputs: crate::memory::filled(0.0, n_in, "n_inputs")?,
        })
    }

    /// The 1/s_j of the pending eq. 12, if one is pending.
    pub(crate) fn pending_scale(&self) -> Option<&[f32]> {
        self.scale.then(|| self.learn.inverse())
    }

    /// Eq. 12 has been applied (by eq. 1's pass).
    pub(crate) fn scale_applied(&mut self) {
        self.scale = false;
    }

    /// Whether eq. 14 is pending.
    pub(crate) fn has_trace(&self) -> bool {
        self.trace
    }

    /// Eq. 14 is left for the next step, with these inputs.
    pub(crate) fn defer_trace(&mut self, inputs: &[f32]) {
        self.trace = true;
        self.inputs.copy_from_slice(inputs);
    }

    /// No trace is pending any more: e was set to 0 (`reset_traces`), or eq. 1's pass
    /// applied it (`looked`). A pending scale stays.
    pub(crate) fn drop_trace(&mut self) {
        self.trace = false;
    }

    /// The pending trace, over the previous step's G (`g`, non-zero only at `nonzero`).
    pub(crate) fn pending_trace<'a>(
        &'a self,
        g: &'a [f32],
        nonzero: &'a [u32],
        kappa: f32,
    ) -> Option<Trace<'a>> {
        self.trace.then_some(Trace {
            inputs: &self.inputs,
            g,
            nonzero,
            kappa,
        })
    }

    /// For eq. 24's pass: the pending trace, and the scratch it fills.
    pub(crate) fn for_learning<'a>(
        &'a mut self,
        g: &'a [f32],
        nonzero: &'a [u32],
        kappa: f32,
    ) -> (Option<Trace<'a>>, &'a mut LearnScratch) {
        let trace = self.trace.then_some(Trace {
            inputs: &self.inputs,
            g,
            nonzero,
            kappa,
        });
        (trace, &mut self.learn)
    }

    /// Eq. 24's pass has applied the pending trace; this step's eq. 12 is pending
    /// unless a column summed to 0 (`empty`: eq. 12 was then applied at once).
    pub(crate) fn learned(&mut self, empty: bool) {
        (self.scale, self.trace) = (!empty, false);
    }
}

/// W and e as MODEL.md §1.1 stores them (`[n_in, n_feat]`, row-major), with what is pending
/// applied: `flush(W·(1/s_j))` when `inv` is given, then eq. 14 when `trace` is.
pub(crate) fn write_dense(
    w: &Blocked,
    e: &Blocked,
    inv: Option<&[f32]>,
    trace: Option<Trace<'_>>,
    w_out: &mut [f32],
    e_out: &mut [f32],
) {
    let cols = w.cols();
    for i in 0..w.rows() {
        let c = trace.map_or(0.0, |t| eligibility::input_factor(t.kappa, t.inputs[i]));
        for j in 0..cols {
            let wn = inv.map_or(w.at(i, j), |inv| normalize(w.at(i, j), inv[j])); // eq. 12
            let en = trace.map_or(e.at(i, j), |t| {
                eligibility::trace(e.at(i, j), c, t.g[j], wn, t.kappa) // eq. 14
            });
            w_out[i * cols + j] = wn;
            e_out[i * cols + j] = en;
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::{Network, NetworkConfig, NetworkState, NoiseRng};
    use alloc::vec::Vec;

    /// A run of `steps`; `peek` says after which steps the network is rebuilt from the
    /// state it reports (so that the rest of the run starts from the pending work as
    /// `write_dense` applied it) or cloned.
    fn run(peek: impl Fn(usize) -> bool, steps: usize) -> (Vec<usize>, NetworkState) {
        let mut cfg = NetworkConfig::with_sizes(5, 70, 4);
        cfg.p_in = 0.6;
        let mut net = Network::new(cfg, 11).unwrap();
        let mut data = NoiseRng::seed_from_u64(3);
        let mut actions = Vec::new();
        for t in 0..steps {
            let x: Vec<f32> = (0..cfg.n_inputs).map(|_| data.unit()).collect();
            let r = if data.bernoulli(0.3) { -1.0 } else { 0.8 };
            actions.push(net.step(&x, Some(r)).unwrap().action);
            if peek(t) && t % 2 == 0 {
                let (state, rng) = (net.state().clone(), net.rng().clone());
                net = Network::from_parts(cfg, state, rng).unwrap();
            } else if peek(t) {
                net = net.clone();
            }
            if t % 5 == 2 {
                actions.push(net.act(&x).unwrap().action);
            }
            if t % 41 == 40 {
                net.reset_traces();
            }
        }
        (actions, net.state().clone())
    }

    #[test]
    fn reading_the_state_between_steps_changes_nothing() {
        let quiet = run(|_| false, 300);
        assert_eq!(run(|_| true, 300), quiet);
        assert_eq!(run(|t| t % 7 == 0, 300), quiet);
    }
}
