//! The AVX2 passes against the portable ones of `packed`, bit for bit.

use super::*;
use crate::kernel::learn_scratch::LearnScratch;
use crate::kernel::looked::{Looked, PendingTrace};
use crate::kernel::packed;
use crate::kernel::packed::Packed;
use crate::rng::NoiseRng;
use crate::rule::eligibility::flush;
use crate::rule::eligibility::input_factor;
use alloc::vec::Vec;

/// Random W, e and mask for `n_in` inputs × 45 features (three slots, the last part
/// padding), with traces and rates at and around the cut-offs.
fn random_packed(rng: &mut NoiseRng, n_in: usize) -> (Packed, usize) {
    let n_feat = 45;
    let mask: Vec<bool> = (0..n_in * n_feat).map(|_| rng.bernoulli(0.4)).collect();
    let on = |m: bool, v: f32| if m { v } else { 0.0 };
    let w: Vec<f32> = mask.iter().map(|&m| on(m, rng.unit())).collect();
    let e: Vec<f32> = (mask.iter())
        .map(|&m| {
            on(
                m,
                flush(rng.symmetric(1.0) * [1.0, 1e-29, 0.0][rng.index(3)]),
            )
        })
        .collect();
    (Packed::from_dense(&w, &e, &mask, n_in).unwrap(), n_feat)
}

/// Both passes here against `packed`'s (the `rule` functions lane by lane), bit
/// for bit: eq. 1 with and without a pending eq. 12, eq. 24 with and without a
/// pending eq. 14, with and without cut-offs, for every table size (1 to 32 inputs).
#[test]
fn the_intrinsic_passes_give_the_bits_of_the_rule_functions() {
    if !std::is_x86_feature_detected!("avx2") {
        return; // nothing to compare on this CPU
    }
    let mut rng = NoiseRng::seed_from_u64(23);
    for round in 0..96 {
        let n_in = [1, 7, 8, 9, 16, 17, 22, 24, 25, 32, 5, 30][round % 12];
        let (mut fast, n_feat) = random_packed(&mut rng, n_in);
        let mut slow = fast.clone();
        let x: Vec<f32> = (0..n_in).map(|_| rng.symmetric(2.0)).collect();
        let inv: Vec<f32> = (0..n_feat).map(|_| 0.5 + rng.unit()).collect();
        let inv = (round % 2 == 0).then_some(&inv[..]);
        let (mut z_fast, mut z_slow) = (alloc::vec![0.0; n_feat], alloc::vec![0.0; n_feat]);
        let mut looked = Looked::new(fast.n_rows(), n_in).unwrap();
        let k = Kernel::Avx2;
        assert!(try_net_input(
            k,
            &mut fast,
            inv,
            &x,
            &mut z_fast,
            &mut looked,
            None
        ));
        assert!(looked.holds(&x));
        packed::net_input(&mut slow, inv, &x, &mut z_slow);
        let bits = |v: &[f32]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&z_fast), bits(&z_slow), "eq. 1, round {round}");
        assert_eq!(fast, slow, "eq. 12, round {round}");

        let m: Vec<f32> = (0..n_feat)
            .map(|_| [1.0, 0.3, 1e-30][rng.index(3)])
            .collect();
        let g: Vec<f32> = (0..n_feat).map(|_| rng.unit()).collect();
        let c: Vec<f32> = x.iter().map(|&v| input_factor(0.37, v)).collect();
        let alpha_r = [0.05, -40.0, 1e-12][round % 3];
        let trace = (round / 2) % 2 == 0;
        let mut s_fast = LearnScratch::new(n_feat).unwrap();
        let mut s_slow = LearnScratch::new(n_feat).unwrap();
        s_fast.prepare(&m, alpha_r, trace);
        s_slow.prepare(&m, alpha_r, trace);
        assert!(try_learn(k, &mut fast, trace, &c, &g, 0.37, &mut s_fast));
        match trace {
            true => packed::learn::<true>(&mut slow, &c, &g, 0.37, &mut s_slow),
            false => packed::learn::<false>(&mut slow, &c, &g, 0.37, &mut s_slow),
        }
        assert_eq!(fast, slow, "eq. 14 and 24, round {round}");
        assert_eq!(
            bits(s_fast.inverse()),
            bits(s_slow.inverse()),
            "column sums, round {round}"
        );

        // The next step: eq. 14 over `x` (which `looked` kept) in eq. 1's pass over
        // new inputs, then eq. 24 without it; against eq. 14 in eq. 24's pass.
        let x2: Vec<f32> = (0..n_in).map(|_| rng.symmetric(2.0)).collect();
        let pending = Some(PendingTrace { g: &g, kappa: 0.37 });
        assert!(try_net_input(
            k,
            &mut fast,
            inv,
            &x2,
            &mut z_fast,
            &mut looked,
            pending
        ));
        packed::net_input(&mut slow, inv, &x2, &mut z_slow);
        assert_eq!(
            bits(&z_fast),
            bits(&z_slow),
            "eq. 1 after eq. 14, round {round}"
        );
        s_fast.prepare(&m, alpha_r, true);
        s_slow.prepare(&m, alpha_r, true);
        assert!(try_learn(k, &mut fast, false, &c, &g, 0.37, &mut s_fast));
        packed::learn::<true>(&mut slow, &c, &g, 0.37, &mut s_slow);
        assert_eq!(fast, slow, "eq. 14 in eq. 1's pass, round {round}");
        assert_eq!(
            bits(s_fast.inverse()),
            bits(s_slow.inverse()),
            "round {round}"
        );
    }
}
