//! Glancing contacts: the car slides along a wall it meets at an angle (Coulomb
//! friction at the bumper), stops at one it meets head on, and gets out of a diagonal
//! corner that holds a car stopped at every first contact.

mod common;

use common::square;
use rrl_sim::{Arena, CarConfig, Pose2, World};

/// Drives SF towards the east wall (x = 4) at `angle` off its normal, from a pose whose
/// nearest front corner is `gap` m from it.
fn into_the_east_wall(angle_deg: f32, gap: f32, slide: bool) -> (rrl_sim::StepOutcome, World) {
    let arena = square("floor", "");
    let config = CarConfig {
        slide,
        ..CarConfig::default()
    };
    let mut w = World::new(&arena, config, 1).unwrap();
    let heading = angle_deg.to_radians();
    let reach = 0.225 * heading.cos() + 0.125 * heading.sin();
    w.set_pose(Pose2::new(4.0 - gap - reach, 2.0, heading))
        .unwrap();
    let o = w.step(1).unwrap();
    (o, w)
}

#[test]
fn a_head_on_hit_stops_the_car_with_or_without_sliding() {
    for slide in [true, false] {
        let (o, w) = into_the_east_wall(0.0, 0.2, slide);
        assert!(o.bumper_front && o.hit);
        assert!(
            (o.distance_moved - 0.2).abs() < 0.01,
            "moved {}",
            o.distance_moved
        );
        assert!(
            (o.pose.y - 2.0).abs() < 1e-4,
            "no sideways motion: {:?}",
            o.pose
        );
        assert!(w.clearance_at(o.pose, 1.0) > 0.0);
    }
}

#[test]
fn a_glancing_hit_slides_along_the_wall() {
    let (stop, _) = into_the_east_wall(60.0, 0.1, false);
    let (slid, w) = into_the_east_wall(60.0, 0.1, true);
    assert!(slid.hit && slid.bumper_front, "a slide is still a hit");
    // The corner closes on the wall at 0.3 cos 60 = 0.15 m/s: it touches after about
    // 0.67 s, 0.2 m along the path ...
    assert!((stop.distance_moved - 0.2).abs() < 0.01, "{stop:?}");
    // ... and then keeps moving along the wall (north, +y), not into it.
    assert!(
        slid.pose.y > stop.pose.y + 0.01,
        "slid {:?} stopped {:?}",
        slid.pose,
        stop.pose
    );
    assert!(
        (slid.pose.heading - stop.pose.heading).abs() < 1e-5,
        "heading kept"
    );
    assert!(slid.distance_moved > stop.distance_moved);
    assert!(w.clearance_at(slid.pose, 1.0) > 0.0, "not embedded");
    assert!(slid.pose.x < 4.0);
}

#[test]
fn friction_decides_between_sliding_and_holding() {
    let arena = square("floor", "");
    let at = |mu: f32| {
        let config = CarConfig {
            bumper_friction: mu,
            ..CarConfig::default()
        };
        let mut w = World::new(&arena, config, 1).unwrap();
        let heading = 20f32.to_radians();
        let reach = 0.225 * heading.cos() + 0.125 * heading.sin();
        w.set_pose(Pose2::new(4.0 - 0.1 - reach, 2.0, heading))
            .unwrap();
        w.step(1).unwrap()
    };
    // 20 degrees off the normal: tan 20 = 0.36, so mu = 0.3 slides and mu = 0.5 holds.
    let (slides, holds) = (at(0.3), at(0.5));
    assert!(slides.hit && holds.hit);
    assert!(
        slides.pose.y > holds.pose.y + 0.005,
        "{slides:?} vs {holds:?}"
    );
}

/// The final pose of a collision-avoidance run of `room` in which every first contact
/// stopped the car: wedged across the south-west corner, each action met a wall within
/// 2 cm.
const WEDGE: Pose2 = Pose2 {
    x: 0.263_844_5,
    y: 0.229_316_5,
    heading: 2.556_539_8,
};

#[test]
fn a_car_wedged_in_a_diagonal_corner_gets_out_by_sliding() {
    let room = Arena::builtin("room").unwrap();
    for slide in [false, true] {
        let config = CarConfig {
            slide,
            ..CarConfig::default()
        };
        let mut w = World::new(&room, config, 0).unwrap();
        let moved: Vec<f32> = (0..6)
            .map(|a| {
                w.set_pose(WEDGE).unwrap();
                w.step(a).unwrap().distance_moved
            })
            .collect();
        if slide {
            let free = moved.iter().filter(|&&d| d > 0.09).count();
            assert!(free >= 4, "sliding frees most moves: {moved:?}");
        } else {
            assert!(moved.iter().all(|&d| d < 0.02), "stuck: {moved:?}");
        }
    }
}
