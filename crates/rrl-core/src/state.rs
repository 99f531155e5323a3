//! The network's learned and transient state, under MODEL.md §1.1's names, and the checks
//! that a state handed in from outside (`set_state`, a checkpoint) is consistent.

use alloc::vec::Vec;

use crate::memory::{self, FEATURES, SYNAPSES_IN, SYNAPSES_OUT};
use crate::{Error, NetworkConfig};

/// How far a column of W (or a row of W') may sum from 1 and still be accepted by
/// [`NetworkState::validate`]: f32 rounding of a normalised sum is far below this.
pub const SUM_TOLERANCE: f32 = 1e-4;

/// Largest magnitudes a state may hold, per key. A step with inputs and rewards within
/// [`crate::MAX_INPUT`] / [`crate::MAX_REWARD`] cannot produce more (e ≤ I·G·W ≤ 10^12,
/// G ≤ max Z ≤ 10^6 + noise), and from these bounds no product of the next step can
/// overflow; a state from outside (`set_state`, a checkpoint) that exceeds them is
/// refused rather than stepped into infinity. `p` is held to what a step may leave,
/// [`crate::MAX_PREDICTION`].
pub const STATE_BOUNDS: [(&str, f32); 8] = [
    ("elig_in", 1e13),
    ("elig_out", 1e13),
    ("max_z", 1e7),
    ("g", 1e7),
    ("pred_trace", 1e20),
    ("pred_w", 1e30),
    ("solid", 1e30),
    ("p", crate::MAX_PREDICTION),
];

fn bound(key: &str) -> f32 {
    STATE_BOUNDS
        .iter()
        .find(|(k, _)| *k == key)
        .map_or(f32::MAX, |&(_, b)| b)
}

fn within(key: &'static str, v: &[f32]) -> Result<(), Error> {
    let b = bound(key);
    if v.iter().any(|x| x.abs() > b) {
        return invalid(
            key,
            "a value larger than any step can produce (see STATE_BOUNDS)",
        );
    }
    Ok(())
}

/// MODEL.md §1.1's state. Matrices are row-major: `w_in[i * n_feat + j]` is W_ij,
/// `w_out[j * n_act + k]` is W'_jk.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NetworkState {
    /// W `[n_in, n_feat]`: input → feature weights (eq. 6, 12).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "memory::de_vec"))]
    pub w_in: Vec<f32>,
    /// `[n_in, n_feat]`: which input → feature synapses exist.
    #[cfg_attr(feature = "serde", serde(deserialize_with = "memory::de_vec"))]
    pub mask_in: Vec<bool>,
    /// W' `[n_feat, n_act]`: feature → action weights (eq. 7, 13).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "memory::de_vec"))]
    pub w_out: Vec<f32>,
    /// `[n_feat, n_act]`: which feature → action synapses exist.
    #[cfg_attr(feature = "serde", serde(deserialize_with = "memory::de_vec"))]
    pub mask_out: Vec<bool>,
    /// e `[n_in, n_feat]`: eligibility of W (eq. 14).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "memory::de_vec"))]
    pub elig_in: Vec<f32>,
    /// e' `[n_feat, n_act]`: eligibility of W' (eq. 15).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "memory::de_vec"))]
    pub elig_out: Vec<f32>,
    /// `[n_feat]`: largest net input each unit has seen (A.2).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "memory::de_vec"))]
    pub max_z: Vec<f32>,
    /// W̄ `[n_feat]`: predictor weights (B.5).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "memory::de_vec"))]
    pub pred_w: Vec<f32>,
    /// W̿ `[n_feat]`: predictor trace of past states (B.8).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "memory::de_vec"))]
    pub pred_trace: Vec<f32>,
    /// R̄ `[n_feat]`: accumulated positive participation (eq. 21).
    #[cfg_attr(feature = "serde", serde(deserialize_with = "memory::de_vec"))]
    pub solid: Vec<f32>,
    /// `[n_feat]`: G of the last step.
    #[cfg_attr(feature = "serde", serde(deserialize_with = "memory::de_vec"))]
    pub g: Vec<f32>,
    /// P of the last step's state under the current W̄.
    pub p: f32,
    /// Whether a previous step exists (learning happens only then).
    pub has_prev: bool,
    /// The last action returned, or -1 before the first step.
    pub action: i32,
}

impl NetworkState {
    /// A fresh state with all traces zero, around the given masks and initial weights.
    pub(crate) fn fresh(
        cfg: &NetworkConfig,
        parts: [Vec<f32>; 2],
        masks: [Vec<bool>; 2],
    ) -> Result<Self, Error> {
        let [w_in, w_out] = parts;
        let [mask_in, mask_out] = masks;
        let zeros = || memory::filled(0.0, cfg.n_features, FEATURES);
        Ok(Self {
            w_in,
            mask_in,
            w_out,
            mask_out,
            elig_in: memory::filled(0.0, cfg.n_synapses_in(), SYNAPSES_IN)?,
            elig_out: memory::filled(0.0, cfg.n_synapses_out(), SYNAPSES_OUT)?,
            max_z: zeros()?,
            pred_w: zeros()?,
            pred_trace: zeros()?,
            solid: zeros()?,
            g: zeros()?,
            p: 0.0,
            has_prev: false,
            action: -1,
        })
    }

    /// A copy, or `TooLarge` when the memory cannot be had (`clone` aborts then).
    pub fn try_clone(&self) -> Result<Self, Error> {
        Ok(Self {
            w_in: memory::copied(&self.w_in, SYNAPSES_IN)?,
            mask_in: memory::copied(&self.mask_in, SYNAPSES_IN)?,
            w_out: memory::copied(&self.w_out, SYNAPSES_OUT)?,
            mask_out: memory::copied(&self.mask_out, SYNAPSES_OUT)?,
            elig_in: memory::copied(&self.elig_in, SYNAPSES_IN)?,
            elig_out: memory::copied(&self.elig_out, SYNAPSES_OUT)?,
            max_z: memory::copied(&self.max_z, FEATURES)?,
            pred_w: memory::copied(&self.pred_w, FEATURES)?,
            pred_trace: memory::copied(&self.pred_trace, FEATURES)?,
            solid: memory::copied(&self.solid, FEATURES)?,
            g: memory::copied(&self.g, FEATURES)?,
            ..*self
        })
    }

    /// `reset_traces()`: a new episode. Traces, `g` and `p` become 0 and `has_prev`
    /// false; weights, `max_z` and `solid` stay.
    pub fn reset_traces(&mut self) {
        self.elig_in.fill(0.0);
        self.elig_out.fill(0.0);
        self.pred_trace.fill(0.0);
        self.g.fill(0.0);
        self.p = 0.0;
        self.has_prev = false;
    }

    /// Check shapes and MODEL.md invariants against `cfg`; the error names the key.
    pub fn validate(&self, cfg: &NetworkConfig) -> Result<(), Error> {
        let (n_in, n_feat, n_act) = (cfg.n_inputs, cfg.n_features, cfg.n_actions);
        let (syn_in, syn_out) = (cfg.n_synapses_in(), cfg.n_synapses_out());
        shape("w_in", self.w_in.len(), syn_in)?;
        shape("mask_in", self.mask_in.len(), syn_in)?;
        shape("elig_in", self.elig_in.len(), syn_in)?;
        shape("w_out", self.w_out.len(), syn_out)?;
        shape("mask_out", self.mask_out.len(), syn_out)?;
        shape("elig_out", self.elig_out.len(), syn_out)?;
        for (key, v) in [
            ("max_z", &self.max_z),
            ("pred_w", &self.pred_w),
            ("pred_trace", &self.pred_trace),
            ("solid", &self.solid),
            ("g", &self.g),
        ] {
            shape(key, v.len(), n_feat)?;
            all_finite(key, v)?;
            within(key, v)?;
        }
        if self.solid.iter().any(|&s| s < 0.0) {
            return invalid("solid", "negative (R̄ only accumulates max(R', 0)·G ≥ 0)");
        }
        if self.g.iter().any(|&g| g < 0.0) {
            return invalid("g", "negative activity");
        }
        if !self.p.is_finite() {
            return invalid("p", "NaN or infinite");
        }
        within("p", &[self.p])?;
        if self.action < -1 || self.action >= n_act as i32 {
            return invalid("action", "outside -1 .. n_actions");
        }
        // W: columns over i; W': rows over k.
        check_weights(
            "w_in",
            "mask_in",
            &self.w_in,
            &self.mask_in,
            n_in,
            n_feat,
            true,
        )?;
        check_weights(
            "w_out",
            "mask_out",
            &self.w_out,
            &self.mask_out,
            n_feat,
            n_act,
            false,
        )?;
        check_trace("elig_in", &self.elig_in, &self.mask_in)?;
        check_trace("elig_out", &self.elig_out, &self.mask_out)
    }
}

fn shape(key: &'static str, got: usize, expected: usize) -> Result<(), Error> {
    if got == expected {
        Ok(())
    } else {
        Err(Error::StateShape { key, expected, got })
    }
}

fn invalid(key: &'static str, problem: &'static str) -> Result<(), Error> {
    Err(Error::InvalidState { key, problem })
}

fn all_finite(key: &'static str, v: &[f32]) -> Result<(), Error> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        invalid(key, "contains NaN or infinity")
    }
}

/// Non-negative, finite, zero off the mask, every group non-empty and summing to 1.
fn check_weights(
    key: &'static str,
    mask_key: &'static str,
    w: &[f32],
    mask: &[bool],
    rows: usize,
    cols: usize,
    per_column: bool,
) -> Result<(), Error> {
    all_finite(key, w)?;
    if w.iter().any(|&x| x < 0.0) {
        return invalid(key, "negative weight");
    }
    if w.iter().zip(mask).any(|(&x, &on)| !on && x != 0.0) {
        return invalid(key, "non-zero weight off its mask");
    }
    let groups = if per_column { cols } else { rows };
    let mut sums = memory::filled(0.0f32, groups, FEATURES)?;
    let mut fans = memory::filled(0u32, groups, FEATURES)?;
    for r in 0..rows {
        for c in 0..cols {
            let g = if per_column { c } else { r };
            sums[g] += w[r * cols + c];
            fans[g] += u32::from(mask[r * cols + c]);
        }
    }
    if fans.contains(&0) {
        let problem = if per_column {
            "a feature has no input connection"
        } else {
            "a feature has no action connection"
        };
        return invalid(mask_key, problem);
    }
    if sums.iter().any(|s| (s - 1.0).abs() > SUM_TOLERANCE) {
        let problem = if per_column {
            "a column does not sum to 1 (eq. 8)"
        } else {
            "a row does not sum to 1 (eq. 9)"
        };
        return invalid(key, problem);
    }
    Ok(())
}

fn check_trace(key: &'static str, e: &[f32], mask: &[bool]) -> Result<(), Error> {
    all_finite(key, e)?;
    within(key, e)?;
    if e.iter().zip(mask).any(|(&x, &on)| !on && x != 0.0) {
        return invalid(key, "non-zero eligibility off its mask");
    }
    Ok(())
}
