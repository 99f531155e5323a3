//! The order in which the packed layout (`packed`) stores the features: by fan-in b_j,
//! largest first, ties in feature order.
//!
//! A block of the packed layout has as many rows as the largest fan-in among its 16
//! features, and every feature with fewer inputs pads the rest of its lane. In feature
//! order, at the paper's density (`p_in` = 0.35, 22 inputs, b_j about 7.7 on average), a
//! third of the lanes are padding; with the features sorted by fan-in, neighbours in a
//! block have nearly the same b_j and the padding nearly vanishes (BENCHMARKS.md,
//! "Features sorted by fan-in"). The passes over W and e do a third less work, and the
//! packed W, e and indices take 24.8 kB instead of 35.7 kB at the paper's size.
//!
//! Nothing a feature computes depends on where it is stored: each lane runs down its own
//! inputs in ascending order, as before, so every result keeps its bits. What changes is
//! only where each per-feature value sits: position `p` of the packed layout holds feature
//! [`FeatureOrder::feature`]`(p)`, and every per-feature array the packed passes read or
//! write (Z, G, the rates, the cut-offs, the column sums and their inverses) is in
//! position order. [`FeatureOrder::gather`] and [`FeatureOrder::scatter`] move values
//! between the two orders at the edges of the passes; where an array changed at a few
//! features only (M, eq. 21-23) or is zero but at a few (G, eq. 3), only those move
//! ([`FeatureOrder::gather_at`], [`FeatureOrder::gather_sparse`]).

use alloc::vec::Vec;

use crate::rule::within;
use crate::{Error, memory};

/// Position `p` of the packed layout holds feature `by_position[p]`; feature `j` is at
/// position `by_feature[j]` (the inverse permutation).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FeatureOrder {
    by_position: Vec<u32>,
    by_feature: Vec<u32>,
}

impl FeatureOrder {
    /// The features sorted by fan-in `fan` (b_j), largest first; equal fan-ins keep
    /// their feature order.
    pub(crate) fn by_fan(fan: &[u32]) -> Result<Self, Error> {
        let mut by_position = memory::filled(0u32, fan.len(), memory::FEATURES)?;
        for (j, p) in by_position.iter_mut().enumerate() {
            *p = j as u32;
        }
        // Unique keys, so the in-place sort (no buffer to allocate) is a stable one.
        by_position.sort_unstable_by_key(|&j| (core::cmp::Reverse(fan[j as usize]), j));
        let mut by_feature = memory::filled(0u32, fan.len(), memory::FEATURES)?;
        for (p, &j) in by_position.iter().enumerate() {
            by_feature[j as usize] = p as u32;
        }
        Ok(Self {
            by_position,
            by_feature,
        })
    }

    /// The feature stored at position `p` (`p` < the number of features).
    #[inline(always)]
    pub(crate) fn feature(&self, p: usize) -> usize {
        self.by_position[p] as usize
    }

    /// Features (and real positions).
    pub(crate) fn len(&self) -> usize {
        self.by_position.len()
    }

    /// `by_position[p] = by_feature[feature(p)]` for every real position (`by_position`
    /// keeps its padding). `by_feature` holds every feature (the step's arrays do).
    #[inline(always)]
    pub(crate) fn gather(&self, by_feature: &[f32], by_position: &mut [f32]) {
        debug_assert!(by_feature.len() >= self.len());
        let Some(last) = by_feature.len().checked_sub(1) else {
            return;
        };
        for (dst, &j) in by_position.iter_mut().zip(&self.by_position) {
            *dst = by_feature[within(j, last)];
        }
    }

    /// [`FeatureOrder::gather`] of an array that has changed since the last gather into
    /// `by_position` only at the features `changed`: only those are moved. Checked
    /// indexing, on purpose: with the clamps of the full moves, LLVM's AVX-512 version
    /// of this loop took 3.2% of a frozen step on a Zen 5 instead of 1.8-2.0% (`perf`).
    #[inline(always)]
    pub(crate) fn gather_at(&self, by_feature: &[f32], changed: &[u32], by_position: &mut [f32]) {
        for &j in changed {
            let j = j as usize;
            let p = self.by_feature.get(j).map(|&p| p as usize);
            let dst = p.and_then(|p| by_position.get_mut(p));
            if let (Some(&v), Some(dst)) = (by_feature.get(j), dst) {
                *dst = v;
            }
        }
    }

    /// [`FeatureOrder::gather`] of an array that is +0.0 outside the features `nonzero`
    /// (a superset of its non-zero entries will do): `by_position` is zeroed, padding
    /// included, and only those are moved.
    #[inline(always)]
    pub(crate) fn gather_sparse(
        &self,
        by_feature: &[f32],
        nonzero: &[u32],
        by_position: &mut [f32],
    ) {
        by_position.fill(0.0);
        self.gather_at(by_feature, nonzero, by_position);
    }

    /// Whether `by_position` holds [`FeatureOrder::gather`] of `by_feature`, bit for bit
    /// (the debug builds' check of the two above; allocates nothing).
    pub(crate) fn holds(&self, by_feature: &[f32], by_position: &[f32]) -> bool {
        let same = |(p, &v): (usize, &f32)| {
            by_feature.get(self.feature(p)).map(|x| x.to_bits()) == Some(v.to_bits())
        };
        by_position.len() >= self.len() && by_position[..self.len()].iter().enumerate().all(same)
    }

    /// `by_feature[feature(p)] = by_position[p]` for every real position (`by_position`
    /// holds every real position). Written as a gather through the inverse permutation:
    /// loads from scattered places vectorise, stores to them do not.
    #[inline(always)]
    pub(crate) fn scatter(&self, by_position: &[f32], by_feature: &mut [f32]) {
        debug_assert!(by_position.len() >= self.len());
        let Some(last) = by_position.len().checked_sub(1) else {
            return;
        };
        for (dst, &p) in by_feature.iter_mut().zip(&self.by_feature) {
            *dst = by_position[within(p, last)];
        }
    }
}

/// The fan-in b_j of each feature of `mask` (`[n_in, n_feat]`, row-major).
pub(crate) fn fans(mask: &[bool], n_in: usize) -> Result<Vec<u32>, Error> {
    let n_feat = mask.len() / n_in.max(1);
    let mut fan = memory::filled(0u32, n_feat, memory::FEATURES)?;
    for row in mask.chunks_exact(n_feat.max(1)).take(n_in) {
        for (b, &on) in fan.iter_mut().zip(row) {
            *b += u32::from(on);
        }
    }
    Ok(fan)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn largest_fan_first_ties_in_feature_order_and_the_moves_invert() {
        let order = FeatureOrder::by_fan(&[2, 5, 2, 7, 0]).unwrap();
        let at: Vec<usize> = (0..order.len()).map(|p| order.feature(p)).collect();
        assert_eq!(at, [3, 1, 0, 2, 4]);
        let by_feature = [10.0, 11.0, 12.0, 13.0, 14.0];
        let mut by_position = [9.0; 6]; // one padding position, kept
        order.gather(&by_feature, &mut by_position);
        assert_eq!(by_position, [13.0, 11.0, 10.0, 12.0, 14.0, 9.0]);
        let mut back = [0.0; 5];
        order.scatter(&by_position, &mut back);
        assert_eq!(back, by_feature);
    }

    /// The partial moves give the full gather's bits where their contract holds, and
    /// `holds` tells when they do not.
    #[test]
    fn partial_gathers_match_the_full_one() {
        let order = FeatureOrder::by_fan(&[2, 5, 2, 7, 0]).unwrap();
        let mut m = [1.0, 0.5, 0.25, 0.125, 1.0];
        let mut at = [0.0; 5];
        order.gather(&m, &mut at);
        (m[2], m[4]) = (0.75, 0.0625);
        assert!(!order.holds(&m, &at));
        order.gather_at(&m, &[2, 4], &mut at);
        assert!(order.holds(&m, &at));
        let g = [0.0, 0.9, 0.0, 0.3, 0.0];
        let mut at_g = [7.0; 6]; // one padding position, zeroed
        order.gather_sparse(&g, &[1, 3], &mut at_g);
        assert_eq!(at_g, [0.3, 0.9, 0.0, 0.0, 0.0, 0.0]);
        assert!(order.holds(&g, &at_g));
        order.gather_sparse(&g, &[3], &mut at_g); // not a superset of G's non-zeros
        assert!(!order.holds(&g, &at_g));
    }

    /// At the paper's size and density the sorted layout takes about a third fewer
    /// rows than blocks of consecutive features would, and `rows_for` counts them.
    #[test]
    fn sorting_by_fan_removes_most_of_the_padding() {
        use crate::kernel::packed::{Packed, SLOT_FEATURES};
        let (n_in, n_feat) = (22, 250);
        let mut rng = crate::rng::NoiseRng::seed_from_u64(5);
        let mask: Vec<bool> = (0..n_in * n_feat).map(|_| rng.bernoulli(0.35)).collect();
        let fan = fans(&mask, n_in).unwrap();
        let consecutive: u32 = fan
            .chunks(SLOT_FEATURES)
            .map(|c| c.iter().copied().max().unwrap_or(0))
            .sum();
        let sorted = Packed::rows_for(&mask, n_in).unwrap();
        let zeros = alloc::vec![0.0; mask.len()];
        let packed = Packed::from_dense(&zeros, &zeros, &mask, n_in).unwrap();
        assert_eq!(packed.n_rows(), sorted);
        let ideal = fan.iter().sum::<u32>().div_ceil(SLOT_FEATURES as u32) as usize;
        assert!(
            sorted < consecutive as usize * 3 / 4,
            "{sorted} of {consecutive}"
        );
        assert!(
            sorted <= ideal + n_feat.div_ceil(SLOT_FEATURES),
            "{sorted}, {ideal}"
        );
    }

    #[test]
    fn fans_count_each_column() {
        let mask = [true, false, true, true, true, false]; // 2 inputs × 3 features
        assert_eq!(fans(&mask, 2).unwrap(), [2, 1, 1]);
    }
}
