//! The two sparse projections, W (inputs → features) and W' (features → actions):
//! initialisation (eq. 6-7), W's forward product (eq. 1), and the normalised Hebbian
//! update (eq. 24 followed by eq. 12; `output` applies the same passes to W').
//!
//! The passes here are those of the dense, masked storage: W is `[n_in, n_feat]` (W' is
//! kept transposed, `[n_act, n_feat]`, by `output`), with zeros off the mask, in aligned
//! blocks of 64 features (`blocks`); `packed` has the same passes over the synapses on
//! the mask only, and `synapses` chooses between them for W. Every pass runs one block at a time down the rows, so it
//! vectorises without reordering any sum (each `Z_j` and each column sum is
//! accumulated in input order, as a scalar loop would), which keeps results
//! bit-identical across builds.
//!
//! Normalisation (eq. 12-13) multiplies by the reciprocal of the sum: one division per
//! column instead of one per synapse, within 1 ulp of a division; a weight that falls
//! below 2^-100 is flushed to 0 like the traces (see `eligibility`).

use alloc::vec::Vec;

use crate::blocks::{Blocked, L, load, store};
use crate::eligibility::{self, Trace, flush_weight};
use crate::learn_scratch::{LearnScratch, finish, significant};
use crate::rng::NoiseRng;
use crate::{Error, memory};

/// A random mask of `rows × cols` where each entry is set with probability `p`, and
/// each *group* (column when `per_column`, else row) left empty gets one entry drawn
/// uniformly. Returns the mask and each group's fan (b_j of eq. 6, b'_j of eq. 7).
pub(crate) fn random_mask(
    rng: &mut NoiseRng,
    rows: usize,
    cols: usize,
    p: f32,
    per_column: bool,
    what: &'static str,
) -> Result<(Vec<bool>, Vec<u32>), Error> {
    let mut mask = memory::filled(false, rows * cols, what)?;
    for m in mask.iter_mut() {
        *m = rng.bernoulli(p);
    }
    let groups = if per_column { cols } else { rows };
    let len = if per_column { rows } else { cols };
    let at = |g: usize, t: usize| {
        if per_column {
            t * cols + g
        } else {
            g * cols + t
        }
    };
    let mut fan = memory::filled(0u32, groups, memory::FEATURES)?;
    for (g, b) in fan.iter_mut().enumerate() {
        *b = (0..len).filter(|&t| mask[at(g, t)]).count() as u32;
        if *b == 0 {
            mask[at(g, rng.index(len))] = true;
            *b = 1;
        }
    }
    Ok((mask, fan))
}

/// Fan of each column (`per_column`) or row of a mask; used when a state is loaded.
pub(crate) fn fan_of(mask: &[bool], rows: usize, cols: usize, per_column: bool, fan: &mut [u32]) {
    fan.fill(0);
    for r in 0..rows {
        for c in 0..cols {
            if mask[r * cols + c] {
                fan[if per_column { c } else { r }] += 1;
            }
        }
    }
}

/// W_ij = 1/b_j on the mask, 0 elsewhere (eq. 6; eq. 7 with rows for W').
pub(crate) fn uniform_on_mask(
    mask: &[bool],
    fan: &[u32],
    cols: usize,
    per_column: bool,
    what: &'static str,
) -> Result<Vec<f32>, Error> {
    let w = mask.iter().enumerate().map(|(idx, &on)| {
        let g = if per_column { idx % cols } else { idx / cols };
        if on { 1.0 / fan[g] as f32 } else { 0.0 }
    });
    memory::collected(mask.len(), w, what)
}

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
        let mut acc = [0.0f32; L];
        if let Some(inv) = inv {
            let inv = load(inv, b);
            for (w_b, &x) in w.column_mut(b).zip(inputs) {
                for (wij, &v) in w_b.iter_mut().zip(&inv) {
                    *wij = flush_weight(*wij * v); // eq. 12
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
fn add_row(acc: &mut [f32; L], w: &[f32; L], x: f32) {
    if x != 0.0 {
        for (a, &wij) in acc.iter_mut().zip(w) {
            *a += wij * x;
        }
    }
}

/// Eq. 24 and the first half of eq. 12 on W: `W_ij ← max(0, W_ij + α·R'·e_ij·M_j)`,
/// then the column sums and their reciprocals, left in `sc.inverse()`. The product is
/// evaluated as `((α·R')·M_j)·e_ij`, the first factor once per column.
///
/// With `trace`, the previous step's eq. 14 is applied to e first, in the same pass,
/// with exactly the arithmetic it would have had in that step (`deferred`). `clean`
/// says that every e is already 0 or at least 2^-100 in magnitude (as after a trace),
/// which lets blocks skip the cut-off ([`learn_block`]). The division by s_j is the
/// caller's: W leaves it to the next step's [`net_input`] unless some column summed to
/// 0 (the return value); W' applies it at once. Either way [`normalize_in`] does it
/// when a column summed to 0, and resets those columns to `1/b_j` on the mask.
#[inline(always)]
pub(crate) fn learn_in(
    w: &mut Blocked,
    e: &mut Blocked,
    trace: Option<Trace<'_>>,
    clean: bool,
    m: &[f32],
    alpha_r: f32,
    sc: &mut LearnScratch,
) -> bool {
    sc.prepare(m, alpha_r, clean || trace.is_some()); // the trace leaves e clean
    match trace {
        None => learn_k::<false>(w, e, None, sc),
        t => learn_k::<true>(w, e, t, sc),
    }
    finish(sc)
}

#[inline(always)]
fn learn_k<const TRACE: bool>(
    w: &mut Blocked,
    e: &mut Blocked,
    trace: Option<Trace<'_>>,
    sc: &mut LearnScratch,
) {
    let (inputs, g, kappa): (&[f32], &[f32], f32) =
        trace.map_or((&[], &[], 0.0), |t| (t.inputs, t.g, t.kappa));
    for b in 0..w.nb() {
        let (rate, cut) = (load(sc.rate(), b), load(sc.cut(), b));
        let g = if TRACE { load(g, b) } else { [0.0; L] };
        let rows = w.column_mut(b).zip(e.column_mut(b));
        let s = if sc.skips_cut(&cut) {
            learn_block::<TRACE, false>(rows, inputs, &g, kappa, &rate, &cut)
        } else {
            learn_block::<TRACE, true>(rows, inputs, &g, kappa, &rate, &cut)
        };
        store(sc.colsum_mut(), b, &s);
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
#[inline(always)]
fn learn_block<'a, const TRACE: bool, const CUT: bool>(
    rows: impl Iterator<Item = (&'a mut [f32; L], &'a mut [f32; L])>,
    inputs: &[f32],
    g: &[f32; L],
    kappa: f32,
    rate: &[f32; L],
    cut: &[f32; L],
) -> [f32; L] {
    let mut s = [0.0f32; L];
    for (i, (w_b, e_b)) in rows.enumerate() {
        let c = (1.0 - kappa) * inputs.get(i).copied().unwrap_or(0.0);
        for l in 0..L {
            if TRACE {
                e_b[l] = eligibility::trace(e_b[l], c, g[l], w_b[l], kappa); // eq. 14
            }
            let e = if CUT {
                significant(e_b[l], cut[l])
            } else {
                e_b[l]
            };
            w_b[l] = (w_b[l] + rate[l] * e).max(0.0); // eq. 24
        }
        for (s, &wij) in s.iter_mut().zip(w_b.iter()) {
            *s += wij;
        }
    }
    s
}

/// The second half of eq. 12: `W_ij ← W_ij · (1/s_j)` (flushed like the traces), and,
/// when `empty` (some column summed to 0, as [`learn_in`] returned), those columns reset
/// to `1/b_j` on their mask (`mask` is `[rows, cols]`).
#[inline(always)]
pub(crate) fn normalize_in(
    w: &mut Blocked,
    mask: &[bool],
    fan: &[u32],
    sc: &LearnScratch,
    empty: bool,
) {
    for b in 0..w.nb() {
        let inv_b = load(sc.inverse(), b);
        for w_b in w.column_mut(b) {
            for (wij, &v) in w_b.iter_mut().zip(&inv_b) {
                *wij = flush_weight(*wij * v);
            }
        }
    }
    if empty {
        reset_empty(w, mask, fan, &sc.inverse()[..sc.n]);
    }
}

/// A column of W whose sum was 0 (its inverse was stored as 0) gets `1/b_j` on its mask.
#[cold]
fn reset_empty(w: &mut Blocked, mask: &[bool], fan: &[u32], inv: &[f32]) {
    let cols = w.cols();
    for r in 0..w.rows() {
        for (c, (&s, &b)) in inv.iter().zip(fan).enumerate() {
            if s == 0.0 && mask[r * cols + c] {
                *w.at_mut(r, c) = 1.0 / b as f32;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eligibility::{TRACE_FLOOR, flush};
    use crate::rng::NoiseRng;
    use alloc::vec;

    /// Eq. 24's pass with the cut-off skipped where it may be (clean e) gives the same
    /// bits as with it applied everywhere, for rates large, small and 0, including
    /// subnormal products, and weights and traces at and around the 2^-100 floor.
    #[test]
    fn skipping_the_cut_off_on_clean_traces_changes_no_bit() {
        let (rows, cols) = (7, 150);
        let mut rng = NoiseRng::seed_from_u64(5);
        let pick = |rng: &mut NoiseRng, tiny: f32| match rng.index(4) {
            0 => 0.0,
            1 => tiny * (1.0 + rng.unit()),
            _ => rng.symmetric(1.0),
        };
        for round in 0..50 {
            let e_dense: Vec<f32> = (0..rows * cols)
                .map(|_| flush(pick(&mut rng, TRACE_FLOOR)))
                .collect();
            let w_dense: Vec<f32> = (0..rows * cols)
                .map(|_| flush(pick(&mut rng, TRACE_FLOOR).abs()))
                .collect();
            // A third of the rounds with every M_j large (the skip applies), the others
            // with some columns all but frozen (it must not, in their blocks).
            let m: Vec<f32> = (0..cols)
                .map(|_| match (round % 3, rng.index(4)) {
                    (1, 0) => 1e-30,
                    (1, 1) => 1e-9,
                    // a_j = 0.03·1e-7 ≈ 2^-28.3: cut-offs just above 2^-100, where
                    // neither shortcut may skip the cut-off
                    (2, 0 | 1) => 1e-7,
                    _ => 0.5 + 0.5 * rng.unit(),
                })
                .collect();
            let alpha_r = [0.0, 1e-12, 0.03, -0.5][round % 4];
            let mut out = Vec::new();
            for clean in [false, true] {
                let (mut w, mut e) = (
                    Blocked::from_rows(&w_dense, rows, cols, "w").unwrap(),
                    Blocked::from_rows(&e_dense, rows, cols, "e").unwrap(),
                );
                let mut sc = LearnScratch::new(cols).unwrap();
                let empty = learn_in(&mut w, &mut e, None, clean, &m, alpha_r, &mut sc);
                let mut w_back = vec![0.0; rows * cols];
                w.to_rows(&mut w_back);
                let bits: Vec<u32> = w_back
                    .iter()
                    .chain(sc.inverse())
                    .map(|x| x.to_bits())
                    .collect();
                out.push((empty, bits));
            }
            assert_eq!(out[0], out[1], "round {round}");
        }
    }
}
