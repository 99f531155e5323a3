//! How W and e are stored ([`Layout`]) and the choice of layout per network, from
//! what BENCHMARKS.md measured ("Packed or dense"); results never depend on it.

use crate::kernel::packed::SLOT_FEATURES;
use crate::kernel::simd::Kernel;

/// How W and e are stored (`Network::layout`). Results never depend on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Layout {
    /// Every input-feature pair, zeros off the mask, in aligned blocks of 64 features.
    Dense,
    /// Only the synapses on the mask, in blocks of 16 features.
    Packed,
}

impl Layout {
    /// The layout's name as `RRL_LAYOUT` spells it: `"dense"` or `"packed"`.
    pub fn name(self) -> &'static str {
        match self {
            Layout::Dense => "dense",
            Layout::Packed => "packed",
        }
    }

    /// The faster layout for this kernel and mask (`slots` is the packed layout's size
    /// in rows of 16, `pairs` the dense one's): packed when AVX-512 or AVX2 can take its
    /// inputs from registers (at most 32 inputs), or when it holds few enough of the dense pairs
    /// that even its gathers win ([`Layout::gather_break_even`]). With `std`,
    /// `RRL_LAYOUT=dense|packed` overrides it (for benchmarks and bug reports).
    pub(crate) fn choose(kernel: Kernel, n_in: usize, slots: usize, pairs: usize) -> Self {
        #[cfg(feature = "std")]
        match std::env::var("RRL_LAYOUT").as_deref() {
            Ok("dense") => return Layout::Dense,
            Ok("packed") => return Layout::Packed,
            _ => {}
        }
        Self::by_measurement(kernel, n_in, slots, pairs)
    }

    /// The fraction of the dense pairs, in percent, below which the packed layout with
    /// gathers beats the dense one: measured at 100 inputs × 1,000 features for
    /// `p_in` 0.05-0.35 (BENCHMARKS.md, "Packed or dense"); the three kernels' gathers
    /// differ (AVX-512 has a gather instruction, AVX2 a slower one, SSE2 none).
    fn gather_break_even(kernel: Kernel) -> usize {
        match kernel {
            Kernel::Portable => 20,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx2 => 12,
            #[cfg(target_arch = "x86_64")]
            Kernel::Avx512 => 25,
        }
    }

    /// [`Layout::choose`] without the override.
    fn by_measurement(kernel: Kernel, n_in: usize, slots: usize, pairs: usize) -> Self {
        if table_fits(kernel, n_in)
            || slots * SLOT_FEATURES * 100 < pairs * Self::gather_break_even(kernel)
        {
            Layout::Packed
        } else {
            Layout::Dense
        }
    }
}

/// Whether the packed passes can take the inputs from registers (`packed_avx512`,
/// `packed_avx2`).
#[cfg(target_arch = "x86_64")]
fn table_fits(kernel: Kernel, n_in: usize) -> bool {
    use crate::kernel::{packed_avx2, packed_avx512};
    kernel.has_avx512() && n_in <= packed_avx512::MAX_INPUTS
        || kernel.has_avx2_only() && n_in <= packed_avx2::MAX_INPUTS
}

#[cfg(not(target_arch = "x86_64"))]
fn table_fits(_: Kernel, _: usize) -> bool {
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_choice_follows_the_measurements() {
        let choose = Layout::by_measurement;
        assert_eq!(choose(Kernel::Portable, 22, 190, 22 * 256), Layout::Dense);
        assert_eq!(choose(Kernel::Portable, 200, 100, 200 * 64), Layout::Packed); // 12.5%
        assert_eq!(choose(Kernel::Portable, 200, 200, 200 * 64), Layout::Dense); // 25%
        for k in Kernel::available() {
            let packed = if k.has_avx512() || k.has_avx2_only() {
                Layout::Packed
            } else {
                Layout::Dense
            };
            assert_eq!(choose(k, 22, 190, 22 * 256), packed);
            assert_eq!(choose(k, 33, 300, 33 * 256), Layout::Dense);
        }
    }
}
