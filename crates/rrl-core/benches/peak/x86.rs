//! The passes of `peak` in AVX2 and SSE2 intrinsics (see `main.rs`).

use super::{black_box, fastest, half_rows, sized};
use core::arch::x86_64::*;

/// Clock in GHz: 8 dependent one-cycle adds per iteration.
fn clock_ghz() -> f64 {
    let n = 100_000_000u64;
    let mut x = 0u64;
    let t0 = std::time::Instant::now();
    for _ in 0..n / 8 {
        // SAFETY: register arithmetic only.
        unsafe {
            core::arch::asm!(
                "add {0}, 1", "add {0}, 1", "add {0}, 1", "add {0}, 1",
                "add {0}, 1", "add {0}, 1", "add {0}, 1", "add {0}, 1",
                inout(reg) x, options(nomem, nostack),
            );
        }
    }
    black_box(x);
    n as f64 / t0.elapsed().as_secs_f64() / 1e9
}

/// ns per f32 add in a chain of dependent adds (`addss`): the cost per term of an ordered
/// sum (B.7, eq. 4), whose terms each wait for the last.
fn chained_add_ns() -> f64 {
    let n = 50_000_000u64;
    let (mut acc, one) = (0.0f32, 1e-30f32);
    let t0 = std::time::Instant::now();
    for _ in 0..n / 8 {
        // SAFETY: register arithmetic only.
        unsafe {
            core::arch::asm!(
                "addss {0}, {1}", "addss {0}, {1}", "addss {0}, {1}", "addss {0}, {1}",
                "addss {0}, {1}", "addss {0}, {1}", "addss {0}, {1}", "addss {0}, {1}",
                inout(xmm_reg) acc, in(xmm_reg) one, options(nomem, nostack),
            );
        }
    }
    black_box(acc);
    t0.elapsed().as_secs_f64() * 1e9 / n as f64
}

/// One 8-lane half-row of the packed AVX2 layout: W, e, the input indices and the
/// inputs eq. 1 looked up last step.
#[repr(C, align(32))]
#[derive(Clone, Copy)]
struct Half {
    w: [f32; 8],
    e: [f32; 8],
    idx: [u32; 8],
    kept: [f32; 8],
}

/// `packed_avx2`'s operations on every half-row: 20 in eq. 1's pass, 4 in eq. 24's.
#[target_feature(enable = "avx2")]
fn packed_avx2(rows: &mut [Half], t: &[__m256; 3]) -> __m256 {
    let (inv, g, c) = (
        _mm256_set1_ps(0.999),
        _mm256_set1_ps(0.3),
        _mm256_set1_ps(0.63),
    );
    let (kappa, rate) = (_mm256_set1_ps(0.37), _mm256_set1_ps(0.01));
    let (floor, abs) = (
        _mm256_set1_ps(7.9e-31),
        _mm256_castsi256_ps(_mm256_set1_epi32(i32::MAX)),
    );
    let zero = _mm256_setzero_ps();
    let one = |h: &mut Half, acc: &mut __m256, sum: &mut __m256| {
        // SAFETY: `Half` is 32-byte aligned and each field is 32 bytes.
        let (mut w, mut e, idx, kept) = unsafe {
            (
                _mm256_load_ps(h.w.as_ptr()),
                _mm256_load_ps(h.e.as_ptr()),
                _mm256_load_si256(h.idx.as_ptr().cast()),
                _mm256_load_ps(h.kept.as_ptr()),
            )
        };
        let flush = |x, m| _mm256_andnot_ps(_mm256_cmp_ps::<_CMP_LT_OQ>(m, floor), x);
        w = _mm256_mul_ps(w, inv); // eq. 12
        w = flush(w, w);
        let t14 = _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(c, kept), g), w);
        e = _mm256_add_ps(_mm256_mul_ps(kappa, e), t14); // eq. 14
        e = flush(e, _mm256_and_ps(e, abs));
        let b3 = _mm256_castsi256_ps(_mm256_slli_epi32::<28>(idx));
        let b4 = _mm256_castsi256_ps(_mm256_slli_epi32::<27>(idx));
        let p = t.map(|r| _mm256_permutevar8x32_ps(r, idx));
        let x = _mm256_blendv_ps(_mm256_blendv_ps(p[0], p[1], b3), p[2], b4);
        *acc = _mm256_add_ps(*acc, _mm256_mul_ps(w, x)); // eq. 1
        w = _mm256_max_ps(_mm256_add_ps(w, _mm256_mul_ps(rate, e)), zero); // eq. 24
        *sum = _mm256_add_ps(*sum, w); // the column sum
        // SAFETY: as above.
        unsafe {
            _mm256_store_ps(h.w.as_mut_ptr(), w);
            _mm256_store_ps(h.e.as_mut_ptr(), e);
            _mm256_store_ps(h.kept.as_mut_ptr(), x);
        }
    };
    // Two half-rows at a time, as a slot's two halves: two sums of each kind.
    let [mut a0, mut a1, mut s0, mut s1] = [zero; 4];
    for pair in rows.chunks_exact_mut(2) {
        let [h0, h1] = pair else { unreachable!() };
        one(h0, &mut a0, &mut s0);
        one(h1, &mut a1, &mut s1);
    }
    _mm256_add_ps(_mm256_add_ps(a0, a1), _mm256_add_ps(s0, s1))
}

/// The same 24 operations at 4 lanes, for a packed layout in SSE2 (which the
/// portable kernel does not have: without a variable permute, each lane's input is
/// a scalar load, and the four are put together by shuffles).
#[target_feature(enable = "sse2")]
fn packed_sse2(rows: &mut [Half], x: &[f32; 32]) -> __m128 {
    let (inv, g, c) = (_mm_set1_ps(0.999), _mm_set1_ps(0.3), _mm_set1_ps(0.63));
    let (kappa, rate, floor) = (_mm_set1_ps(0.37), _mm_set1_ps(0.01), _mm_set1_ps(7.9e-31));
    let abs = _mm_set1_ps(f32::from_bits(i32::MAX as u32));
    let zero = _mm_setzero_ps();
    let [mut a0, mut a1, mut s0, mut s1] = [zero; 4];
    for h in rows.iter_mut() {
        for (q, (acc, sum)) in [(&mut a0, &mut s0), (&mut a1, &mut s1)]
            .into_iter()
            .enumerate()
        {
            let at = 4 * q;
            // SAFETY: `at + 4` ≤ 8 lanes of each field.
            let (mut w, mut e, kept) = unsafe {
                let (w, e, k) = (h.w.as_ptr(), h.e.as_ptr(), h.kept.as_ptr());
                (
                    _mm_loadu_ps(w.add(at)),
                    _mm_loadu_ps(e.add(at)),
                    _mm_loadu_ps(k.add(at)),
                )
            };
            let flush = |v, m| _mm_andnot_ps(_mm_cmplt_ps(m, floor), v);
            w = _mm_mul_ps(w, inv); // eq. 12
            w = flush(w, w);
            let t14 = _mm_mul_ps(_mm_mul_ps(_mm_mul_ps(c, kept), g), w);
            e = _mm_add_ps(_mm_mul_ps(kappa, e), t14); // eq. 14
            e = flush(e, _mm_and_ps(e, abs));
            let i = |l: usize| x[h.idx[at + l] as usize & 31];
            let xv = _mm_set_ps(i(3), i(2), i(1), i(0));
            *acc = _mm_add_ps(*acc, _mm_mul_ps(w, xv)); // eq. 1
            w = _mm_max_ps(_mm_add_ps(w, _mm_mul_ps(rate, e)), zero); // eq. 24
            *sum = _mm_add_ps(*sum, w); // the column sum
            // SAFETY: as above.
            unsafe {
                _mm_storeu_ps(h.w.as_mut_ptr().add(at), w);
                _mm_storeu_ps(h.e.as_mut_ptr().add(at), e);
                _mm_storeu_ps(h.kept.as_mut_ptr().add(at), xv);
            }
        }
    }
    _mm_add_ps(_mm_add_ps(a0, a1), _mm_add_ps(s0, s1))
}

/// `dense`'s 16 operations on each vector of `w` and `e` (two more, eq. 4's votes,
/// when `$votes`), in `$ty` registers of `$n` lanes.
macro_rules! dense_pass {
    ($name:ident, $feat:literal, $ty:ty, $n:literal, $set1:ident, $load:ident, $store:ident,
     $mul:ident, $add:ident, $max:ident, $cmp:ident, $andn:ident, $and:ident, $zero:ident) => {
        #[target_feature(enable = $feat)]
        fn $name(w: &mut [f32], e: &mut [f32], votes: bool) -> $ty {
            let (inv, c, g, x) = ($set1(0.999), $set1(0.63), $set1(0.3), $set1(0.5));
            let (kappa, rate, floor) = ($set1(0.37), $set1(0.01), $set1(7.9e-31));
            let abs = $set1(f32::from_bits(i32::MAX as u32));
            let zero = $zero();
            // The row's (1-κ)·I_i times G_j, one multiply per vector as in `dense`.
            let gs = [0.30, 0.31, 0.32, 0.33].map(|v| $set1(v));
            let one = |k: usize, w: &mut [f32], e: &mut [f32], acc: &mut $ty, sum: &mut $ty| {
                // SAFETY: both chunks hold `$n` f32, one register.
                let (mut wv, mut ev) = unsafe { ($load(w.as_ptr()), $load(e.as_ptr())) };
                let flush = |v, m| $andn($cmp(m, floor), v);
                wv = $mul(wv, inv); // eq. 12
                wv = flush(wv, wv);
                *acc = $add(*acc, $mul(wv, x)); // eq. 1
                if votes {
                    *acc = $add(*acc, $mul(wv, g)); // eq. 4
                }
                ev = $add($mul(kappa, ev), $mul($mul(c, gs[k % 4]), wv)); // eq. 14
                ev = flush(ev, $and(ev, abs));
                wv = $max($add(wv, $mul(rate, ev)), zero); // eq. 24
                *sum = $add(*sum, wv); // the column sum
                // SAFETY: as above.
                unsafe { ($store(w.as_mut_ptr(), wv), $store(e.as_mut_ptr(), ev)) };
            };
            let [mut a0, mut a1, mut s0, mut s1] = [zero; 4];
            let pairs = w.chunks_exact_mut(2 * $n).zip(e.chunks_exact_mut(2 * $n));
            for (k, (w, e)) in pairs.enumerate() {
                let ((w0, w1), (e0, e1)) = (w.split_at_mut($n), e.split_at_mut($n));
                one(k, w0, e0, &mut a0, &mut s0);
                one(k + 1, w1, e1, &mut a1, &mut s1);
            }
            $add($add(a0, a1), $add(s0, s1))
        }
    };
}

dense_pass!(
    dense_avx2,
    "avx2",
    __m256,
    8,
    _mm256_set1_ps,
    _mm256_loadu_ps,
    _mm256_storeu_ps,
    _mm256_mul_ps,
    _mm256_add_ps,
    _mm256_max_ps,
    lt256,
    _mm256_andnot_ps,
    _mm256_and_ps,
    _mm256_setzero_ps
);
dense_pass!(
    dense_sse2,
    "sse2",
    __m128,
    4,
    _mm_set1_ps,
    _mm_loadu_ps,
    _mm_storeu_ps,
    _mm_mul_ps,
    _mm_add_ps,
    _mm_max_ps,
    _mm_cmplt_ps,
    _mm_andnot_ps,
    _mm_and_ps,
    _mm_setzero_ps
);

#[target_feature(enable = "avx2")]
fn lt256(a: __m256, b: __m256) -> __m256 {
    _mm256_cmp_ps::<_CMP_LT_OQ>(a, b)
}

/// µs per pass: `(packed W and e, dense W and e, dense W' and e')` at `n_feat`
/// features, for AVX2 (`wide`) or SSE2.
fn passes(n_feat: usize, wide: bool) -> (f64, f64, f64) {
    let padded = n_feat.div_ceil(64) * 64;
    let mut rows = vec![
        Half {
            w: [0.1; 8],
            e: [0.01; 8],
            idx: [5; 8],
            kept: [0.5; 8]
        };
        half_rows(sized(n_feat))
    ];
    let (mut w, mut e) = (vec![0.1f32; 22 * padded], vec![0.01f32; 22 * padded]);
    let (mut w2, mut e2) = (vec![0.1f32; 6 * padded], vec![0.01f32; 6 * padded]);
    let (rounds, reps) = (30, 2000);
    // SAFETY: AVX2 is checked before any `wide` call.
    unsafe {
        let t = [_mm256_set1_ps(0.5); 3];
        let x = [0.5f32; 32];
        let packed = match wide {
            true => fastest(rounds, reps, || {
                black_box(packed_avx2(&mut rows, &t));
            }),
            false => fastest(rounds, reps, || {
                black_box(packed_sse2(&mut rows, &x));
            }),
        };
        let dense = |w: &mut [f32], e: &mut [f32], votes| match wide {
            true => fastest(rounds, reps, || {
                black_box(dense_avx2(w, e, votes));
            }),
            false => fastest(rounds, reps, || {
                black_box(dense_sse2(w, e, votes));
            }),
        };
        (
            packed,
            dense(&mut w, &mut e, false),
            dense(&mut w2, &mut e2, true),
        )
    }
}

/// The table: the clock, then each kernel's floors at 250 and 1,000 features; the
/// last column is the faster layout of W and e plus W' and e'.
pub(super) fn report() {
    let ghz = clock_ghz();
    println!("clock (dependent adds): {ghz:.2} GHz");
    let add = chained_add_ns();
    println!("dependent f32 add: {add:.3} ns ({:.1} cycles)", add * ghz);
    println!("| kernel | features | half-rows | packed W, e | dense W, e | W', e' | both |");
    println!("|---|---|---|---|---|---|---|");
    let avx2 = is_x86_feature_detected!("avx2");
    for n_feat in [250, 1000] {
        let hr = half_rows(sized(n_feat));
        for (name, wide) in [("AVX2", true), ("SSE2", false)] {
            if wide && !avx2 {
                continue;
            }
            let (p, d, o) = passes(n_feat, wide);
            let both = p.min(d) + o;
            println!(
                "| {name} | {n_feat} | {hr} | {p:.3} µs | {d:.3} µs | {o:.3} µs | {both:.3} µs |"
            );
        }
    }
    println!("clock (dependent adds): {:.2} GHz", clock_ghz());
}
