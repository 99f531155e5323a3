//! The inputs each row of the packed layout looked up in the last eq. 1 pass, kept for
//! the next step's eq. 14.
//!
//! Eq. 14 of a step (MODEL.md §1.2 step 9) is left pending (`deferred`) and needs, for
//! each synapse, the same input I_i that eq. 1 of that step read for it. The AVX2 pass
//! of eq. 1 (`packed_avx2`) finds those inputs with permutes and blends, seven
//! operations per 8 lanes, and keeps the results here; the next step's eq. 1 pass then
//! applies the pending eq. 14 from them as it passes over W and e, instead of eq. 24's
//! pass looking every input up again. What is kept is the inputs themselves, I_i lane
//! by lane, so eq. 14 computes `(1-κ)·I_i` per lane, the same multiply as
//! `rule::eligibility::input_factor`: the bits are the same.
//!
//! The rows are kept with the inputs they came from, and used only for a pending trace
//! over exactly those inputs (bit for bit), whatever ran in between.

use alloc::vec::Vec;

use crate::kernel::packed::SLOT_FEATURES;
use crate::{Error, memory};

/// The previous step's eq. 14, for the AVX2 eq. 1 pass to apply on its way: its G by
/// position and κ; the inputs are those [`Looked`] holds (the caller checks). Only
/// x86-64 has that pass.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(crate) struct PendingTrace<'a> {
    pub(crate) g: &'a [f32],
    pub(crate) kappa: f32,
}

/// One row's looked-up inputs, aligned as a `Slot` is.
#[repr(C, align(64))]
#[derive(Debug, Clone, Copy)]
pub(crate) struct Row(pub(crate) [f32; SLOT_FEATURES]);

/// The rows' looked-up inputs and the inputs they came from (module docs).
#[derive(Debug, Clone)]
pub(crate) struct Looked {
    rows: Vec<Row>,
    /// The inputs of the pass that wrote `rows`.
    of: Vec<f32>,
    /// Whether `rows` were written from `of` (false until a pass writes them all).
    valid: bool,
}

impl Looked {
    /// Room for `rows` rows of `n_in` inputs, holding nothing yet.
    pub(crate) fn new(rows: usize, n_in: usize) -> Result<Self, Error> {
        Ok(Self {
            rows: memory::filled(Row([0.0; SLOT_FEATURES]), rows, memory::SYNAPSES_IN)?,
            of: memory::filled(0.0, n_in, "n_inputs")?,
            valid: false,
        })
    }

    /// Rows held.
    #[inline(always)]
    pub(crate) fn n_rows(&self) -> usize {
        self.rows.len()
    }

    /// Whether the rows hold the lookups of exactly `inputs` (bit for bit).
    #[inline(always)]
    pub(crate) fn holds(&self, inputs: &[f32]) -> bool {
        let same = |(a, b): (&f32, &f32)| a.to_bits() == b.to_bits();
        self.valid
            && self.of.len() == inputs.len()
            && self.of.iter().zip(inputs).fold(true, |ok, p| ok & same(p))
    }

    /// The rows, to be rewritten from `inputs` by a pass over all of them.
    #[inline(always)]
    pub(crate) fn rewrite(&mut self, inputs: &[f32]) -> &mut [Row] {
        self.valid = self.of.len() == inputs.len();
        if self.valid {
            self.of.copy_from_slice(inputs);
        }
        &mut self.rows
    }

    /// A pass that does not keep its lookups ran: the rows no longer hold them.
    #[inline(always)]
    pub(crate) fn forget(&mut self) {
        self.valid = false;
    }
}

/// A cache of what the weights' own inputs give, not state: two networks in the same
/// state are equal whatever their caches hold.
impl PartialEq for Looked {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}
