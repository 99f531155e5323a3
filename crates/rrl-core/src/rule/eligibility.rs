//! Eligibility traces of W and W' (eq. 14-15), discretised exactly over one step.
//!
//! `τ de/dt = -e + x` held over one step gives `e ← κ·e + (1-κ)·x` with `κ = exp(-1/τ)`.
//!
//! A trace decays geometrically and would spend many steps as an f32 subnormal before
//! reaching zero, and subnormal arithmetic costs about a hundred times a normal
//! operation on x86. So a trace whose magnitude falls below [`TRACE_FLOOR`] (2^-100) is
//! set to exactly 0. It then changes any weight by at most α·|R'|·2^-100 less than
//! MODEL.md §1.2's formula would: far below f32 resolution of a weight of ordinary
//! size (DEVIATIONS.md, 1).

/// Traces (e, e', W̿) smaller in magnitude than this are flushed to 0: 2^-100.
pub const TRACE_FLOOR: f32 = 7.888_609e-31;

/// `x`, or 0 when `|x| < TRACE_FLOOR`.
#[inline(always)]
pub(crate) fn flush(x: f32) -> f32 {
    if x.abs() < TRACE_FLOOR { 0.0 } else { x }
}

/// `flush` for an `x` that is not negative (a weight: ≥ +0 or -0): the same result,
/// without the `abs` (for -0, `-0 < floor` holds as `|-0| < floor` does, and both give +0).
#[inline(always)]
pub(crate) fn flush_weight(x: f32) -> f32 {
    if x < TRACE_FLOOR { 0.0 } else { x }
}

/// What eq. 14 needs besides e and W: the step's inputs, its G and κ = exp(-1/τ).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Trace<'a> {
    pub(crate) inputs: &'a [f32],
    pub(crate) g: &'a [f32],
    /// The features where G may be non-zero, ascending; G is +0.0 at every other one
    /// (a step's G never holds -0.0, eq. 3), so the packed layout moves only these.
    pub(crate) nonzero: &'a [u32],
    pub(crate) kappa: f32,
}

/// The per-input factor of eq. 14, `c_i = (1-κ)·I_i`, computed once per input row
/// (eq. 15 uses `c = 1-κ′` for the chosen action's row).
#[inline(always)]
pub(crate) fn input_factor(kappa: f32, x: f32) -> f32 {
    (1.0 - kappa) * x
}

/// Eq. 14 for one synapse: `e_ij ← κ·e_ij + (1-κ)·I_i·G_j·W_ij` (with the updated W),
/// evaluated as `flush(κ·e + (c·G_j)·W_ij)` with `c` from [`input_factor`]. Eq. 15 on
/// the chosen action's row is the same with `c = 1-κ′` and W' (MODEL.md §1.2 step 9).
#[inline(always)]
pub(crate) fn trace(e: f32, c: f32, g: f32, w: f32, kappa: f32) -> f32 {
    flush(kappa * e + c * g * w)
}

/// Eq. 15 on the rows of the actions not chosen (Â_k = 0): `e'_jk ← flush(κ′·e'_jk)`;
/// likewise eq. 14 on the row of an input that is 0 (`kernel::dense` shows it is the
/// same bits as [`trace`] with `c = 0`).
#[inline(always)]
pub(crate) fn decay(e: f32, kappa: f32) -> f32 {
    flush(kappa * e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_step_by_hand() {
        // κ = 0.5, I_i = 2, G_j = 0.6, W_ij = 0.5: 0.5·0.2 + (0.5·2)·0.6·0.5.
        assert_eq!(trace(0.2, 0.5 * 2.0, 0.6, 0.5, 0.5), 0.1 + 0.3);
        assert_eq!(trace(0.4, 0.5 * 2.0, 0.0, 0.5, 0.5), 0.2);
    }

    #[test]
    fn a_trace_decaying_below_the_floor_becomes_zero() {
        assert_eq!(trace(2.0 * TRACE_FLOOR, 0.5, 0.0, 1.0, 0.367_879_4), 0.0);
        for w in [0.0, -0.0, TRACE_FLOOR, 0.5 * TRACE_FLOOR, 1.0, f32::MAX] {
            assert_eq!(flush_weight(w).to_bits(), flush(w).to_bits());
        }
        assert_eq!(flush(-TRACE_FLOOR), -TRACE_FLOOR);
    }
}
