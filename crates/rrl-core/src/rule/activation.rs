//! The feature detectors' non-linearity with its sliding threshold (Appendix A).

/// `x^scale` for `x` in (0, 1). Integer exponents 1..=4 (the paper's is 4) are computed
/// by repeated multiplication, which is deterministic, within 2 ulp of the exact power and
/// about ten times faster than `powf`; any other exponent goes through `libm::powf`.
#[inline(always)]
pub(crate) fn power(x: f32, scale: f32) -> f32 {
    match scale {
        1.0 => x,
        2.0 => x * x,
        3.0 => x * x * x,
        4.0 => {
            let x2 = x * x;
            x2 * x2
        }
        _ => libm::powf(x, scale),
    }
}

/// A.2 for one unit: `θ_j = max(max_z_j, Z_j) - offset` (the current Z_j counts
/// towards its own threshold).
#[inline(always)]
pub(crate) fn threshold(max_z: f32, z: f32, offset: f32) -> f32 {
    larger(max_z, z) - offset
}

/// `max(m, z)` as a compare and select: `z` when it is greater, else `m` (both finite:
/// Z is checked before A.1-A.2, and max_z is a state invariant). `f32::max` would also
/// handle NaN, at two more instructions per vector, and leaves open which of +0 and -0
/// it returns; this keeps `m` on a tie, so max_z changes only for a greater Z.
#[inline(always)]
fn larger(m: f32, z: f32) -> f32 {
    if z > m { z } else { m }
}

/// A.1 for one unit, the paper's h_j: `F_j = 0` if `Z_j ≤ 0`, `F_j = Z_j` if
/// `Z_j ≥ θ_j`, else `F_j = θ_j·(Z_j/θ_j)^scale`, which `below` computes (called only
/// on that branch).
#[inline(always)]
pub(crate) fn activity(z: f32, theta: f32, below: impl FnOnce() -> f32) -> f32 {
    if z <= 0.0 {
        0.0
    } else if z >= theta {
        z
    } else {
        below()
    }
}

/// A.2 then A.1 for every unit ([`threshold`], [`activity`]): `θ_j = max(max_z_j, Z_j) - offset`;
/// `F_j = 0` if `Z_j ≤ 0`, `F_j = Z_j` if `Z_j ≥ θ_j`, else `F_j = θ_j·(Z_j/θ_j)^scale`.
///
/// `max_z` is only read here; [`raise_threshold`] stores the new maxima once the step
/// is known to succeed. When `θ_j ≤ 0` every positive `Z_j` is at or above the
/// threshold, so the power branch only ever sees `0 < Z_j/θ_j < 1`.
///
/// For the integer exponents of [`power`] the three branches are computed for every
/// unit and one is selected (the loop vectorises; the unused values are discarded, so
/// the result is the branch's); other exponents call `powf` only where it is needed.
#[inline(always)]
pub(crate) fn activate(z: &[f32], max_z: &[f32], f: &mut [f32], offset: f32, scale: f32) {
    match scale {
        1.0 => select(z, max_z, f, offset, |x| x),
        2.0 => select(z, max_z, f, offset, |x| x * x),
        3.0 => select(z, max_z, f, offset, |x| x * x * x),
        4.0 => select(z, max_z, f, offset, |x| {
            let x2 = x * x;
            x2 * x2
        }),
        _ => {
            for ((&zj, &mz), fj) in z.iter().zip(max_z).zip(f.iter_mut()) {
                let theta = threshold(mz, zj, offset); // A.2
                *fj = activity(zj, theta, || theta * power(zj / theta, scale)); // A.1
            }
        }
    }
}

/// [`activate`] with a cheap power: all branches computed, one selected.
#[inline(always)]
fn select(z: &[f32], max_z: &[f32], f: &mut [f32], offset: f32, pow: impl Fn(f32) -> f32) {
    for ((&zj, &mz), fj) in z.iter().zip(max_z).zip(f.iter_mut()) {
        let theta = threshold(mz, zj, offset); // A.2
        let below = theta * pow(zj / theta); // computed for every unit, so it vectorises
        *fj = activity(zj, theta, || below); // A.1
    }
}

/// A.2's running maximum: `max_z_j ← max(max_z_j, Z_j)`.
#[inline(always)]
pub(crate) fn raise_threshold(max_z: &mut [f32], z: &[f32]) {
    for (mz, &zj) in max_z.iter_mut().zip(z) {
        *mz = larger(*mz, zj);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_branches_of_a1_by_hand() {
        // max_z = [0.5, 0, 0.5]; z = [0.2, -0.1, 0.47]; offset 0.05, scale 4.
        let mut max_z = [0.5, 0.0, 0.5];
        let mut f = [9.0; 3];
        activate(&[0.2, -0.1, 0.47], &max_z, &mut f, 0.05, 4.0);
        raise_threshold(&mut max_z, &[0.2, -0.1, 0.47]);
        // θ = 0.45: 0.45·(0.2/0.45)^4 = 0.017558299
        assert!((f[0] - 0.017_558_3).abs() < 1e-7, "{}", f[0]);
        assert_eq!(f[1], 0.0);
        assert_eq!(f[2], 0.47);
        assert_eq!(max_z, [0.5, 0.0, 0.5]);
    }

    #[test]
    fn a_new_maximum_raises_the_threshold_and_passes_linearly() {
        let mut max_z = [0.1];
        let mut f = [0.0];
        activate(&[0.3], &max_z, &mut f, 0.05, 4.0);
        raise_threshold(&mut max_z, &[0.3]);
        assert_eq!((max_z[0], f[0]), (0.3, 0.3));
    }

    #[test]
    fn integer_powers_match_powf_closely() {
        for &x in &[0.01f32, 0.3, 0.77, 0.999] {
            for s in 1..=4 {
                let exact = libm::powf(x, s as f32);
                assert!((power(x, s as f32) - exact).abs() <= 2.0 * f32::EPSILON * exact);
            }
        }
        assert_eq!(power(0.5, 2.5), libm::powf(0.5, 2.5));
    }
}
