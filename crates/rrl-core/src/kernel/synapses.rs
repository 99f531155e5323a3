//! W and e (inputs → features) in the layout the step runs fastest with, and the
//! passes of eq. 1, 12, 14 and 24 over them.
//!
//! Two layouts give the same bits (each module says why): dense aligned blocks
//! (`blocks`, every input-feature pair) and packed (`packed`, only the synapses on the
//! mask). Which one a network uses is chosen once, when it is built, by [`Layout::choose`]
//! from what BENCHMARKS.md measured; results never depend on the choice.

use alloc::vec::Vec;

use crate::kernel::blocks::{BLOCK_FEATURES, Blocked, load_n};
use crate::kernel::dense;
use crate::kernel::layout::Layout;
use crate::kernel::learn_scratch::{self, LearnScratch};
use crate::kernel::looked::{Looked, PendingTrace};
use crate::kernel::packed::{self, Packed, SLOT_FEATURES};
use crate::kernel::simd::Kernel;
use crate::rule::eligibility::{self, Trace};
use crate::rule::hebbian::normalize;
use crate::{Error, memory};

/// The register-table passes of the kernel `k` (`packed_avx512`, `packed_avx2`) when
/// it has them and the inputs fit; returns whether one ran, and whether it applied
/// the pending eq. 14 (`trace`): only the AVX2 pass keeps its lookups (`looked`) and
/// applies it from them.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn fast_net_input(
    k: Kernel,
    p: &mut Packed,
    inv: Option<&[f32]>,
    x: &[f32],
    z: &mut [f32],
    looked: &mut Looked,
    trace: Option<PendingTrace<'_>>,
) -> (bool, bool) {
    if crate::kernel::packed_avx512::try_net_input(k, p, inv, x, z) {
        looked.forget();
        return (true, false);
    }
    let ran = crate::kernel::packed_avx2::try_net_input(k, p, inv, x, z, looked, trace);
    (ran, ran && trace.is_some())
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn fast_learn(
    k: Kernel,
    p: &mut Packed,
    trace: bool,
    c: &[f32],
    g: &[f32],
    kappa: f32,
    scratch: &mut LearnScratch,
) -> bool {
    crate::kernel::packed_avx512::try_learn(k, p, trace, c, g, kappa, scratch)
        || crate::kernel::packed_avx2::try_learn(k, p, trace, c, g, kappa, scratch)
}

/// No register-table passes off x86-64: the portable ones run.
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn fast_net_input(
    _: Kernel,
    _: &mut Packed,
    _: Option<&[f32]>,
    _: &[f32],
    _: &mut [f32],
    _: &mut Looked,
    _: Option<PendingTrace<'_>>,
) -> (bool, bool) {
    (false, false)
}

#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
fn fast_learn(
    _: Kernel,
    _: &mut Packed,
    _: bool,
    _: &[f32],
    _: &[f32],
    _: f32,
    _: &mut LearnScratch,
) -> bool {
    false
}

/// Z, G and M in the packed layout's order (`order`), between the passes and the
/// step's arrays by feature.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ByPosition {
    z: Vec<f32>,
    g: Vec<f32>,
    m: Vec<f32>,
}

/// W and e, in one of the two layouts.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Synapses {
    Dense {
        w: Blocked,
        e: Blocked,
    },
    /// With scratch for `(1-κ)·I_i` of the pending trace, for Z, G and M in the
    /// packed layout's order (`order`), the inputs each row looked up (`looked`), and
    /// whether this step's eq. 1 pass has applied the pending eq. 14 (`traced`).
    Packed {
        p: Packed,
        c: Vec<f32>,
        by_position: ByPosition,
        looked: Looked,
        traced: bool,
    },
}

impl Synapses {
    /// From MODEL.md §1.1's dense `[n_in, n_feat]` W, e and mask, in the layout chosen for
    /// `kernel`.
    pub(crate) fn new(
        w: &[f32],
        e: &[f32],
        mask: &[bool],
        n_in: usize,
        kernel: Kernel,
    ) -> Result<Self, Error> {
        let n_feat = w.len() / n_in.max(1);
        let pairs = n_in * n_feat.div_ceil(BLOCK_FEATURES) * BLOCK_FEATURES;
        let layout = Layout::choose(kernel, n_in, Packed::rows_for(mask, n_in)?, pairs);
        Self::new_in(layout, w, e, mask, n_in)
    }

    /// The same, in the given layout.
    pub(crate) fn new_in(
        layout: Layout,
        w: &[f32],
        e: &[f32],
        mask: &[bool],
        n_in: usize,
    ) -> Result<Self, Error> {
        match layout {
            Layout::Packed => Self::packed(Packed::from_dense(w, e, mask, n_in)?),
            Layout::Dense => Self::dense(w, e, n_in),
        }
    }

    fn packed(p: Packed) -> Result<Self, Error> {
        let c = memory::filled(0.0, p.n_in(), "n_inputs")?;
        let n = p.order().len();
        let zeros = |n| memory::filled(0.0, n, memory::FEATURES);
        // Z and G padded to whole blocks, so that the passes read and write every block
        // in place (the padding stays 0). M is not: the rates are computed over it.
        let whole = n.div_ceil(SLOT_FEATURES) * SLOT_FEATURES;
        let by_position = ByPosition {
            z: zeros(whole)?,
            g: zeros(whole)?,
            m: zeros(n)?,
        };
        let looked = Looked::new(p.n_rows(), p.n_in())?;
        let traced = false;
        Ok(Synapses::Packed {
            p,
            c,
            by_position,
            looked,
            traced,
        })
    }

    fn dense(w: &[f32], e: &[f32], n_in: usize) -> Result<Self, Error> {
        let n_feat = w.len() / n_in.max(1);
        let what = memory::SYNAPSES_IN;
        Ok(Synapses::Dense {
            w: Blocked::from_rows(w, n_in, n_feat, what)?,
            e: Blocked::from_rows(e, n_in, n_feat, what)?,
        })
    }

    pub(crate) fn layout(&self) -> Layout {
        match self {
            Synapses::Dense { .. } => Layout::Dense,
            Synapses::Packed { .. } => Layout::Packed,
        }
    }

    /// Eq. 1 without the noise, after the previous step's eq. 12 when `inv` is given.
    /// Returns whether the pass also applied the pending eq. 14 (`trace`, with G by
    /// feature): the AVX2 packed pass does when it kept the lookups of the trace's
    /// inputs (`looked`); then [`Synapses::learn`] is to be called without it.
    #[inline(always)]
    pub(crate) fn net_input(
        &mut self,
        k: Kernel,
        inv: Option<&[f32]>,
        trace: Option<Trace<'_>>,
        x: &[f32],
        z: &mut [f32],
    ) -> bool {
        let (p, at, looked, traced) = match self {
            Synapses::Dense { w, .. } => {
                dense::net_input(w, inv, x, z);
                return false;
            }
            Synapses::Packed {
                p,
                by_position,
                looked,
                traced,
                ..
            } => (p, by_position, looked, traced),
        };
        let pending = trace.filter(|t| looked.holds(t.inputs)).map(|t| {
            p.order().gather(t.g, &mut at.g);
            PendingTrace {
                g: &at.g,
                kappa: t.kappa,
            }
        });
        let ran;
        (ran, *traced) = fast_net_input(k, p, inv, x, &mut at.z, looked, pending);
        if !ran {
            looked.forget();
            packed::net_input(p, inv, x, &mut at.z);
        }
        p.order().scatter(&at.z, z);
        *traced
    }

    /// Eq. 24 and the column sums, after the previous step's eq. 14 when `trace` is
    /// given, as `dense::learn_in`; returns whether a column summed to 0. `m` and the
    /// trace's G are by feature; `scratch` ends in the layout's order (`order`).
    #[inline(always)]
    pub(crate) fn learn(
        &mut self,
        k: Kernel,
        trace: Option<Trace<'_>>,
        m: &[f32],
        alpha_r: f32,
        scratch: &mut LearnScratch,
    ) -> bool {
        let (p, c, at, traced) = match self {
            Synapses::Dense { w, e } => {
                return dense::learn_in(w, e, trace, false, m, alpha_r, scratch);
            }
            Synapses::Packed {
                p,
                c,
                by_position,
                traced,
                ..
            } => (p, c, by_position, core::mem::take(traced)),
        };
        let (mut g, mut kappa): (&[f32], f32) = (&[], 0.0);
        if let Some(t) = trace {
            for (ci, &x) in c.iter_mut().zip(t.inputs) {
                *ci = eligibility::input_factor(t.kappa, x);
            }
            p.order().gather_pair([m, t.g], [&mut at.m, &mut at.g]);
            (g, kappa) = (&at.g, t.kappa);
        } else {
            p.order().gather(m, &mut at.m);
        }
        // The trace, here or in this step's eq. 1 pass, leaves e clean.
        scratch.prepare(&at.m, alpha_r, trace.is_some() || traced);
        if !fast_learn(k, p, trace.is_some(), c, g, kappa, scratch) {
            match trace {
                Some(_) => packed::learn::<true>(p, c, g, kappa, scratch),
                None => packed::learn::<false>(p, c, g, kappa, scratch),
            }
        }
        learn_scratch::finish(scratch)
    }

    /// Eq. 12 at once, for a step in which a column summed to 0: `W ← flush(W·(1/s_j))`
    /// and the empty columns reset to `1/b_j` on the mask (`scratch` in the layout's
    /// order, as `learn` left it).
    #[cold]
    pub(crate) fn normalize(&mut self, mask: &[bool], fan: &[u32], scratch: &LearnScratch) {
        match self {
            Synapses::Dense { w, .. } => dense::normalize_in(w, mask, fan, scratch, true),
            Synapses::Packed { p, .. } => {
                let inv = scratch.inverse();
                for b in 0..p.nb() {
                    let inv_b = load_n::<SLOT_FEATURES>(inv, b);
                    for s in p.block_mut(b) {
                        for (wij, &v) in s.w.iter_mut().zip(&inv_b) {
                            *wij = normalize(*wij, v); // eq. 12
                        }
                    }
                }
                p.reset_empty(inv);
            }
        }
    }

    /// W and e as MODEL.md §1.1 stores them, with what is pending applied (`inv` in the
    /// layout's order, the trace's G by feature).
    pub(crate) fn write_dense(
        &self,
        inv: Option<&[f32]>,
        trace: Option<Trace<'_>>,
        w_out: &mut [f32],
        e_out: &mut [f32],
    ) {
        match self {
            Synapses::Dense { w, e } => {
                crate::kernel::deferred::write_dense(w, e, inv, trace, w_out, e_out)
            }
            Synapses::Packed { p, .. } => p.write_dense(inv, trace, w_out, e_out),
        }
    }

    /// Every e 0 (`reset_traces`).
    pub(crate) fn reset_traces(&mut self) {
        match self {
            Synapses::Dense { e, .. } => e.fill_zero(),
            Synapses::Packed { p, .. } => p.fill_zero_traces(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::NoiseRng;
    use crate::rule::eligibility::flush;

    /// One round of every pass on both layouts and every kernel: net input with and
    /// without a pending scale, eq. 14 pending or not (applied in eq. 1's pass or in
    /// eq. 24's), rates that empty some columns (the reset), and the dense write-back.
    /// Returns all the bits, and how many times eq. 1's pass applied eq. 14.
    fn passes(layout: Layout, k: Kernel, n_in: usize, seed: u64) -> (Vec<u32>, usize) {
        let n_feat = 70;
        let mut rng = NoiseRng::seed_from_u64(seed);
        let mask: Vec<bool> = (0..n_in * n_feat).map(|_| rng.bernoulli(0.3)).collect();
        let mut fan = vec![0u32; n_feat];
        for (idx, _) in mask.iter().enumerate().filter(|(_, on)| **on) {
            fan[idx % n_feat] += 1;
        }
        let on = |idx: usize, v: f32| if mask[idx] { v } else { 0.0 };
        let w: Vec<f32> = (0..mask.len()).map(|i| on(i, rng.unit())).collect();
        let e: Vec<f32> = (0..mask.len())
            .map(|i| on(i, flush(rng.symmetric(1.0) * [1.0, 1e-29][rng.index(2)])))
            .collect();
        let mut syn = Synapses::new_in(layout, &w, &e, &mask, n_in).unwrap();
        let mut scratch = LearnScratch::new(n_feat).unwrap();
        let m: Vec<f32> = (0..n_feat)
            .map(|_| [1.0, 0.3, 1e-30][rng.index(3)])
            .collect();
        let g: Vec<f32> = (0..n_feat)
            .map(|_| rng.unit() * f32::from(u8::from(rng.bernoulli(0.5))))
            .collect();
        let (mut out, mut pending, mut in_eq1) = (Vec::new(), false, 0);
        let mut prev: Option<Vec<f32>> = None; // the inputs of a pending eq. 14
        fn over<'a>(inputs: &'a [f32], g: &'a [f32]) -> Trace<'a> {
            let kappa = 0.37;
            Trace { inputs, g, kappa }
        }
        for round in 0..6 {
            let x: Vec<f32> = (0..n_in).map(|_| rng.symmetric(2.0)).collect();
            let mut z = vec![0.0; n_feat];
            let inv = pending.then(|| scratch.inverse().to_vec());
            // As the step does: a pending eq. 14 in eq. 1's pass where the layout and
            // kernel can (`looked`), else in eq. 24's.
            let trace = prev.as_deref().map(|x| over(x, &g));
            let traced = syn.net_input(k, inv.as_deref(), trace, &x, &mut z);
            in_eq1 += usize::from(traced);
            let trace = if traced { None } else { trace };
            let alpha_r = [0.05, -40.0, 1e-12][round % 3];
            // As the step does: eq. 12's scale is left pending unless a column emptied.
            pending = !syn.learn(k, trace, &m, alpha_r, &mut scratch);
            if !pending {
                syn.normalize(&mask, &fan, &scratch);
                out.push(u32::MAX); // marks a reset
            }
            // A trace over this round's inputs is left pending after the odd rounds.
            prev = (round % 2 == 1).then(|| x.clone());
            let (mut wd, mut ed) = (vec![9.0; mask.len()], vec![9.0; mask.len()]);
            // The write-back with this step's work pending.
            let inv = pending.then(|| scratch.inverse());
            syn.write_dense(inv, prev.as_deref().map(|x| over(x, &g)), &mut wd, &mut ed);
            out.extend(
                z.iter()
                    .chain(&wd)
                    .chain(&ed)
                    .chain(&syn.by_feature(scratch.inverse(), n_feat))
                    .map(|v| v.to_bits()),
            );
        }
        (out, in_eq1)
    }

    impl Synapses {
        /// The first `n` per-feature values the passes left in the layout's order, by
        /// feature.
        fn by_feature(&self, v: &[f32], n: usize) -> Vec<f32> {
            let mut out = v[..n].to_vec();
            if let Synapses::Packed { p, .. } = self {
                p.order().scatter(v, &mut out);
            }
            out
        }
    }

    #[test]
    fn both_layouts_give_the_same_bits_under_every_kernel() {
        let mut resets = 0;
        for (n_in, seed) in [(2, 1), (5, 1), (22, 2), (32, 3), (40, 4)] {
            let (dense, _) = passes(Layout::Dense, Kernel::Portable, n_in, seed);
            resets += dense.iter().filter(|&&b| b == u32::MAX).count();
            for k in Kernel::available() {
                for layout in [Layout::Dense, Layout::Packed] {
                    let (bits, in_eq1) = passes(layout, k, n_in, seed);
                    assert!(
                        bits == dense,
                        "{layout:?} under {k:?} differs, {n_in} inputs"
                    );
                    // The AVX2 packed pass applies both pending traces in eq. 1's pass.
                    let keeps = layout == Layout::Packed && k.has_avx2_only() && n_in <= 32;
                    assert_eq!(in_eq1, if keeps { 2 } else { 0 }, "{layout:?}, {k:?}");
                }
            }
        }
        assert!(resets > 0, "no column emptied: the reset was not tested");
    }
}
