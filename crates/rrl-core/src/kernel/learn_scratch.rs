//! The scratch of eq. 24-25's passes (`LearnScratch`): the rates a_j = (α·R')·M_j, the
//! cut-offs that keep f32 subnormals out of the products, and the column sums with
//! their reciprocals (eq. 12-13), each computed by its function in `rule::hebbian`.
//! The dense passes (`dense`), the packed ones
//! (`packed`, `packed_avx512`) and W' (`output`) share it.

use alloc::vec::Vec;

use crate::kernel::blocks::{BLOCK_FEATURES, blocks_for};
use crate::rule::eligibility::TRACE_FLOOR;
use crate::rule::hebbian::{LARGE_RATE, cutoff, rate, reciprocal};
use crate::{Error, memory};

/// Per-feature scratch of `dense::learn_in`, padded to whole blocks (the padding stays 0,
/// so blocks are copied whole).
#[derive(Debug, Clone)]
pub(crate) struct LearnScratch {
    /// a_j = (α·R')·M_j.
    rate: Vec<f32>,
    /// The |e| below which a_j·e would be an f32 subnormal.
    cut: Vec<f32>,
    /// Column sums of W (row sums of W'), then their inverses.
    colsum: Vec<f32>,
    /// Features (the length before the padding).
    pub(crate) n: usize,
    /// Set by [`LearnScratch::prepare`]: every e is 0 or at least 2^-100 in magnitude.
    clean: bool,
    /// Set by [`LearnScratch::prepare`]: no block reads the cut-offs.
    no_cut: bool,
}

impl LearnScratch {
    pub(crate) fn new(n_feat: usize) -> Result<Self, Error> {
        let padded = blocks_for(n_feat) * BLOCK_FEATURES;
        let zeros = || memory::filled(0.0, padded, memory::FEATURES);
        Ok(Self {
            rate: zeros()?,
            cut: zeros()?,
            colsum: zeros()?,
            n: n_feat,
            clean: false,
            no_cut: false,
        })
    }

    /// The reciprocals of the column sums left by a pass and [`finish`] (0 for a column that
    /// summed to 0, and in the padding).
    pub(crate) fn inverse(&self) -> &[f32] {
        &self.colsum
    }

    /// a_j = (α·R')·M_j, after [`LearnScratch::prepare`].
    pub(crate) fn rate(&self) -> &[f32] {
        &self.rate
    }

    /// The cut-offs of `rule::hebbian::significant`, after [`LearnScratch::prepare`].
    pub(crate) fn cut(&self) -> &[f32] {
        &self.cut
    }

    /// The column sums, written by a pass and inverted by [`finish`].
    pub(crate) fn colsum_mut(&mut self) -> &mut [f32] {
        &mut self.colsum
    }

    /// Whether a block with these cut-offs may skip `rule::hebbian::significant`: e is
    /// clean and every cut-off is at most 2^-100, so `significant(e, cut)` is `e` (see
    /// `dense::learn_block`). Always true when [`LearnScratch::prepare`] found every
    /// rate large, and then the cut-offs are not even computed.
    #[inline(always)]
    pub(crate) fn may_skip_cutoff(&self, cut: &[f32]) -> bool {
        self.no_cut || self.clean && cut.iter().all(|&c| c <= TRACE_FLOOR)
    }

    /// The rates a_j = (α·R')·M_j, and the cut-offs 2^-126/|a_j| unless `clean` (every e
    /// 0 or at least 2^-100 in magnitude) and every |a_j| ≥ 2^-26: then every cut-off is at
    /// most 2^-100 (2^-126/2^-26 = 2^-100 exactly, and rounding is monotone), so no block
    /// reads them, and one division per feature is saved.
    #[inline(always)]
    pub(crate) fn prepare(&mut self, m: &[f32], alpha_r: f32, clean: bool) {
        let mut large = true;
        for (a, &mj) in self.rate.iter_mut().zip(m) {
            *a = rate(alpha_r, mj); // eq. 24
            large &= a.abs() >= LARGE_RATE;
        }
        self.clean = clean;
        self.no_cut = clean && large;
        if !self.no_cut {
            for (c, &a) in self.cut.iter_mut().zip(&self.rate[..self.n]) {
                *c = cutoff(a);
            }
        }
    }
}

/// The reciprocals of the column sums a pass left in `scratch`; returns whether a
/// column summed to 0 (its inverse is then 0).
#[inline(always)]
pub(crate) fn finish(scratch: &mut LearnScratch) -> bool {
    invert(&mut scratch.colsum[..scratch.n])
}

/// `s ← 1/s` in place (0 stays 0); returns whether any `s` was 0.
#[inline(always)]
fn invert(sums: &mut [f32]) -> bool {
    let mut any_zero = false;
    for s in sums.iter_mut() {
        any_zero |= *s == 0.0;
        *s = reciprocal(*s); // eq. 12
    }
    any_zero
}
