//! Local winner-take-all (eq. 2) and contrast enhancement (eq. 3) over the 1-D field.
//!
//! Both need, for every unit, the largest activity within a window of reach `r`
//! around it. [`window_max`] computes all of them in O(n_feat) whatever `r` is
//! (van Herk / Gil-Werman: block-wise prefix and suffix maxima), so the competition
//! costs O(n_feat), not O(n_feat·N).

/// Scratch for [`window_max`]: three buffers of `n_feat` (rounded up to whole blocks of
/// [`shifted_max`]) `+ 2·r_max` values.
#[derive(Debug, Clone)]
pub(crate) struct WindowScratch {
    padded: alloc::vec::Vec<f32>,
    prefix: alloc::vec::Vec<f32>,
    suffix: alloc::vec::Vec<f32>,
}

impl WindowScratch {
    pub(crate) fn new(n_feat: usize, r_max: usize) -> Result<Self, crate::Error> {
        let len = n_feat.div_ceil(LANES) * LANES + 2 * r_max;
        let zeros = || crate::memory::filled(0.0, len, crate::memory::FEATURES);
        Ok(Self {
            padded: zeros()?,
            prefix: zeros()?,
            suffix: zeros()?,
        })
    }
}

/// `out_j = max{ x_m : |m - j| ≤ r, 0 ≤ m < n }` for non-negative `x` (the field does not
/// wrap; outside it counts as 0, which never exceeds a non-negative activity).
///
/// Reaches up to [`SHORT_REACH`] take the maximum of `2r+1` shifted copies (vectorised,
/// at most 17 passes); longer ones use van Herk / Gil-Werman, three passes whatever `r`.
/// Either way the cost is bounded by a constant times `n`.
#[inline(always)]
pub(crate) fn window_max(x: &[f32], r: usize, s: &mut WindowScratch, out: &mut [f32]) {
    if r <= SHORT_REACH {
        shifted_max(x, r, s, out)
    } else {
        van_herk(x, r, s, out)
    }
}

/// Reach up to which [`window_max`] uses shifted copies.
const SHORT_REACH: usize = 8;

#[inline(always)]
fn shifted_max(x: &[f32], r: usize, s: &mut WindowScratch, out: &mut [f32]) {
    let n = x.len();
    let nb = n.div_ceil(LANES);
    // Zeros before the field and after it, up to the end of the last block's window.
    let p = &mut s.padded[..nb * LANES + 2 * r];
    p[..r].fill(0.0);
    p[r..r + n].copy_from_slice(x);
    p[r + n..].fill(0.0);
    // Blocks of LANES outputs kept in registers over all 2r+1 shifts: one store per
    // output instead of one per shift, and LANES/16 independent maxima in flight.
    for b in 0..nb {
        let j0 = b * LANES;
        let win = &p[j0..j0 + LANES + 2 * r];
        let mut acc: [f32; LANES] = win[..LANES].try_into().unwrap();
        for shift in 1..=2 * r {
            let row: &[f32; LANES] = win[shift..shift + LANES].try_into().unwrap();
            for (a, &v) in acc.iter_mut().zip(row) {
                *a = larger(*a, v);
            }
        }
        match out.get_mut(j0..j0 + LANES) {
            Some(o) => o.copy_from_slice(&acc),
            None => out[j0..].copy_from_slice(&acc[..n - j0]),
        }
    }
}

/// Outputs per block of [`shifted_max`].
const LANES: usize = 64;

/// `max(a, b)` for finite inputs, as one compare-and-select (`f32::max` also handles
/// NaN, which costs extra instructions; no NaN reaches the competition). Which of two
/// equal values (0 and -0) it returns does not matter: eq. 2-3 only compare the result.
/// Written `a > b` so that `b` is the second operand of x86's `maxps`, which may then
/// be read from memory in the same instruction.
#[inline(always)]
fn larger(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

#[inline(always)]
fn van_herk(x: &[f32], r: usize, s: &mut WindowScratch, out: &mut [f32]) {
    let n = x.len();
    let w = 2 * r + 1;
    let len = n + 2 * r;
    let (p, g, h) = (
        &mut s.padded[..len],
        &mut s.prefix[..len],
        &mut s.suffix[..len],
    );
    p[..r].fill(0.0);
    p[r..r + n].copy_from_slice(x);
    p[r + n..].fill(0.0);
    // Block-wise running maxima, blocks of w starting at 0 (no division in the loop).
    for (gb, pb) in g.chunks_mut(w).zip(p.chunks(w)) {
        let mut m = 0.0f32;
        for (gi, &pi) in gb.iter_mut().zip(pb) {
            m = m.max(pi);
            *gi = m;
        }
    }
    for (hb, pb) in h.chunks_mut(w).zip(p.chunks(w)) {
        let mut m = 0.0f32;
        for (hi, &pi) in hb.iter_mut().zip(pb).rev() {
            m = m.max(pi);
            *hi = m;
        }
    }
    // The window of unit j is padded[j ..= j + 2r].
    for (j, o) in out.iter_mut().enumerate() {
        *o = h[j].max(g[j + 2 * r]);
    }
}

/// Eq. 2 for one unit: it wins when `F_j > 0` and `F_j` is the largest activity
/// within reach N (`local_max`, which includes F_j itself).
#[inline(always)]
pub(crate) fn wins(f: f32, local_max: f32) -> bool {
    f > 0.0 && f >= local_max
}

/// Eq. 3 for a unit that did not win: `γ·max{F_m : winner m, 0 < |m-j| ≤ N'}` when a
/// winner is that close (`winners_max` > 0), else 0. Never -0.0 (γ = -0.0 gives +0.0),
/// so G is +0.0 wherever it is not active (`active`), as the packed layout's moves of
/// G assume (`kernel::order`).
#[inline(always)]
pub(crate) fn enhanced(winners_max: f32, gamma: f32) -> f32 {
    if winners_max > 0.0 && gamma > 0.0 {
        gamma * winners_max
    } else {
        0.0
    }
}

/// Eq. 2 ([`wins`]) for every unit: `winner_j` iff `F_j > 0` and `F_j ≥ F_m` for every `|m - j| ≤ N` (ties all win).
/// `local_max` is scratch that receives the window maxima.
#[inline(always)]
pub(crate) fn winners(
    f: &[f32],
    n: usize,
    s: &mut WindowScratch,
    local_max: &mut [f32],
    win: &mut [bool],
) {
    window_max(f, n, s, local_max);
    for ((w, &fj), &mx) in win.iter_mut().zip(f).zip(local_max.iter()) {
        *w = wins(fj, mx);
    }
}

/// Eq. 3 ([`enhanced`]) for every unit: `G_j = F_j` for a winner; otherwise `γ·max{F_m : winner m, 0 < |m-j| ≤ N'}`
/// where such an m exists, else 0. `tmp` is scratch of length n_feat.
#[inline(always)]
pub(crate) fn contrast(
    f: &[f32],
    win: &[bool],
    n_local: usize,
    gamma: f32,
    s: &mut WindowScratch,
    tmp: &mut [f32],
    g: &mut [f32],
) {
    // Winners' activities, zero elsewhere: a non-winner j contributes 0 to its own
    // window, so the window maximum is the max over winners m ≠ j.
    for ((gj, &fj), &wj) in g.iter_mut().zip(f).zip(win) {
        *gj = if wj { fj } else { 0.0 };
    }
    window_max(g, n_local, s, tmp);
    // Every entry is written, a winner's again with F_j: a store under a mask would be
    // `vmaskmovps`, which AMD's cores run as microcode.
    for (((gj, &fj), &wj), &mx) in g.iter_mut().zip(f).zip(win).zip(tmp.iter()) {
        *gj = if wj { fj } else { enhanced(mx, gamma) };
    }
}

/// The indices of the non-zero entries of `g`, ascending, into `out`; returns how many.
/// Branch-free, so a random activity pattern costs no mispredictions; the sums over
/// active features (eq. 4, B.7, eq. 21) then visit them in the same order as a scan.
#[inline(always)]
pub(crate) fn active(g: &[f32], out: &mut [u32]) -> usize {
    let mut n = 0;
    // Eight at a time: a bit mask of the non-zero entries, then the indices its set
    // bits stand for, from a table (eight are written; `n` advances by the count).
    let (blocks, tail) = g.as_chunks::<8>();
    for (b, c) in blocks.iter().enumerate() {
        let mut mask = 0u8;
        for (l, &x) in c.iter().enumerate() {
            mask |= u8::from(x != 0.0) << l;
        }
        let base = (b * 8) as u32;
        let set = &SET_BITS[usize::from(mask)];
        let wide: [u32; 8] = core::array::from_fn(|l| base + u32::from(set[l]));
        // n ≤ 8b, so n + 8 ≤ g.len() ≤ out.len().
        if let Some(dst) = out.get_mut(n..n + 8) {
            dst.copy_from_slice(&wide);
        }
        n += mask.count_ones() as usize;
    }
    for (j, &gj) in tail.iter().enumerate() {
        out[n] = (g.len() - tail.len() + j) as u32;
        n += usize::from(gj != 0.0);
    }
    n
}

/// `SET_BITS[m]`: the positions of the set bits of the byte `m`, ascending, padded.
static SET_BITS: [[u8; 8]; 256] = {
    let mut t = [[0u8; 8]; 256];
    let mut m = 0;
    while m < 256 {
        let (mut k, mut bit) = (0, 0);
        while bit < 8 {
            if m & (1 << bit) != 0 {
                t[m][k] = bit as u8;
                k += 1;
            }
            bit += 1;
        }
        m += 1;
    }
    t
};

#[cfg(test)]
mod tests {
    use super::*;

    /// G is +0.0 wherever it is not active, even with γ = -0.0 (the packed layout
    /// moves only the active entries of G).
    #[test]
    fn a_silent_unit_is_positive_zero() {
        for gamma in [0.0, -0.0, 0.35] {
            for winners_max in [0.0, 0.6] {
                let g = enhanced(winners_max, gamma);
                assert!(g > 0.0 || g.to_bits() == 0, "{gamma} {winners_max}: {g}");
            }
        }
    }

    fn naive_max(x: &[f32], r: usize, j: usize) -> f32 {
        let lo = j.saturating_sub(r);
        let hi = (j + r).min(x.len() - 1);
        x[lo..=hi].iter().fold(0.0f32, |a, &b| a.max(b))
    }

    /// Reaches 0-19 (shifted copies up to 8, van Herk beyond) over random fields
    /// shorter than a block, one block, and several with a tail.
    #[test]
    fn window_max_equals_the_naive_scan() {
        let mut rng = crate::rng::NoiseRng::seed_from_u64(3);
        for n in [1, 5, 37, 64, 65, 250] {
            let x: alloc::vec::Vec<f32> = (0..n)
                .map(|_| if rng.bernoulli(0.3) { 0.0 } else { rng.unit() })
                .collect();
            for r in 0..20 {
                let mut s = WindowScratch::new(x.len(), 19).unwrap();
                let mut out = alloc::vec![0.0; x.len()];
                window_max(&x, r, &mut s, &mut out);
                for (j, &o) in out.iter().enumerate() {
                    assert_eq!(o, naive_max(&x, r, j), "n={n} r={r} j={j}");
                }
            }
        }
    }

    #[test]
    fn active_lists_the_non_zero_entries() {
        let mut out = [0u32; 5];
        let n = active(&[0.0, 0.3, 0.0, 0.1, 0.2], &mut out);
        assert_eq!(&out[..n], &[1, 3, 4]);
        let g: alloc::vec::Vec<f32> = (0..53).map(|i| ((i * 7919) % 3) as f32).collect();
        let mut out = [0u32; 53];
        let n = active(&g, &mut out);
        let naive: alloc::vec::Vec<u32> =
            (0..53).filter(|&j| g[j] != 0.0).map(|j| j as u32).collect();
        assert_eq!(&out[..n], &naive[..]);
    }

    #[test]
    fn eq2_and_eq3_by_hand() {
        // N = 2, N' = 1, γ = 0.35.
        let f = [0.1, 0.5, 0.2, 0.0, 0.0, 0.3, 0.3, 0.0];
        let mut s = WindowScratch::new(f.len(), 2).unwrap();
        let mut tmp = [0.0; 8];
        let mut win = [false; 8];
        winners(&f, 2, &mut s, &mut tmp, &mut win);
        // unit 1 beats 0..3; units 5 and 6 tie and both win; zeros never win.
        assert_eq!(win, [false, true, false, false, false, true, true, false]);
        let mut g = [0.0; 8];
        contrast(&f, &win, 1, 0.35, &mut s, &mut tmp, &mut g);
        let e = [
            0.35 * 0.5,
            0.5,
            0.35 * 0.5,
            0.0,
            0.35 * 0.3,
            0.3,
            0.3,
            0.35 * 0.3,
        ];
        assert_eq!(g, e);
    }
}
