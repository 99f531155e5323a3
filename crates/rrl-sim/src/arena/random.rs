//! A seeded random-arena generator: a walled room with boxes and legs.

use crate::arena::{Arena, Layer, Obstacle, Shape, Start};
use crate::error::{SimError, check_range};
use crate::rng::{index, seeded, uniform, uniform_in};
use crate::world::pose::Pose2;

/// Parameters of [`Arena::random`]. Lengths in metres.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct RandomArenaParams {
    /// Room size along x (m), default 6.
    pub width: f32,
    /// Room size along y (m), default 4.
    pub height: f32,
    /// Number of boxes, default 6.
    pub n_boxes: usize,
    /// Number of legs (thin circles), default 8.
    pub n_legs: usize,
    /// Smallest and largest box side (m), default [0.15, 0.8].
    pub box_size: [f32; 2],
    /// Smallest and largest leg radius (m), default [0.01, 0.04].
    pub leg_radius: [f32; 2],
    /// Probability that a box is `tall` instead of `floor`, default 0.2.
    pub tall_fraction: f32,
    /// Radius (m) around the room centre kept free of obstacles (the fixed start), default 0.6.
    pub clear_radius: f32,
}

impl Default for RandomArenaParams {
    fn default() -> Self {
        Self {
            width: 6.0,
            height: 4.0,
            n_boxes: 6,
            n_legs: 8,
            box_size: [0.15, 0.8],
            leg_radius: [0.01, 0.04],
            tall_fraction: 0.2,
            clear_radius: 0.6,
        }
    }
}

impl RandomArenaParams {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), SimError> {
        check_range("width", self.width, 1.0, 100.0)?;
        check_range("height", self.height, 1.0, 100.0)?;
        check_range("box_size[0]", self.box_size[0], 0.01, 10.0)?;
        check_range("box_size[1]", self.box_size[1], self.box_size[0], 10.0)?;
        check_range("leg_radius[0]", self.leg_radius[0], 0.001, 1.0)?;
        check_range("leg_radius[1]", self.leg_radius[1], self.leg_radius[0], 1.0)?;
        check_range("tall_fraction", self.tall_fraction, 0.0, 1.0)?;
        check_range(
            "clear_radius",
            self.clear_radius,
            0.0,
            0.5 * self.width.min(self.height),
        )?;
        if self.n_boxes > 1000 || self.n_legs > 1000 {
            return Err(SimError::config("n_boxes/n_legs", "at most 1000 each"));
        }
        Ok(())
    }
}

/// Draws per obstacle before [`Arena::random`] gives up (the clear disc may leave no
/// room for an obstacle that large).
const PLACE_TRIES: usize = 10_000;

fn cannot_place(field: &str, placed: usize) -> SimError {
    SimError::config(
        field,
        format!(
            "placed only {placed} clear of the centre disc; make the room larger, \
             the obstacles smaller or clear_radius smaller"
        ),
    )
}

impl Arena {
    /// A random arena from `seed`: walls around `width × height`, boxes and legs
    /// placed uniformly but outside a clear disc at the centre, where the fixed
    /// start pose is; plus a start region over the whole floor. Fails (naming
    /// `n_boxes` or `n_legs`) when the obstacles cannot be placed outside the disc.
    pub fn random(seed: u64, params: &RandomArenaParams) -> Result<Self, SimError> {
        params.validate()?;
        let mut rng = seeded(seed);
        let (w, h) = (params.width, params.height);
        let centre = [0.5 * w, 0.5 * h];
        let mut obstacles = Vec::new();
        let corners = [[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]];
        for i in 0..4 {
            let shape = Shape::Segment {
                a: corners[i],
                b: corners[(i + 1) % 4],
            };
            obstacles.push(Obstacle {
                shape,
                layer: Layer::Both,
            });
        }
        let far_from_centre = |c: [f32; 2], r: f32| {
            let (dx, dy) = (c[0] - centre[0], c[1] - centre[1]);
            (dx * dx + dy * dy).sqrt() > params.clear_radius + r
        };
        let mut placed = 0;
        let mut tries = 0;
        while placed < params.n_boxes {
            tries += 1;
            if tries > PLACE_TRIES * (params.n_boxes + 1) {
                return Err(cannot_place("n_boxes", placed));
            }
            let size = [
                uniform_in(&mut rng, params.box_size[0], params.box_size[1]),
                uniform_in(&mut rng, params.box_size[0], params.box_size[1]),
            ];
            let center = [uniform_in(&mut rng, 0.0, w), uniform_in(&mut rng, 0.0, h)];
            let rotation = uniform_in(&mut rng, -core::f32::consts::PI, core::f32::consts::PI);
            let layer = if uniform(&mut rng) < params.tall_fraction {
                Layer::Tall
            } else {
                Layer::Floor
            };
            let r = 0.5 * (size[0] * size[0] + size[1] * size[1]).sqrt();
            if far_from_centre(center, r) {
                let half_extents = [0.5 * size[0], 0.5 * size[1]];
                obstacles.push(Obstacle {
                    shape: Shape::Box {
                        center,
                        half_extents,
                        rotation,
                    },
                    layer,
                });
                placed += 1;
            }
        }
        placed = 0;
        tries = 0;
        while placed < params.n_legs {
            tries += 1;
            if tries > PLACE_TRIES * (params.n_legs + 1) {
                return Err(cannot_place("n_legs", placed));
            }
            let radius = uniform_in(&mut rng, params.leg_radius[0], params.leg_radius[1]);
            let center = [
                uniform_in(&mut rng, radius, w - radius),
                uniform_in(&mut rng, radius, h - radius),
            ];
            if far_from_centre(center, radius) {
                obstacles.push(Obstacle {
                    shape: Shape::Circle { center, radius },
                    layer: Layer::Floor,
                });
                placed += 1;
            }
        }
        let heading = [-1.0f32, 0.0, 1.0, 2.0][index(&mut rng, 4)] * core::f32::consts::FRAC_PI_2;
        let starts = vec![
            Start::Pose(Pose2::new(centre[0], centre[1], heading)),
            Start::Region {
                min: [0.3, 0.3],
                max: [w - 0.3, h - 0.3],
                heading_min: -core::f32::consts::PI,
                heading_max: core::f32::consts::PI,
            },
        ];
        let mut arena = Arena::from_parts(&format!("random-{seed}"), obstacles, starts)?;
        arena.description = format!("random arena, seed {seed}");
        Ok(arena)
    }
}
