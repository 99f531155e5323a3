//! One step of MODEL.md §1.2 (`Network::step_inner`), numbered as MODEL.md numbers it, and
//! the glue that runs it under the widest instruction set the CPU has.

use crate::kernel::simd::Body;
use crate::kernel::synapses::Plasticity;
use crate::rule::{activation, lwta, predictor, solidification};
use crate::{Error, MAX_INTERNAL, MAX_PREDICTION};

use super::Network;

impl Network {
    /// The step proper, on checked inputs. Everything that can fail is checked before
    /// the state changes. Inlined into each `Kernel::run` copy, so that it is
    /// vectorised for that kernel.
    #[inline(always)]
    pub(super) fn step_inner(
        &mut self,
        inputs: &[f32],
        reward: f32,
        mode: Mode,
    ) -> Result<(), Error> {
        let learn = mode != Mode::Act;
        let c = self.config;
        let buf = &mut self.scratch;
        let weights = &mut self.weights;
        // `act` changes no state, so the dense copies stay current; a step's do not.
        // The step never reads `state.w_in`, `state.elig_in`, `state.w_out` or
        // `state.elig_out` (they may be stale): it works on `weights`.
        let state = if learn {
            self.view.get_mut()
        } else {
            self.view.get_mut_fresh()
        };

        // 1. Net input (eq. 1): Z_j = Σ_i W_ij I_i + ν_j, in the pass that first applies
        // the previous step's pending division of eq. 12 (`deferred`), and its eq. 14
        // where the pass can (`looked`). That changes nothing a reader of the state can
        // see, so it may precede a refused step.
        let inv = weights.deferred.pending_scale();
        let g_nonzero = &buf.active_prev[..buf.n_active_prev];
        let trace = weights
            .deferred
            .pending_trace(&state.g, g_nonzero, self.kappa);
        let k = self.kernel;
        let traced = weights
            .synapses
            .net_input(k, inv, trace, inputs, &mut buf.z);
        weights.deferred.scale_applied();
        if traced {
            weights.deferred.drop_trace(); // applied, not pending
        }
        self.rng.add_symmetric(c.noise_f, &mut buf.z, &mut buf.bits);
        if !all_finite(&buf.z) {
            return Err(Error::NumericalOverflow { quantity: "z" });
        }
        // 2-3. Sliding threshold (A.2) and non-linearity (A.1).
        activation::activate(&buf.z, &state.max_z, &mut buf.f, c.offset, c.scale);
        // 4. Local winners (eq. 2).
        lwta::winners(
            &buf.f,
            c.neighborhood,
            &mut buf.window,
            &mut buf.tmp,
            &mut buf.winners,
        );
        // 5. Contrast enhancement (eq. 3).
        let (f, win) = (&buf.f, &buf.winners);
        lwta::contrast(
            f,
            win,
            c.local_neighborhood,
            c.gamma,
            &mut buf.window,
            &mut buf.tmp,
            &mut buf.g_new,
        );
        buf.n_active = lwta::active(&buf.g_new, &mut buf.active);
        let act = &buf.active[..buf.n_active];
        // 6. Prediction of the new state (B.7), under the W̄ of before this step.
        let p_new = predictor::predict(&buf.g_new, &state.pred_w, act);
        // A step that does not learn leaves this P as step 11's p: it must be one that
        // eq. 20 of the next step can take (`MAX_PREDICTION`).
        let kept = learn && !state.has_prev;
        if !p_new.is_finite() || (kept && p_new.abs() > MAX_PREDICTION) {
            return Err(Error::NumericalOverflow {
                quantity: "prediction",
            });
        }
        self.prediction = p_new;

        // 7. Learning, only when a previous step exists.
        self.learned = learn && state.has_prev;
        let mut p_after = p_new; // step 11's p when W̄ does not change
        self.r_internal = 0.0;
        if self.learned {
            // 7.1 Internal reinforcement (eq. 20).
            let r = predictor::internal_reinforcement(reward, c.lambda, p_new, state.p);
            if !(r.is_finite() && r.abs() <= MAX_INTERNAL) {
                return Err(Error::NumericalOverflow {
                    quantity: "r_internal",
                });
            }
            // 7.2 Predictor (B.5), computed aside with step 11's p under it, so that a
            // diverging predictor is refused before any state changes, and so is a p
            // that the next step's eq. 20 could not take (`MAX_PREDICTION`).
            predictor::learn_into(
                &state.pred_w,
                &state.pred_trace,
                c.mu,
                r,
                &mut buf.pred_w_new,
            );
            p_after = predictor::predict(&buf.g_new, &buf.pred_w_new, act);
            let kept_ok = p_after.is_finite() && p_after.abs() <= MAX_PREDICTION;
            if !kept_ok || !all_finite(&buf.pred_w_new) {
                return Err(Error::NumericalOverflow {
                    quantity: "prediction",
                });
            }
            self.r_internal = r;
            core::mem::swap(&mut state.pred_w, &mut buf.pred_w_new); // the new W̄, no copy
            // 7.3 Solidification (eq. 21-23), over the previous step's G.
            let act_prev = &buf.active_prev[..buf.n_active_prev];
            // A demonstrated step (MODEL.md §1.3) solidifies nothing: R̄ counts the
            // network's own successes.
            let r_solid = match mode {
                Mode::Demonstrate { .. } => 0.0,
                _ => r,
            };
            let n_moved = solidification::accumulate(
                &mut state.solid,
                &mut buf.modulation,
                &state.g,
                act_prev,
                r_solid,
                c.accum_rate,
                &mut buf.m_moved,
            );
            // The controller's learning signal: R', plus the share β of a punishment that
            // the predictor does not cancel (`direct_punishment`; exactly R' when β = 0).
            let r_ctrl = if c.direct_punishment > 0.0 {
                r + c.direct_punishment * reward.min(0.0)
            } else {
                r
            };
            // A demonstrated step (MODEL.md §1.3): the controller learns from the
            // reinforcement ρ that a demonstrated action carries, in place of R' (the
            // predictor keeps R'). The paper's step never takes this branch.
            let r_ctrl = match mode {
                Mode::Demonstrate { reward: rho, .. } => rho,
                _ => r_ctrl,
            };
            // 7.4 Input weights (eq. 24, 12), in the pass that first applies the previous
            // step's pending eq. 14 (`deferred`); this step's multiply by 1/s_j is left
            // to the next step's eq. 1, unless a column summed to 0.
            let m = &buf.modulation;
            let changed = &buf.m_moved[..n_moved];
            let plasticity = Plasticity { m, changed };
            let (d, syn) = (&mut weights.deferred, &mut weights.synapses);
            let (trace, learn_in) = d.for_learning(&state.g, act_prev, self.kappa);
            let empty_column = syn.learn(k, trace, plasticity, c.alpha * r_ctrl, learn_in);
            if empty_column {
                syn.normalize(&state.mask_in, &buf.fan_in, &d.learn);
            }
            d.learned(empty_column);
            // 7.5 Output weights (eq. 25, 13), in the pass that first applies the
            // previous step's pending eq. 15 (`output`).
            let alpha_r = c.alpha_out * r_ctrl;
            let (g, fan) = (&state.g, &buf.fan_out);
            let out = &mut weights.output;
            out.learn(g, act_prev, m, alpha_r, fan, &mut buf.learn_out);
        }

        // 8. Votes (eq. 4-5) with the updated W'; the lowest k wins a tie.
        weights
            .output
            .votes(&buf.g_new, &buf.active[..buf.n_active], &mut buf.votes);
        for a in buf.votes.iter_mut() {
            *a += self.rng.symmetric(c.noise_a);
        }
        // A demonstration gives the action in place of eq. 5's argmax (MODEL.md §1.3);
        // the votes and their noise are computed all the same.
        let action = match mode {
            Mode::Demonstrate { action, .. } => action,
            _ => argmax(&buf.votes),
        };
        self.last_action = action;
        self.reported = true;
        if !learn {
            return Ok(());
        }

        // 9. Eligibility (eq. 14-15) with the updated weights. Eq. 14 is left to the
        // next step's pass over W and e (`deferred`), eq. 15 to its pass over W' and
        // e' (`output`), both over the G that step 11 keeps; without a previous step
        // nothing was pending (a reset drops the pending traces with e and e').
        debug_assert!(self.learned || !weights.deferred.has_trace());
        debug_assert!(!weights.output.has_trace());
        weights.deferred.defer_trace(inputs);
        weights.output.defer_trace(action);
        // 10. Predictor trace (B.8).
        predictor::trace(&mut state.pred_trace, &buf.g_new, c.upsilon);
        // 11. Remember P under the updated W̄, G, the action; A.2's running maximum.
        state.p = p_after;
        state.g.copy_from_slice(&buf.g_new);
        core::mem::swap(&mut buf.active_prev, &mut buf.active);
        buf.n_active_prev = buf.n_active;
        state.has_prev = true;
        state.action = action as i32;
        activation::raise_threshold(&mut state.max_z, &buf.z);
        Ok(())
    }
}

/// Whether a step learns (`Network::step`), learns with a given action
/// (`Network::demonstrate`) or only acts (`Network::act`: steps 1-6 and 8, no state
/// changed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Mode {
    /// The whole of MODEL.md §1.2.
    Learn,
    /// MODEL.md §1.3's demonstrated step: the whole of §1.2 with `action` (checked to
    /// be below `n_actions`) in place of eq. 5's argmax, the controller's updates
    /// learning from `reward` (ρ) in place of R', and no solidification.
    Demonstrate {
        /// The demonstrated action.
        action: usize,
        /// ρ, the reinforcement a demonstrated action carries.
        reward: f32,
    },
    /// Steps 1-6 and 8 only.
    Act,
}

/// `Network::step_inner` with its arguments, as a [`Body`] for `Kernel::run`.
pub(super) struct StepBody<'a> {
    net: &'a mut Network,
    inputs: &'a [f32],
    reward: f32,
    mode: Mode,
}

impl<'a> StepBody<'a> {
    /// A whole step with reinforcement `reward`.
    pub(super) fn learn(net: &'a mut Network, inputs: &'a [f32], reward: f32) -> Self {
        let mode = Mode::Learn;
        Self {
            net,
            inputs,
            reward,
            mode,
        }
    }

    /// A whole step with reinforcement `reward` and the action given (`mode` is
    /// [`Mode::Demonstrate`]).
    pub(super) fn demonstrate(
        net: &'a mut Network,
        inputs: &'a [f32],
        reward: f32,
        mode: Mode,
    ) -> Self {
        Self {
            net,
            inputs,
            reward,
            mode,
        }
    }

    /// Steps 1-6 and 8 only.
    pub(super) fn act(net: &'a mut Network, inputs: &'a [f32]) -> Self {
        let (reward, mode) = (0.0, Mode::Act);
        Self {
            net,
            inputs,
            reward,
            mode,
        }
    }
}

impl Body for StepBody<'_> {
    type Output = Result<(), Error>;
    #[inline(always)]
    fn call(self) -> Self::Output {
        let StepBody {
            net,
            inputs,
            reward,
            mode,
        } = self;
        net.step_inner(inputs, reward, mode)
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

/// Whether every entry is finite, without an early exit (the loop vectorises; the
/// answer is nearly always yes, so stopping early saves nothing).
#[inline(always)]
fn all_finite(x: &[f32]) -> bool {
    x.iter().fold(true, |ok, v| ok & v.is_finite())
}
