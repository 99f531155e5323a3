//! Criterion benchmark `sim/step/lab`: one control step (motion, bumpers and five
//! sonar cones) with random actions in the `lab` arena.

use criterion::{Criterion, criterion_group, criterion_main};
use rrl_sim::{Arena, CarConfig, World};
use std::hint::black_box;

fn step_lab(c: &mut Criterion) {
    let arena = Arena::builtin("lab").expect("lab arena");
    let mut world = World::new(&arena, CarConfig::default(), 1).expect("world");
    // A fixed xorshift stream of actions, independent of the world's generator.
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    c.bench_function("sim/step/lab", |b| {
        b.iter(|| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let action = (state % 6) as usize;
            black_box(world.step(black_box(action)).expect("valid action"))
        })
    });
}

criterion_group!(benches, step_lab);
criterion_main!(benches);
