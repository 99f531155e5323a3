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

mod fast;
use fast::{fast_learn, fast_net_input};

/// Z, G and M in the packed layout's order (`order`), between the passes and the
/// step's arrays by feature. M is kept across steps (`m_current`, from the first
/// [`Synapses::learn`] on): a step changes it only at some of the previous step's
/// active features (eq. 21-23), and only those are moved; G is moved from its non-zero
/// entries alone.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ByPosition {
    z: Vec<f32>,
    g: Vec<f32>,
    m: Vec<f32>,
    m_current: bool,
}

/// M by feature (eq. 23) for eq. 24's pass, and the features at which it may have
/// changed since the previous pass (the packed layout moves only those into its copy).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Plasticity<'a> {
    pub(crate) m: &'a [f32],
    pub(crate) changed: &'a [u32],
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
            m_current: false,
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
            p.order().gather_sparse(t.g, t.nonzero, &mut at.g);
            debug_assert!(p.order().holds(t.g, &at.g), "G non-zero off its list");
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
    /// given, as `dense::learn_in`; returns whether a column summed to 0. M and the
    /// trace's G are by feature; `scratch` ends in the layout's order (`order`).
    #[inline(always)]
    pub(crate) fn learn(
        &mut self,
        k: Kernel,
        trace: Option<Trace<'_>>,
        m: Plasticity<'_>,
        alpha_r: f32,
        scratch: &mut LearnScratch,
    ) -> bool {
        let (p, c, at, traced) = match self {
            Synapses::Dense { w, e } => {
                return dense::learn_in(w, e, trace, false, m.m, alpha_r, scratch);
            }
            Synapses::Packed {
                p,
                c,
                by_position,
                traced,
                ..
            } => (p, c, by_position, core::mem::take(traced)),
        };
        if at.m_current {
            p.order().gather_at(m.m, m.changed, &mut at.m);
        } else {
            p.order().gather(m.m, &mut at.m);
            at.m_current = true;
        }
        debug_assert!(p.order().holds(m.m, &at.m), "M changed off its list");
        let (mut g, mut kappa): (&[f32], f32) = (&[], 0.0);
        if let Some(t) = trace {
            for (ci, &x) in c.iter_mut().zip(t.inputs) {
                *ci = eligibility::input_factor(t.kappa, x);
            }
            p.order().gather_sparse(t.g, t.nonzero, &mut at.g);
            debug_assert!(p.order().holds(t.g, &at.g), "G non-zero off its list");
            (g, kappa) = (&at.g, t.kappa);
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
mod tests;
