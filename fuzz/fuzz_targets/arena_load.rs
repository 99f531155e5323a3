//! `arena_load`: arbitrary UTF-8 into `rrl_sim::Arena::from_toml_str`.
//!
//! Never panics; on `Ok`, `World::new(&arena, CarConfig::default(), 0)` either errors
//! or gives a world that steps three times (straight forward, straight reverse,
//! right forward) without panicking, with readings the default coding accepts.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rrl_sim::{Arena, CarConfig, Coding, World};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(arena) = Arena::from_toml_str(text) else {
        return;
    };
    let (lo, hi) = arena.bounds;
    assert!(
        lo.iter().chain(&hi).all(|v| v.is_finite()),
        "non-finite bounds accepted"
    );
    let Ok(mut world) = World::new(&arena, CarConfig::default(), 0) else {
        return;
    };
    let coding = Coding::default();
    let mut inputs = vec![0.0f32; coding.n_inputs()];
    for action in [1, 4, 2] {
        let outcome = world.step(action).expect("a valid action steps");
        if let Err(e) = coding.encode(&outcome.reading, &mut inputs) {
            panic!(
                "world produced a reading the coding rejects: {e} {:?}",
                outcome.reading
            );
        }
    }
});
