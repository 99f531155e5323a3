//! The serde mirror of the arena TOML format and its semantic validation.

use serde::Deserialize;

use crate::arena::{Arena, Layer, Obstacle, Shape, Start};
use crate::error::SimError;
use crate::world::pose::Pose2;

fn layer_both() -> Layer {
    Layer::Both
}

fn layer_floor() -> Layer {
    Layer::Floor
}

fn full_circle() -> [f32; 2] {
    [-180.0, 180.0]
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ArenaFile {
    #[serde(default)]
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    walls: Vec<WallSpec>,
    #[serde(default)]
    boxes: Vec<BoxSpec>,
    #[serde(default)]
    circles: Vec<CircleSpec>,
    #[serde(default)]
    starts: Vec<StartSpec>,
    #[serde(default)]
    start_regions: Vec<RegionSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WallSpec {
    points: Vec<[f32; 2]>,
    #[serde(default)]
    closed: bool,
    #[serde(default = "layer_both")]
    layer: Layer,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BoxSpec {
    center: [f32; 2],
    size: [f32; 2],
    #[serde(default)]
    rotation_deg: f32,
    #[serde(default = "layer_floor")]
    layer: Layer,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CircleSpec {
    center: [f32; 2],
    radius: f32,
    #[serde(default = "layer_floor")]
    layer: Layer,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StartSpec {
    x: f32,
    y: f32,
    #[serde(default)]
    heading_deg: f32,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RegionSpec {
    min: [f32; 2],
    max: [f32; 2],
    #[serde(default = "full_circle")]
    heading_deg: [f32; 2],
}

fn finite(field: &str, values: &[f32]) -> Result<(), SimError> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(SimError::arena(field, format!("must be finite, got {v}"))),
        None => Ok(()),
    }
}

impl ArenaFile {
    /// Checks every field and turns the file into an [`Arena`].
    pub(crate) fn resolve(self) -> Result<Arena, SimError> {
        let mut obstacles = Vec::new();
        for (i, w) in self.walls.iter().enumerate() {
            let field = format!("walls[{i}].points");
            if w.points.len() < 2 {
                return Err(SimError::arena(field, "need at least 2 points"));
            }
            finite(&field, w.points.as_flattened())?;
            let mut push = |a: [f32; 2], b: [f32; 2]| {
                if a != b {
                    obstacles.push(Obstacle {
                        shape: Shape::Segment { a, b },
                        layer: w.layer,
                    });
                }
            };
            for pair in w.points.windows(2) {
                push(pair[0], pair[1]);
            }
            if w.closed && w.points.len() > 2 {
                push(w.points[w.points.len() - 1], w.points[0]);
            }
        }
        for (i, b) in self.boxes.iter().enumerate() {
            finite(&format!("boxes[{i}].center"), &b.center)?;
            finite(&format!("boxes[{i}].size"), &b.size)?;
            finite(&format!("boxes[{i}].rotation_deg"), &[b.rotation_deg])?;
            if b.size.iter().any(|s| *s <= 0.0) {
                return Err(SimError::arena(
                    format!("boxes[{i}].size"),
                    "sides must be > 0",
                ));
            }
            let half_extents = [0.5 * b.size[0], 0.5 * b.size[1]];
            let rotation = b.rotation_deg.to_radians();
            obstacles.push(Obstacle {
                shape: Shape::Box {
                    center: b.center,
                    half_extents,
                    rotation,
                },
                layer: b.layer,
            });
        }
        for (i, c) in self.circles.iter().enumerate() {
            finite(&format!("circles[{i}].center"), &c.center)?;
            finite(&format!("circles[{i}].radius"), &[c.radius])?;
            if c.radius <= 0.0 {
                return Err(SimError::arena(
                    format!("circles[{i}].radius"),
                    "must be > 0",
                ));
            }
            obstacles.push(Obstacle {
                shape: Shape::Circle {
                    center: c.center,
                    radius: c.radius,
                },
                layer: c.layer,
            });
        }
        let mut starts = Vec::new();
        for (i, s) in self.starts.iter().enumerate() {
            finite(&format!("starts[{i}]"), &[s.x, s.y, s.heading_deg])?;
            starts.push(Start::Pose(Pose2::new(
                s.x,
                s.y,
                s.heading_deg.to_radians(),
            )));
        }
        for (i, r) in self.start_regions.iter().enumerate() {
            let field = format!("start_regions[{i}]");
            finite(
                &field,
                &[
                    r.min[0],
                    r.min[1],
                    r.max[0],
                    r.max[1],
                    r.heading_deg[0],
                    r.heading_deg[1],
                ],
            )?;
            if r.min[0] > r.max[0] || r.min[1] > r.max[1] || r.heading_deg[0] > r.heading_deg[1] {
                return Err(SimError::arena(field, "min must not exceed max"));
            }
            starts.push(Start::Region {
                min: r.min,
                max: r.max,
                heading_min: r.heading_deg[0].to_radians(),
                heading_max: r.heading_deg[1].to_radians(),
            });
        }
        validate_parts(&self.name, obstacles, starts).map(|mut a| {
            a.description = self.description;
            a
        })
    }
}

/// Semantic checks shared by files and programmatic arenas.
pub(crate) fn validate_parts(
    name: &str,
    obstacles: Vec<Obstacle>,
    starts: Vec<Start>,
) -> Result<Arena, SimError> {
    if obstacles.is_empty() {
        return Err(SimError::arena(
            "walls/boxes/circles",
            "empty arena: need at least one obstacle",
        ));
    }
    if starts.is_empty() {
        return Err(SimError::arena(
            "starts/start_regions",
            "need at least one start pose or start region",
        ));
    }
    let mut lo = [f32::INFINITY; 2];
    let mut hi = [f32::NEG_INFINITY; 2];
    for o in &obstacles {
        let (a, b) = o.shape.bounds();
        if !(a.iter().chain(&b).all(|v| v.is_finite())) {
            return Err(SimError::arena("obstacles", "non-finite geometry"));
        }
        for k in 0..2 {
            lo[k] = lo[k].min(a[k]);
            hi[k] = hi[k].max(b[k]);
        }
    }
    let arena = Arena {
        name: name.to_owned(),
        description: String::new(),
        obstacles,
        starts,
        bounds: (lo, hi),
    };
    let n_poses = arena
        .starts
        .iter()
        .filter(|s| matches!(s, Start::Pose(_)))
        .count();
    for (i, s) in arena.starts.iter().enumerate() {
        let label = match s {
            Start::Pose(_) => format!("starts[{i}]"),
            Start::Region { .. } => format!("start_regions[{}]", i - n_poses),
        };
        let points = match *s {
            Start::Pose(p) => [[p.x, p.y]; 2],
            Start::Region { min, max, .. } => [min, max],
        };
        for p in points {
            if p[0] < lo[0] || p[0] > hi[0] || p[1] < lo[1] || p[1] > hi[1] {
                return Err(SimError::arena(
                    label,
                    format!("({}, {}) is outside the arena", p[0], p[1]),
                ));
            }
        }
        if let Start::Pose(p) = *s
            && arena.point_blocked([p.x, p.y])
        {
            return Err(SimError::arena(
                label,
                format!("({}, {}) is inside an obstacle", p.x, p.y),
            ));
        }
    }
    Ok(arena)
}
