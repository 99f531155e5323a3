//! Weight solidification (eq. 21-23): features that keep earning positive internal
//! reinforcement lose plasticity, so what they learned is not overwritten
//! (MODEL.md §1.2 step 7.3).

use super::{exp, within};

/// Eq. 21-22 for one feature: `R̄_j ← R̄_j + max(R', 0)·g_j`, with `r_pos = max(R', 0)`
/// (eq. 22's thresh) and `g` the previous step's G_j.
#[inline(always)]
pub(crate) fn accumulated(solid: f32, r_pos: f32, g: f32) -> f32 {
    solid + r_pos * g
}

/// Eq. 21-22 ([`accumulated`]) for every active feature; eq. 23: `M_j = exp(-accum_rate·R̄_j)`.
///
/// `modulation` caches M. It changes only where R̄ changes (R' > 0 and g_j ≠ 0), so only
/// those entries are recomputed; the cache equals eq. 23 applied to every j.
/// `act_prev` lists the non-zero entries of `g_prev` (the others add nothing). The
/// active features go eight at a time ([`accumulate_lanes`]), so that eq. 23's
/// exponential runs as one vector ([`exp::exp_neg`]) instead of eight calls.
///
/// The features whose M took a new value go to `moved` (as long as `modulation`);
/// returns how many. Past eq. 23's floor R̄ still grows but M stays, so in a long
/// run few do, and the packed layout's copy of M in its order moves only those.
#[inline(always)]
pub(crate) fn accumulate(
    solid: &mut [f32],
    modulation: &mut [f32],
    g_prev: &[f32],
    act_prev: &[u32],
    r_internal: f32,
    accum_rate: f32,
    moved: &mut [u32],
) -> usize {
    let r_pos = r_internal.max(0.0); // eq. 22
    if r_pos == 0.0 {
        return 0; // R̄ += 0·g changes nothing
    }
    let mut n_moved = 0;
    let (lanes, tail) = act_prev.as_chunks::<LANES>();
    for js in lanes {
        let new = accumulate_lanes(solid, modulation, g_prev, js, LANES, r_pos, accum_rate);
        record(js, new, moved, &mut n_moved);
    }
    // The last few in one more vector, its spare lanes repeating a real feature that
    // they leave alone.
    if let Some(&first) = tail.first() {
        let mut js = [first; LANES];
        js[..tail.len()].copy_from_slice(tail);
        let n = tail.len();
        let new = accumulate_lanes(solid, modulation, g_prev, &js, n, r_pos, accum_rate);
        record(&js, new, moved, &mut n_moved);
    }
    n_moved
}

/// Appends to `moved[..*n]` the features of `js` whose lane is `new`.
#[inline(always)]
fn record(js: &[u32; LANES], new: [bool; LANES], moved: &mut [u32], n: &mut usize) {
    for (&j, new) in js.iter().zip(new) {
        if let (true, Some(slot)) = (new, moved.get_mut(*n)) {
            *slot = j;
            *n += 1;
        }
    }
}

/// Active features taken together by [`accumulate`].
const LANES: usize = 8;

/// [`accumulate`] for the active features `js[..n]`, all distinct: eq. 21-22 for
/// each, then eq. 23 for all eight lanes at once where any R̄ changed and is not past
/// the floor (the same values as [`plasticity`], lane by lane; tested). The lanes
/// from `n` on change nothing. Returns which lanes' M took a new value.
#[inline(always)]
fn accumulate_lanes(
    solid: &mut [f32],
    modulation: &mut [f32],
    g_prev: &[f32],
    js: &[u32; LANES],
    n: usize,
    r_pos: f32,
    accum_rate: f32,
) -> [bool; LANES] {
    // Indexed through `within` (a feature by construction), below all three lengths.
    let len = solid.len().min(modulation.len()).min(g_prev.len());
    let (Some(last), solid, modulation, g_prev) = (
        len.checked_sub(1),
        &mut solid[..len],
        &mut modulation[..len],
        &g_prev[..len],
    ) else {
        return [false; LANES];
    };
    let (mut x, mut changed) = ([0.0f32; LANES], [false; LANES]);
    let lanes = js.iter().zip(&mut x).zip(&mut changed).enumerate();
    for (l, ((&j, x), changed)) in lanes {
        let j = within(j, last);
        let before = solid[j];
        let after = accumulated(before, r_pos, g_prev[j]);
        if l < n {
            solid[j] = after;
            *changed = after != before;
        }
        *x = accum_rate * after;
    }
    // Past the floor (also +inf: R̄ is finite, the product may not be) M is the floor.
    let needs_exp =
        (x.iter().zip(&changed)).fold(false, |a, (&x, &c)| a | (c & (x <= FLOORED_BEYOND)));
    let m = match needs_exp {
        true => plasticity_lanes(&x),
        false => [MIN_PLASTICITY; LANES],
    };
    let mut new = [false; LANES];
    for (((&j, &m), &changed), new) in js.iter().zip(&m).zip(&changed).zip(&mut new) {
        if changed {
            let before = core::mem::replace(&mut modulation[within(j, last)], m);
            *new = before.to_bits() != m.to_bits();
        }
    }
    new
}

/// Eq. 23 with the floor ([`plasticity`]'s values) for eight exponents `x = accum_rate·R̄`
/// at once, as one vector: the exponential is taken of `min(x, 70)` in every lane and
/// the floored lanes replaced after, with no branch (a lane that skipped it would
/// keep the loop scalar).
#[inline(always)]
fn plasticity_lanes(x: &[f32; LANES]) -> [f32; LANES] {
    let mut m = [MIN_PLASTICITY; LANES];
    for (m, &x) in m.iter_mut().zip(x) {
        let e = exp::exp_neg(x.min(FLOORED_BEYOND)); // kept in [0, 70]
        let e = if e > MIN_PLASTICITY {
            e
        } else {
            MIN_PLASTICITY
        }; // e.max(floor), e not NaN
        *m = if x > FLOORED_BEYOND {
            MIN_PLASTICITY
        } else {
            e
        };
    }
    m
}

/// The smallest plasticity: 2^-100. MODEL.md §1.2 requires `0 < M_j ≤ 1`, but eq. 23 in f32
/// reaches subnormals once `accum_rate·R̄_j > 87` and 0 past 103 (a long run of a
/// well-used feature gets there). M is held at this floor instead, which keeps the
/// invariant and keeps subnormals off the hot path; such a feature is frozen either way.
pub const MIN_PLASTICITY: f32 = 7.888_609e-31;

/// Beyond this exponent eq. 23 is below [`MIN_PLASTICITY`]: `exp(-70) < 4·10^-31 < 2^-100`.
/// It is also where [`exp::exp_neg`] stops being libm's, which the lanes rely on.
const FLOORED_BEYOND: f32 = exp::EXACT_UP_TO;

/// Eq. 23 for one unit, floored at [`MIN_PLASTICITY`].
///
/// Where `exp` would be below the floor anyway, the floor is returned without calling
/// it: `libm::expf` computes an f32 subnormal on its way to an underflowing result,
/// which costs ~100 cycles on x86. The result is the same.
#[inline]
pub(crate) fn plasticity(solid: f32, accum_rate: f32) -> f32 {
    let x = accum_rate * solid;
    if x > FLOORED_BEYOND {
        MIN_PLASTICITY
    } else {
        libm::expf(-x).max(MIN_PLASTICITY)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_positive_internal_reinforcement_solidifies() {
        let mut s = [0.0, 1.0];
        let mut m = [1.0, plasticity(1.0, 0.05)];
        let mut moved = [9; 2];
        let n = accumulate(&mut s, &mut m, &[0.5, 0.0], &[0], -0.3, 0.05, &mut moved);
        assert_eq!((s, n), ([0.0, 1.0], 0));
        let n = accumulate(&mut s, &mut m, &[0.5, 0.0], &[0], 0.4, 0.05, &mut moved);
        assert_eq!((n, moved[0]), (1, 0));
        assert_eq!(s, [0.2, 1.0]);
        assert_eq!(m[0], libm::expf(-0.05 * 0.2));
        assert_eq!(m[1], libm::expf(-0.05));
        assert_eq!(plasticity(1.0e6, 0.05), MIN_PLASTICITY);
        // Eight or more active at once give what one at a time does, floor included.
        let solid0 = [
            0.0,
            1e-30,
            0.2,
            13.7,
            69.99,
            70.0,
            70.01,
            1e6,
            f32::MAX,
            3.5,
            0.0,
        ];
        let g = [0.5, 1.0, 0.0, 0.25, 1e-3, 0.0, 0.7, 0.1, 0.9, 1.0, 0.0];
        let act: alloc::vec::Vec<u32> = (0..11).filter(|&j| g[j as usize] != 0.0).collect();
        for rate in [0.05, 1.0, 1000.0] {
            // M as eq. 23 has it, so that only a new value counts as moved.
            let m0 = solid0.map(|r| plasticity(r, rate));
            let (mut s8, mut m8, mut moved8) = (solid0, m0, [0; 11]);
            let n8 = accumulate(&mut s8, &mut m8, &g, &act, 0.7, rate, &mut moved8);
            let (mut s1, mut m1, mut moved1) = (solid0, m0, alloc::vec::Vec::new());
            for &j in &act {
                let mut one = [0];
                let n = accumulate(&mut s1, &mut m1, &g, &[j], 0.7, rate, &mut one);
                moved1.extend_from_slice(&one[..n]);
            }
            assert_eq!(s8, s1);
            assert_eq!(m8.map(f32::to_bits), m1.map(f32::to_bits), "rate {rate}");
            // Moved: exactly the features whose M took a new value.
            let differ =
                (0..11u32).filter(|&j| m8[j as usize].to_bits() != m0[j as usize].to_bits());
            assert_eq!(&moved8[..n8], &differ.collect::<alloc::vec::Vec<_>>()[..]);
            assert_eq!(&moved8[..n8], &moved1[..], "rate {rate}");
        }
        // The short cut returns what eq. 23 with the floor gives.
        for x in [69.0f32, 69.5, 70.0, 70.001, 80.0, 87.5, 104.0] {
            assert_eq!(
                plasticity(x, 1.0),
                libm::expf(-x).max(MIN_PLASTICITY),
                "{x}"
            );
        }
    }
}
