//! The two passes of the packed layout (`packed`) written for AVX-512, for up to 32
//! inputs: each lane's input is taken from the inputs held in two registers with one
//! permute (`vpermt2ps`), where the portable passes index memory (a gather).
//!
//! Intrinsics cannot call the scalar functions of `rule`, so each operation here names
//! the one it mirrors, and does what that function does, lane by lane: the same
//! products, sums, flushes and cut-offs in the same order, with no fused
//! multiply-add. `tests` compares these passes with the portable ones of `packed`
//! (which call the `rule` functions) bit for bit on random blocks, and `simd`'s test
//! compares whole runs across kernels; both run only on a CPU with AVX-512, and
//! otherwise pass without checking anything.
//!
//! | operation here | mirrors |
//! |---|---|
//! | `w·(1/s_j)`, then `flushed(.., false)` | `rule::hebbian::normalize` (eq. 12) |
//! | `acc + w·x` | `rule::projection::accumulate` (eq. 1) |
//! | `flushed(κ·e + (c_i·G_j)·w, .., true)` | `rule::eligibility::trace` (eq. 14) |
//! | `maskz_mul(|e| ≥ cut, a_j, e)` | `a_j·rule::hebbian::significant(e, cut)` |
//! | `max(w + a_j·e, 0)` | `rule::hebbian::update` (eq. 24) |
#![allow(unsafe_code)]

use core::arch::x86_64::{
    __m512, __m512i, _CMP_LT_OQ, _CMP_NLT_UQ, _mm512_abs_ps, _mm512_add_ps, _mm512_cmp_ps_mask,
    _mm512_load_epi32, _mm512_load_ps, _mm512_loadu_ps, _mm512_mask_mov_ps, _mm512_maskz_mul_ps,
    _mm512_max_ps, _mm512_mul_ps, _mm512_permutex2var_ps, _mm512_set1_ps, _mm512_setzero_ps,
    _mm512_store_ps, _mm512_storeu_ps,
};

use crate::kernel::blocks::{load_n, store_n};
use crate::kernel::learn_scratch::LearnScratch;
use crate::kernel::packed::{Packed, SLOT_FEATURES, Slot};
use crate::kernel::simd::Kernel;
use crate::rule::eligibility::TRACE_FLOOR;

/// Inputs a table of two registers holds.
pub(crate) const MAX_INPUTS: usize = 32;

/// `x` (at most 32 values) as two registers, zero-padded.
#[target_feature(enable = "avx512f")]
fn table(x: &[f32]) -> (__m512, __m512) {
    let mut t = [0.0f32; MAX_INPUTS];
    let n = x.len().min(MAX_INPUTS);
    t[..n].copy_from_slice(&x[..n]);
    // SAFETY: `t` holds 32 f32, so both 16-lane loads are in bounds.
    unsafe {
        (
            _mm512_loadu_ps(t.as_ptr()),
            _mm512_loadu_ps(t.as_ptr().add(SLOT_FEATURES)),
        )
    }
}

/// A 16-lane vector from an array.
#[target_feature(enable = "avx512f")]
fn vec16(a: &[f32; SLOT_FEATURES]) -> __m512 {
    // SAFETY: `a` holds 16 f32.
    unsafe { _mm512_loadu_ps(a.as_ptr()) }
}

/// The slot's W, e and input indices.
#[target_feature(enable = "avx512f")]
fn load_slot(s: &Slot) -> (__m512, __m512, __m512i) {
    // SAFETY: `Slot` is 64-byte aligned and its three arrays are 64 bytes each, at
    // offsets 0, 64 and 128, so each aligned 64-byte load is in bounds and aligned.
    unsafe {
        (
            _mm512_load_ps(s.w.as_ptr()),
            _mm512_load_ps(s.e.as_ptr()),
            _mm512_load_epi32(s.input.as_ptr().cast()),
        )
    }
}

/// `rule::eligibility::flush` (`|x| < 2^-100` → 0) when `abs`, else
/// `rule::eligibility::flush_weight` (`x < 2^-100` → 0).
#[target_feature(enable = "avx512f")]
fn flushed(x: __m512, below: __m512, abs: bool) -> __m512 {
    let m = if abs { _mm512_abs_ps(x) } else { x };
    let small = _mm512_cmp_ps_mask::<_CMP_LT_OQ>(m, below);
    _mm512_mask_mov_ps(x, small, _mm512_setzero_ps())
}

/// Whether the passes here can run: the AVX-512 kernel, and the inputs fit the table.
#[inline(always)]
pub(crate) fn usable(k: Kernel, p: &Packed) -> bool {
    k.has_avx512() && p.n_in() <= MAX_INPUTS
}

/// `packed::net_input` through [`net_input`] when [`usable`]; returns whether it ran.
#[inline(always)]
pub(crate) fn try_net_input(
    k: Kernel,
    p: &mut Packed,
    inv: Option<&[f32]>,
    inputs: &[f32],
    z: &mut [f32],
) -> bool {
    let ok = usable(k, p);
    if ok {
        // SAFETY: the kernel is AVX-512 only when the CPU has AVX-512 F (`Kernel::detect`).
        unsafe { net_input(p, inv, inputs, z) };
    }
    ok
}

/// `packed::learn` through [`learn`] when [`usable`]; returns whether it ran.
#[inline(always)]
pub(crate) fn try_learn(
    k: Kernel,
    p: &mut Packed,
    trace: bool,
    c: &[f32],
    g: &[f32],
    kappa: f32,
    scratch: &mut LearnScratch,
) -> bool {
    let ok = usable(k, p);
    // SAFETY: as in `try_net_input`.
    match (ok, trace) {
        (true, true) => unsafe { learn::<true>(p, c, g, kappa, scratch) },
        (true, false) => unsafe { learn::<false>(p, c, g, kappa, scratch) },
        _ => {}
    }
    ok
}

/// `packed::net_input` for at most [`MAX_INPUTS`] inputs (callers check).
#[target_feature(enable = "avx512f")]
fn net_input(p: &mut Packed, inv: Option<&[f32]>, inputs: &[f32], z: &mut [f32]) {
    let (lo, hi) = table(inputs);
    let floor = _mm512_set1_ps(TRACE_FLOOR);
    for b in 0..p.nb() {
        let mut acc = _mm512_setzero_ps();
        let inv_b = inv.map(|v| vec16(&load_n::<SLOT_FEATURES>(v, b)));
        for s in p.block_mut(b) {
            let (mut w, _, idx) = load_slot(s);
            if let Some(inv_b) = inv_b {
                w = flushed(_mm512_mul_ps(w, inv_b), floor, false); // hebbian::normalize
                // SAFETY: aligned and in bounds, as in `load_slot`.
                unsafe { _mm512_store_ps(s.w.as_mut_ptr(), w) };
            }
            let x = _mm512_permutex2var_ps(lo, idx, hi);
            acc = _mm512_add_ps(acc, _mm512_mul_ps(w, x)); // projection::accumulate
        }
        let mut out = [0.0f32; SLOT_FEATURES];
        // SAFETY: `out` holds 16 f32.
        unsafe { _mm512_storeu_ps(out.as_mut_ptr(), acc) };
        store_n::<SLOT_FEATURES>(z, b, &out);
    }
}

/// `packed::learn` for at most [`MAX_INPUTS`] inputs (callers check); `c` holds
/// `(1-κ)·I_i` of the pending trace.
#[target_feature(enable = "avx512f")]
fn learn<const TRACE: bool>(
    p: &mut Packed,
    c: &[f32],
    g: &[f32],
    kappa: f32,
    scratch: &mut LearnScratch,
) {
    let (lo, hi) = table(c);
    for b in 0..p.nb() {
        let rate = load_n::<SLOT_FEATURES>(scratch.rate(), b);
        let cut = load_n::<SLOT_FEATURES>(scratch.cut(), b);
        let skip_cut = scratch.may_skip_cutoff(&cut);
        let g_b = if TRACE {
            load_n::<SLOT_FEATURES>(g, b)
        } else {
            [0.0; SLOT_FEATURES]
        };
        let v = Block {
            lo,
            hi,
            g: vec16(&g_b),
            rate: vec16(&rate),
            cut: vec16(&cut),
            kappa: _mm512_set1_ps(kappa),
        };
        let rows = p.block_mut(b);
        let sum = if skip_cut {
            learn_block::<TRACE, false>(rows, &v)
        } else {
            learn_block::<TRACE, true>(rows, &v)
        };
        let mut out = [0.0f32; SLOT_FEATURES];
        // SAFETY: `out` holds 16 f32.
        unsafe { _mm512_storeu_ps(out.as_mut_ptr(), sum) };
        store_n::<SLOT_FEATURES>(scratch.colsum_mut(), b, &out);
    }
}

/// The per-block values of [`learn`], in registers.
struct Block {
    lo: __m512,
    hi: __m512,
    g: __m512,
    rate: __m512,
    cut: __m512,
    kappa: __m512,
}

/// One block of [`learn`]: `packed::learn_block`, register by register.
#[target_feature(enable = "avx512f")]
fn learn_block<const TRACE: bool, const CUT: bool>(rows: &mut [Slot], v: &Block) -> __m512 {
    let floor = _mm512_set1_ps(TRACE_FLOOR);
    let zero = _mm512_setzero_ps();
    let mut sum = zero;
    for s in rows {
        let (w, mut e, idx) = load_slot(s);
        if TRACE {
            // eligibility::trace (eq. 14): flush(κ·e + (c_i·G_j)·W_ij)
            let ci = _mm512_permutex2var_ps(v.lo, idx, v.hi);
            let t = _mm512_mul_ps(_mm512_mul_ps(ci, v.g), w);
            e = flushed(_mm512_add_ps(_mm512_mul_ps(v.kappa, e), t), floor, true);
            // SAFETY: aligned and in bounds, as in `load_slot`.
            unsafe { _mm512_store_ps(s.e.as_mut_ptr(), e) };
        }
        // a_j·significant(e): with the cut-off, a product whose e is cut is +0 instead of
        // a_j·(+0) = ±0, which leaves the sum w + product the same (w is never -0).
        let step = if CUT {
            let keep = _mm512_cmp_ps_mask::<_CMP_NLT_UQ>(_mm512_abs_ps(e), v.cut);
            _mm512_maskz_mul_ps(keep, v.rate, e)
        } else {
            _mm512_mul_ps(v.rate, e)
        };
        let w = _mm512_max_ps(_mm512_add_ps(w, step), zero); // hebbian::update (eq. 24)
        // SAFETY: as above.
        unsafe { _mm512_store_ps(s.w.as_mut_ptr(), w) };
        sum = _mm512_add_ps(sum, w);
    }
    sum
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;
    use crate::kernel::packed;
    use crate::rng::NoiseRng;
    use crate::rule::eligibility::flush;
    use alloc::vec::Vec;

    /// Random W, e and mask for `n_in` inputs × 45 features (three slots, the last part
    /// padding), with traces and rates at and around the cut-offs.
    fn random_packed(rng: &mut NoiseRng, n_in: usize) -> (Packed, usize) {
        let n_feat = 45;
        let mask: Vec<bool> = (0..n_in * n_feat).map(|_| rng.bernoulli(0.4)).collect();
        let on = |m: bool, v: f32| if m { v } else { 0.0 };
        let w: Vec<f32> = mask.iter().map(|&m| on(m, rng.unit())).collect();
        let e: Vec<f32> = (mask.iter())
            .map(|&m| {
                on(
                    m,
                    flush(rng.symmetric(1.0) * [1.0, 1e-29, 0.0][rng.index(3)]),
                )
            })
            .collect();
        (Packed::from_dense(&w, &e, &mask, n_in).unwrap(), n_feat)
    }

    /// Both passes here against `packed`'s (the `rule` functions lane by lane), bit
    /// for bit: eq. 1 with and without a pending eq. 12, eq. 24 with and without a
    /// pending eq. 14, with and without cut-offs.
    #[test]
    fn the_intrinsic_passes_give_the_bits_of_the_rule_functions() {
        if !std::is_x86_feature_detected!("avx512f") {
            return; // nothing to compare on this CPU
        }
        let mut rng = NoiseRng::seed_from_u64(17);
        for round in 0..60 {
            let n_in = [1, 7, 22, 32][round % 4];
            let (mut fast, n_feat) = random_packed(&mut rng, n_in);
            let mut slow = fast.clone();
            let x: Vec<f32> = (0..n_in).map(|_| rng.symmetric(2.0)).collect();
            let inv: Vec<f32> = (0..n_feat).map(|_| 0.5 + rng.unit()).collect();
            let inv = (round % 2 == 0).then_some(&inv[..]);
            let (mut z_fast, mut z_slow) = (alloc::vec![0.0; n_feat], alloc::vec![0.0; n_feat]);
            // SAFETY: the CPU has AVX-512 F (checked above); n_in ≤ MAX_INPUTS.
            unsafe { net_input(&mut fast, inv, &x, &mut z_fast) };
            packed::net_input(&mut slow, inv, &x, &mut z_slow);
            let bits = |v: &[f32]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&z_fast), bits(&z_slow), "eq. 1, round {round}");
            assert_eq!(fast, slow, "eq. 12, round {round}");

            let m: Vec<f32> = (0..n_feat)
                .map(|_| [1.0, 0.3, 1e-30][rng.index(3)])
                .collect();
            let g: Vec<f32> = (0..n_feat).map(|_| rng.unit()).collect();
            let c: Vec<f32> = x.iter().map(|&v| 0.63 * v).collect();
            let alpha_r = [0.05, -40.0, 1e-12][round % 3];
            let trace = round % 4 < 2;
            let mut s_fast = LearnScratch::new(n_feat).unwrap();
            let mut s_slow = LearnScratch::new(n_feat).unwrap();
            s_fast.prepare(&m, alpha_r, trace);
            s_slow.prepare(&m, alpha_r, trace);
            // SAFETY: as above.
            unsafe {
                match trace {
                    true => learn::<true>(&mut fast, &c, &g, 0.37, &mut s_fast),
                    false => learn::<false>(&mut fast, &c, &g, 0.37, &mut s_fast),
                }
            }
            match trace {
                true => packed::learn::<true>(&mut slow, &c, &g, 0.37, &mut s_slow),
                false => packed::learn::<false>(&mut slow, &c, &g, 0.37, &mut s_slow),
            }
            assert_eq!(fast, slow, "eq. 14 and 24, round {round}");
            assert_eq!(
                bits(s_fast.inverse()),
                bits(s_slow.inverse()),
                "column sums, round {round}"
            );
        }
    }
}
