//! The normalised Hebbian update of W and W' (MODEL.md §1.2 steps 7.4-7.5): eq. 24-25,
//! then the normalisation of eq. 12-13, one synapse or one feature at a time.
//!
//! Normalisation multiplies by the reciprocal of the sum: one division per column
//! instead of one per synapse, within 1 ulp of a division (DEVIATIONS.md, 5); a weight
//! that falls below 2^-100 is flushed to 0 like the traces (`eligibility`).

use super::eligibility::flush_weight;

/// The rate of feature j in eq. 24-25: `a_j = (α·R')·M_j` (α′ for W'), the first
/// factor computed once per step.
#[inline(always)]
pub(crate) fn rate(alpha_r: f32, m: f32) -> f32 {
    alpha_r * m
}

/// Eq. 24 (eq. 25 for W'): `W_ij ← max(0, W_ij + a_j·e_ij)`, with `a_j` from [`rate`]
/// and `e` passed through [`significant`] where the pass needs it.
#[inline(always)]
pub(crate) fn update(w: f32, rate: f32, e: f32) -> f32 {
    (w + rate * e).max(0.0)
}

/// Eq. 12's factor for column j (eq. 13's for row j of W'): `1/s_j`, with
/// `s_j = Σ_i W_ij` after [`update`]; 0 for a column that summed to 0 (it is reset
/// with [`super::projection::uniform`] instead).
#[inline(always)]
pub(crate) fn reciprocal(s: f32) -> f32 {
    if s == 0.0 { 0.0 } else { 1.0 / s }
}

/// Eq. 12 (eq. 13): `W_ij ← W_ij/s_j`, evaluated as `flush(W_ij·(1/s_j))` with
/// `inv = 1/s_j` from [`reciprocal`].
#[inline(always)]
pub(crate) fn normalize(w: f32, inv: f32) -> f32 {
    flush_weight(w * inv)
}

/// The smallest normal f32, 2^-126.
const SUBNORMAL: f32 = f32::MIN_POSITIVE;

/// 2^-26: a rate at least this large has a [`cutoff`] of at most 2^-100.
pub(crate) const LARGE_RATE: f32 = f32::from_bits((127 - 26) << 23);

/// The |e| below which `a·e` would be an f32 subnormal: `2^-126/|a|` (+inf for
/// `a = 0`: every e is then insignificant).
#[inline(always)]
pub(crate) fn cutoff(rate: f32) -> f32 {
    SUBNORMAL / rate.abs()
}

/// `e`, or 0 when `|a·e|` would be below 2^-126 (`cut` from [`cutoff`]).
///
/// Such a product cannot change a stored weight: weights are 0 or at least 2^-100
/// (see `flush`), and adding less than 2^-126 to a weight of 2^-100 or more rounds back
/// to it, while a product added to 0 stays below the flush level. Masking the factor
/// before the multiply keeps subnormals (slow on x86) out of the loop without
/// changing any result. (A padding lane has `cut = 0` and `e = 0`, and stays 0.)
#[inline(always)]
pub(crate) fn significant(e: f32, cut: f32) -> f32 {
    if e.abs() < cut { 0.0 } else { e }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq24_and_eq12_by_hand() {
        let a = rate(0.1 * 0.5, 0.8); // α·R' = 0.05, M = 0.8
        assert_eq!(update(0.25, a, 0.5), 0.25 + a * 0.5);
        assert_eq!(update(0.01, -1.0, 0.5), 0.0); // clipped at 0
        assert_eq!(normalize(0.5, reciprocal(2.0)), 0.25);
        assert_eq!(reciprocal(0.0), 0.0);
        assert_eq!(cutoff(LARGE_RATE), f32::from_bits((127 - 100) << 23));
        assert_eq!(significant(1e-30, cutoff(1e-9)), 0.0);
        assert_eq!(significant(0.5, cutoff(1e-9)), 0.5);
    }
}
