//! Regression tests named for what they guard: the checkpoints the fuzzer found
//! (fuzz/regressions/checkpoint_decode) must be refused, or step to a valid state.
#![cfg(feature = "checkpoint")]

use rrl_core::{Error, checkpoint};

fn guard(bytes: &[u8]) {
    let Ok(mut net) = checkpoint::decode(bytes) else {
        return;
    };
    for x in [0.0f32, 0.5, 1.0] {
        let before = net.state().clone();
        match net.step(&vec![x; net.config().n_inputs], Some(0.8)) {
            Ok(_) => assert!(
                net.state().validate(net.config()).is_ok(),
                "an Ok step broke the state"
            ),
            Err(Error::NumericalOverflow { .. }) => assert_eq!(net.state(), &before),
            Err(e) => panic!("unexpected {e}"),
        }
    }
}

#[test]
fn a_huge_trace_of_an_inactive_feature_cannot_overflow_the_predictor() {
    guard(include_bytes!(
        "../../../fuzz/regressions/checkpoint_decode/inactive_pred_w_overflow.rrl"
    ));
}

#[test]
fn a_huge_predictor_trace_cannot_overflow_the_state() {
    guard(include_bytes!(
        "../../../fuzz/regressions/checkpoint_decode/pred_trace_overflow.rrl"
    ));
}
