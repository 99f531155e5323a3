//! Helpers shared by the integration tests.
#![allow(dead_code)]

use rrl_sim::{Arena, CarConfig, Pose2, World};

/// A 4 m × 4 m square of walls on `layer`, plus `extra` TOML, start at the centre.
pub fn square(layer: &str, extra: &str) -> Arena {
    let text = format!(
        "[[walls]]\npoints = [[0, 0], [4, 0], [4, 4], [0, 4]]\nclosed = true\nlayer = \"{layer}\"\n\
         [[starts]]\nx = 2.0\ny = 2.0\n{extra}"
    );
    Arena::from_toml_str(&text).expect("test arena")
}

/// A world on `arena` with default config, the car moved to `pose`.
pub fn world_at(arena: &Arena, pose: Pose2) -> World {
    let mut w = World::new(arena, CarConfig::default(), 1).expect("world");
    w.set_pose(pose).expect("pose is clear");
    w
}
