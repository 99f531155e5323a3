//! What a step leaves behind for the caller ([`StepReport`]) and the buffers it works
//! in ([`Scratch`]): allocated once with the network, never part of the state.

use alloc::vec::Vec;

use crate::kernel::learn_scratch::LearnScratch;
use crate::memory::{FEATURES, filled};
use crate::rule::lwta::{self, WindowScratch};
use crate::rule::{projection, solidification};
use crate::{Error, NetworkConfig, NetworkState};

/// What one step computed: the action and every intermediate a user may log.
/// The slices borrow the network's buffers, so a step allocates nothing.
#[derive(Debug, Clone, Copy)]
pub struct StepReport<'a> {
    /// The chosen action, `0..n_actions` (MODEL.md §3: 0 LF, 1 SF, 2 RF, 3 LR, 4 SR, 5 RR).
    pub action: usize,
    /// R' of eq. 20; 0 when no learning happened (first step after a reset).
    pub r_internal: f32,
    /// P_new = G·W̄ of the new state (B.7), before this step's predictor update.
    pub prediction: f32,
    /// Whether W, W', W̄ and R̄ were updated in this step.
    pub learned: bool,
    /// Z, the net input with its noise (eq. 1).
    pub z: &'a [f32],
    /// F, after the non-linearity (A.1).
    pub f: &'a [f32],
    /// The local winners (eq. 2).
    pub winners: &'a [bool],
    /// G, after contrast enhancement (eq. 3).
    pub g: &'a [f32],
    /// A, the action votes with their noise (eq. 4).
    pub votes: &'a [f32],
}

/// Buffers of one step and derived constants; never part of the state.
#[derive(Debug, Clone)]
pub(super) struct Scratch {
    pub(super) z: Vec<f32>,
    pub(super) f: Vec<f32>,
    pub(super) winners: Vec<bool>,
    pub(super) g_new: Vec<f32>,
    pub(super) votes: Vec<f32>,
    pub(super) tmp: Vec<f32>,
    /// Random bits of the feature noise.
    pub(super) bits: Vec<u32>,
    /// Scratch of the W' update (W's is in `kernel::deferred::Deferred`, which keeps
    /// its 1/s_j for the next step).
    pub(super) learn_out: LearnScratch,
    pub(super) window: WindowScratch,
    /// M_j = exp(-accum_rate·R̄_j) (eq. 23), kept in step with `solid`.
    pub(super) modulation: Vec<f32>,
    /// The features whose M took a new value in this step (eq. 21-23).
    pub(super) m_moved: Vec<u32>,
    /// W̄ after this step's B.5, before it is committed.
    pub(super) pred_w_new: Vec<f32>,
    /// Indices of this step's non-zero G, ascending (`n_active` of them).
    pub(super) active: Vec<u32>,
    pub(super) n_active: usize,
    /// The same for the state's `g` (the previous step's G).
    pub(super) active_prev: Vec<u32>,
    pub(super) n_active_prev: usize,
    /// b_j: connections into feature j (eq. 6).
    pub(super) fan_in: Vec<u32>,
    /// b'_j: connections out of feature j (eq. 7).
    pub(super) fan_out: Vec<u32>,
}

impl Scratch {
    /// Every buffer at its size, or `TooLarge` when the memory cannot be had.
    pub(super) fn new(cfg: &NetworkConfig) -> Result<Self, Error> {
        let n = cfg.n_features;
        let r_max = cfg.neighborhood.max(cfg.local_neighborhood);
        Ok(Self {
            z: filled(0.0, n, FEATURES)?,
            f: filled(0.0, n, FEATURES)?,
            winners: filled(false, n, FEATURES)?,
            g_new: filled(0.0, n, FEATURES)?,
            votes: filled(0.0, cfg.n_actions, "n_actions")?,
            tmp: filled(0.0, n, FEATURES)?,
            bits: filled(0, n, FEATURES)?,
            learn_out: LearnScratch::new(n)?,
            window: WindowScratch::new(n, r_max)?,
            modulation: filled(1.0, n, FEATURES)?,
            m_moved: filled(0, n, FEATURES)?,
            pred_w_new: filled(0.0, n, FEATURES)?,
            active: filled(0, n, FEATURES)?,
            n_active: 0,
            active_prev: filled(0, n, FEATURES)?,
            n_active_prev: 0,
            fan_in: filled(0, n, FEATURES)?,
            fan_out: filled(0, n, FEATURES)?,
        })
    }

    /// Recompute what derives from the state: fans and M.
    pub(super) fn derive(&mut self, cfg: &NetworkConfig, s: &NetworkState) {
        let (n_in, n_feat, n_act) = (cfg.n_inputs, cfg.n_features, cfg.n_actions);
        projection::fan_of(&s.mask_in, n_in, n_feat, true, &mut self.fan_in);
        projection::fan_of(&s.mask_out, n_feat, n_act, false, &mut self.fan_out);
        for (m, &r) in self.modulation.iter_mut().zip(&s.solid) {
            *m = solidification::plasticity(r, cfg.accum_rate);
        }
        self.n_active_prev = lwta::active(&s.g, &mut self.active_prev);
    }
}
