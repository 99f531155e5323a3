//! What the world reports: a [`Reading`] of the sensors, a step's [`StepOutcome`], and
//! a [`Snapshot`] to restore a world from.

use crate::config::N_SONARS;
use crate::rng::SimRng;
use crate::world::pose::Pose2;

/// What the car senses: bumpers (touched during the last step) and sonar ranges.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Reading {
    /// The front half of the car touched an obstacle.
    pub bumper_front: bool,
    /// The rear half of the car touched an obstacle.
    pub bumper_rear: bool,
    /// Ranges (m) of the left, forward, right, up and rear sonars.
    pub sonar: [f32; N_SONARS],
}

impl Reading {
    /// Either bumper touched (MODEL.md §4's "hit").
    pub fn hit(&self) -> bool {
        self.bumper_front || self.bumper_rear
    }
}

/// Everything one control step reports.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepOutcome {
    /// The reading after the step.
    pub reading: Reading,
    /// The car's pose after the step.
    pub pose: Pose2,
    /// Same as `reading.bumper_front`.
    pub bumper_front: bool,
    /// Same as `reading.bumper_rear`.
    pub bumper_rear: bool,
    /// Either bumper touched during the step.
    pub hit: bool,
    /// Path length of the body centre during the step (m).
    pub distance_moved: f32,
}

/// A saved world state (pose, last reading, generator) for [`World::restore`].
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Snapshot {
    /// The car's pose.
    pub pose: Pose2,
    /// The last reading.
    pub reading: Reading,
    /// The generator's state.
    pub rng: SimRng,
}
