//! `checkpoint_decode`: arbitrary bytes into `rrl_core::checkpoint::decode`.
//!
//! Never panics; on `Ok` the network's state validates, a step on zero inputs works
//! (`Ok`, or the documented `NumericalOverflow` refusal for parameters of extreme
//! magnitude) and keeps the invariants, and the network survives its own round trip.
//!
//! The first byte picks how the rest is used, so that the fuzzer gets past the
//! checksum: 0 raw bytes; 1 a payload, wrapped in a correct header; 2 a real
//! checkpoint of a small network built from the bytes, then mutated (byte writes,
//! truncation), with the header's length and CRC fixed up or not.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rrl_core::{Error, checkpoint};

#[path = "ckpt_input.rs"]
mod ckpt_input;
#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let bytes = ckpt_input::checkpoint_bytes(data);
    let mut net = match checkpoint::decode(&bytes) {
        Ok(net) => net,
        Err(
            e @ (Error::InputLength { .. }
            | Error::NonFiniteInput { .. }
            | Error::NonFiniteReward
            | Error::NumericalOverflow { .. }
            | Error::InvalidReading { .. }),
        ) => panic!("decode returned an unexpected error: {e:?}"),
        Err(_) => return,
    };
    if let Err(e) = net.state().validate(net.config()) {
        panic!("decode accepted a state that does not validate: {e}");
    }
    let again = checkpoint::decode(&checkpoint::encode(&net)).expect("own checkpoint decodes");
    assert!(again.state() == net.state() && again.config() == net.config());
    let zeros = vec![0.0f32; net.config().n_inputs];
    for reward in [None, Some(0.8)] {
        match net.step(&zeros, reward) {
            Ok(r) => assert!(r.action < net.config().n_actions),
            Err(Error::NumericalOverflow { .. }) => {}
            Err(e) => panic!("step on zeros after decode failed: {e:?}"),
        }
        if let Err(e) = net.state().validate(net.config()) {
            let r = net.last_report().map_or(0.0, |r| r.r_internal);
            if common::tolerate_known_overflow() && common::is_known_overflow(&e, r) {
                return;
            }
            panic!("step after decode broke an invariant: {e}");
        }
    }
});
