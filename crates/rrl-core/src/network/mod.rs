//! The network: its construction, its public API and the state it keeps. The step
//! itself, in MODEL.md §1.2's order, is in `step.rs`; its buffers in `buffers.rs`.

mod buffers;
mod snapshot;
mod step;

use buffers::Scratch;
pub use buffers::StepReport;
use step::{Mode, StepBody};

use crate::kernel::layout::Layout;
use crate::kernel::simd::Kernel;
use crate::kernel::view::StateView;
use crate::kernel::weights::Weights;
use crate::memory::{self, SYNAPSES_IN, SYNAPSES_OUT};
use crate::rng::NoiseRng;
use crate::rule::projection;
use crate::{Error, MAX_INPUT, MAX_REWARD, NetworkConfig, NetworkState};

/// The learning controller: configuration, state, generator and step buffers.
pub struct Network {
    config: NetworkConfig,
    /// MODEL.md §1.1's state; its `w_in`, `elig_in`, `w_out` and `elig_out` are written
    /// back from `weights` when the state is read.
    view: StateView,
    /// W, e, W', e' as the step keeps them, with the work the last step deferred.
    weights: Weights,
    rng: NoiseRng,
    kappa: f32,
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
    /// A new network: random masks (MODEL.md §1.1) and uniform weights on them (eq. 6-7).
    ///
    /// Every buffer is reserved fallibly: sizes that validate but need more memory than
    /// can be had give [`Error::TooLarge`] naming the size, not an abort.
    pub fn new(config: NetworkConfig, seed: u64) -> Result<Self, Error> {
        config.validate()?;
        probe_for(&config)?;
        let mut rng = NoiseRng::seed_from_u64(seed);
        let (n_in, n_feat, n_act) = (config.n_inputs, config.n_features, config.n_actions);
        let (mask_in, fan_in) =
            projection::random_mask(&mut rng, n_in, n_feat, config.p_in, true, SYNAPSES_IN)?;
        let (mask_out, fan_out) =
            projection::random_mask(&mut rng, n_feat, n_act, config.p_out, false, SYNAPSES_OUT)?;
        let w_in = projection::uniform_on_mask(&mask_in, &fan_in, n_feat, true, SYNAPSES_IN)?;
        let w_out = projection::uniform_on_mask(&mask_out, &fan_out, n_act, false, SYNAPSES_OUT)?;
        let state = NetworkState::fresh(&config, [w_in, w_out], [mask_in, mask_out])?;
        Self::assemble(config, state, rng, Kernel::detect())
    }

    /// A network around a given state (checked first) and generator.
    pub fn from_parts(
        config: NetworkConfig,
        state: NetworkState,
        rng: NoiseRng,
    ) -> Result<Self, Error> {
        config.validate()?;
        state.validate(&config)?;
        Self::assemble(config, state, rng, Kernel::detect())
    }

    fn assemble(
        config: NetworkConfig,
        state: NetworkState,
        rng: NoiseRng,
        kernel: Kernel,
    ) -> Result<Self, Error> {
        let mut scratch = Scratch::new(&config)?;
        scratch.derive(&config, &state);
        Ok(Self {
            weights: Weights::from_state(&config, &state, kernel, None)?,
            kappa: config.kappa(),
            config,
            view: StateView::stale(snapshot::without_step_copies(state)),
            rng,
            r_internal: 0.0,
            prediction: 0.0,
            learned: false,
            last_action: 0,
            reported: false,
            scratch,
            kernel,
        })
    }

    /// The same network, stepping with kernel `k` (tests compare the kernels).
    #[cfg(test)]
    pub(crate) fn with_kernel(mut self, k: Kernel) -> Self {
        self.kernel = k;
        self
    }

    /// The same network with W and e in `layout` (tests compare the layouts).
    #[cfg(test)]
    pub(crate) fn with_layout(mut self, layout: Layout) -> Self {
        let s = self.state().clone();
        self.weights = Weights::from_state(&self.config, &s, self.kernel, Some(layout)).unwrap();
        self
    }

    /// The configuration (never changed by learning).
    pub fn config(&self) -> &NetworkConfig {
        &self.config
    }

    /// M_j = exp(-accum_rate·R̄_j) of eq. 23 for every feature: its plasticity, in (0, 1].
    pub fn plasticity(&self) -> &[f32] {
        &self.scratch.modulation
    }

    /// How W and e are stored (chosen at construction; results never depend on it).
    pub fn layout(&self) -> Layout {
        self.weights.synapses.layout()
    }

    /// The noise generator (its state travels with checkpoints).
    pub fn rng(&self) -> &NoiseRng {
        &self.rng
    }

    /// Replace the noise generator.
    pub fn set_rng(&mut self, rng: NoiseRng) {
        self.rng = rng;
    }

    /// Start a new episode (MODEL.md §1.2, `reset_traces`).
    pub fn reset_traces(&mut self) {
        // Both layouts of e and e' become 0, so the dense ones stay as current as they were.
        self.view.get_mut_fresh().reset_traces();
        self.weights.reset_traces();
        self.scratch.n_active_prev = 0;
    }

    /// One step of MODEL.md §1.2: `inputs` is I now, `reward` the teacher's R for the action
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
        if let Err(e) = self.kernel.run(StepBody::learn(self, inputs, reward)) {
            self.rng = rng_before;
            self.reported = false; // the step buffers may hold a partial step
            return Err(e);
        }
        Ok(self.report())
    }

    /// A demonstrated step (MODEL.md §1.3): MODEL.md §1.2 with `action` given in place
    /// of eq. 5's argmax. Eligibility e' (eq. 15) follows the given action, the
    /// predictor learns from `reward` as in `step` (R', eq. 20), the controller's
    /// updates (eq. 24-25) learn from `demonstration_reward` (ρ) in place of R', and
    /// nothing is solidified (eq. 21). `action` ≥ `n_actions` is
    /// [`Error::ActionOutOfRange`]; a ρ that is not finite or beyond [`MAX_REWARD`] is
    /// refused as a reward is. On error the state and the generator are unchanged; like
    /// `step`, this allocates nothing.
    pub fn demonstrate(
        &mut self,
        inputs: &[f32],
        reward: Option<f32>,
        action: usize,
        demonstration_reward: f32,
    ) -> Result<StepReport<'_>, Error> {
        let reward = reward.unwrap_or(0.0);
        for r in [reward, demonstration_reward] {
            if !r.is_finite() {
                return Err(Error::NonFiniteReward);
            }
            if r.abs() > MAX_REWARD {
                return Err(Error::RewardTooLarge);
            }
        }
        if action >= self.config.n_actions {
            return Err(Error::ActionOutOfRange {
                action,
                n_actions: self.config.n_actions,
            });
        }
        self.check_inputs(inputs)?;
        let rng_before = self.rng.clone();
        let mode = Mode::Demonstrate {
            action,
            reward: demonstration_reward,
        };
        if let Err(e) = self
            .kernel
            .run(StepBody::demonstrate(self, inputs, reward, mode))
        {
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
        if let Err(e) = self.kernel.run(StepBody::act(self, inputs)) {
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
}

/// Fails fast when what `Network::new` allocates at its peak cannot be had at all, so
/// that a size too large for memory is refused before the masks are drawn (2^28
/// draws take seconds). An upper bound of the buffers' bytes: per input synapse the
/// mask, W, e and the step's padded W and e (17 B); per output synapse the same (18
/// B); per feature the traces, fans and step buffers (at most 160 B).
fn probe_for(c: &NetworkConfig) -> Result<(), Error> {
    let padded = c.n_features.div_ceil(64).saturating_mul(64);
    let (syn_in, syn_out) = (
        c.n_inputs.saturating_mul(padded),
        c.n_actions.saturating_mul(padded),
    );
    let bytes = syn_in
        .saturating_mul(17)
        .saturating_add(syn_out.saturating_mul(18))
        .saturating_add(padded.saturating_mul(160));
    let what = if syn_in >= syn_out {
        SYNAPSES_IN
    } else {
        SYNAPSES_OUT
    };
    memory::probe(bytes, what)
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
