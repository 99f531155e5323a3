//! Motion: bumpers, no tunnelling, walls stop the car touching but not embedded.

mod common;

use common::{square, world_at};
use rapier2d::parry::math::{Pose, Vector};
use rapier2d::parry::query::{distance, intersection_test};
use rapier2d::parry::shape::{Ball, Cuboid, Segment, SharedShape};
use rrl_sim::{Arena, CarConfig, Pose2, Shape, World};

#[test]
fn driving_forward_into_a_wall_sets_the_front_bumper() {
    let arena = square("floor", "");
    let mut w = world_at(&arena, Pose2::new(4.0 - 0.225 - 0.15, 2.0, 0.0));
    let o = w.step(1).unwrap();
    assert!(o.bumper_front && !o.bumper_rear && o.hit);
    assert!(
        o.distance_moved > 0.14 && o.distance_moved < 0.15,
        "moved {}",
        o.distance_moved
    );
    let clear = w.clearance_at(o.pose, 1.0);
    assert!(
        clear > 0.0 && clear <= 2.0 * w.config().skin,
        "clearance {clear}"
    );
    // Pushing again leaves it touching, not embedded.
    let o = w.step(1).unwrap();
    assert!(o.bumper_front && o.distance_moved < 1e-3);
    assert!(w.clearance_at(o.pose, 1.0) > 0.0);
}

#[test]
fn reversing_into_a_wall_sets_the_rear_bumper() {
    let arena = square("floor", "");
    let mut w = world_at(&arena, Pose2::new(0.225 + 0.1, 2.0, 0.0));
    let o = w.step(4).unwrap();
    assert!(o.bumper_rear && !o.bumper_front);
    let o = w.step(1).unwrap(); // drive away: no contact
    assert!(!o.hit && o.distance_moved > 0.29);
}

#[test]
fn free_step_follows_the_bicycle_arc() {
    let arena = square("floor", "");
    let mut w = world_at(&arena, Pose2::new(2.0, 2.0, 0.0));
    let o = w.step(0).unwrap();
    let expected = 0.3 * 25f32.to_radians().tan() / 0.3; // omega * 1 s
    assert!(
        (o.pose.heading - expected).abs() < 1e-4,
        "heading {}",
        o.pose.heading
    );
    assert!(!o.hit);
}

fn parry_shape(s: &Shape) -> (SharedShape, Pose) {
    match *s {
        Shape::Segment { a, b } => (
            SharedShape::new(Segment::new(Vector::from(a), Vector::from(b))),
            Pose::identity(),
        ),
        Shape::Box {
            center,
            half_extents,
            rotation,
        } => (
            SharedShape::new(Cuboid::new(Vector::from(half_extents))),
            Pose::new(Vector::from(center), rotation),
        ),
        Shape::Circle { center, radius } => (
            SharedShape::new(Ball::new(radius)),
            Pose::from_translation(Vector::from(center)),
        ),
    }
}

#[test]
fn no_tunnelling_in_clutter_at_max_speed() {
    let arena = Arena::builtin("clutter").unwrap();
    for (seed, segments) in [(3, 4), (4, 1), (5, 16)] {
        let config = CarConfig {
            speed: CarConfig::MAX_SPEED,
            segments,
            ..CarConfig::default()
        };
        random_walk_stays_clear(&arena, config, seed, 4000);
    }
    let arena = Arena::random(11, &rrl_sim::RandomArenaParams::default()).unwrap();
    random_walk_stays_clear(
        &arena,
        CarConfig {
            speed: CarConfig::MAX_SPEED,
            ..CarConfig::default()
        },
        6,
        2000,
    );
}

fn random_walk_stays_clear(arena: &Arena, config: CarConfig, seed: u64, steps: usize) {
    let car = Cuboid::new(Vector::new(0.5 * config.length, 0.5 * config.width));
    // parry's intersection test is conservative by up to about two millimetres (seen:
    // a car 2.0 mm from a wall segment at a shallow angle reported as intersecting), so
    // it checks a car shrunk by 3 mm; the distance query checks the true car.
    let shrunk = Cuboid::new(Vector::new(
        0.5 * config.length - 3e-3,
        0.5 * config.width - 3e-3,
    ));
    let obstacles: Vec<_> = arena
        .obstacles
        .iter()
        .filter(|o| o.layer != rrl_sim::Layer::Tall)
        .map(|o| parry_shape(&o.shape))
        .collect();
    let (lo, hi) = arena.bounds;
    let mut w = World::new(arena, config, seed).unwrap();
    let mut state = 12345u64 + seed;
    let mut hits = 0;
    for step in 0..steps {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let o = w.step((state >> 33) as usize % 6).unwrap();
        hits += usize::from(o.hit);
        let p = o.pose;
        assert!(
            p.x > lo[0] && p.x < hi[0] && p.y > lo[1] && p.y < hi[1],
            "seed {seed} step {step}: left the room at {p:?}"
        );
        let iso = Pose::new(Vector::new(p.x, p.y), p.heading);
        for (shape, pose) in &obstacles {
            let overlap = intersection_test(&iso, &shrunk, pose, shape.as_ref())
                .unwrap()
                .intersecting;
            assert!(
                !overlap,
                "seed {seed} step {step}: car at {p:?} overlaps {:?}",
                shape.shape_type()
            );
            let d = distance(&iso, &car, pose, shape.as_ref()).unwrap().distance;
            assert!(
                d > 0.0,
                "seed {seed} step {step}: car at {p:?} touches {:?} (distance {d})",
                shape.shape_type()
            );
        }
    }
    assert!(
        hits > steps / 20,
        "at 5 m/s the car should hit often ({hits})"
    );
}

/// A longer sweep for local runs: `cargo test --release -p rrl-sim -- --ignored`.
#[test]
#[ignore]
fn stress_no_tunnelling_many_seeds() {
    let params = rrl_sim::RandomArenaParams {
        n_boxes: 12,
        n_legs: 20,
        ..Default::default()
    };
    for seed in 0..20 {
        let arena = if seed % 2 == 0 {
            Arena::builtin("clutter").unwrap()
        } else {
            Arena::random(seed, &params).unwrap()
        };
        let speed = [CarConfig::MAX_SPEED, 0.3, 2.0][seed as usize % 3];
        let config = CarConfig {
            speed,
            segments: 1 + seed as u32 % 5,
            ..CarConfig::default()
        };
        random_walk_stays_clear(&arena, config, seed, 20_000);
    }
}

#[test]
fn tall_obstacles_do_not_stop_the_car() {
    let table = "[[boxes]]\ncenter = [3.0, 2.0]\nsize = [0.6, 0.6]\nlayer = \"tall\"\n";
    let arena = square("floor", table);
    let mut w = world_at(&arena, Pose2::new(2.2, 2.0, 0.0));
    let o = w.step(1).unwrap();
    assert!(
        !o.hit && (o.pose.x - 2.5).abs() < 1e-4,
        "drove under the top: {o:?}"
    );
    assert_eq!(o.reading.sonar[3], 0.15, "the up sonar is under the top");
}

#[test]
fn set_pose_rejects_overlap_and_non_finite() {
    let arena = square(
        "floor",
        "[[boxes]]\ncenter = [3.0, 2.0]\nsize = [0.6, 0.6]\n",
    );
    let mut w = World::new(&arena, CarConfig::default(), 0).unwrap();
    assert!(w.set_pose(Pose2::new(2.6, 2.0, 0.0)).is_err());
    assert!(w.set_pose(Pose2::new(0.1, 2.0, 0.0)).is_err());
    assert!(w.set_pose(Pose2::new(1.0, 2.0, f32::INFINITY)).is_err());
    assert!(w.set_pose(Pose2::new(1.0, 2.0, 7.0)).is_ok());
    assert!(
        w.pose().heading.abs() <= std::f32::consts::PI,
        "heading wrapped"
    );
}
