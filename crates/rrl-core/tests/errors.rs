//! Bad input gets a typed error naming the problem, and leaves the network unchanged.

use rrl_core::{Error, MAX_INPUT, MAX_REWARD, Network, NetworkConfig};

fn net() -> Network {
    Network::new(NetworkConfig::paper(), 0).unwrap()
}

#[test]
fn wrong_length_nan_and_infinite_inputs_and_rewards_are_refused() {
    let mut n = net();
    let good = [0.5f32; 22];
    n.step(&good, None).unwrap();
    let before = (n.state().clone(), n.rng().clone());
    let mut nan = good;
    nan[7] = f32::NAN;
    let mut inf = good;
    inf[3] = f32::NEG_INFINITY;
    let cases: [(&[f32], Option<f32>, Error); 5] = [
        (
            &good[..21],
            None,
            Error::InputLength {
                expected: 22,
                got: 21,
            },
        ),
        (
            &[0.0; 23],
            None,
            Error::InputLength {
                expected: 22,
                got: 23,
            },
        ),
        (&nan, None, Error::NonFiniteInput { index: 7 }),
        (&inf, Some(0.8), Error::NonFiniteInput { index: 3 }),
        (&good, Some(f32::NAN), Error::NonFiniteReward),
    ];
    for (x, r, want) in cases {
        assert_eq!(n.step(x, r).unwrap_err(), want);
        assert_eq!(
            (n.state().clone(), n.rng().clone()),
            before,
            "state changed after {want}"
        );
    }
    assert_eq!(n.act(&nan).unwrap_err(), Error::NonFiniteInput { index: 7 });
}

#[test]
fn errors_name_the_parameter_in_their_message() {
    let c = NetworkConfig {
        gamma: 2.0,
        ..NetworkConfig::paper()
    };
    let e = Network::new(c, 0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "invalid parameter `gamma`: must be in [0, 1]"
    );
    let c = NetworkConfig {
        neighborhood: 300,
        ..NetworkConfig::paper()
    };
    assert!(
        Network::new(c, 0)
            .unwrap_err()
            .to_string()
            .contains("`neighborhood`")
    );
}

#[test]
fn set_state_rejects_inconsistent_states_and_names_the_key() {
    let mut n = net();
    let good = n.state().clone();
    let mut s = good.clone();
    s.w_in.pop();
    assert_eq!(
        n.set_state(s).unwrap_err(),
        Error::StateShape {
            key: "w_in",
            expected: 5500,
            got: 5499
        }
    );
    let mut s = good.clone();
    let off = s.mask_in.iter().position(|&m| !m).unwrap();
    s.w_in[off] = 0.1;
    assert!(matches!(
        n.set_state(s),
        Err(Error::InvalidState { key: "w_in", .. })
    ));
    let mut s = good.clone();
    s.w_out[0] += 0.5;
    assert!(matches!(
        n.set_state(s),
        Err(Error::InvalidState { key: "w_out", .. })
    ));
    let mut s = good.clone();
    for j in 0..22 {
        s.mask_in[j * 250] = false;
        s.w_in[j * 250] = 0.0;
    }
    assert!(matches!(
        n.set_state(s),
        Err(Error::InvalidState { key: "mask_in", .. })
    ));
    let mut s = good.clone();
    s.action = 6;
    assert!(matches!(
        n.set_state(s),
        Err(Error::InvalidState { key: "action", .. })
    ));
    let mut s = good.clone();
    s.pred_w[3] = f32::INFINITY;
    assert!(matches!(
        n.set_state(s),
        Err(Error::InvalidState { key: "pred_w", .. })
    ));
    assert_eq!(n.state(), &good, "a refused set_state changed the state");
    n.set_state(good.clone()).unwrap();
}

#[test]
fn reset_traces_keeps_weights_and_clears_traces() {
    let mut n = net();
    for t in 0..20 {
        n.step(&[(t % 3) as f32 * 0.4; 22], Some(0.8)).unwrap();
    }
    let w = n.state().w_in.clone();
    let solid = n.state().solid.clone();
    n.reset_traces();
    let s = n.state();
    assert!(
        s.elig_in
            .iter()
            .chain(&s.elig_out)
            .chain(&s.pred_trace)
            .chain(&s.g)
            .all(|&x| x == 0.0)
    );
    assert!(!s.has_prev && s.p == 0.0);
    assert_eq!((&s.w_in, &s.solid), (&w, &solid));
    assert!(
        !n.step(&[0.1; 22], Some(-1.0)).unwrap().learned,
        "no learning right after a reset"
    );
}

#[test]
fn out_of_range_inputs_rewards_and_sizes_are_refused() {
    let mut n = net();
    let mut x = [0.5f32; 22];
    x[4] = 10.5;
    assert_eq!(
        n.step(&x, None).unwrap_err(),
        Error::InputTooLarge { index: 4 }
    );
    assert_eq!(
        n.step(&[0.5; 22], Some(-1.0e7)).unwrap_err(),
        Error::RewardTooLarge
    );
    let huge = NetworkConfig::with_sizes(22, 1 << 30, 6);
    assert!(matches!(
        huge.validate(),
        Err(Error::InvalidParameter {
            name: "n_features",
            ..
        })
    ));
    let fast = NetworkConfig {
        mu: 5e3,
        ..NetworkConfig::paper()
    };
    assert!(matches!(
        fast.validate(),
        Err(Error::InvalidParameter { name: "mu", .. })
    ));
}

#[test]
fn a_diverging_predictor_is_refused_before_the_state_changes() {
    // A large μ makes B.5 diverge within a few steps, even on inputs in [0, 1].
    let c = NetworkConfig {
        mu: 100.0,
        ..NetworkConfig::paper()
    };
    let mut n = Network::new(c, 0).unwrap();
    let x = [1.0f32; 22];
    let mut refused = None;
    for t in 0..200 {
        let before = (n.state().clone(), n.rng().clone());
        match n.step(&x, Some(if t % 2 == 0 { -1.0 } else { 0.8 })) {
            Ok(_) => {}
            Err(e) => {
                assert_eq!(
                    (n.state().clone(), n.rng().clone()),
                    before,
                    "a refused step changed the state"
                );
                refused = Some(e);
                break;
            }
        }
    }
    assert!(
        matches!(refused, Some(Error::NumericalOverflow { .. })),
        "{refused:?}"
    );
    assert!(n.state().validate(n.config()).is_ok());
}

#[test]
fn finite_but_absurd_states_are_refused_by_name() {
    // Reviews found two ways in: a huge trace of an inactive feature (B.5 then writes
    // W̄ = inf) and a huge eligibility on the mask (eq. 12 then zeroes a column).
    let mut n = net();
    n.step(&[0.3; 22], None).unwrap();
    let good = n.state().clone();
    let mut s = good.clone();
    s.pred_trace[7] = 3.0e38;
    assert!(matches!(
        n.set_state(s),
        Err(Error::InvalidState {
            key: "pred_trace",
            ..
        })
    ));
    let mut s = good.clone();
    let on = s.mask_in.iter().position(|&m| m).unwrap();
    s.elig_in[on] = 3.0e38;
    assert!(matches!(
        n.set_state(s),
        Err(Error::InvalidState { key: "elig_in", .. })
    ));
    assert_eq!(n.state(), &good);
}

/// Ordinary inputs in [0, 1] from a small LCG, and policy 3B-like rewards.
fn ordinary(seed: &mut u32) -> [f32; 22] {
    core::array::from_fn(|_| {
        *seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (*seed >> 8) as f32 / (1u32 << 24) as f32
    })
}

/// Runs `extreme` steps (refused ones change nothing), then 200 ordinary steps, and
/// says how many of the last 100 of those were refused.
fn refused_after(mut n: Network, extreme: &[([f32; 22], Option<f32>)], seed: u32) -> usize {
    for (x, r) in extreme {
        let before = (n.state().clone(), n.rng().clone());
        if n.step(x, *r).is_err() {
            assert_eq!((n.state().clone(), n.rng().clone()), before);
        }
    }
    assert!(n.state().validate(n.config()).is_ok());
    let mut seed = seed;
    (0..200)
        .filter(|t| {
            let r = if t % 3 == 0 { -1.0 } else { 0.8 };
            n.step(&ordinary(&mut seed), Some(r)).is_err() && *t >= 100
        })
        .count()
}

#[test]
fn steps_at_the_input_and_reward_bounds_leave_a_network_that_ordinary_steps_can_use() {
    // Inputs of 1e6 were accepted: P = G·W̄ of such a state, kept as p for the next
    // eq. 20, exceeded MAX_INTERNAL, and B.8's trace W̿ of about 1e6 made B.5 run the
    // predictor into divergence; either way every later step was refused.
    let (b, r) = (MAX_INPUT, MAX_REWARD);
    let big = [b; 22];
    let mut one = [0.5f32; 22];
    one[0] = b;
    let half = [0.5f32; 22];
    let cases: [&[([f32; 22], Option<f32>)]; 8] = [
        &[([1.0e6; 22], None), ([1.0e6; 22], Some(r))],
        &[(big, None), (big, Some(r))],
        &[(big, None), (big, Some(-r))],
        &[(big, None), (big, Some(1.0))],
        &[
            (half, None),
            (half, Some(0.8)),
            (big, Some(r)),
            (big, Some(-r)),
        ],
        &[(one, None), (one, Some(r)), (one, Some(-r)), (one, Some(r))],
        &[
            (half, None),
            (half, Some(r)),
            (half, Some(-r)),
            (half, Some(r)),
        ],
        &[
            (half, None),
            (half, Some(r)),
            (half, Some(1e3)),
            (half, Some(-1e3)),
        ],
    ];
    for (i, case) in cases.iter().enumerate() {
        assert_eq!(refused_after(net(), case, 7), 0, "case {i}");
    }
    // And runs of 1-30 steps at the bounds after 0-49 ordinary ones, with other rates.
    let mut seed = 11u32;
    for trial in 0..40u32 {
        let mut c = NetworkConfig::paper();
        match trial % 3 {
            1 => c.mu = 0.05,
            2 => (c.upsilon, c.lambda) = (0.9, 0.99),
            _ => {}
        }
        let mut n = Network::new(c, u64::from(trial)).unwrap();
        for t in 0..trial % 50 {
            let _ = n.step(
                &ordinary(&mut seed),
                Some(if t % 3 == 0 { -1.0 } else { 0.8 }),
            );
        }
        let extreme: Vec<_> = (0..1 + trial % 30)
            .map(|k| {
                let u = ordinary(&mut seed);
                let x = core::array::from_fn(|i| match k % 4 {
                    0 => b,
                    1 => {
                        if i == trial as usize % 22 {
                            b
                        } else {
                            0.5
                        }
                    }
                    2 => b * u[i],
                    _ => {
                        if u[i] < 0.5 {
                            b
                        } else {
                            -b
                        }
                    }
                });
                let rewards = [Some(r), Some(-r), None, Some(1.0), Some(1e3), Some(-1e3)];
                (x, rewards[(u[0] * 6.0) as usize % 6])
            })
            .collect();
        assert_eq!(refused_after(n, &extreme, trial), 0, "trial {trial}");
    }
}
