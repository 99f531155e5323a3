//! The learning rule of MODEL.md §1.2, one scalar function per equation, the formula in
//! its doc comment. The passes in `kernel` (dense blocks, packed slots, W' action-major)
//! call these functions for every synapse or feature; the AVX-512 passes, which cannot,
//! name the function each operation mirrors and are tested against it bit for bit.
//!
//! | module | equations |
//! |---|---|
//! | [`projection`] | net input and votes (eq. 1, 4), masks and initial weights (eq. 6-7) |
//! | [`activation`] | sliding threshold and non-linearity (A.1-A.2) |
//! | [`lwta`] | local winners (eq. 2) and contrast enhancement (eq. 3) |
//! | [`hebbian`] | the update of W and W' (eq. 24-25) and their normalisation (eq. 12-13) |
//! | [`eligibility`] | the traces e and e' (eq. 14-15) and the subnormal floor |
//! | [`predictor`] | internal reinforcement (eq. 20) and the TD predictor (B.5, B.7, B.8) |
//! | [`solidification`] | R̄ and the plasticity M (eq. 21-23) |
//! | [`exp`] | eq. 23's exponential, libm's `expf` without branches (vectorises) |

pub(crate) mod activation;
pub(crate) mod eligibility;
pub(crate) mod exp;
pub(crate) mod hebbian;
pub(crate) mod lwta;
pub(crate) mod predictor;
pub(crate) mod projection;
pub(crate) mod solidification;

/// Feature `j` as an index below `last + 1`: `j` is one by construction (an entry of an
/// active list or a permutation, checked in debug builds), and the `min` (one
/// instruction, a no-op) lets the compiler drop the bounds checks and their branches
/// from the loops that index with it.
#[inline(always)]
pub(crate) fn within(j: u32, last: usize) -> usize {
    debug_assert!(j as usize <= last, "feature {j} beyond {last}");
    (j as usize).min(last)
}
