//! Property tests: MODEL.md §1.2's invariants hold after every step, for random sizes,
//! parameters, inputs and rewards.

use proptest::prelude::*;
use rrl_core::{Error, Network, NetworkConfig, SUM_TOLERANCE};

fn config() -> impl Strategy<Value = NetworkConfig> {
    (1usize..12, 1usize..40, 1usize..8, 0usize..6, 0usize..4)
        .prop_flat_map(|(n_in, n_feat, n_act, nb, lnb)| {
            let nb = nb.min(n_feat - 1);
            let lnb = lnb.min(n_feat - 1);
            (
                Just((n_in, n_feat, n_act, nb, lnb)),
                (
                    0.0f32..=1.0,
                    0.0f32..=1.0,
                    0.0f32..=1.0,
                    0.0f32..0.3,
                    0.0f32..0.5,
                ),
                (
                    0.5f32..6.0,
                    0.0f32..0.2,
                    0.0f32..1.0,
                    0.0f32..1.0,
                    0.0f32..4.0,
                    0.0f32..4.0,
                ),
                (
                    0.0f32..=1.0,
                    0.0f32..0.05,
                    0.0f32..=1.0,
                    0.0f32..0.5,
                    0.0f32..2.0,
                ),
            )
        })
        .prop_map(|((n_in, n_feat, n_act, nb, lnb), a, b, c)| NetworkConfig {
            n_inputs: n_in,
            n_features: n_feat,
            n_actions: n_act,
            neighborhood: nb,
            local_neighborhood: lnb,
            gamma: a.0,
            p_in: a.1,
            p_out: a.2,
            noise_f: a.3,
            noise_a: a.4,
            scale: b.0,
            offset: b.1,
            alpha: b.2,
            alpha_out: b.3,
            tau: b.4,
            tau_out: b.5,
            lambda: c.0,
            mu: c.1,
            upsilon: c.2,
            accum_rate: c.3,
            direct_punishment: c.4,
        })
}

fn check(net: &Network) -> Result<(), TestCaseError> {
    let (s, c) = (net.state(), net.config());
    prop_assert!(
        net.plasticity().iter().all(|&m| m > 0.0 && m <= 1.0),
        "M outside (0, 1]"
    );
    let (ni, nf, na) = (c.n_inputs, c.n_features, c.n_actions);
    for j in 0..nf {
        let col: f32 = (0..ni).map(|i| s.w_in[i * nf + j]).sum();
        prop_assert!(
            (col - 1.0).abs() <= SUM_TOLERANCE,
            "column {j} of W sums to {col}"
        );
        let row: f32 = s.w_out[j * na..(j + 1) * na].iter().sum();
        prop_assert!(
            (row - 1.0).abs() <= SUM_TOLERANCE,
            "row {j} of W' sums to {row}"
        );
    }
    for (w, &m) in s
        .w_in
        .iter()
        .zip(&s.mask_in)
        .chain(s.w_out.iter().zip(&s.mask_out))
    {
        prop_assert!(*w >= 0.0 && w.is_finite());
        prop_assert!(m || *w == 0.0, "weight off its mask");
    }
    let all = [
        &s.elig_in,
        &s.elig_out,
        &s.max_z,
        &s.pred_w,
        &s.pred_trace,
        &s.solid,
        &s.g,
    ];
    prop_assert!(all.iter().all(|v| v.iter().all(|x| x.is_finite())));
    prop_assert!(s.p.is_finite());
    prop_assert!(s.validate(c).is_ok(), "{:?}", s.validate(c));
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn invariants_hold_after_every_step(
        c in config(),
        seed in any::<u64>(),
        data in prop::collection::vec((prop::collection::vec(-1.0f32..2.0, 12), -1.5f32..1.5, any::<bool>()), 1..60),
    ) {
        let mut net = Network::new(c, seed).unwrap();
        check(&net)?;
        for (t, (x, r, reset)) in data.iter().enumerate() {
            let before = net.state().clone();
            let report = match net.step(&x[..c.n_inputs], Some(*r)) {
                Ok(report) => report,
                // A diverging predictor (large μ and υ) is refused, and nothing changes.
                Err(Error::NumericalOverflow { .. }) => {
                    prop_assert_eq!(net.state(), &before);
                    check(&net)?;
                    break;
                }
                Err(e) => return Err(TestCaseError::fail(format!("step {t}: {e}"))),
            };
            prop_assert!(report.action < c.n_actions);
            prop_assert!(report.g.iter().all(|&g| g >= 0.0));
            prop_assert!(report.winners.iter().zip(report.f).all(|(&w, &f)| !w || f > 0.0));
            check(&net)?;
            if *reset && t % 7 == 3 {
                net.reset_traces();
                prop_assert!(!net.state().has_prev);
            }
        }
    }
}
