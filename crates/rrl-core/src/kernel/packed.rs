//! W and e stored by connection: only the synapses on `mask_in` (MODEL.md §1.1) are kept,
//! so the passes of eq. 1, 12, 14 and 24 touch each synapse, not each input-feature
//! pair. At the paper's size and density (`p_in` = 0.35) that is 37% of the work of the
//! dense blocks (`blocks`), and at low density far less.
//!
//! The field is cut into blocks of [`SLOT_FEATURES`] = 16 features. Row `r` of a block holds, for
//! each of its features, that feature's `r`-th input in ascending order (its index,
//! W_ij and e_ij), so a block has as many rows as its largest fan-in b_j; a feature with
//! fewer inputs has padding slots (W = e = 0, input 0) in the last rows. Each lane then
//! runs down its feature's inputs in the order the dense loops do, and the entries the
//! dense layout holds off the mask are exactly 0 (`NetworkState::validate` refuses
//! anything else) and add exactly nothing to a sum that starts at +0. So every result
//! is bit-identical to the dense passes (tested, and by the golden run).
//!
//! The features are stored sorted by fan-in (`order`), so that the 16 features of a
//! block have nearly the same b_j and few slots are padding; every per-feature array
//! the passes here read or write (Z, G, rates, cut-offs, column sums) is in that
//! order, position `p` holding feature `order().feature(p)`.
//!
//! A lane reads its input through an index. The passes here do that with plain
//! indexing (LLVM emits a gather); `packed_avx512` does it with a two-register permute
//! (`vpermt2ps`) when there are at most 32 inputs, which is what makes this layout
//! faster than the dense one at the paper's density (BENCHMARKS.md), and
//! `packed_avx2` with up to four `vpermps` and three `vblendvps` per 8 lanes.

use alloc::vec::Vec;

use crate::kernel::blocks::{load_n, store_n};
use crate::kernel::learn_scratch::LearnScratch;
use crate::kernel::order::{self, FeatureOrder};
use crate::rule::eligibility::{self, Trace};
use crate::rule::hebbian::{normalize, significant, update};
use crate::rule::projection::{accumulate, uniform};
use crate::{Error, memory};

/// Features per block: one AVX-512 register of `f32`.
pub(crate) const SLOT_FEATURES: usize = 16;

/// One row of a block: for each of its [`SLOT_FEATURES`] features, one input, W_ij and e_ij.
#[repr(C, align(64))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Slot {
    pub(crate) input: [u32; SLOT_FEATURES],
    pub(crate) w: [f32; SLOT_FEATURES],
    pub(crate) e: [f32; SLOT_FEATURES],
}

const EMPTY: Slot = Slot {
    input: [0; SLOT_FEATURES],
    w: [0.0; SLOT_FEATURES],
    e: [0.0; SLOT_FEATURES],
};

/// W and e by connection (module docs).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Packed {
    slots: Vec<Slot>,
    /// Block `b` is `slots[start[b]..start[b + 1]]`.
    start: Vec<usize>,
    /// b_j by position: the real slots of position p are its first `fan[p]` rows.
    fan: Vec<u32>,
    /// Which feature each position holds.
    order: FeatureOrder,
    n_in: usize,
}

impl Packed {
    /// From MODEL.md §1.1's dense `[n_in, n_feat]` W, e and mask.
    pub(crate) fn from_dense(
        w: &[f32],
        e: &[f32],
        mask: &[bool],
        n_in: usize,
    ) -> Result<Self, Error> {
        let n_feat = w.len() / n_in.max(1);
        let nb = n_feat.div_ceil(SLOT_FEATURES);
        let mut p = Self {
            slots: Vec::new(),
            start: memory::filled(0, 1, memory::FEATURES)?,
            fan: memory::filled(0, n_feat, memory::FEATURES)?,
            order: FeatureOrder::by_fan(&order::fans(mask, n_in)?)?,
            n_in,
        };
        // Exactly the rows needed (pushing would leave up to half the capacity unused).
        let rows = Self::rows_for(mask, n_in)?;
        memory::reserve(&mut p.slots, rows, memory::SYNAPSES_IN)?;
        memory::reserve(&mut p.start, nb, memory::FEATURES)?;
        let mut lists: [Vec<u32>; SLOT_FEATURES] = Default::default();
        for list in &mut lists {
            memory::reserve(list, n_in, "n_inputs")?;
        }
        for b in 0..nb {
            for (l, list) in lists.iter_mut().enumerate() {
                list.clear();
                let at = b * SLOT_FEATURES + l;
                if at < n_feat {
                    let j = p.order.feature(at);
                    list.extend((0..n_in as u32).filter(|&i| mask[i as usize * n_feat + j]));
                    p.fan[at] = list.len() as u32;
                }
            }
            let height = lists.iter().map(Vec::len).max().unwrap_or(0);
            for r in 0..height {
                let mut s = EMPTY;
                for (l, list) in lists.iter().enumerate() {
                    if let Some(&i) = list.get(r) {
                        let at = i as usize * n_feat + p.order.feature(b * SLOT_FEATURES + l);
                        (s.input[l], s.w[l], s.e[l]) = (i, w[at], e[at]);
                    }
                }
                p.slots.push(s);
            }
            p.start.push(p.slots.len());
        }
        debug_assert_eq!(p.slots.len(), rows);
        Ok(p)
    }

    /// The rows (slots) the packed layout of `mask` (`[n_in, n_feat]`) takes: the
    /// largest fan-in of each block of [`SLOT_FEATURES`] features in `order`, summed over
    /// the blocks (with the fans sorted, the first of each block).
    pub(crate) fn rows_for(mask: &[bool], n_in: usize) -> Result<usize, Error> {
        let mut fan = order::fans(mask, n_in)?;
        fan.sort_unstable_by_key(|&b| core::cmp::Reverse(b));
        Ok(fan.iter().step_by(SLOT_FEATURES).map(|&b| b as usize).sum())
    }

    /// Which feature each position holds.
    #[inline(always)]
    pub(crate) fn order(&self) -> &FeatureOrder {
        &self.order
    }

    /// Blocks of [`SLOT_FEATURES`] features.
    pub(crate) fn nb(&self) -> usize {
        self.start.len() - 1
    }

    /// The rows of block `b`.
    #[inline(always)]
    pub(crate) fn block(&self, b: usize) -> &[Slot] {
        &self.slots[self.start[b]..self.start[b + 1]]
    }

    #[inline(always)]
    pub(crate) fn block_mut(&mut self, b: usize) -> &mut [Slot] {
        &mut self.slots[self.start[b]..self.start[b + 1]]
    }

    /// The index of block `b`'s first row among all the rows.
    #[inline(always)]
    pub(crate) fn first_row(&self, b: usize) -> usize {
        self.start[b]
    }

    /// Rows (slots) in all.
    pub(crate) fn n_rows(&self) -> usize {
        self.slots.len()
    }

    /// Every e 0 (`reset_traces`).
    pub(crate) fn fill_zero_traces(&mut self) {
        for s in &mut self.slots {
            s.e = [0.0; SLOT_FEATURES];
        }
    }

    /// The real slots as `(position p, input i, lane, slot)`, for the cold paths.
    fn real(&self) -> impl Iterator<Item = (usize, usize, usize, &Slot)> {
        (0..self.nb()).flat_map(move |b| {
            self.block(b).iter().enumerate().flat_map(move |(r, s)| {
                (0..SLOT_FEATURES).filter_map(move |l| {
                    let p = b * SLOT_FEATURES + l;
                    let real = self.fan.get(p).is_some_and(|&f| (r as u32) < f);
                    real.then_some((p, s.input[l] as usize, l, s))
                })
            })
        })
    }

    /// W and e as MODEL.md §1.1 stores them, with what is pending applied (as
    /// `deferred::write_dense` does for the dense blocks): `flush(W·(1/s_j))` when `inv`
    /// (by position) is given, then eq. 14 when `trace` (G by feature) is. Entries off
    /// the mask are 0.
    pub(crate) fn write_dense(
        &self,
        inv: Option<&[f32]>,
        trace: Option<Trace<'_>>,
        w_out: &mut [f32],
        e_out: &mut [f32],
    ) {
        w_out.fill(0.0);
        e_out.fill(0.0);
        let n_feat = self.fan.len();
        for (p, i, l, s) in self.real() {
            let j = self.order.feature(p);
            let wn = inv.map_or(s.w[l], |inv| normalize(s.w[l], inv[p])); // eq. 12
            let en = trace.map_or(s.e[l], |t| {
                let c = eligibility::input_factor(t.kappa, t.inputs[i]);
                eligibility::trace(s.e[l], c, t.g[j], wn, t.kappa) // eq. 14
            });
            (w_out[i * n_feat + j], e_out[i * n_feat + j]) = (wn, en);
        }
    }

    /// Eq. 12's reset: a feature whose column summed to 0 (inverse stored as 0, and
    /// `fan` > 0; both by position) gets `1/b_j` on each of its inputs.
    #[cold]
    pub(crate) fn reset_empty(&mut self, inv: &[f32]) {
        let nb = self.nb();
        for b in 0..nb {
            let (lo, hi) = (self.start[b], self.start[b + 1]);
            for (r, s) in self.slots[lo..hi].iter_mut().enumerate() {
                for l in 0..SLOT_FEATURES {
                    let p = b * SLOT_FEATURES + l;
                    let fan = self.fan.get(p).copied().unwrap_or(0);
                    if (r as u32) < fan && inv[p] == 0.0 {
                        s.w[l] = uniform(fan); // eq. 6
                    }
                }
            }
        }
    }

    /// Inputs this layout was built for.
    pub(crate) fn n_in(&self) -> usize {
        self.n_in
    }
}

/// Eq. 1 without the noise on the packed layout, after the previous step's eq. 12
/// when `inv` is given: as `dense::net_input`, lane by lane (`inv` and `z` by position).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // lanes index several arrays
pub(crate) fn net_input(p: &mut Packed, inv: Option<&[f32]>, inputs: &[f32], z: &mut [f32]) {
    for b in 0..p.nb() {
        let mut acc = [0.0f32; SLOT_FEATURES];
        if let Some(inv) = inv {
            let inv = load_n::<SLOT_FEATURES>(inv, b);
            for s in p.block_mut(b) {
                for l in 0..SLOT_FEATURES {
                    s.w[l] = normalize(s.w[l], inv[l]); // eq. 12
                    acc[l] = accumulate(acc[l], s.w[l], at(inputs, s.input[l])); // eq. 1
                }
            }
        } else {
            for s in p.block(b) {
                for l in 0..SLOT_FEATURES {
                    acc[l] = accumulate(acc[l], s.w[l], at(inputs, s.input[l])); // eq. 1
                }
            }
        }
        store_n::<SLOT_FEATURES>(z, b, &acc);
    }
}

/// `x[i]`, 0 past the end (indices are valid by construction; this keeps panics out).
#[inline(always)]
fn at(x: &[f32], i: u32) -> f32 {
    x.get(i as usize).copied().unwrap_or(0.0)
}

/// Eq. 24 and the column sums on the packed layout, after the previous step's eq. 14
/// when `TRACE`: as `dense::learn_in`, lane by lane (the caller, `synapses`, prepares
/// `scratch` and inverts the sums). `c` holds `(1-κ)·I_i` of the pending trace, per input;
/// `g` and `scratch` are by position.
#[inline(always)]
pub(crate) fn learn<const TRACE: bool>(
    p: &mut Packed,
    c: &[f32],
    g: &[f32],
    kappa: f32,
    scratch: &mut LearnScratch,
) {
    for b in 0..p.nb() {
        let rate = load_n::<SLOT_FEATURES>(scratch.rate(), b);
        let cut = load_n::<SLOT_FEATURES>(scratch.cut(), b);
        let g = if TRACE {
            load_n::<SLOT_FEATURES>(g, b)
        } else {
            [0.0; SLOT_FEATURES]
        };
        let rows = p.block_mut(b);
        let s = if scratch.may_skip_cutoff(&cut) {
            learn_block::<TRACE, false>(rows, c, &g, kappa, &rate, &cut)
        } else {
            learn_block::<TRACE, true>(rows, c, &g, kappa, &rate, &cut)
        };
        store_n::<SLOT_FEATURES>(scratch.colsum_mut(), b, &s);
    }
}

/// One block of [`learn`]; returns its column sums (`dense::learn_block`).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // lanes index several arrays
fn learn_block<const TRACE: bool, const CUT: bool>(
    rows: &mut [Slot],
    c: &[f32],
    g: &[f32; SLOT_FEATURES],
    kappa: f32,
    rate: &[f32; SLOT_FEATURES],
    cut: &[f32; SLOT_FEATURES],
) -> [f32; SLOT_FEATURES] {
    let mut sum = [0.0f32; SLOT_FEATURES];
    for s in rows {
        for l in 0..SLOT_FEATURES {
            if TRACE {
                let ci = at(c, s.input[l]);
                s.e[l] = eligibility::trace(s.e[l], ci, g[l], s.w[l], kappa); // eq. 14
            }
            let e = if CUT {
                significant(s.e[l], cut[l])
            } else {
                s.e[l]
            };
            s.w[l] = update(s.w[l], rate[l], e); // eq. 24
            sum[l] += s.w[l];
        }
    }
    sum
}
