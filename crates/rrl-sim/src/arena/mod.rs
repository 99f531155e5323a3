//! Arenas: the obstacle layout and start poses, read from a documented TOML format.
//!
//! # File format
//!
//! Lengths in metres, angles in degrees. Every table is optional except that an
//! arena needs at least one obstacle and at least one start (pose or region).
//!
//! ```toml
//! name = "example"                  # optional
//! description = "free text"         # optional
//!
//! [[walls]]                         # a polyline of segments (zero thickness)
//! points = [[0, 0], [6, 0], [6, 4], [0, 4]]
//! closed = true                     # default false: also join last to first
//! layer = "both"                    # "floor" | "tall" | "both"; default "both"
//!
//! [[boxes]]
//! center = [2.0, 1.0]
//! size = [0.6, 0.4]                 # full extents along the box's own axes
//! rotation_deg = 30                 # default 0
//! layer = "floor"                   # default "floor"
//!
//! [[circles]]                       # table and chair legs
//! center = [4.0, 3.0]
//! radius = 0.02
//! layer = "floor"                   # default "floor"
//!
//! [[starts]]                        # a fixed start pose
//! x = 1.0
//! y = 1.0
//! heading_deg = 0                   # default 0
//!
//! [[start_regions]]                 # or a region: uniform position and heading
//! min = [0.5, 0.5]
//! max = [5.5, 3.5]
//! heading_deg = [-180, 180]         # default the full circle
//! ```
//!
//! Layers: the car, and the left, forward, right and rear sonars meet `floor`
//! and `both` obstacles; the up sonar hears `tall` and `both` ones. A `tall`
//! obstacle (a table top) does not stop the car, which drives under it.

pub(crate) mod builtin;
pub(crate) mod cells;
pub(crate) mod crossing;
pub mod families;
pub(crate) mod file;
pub(crate) mod random;

use serde::Deserialize;

use crate::error::SimError;
use crate::world::pose::Pose2;

/// Which sensors and bodies an obstacle interacts with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Layer {
    /// Floor level: stops the car; heard by the left, forward, right, rear sonars.
    Floor,
    /// Above the car (table top): heard by the up sonar only; does not stop the car.
    Tall,
    /// Both (a wall, a shelf down to the floor).
    Both,
}

impl Layer {
    /// Bit for floor-level obstacles in [`Layer::mask`].
    pub const FLOOR_BIT: u8 = 1;
    /// Bit for tall obstacles in [`Layer::mask`].
    pub const TALL_BIT: u8 = 2;

    /// The layer as a bit mask of [`Layer::FLOOR_BIT`] and [`Layer::TALL_BIT`].
    pub fn mask(self) -> u8 {
        match self {
            Layer::Floor => Self::FLOOR_BIT,
            Layer::Tall => Self::TALL_BIT,
            Layer::Both => Self::FLOOR_BIT | Self::TALL_BIT,
        }
    }
}

/// The geometry of one obstacle (world frame, metres, radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A wall segment from `a` to `b`.
    Segment {
        /// One end (m).
        a: [f32; 2],
        /// The other end (m).
        b: [f32; 2],
    },
    /// A rectangle.
    Box {
        /// Centre (m).
        center: [f32; 2],
        /// Half extents along the box's axes (m).
        half_extents: [f32; 2],
        /// Rotation (rad, counter-clockwise).
        rotation: f32,
    },
    /// A disc (a leg).
    Circle {
        /// Centre (m).
        center: [f32; 2],
        /// Radius (m).
        radius: f32,
    },
}

impl Shape {
    /// Acoustic width (m) used by the thin-echo model: a circle's diameter, a
    /// box's smaller side, infinite for a wall.
    pub fn echo_width(&self) -> f32 {
        match *self {
            Shape::Segment { .. } => f32::INFINITY,
            Shape::Box { half_extents, .. } => 2.0 * half_extents[0].min(half_extents[1]),
            Shape::Circle { radius, .. } => 2.0 * radius,
        }
    }

    /// True when the point (m) lies in the shape (within 1 mm of a segment).
    pub fn contains(&self, p: [f32; 2]) -> bool {
        match *self {
            Shape::Segment { a, b } => {
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                let l2 = dx * dx + dy * dy;
                let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0);
                let (ex, ey) = (a[0] + t * dx - p[0], a[1] + t * dy - p[1]);
                ex * ex + ey * ey <= 1e-6
            }
            Shape::Box {
                center,
                half_extents,
                rotation,
            } => {
                let (s, c) = rotation.sin_cos();
                let (dx, dy) = (p[0] - center[0], p[1] - center[1]);
                let (lx, ly) = (c * dx + s * dy, -s * dx + c * dy);
                lx.abs() <= half_extents[0] && ly.abs() <= half_extents[1]
            }
            Shape::Circle { center, radius } => {
                let (dx, dy) = (p[0] - center[0], p[1] - center[1]);
                dx * dx + dy * dy <= radius * radius
            }
        }
    }

    /// Axis-aligned bounds `(min, max)` (m).
    pub fn bounds(&self) -> ([f32; 2], [f32; 2]) {
        match *self {
            Shape::Segment { a, b } => (
                [a[0].min(b[0]), a[1].min(b[1])],
                [a[0].max(b[0]), a[1].max(b[1])],
            ),
            Shape::Box {
                center,
                half_extents,
                rotation,
            } => {
                let (s, c) = rotation.sin_cos();
                let ex = (c * half_extents[0]).abs() + (s * half_extents[1]).abs();
                let ey = (s * half_extents[0]).abs() + (c * half_extents[1]).abs();
                (
                    [center[0] - ex, center[1] - ey],
                    [center[0] + ex, center[1] + ey],
                )
            }
            Shape::Circle { center, radius } => (
                [center[0] - radius, center[1] - radius],
                [center[0] + radius, center[1] + radius],
            ),
        }
    }
}

/// One obstacle: a shape on a layer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Obstacle {
    /// Its geometry.
    pub shape: Shape,
    /// Its layer.
    pub layer: Layer,
}

/// Where [`crate::World::reset`] may put the car.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    /// Exactly this pose.
    Pose(Pose2),
    /// Uniform position in `[min, max]` (m) and heading in `[heading_min, heading_max]` (rad).
    Region {
        /// Lower corner (m).
        min: [f32; 2],
        /// Upper corner (m).
        max: [f32; 2],
        /// Lowest heading (rad).
        heading_min: f32,
        /// Highest heading (rad).
        heading_max: f32,
    },
}

/// A validated arena: obstacles, starts and bounds.
#[derive(Clone, Debug, PartialEq)]
pub struct Arena {
    /// Name (from the file, or the built-in's name).
    pub name: String,
    /// Free-text description.
    pub description: String,
    /// All obstacles; a polyline wall contributes one segment per edge.
    pub obstacles: Vec<Obstacle>,
    /// Start poses and regions, drawn uniformly by index at reset.
    pub starts: Vec<Start>,
    /// Axis-aligned bounds of all obstacles `(min, max)` (m).
    pub bounds: ([f32; 2], [f32; 2]),
}

impl Arena {
    /// Parses and validates an arena in the TOML format of this module.
    /// Syntax errors carry toml's line and column; semantic errors name the field.
    pub fn from_toml_str(text: &str) -> Result<Self, SimError> {
        let file: crate::arena::file::ArenaFile = toml::from_str(text)?;
        file.resolve()
    }

    /// Reads and validates an arena file.
    #[cfg(feature = "fs")]
    pub fn from_path(path: impl AsRef<std::path::Path>) -> Result<Self, SimError> {
        let text = std::fs::read_to_string(path)?;
        Self::from_toml_str(&text)
    }

    /// Builds an arena from parts, validating it as a file would be.
    pub fn from_parts(
        name: &str,
        obstacles: Vec<Obstacle>,
        starts: Vec<Start>,
    ) -> Result<Self, SimError> {
        crate::arena::file::validate_parts(name, obstacles, starts)
    }

    /// True when the point (m) is inside a floor-level obstacle.
    pub fn point_blocked(&self, p: [f32; 2]) -> bool {
        self.obstacles
            .iter()
            .any(|o| o.layer.mask() & Layer::FLOOR_BIT != 0 && o.shape.contains(p))
    }
}
