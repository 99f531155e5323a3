//! Weight solidification (eq. 21-23): features that keep earning positive internal
//! reinforcement lose plasticity, so what they learned is not overwritten.

/// Eq. 21-22: `R̄_j ← R̄_j + max(R', 0)·g_j`; eq. 23: `M_j = exp(-accum_rate·R̄_j)`.
///
/// `modulation` caches M. It changes only where R̄ changes (R' > 0 and g_j ≠ 0), so only
/// those entries are recomputed; the cache equals eq. 23 applied to every j.
/// `act_prev` lists the non-zero entries of `g_prev` (the others add nothing).
#[inline(always)]
pub(crate) fn accumulate(
    solid: &mut [f32],
    modulation: &mut [f32],
    g_prev: &[f32],
    act_prev: &[u32],
    r_internal: f32,
    accum_rate: f32,
) {
    let r_pos = r_internal.max(0.0); // eq. 22
    if r_pos == 0.0 {
        return; // R̄ += 0·g changes nothing
    }
    for &j in act_prev {
        let j = j as usize;
        solid[j] += r_pos * g_prev[j];
        modulation[j] = plasticity(solid[j], accum_rate);
    }
}

/// The smallest plasticity: 2^-100. SPEC 1.2 requires `0 < M_j ≤ 1`, but eq. 23 in f32
/// reaches subnormals once `accum_rate·R̄_j > 87` and 0 past 103 (a long run of a
/// well-used feature gets there). M is held at this floor instead, which keeps the
/// invariant and keeps subnormals off the hot path; such a feature is frozen either way.
pub const MIN_PLASTICITY: f32 = 7.888_609e-31;

/// Eq. 23 for one unit, floored at [`MIN_PLASTICITY`].
#[inline(always)]
pub(crate) fn plasticity(solid: f32, accum_rate: f32) -> f32 {
    libm::expf(-accum_rate * solid).max(MIN_PLASTICITY)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_positive_internal_reinforcement_solidifies() {
        let mut s = [0.0, 1.0];
        let mut m = [1.0, plasticity(1.0, 0.05)];
        accumulate(&mut s, &mut m, &[0.5, 0.0], &[0], -0.3, 0.05);
        assert_eq!(s, [0.0, 1.0]);
        accumulate(&mut s, &mut m, &[0.5, 0.0], &[0], 0.4, 0.05);
        assert_eq!(s, [0.2, 1.0]);
        assert_eq!(m[0], libm::expf(-0.05 * 0.2));
        assert_eq!(m[1], libm::expf(-0.05));
        assert_eq!(plasticity(1.0e6, 0.05), MIN_PLASTICITY);
    }
}
