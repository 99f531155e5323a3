//! The network and its step, in SPEC 1.2's order, readable top to bottom.

use alloc::vec;
use alloc::vec::Vec;

use crate::lwta::{self, WindowScratch};
use crate::output::Output;
use crate::rng::NoiseRng;
use crate::simd::{Body, Kernel};
use crate::view::StateView;
use crate::{Error, MAX_INPUT, MAX_INTERNAL, MAX_REWARD, NetworkConfig, NetworkState};
use crate::{activation, eligibility, predictor, projection, solidification};

/// What one step computed: the action and every intermediate a user may log.
/// The slices borrow the network's buffers, so a step allocates nothing.
#[derive(Debug, Clone, Copy)]
pub struct StepReport<'a> {
    /// The chosen action, `0..n_actions` (SPEC 3: 0 LF, 1 SF, 2 RF, 3 LR, 4 SR, 5 RR).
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
struct Scratch {
    z: Vec<f32>,
    f: Vec<f32>,
    winners: Vec<bool>,
    g_new: Vec<f32>,
    votes: Vec<f32>,
    tmp: Vec<f32>,
    /// Random bits of the feature noise.
    bits: Vec<u32>,
    /// Scratch of the W update; holds 1/s_j from step 7.4 until step 9.
    learn_in: projection::LearnScratch,
    learn_out: projection::LearnScratch,
    window: WindowScratch,
    /// M_j = exp(-accum_rate·R̄_j) (eq. 23), kept in step with `solid`.
    modulation: Vec<f32>,
    /// W̄ after this step's B.5, before it is committed.
    pred_w_new: Vec<f32>,
    /// Indices of this step's non-zero G, ascending (`n_active` of them).
    active: Vec<u32>,
    n_active: usize,
    /// The same for the state's `g` (the previous step's G).
    active_prev: Vec<u32>,
    n_active_prev: usize,
    /// b_j: connections into feature j (eq. 6).
    fan_in: Vec<u32>,
    /// b'_j: connections out of feature j (eq. 7).
    fan_out: Vec<u32>,
}

impl Scratch {
    fn new(cfg: &NetworkConfig) -> Self {
        let n = cfg.n_features;
        Self {
            z: vec![0.0; n],
            f: vec![0.0; n],
            winners: vec![false; n],
            g_new: vec![0.0; n],
            votes: vec![0.0; cfg.n_actions],
            tmp: vec![0.0; n],
            bits: vec![0; n],
            learn_in: projection::LearnScratch::new(n),
            learn_out: projection::LearnScratch::new(n),
            window: WindowScratch::new(n, cfg.neighborhood.max(cfg.local_neighborhood)),
            modulation: vec![1.0; n],
            pred_w_new: vec![0.0; n],
            active: vec![0; n],
            n_active: 0,
            active_prev: vec![0; n],
            n_active_prev: 0,
            fan_in: vec![0; n],
            fan_out: vec![0; n],
        }
    }

    /// Recompute what derives from the state: fans and M.
    fn derive(&mut self, cfg: &NetworkConfig, s: &NetworkState) {
        let (n_in, n_feat, n_act) = (cfg.n_inputs, cfg.n_features, cfg.n_actions);
        projection::fan_of(&s.mask_in, n_in, n_feat, true, &mut self.fan_in);
        projection::fan_of(&s.mask_out, n_feat, n_act, false, &mut self.fan_out);
        for (m, &r) in self.modulation.iter_mut().zip(&s.solid) {
            *m = solidification::plasticity(r, cfg.accum_rate);
        }
        self.n_active_prev = lwta::active(&s.g, &mut self.active_prev);
    }
}

/// The learning controller: configuration, state, generator and step buffers.
pub struct Network {
    config: NetworkConfig,
    /// SPEC 1.1's state; its `w_out` and `elig_out` are written back from `output`
    /// when the state is read.
    view: StateView,
    /// W' and e' as the step keeps them (action-major).
    output: Output,
    rng: NoiseRng,
    kappa: f32,
    kappa_out: f32,
    r_internal: f32,
    prediction: f32,
    learned: bool,
    last_action: usize,
    /// Whether the step buffers hold a step's results (false until the first step).
    reported: bool,
    scratch: Scratch,
    /// The instruction set the step runs with (results do not depend on it).
    kernel: Kernel,
}

impl Network {
    /// A new network: random masks (SPEC 1.1) and uniform weights on them (eq. 6-7).
    pub fn new(config: NetworkConfig, seed: u64) -> Result<Self, Error> {
        config.validate()?;
        let mut rng = NoiseRng::seed_from_u64(seed);
        let (n_in, n_feat, n_act) = (config.n_inputs, config.n_features, config.n_actions);
        let (mask_in, fan_in) = projection::random_mask(&mut rng, n_in, n_feat, config.p_in, true);
        let (mask_out, fan_out) =
            projection::random_mask(&mut rng, n_feat, n_act, config.p_out, false);
        let w_in = projection::uniform_on_mask(&mask_in, &fan_in, n_feat, true);
        let w_out = projection::uniform_on_mask(&mask_out, &fan_out, n_act, false);
        let state = NetworkState::fresh(&config, [w_in, w_out], [mask_in, mask_out]);
        Ok(Self::assemble(config, state, rng))
    }

    /// A network around a given state (checked first) and generator.
    pub fn from_parts(
        config: NetworkConfig,
        state: NetworkState,
        rng: NoiseRng,
    ) -> Result<Self, Error> {
        config.validate()?;
        state.validate(&config)?;
        Ok(Self::assemble(config, state, rng))
    }

    fn assemble(config: NetworkConfig, state: NetworkState, rng: NoiseRng) -> Self {
        let mut scratch = Scratch::new(&config);
        scratch.derive(&config, &state);
        let output = Output::from_dense(
            &state.w_out,
            &state.elig_out,
            &state.mask_out,
            config.n_features,
        );
        Self {
            kappa: config.kappa(),
            kappa_out: config.kappa_out(),
            config,
            view: StateView::new(state),
            output,
            rng,
            r_internal: 0.0,
            prediction: 0.0,
            learned: false,
            last_action: 0,
            reported: false,
            scratch,
            kernel: Kernel::detect(),
        }
    }

    /// The same network, stepping with kernel `k` (tests compare the kernels).
    #[cfg(test)]
    pub(crate) fn with_kernel(mut self, k: Kernel) -> Self {
        self.kernel = k;
        self
    }

    /// The configuration (never changed by learning).
    pub fn config(&self) -> &NetworkConfig {
        &self.config
    }

    /// The state, under SPEC 1.1's names.
    pub fn state(&self) -> &NetworkState {
        let output = &self.output;
        self.view
            .get(|s| output.to_dense(&mut s.w_out, &mut s.elig_out))
    }

    /// Replace the state after checking its shapes and invariants; on error nothing changes.
    pub fn set_state(&mut self, state: NetworkState) -> Result<(), Error> {
        state.validate(&self.config)?;
        self.scratch.derive(&self.config, &state);
        self.output = Output::from_dense(
            &state.w_out,
            &state.elig_out,
            &state.mask_out,
            self.config.n_features,
        );
        self.view = StateView::new(state);
        self.reported = false; // the last report described the old state
        Ok(())
    }

    /// M_j = exp(-accum_rate·R̄_j) of eq. 23 for every feature: its plasticity, in (0, 1].
    pub fn plasticity(&self) -> &[f32] {
        &self.scratch.modulation
    }

    /// The noise generator (its state travels with checkpoints).
    pub fn rng(&self) -> &NoiseRng {
        &self.rng
    }

    /// Replace the noise generator.
    pub fn set_rng(&mut self, rng: NoiseRng) {
        self.rng = rng;
    }

    /// Start a new episode (SPEC 1.2, `reset_traces`).
    pub fn reset_traces(&mut self) {
        // Both layouts of e' become 0, so the dense one stays as current as it was.
        self.view.get_mut_fresh().reset_traces();
        self.output.reset_traces();
        self.scratch.n_active_prev = 0;
    }

    /// One step of SPEC 1.2: `inputs` is I now, `reward` the teacher's R for the action
    /// of the previous call (`None` means no reinforcement, R = 0; ignored on the first
    /// step after a reset). On error the state and the generator are unchanged.
    pub fn step(&mut self, inputs: &[f32], reward: Option<f32>) -> Result<StepReport<'_>, Error> {
        let reward = reward.unwrap_or(0.0);
        if !reward.is_finite() {
            return Err(Error::NonFiniteReward);
        }
        if reward.abs() > MAX_REWARD {
            return Err(Error::RewardTooLarge);
        }
        self.check_inputs(inputs)?;
        let rng_before = self.rng.clone();
        if let Err(e) = self.kernel.run(StepBody(self, inputs, reward, true)) {
            self.rng = rng_before;
            self.reported = false; // the step buffers may hold a partial step
            return Err(e);
        }
        Ok(self.report())
    }

    /// Steps 1-6 and 8 only: the action the network would choose for `inputs`, with
    /// no learning and no change to the state (the generator still advances).
    pub fn act(&mut self, inputs: &[f32]) -> Result<StepReport<'_>, Error> {
        self.check_inputs(inputs)?;
        let rng_before = self.rng.clone();
        if let Err(e) = self.kernel.run(StepBody(self, inputs, 0.0, false)) {
            self.rng = rng_before;
            self.reported = false; // the step buffers may hold a partial step
            return Err(e);
        }
        Ok(self.report())
    }

    /// The breakdown of the last successful `step` or `act`, or `None` before the first.
    pub fn last_report(&self) -> Option<StepReport<'_>> {
        self.reported.then(|| self.report())
    }

    fn report(&self) -> StepReport<'_> {
        let s = &self.scratch;
        StepReport {
            action: self.last_action,
            r_internal: self.r_internal,
            prediction: self.prediction,
            learned: self.learned,
            z: &s.z,
            f: &s.f,
            winners: &s.winners,
            g: &s.g_new,
            votes: &s.votes,
        }
    }

    fn check_inputs(&self, inputs: &[f32]) -> Result<(), Error> {
        if inputs.len() != self.config.n_inputs {
            return Err(Error::InputLength {
                expected: self.config.n_inputs,
                got: inputs.len(),
            });
        }
        if let Some(index) = inputs.iter().position(|x| !x.is_finite()) {
            return Err(Error::NonFiniteInput { index });
        }
        match inputs.iter().position(|x| x.abs() > MAX_INPUT) {
            Some(index) => Err(Error::InputTooLarge { index }),
            None => Ok(()),
        }
    }

    /// The step proper, on checked inputs. Everything that can fail is checked before
    /// the state changes. Inlined into each [`Kernel::run`] copy, so that it is
    /// vectorised for that kernel.
    #[inline(always)]
    fn step_inner(&mut self, inputs: &[f32], reward: f32, learn: bool) -> Result<(), Error> {
        let c = self.config;
        let sc = &mut self.scratch;
        // `act` changes no state, so the dense copies stay current; a step's do not.
        // The step never reads `st.w_out` / `st.elig_out` (they may be stale).
        let st = if learn {
            self.view.get_mut()
        } else {
            self.view.get_mut_fresh()
        };

        // 1. Net input (eq. 1): Z_j = Σ_i W_ij I_i + ν_j.
        projection::net_input(&st.w_in, inputs, &mut sc.z);
        self.rng.add_symmetric(c.noise_f, &mut sc.z, &mut sc.bits);
        if sc.z.iter().any(|z| !z.is_finite()) {
            return Err(Error::NumericalOverflow { quantity: "z" });
        }
        // 2-3. Sliding threshold (A.2) and non-linearity (A.1).
        activation::activate(&sc.z, &st.max_z, &mut sc.f, c.offset, c.scale);
        // 4. Local winners (eq. 2).
        lwta::winners(
            &sc.f,
            c.neighborhood,
            &mut sc.window,
            &mut sc.tmp,
            &mut sc.winners,
        );
        // 5. Contrast enhancement (eq. 3).
        let (f, win) = (&sc.f, &sc.winners);
        lwta::contrast(
            f,
            win,
            c.local_neighborhood,
            c.gamma,
            &mut sc.window,
            &mut sc.tmp,
            &mut sc.g_new,
        );
        sc.n_active = lwta::active(&sc.g_new, &mut sc.active);
        let act = &sc.active[..sc.n_active];
        // 6. Prediction of the new state (B.7), under the W̄ of before this step.
        let p_new = predictor::predict(&sc.g_new, &st.pred_w, act);
        if !p_new.is_finite() {
            return Err(Error::NumericalOverflow {
                quantity: "prediction",
            });
        }
        self.prediction = p_new;

        // 7. Learning, only when a previous step exists.
        self.learned = learn && st.has_prev;
        let mut p_after = p_new; // step 11's p when W̄ does not change
        let mut pending_normalize = false;
        self.r_internal = 0.0;
        if self.learned {
            // 7.1 Internal reinforcement (eq. 20).
            let r = predictor::internal_reinforcement(reward, c.lambda, p_new, st.p);
            if !(r.is_finite() && r.abs() <= MAX_INTERNAL) {
                return Err(Error::NumericalOverflow {
                    quantity: "r_internal",
                });
            }
            // 7.2 Predictor (B.5), computed aside with step 11's p under it, so that a
            // diverging predictor is refused before any state changes.
            predictor::learn_into(&st.pred_w, &st.pred_trace, c.mu, r, &mut sc.pred_w_new);
            p_after = predictor::predict(&sc.g_new, &sc.pred_w_new, act);
            if !p_after.is_finite() || sc.pred_w_new.iter().any(|w| !w.is_finite()) {
                return Err(Error::NumericalOverflow {
                    quantity: "prediction",
                });
            }
            self.r_internal = r;
            core::mem::swap(&mut st.pred_w, &mut sc.pred_w_new); // the new W̄, no copy
            // 7.3 Solidification (eq. 21-23), over the previous step's G.
            let act_prev = &sc.active_prev[..sc.n_active_prev];
            solidification::accumulate(
                &mut st.solid,
                &mut sc.modulation,
                &st.g,
                act_prev,
                r,
                c.accum_rate,
            );
            // 7.4 Input weights (eq. 24, 12). The multiply by 1/s_j of eq. 12 is applied
            // in step 9's pass over W, fused with eq. 14 (W is not read in between).
            let m = &sc.modulation;
            let empty_column =
                projection::learn_in(&mut st.w_in, &st.elig_in, m, c.alpha * r, &mut sc.learn_in);
            if empty_column {
                projection::normalize_in(&mut st.w_in, &st.mask_in, &sc.fan_in, &sc.learn_in);
            }
            pending_normalize = !empty_column;
            // 7.5 Output weights (eq. 25, 13).
            self.output
                .learn(m, c.alpha_out * r, &sc.fan_out, &mut sc.learn_out);
        }

        // 8. Votes (eq. 4-5) with the updated W'; the lowest k wins a tie.
        self.output
            .votes(&sc.g_new, &sc.active[..sc.n_active], &mut sc.votes);
        for a in sc.votes.iter_mut() {
            *a += self.rng.symmetric(c.noise_a);
        }
        let action = argmax(&sc.votes);
        self.last_action = action;
        self.reported = true;
        if !learn {
            return Ok(());
        }

        // 9. Eligibility (eq. 14-15) with the updated weights.
        if pending_normalize {
            let inv = sc.learn_in.inverse();
            eligibility::normalize_and_trace_in(
                &mut st.elig_in,
                &mut st.w_in,
                inv,
                inputs,
                &sc.g_new,
                self.kappa,
            );
        } else {
            eligibility::trace_in(&mut st.elig_in, &st.w_in, inputs, &sc.g_new, self.kappa);
        }
        self.output.trace(&sc.g_new, action, self.kappa_out);
        // 10. Predictor trace (B.8).
        predictor::trace(&mut st.pred_trace, &sc.g_new, c.upsilon);
        // 11. Remember P under the updated W̄, G, the action; A.2's running maximum.
        st.p = p_after;
        st.g.copy_from_slice(&sc.g_new);
        core::mem::swap(&mut sc.active_prev, &mut sc.active);
        sc.n_active_prev = sc.n_active;
        st.has_prev = true;
        st.action = action as i32;
        activation::raise_threshold(&mut st.max_z, &sc.z);
        Ok(())
    }
}

impl Clone for Network {
    fn clone(&self) -> Self {
        Self {
            config: self.config,
            view: StateView::new(self.state().clone()),
            output: self.output.clone(),
            rng: self.rng.clone(),
            kappa: self.kappa,
            kappa_out: self.kappa_out,
            r_internal: self.r_internal,
            prediction: self.prediction,
            learned: self.learned,
            last_action: self.last_action,
            reported: self.reported,
            scratch: self.scratch.clone(),
            kernel: self.kernel,
        }
    }
}

impl core::fmt::Debug for Network {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Network")
            .field("config", &self.config)
            .field("state", self.state())
            .field("rng", &self.rng)
            .field("kernel", &self.kernel)
            .finish_non_exhaustive()
    }
}

/// `Network::step_inner(inputs, reward, learn)` as a [`Body`] for [`Kernel::run`].
struct StepBody<'a>(&'a mut Network, &'a [f32], f32, bool);

impl Body for StepBody<'_> {
    type Output = Result<(), Error>;
    #[inline(always)]
    fn call(self) -> Self::Output {
        let StepBody(net, inputs, reward, learn) = self;
        net.step_inner(inputs, reward, learn)
    }
}

/// Eq. 5: the index of the largest vote, the lowest on a tie.
fn argmax(a: &[f32]) -> usize {
    let mut best = 0;
    for (k, &v) in a.iter().enumerate().skip(1) {
        if v > a[best] {
            best = k;
        }
    }
    best
}
