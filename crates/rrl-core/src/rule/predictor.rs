//! The reinforcement predictor: a linear TD(υ) learner on G (Appendix B, eq. 18-20;
//! MODEL.md §1.2 steps 6, 7.1-7.2, 10-11).

use super::eligibility::flush;
use super::projection::accumulate;
use super::within;

/// B.7: `P(x) = G·W̄`, summed in feature order over the active features `act` (the
/// non-zero entries of G; silent features add exactly nothing).
/// Indexed through [`super::within`], which drops the bounds checks from the chain.
#[inline(always)]
pub(crate) fn predict(g: &[f32], pred_w: &[f32], act: &[u32]) -> f32 {
    let n = g.len().min(pred_w.len());
    let (Some(last), g, w) = (n.checked_sub(1), &g[..n], &pred_w[..n]) else {
        return 0.0;
    };
    let mut p = 0.0f32;
    for &j in act {
        let j = within(j, last);
        p = accumulate(p, g[j], w[j]);
    }
    p
}

/// Eq. 20: the internal reinforcement `R' = R + λ·P_new - p`.
#[inline(always)]
pub(crate) fn internal_reinforcement(reward: f32, lambda: f32, p_new: f32, p_prev: f32) -> f32 {
    reward + lambda * p_new - p_prev
}

/// B.5 for one feature: `W̄_j ← W̄_j + μ·R'·W̿_j`, evaluated as `W̄_j + (μ·R')·W̿_j`.
#[inline(always)]
pub(crate) fn update(w: f32, mu_r: f32, trace: f32) -> f32 {
    w + mu_r * trace
}

/// B.8 for one feature: `W̿_j ← flush(G_j + υ·W̿_j)`, flushed below
/// [`super::eligibility::TRACE_FLOOR`] like the other traces.
#[inline(always)]
pub(crate) fn trace_one(trace: f32, g: f32, upsilon: f32) -> f32 {
    flush(g + upsilon * trace)
}

/// B.5 ([`update`]) for every feature, into `out`.
#[inline(always)]
pub(crate) fn learn_into(
    pred_w: &[f32],
    pred_trace: &[f32],
    mu: f32,
    r_internal: f32,
    out: &mut [f32],
) {
    let mu_r = mu * r_internal;
    for ((o, &w), &t) in out.iter_mut().zip(pred_w).zip(pred_trace) {
        *o = update(w, mu_r, t);
    }
}

/// B.8 ([`trace_one`]) for every feature.
#[inline(always)]
pub(crate) fn trace(pred_trace: &mut [f32], g: &[f32], upsilon: f32) {
    for (t, &gj) in pred_trace.iter_mut().zip(g) {
        *t = trace_one(*t, gj, upsilon);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn td_step_by_hand() {
        let g = [0.5, 0.0, 1.0];
        let mut w = [0.2, 9.0, -0.4];
        assert_eq!(predict(&g, &w, &[0, 2]), 0.5 * 0.2 + 1.0 * -0.4);
        // R' = 0.8 + 0.85·(-0.3) - 0.1 = 0.445
        let r = internal_reinforcement(0.8, 0.85, -0.3, 0.1);
        assert!((r - 0.445).abs() < 1e-6);
        let mut out = [0.0; 3];
        learn_into(&w, &[1.0, 0.0, 2.0], 0.01, 0.5, &mut out);
        w = out;
        assert_eq!(w, [0.2 + 0.005, 9.0, -0.4 + 0.01]);
        let mut t = [1.0, 2.0, 0.0];
        trace(&mut t, &g, 0.5);
        assert_eq!(t, [1.0, 1.0, 1.0]);
    }
}
