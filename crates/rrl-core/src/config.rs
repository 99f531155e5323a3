//! The network's configuration: sizes and the parameters of MODEL.md §1 (Appendix D).
//!
//! Configuration is apart from state: a [`NetworkConfig`] is plain data, checked by
//! [`NetworkConfig::validate`], and never changed by learning.

use crate::Error;

/// Largest `n_inputs · n_features` (and `n_features · n_actions`) a configuration may
/// ask for: 2^28 synapses, about 2.4 GB of weights, traces and masks.
pub const MAX_SYNAPSES: usize = 1 << 28;
/// Largest value of a rate, gain, offset or exponent (`alpha`, `mu`, `noise_f`, `scale`,
/// ...): far beyond any useful setting, and small enough that no product in the step
/// can overflow f32.
pub const MAX_RATE: f32 = 1e3;
/// Largest eligibility time constant `tau`, `tau_out` (steps).
pub const MAX_TAU: f32 = 1e6;

/// Sizes and parameters of the network. Field names are MODEL.md §1's (`lambda` is the
/// MODEL.md's `lambda_`; error messages use MODEL.md spelling).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct NetworkConfig {
    /// Number of inputs `n_in` (22 for MODEL.md §2's coding).
    pub n_inputs: usize,
    /// Number of feature detectors `n_feat` in the 1-D field (paper: 250).
    pub n_features: usize,
    /// Number of actions `n_act` (paper: 6).
    pub n_actions: usize,
    /// N: a unit competes with units `j-N ..= j+N` (eq. 2). Paper: 5.
    pub neighborhood: usize,
    /// N': a non-winner within this distance of a winner is partly active (eq. 3). Paper: 1.
    pub local_neighborhood: usize,
    /// γ: activity scale of a winner's local neighbours (eq. 3), in [0, 1]. Paper: 0.35.
    pub gamma: f32,
    /// Probability that input i connects to feature j, in [0, 1]. Paper: 0.35.
    pub p_in: f32,
    /// Probability that feature j connects to action k, in [0, 1]. Paper: 1.0.
    pub p_out: f32,
    /// Feature noise gain: ν_j uniform in [-noise_f, noise_f] (eq. 1). Paper: 0.05.
    pub noise_f: f32,
    /// Action noise gain: ν'_k uniform in [-noise_a, noise_a] (eq. 4). Paper: 0.15.
    pub noise_a: f32,
    /// Exponent of the sub-threshold non-linearity (A.1), > 0. Paper: 4.0.
    pub scale: f32,
    /// The sliding threshold sits this far below the largest net input seen (A.2). Paper: 0.05.
    pub offset: f32,
    /// α: learning rate of W (eq. 24). Paper: 0.1.
    pub alpha: f32,
    /// α': learning rate of W' (eq. 25). Paper: 0.15.
    pub alpha_out: f32,
    /// τ: eligibility time constant of W, in steps (eq. 14); 0 means no memory (κ = 0). Paper: 1.0.
    pub tau: f32,
    /// τ': eligibility time constant of W', in steps (eq. 15). Paper: 1.0.
    pub tau_out: f32,
    /// λ (`lambda_`): discount of future reinforcement (eq. 20), in [0, 1]. Paper: 0.85.
    pub lambda: f32,
    /// μ: predictor learning rate (B.5). Paper: 0.01.
    pub mu: f32,
    /// υ: decay of the predictor's trace of past states (B.8), in [0, 1]. Paper: 0.5.
    pub upsilon: f32,
    /// Rate of weight solidification (eq. 23). Paper: 0.05.
    pub accum_rate: f32,
    /// β, beyond the paper: the share of the teacher's punishment that reaches the
    /// controller's updates (eq. 24-25) even where the predictor already expects it.
    /// They use `R' + β·min(R, 0)` in place of R'; the predictor (B.5) and
    /// solidification (eq. 21) keep R'. Paper: 0 (the rule as written); the `robust`
    /// preset: 0.3. DEVIATIONS.md has why.
    #[cfg_attr(feature = "serde", serde(default))]
    pub direct_punishment: f32,
}

impl NetworkConfig {
    /// Appendix D's parameters with MODEL.md §2's 22 inputs, 250 features and 6 actions.
    pub const fn paper() -> Self {
        Self {
            n_inputs: 22,
            n_features: 250,
            n_actions: 6,
            neighborhood: 5,
            local_neighborhood: 1,
            gamma: 0.35,
            p_in: 0.35,
            p_out: 1.0,
            noise_f: 0.05,
            noise_a: 0.15,
            scale: 4.0,
            offset: 0.05,
            alpha: 0.1,
            alpha_out: 0.15,
            tau: 1.0,
            tau_out: 1.0,
            lambda: 0.85,
            mu: 0.01,
            upsilon: 0.5,
            accum_rate: 0.05,
            direct_punishment: 0.0,
        }
    }

    /// The paper's parameters with other sizes.
    pub const fn with_sizes(n_inputs: usize, n_features: usize, n_actions: usize) -> Self {
        let mut c = Self::paper();
        c.n_inputs = n_inputs;
        c.n_features = n_features;
        c.n_actions = n_actions;
        c
    }

    /// Number of input synapses, `n_in · n_feat` (the size of W, mask and e).
    pub const fn n_synapses_in(&self) -> usize {
        self.n_inputs * self.n_features
    }

    /// Number of output synapses, `n_feat · n_act` (the size of W', mask' and e').
    pub const fn n_synapses_out(&self) -> usize {
        self.n_features * self.n_actions
    }

    /// κ = exp(-1/τ): the one-step decay of the input eligibility (eq. 14); 0 when τ = 0.
    pub fn kappa(&self) -> f32 {
        decay(self.tau)
    }

    /// κ' = exp(-1/τ'): the one-step decay of the output eligibility (eq. 15).
    pub fn kappa_out(&self) -> f32 {
        decay(self.tau_out)
    }

    /// Check every size and parameter; the error names the first one at fault.
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |name, expected| Err(Error::InvalidParameter { name, expected });
        for (name, n) in [
            ("n_inputs", self.n_inputs),
            ("n_features", self.n_features),
            ("n_actions", self.n_actions),
        ] {
            if n == 0 {
                return bad(name, "at least 1");
            }
        }
        let fits = |a: usize, b: usize| a.checked_mul(b).is_some_and(|n| n <= MAX_SYNAPSES);
        if !fits(self.n_inputs, self.n_features) {
            return bad("n_features", "such that n_inputs * n_features <= 2^28");
        }
        if !fits(self.n_features, self.n_actions) {
            return bad("n_actions", "such that n_features * n_actions <= 2^28");
        }
        if self.neighborhood >= self.n_features && self.neighborhood > 0 {
            return bad(
                "neighborhood",
                "smaller than n_features (the field does not wrap)",
            );
        }
        if self.local_neighborhood >= self.n_features && self.local_neighborhood > 0 {
            return bad("local_neighborhood", "smaller than n_features");
        }
        for (name, x) in [
            ("gamma", self.gamma),
            ("p_in", self.p_in),
            ("p_out", self.p_out),
            ("lambda_", self.lambda),
            ("upsilon", self.upsilon),
        ] {
            if !(0.0..=1.0).contains(&x) {
                return bad(name, "in [0, 1]");
            }
        }
        for (name, x) in [
            ("noise_f", self.noise_f),
            ("noise_a", self.noise_a),
            ("offset", self.offset),
            ("alpha", self.alpha),
            ("alpha_out", self.alpha_out),
            ("mu", self.mu),
            ("accum_rate", self.accum_rate),
            ("direct_punishment", self.direct_punishment),
        ] {
            if !(x.is_finite() && (0.0..=MAX_RATE).contains(&x)) {
                return bad(name, "finite and in [0, 1000]");
            }
        }
        for (name, x) in [("tau", self.tau), ("tau_out", self.tau_out)] {
            if !(x.is_finite() && (0.0..=MAX_TAU).contains(&x)) {
                return bad(name, "finite and in [0, 1e6] steps");
            }
        }
        if !(self.scale.is_finite() && self.scale > 0.0 && self.scale <= MAX_RATE) {
            return bad("scale", "finite and in (0, 1000]");
        }
        Ok(())
    }
}

impl Default for NetworkConfig {
    fn default() -> Self {
        Self::paper()
    }
}

/// exp(-1/τ), with τ = 0 meaning no memory at all.
fn decay(tau: f32) -> f32 {
    if tau == 0.0 {
        0.0
    } else {
        libm::expf(-1.0 / tau)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_is_valid_and_kappa_is_exp_minus_one() {
        let c = NetworkConfig::paper();
        assert_eq!(c.validate(), Ok(()));
        assert!((c.kappa() - 0.367_879_4).abs() < 1e-6);
        assert_eq!(NetworkConfig { tau: 0.0, ..c }.kappa(), 0.0);
    }

    #[test]
    fn each_bad_parameter_is_named() {
        let p = NetworkConfig::paper();
        let cases: [(NetworkConfig, &str); 9] = [
            (NetworkConfig { n_features: 0, ..p }, "n_features"),
            (NetworkConfig { alpha: -0.1, ..p }, "alpha"),
            (NetworkConfig { lambda: 1.5, ..p }, "lambda_"),
            (
                NetworkConfig {
                    gamma: f32::NAN,
                    ..p
                },
                "gamma",
            ),
            (
                NetworkConfig {
                    neighborhood: 250,
                    ..p
                },
                "neighborhood",
            ),
            (NetworkConfig { p_in: 1.01, ..p }, "p_in"),
            (
                NetworkConfig {
                    mu: f32::INFINITY,
                    ..p
                },
                "mu",
            ),
            (NetworkConfig { scale: 0.0, ..p }, "scale"),
            (NetworkConfig { upsilon: -0.5, ..p }, "upsilon"),
        ];
        for (c, name) in cases {
            match c.validate() {
                Err(Error::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
                other => panic!("{name}: expected InvalidParameter, got {other:?}"),
            }
        }
    }
}
