//! The two passes of the packed layout (`packed`) written for AVX2, for up to 32
//! inputs: each lane's input is taken from the inputs held in up to four 8-lane
//! registers, with one `vpermps` (`_mm256_permutevar8x32_ps`) per register and
//! `vblendvps` on bits 3 and 4 of the index to pick among them, where the portable
//! passes index memory (AVX2's `vgatherdps`, slow on every AVX2 CPU). The paper's 22
//! inputs take three registers: three permutes and two blends per 8 lanes. A slot of
//! 16 features is two 8-lane halves, run one after the other with their own sums.
//!
//! Eq. 1's pass (`net_input`) keeps what it looked up (`looked`) and, in the next
//! step, applies the pending eq. 14 from it; eq. 24's pass (`learn`) then looks
//! nothing up. It looks the trace's inputs up itself only when eq. 1's pass could not
//! apply the trace. This module holds what both passes share.
//!
//! Intrinsics cannot call the scalar functions of `rule`, so each operation here names
//! the one it mirrors, and does what that function does, lane by lane: the same
//! products, sums, flushes and cut-offs in the same order, with no fused
//! multiply-add (FMA is not enabled). `tests` compares these passes with the portable
//! ones of `packed` (which call the `rule` functions) bit for bit on random blocks,
//! and `simd`'s test compares whole runs across kernels and layouts.
//!
//! | operation here | mirrors |
//! |---|---|
//! | `w·(1/s_j)`, then `flushed(.., false)` | `rule::hebbian::normalize` (eq. 12) |
//! | `acc + w·x` | `rule::projection::accumulate` (eq. 1) |
//! | `flushed(κ·e + (c_i·G_j)·w, .., true)` | `rule::eligibility::trace` (eq. 14) |
//! | `a_j·(e & (|e| ≥ cut))` | `a_j·rule::hebbian::significant(e, cut)` |
//! | `max(w + a_j·e, 0)` | `rule::hebbian::update` (eq. 24) |
#![allow(unsafe_code)]

use core::arch::x86_64::{
    __m256, __m256i, _CMP_LT_OQ, _mm256_and_ps, _mm256_andnot_ps, _mm256_blendv_ps,
    _mm256_castsi256_ps, _mm256_cmp_ps, _mm256_load_ps, _mm256_load_si256, _mm256_loadu_ps,
    _mm256_permutevar8x32_ps, _mm256_set1_epi32, _mm256_slli_epi32, _mm256_storeu_ps,
};

use crate::kernel::blocks::{load_n, store_n};
use crate::kernel::packed::{SLOT_FEATURES, Slot};
use crate::kernel::simd::Kernel;

/// Inputs a table of four registers holds.
pub(crate) const MAX_INPUTS: usize = 32;

/// Lanes of one register.
pub(super) const LANES: usize = 8;

/// `x` (at most 32 values) as four registers, zero-padded.
#[target_feature(enable = "avx2")]
pub(super) fn table(x: &[f32]) -> [__m256; 4] {
    let mut t = [0.0f32; MAX_INPUTS];
    let n = x.len().min(MAX_INPUTS);
    t[..n].copy_from_slice(&x[..n]);
    // SAFETY: `t` holds 32 f32, so the four 8-lane loads are in bounds.
    unsafe {
        [
            _mm256_loadu_ps(t.as_ptr()),
            _mm256_loadu_ps(t.as_ptr().add(LANES)),
            _mm256_loadu_ps(t.as_ptr().add(2 * LANES)),
            _mm256_loadu_ps(t.as_ptr().add(3 * LANES)),
        ]
    }
}

/// `x[idx]` lane by lane from the table (`rule`'s plain `x[i]`): `T` registers of it
/// are read (1 for at most 8 inputs, ..., 4 for at most 32). `vblendvps` takes the
/// sign bit, so bit 3 of the index (which of a pair of registers) is shifted there
/// for the first blends and bit 4 (which pair) for the last.
#[target_feature(enable = "avx2")]
pub(super) fn lookup<const T: usize>(t: &[__m256; 4], idx: __m256i) -> __m256 {
    let p0 = _mm256_permutevar8x32_ps(t[0], idx);
    if T == 1 {
        return p0;
    }
    let bit3 = _mm256_castsi256_ps(_mm256_slli_epi32::<28>(idx));
    let lo = _mm256_blendv_ps(p0, _mm256_permutevar8x32_ps(t[1], idx), bit3);
    if T == 2 {
        return lo;
    }
    let bit4 = _mm256_castsi256_ps(_mm256_slli_epi32::<27>(idx));
    let hi = if T == 3 {
        _mm256_permutevar8x32_ps(t[2], idx)
    } else {
        let p2 = _mm256_permutevar8x32_ps(t[2], idx);
        _mm256_blendv_ps(p2, _mm256_permutevar8x32_ps(t[3], idx), bit3)
    };
    _mm256_blendv_ps(lo, hi, bit4)
}

/// Half `h` (0 or 1) of an array of 16 as a vector.
#[target_feature(enable = "avx2")]
pub(super) fn half(a: &[f32; SLOT_FEATURES], h: usize) -> __m256 {
    // SAFETY: `a` holds 16 f32 and `h` < 2, so the 8-lane load is in bounds.
    unsafe { _mm256_loadu_ps(a.as_ptr().add(h * LANES)) }
}

/// Block `b` of a per-position array (16 lanes) as two registers: read in place when
/// the block is whole, else through `load_n` (0 past the end).
#[target_feature(enable = "avx2")]
pub(super) fn load_block(v: &[f32], b: usize) -> [__m256; 2] {
    let j0 = b * SLOT_FEATURES;
    match v.get(j0..j0 + SLOT_FEATURES) {
        // SAFETY: `full` holds 16 f32: two 8-lane loads at offsets 0 and 8.
        Some(full) => unsafe {
            let at = full.as_ptr();
            [_mm256_loadu_ps(at), _mm256_loadu_ps(at.add(LANES))]
        },
        None => {
            let a = load_n::<SLOT_FEATURES>(v, b);
            [half(&a, 0), half(&a, 1)]
        }
    }
}

/// Two registers into block `b` of a per-position array: in place when the block is
/// whole, else through `store_n` (the lanes past the end dropped).
#[target_feature(enable = "avx2")]
pub(super) fn store_block(v: &mut [f32], b: usize, x: [__m256; 2]) {
    let j0 = b * SLOT_FEATURES;
    match v.get_mut(j0..j0 + SLOT_FEATURES) {
        // SAFETY: `full` holds 16 f32: two 8-lane stores at offsets 0 and 8.
        Some(full) => unsafe {
            let at = full.as_mut_ptr();
            _mm256_storeu_ps(at, x[0]);
            _mm256_storeu_ps(at.add(LANES), x[1]);
        },
        None => store_n::<SLOT_FEATURES>(v, b, &to_array(x)),
    }
}

/// Half `h` of the slot's W, e and input indices.
#[target_feature(enable = "avx2")]
pub(super) fn load_half(s: &Slot, h: usize) -> (__m256, __m256, __m256i) {
    debug_assert!(h < 2);
    // SAFETY: `Slot` is 64-byte aligned and its three arrays are 64 bytes each, at
    // offsets 0, 64 and 128; with h < 2 each 32-byte load at offset 32·h inside one of
    // them is in bounds and 32-byte aligned.
    unsafe {
        (
            _mm256_load_ps(s.w.as_ptr().add(h * LANES)),
            _mm256_load_ps(s.e.as_ptr().add(h * LANES)),
            _mm256_load_si256(s.input.as_ptr().add(h * LANES).cast()),
        )
    }
}

/// `rule::eligibility::flush` (`|x| < 2^-100` → +0) when `abs`, else
/// `rule::eligibility::flush_weight` (`x < 2^-100` → +0).
#[target_feature(enable = "avx2")]
pub(super) fn flushed(x: __m256, below: __m256, abs: bool) -> __m256 {
    let m = if abs { abs_ps(x) } else { x };
    let small = _mm256_cmp_ps::<_CMP_LT_OQ>(m, below);
    _mm256_andnot_ps(small, x)
}

/// `|x|`: the sign bit cleared (as `f32::abs`).
#[target_feature(enable = "avx2")]
pub(super) fn abs_ps(x: __m256) -> __m256 {
    _mm256_and_ps(x, _mm256_castsi256_ps(_mm256_set1_epi32(i32::MAX)))
}

/// Whether the passes here can run: the AVX2 kernel, and the inputs fit the table.
#[inline(always)]
pub(crate) fn usable(k: Kernel, n_in: usize) -> bool {
    k.has_avx2_only() && n_in <= MAX_INPUTS
}

/// Registers of the table that `n_in` inputs need (1 to 4).
#[inline(always)]
pub(super) fn tables(n_in: usize) -> usize {
    n_in.div_ceil(LANES).clamp(1, 4)
}

/// Two 8-lane registers as one array of 16.
#[target_feature(enable = "avx2")]
pub(super) fn to_array(v: [__m256; 2]) -> [f32; SLOT_FEATURES] {
    let mut out = [0.0f32; SLOT_FEATURES];
    // SAFETY: `out` holds 16 f32: two 8-lane stores at offsets 0 and 8.
    unsafe {
        _mm256_storeu_ps(out.as_mut_ptr(), v[0]);
        _mm256_storeu_ps(out.as_mut_ptr().add(LANES), v[1]);
    }
    out
}

mod learn;
mod net_input;

pub(crate) use learn::try_learn;
pub(crate) use net_input::try_net_input;

#[cfg(all(test, feature = "std"))]
mod tests;
