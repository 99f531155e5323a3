//! The car's planar pose [`Pose2`] and conversions to parry's `Pose`.

use rapier2d::parry::math::{Pose, Vector};

/// A planar pose: position (m) and heading (rad, counter-clockwise from +x).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Pose2 {
    /// x (m).
    pub x: f32,
    /// y (m).
    pub y: f32,
    /// Heading (rad), kept in (-pi, pi].
    pub heading: f32,
}

impl Pose2 {
    /// A pose at (x, y) m with `heading` rad.
    pub fn new(x: f32, y: f32, heading: f32) -> Self {
        Self { x, y, heading }
    }

    /// True when all three numbers are finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.heading.is_finite()
    }

    /// The parry pose (rigid transform from the car frame to the world).
    pub fn to_iso(self) -> Pose {
        Pose::new(Vector::new(self.x, self.y), self.heading)
    }

    /// The pose of a parry transform, heading wrapped to (-pi, pi].
    pub fn from_iso(p: &Pose) -> Self {
        Self {
            x: p.translation.x,
            y: p.translation.y,
            heading: p.rotation.angle(),
        }
    }
}
