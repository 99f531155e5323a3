//! `network_step`: arbitrary sizes, parameters, inputs (NaN, inf, huge) and rewards.
//!
//! `NetworkConfig::validate` and `Network::new` must agree; no call panics; after
//! every `Ok` step the MODEL.md §1.2 invariants hold (`state().validate(config())`: columns
//! of W and rows of W' sum to 1 within 1e-4, no weight negative or off its mask,
//! nothing NaN or infinite) and `0 < M_j <= 1`; a refused step changes neither the
//! state nor the generator (the contract of `Network::step`); a checkpoint round trip
//! and `set_state` of the network's own state are lossless.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rrl_core::{Error, Network, NetworkConfig, checkpoint};

#[path = "common.rs"]
mod common;
use common::Bytes;

/// At most this many operations per input, so that one input stays fast.
const MAX_OPS: usize = 64;

fn config(b: &mut Bytes<'_>) -> NetworkConfig {
    let n_inputs = 1 + usize::from(b.u8() % 8);
    let n_features = 1 + usize::from(b.u8() % 40);
    let n_actions = 1 + usize::from(b.u8() % 8);
    let mut c = NetworkConfig::with_sizes(n_inputs, n_features, n_actions);
    // Up to n_features + 1: the invalid values are part of the domain.
    c.neighborhood = usize::from(b.u8()) % (n_features + 2);
    c.local_neighborhood = usize::from(b.u8()) % (n_features + 2);
    c.gamma = b.param(c.gamma);
    c.p_in = b.param(c.p_in);
    c.p_out = b.param(c.p_out);
    c.noise_f = b.param(c.noise_f);
    c.noise_a = b.param(c.noise_a);
    c.scale = b.param(c.scale);
    c.offset = b.param(c.offset);
    c.alpha = b.param(c.alpha);
    c.alpha_out = b.param(c.alpha_out);
    c.tau = b.param(c.tau);
    c.tau_out = b.param(c.tau_out);
    c.lambda = b.param(c.lambda);
    c.mu = b.param(c.mu);
    c.upsilon = b.param(c.upsilon);
    c.accum_rate = b.param(c.accum_rate);
    c
}

/// The invariants; `false` when the state hit the known overflow and the campaign
/// tolerates it (the input ends there).
fn check(net: &Network, what: &str) -> bool {
    if let Err(e) = net.state().validate(net.config()) {
        let r = net.last_report().map_or(0.0, |r| r.r_internal);
        if common::tolerate_known_overflow() && common::is_known_overflow(&e, r) {
            return false;
        }
        panic!("invariant broken after {what}: {e} ({e:?})");
    }
    if let Some(m) = net.plasticity().iter().find(|m| !(**m > 0.0 && **m <= 1.0)) {
        panic!("plasticity M = {m} outside (0, 1] after {what}");
    }
    true
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes::new(data);
    let cfg = config(&mut b);
    let seed = u64::from(b.u16());
    let valid = cfg.validate();
    let mut net = match Network::new(cfg, seed) {
        Ok(net) => net,
        Err(e) => {
            assert_eq!(valid, Err(e), "validate and Network::new disagree");
            return;
        }
    };
    assert_eq!(
        valid,
        Ok(()),
        "Network::new accepted a config validate rejects"
    );
    assert!(check(&net, "Network::new"));
    let n_in = cfg.n_inputs;
    let mut inputs = vec![0.0f32; n_in + 1];
    for _ in 0..MAX_OPS {
        if b.is_empty() {
            break;
        }
        match b.u8() % 16 {
            op @ 0..=11 => {
                // 11: a wrong length (one too many or too few).
                let len = if op == 11 {
                    n_in + 1 - 2 * usize::from(b.u8() & 1)
                } else {
                    n_in
                };
                for x in inputs.iter_mut() {
                    *x = b.input();
                }
                let reward = b.reward();
                let before = (net.state().clone(), net.rng().clone());
                let result = net
                    .step(&inputs[..len], reward)
                    .map(|r| (r.action, r.z.len()));
                match result {
                    Ok((action, nz)) => {
                        assert!(action < cfg.n_actions, "action {action} out of range");
                        assert_eq!(nz, cfg.n_features);
                        if !check(&net, "step") {
                            return;
                        }
                    }
                    Err(e) => {
                        // Any refusal is fine (the core may add variants, e.g. for
                        // inputs above a bound); these would be nonsense for a step.
                        assert!(
                            !matches!(
                                e,
                                Error::InvalidParameter { .. }
                                    | Error::StateShape { .. }
                                    | Error::InvalidState { .. }
                                    | Error::Checkpoint { .. }
                                    | Error::InvalidReading { .. }
                            ),
                            "unexpected error from step: {e:?}"
                        );
                        assert!(
                            net.state() == &before.0,
                            "a refused step ({e}) changed the state"
                        );
                        assert!(
                            net.rng() == &before.1,
                            "a refused step ({e}) moved the generator"
                        );
                        assert!(
                            net.last_report().is_none()
                                || !matches!(e, Error::NumericalOverflow { .. })
                        );
                    }
                }
            }
            12 => {
                for x in inputs.iter_mut() {
                    *x = b.input();
                }
                let before = net.state().clone();
                if let Ok(r) = net.act(&inputs[..n_in]) {
                    assert!(r.action < cfg.n_actions);
                }
                assert!(net.state() == &before, "act changed the state");
            }
            13 => {
                net.reset_traces();
                assert!(check(&net, "reset_traces"));
            }
            14 => {
                let bytes = checkpoint::encode(&net);
                let back = checkpoint::decode(&bytes).expect("a network's own checkpoint decodes");
                assert!(
                    back.state() == net.state(),
                    "checkpoint round trip changed the state"
                );
                assert!(back.config() == net.config() && back.rng() == net.rng());
            }
            _ => {
                let s = net.state().clone();
                net.set_state(s)
                    .expect("set_state of the network's own state");
                assert!(check(&net, "set_state"));
            }
        }
    }
});
