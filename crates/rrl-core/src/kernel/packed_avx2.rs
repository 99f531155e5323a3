//! The two passes of the packed layout (`packed`) written for AVX2, for up to 32
//! inputs: each lane's input is taken from the inputs held in up to four 8-lane
//! registers, with one `vpermps` (`_mm256_permutevar8x32_ps`) per register and
//! `vblendvps` on bits 3 and 4 of the index to pick among them, where the portable
//! passes index memory (AVX2's `vgatherdps`, slow on every AVX2 CPU). The paper's 22
//! inputs take three registers: three permutes and two blends per 8 lanes. A slot of
//! 16 features is two 8-lane halves, run one after the other with their own sums.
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
    __m256, __m256i, _CMP_LT_OQ, _CMP_NLT_UQ, _mm256_add_ps, _mm256_and_ps, _mm256_andnot_ps,
    _mm256_blendv_ps, _mm256_castsi256_ps, _mm256_cmp_ps, _mm256_load_ps, _mm256_load_si256,
    _mm256_loadu_ps, _mm256_max_ps, _mm256_mul_ps, _mm256_permutevar8x32_ps, _mm256_set1_epi32,
    _mm256_set1_ps, _mm256_setzero_ps, _mm256_slli_epi32, _mm256_store_ps, _mm256_storeu_ps,
};

use crate::kernel::blocks::{load_n, store_n};
use crate::kernel::learn_scratch::LearnScratch;
use crate::kernel::looked::{Looked, PendingTrace, Row};
use crate::kernel::packed::{Packed, SLOT_FEATURES, Slot};
use crate::kernel::simd::Kernel;
use crate::rule::eligibility::{TRACE_FLOOR, input_factor};

/// Inputs a table of four registers holds.
pub(crate) const MAX_INPUTS: usize = 32;

/// Lanes of one register.
const LANES: usize = 8;

/// `x` (at most 32 values) as four registers, zero-padded.
#[target_feature(enable = "avx2")]
fn table(x: &[f32]) -> [__m256; 4] {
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
fn lookup<const T: usize>(t: &[__m256; 4], idx: __m256i) -> __m256 {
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
fn half(a: &[f32; SLOT_FEATURES], h: usize) -> __m256 {
    // SAFETY: `a` holds 16 f32 and `h` < 2, so the 8-lane load is in bounds.
    unsafe { _mm256_loadu_ps(a.as_ptr().add(h * LANES)) }
}

/// Block `b` of a per-position array (16 lanes) as two registers: read in place when
/// the block is whole, else through `load_n` (0 past the end).
#[target_feature(enable = "avx2")]
fn load_block(v: &[f32], b: usize) -> [__m256; 2] {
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
fn store_block(v: &mut [f32], b: usize, x: [__m256; 2]) {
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
fn load_half(s: &Slot, h: usize) -> (__m256, __m256, __m256i) {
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
fn flushed(x: __m256, below: __m256, abs: bool) -> __m256 {
    let m = if abs { abs_ps(x) } else { x };
    let small = _mm256_cmp_ps::<_CMP_LT_OQ>(m, below);
    _mm256_andnot_ps(small, x)
}

/// `|x|`: the sign bit cleared (as `f32::abs`).
#[target_feature(enable = "avx2")]
fn abs_ps(x: __m256) -> __m256 {
    _mm256_and_ps(x, _mm256_castsi256_ps(_mm256_set1_epi32(i32::MAX)))
}

/// Whether the passes here can run: the AVX2 kernel, and the inputs fit the table.
#[inline(always)]
pub(crate) fn usable(k: Kernel, n_in: usize) -> bool {
    k.has_avx2_only() && n_in <= MAX_INPUTS
}

/// Registers of the table that `n_in` inputs need (1 to 4).
#[inline(always)]
fn tables(n_in: usize) -> usize {
    n_in.div_ceil(LANES).clamp(1, 4)
}

/// `packed::net_input` through [`net_input`] when [`usable`], keeping each row's
/// looked-up inputs in `looked`, after the pending eq. 14 over the inputs `looked`
/// held when `trace` is given; returns whether it ran.
#[inline(always)]
pub(crate) fn try_net_input(
    k: Kernel,
    p: &mut Packed,
    inv: Option<&[f32]>,
    inputs: &[f32],
    z: &mut [f32],
    looked: &mut Looked,
    trace: Option<PendingTrace<'_>>,
) -> bool {
    let ok = usable(k, p.n_in()) && looked.n_rows() == p.n_rows();
    if ok {
        let rows = looked.rewrite(inputs);
        let (g, kappa) = trace.map_or((&[][..], 0.0), |t| (t.g, t.kappa));
        // SAFETY: the kernel is AVX2 only when the CPU has AVX2 (`Kernel::detect`).
        unsafe {
            match (tables(p.n_in()), trace.is_some()) {
                (1, false) => net_input::<1, false>(p, inv, inputs, z, rows, g, kappa),
                (2, false) => net_input::<2, false>(p, inv, inputs, z, rows, g, kappa),
                (3, false) => net_input::<3, false>(p, inv, inputs, z, rows, g, kappa),
                (_, false) => net_input::<4, false>(p, inv, inputs, z, rows, g, kappa),
                (1, true) => net_input::<1, true>(p, inv, inputs, z, rows, g, kappa),
                (2, true) => net_input::<2, true>(p, inv, inputs, z, rows, g, kappa),
                (3, true) => net_input::<3, true>(p, inv, inputs, z, rows, g, kappa),
                (_, true) => net_input::<4, true>(p, inv, inputs, z, rows, g, kappa),
            }
        }
    } else {
        looked.forget();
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
    let ok = usable(k, p.n_in());
    if ok {
        // SAFETY: as in `try_net_input`.
        unsafe {
            match (tables(p.n_in()), trace) {
                (1, true) => learn::<1, true>(p, c, g, kappa, scratch),
                (2, true) => learn::<2, true>(p, c, g, kappa, scratch),
                (3, true) => learn::<3, true>(p, c, g, kappa, scratch),
                (_, true) => learn::<4, true>(p, c, g, kappa, scratch),
                // Without a pending trace no input is looked up.
                (_, false) => learn::<1, false>(p, c, g, kappa, scratch),
            }
        }
    }
    ok
}

/// `packed::net_input` for at most [`MAX_INPUTS`] inputs, `T` table registers
/// (callers check), each row's inputs kept in `kept`; when `TRACE`, first the pending
/// eq. 14 over the inputs `kept` held, with `g` by position and κ (`packed::learn`'s
/// trace, lane by lane, with `(1-κ)·I_i` as `eligibility::input_factor` computes it).
#[target_feature(enable = "avx2")]
fn net_input<const T: usize, const TRACE: bool>(
    p: &mut Packed,
    inv: Option<&[f32]>,
    inputs: &[f32],
    z: &mut [f32],
    kept: &mut [Row],
    g: &[f32],
    kappa: f32,
) {
    let v = Lanes {
        t: table(inputs),
        c: _mm256_set1_ps(input_factor(kappa, 1.0)), // 1-κ
        kappa: _mm256_set1_ps(kappa),
        floor: _mm256_set1_ps(TRACE_FLOOR),
    };
    for b in 0..p.nb() {
        let first = p.first_row(b);
        let inv_b = inv.map(|v| load_block(v, b));
        let g_b = match TRACE {
            true => load_block(g, b),
            false => [_mm256_setzero_ps(); 2],
        };
        let rows = p.block_mut(b);
        let kept = &mut kept[first..first + rows.len()];
        let mut acc = [_mm256_setzero_ps(); 2];
        for (h, acc) in acc.iter_mut().enumerate() {
            *acc = match inv_b {
                Some(i) => net_input_half::<T, TRACE, true>(rows, kept, h, &v, i[h], g_b[h]),
                None => net_input_half::<T, TRACE, false>(rows, kept, h, &v, v.floor, g_b[h]),
            };
        }
        store_block(z, b, acc);
    }
}

/// The values of [`net_input`] common to every block, in registers.
struct Lanes {
    t: [__m256; 4],
    c: __m256,
    kappa: __m256,
    floor: __m256,
}

/// Half `h` of one block of [`net_input`]: its Z, register by register; W is first
/// multiplied by `inv` when `SCALE`.
#[target_feature(enable = "avx2")]
fn net_input_half<const T: usize, const TRACE: bool, const SCALE: bool>(
    rows: &mut [Slot],
    kept: &mut [Row],
    h: usize,
    v: &Lanes,
    inv: __m256,
    g: __m256,
) -> __m256 {
    let mut acc = _mm256_setzero_ps();
    for (s, kept) in rows.iter_mut().zip(kept.iter_mut()) {
        let (mut w, mut e, idx) = load_half(s, h);
        if SCALE {
            w = flushed(_mm256_mul_ps(w, inv), v.floor, false); // hebbian::normalize
            // SAFETY: aligned and in bounds, as in `load_half`.
            unsafe { _mm256_store_ps(s.w.as_mut_ptr().add(h * LANES), w) };
        }
        // SAFETY: `Row` is 64-byte aligned and holds 16 f32; h < 2.
        let at = unsafe { kept.0.as_mut_ptr().add(h * LANES) };
        if TRACE {
            // eligibility::trace (eq. 14): flush(κ·e + (c_i·G_j)·W_ij), c_i = (1-κ)·I_i
            // SAFETY: as above.
            let ci = _mm256_mul_ps(v.c, unsafe { _mm256_load_ps(at) });
            let t = _mm256_mul_ps(_mm256_mul_ps(ci, g), w);
            e = flushed(_mm256_add_ps(_mm256_mul_ps(v.kappa, e), t), v.floor, true);
            // SAFETY: as in `load_half`.
            unsafe { _mm256_store_ps(s.e.as_mut_ptr().add(h * LANES), e) };
        }
        let x = lookup::<T>(&v.t, idx);
        // SAFETY: as above.
        unsafe { _mm256_store_ps(at, x) };
        acc = _mm256_add_ps(acc, _mm256_mul_ps(w, x)); // projection::accumulate
    }
    acc
}

/// Two 8-lane registers as one array of 16.
#[target_feature(enable = "avx2")]
fn to_array(v: [__m256; 2]) -> [f32; SLOT_FEATURES] {
    let mut out = [0.0f32; SLOT_FEATURES];
    // SAFETY: `out` holds 16 f32: two 8-lane stores at offsets 0 and 8.
    unsafe {
        _mm256_storeu_ps(out.as_mut_ptr(), v[0]);
        _mm256_storeu_ps(out.as_mut_ptr().add(LANES), v[1]);
    }
    out
}

/// `packed::learn` for at most [`MAX_INPUTS`] inputs (callers check); `c` holds
/// `(1-κ)·I_i` of the pending trace.
#[target_feature(enable = "avx2")]
fn learn<const T: usize, const TRACE: bool>(
    p: &mut Packed,
    c: &[f32],
    g: &[f32],
    kappa: f32,
    scratch: &mut LearnScratch,
) {
    let t = table(c);
    for b in 0..p.nb() {
        let rate = load_block(scratch.rate(), b);
        let cut = scratch.cut().get(b * SLOT_FEATURES..).unwrap_or(&[]);
        let skip_cut = scratch.may_skip_cutoff(cut.get(..SLOT_FEATURES).unwrap_or(cut));
        let cut = match skip_cut {
            true => [_mm256_setzero_ps(); 2], // not read
            false => load_block(scratch.cut(), b),
        };
        let g_b = match TRACE {
            true => load_block(g, b),
            false => [_mm256_setzero_ps(); 2],
        };
        let rows = p.block_mut(b);
        let mut sums = [_mm256_setzero_ps(); 2];
        for (h, sum) in sums.iter_mut().enumerate() {
            let v = Half {
                t,
                g: g_b[h],
                rate: rate[h],
                cut: cut[h],
                kappa: _mm256_set1_ps(kappa),
            };
            *sum = if skip_cut {
                learn_half::<T, TRACE, false>(rows, h, &v)
            } else {
                learn_half::<T, TRACE, true>(rows, h, &v)
            };
        }
        store_block(scratch.colsum_mut(), b, sums);
    }
}

/// The per-half values of [`learn`], in registers.
struct Half {
    t: [__m256; 4],
    g: __m256,
    rate: __m256,
    cut: __m256,
    kappa: __m256,
}

/// Half `h` of one block of [`learn`]: `packed::learn_block`, register by register.
#[target_feature(enable = "avx2")]
fn learn_half<const T: usize, const TRACE: bool, const CUT: bool>(
    rows: &mut [Slot],
    h: usize,
    v: &Half,
) -> __m256 {
    let floor = _mm256_set1_ps(TRACE_FLOOR);
    let zero = _mm256_setzero_ps();
    let mut sum = zero;
    for s in rows {
        let (w, mut e, idx) = load_half(s, h);
        if TRACE {
            // eligibility::trace (eq. 14): flush(κ·e + (c_i·G_j)·W_ij)
            let ci = lookup::<T>(&v.t, idx);
            let t = _mm256_mul_ps(_mm256_mul_ps(ci, v.g), w);
            e = flushed(_mm256_add_ps(_mm256_mul_ps(v.kappa, e), t), floor, true);
            // SAFETY: aligned and in bounds, as in `load_half`.
            unsafe { _mm256_store_ps(s.e.as_mut_ptr().add(h * LANES), e) };
        }
        // a_j·significant(e): the cut e is zeroed before the multiply, as the rule does,
        // so that no product is an f32 subnormal (zeroing the product afterwards gives
        // the same bits, but the subnormal products cost a microcode assist each: the
        // frozen regime, where nearly every e is cut, ran at half speed).
        let step = if CUT {
            let keep = _mm256_cmp_ps::<_CMP_NLT_UQ>(abs_ps(e), v.cut);
            _mm256_mul_ps(v.rate, _mm256_and_ps(e, keep))
        } else {
            _mm256_mul_ps(v.rate, e)
        };
        let w = _mm256_max_ps(_mm256_add_ps(w, step), zero); // hebbian::update (eq. 24)
        // SAFETY: as above.
        unsafe { _mm256_store_ps(s.w.as_mut_ptr().add(h * LANES), w) };
        sum = _mm256_add_ps(sum, w);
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
    /// pending eq. 14, with and without cut-offs, for every table size (1 to 32 inputs).
    #[test]
    fn the_intrinsic_passes_give_the_bits_of_the_rule_functions() {
        if !std::is_x86_feature_detected!("avx2") {
            return; // nothing to compare on this CPU
        }
        let mut rng = NoiseRng::seed_from_u64(23);
        for round in 0..96 {
            let n_in = [1, 7, 8, 9, 16, 17, 22, 24, 25, 32, 5, 30][round % 12];
            let (mut fast, n_feat) = random_packed(&mut rng, n_in);
            let mut slow = fast.clone();
            let x: Vec<f32> = (0..n_in).map(|_| rng.symmetric(2.0)).collect();
            let inv: Vec<f32> = (0..n_feat).map(|_| 0.5 + rng.unit()).collect();
            let inv = (round % 2 == 0).then_some(&inv[..]);
            let (mut z_fast, mut z_slow) = (alloc::vec![0.0; n_feat], alloc::vec![0.0; n_feat]);
            let mut looked = Looked::new(fast.n_rows(), n_in).unwrap();
            let k = Kernel::Avx2;
            assert!(try_net_input(
                k,
                &mut fast,
                inv,
                &x,
                &mut z_fast,
                &mut looked,
                None
            ));
            assert!(looked.holds(&x));
            packed::net_input(&mut slow, inv, &x, &mut z_slow);
            let bits = |v: &[f32]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&z_fast), bits(&z_slow), "eq. 1, round {round}");
            assert_eq!(fast, slow, "eq. 12, round {round}");

            let m: Vec<f32> = (0..n_feat)
                .map(|_| [1.0, 0.3, 1e-30][rng.index(3)])
                .collect();
            let g: Vec<f32> = (0..n_feat).map(|_| rng.unit()).collect();
            let c: Vec<f32> = x.iter().map(|&v| input_factor(0.37, v)).collect();
            let alpha_r = [0.05, -40.0, 1e-12][round % 3];
            let trace = (round / 2) % 2 == 0;
            let mut s_fast = LearnScratch::new(n_feat).unwrap();
            let mut s_slow = LearnScratch::new(n_feat).unwrap();
            s_fast.prepare(&m, alpha_r, trace);
            s_slow.prepare(&m, alpha_r, trace);
            assert!(try_learn(k, &mut fast, trace, &c, &g, 0.37, &mut s_fast));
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

            // The next step: eq. 14 over `x` (which `looked` kept) in eq. 1's pass over
            // new inputs, then eq. 24 without it; against eq. 14 in eq. 24's pass.
            let x2: Vec<f32> = (0..n_in).map(|_| rng.symmetric(2.0)).collect();
            let pending = Some(PendingTrace { g: &g, kappa: 0.37 });
            assert!(try_net_input(
                k,
                &mut fast,
                inv,
                &x2,
                &mut z_fast,
                &mut looked,
                pending
            ));
            packed::net_input(&mut slow, inv, &x2, &mut z_slow);
            assert_eq!(
                bits(&z_fast),
                bits(&z_slow),
                "eq. 1 after eq. 14, round {round}"
            );
            s_fast.prepare(&m, alpha_r, true);
            s_slow.prepare(&m, alpha_r, true);
            assert!(try_learn(k, &mut fast, false, &c, &g, 0.37, &mut s_fast));
            packed::learn::<true>(&mut slow, &c, &g, 0.37, &mut s_slow);
            assert_eq!(fast, slow, "eq. 14 in eq. 1's pass, round {round}");
            assert_eq!(
                bits(s_fast.inverse()),
                bits(s_slow.inverse()),
                "round {round}"
            );
        }
    }
}
