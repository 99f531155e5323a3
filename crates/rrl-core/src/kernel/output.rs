//! W' (features → actions) as the step stores it: action-major, so that every pass
//! runs along the contiguous feature axis: the votes (eq. 4), the update and
//! normalisation (eq. 25, 13) and the eligibility (eq. 15).
//!
//! MODEL.md §1.1's `w_out` / `elig_out` are `[n_feat, n_act]` (feature-major); here they are
//! transposed, `[n_act, n_feat]`, the same shape as W's `[n_in, n_feat]`. Row j of W'
//! is column j here, so eq. 13's row sum `Σ_k W'_jk` is accumulated over k in the
//! same order as before, and every result is bit-identical to the feature-major
//! loops; the passes of W (`dense::learn_in`, `normalize_in`) serve both. The
//! dense layout is written back only when the state is read (`view`).

use alloc::vec::Vec;

use crate::kernel::blocks::{BLOCK_FEATURES, Blocked, load};
use crate::kernel::dense;
use crate::kernel::learn_scratch::LearnScratch;
use crate::rule::eligibility;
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
    /// From MODEL.md §1.1's feature-major `w_out`, `elig_out`, `mask_out`.
    pub(crate) fn from_dense(
        w: &[f32],
        e: &[f32],
        mask: &[bool],
        n_feat: usize,
    ) -> Result<Self, Error> {
        let n_act = w.len() / n_feat.max(1);
        let what = memory::SYNAPSES_OUT;
        let mut out = Self {
            w: Blocked::from_columns(w, n_act, n_feat, what)?,
            e: Blocked::from_columns(e, n_act, n_feat, what)?,
            mask: memory::filled(false, mask.len(), what)?,
            clean: false,
        };
        transpose(mask, n_feat, n_act, &mut out.mask);
        Ok(out)
    }

    /// Write W' and e' back in MODEL.md §1.1's feature-major layout.
    pub(crate) fn to_dense(&self, w: &mut [f32], e: &mut [f32]) {
        self.w.to_columns(w);
        self.e.to_columns(e);
    }

    /// `reset_traces`: e' = 0.
    pub(crate) fn reset_traces(&mut self) {
        self.e.fill_zero();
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

    /// The votes for `K` actions (`K` = the rows of W'ᵀ): for each active j, the K
    /// weights are read from the blocks of j's column, with one bounds check.
    #[inline(always)]
    fn votes_k<const K: usize>(&self, g: &[f32], act: &[u32], a: &mut [f32]) {
        let mut acc = [0.0f32; K];
        for &j in act {
            let j = j as usize;
            let gj = g.get(j).copied().unwrap_or(0.0);
            let Some(col) = self.w.column_blocks(j / BLOCK_FEATURES).first_chunk::<K>() else {
                continue; // not reached: the column has K rows
            };
            for (ak, blk) in acc.iter_mut().zip(col) {
                *ak = accumulate(*ak, blk.0[j % BLOCK_FEATURES], gj); // eq. 4
            }
        }
        a.copy_from_slice(&acc);
    }

    /// Eq. 25 then eq. 13: `W'_jk ← max(0, W'_jk + α'·R'·e'_jk·M_j)`, then each row of
    /// W' (column here) divided by its sum; a row summing to 0 is reset to `1/b'_j` on
    /// its mask. The same arithmetic as eq. 24 and eq. 12 on W (`dense`).
    #[inline(always)]
    pub(crate) fn learn(
        &mut self,
        m: &[f32],
        alpha_r: f32,
        fan: &[u32],
        scratch: &mut LearnScratch,
    ) {
        let (w, e) = (&mut self.w, &mut self.e);
        let empty = dense::learn_in(w, e, None, self.clean, m, alpha_r, scratch);
        dense::normalize_in(w, &self.mask, fan, scratch, empty);
    }

    /// Eq. 15: `e'_jk ← κ'·e'_jk + (1-κ')·G_j·[k = action]·W'_jk` (with the updated W'):
    /// `rule::eligibility::trace` with `c = 1-κ'` on the action's row, and
    /// `rule::eligibility::decay` on the others, where the second term is exactly 0.
    #[inline(always)]
    pub(crate) fn trace(&mut self, g: &[f32], action: usize, kappa: f32) {
        self.clean = true;
        let one_minus = eligibility::input_factor(kappa, 1.0); // 1-κ′
        for b in 0..self.e.nb() {
            let gb: [f32; BLOCK_FEATURES] = load(g, b);
            for k in 0..self.e.rows() {
                let e = self.e.block_mut(k, b);
                if k == action {
                    let w = self.w.block(k, b);
                    for l in 0..BLOCK_FEATURES {
                        e[l] = eligibility::trace(e[l], one_minus, gb[l], w[l], kappa);
                    }
                } else {
                    for el in e.iter_mut() {
                        *el = eligibility::decay(*el, kappa);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq15_by_hand_and_the_dense_round_trip() {
        // 2 features × 2 actions, feature-major as MODEL.md §1.1 stores them.
        let (w, e) = ([0.5, 0.5, 0.25, 0.75], [1.0, 1.0, 0.0, 0.0]);
        let mut out = Output::from_dense(&w, &e, &[true; 4], 2).unwrap();
        out.trace(&[0.8, 0.4], 1, 0.5);
        let (mut w2, mut e2) = ([0.0; 4], [0.0; 4]);
        out.to_dense(&mut w2, &mut e2);
        assert_eq!(w2, w);
        assert_eq!(e2, [0.5, 0.5 + 0.5 * 0.8 * 0.5, 0.0, 0.5 * 0.4 * 0.75]);
        let mut a = [0.0; 2];
        out.votes(&[0.8, 0.4], &[0, 1], &mut a);
        assert_eq!(a, [0.5 * 0.8 + 0.25 * 0.4, 0.5 * 0.8 + 0.75 * 0.4]);
    }
}
