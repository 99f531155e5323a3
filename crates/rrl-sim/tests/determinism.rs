//! Contract tests over every shipped arena: API, same-seed rollouts, snapshot round trip.

use rrl_sim::{Arena, CarConfig, Coding, Pose2, World, render::render};

fn noisy() -> CarConfig {
    let mut c = CarConfig::default();
    for s in &mut c.sonars {
        s.noise_sigma = 0.02;
        s.dropout = 0.05;
    }
    c
}

fn rollout(w: &mut World, n: usize) -> Vec<u32> {
    let mut bits = Vec::new();
    let mut state = 99u64;
    for _ in 0..n {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let o = w.step((state >> 33) as usize % 6).unwrap();
        bits.extend([o.pose.x, o.pose.y, o.pose.heading, o.distance_moved].map(f32::to_bits));
        bits.extend(o.reading.sonar.map(f32::to_bits));
        bits.push(u32::from(o.bumper_front) | (u32::from(o.bumper_rear) << 1));
    }
    bits
}

#[test]
fn same_seed_same_trajectory_bit_for_bit() {
    for name in Arena::builtin_names() {
        let arena = Arena::builtin(name).unwrap();
        let mut a = World::new(&arena, noisy(), 42).unwrap();
        let mut b = World::new(&arena, noisy(), 42).unwrap();
        assert_eq!(rollout(&mut a, 300), rollout(&mut b, 300), "{name}");
        let mut c = World::new(&arena, noisy(), 43).unwrap();
        a.reset(Some(43));
        assert_eq!(
            rollout(&mut a, 100),
            rollout(&mut c, 100),
            "{name}: reset(Some(seed)) == new(seed)"
        );
    }
}

#[test]
fn snapshot_restore_round_trip() {
    for name in Arena::builtin_names() {
        let arena = Arena::builtin(name).unwrap();
        let mut w = World::new(&arena, noisy(), 5).unwrap();
        rollout(&mut w, 50);
        let snap = w.snapshot();
        let first = rollout(&mut w, 100);
        w.restore(&snap);
        assert_eq!(w.snapshot(), snap);
        assert_eq!(rollout(&mut w, 100), first, "{name}");
    }
}

#[test]
fn every_arena_api_contract() {
    let coding = Coding::default();
    let mut inputs = vec![0.0; coding.n_inputs()];
    for name in Arena::builtin_names() {
        let arena = Arena::builtin(name).unwrap();
        let mut w = World::new(&arena, CarConfig::default(), 0).unwrap();
        let r = w.reset(Some(1));
        assert!(!r.hit(), "{name}: a reset starts clear");
        for a in 0..6 {
            let o = w.step(a).unwrap();
            assert!(o.pose.is_finite() && o.distance_moved >= 0.0);
            assert!(o.reading.sonar.iter().all(|d| (0.15..=3.0).contains(d)));
            coding.encode(&o.reading, &mut inputs).unwrap();
            assert!(inputs.iter().all(|v| (0.0..=1.0).contains(v)));
        }
        assert!(w.step(6).is_err());
        let img = render(&w, 64, 48);
        assert_eq!(img.len(), 64 * 48 * 3);
        assert!(w.set_pose(Pose2::new(f32::NAN, 0.0, 0.0)).is_err());
    }
}

#[test]
fn random_arenas_are_seeded_and_usable() {
    let p = rrl_sim::RandomArenaParams::default();
    let a = Arena::random(7, &p).unwrap();
    assert_eq!(a, Arena::random(7, &p).unwrap());
    assert_ne!(a, Arena::random(8, &p).unwrap());
    for seed in 0..20 {
        let arena = Arena::random(seed, &p).unwrap();
        let mut w = World::new(&arena, CarConfig::default(), seed).unwrap();
        rollout(&mut w, 20);
    }
}
