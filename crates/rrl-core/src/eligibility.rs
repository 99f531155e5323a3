//! Eligibility traces of W (eq. 14; eq. 15 for W' is in `output`), discretised exactly
//! over one step.
//!
//! `τ de/dt = -e + x` held over one step gives `e ← κ·e + (1-κ)·x` with `κ = exp(-1/τ)`.
//!
//! A trace decays geometrically and would spend many steps as an f32 subnormal before
//! reaching zero; subnormal arithmetic costs about a hundred times a normal operation
//! on x86, which made a step 25× slower. So a trace whose magnitude falls below
//! [`TRACE_FLOOR`] (2^-100) is set to exactly 0. It then changes any weight by at most
//! α·|R'|·2^-100 less than SPEC 1.2's formula would: far below f32 resolution of a
//! weight of ordinary size. (A deliberate, documented departure; see DEVIATIONS.)

use crate::blocks::{Blocked, L, load};

/// Traces (e, e', W̿) smaller in magnitude than this are flushed to 0: 2^-100.
pub const TRACE_FLOOR: f32 = 7.888_609e-31;

/// `x`, or 0 when `|x| < TRACE_FLOOR`.
#[inline(always)]
pub(crate) fn flush(x: f32) -> f32 {
    if x.abs() < TRACE_FLOOR { 0.0 } else { x }
}

/// Eq. 14: `e_ij ← κ·e_ij + (1-κ)·I_i·G_j·W_ij` (with the updated W).
/// Evaluated as `κ·e + ((1-κ)·I_i)·G_j·W_ij`.
#[inline(always)]
pub(crate) fn trace_in(e: &mut Blocked, w: &Blocked, inputs: &[f32], g: &[f32], kappa: f32) {
    for b in 0..w.nb() {
        let g_b = load(g, b);
        let rows = e.column_mut(b).zip(w.column(b));
        for ((e_b, w_b), &x) in rows.zip(inputs) {
            trace_block(e_b, w_b, (1.0 - kappa) * x, &g_b, kappa);
        }
    }
}

/// The second half of eq. 12 (`W_ij ← W_ij·(1/s_j)`, flushed) fused with eq. 14 in one
/// pass over W and e: the same arithmetic as `projection::normalize_in` followed by
/// [`trace_in`], for the usual case where no column of W summed to 0.
#[inline(always)]
pub(crate) fn normalize_and_trace_in(
    e: &mut Blocked,
    w: &mut Blocked,
    inv: &[f32],
    inputs: &[f32],
    g: &[f32],
    kappa: f32,
) {
    for b in 0..w.nb() {
        let (g_b, inv_b) = (load(g, b), load(inv, b));
        let rows = e.column_mut(b).zip(w.column_mut(b));
        for ((e_b, w_b), &x) in rows.zip(inputs) {
            for (wij, &v) in w_b.iter_mut().zip(&inv_b) {
                *wij = flush(*wij * v); // eq. 12
            }
            trace_block(e_b, w_b, (1.0 - kappa) * x, &g_b, kappa);
        }
    }
}

/// Eq. 14 on one block: `e ← flush(κ·e + (c·G_j)·W_ij)` with `c = (1-κ)·I_i`.
#[inline(always)]
fn trace_block(e: &mut [f32; L], w: &[f32; L], c: f32, g: &[f32; L], kappa: f32) {
    for l in 0..L {
        e[l] = flush(kappa * e[l] + c * g[l] * w[l]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_step_by_hand() {
        // 2 inputs × 2 features, κ = 0.5.
        let mut e = Blocked::from_rows(&[0.2, 0.0, 0.0, 0.4], 2, 2);
        let w = Blocked::from_rows(&[0.5, 1.0, 0.5, 0.0], 2, 2);
        trace_in(&mut e, &w, &[1.0, 2.0], &[0.6, 0.0], 0.5);
        // e00 = 0.1 + 0.5·1·0.6·0.5; e01 = 0 + 0; e10 = 0 + 0.5·2·0.6·0.5; e11 = 0.2
        let mut back = [0.0; 4];
        e.to_rows(&mut back);
        assert_eq!(back, [0.1 + 0.15, 0.0, 0.3, 0.2]);
    }

    #[test]
    fn a_trace_decaying_below_the_floor_becomes_zero() {
        let mut e = Blocked::from_rows(&[2.0 * TRACE_FLOOR], 1, 1);
        trace_in(&mut e, &Blocked::zeros(1, 1), &[1.0], &[0.0], 0.367_879_4);
        assert_eq!(e.at(0, 0), 0.0);
        assert_eq!(flush(-TRACE_FLOOR), -TRACE_FLOOR);
    }
}
