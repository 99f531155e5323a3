//! Eq. 24 and the column sums on the packed layout in AVX2 (`packed::learn`), after the
//! previous step's eq. 14 when it was not applied in eq. 1's pass.

use core::arch::x86_64::{
    __m256, _CMP_NLT_UQ, _mm256_add_ps, _mm256_and_ps, _mm256_cmp_ps, _mm256_max_ps, _mm256_mul_ps,
    _mm256_set1_ps, _mm256_setzero_ps, _mm256_store_ps,
};

use super::{
    LANES, abs_ps, flushed, load_block, load_half, lookup, store_block, table, tables, usable,
};
use crate::kernel::learn_scratch::LearnScratch;
use crate::kernel::packed::{Packed, SLOT_FEATURES, Slot};
use crate::kernel::simd::Kernel;
use crate::rule::eligibility::TRACE_FLOOR;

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
        let v = [0, 1].map(|h| Half {
            t,
            g: g_b[h],
            rate: rate[h],
            cut: cut[h],
            kappa: _mm256_set1_ps(kappa),
        });
        let sums = if skip_cut {
            learn_rows::<T, TRACE, false>(rows, &v)
        } else {
            learn_rows::<T, TRACE, true>(rows, &v)
        };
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

/// One block of [`learn`]: `packed::learn_block`, register by register, both halves of
/// a slot in turn (each cache line of W and e is read once, in order), with a column sum
/// per half.
#[target_feature(enable = "avx2")]
fn learn_rows<const T: usize, const TRACE: bool, const CUT: bool>(
    rows: &mut [Slot],
    v: &[Half; 2],
) -> [__m256; 2] {
    let mut sums = [_mm256_setzero_ps(); 2];
    for s in rows {
        for (h, (sum, v)) in sums.iter_mut().zip(v).enumerate() {
            *sum = learn_half::<T, TRACE, CUT>(s, h, v, *sum);
        }
    }
    sums
}

/// Half `h` of one slot of [`learn_rows`], its W added to `sum`.
#[target_feature(enable = "avx2")]
fn learn_half<const T: usize, const TRACE: bool, const CUT: bool>(
    s: &mut Slot,
    h: usize,
    v: &Half,
    sum: __m256,
) -> __m256 {
    let floor = _mm256_set1_ps(TRACE_FLOOR);
    let zero = _mm256_setzero_ps();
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
    _mm256_add_ps(sum, w)
}
