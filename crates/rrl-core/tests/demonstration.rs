//! MODEL.md §1.3's demonstrated step: the action is given in place of eq. 5's argmax,
//! eligibility follows it, the predictor learns, and bad input changes nothing.

use rrl_core::{Error, Network, NetworkConfig};

fn inputs(k: usize) -> [f32; 22] {
    let mut x = [0.0f32; 22];
    for (i, v) in x.iter_mut().enumerate() {
        *v = ((i * 7 + 3 * k) % 11) as f32 / 10.0;
    }
    x
}

#[test]
fn the_given_action_is_taken_and_its_eligibility_follows_it() {
    let mut n = Network::new(NetworkConfig::paper(), 3).unwrap();
    for a in [4usize, 0, 5, 2] {
        let report = n.demonstrate(&inputs(a), Some(0.3), a, 0.5).unwrap();
        assert_eq!(report.action, a);
        assert_eq!(n.state().action, a as i32);
    }
    // From a fresh network (e' = 0), one demonstrated step leaves e' only in the
    // column of the given action (eq. 15 with Â = one-hot of the given action).
    let mut fresh = Network::new(NetworkConfig::paper(), 3).unwrap();
    fresh.demonstrate(&inputs(1), None, 4, 0.5).unwrap();
    let s = fresh.state();
    let n_act = 6;
    let mut in_given = 0.0f32;
    for (idx, e) in s.elig_out.iter().enumerate() {
        if idx % n_act == 4 {
            in_given += e;
        } else {
            assert_eq!(*e, 0.0, "e' off the demonstrated action at {idx}");
        }
    }
    assert!(in_given > 0.0);
}

#[test]
fn an_action_out_of_range_or_a_bad_rho_is_refused_with_nothing_changed() {
    let mut n = Network::new(NetworkConfig::paper(), 0).unwrap();
    n.step(&inputs(0), None).unwrap();
    n.demonstrate(&inputs(1), Some(0.8), 2, 1.0).unwrap();
    let before = (n.state().clone(), n.rng().clone());
    let cases = [
        (
            6usize,
            1.0f32,
            Error::ActionOutOfRange {
                action: 6,
                n_actions: 6,
            },
        ),
        (
            usize::MAX,
            1.0,
            Error::ActionOutOfRange {
                action: usize::MAX,
                n_actions: 6,
            },
        ),
        (1, f32::NAN, Error::NonFiniteReward),
        (1, 1e7, Error::RewardTooLarge),
    ];
    for (a, rho, want) in cases {
        assert_eq!(
            n.demonstrate(&inputs(2), Some(0.3), a, rho).unwrap_err(),
            want
        );
        assert_eq!(
            (n.state().clone(), n.rng().clone()),
            before,
            "changed after {want}"
        );
    }
    assert_eq!(
        n.demonstrate(&inputs(2)[..21], None, 1, 0.0).unwrap_err(),
        Error::InputLength {
            expected: 22,
            got: 21
        }
    );
    assert_eq!((n.state().clone(), n.rng().clone()), before);
    assert!(
        Error::ActionOutOfRange {
            action: 6,
            n_actions: 6
        }
        .to_string()
        .contains("demonstrated action 6")
    );
}

#[test]
fn with_rho_zero_the_controller_is_untouched_while_the_predictor_learns() {
    let mut n = Network::new(NetworkConfig::paper(), 11).unwrap();
    n.step(&inputs(0), None).unwrap();
    let before = n.state().clone();
    for t in 0..200 {
        let r = if t % 7 == 0 { -1.0 } else { 0.3 };
        n.demonstrate(&inputs(t % 9), Some(r), t % 6, 0.0).unwrap();
    }
    let after = n.state();
    // eq. 24-25 learn from rho = 0: W and W' as they were (up to the f32 rounding of
    // eq. 12-13's division by sums of 1); eq. 21: nothing solidified.
    let close = |a: &[f32], b: &[f32]| a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-5);
    assert!(close(&after.w_in, &before.w_in));
    assert!(close(&after.w_out, &before.w_out));
    assert_eq!(after.solid, before.solid);
    // The TD predictor (B.5) learnt from the teacher's R, and e' followed the actions.
    assert_ne!(after.pred_w, before.pred_w);
    assert_ne!(after.elig_out, before.elig_out);
}

#[test]
fn a_demonstration_moves_the_networks_own_choice_towards_the_demonstrated_action() {
    // Three situations, each with its own demonstrated action; only demonstrations,
    // no reinforcement from a teacher (R = 0): ρ alone teaches.
    let situations = [inputs(0), inputs(4), inputs(8)];
    let demonstrated = [1usize, 3, 5];
    let agreement = |n: &mut Network| {
        let mut hits = 0;
        for _ in 0..50 {
            for (x, a) in situations.iter().zip(demonstrated) {
                hits += usize::from(n.act(x).unwrap().action == a);
            }
        }
        hits
    };
    let mut n = Network::new(NetworkConfig::paper(), 5).unwrap();
    let before = agreement(&mut n);
    for t in 0..600 {
        let k = t % 3;
        n.demonstrate(&situations[k], None, demonstrated[k], 1.0)
            .unwrap();
    }
    let after = agreement(&mut n);
    assert!(after > before, "agreement {before} -> {after} of 150");
    assert!(after >= 120, "agreement after demonstration {after} of 150");
}
