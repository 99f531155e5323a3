//! The dispatch to the register-table passes (`packed_avx512`, `packed_avx2`) of the
//! packed layout, where the kernel has them; elsewhere the portable passes run.

use crate::kernel::learn_scratch::LearnScratch;
use crate::kernel::looked::{Looked, PendingTrace};
use crate::kernel::packed::Packed;
use crate::kernel::simd::Kernel;

/// The register-table passes of the kernel `k` (`packed_avx512`, `packed_avx2`) when
/// it has them and the inputs fit; returns whether one ran, and whether it applied
/// the pending eq. 14 (`trace`): only the AVX2 pass keeps its lookups (`looked`) and
/// applies it from them.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) fn fast_net_input(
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
pub(super) fn fast_learn(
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
pub(super) fn fast_net_input(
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
pub(super) fn fast_learn(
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
