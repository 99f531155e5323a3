//! `dense`'s test: the cut-off skipped on clean traces changes no bit.

use super::*;
use crate::rng::NoiseRng;
use crate::rule::eligibility::{TRACE_FLOOR, flush};
use alloc::vec;
use alloc::vec::Vec;

/// Eq. 24's pass with the cut-off skipped where it may be (clean e) gives the same
/// bits as with it applied everywhere, for rates large, small and 0, including
/// subnormal products, and weights and traces at and around the 2^-100 floor.
#[test]
fn skipping_the_cut_off_on_clean_traces_changes_no_bit() {
    let (rows, cols) = (7, 150);
    let mut rng = NoiseRng::seed_from_u64(5);
    let pick = |rng: &mut NoiseRng, tiny: f32| match rng.index(4) {
        0 => 0.0,
        1 => tiny * (1.0 + rng.unit()),
        _ => rng.symmetric(1.0),
    };
    for round in 0..50 {
        let e_dense: Vec<f32> = (0..rows * cols)
            .map(|_| flush(pick(&mut rng, TRACE_FLOOR)))
            .collect();
        let w_dense: Vec<f32> = (0..rows * cols)
            .map(|_| flush(pick(&mut rng, TRACE_FLOOR).abs()))
            .collect();
        // A third of the rounds with every M_j large (the skip applies), the others
        // with some columns all but frozen (it must not, in their blocks).
        let m: Vec<f32> = (0..cols)
            .map(|_| match (round % 3, rng.index(4)) {
                (1, 0) => 1e-30,
                (1, 1) => 1e-9,
                // a_j = 0.03·1e-7 ≈ 2^-28.3: cut-offs just above 2^-100, where
                // neither shortcut may skip the cut-off
                (2, 0 | 1) => 1e-7,
                _ => 0.5 + 0.5 * rng.unit(),
            })
            .collect();
        let alpha_r = [0.0, 1e-12, 0.03, -0.5][round % 4];
        let mut out = Vec::new();
        for clean in [false, true] {
            let (mut w, mut e) = (
                Blocked::from_rows(&w_dense, rows, cols, "w").unwrap(),
                Blocked::from_rows(&e_dense, rows, cols, "e").unwrap(),
            );
            let mut scratch = LearnScratch::new(cols).unwrap();
            let empty = learn_in(&mut w, &mut e, None, clean, &m, alpha_r, &mut scratch);
            let mut w_back = vec![0.0; rows * cols];
            w.to_rows(&mut w_back);
            let bits: Vec<u32> = w_back
                .iter()
                .chain(scratch.inverse())
                .map(|x| x.to_bits())
                .collect();
            out.push((empty, bits));
        }
        assert_eq!(out[0], out[1], "round {round}");
    }
}

/// W''s one pass gives the bits of eq. 25's pass and eq. 13's after it: W, e and the
/// reciprocals, with and without a pending trace, with a row that sums to 0 (reset to
/// 1/b' on its mask) and a size that leaves a partial last block.
#[test]
fn the_one_pass_of_w_prime_is_the_two_passes() {
    let (rows, cols) = (6, 150);
    let mut rng = NoiseRng::seed_from_u64(9);
    for round in 0..12 {
        let mask: Vec<bool> = (0..rows * cols).map(|_| rng.bernoulli(0.8)).collect();
        let mut fan = vec![0u32; cols];
        for (i, &on) in mask.iter().enumerate() {
            fan[i % cols] += u32::from(on);
        }
        let w_dense: Vec<f32> = (0..rows * cols)
            .map(|i| {
                if mask[i] && i % cols != 7 {
                    rng.unit()
                } else {
                    0.0
                }
            })
            .collect();
        let e_dense: Vec<f32> = (0..rows * cols)
            .map(|i| {
                if i % cols == 7 {
                    0.0
                } else {
                    flush(rng.symmetric(1.0))
                }
            })
            .collect();
        let m: Vec<f32> = (0..cols).map(|_| rng.unit()).collect();
        let g: Vec<f32> = (0..cols).map(|_| rng.unit()).collect();
        let chosen: Vec<f32> = (0..rows)
            .map(|k| f32::from(u8::from(k == round % rows)))
            .collect();
        let all: Vec<u32> = (0..cols as u32).collect(); // a superset of G's non-zeros
        let trace = (round % 2 == 0).then_some(Trace {
            inputs: &chosen,
            g: &g,
            nonzero: &all,
            kappa: 0.6,
        });
        let alpha_r = [0.3, -0.8, 1e-12][round % 3];
        let mut out = Vec::new();
        for one_pass in [false, true] {
            let (mut w, mut e) = (
                Blocked::from_rows(&w_dense, rows, cols, "w").unwrap(),
                Blocked::from_rows(&e_dense, rows, cols, "e").unwrap(),
            );
            let mut scratch = LearnScratch::new(cols).unwrap();
            if one_pass {
                let reset = (&mask[..], &fan[..]);
                learn_normalize_in(
                    &mut w,
                    &mut e,
                    trace,
                    false,
                    &m,
                    alpha_r,
                    reset,
                    &mut scratch,
                );
            } else {
                let empty = learn_in(&mut w, &mut e, trace, false, &m, alpha_r, &mut scratch);
                normalize_in(&mut w, &mask, &fan, &scratch, empty);
            }
            let (mut w_back, mut e_back) = (vec![0.0; rows * cols], vec![0.0; rows * cols]);
            w.to_rows(&mut w_back);
            e.to_rows(&mut e_back);
            let bits: Vec<u32> = (w_back.iter().chain(&e_back))
                .chain(&scratch.inverse()[..cols])
                .map(|x| x.to_bits())
                .collect();
            out.push(bits);
        }
        assert_eq!(out[0], out[1], "round {round}");
    }
}
