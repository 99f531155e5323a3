//! Both layouts, every kernel: the same bits, pass by pass.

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
    let rates = [1.0, 0.3, 1e-30];
    let mut m: Vec<f32> = (0..n_feat).map(|_| rates[rng.index(3)]).collect();
    let g: Vec<f32> = (0..n_feat)
        .map(|_| rng.unit() * f32::from(u8::from(rng.bernoulli(0.5))))
        .collect();
    let nonzero: Vec<u32> = (0..n_feat as u32)
        .filter(|&j| g[j as usize] != 0.0)
        .collect();
    let (mut out, mut pending, mut in_eq1) = (Vec::new(), false, 0);
    let mut prev: Option<Vec<f32>> = None; // the inputs of a pending eq. 14
    fn over<'a>(inputs: &'a [f32], g: &'a [f32], nonzero: &'a [u32]) -> Trace<'a> {
        let kappa = 0.37;
        Trace {
            inputs,
            g,
            nonzero,
            kappa,
        }
    }
    for round in 0..6 {
        let x: Vec<f32> = (0..n_in).map(|_| rng.symmetric(2.0)).collect();
        let mut z = vec![0.0; n_feat];
        let inv = pending.then(|| scratch.inverse().to_vec());
        // As the step does: a pending eq. 14 in eq. 1's pass where the layout and
        // kernel can (`looked`), else in eq. 24's.
        let trace = prev.as_deref().map(|x| over(x, &g, &nonzero));
        let traced = syn.net_input(k, inv.as_deref(), trace, &x, &mut z);
        in_eq1 += usize::from(traced);
        let trace = if traced { None } else { trace };
        let alpha_r = [0.05, -40.0, 1e-12][round % 3];
        // As the step does: eq. 12's scale is left pending unless a column emptied.
        // As the step does: M changed since the last pass only at the listed features
        // (none in the first round), which the packed layout moves alone.
        let changed: Vec<u32> = match round {
            0 => Vec::new(),
            _ => (0..3).map(|_| rng.index(n_feat) as u32).collect(),
        };
        for &j in &changed {
            m[j as usize] = rates[rng.index(3)];
        }
        let plasticity = Plasticity {
            m: &m,
            changed: &changed,
        };
        pending = !syn.learn(k, trace, plasticity, alpha_r, &mut scratch);
        if !pending {
            syn.normalize(&mask, &fan, &scratch);
            out.push(u32::MAX); // marks a reset
        }
        // A trace over this round's inputs is left pending after the odd rounds.
        prev = (round % 2 == 1).then(|| x.clone());
        let (mut wd, mut ed) = (vec![9.0; mask.len()], vec![9.0; mask.len()]);
        // The write-back with this step's work pending.
        let inv = pending.then(|| scratch.inverse());
        let trace = prev.as_deref().map(|x| over(x, &g, &nonzero));
        syn.write_dense(inv, trace, &mut wd, &mut ed);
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
