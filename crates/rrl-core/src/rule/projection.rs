//! The two sparse projections, W (inputs → features) and W' (features → actions), as
//! the rule defines them: each term of the net input (eq. 1) and of the votes (eq. 4),
//! the random masks (MODEL.md §1.1) and the initial weights on them (eq. 6-7).

use alloc::vec::Vec;

use crate::rng::NoiseRng;
use crate::{Error, memory};

/// One term of eq. 1, `Z_j += W_ij·I_i` (and of eq. 4, `A_k += W'_jk·G_j`): sums are
/// accumulated in index order, as a scalar loop would.
#[inline(always)]
pub(crate) fn accumulate(acc: f32, w: f32, x: f32) -> f32 {
    acc + w * x
}

/// Eq. 6 (eq. 7 for W'): the weight of each connection of a unit with `fan` = b_j
/// connections, `1/b_j`; also what eq. 12-13 reset an emptied column or row to.
#[inline(always)]
pub(crate) fn uniform(fan: u32) -> f32 {
    1.0 / fan as f32
}

/// A random mask of `rows × cols` where each entry is set with probability `p`, and
/// each *group* (column when `per_column`, else row) left empty gets one entry drawn
/// uniformly. Returns the mask and each group's fan (b_j of eq. 6, b'_j of eq. 7).
pub(crate) fn random_mask(
    rng: &mut NoiseRng,
    rows: usize,
    cols: usize,
    p: f32,
    per_column: bool,
    what: &'static str,
) -> Result<(Vec<bool>, Vec<u32>), Error> {
    let mut mask = memory::filled(false, rows * cols, what)?;
    for m in mask.iter_mut() {
        *m = rng.bernoulli(p);
    }
    let groups = if per_column { cols } else { rows };
    let len = if per_column { rows } else { cols };
    let at = |g: usize, t: usize| {
        if per_column {
            t * cols + g
        } else {
            g * cols + t
        }
    };
    let mut fan = memory::filled(0u32, groups, memory::FEATURES)?;
    for (g, b) in fan.iter_mut().enumerate() {
        *b = (0..len).filter(|&t| mask[at(g, t)]).count() as u32;
        if *b == 0 {
            mask[at(g, rng.index(len))] = true;
            *b = 1;
        }
    }
    Ok((mask, fan))
}

/// Fan of each column (`per_column`) or row of a mask; used when a state is loaded.
pub(crate) fn fan_of(mask: &[bool], rows: usize, cols: usize, per_column: bool, fan: &mut [u32]) {
    fan.fill(0);
    for r in 0..rows {
        for c in 0..cols {
            if mask[r * cols + c] {
                fan[if per_column { c } else { r }] += 1;
            }
        }
    }
}

/// W_ij = 1/b_j on the mask, 0 elsewhere (eq. 6; eq. 7 with rows for W').
pub(crate) fn uniform_on_mask(
    mask: &[bool],
    fan: &[u32],
    cols: usize,
    per_column: bool,
    what: &'static str,
) -> Result<Vec<f32>, Error> {
    let w = mask.iter().enumerate().map(|(idx, &on)| {
        let g = if per_column { idx % cols } else { idx / cols };
        if on { uniform(fan[g]) } else { 0.0 }
    });
    memory::collected(mask.len(), w, what)
}
