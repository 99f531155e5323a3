//! One step of MODEL.md §1.2 (`Network::step_inner`), numbered as MODEL.md numbers it, and
//! the glue that runs it under the widest instruction set the CPU has.

use crate::simd::Body;
use crate::{Error, MAX_INTERNAL, MAX_PREDICTION};
use crate::{activation, lwta, predictor, solidification};

use super::Network;

impl Network {
    /// The step proper, on checked inputs. Everything that can fail is checked before
    /// the state changes. Inlined into each [`Kernel::run`] copy, so that it is
    /// vectorised for that kernel.
    #[inline(always)]
    pub(super) fn step_inner(
        &mut self,
        inputs: &[f32],
        reward: f32,
        learn: bool,
    ) -> Result<(), Error> {
        let c = self.config;
        let sc = &mut self.scratch;
        // `act` changes no state, so the dense copies stay current; a step's do not.
        // The step never reads `st.w_in`, `st.elig_in`, `st.w_out` or `st.elig_out`
        // (they may be stale): it works on `self.w_in`, `self.elig_in`, `self.output`.
        let st = if learn {
            self.view.get_mut()
        } else {
            self.view.get_mut_fresh()
        };

        // 1. Net input (eq. 1): Z_j = Σ_i W_ij I_i + ν_j, in the pass that first applies
        // the previous step's pending division of eq. 12 (`deferred`). That changes
        // nothing a reader of the state can see, so it may precede a refused step.
        let inv = self.deferred.scale.then(|| sc.learn_in.inverse());
        let k = self.kernel;
        self.synapses.net_input(k, inv, inputs, &mut sc.z);
        self.deferred.scale = false;
        self.rng.add_symmetric(c.noise_f, &mut sc.z, &mut sc.bits);
        if !all_finite(&sc.z) {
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
        // A step that does not learn leaves this P as step 11's p: it must be one that
        // eq. 20 of the next step can take (`MAX_PREDICTION`).
        let kept = learn && !st.has_prev;
        if !p_new.is_finite() || (kept && p_new.abs() > MAX_PREDICTION) {
            return Err(Error::NumericalOverflow {
                quantity: "prediction",
            });
        }
        self.prediction = p_new;

        // 7. Learning, only when a previous step exists.
        self.learned = learn && st.has_prev;
        let mut p_after = p_new; // step 11's p when W̄ does not change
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
            // diverging predictor is refused before any state changes, and so is a p
            // that the next step's eq. 20 could not take (`MAX_PREDICTION`).
            predictor::learn_into(&st.pred_w, &st.pred_trace, c.mu, r, &mut sc.pred_w_new);
            p_after = predictor::predict(&sc.g_new, &sc.pred_w_new, act);
            let kept_ok = p_after.is_finite() && p_after.abs() <= MAX_PREDICTION;
            if !kept_ok || !all_finite(&sc.pred_w_new) {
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
            // The controller's learning signal: R', plus the share β of a punishment that
            // the predictor does not cancel (`direct_punishment`; exactly R' when β = 0).
            let r_ctrl = if c.direct_punishment > 0.0 {
                r + c.direct_punishment * reward.min(0.0)
            } else {
                r
            };
            // 7.4 Input weights (eq. 24, 12), in the pass that first applies the previous
            // step's pending eq. 14 (`deferred`); this step's multiply by 1/s_j is left
            // to the next step's eq. 1, unless a column summed to 0.
            let m = &sc.modulation;
            let d = &mut self.deferred;
            let trace = d.pending_trace(&st.g, self.kappa);
            let syn = &mut self.synapses;
            let empty_column = syn.learn(k, trace, m, c.alpha * r_ctrl, &mut sc.learn_in);
            if empty_column {
                syn.normalize(&st.mask_in, &sc.fan_in, &sc.learn_in);
            }
            (d.scale, d.trace) = (!empty_column, false);
            // 7.5 Output weights (eq. 25, 13).
            self.output
                .learn(m, c.alpha_out * r_ctrl, &sc.fan_out, &mut sc.learn_out);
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

        // 9. Eligibility (eq. 14-15) with the updated weights. Eq. 14 is left to the
        // next step's pass over W and e (`deferred`); without a previous step nothing
        // was pending (a reset drops the pending trace with e).
        debug_assert!(self.learned || !self.deferred.trace);
        self.deferred.defer_trace(inputs);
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

/// `Network::step_inner(inputs, reward, learn)` as a [`Body`] for [`Kernel::run`].
pub(super) struct StepBody<'a>(
    pub(super) &'a mut Network,
    pub(super) &'a [f32],
    pub(super) f32,
    pub(super) bool,
);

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

/// Whether every entry is finite, without an early exit (the loop vectorises; the
/// answer is nearly always yes, so stopping early saves nothing).
#[inline(always)]
fn all_finite(x: &[f32]) -> bool {
    x.iter().fold(true, |ok, v| ok & v.is_finite())
}
