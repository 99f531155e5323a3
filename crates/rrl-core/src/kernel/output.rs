//! W' (features → actions) as the step stores it: action-major, so that every pass
//! runs along the contiguous feature axis: the votes (eq. 4), the update and
//! normalisation (eq. 25, 13) and the eligibility (eq. 15).
//!
//! Eq. 15 is left pending at the end of a step and applied in the next step's pass of
//! eq. 25, which reads W' and e' anyway, as `deferred` does with eq. 14 for W: the
//! pending trace is the chosen action's row of eq. 14's form (inputs one-hot on the
//! action, the G that the state keeps until the next step ends), with the arithmetic
//! it would have had at once, so the bits are the same. A read of the state applies it
//! in the write-back ([`Output::to_dense`]); `reset_traces` drops it.
//!
//! MODEL.md §1.1's `w_out` / `elig_out` are `[n_feat, n_act]` (feature-major); here they are
//! transposed, `[n_act, n_feat]`, the same shape as W's `[n_in, n_feat]`. Row j of W'
//! is column j here, so eq. 13's row sum `Σ_k W'_jk` is accumulated over k in the
//! same order as before, and every result is bit-identical to the feature-major
//! loops; the passes of W (`dense::learn_in`, `normalize_in`) serve both. The
//! dense layout is written back only when the state is read (`view`).

use alloc::vec::Vec;

use crate::kernel::blocks::{BLOCK_FEATURES, Blocked};
use crate::kernel::dense;
use crate::kernel::learn_scratch::LearnScratch;
use crate::rule::eligibility::{self, Trace};
use crate::rule::projection::accumulate;
use crate::{Error, memory};

/// W'ᵀ, e'ᵀ and the mask, `[n_act, n_feat]`.
#[derive(Debug, Clone)]
pub(crate) struct Output {
    /// W'ᵀ: entry `(k, j)` is W'_jk.
    w: Blocked,
    /// e'ᵀ (eq. 15).
    e: Blocked,
    /// The mask, transposed, `[n_act, n_feat]` (for eq. 13's reset of a row summing to 0).
    mask: Vec<bool>,
    /// Every e' is 0 or at least 2^-100 in magnitude: true once eq. 15 (which flushes)
    /// has written them all; false for e' handed in from outside until then.
    clean: bool,
    /// κ' = exp(-1/τ') (eq. 15).
    kappa: f32,
    /// Whether the last step's eq. 15 is still to be applied to e'.
    pending: bool,
    /// The inputs of the pending eq. 15 in eq. 14's form: 1 for the action it chose, 0
    /// for the others (`n_act` long).
    chosen: Vec<f32>,
}

/// `dst[c * rows + r] = src[r * cols + c]`.
fn transpose<T: Copy>(src: &[T], rows: usize, cols: usize, dst: &mut [T]) {
    for r in 0..rows {
        for c in 0..cols {
            dst[c * rows + r] = src[r * cols + c];
        }
    }
}

impl Output {
    /// From MODEL.md §1.1's feature-major `w_out`, `elig_out`, `mask_out`, with eq. 15's
    /// decay `kappa` (κ'); nothing pending.
    pub(crate) fn from_dense(
        w: &[f32],
        e: &[f32],
        mask: &[bool],
        n_feat: usize,
        kappa: f32,
    ) -> Result<Self, Error> {
        let n_act = w.len() / n_feat.max(1);
        let what = memory::SYNAPSES_OUT;
        let mut out = Self {
            w: Blocked::from_columns(w, n_act, n_feat, what)?,
            e: Blocked::from_columns(e, n_act, n_feat, what)?,
            mask: memory::filled(false, mask.len(), what)?,
            clean: false,
            kappa,
            pending: false,
            chosen: memory::filled(0.0, n_act, what)?,
        };
        transpose(mask, n_feat, n_act, &mut out.mask);
        Ok(out)
    }

    /// Write W' and e' back in MODEL.md §1.1's feature-major layout, e' with the pending
    /// eq. 15 applied over `g` (the state's G, which the pending trace was left with).
    pub(crate) fn to_dense(&self, g: &[f32], w: &mut [f32], e: &mut [f32]) {
        self.w.to_columns(w);
        self.e.to_columns(e);
        if !self.pending {
            return;
        }
        let (n_act, kappa) = (self.w.rows().max(1), self.kappa);
        let rows = w.chunks_exact(n_act).zip(e.chunks_exact_mut(n_act));
        for ((w_j, e_j), &gj) in rows.zip(g) {
            for ((&wjk, ejk), &x) in w_j.iter().zip(e_j).zip(&self.chosen) {
                let c = eligibility::input_factor(kappa, x);
                *ejk = if x == 0.0 {
                    eligibility::decay(*ejk, kappa)
                } else {
                    eligibility::trace(*ejk, c, gj, wjk, kappa)
                }; // eq. 15
            }
        }
    }

    /// `reset_traces`: e' = 0, and nothing pending.
    pub(crate) fn reset_traces(&mut self) {
        self.e.fill_zero();
        self.pending = false;
    }

    /// Whether an eq. 15 is pending (`Output::defer_trace`).
    pub(crate) fn has_trace(&self) -> bool {
        self.pending
    }

    /// Eq. 4 without the noise: `A_k = Σ_j W'_jk G_j`, summed in feature order over the
    /// active features `act` (silent ones, G_j = 0, add exactly nothing).
    ///
    /// The sums are held in registers for up to 8 actions (the paper has 6).
    #[inline(always)]
    pub(crate) fn votes(&self, g: &[f32], act: &[u32], a: &mut [f32]) {
        match a.len() {
            1 => self.votes_k::<1>(g, act, a),
            2 => self.votes_k::<2>(g, act, a),
            3 => self.votes_k::<3>(g, act, a),
            4 => self.votes_k::<4>(g, act, a),
            5 => self.votes_k::<5>(g, act, a),
            6 => self.votes_k::<6>(g, act, a),
            7 => self.votes_k::<7>(g, act, a),
            8 => self.votes_k::<8>(g, act, a),
            _ => {
                a.fill(0.0);
                for &j in act {
                    let j = j as usize;
                    for (k, ak) in a.iter_mut().enumerate() {
                        *ak = accumulate(*ak, self.w.at(k, j), g[j]); // eq. 4
                    }
                }
            }
        }
    }

    /// The votes for `K` actions (`K` = the rows of W'ᵀ): the active features are taken
    /// block by block (`act` ascends), each block's K rows looked up once, and for each
    /// active j the K weights read from them.
    #[inline(always)]
    fn votes_k<const K: usize>(&self, g: &[f32], act: &[u32], a: &mut [f32]) {
        let mut acc = [0.0f32; K];
        let mut rest = act;
        for b in 0..self.w.nb() {
            let end = (b + 1) * BLOCK_FEATURES;
            let n = rest.partition_point(|&j| (j as usize) < end);
            let (here, after) = rest.split_at(n);
            rest = after;
            let Some(col) = self.w.column_blocks(b).first_chunk::<K>() else {
                continue; // not reached: the column has K rows
            };
            for &j in here {
                let j = j as usize;
                let gj = g.get(j).copied().unwrap_or(0.0);
                for (ak, blk) in acc.iter_mut().zip(col) {
                    *ak = accumulate(*ak, blk.0[j % BLOCK_FEATURES], gj); // eq. 4
                }
            }
        }
        a.copy_from_slice(&acc);
    }

    /// Eq. 25 then eq. 13: `W'_jk ← max(0, W'_jk + α'·R'·e'_jk·M_j)`, then each row of
    /// W' (column here) divided by its sum; a row summing to 0 is reset to `1/b'_j` on
    /// its mask. The same arithmetic as eq. 24 and eq. 12 on W (`dense`). The pass first
    /// applies the last step's pending eq. 15, over that step's G (`g`, the state's,
    /// non-zero only at `nonzero`).
    #[inline(always)]
    pub(crate) fn learn(
        &mut self,
        g: &[f32],
        nonzero: &[u32],
        m: &[f32],
        alpha_r: f32,
        fan: &[u32],
        scratch: &mut LearnScratch,
    ) {
        let (w, e) = (&mut self.w, &mut self.e);
        let trace = self.pending.then_some(Trace {
            inputs: &self.chosen,
            g,
            nonzero,
            kappa: self.kappa,
        });
        let reset = (&self.mask[..], fan);
        dense::learn_normalize_in(w, e, trace, self.clean, m, alpha_r, reset, scratch);
        self.clean |= self.pending; // the trace flushed every e'
        self.pending = false;
    }

    /// Eq. 15: `e'_jk ← κ'·e'_jk + (1-κ')·G_j·[k = action]·W'_jk` (with the updated W'),
    /// left pending for the next step's [`Output::learn`] (or a read of the state):
    /// `rule::eligibility::trace` with `c = 1-κ'` on the action's row, and
    /// `rule::eligibility::decay` on the others, where the second term is exactly 0.
    /// The G it is applied with is the state's until the next step ends: this step's.
    pub(crate) fn defer_trace(&mut self, action: usize) {
        for (k, x) in self.chosen.iter_mut().enumerate() {
            *x = if k == action { 1.0 } else { 0.0 };
        }
        self.pending = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq15_by_hand_and_the_dense_round_trip() {
        // 2 features × 2 actions, feature-major as MODEL.md §1.1 stores them.
        let (w, e) = ([0.5, 0.5, 0.25, 0.75], [1.0, 1.0, 0.0, 0.0]);
        let mut out = Output::from_dense(&w, &e, &[true; 4], 2, 0.5).unwrap();
        out.defer_trace(1);
        let (mut w2, mut e2) = ([0.0; 4], [0.0; 4]);
        out.to_dense(&[0.8, 0.4], &mut w2, &mut e2);
        assert_eq!(w2, w);
        assert_eq!(e2, [0.5, 0.5 + 0.5 * 0.8 * 0.5, 0.0, 0.5 * 0.4 * 0.75]);
        let mut a = [0.0; 2];
        out.votes(&[0.8, 0.4], &[0, 1], &mut a);
        assert_eq!(a, [0.5 * 0.8 + 0.25 * 0.4, 0.5 * 0.8 + 0.75 * 0.4]);
    }
}
