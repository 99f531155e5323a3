//! The passes of eq. 1, 12, 14 and 24 over the dense, masked storage (`blocks`): W is
//! `[n_in, n_feat]` with zeros off the mask, in aligned blocks of 64 features (W' is
//! kept transposed, `[n_act, n_feat]`, by `output`, and takes the same passes for
//! eq. 13 and 25). `packed` has the same passes over the synapses on the mask only,
//! and `synapses` chooses between them for W.
//!
//! Every pass runs one block at a time down the rows and applies the scalar functions
//! of `rule` to each lane, so it vectorises without reordering any sum (each `Z_j` and
//! each column sum is accumulated in input order, as a scalar loop would), which keeps
//! results bit-identical across builds.

use crate::kernel::blocks::{BLOCK_FEATURES, Blocked, load, store};
use crate::kernel::learn_scratch::{LearnScratch, finish};
use crate::rule::eligibility::{self, Trace};
use crate::rule::hebbian::{normalize, reciprocal, significant, update};
use crate::rule::projection::{accumulate, uniform};

/// Lanes of one dense block.
type Lanes = [f32; BLOCK_FEATURES];

/// Eq. 1 without the noise: `z_j = Σ_i W_ij I_i`, summed in input order.
///
/// With `inv`, the previous step's eq. 12 is applied first, in the same pass:
/// `W_ij ← flush(W_ij·(1/s_j))` (`deferred`). The sums of a block are held in
/// registers across the inputs. An input of 0 adds nothing: its terms `W_ij·0` are ±0,
/// and adding ±0 leaves every partial sum unchanged (a sum that starts at +0 is never
/// -0), so skipping them gives the same result.
#[inline(always)]
pub(crate) fn net_input(w: &mut Blocked, inv: Option<&[f32]>, inputs: &[f32], z: &mut [f32]) {
    for b in 0..w.nb() {
        let mut acc: Lanes = [0.0; BLOCK_FEATURES];
        if let Some(inv) = inv {
            let inv = load(inv, b);
            for (w_b, &x) in w.column_mut(b).zip(inputs) {
                for (wij, &v) in w_b.iter_mut().zip(&inv) {
                    *wij = normalize(*wij, v); // eq. 12
                }
                add_row(&mut acc, w_b, x);
            }
        } else {
            for (w_b, &x) in w.column(b).zip(inputs) {
                add_row(&mut acc, w_b, x);
            }
        }
        store(z, b, &acc);
    }
}

/// `acc += W_i·x` for one block of row i, skipped when `x = 0` (see [`net_input`]).
#[inline(always)]
fn add_row(acc: &mut Lanes, w: &Lanes, x: f32) {
    if x != 0.0 {
        for (a, &wij) in acc.iter_mut().zip(w) {
            *a = accumulate(*a, wij, x); // eq. 1
        }
    }
}

/// Eq. 24 and the first half of eq. 12 on W: `W_ij ← max(0, W_ij + α·R'·e_ij·M_j)`,
/// then the column sums and their reciprocals, left in `scratch.inverse()`. The product is
/// evaluated as `((α·R')·M_j)·e_ij`, the first factor once per column.
///
/// With `trace`, the previous step's eq. 14 is applied to e first, in the same pass,
/// with exactly the arithmetic it would have had in that step (`deferred`). `clean`
/// says that every e is already 0 or at least 2^-100 in magnitude (as after a trace),
/// which lets blocks skip the cut-off ([`learn_block`]). The division by s_j is left
/// to the next step's [`net_input`] unless some column summed to 0 (the return value):
/// then [`normalize_in`] does it at once and resets those columns to `1/b_j` on the
/// mask. (W' divides at once, in [`learn_normalize_in`].)
#[inline(always)]
pub(crate) fn learn_in(
    w: &mut Blocked,
    e: &mut Blocked,
    trace: Option<Trace<'_>>,
    clean: bool,
    m: &[f32],
    alpha_r: f32,
    scratch: &mut LearnScratch,
) -> bool {
    scratch.prepare(m, alpha_r, clean || trace.is_some()); // the trace leaves e clean
    match trace {
        None => learn_blocks::<false, false>(w, e, None, scratch),
        t => learn_blocks::<true, false>(w, e, t, scratch),
    }
    finish(scratch)
}

/// [`learn_in`] then [`normalize_in`] in one pass, as W' needs them (eq. 25, then eq. 13
/// at once): each block's reciprocals as soon as its sums are complete, and its rows
/// multiplied by them while they are in cache. The same operations on every entry as
/// the two passes, so the same bits; `scratch` ends with the reciprocals, as after them.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn learn_normalize_in(
    w: &mut Blocked,
    e: &mut Blocked,
    trace: Option<Trace<'_>>,
    clean: bool,
    m: &[f32],
    alpha_r: f32,
    (mask, fan): (&[bool], &[u32]),
    scratch: &mut LearnScratch,
) {
    scratch.prepare(m, alpha_r, clean || trace.is_some()); // the trace leaves e clean
    match trace {
        None => learn_blocks::<false, true>(w, e, None, scratch),
        t => learn_blocks::<true, true>(w, e, t, scratch),
    }
    // A row sum of 0, and only that, has the reciprocal 0 (1/s of a finite s is not 0).
    let inv = &scratch.inverse()[..scratch.n];
    if inv.iter().fold(false, |z, &v| z | (v == 0.0)) {
        reset_empty(w, mask, fan, inv);
    }
}

/// The pass of [`learn_in`] (`NORMALIZE` false: the column sums are left in `scratch`)
/// or of [`learn_normalize_in`] (true: each block's reciprocals, and the block divided
/// by them), with or without the pending eq. 14.
#[inline(always)]
fn learn_blocks<const TRACE: bool, const NORMALIZE: bool>(
    w: &mut Blocked,
    e: &mut Blocked,
    trace: Option<Trace<'_>>,
    scratch: &mut LearnScratch,
) {
    let (inputs, g, kappa): (&[f32], &[f32], f32) =
        trace.map_or((&[], &[], 0.0), |t| (t.inputs, t.g, t.kappa));
    for b in 0..w.nb() {
        let (rate, cut) = (load(scratch.rate(), b), load(scratch.cut(), b));
        let g = if TRACE {
            load(g, b)
        } else {
            [0.0; BLOCK_FEATURES]
        };
        let rows = w.column_mut(b).zip(e.column_mut(b));
        let s = if scratch.may_skip_cutoff(&cut) {
            learn_block::<TRACE, false>(rows, inputs, &g, kappa, &rate, &cut)
        } else {
            learn_block::<TRACE, true>(rows, inputs, &g, kappa, &rate, &cut)
        };
        if NORMALIZE {
            let inv = s.map(reciprocal); // eq. 13; 0 in the padding, whose sums are 0
            store(scratch.colsum_mut(), b, &inv);
            normalize_block(w, b, &inv);
        } else {
            store(scratch.colsum_mut(), b, &s);
        }
    }
}

/// Eq. 12 (eq. 13) on block `b` of every row: `W ← flush(W·(1/s_j))`.
#[inline(always)]
fn normalize_block(w: &mut Blocked, b: usize, inv: &Lanes) {
    for w_b in w.column_mut(b) {
        for (wij, &v) in w_b.iter_mut().zip(inv) {
            *wij = normalize(*wij, v); // eq. 12
        }
    }
}

/// One block of [`learn_in`] down the rows; returns its column sums. (A separate
/// function that returns the sums by value, so that they stay in registers.)
///
/// `CUT`: apply [`significant`]. It can be skipped, with the same result, where every
/// e is clean (0, or at least 2^-100 in magnitude, as a flushed trace is) and every
/// cut-off is at most 2^-100 (|a_j| ≥ 2^-26): then `significant(e, cut)` is `e`. In
/// the paper's runs that holds for every block nearly always (a_j = α·R'·M_j is far
/// above 2^-26 unless R' is nearly 0 or a feature has all but frozen).
///
/// A row whose input is 0 (W's silent inputs; every row of e' but the chosen action's,
/// eq. 15) takes eq. 14's decay alone, `flush(κ·e)`: with `c = 0` the term `c·G_j·W_ij`
/// is ±0 (G and W are finite), and `κ·e + ±0` is `κ·e`, or ±0 where `κ·e` is ±0, which
/// the flush makes +0 either way: the same bits as the whole of eq. 14.
#[inline(always)]
fn learn_block<'a, const TRACE: bool, const CUT: bool>(
    rows: impl Iterator<Item = (&'a mut Lanes, &'a mut Lanes)>,
    inputs: &[f32],
    g: &Lanes,
    kappa: f32,
    rate: &Lanes,
    cut: &Lanes,
) -> Lanes {
    let mut s: Lanes = [0.0; BLOCK_FEATURES];
    for (i, (w_b, e_b)) in rows.enumerate() {
        let c = eligibility::input_factor(kappa, inputs.get(i).copied().unwrap_or(0.0));
        let row = Row {
            rate,
            cut,
            g,
            c,
            kappa,
        };
        match (TRACE, c == 0.0) {
            (false, _) => row.learn::<false, false, CUT>(w_b, e_b),
            (true, true) => row.learn::<true, true, CUT>(w_b, e_b),
            (true, false) => row.learn::<true, false, CUT>(w_b, e_b),
        }
        for (s, &wij) in s.iter_mut().zip(w_b.iter()) {
            *s += wij;
        }
    }
    s
}

/// What one row of a block of [`learn_block`] needs besides its W and e.
struct Row<'a> {
    rate: &'a Lanes,
    cut: &'a Lanes,
    g: &'a Lanes,
    /// Eq. 14's input factor `(1-κ)·I_i` of the row.
    c: f32,
    kappa: f32,
}

impl Row<'_> {
    /// Eq. 14 when `TRACE` (its decay alone when `DECAY`: the row's input is 0), then
    /// eq. 24, on one row of a block.
    #[inline(always)]
    fn learn<const TRACE: bool, const DECAY: bool, const CUT: bool>(
        &self,
        w_b: &mut Lanes,
        e_b: &mut Lanes,
    ) {
        for l in 0..BLOCK_FEATURES {
            if TRACE && DECAY {
                e_b[l] = eligibility::decay(e_b[l], self.kappa); // eq. 14, I_i = 0
            } else if TRACE {
                e_b[l] = eligibility::trace(e_b[l], self.c, self.g[l], w_b[l], self.kappa); // eq. 14
            }
            let e = if CUT {
                significant(e_b[l], self.cut[l])
            } else {
                e_b[l]
            };
            w_b[l] = update(w_b[l], self.rate[l], e); // eq. 24
        }
    }
}

/// The second half of eq. 12: `W_ij ← W_ij · (1/s_j)` (flushed like the traces), and,
/// when `empty` (some column summed to 0, as [`learn_in`] returned), those columns reset
/// to `1/b_j` on their mask (`mask` is `[rows, cols]`).
#[inline(always)]
pub(crate) fn normalize_in(
    w: &mut Blocked,
    mask: &[bool],
    fan: &[u32],
    scratch: &LearnScratch,
    empty: bool,
) {
    for b in 0..w.nb() {
        normalize_block(w, b, &load(scratch.inverse(), b));
    }
    if empty {
        reset_empty(w, mask, fan, &scratch.inverse()[..scratch.n]);
    }
}

/// A column of W whose sum was 0 (its inverse was stored as 0) gets `1/b_j` on its mask.
#[cold]
fn reset_empty(w: &mut Blocked, mask: &[bool], fan: &[u32], inv: &[f32]) {
    let cols = w.cols();
    for r in 0..w.rows() {
        for (c, (&s, &b)) in inv.iter().zip(fan).enumerate() {
            if s == 0.0 && mask[r * cols + c] {
                *w.at_mut(r, c) = uniform(b); // eq. 6
            }
        }
    }
}

#[cfg(test)]
mod tests;
