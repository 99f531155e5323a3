//! Eq. 1 on the packed layout in AVX2 (`packed::net_input`), after the previous step's
//! eq. 12 and, from the inputs the last pass kept (`looked`), its eq. 14.

use core::arch::x86_64::{
    __m256, _mm256_add_ps, _mm256_load_ps, _mm256_mul_ps, _mm256_set1_ps, _mm256_setzero_ps,
    _mm256_store_ps,
};

use super::{LANES, flushed, load_block, load_half, lookup, store_block, table, tables, usable};
use crate::kernel::looked::{Looked, PendingTrace, Row};
use crate::kernel::packed::{Packed, Slot};
use crate::kernel::simd::Kernel;
use crate::rule::eligibility::{TRACE_FLOOR, input_factor};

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
        let acc = match inv_b {
            Some(i) => net_input_rows::<T, TRACE, true>(rows, kept, &v, i, g_b),
            None => net_input_rows::<T, TRACE, false>(rows, kept, &v, [v.floor; 2], g_b),
        };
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

/// One block of [`net_input`]: its Z, register by register, both halves of a slot in
/// turn (each cache line of W, e and the indices read once, in order); W is first
/// multiplied by `inv` when `SCALE`.
#[target_feature(enable = "avx2")]
fn net_input_rows<const T: usize, const TRACE: bool, const SCALE: bool>(
    rows: &mut [Slot],
    kept: &mut [Row],
    v: &Lanes,
    inv: [__m256; 2],
    g: [__m256; 2],
) -> [__m256; 2] {
    let mut acc = [_mm256_setzero_ps(); 2];
    for (s, kept) in rows.iter_mut().zip(kept.iter_mut()) {
        for (h, acc) in acc.iter_mut().enumerate() {
            *acc = net_input_half::<T, TRACE, SCALE>(s, kept, h, v, inv[h], g[h], *acc);
        }
    }
    acc
}

/// Half `h` of one slot of [`net_input_rows`], its W·x added to `acc`.
#[target_feature(enable = "avx2")]
fn net_input_half<const T: usize, const TRACE: bool, const SCALE: bool>(
    s: &mut Slot,
    kept: &mut Row,
    h: usize,
    v: &Lanes,
    inv: __m256,
    g: __m256,
    acc: __m256,
) -> __m256 {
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
    _mm256_add_ps(acc, _mm256_mul_ps(w, x)) // projection::accumulate
}
