//! The world: an arena's scene, one car and the world's generator, in the
//! functional env shape (reset → reading, step(action) → outcome).

pub(crate) mod car;
pub(crate) mod pose;
pub(crate) mod reading;
pub mod render;
pub(crate) mod scene;
pub(crate) mod sonar;
pub(crate) mod vec_world;

use rapier2d::parry::math::{Pose, Vector};
use rapier2d::parry::shape::Cuboid;
use std::sync::Arc;

use crate::arena::{Arena, Start};
use crate::config::{CarConfig, N_ACTIONS, N_SONARS};
use crate::error::SimError;
use crate::rng::{SimRng, index, seeded, uniform_in};
use crate::world::car::Kinematics;
use crate::world::pose::Pose2;
pub use crate::world::reading::{Reading, Snapshot, StepOutcome};
use crate::world::scene::Scene;
use crate::world::sonar::SonarArray;

/// Contact tolerance in units of `skin`: closer than this at the end of a step is touching.
const TOUCH_SKINS: f32 = 2.0;
/// Attempts to draw a clear pose from a start region.
const REGION_TRIES: usize = 1000;

/// An arena, a car and a seeded generator. Same arena, config and seed give the
/// same trajectory bit for bit.
#[derive(Clone, Debug)]
pub struct World {
    /// What never changes after construction, shared by copies of the world and by the
    /// worlds of a [`crate::VecWorld`] (which then hold one scene, not one each).
    fixed: Arc<Fixed>,
    pose: Pose2,
    reading: Reading,
    rng: SimRng,
}

/// The arena, the car and its sensors: read-only once a world is built.
#[derive(Debug)]
struct Fixed {
    arena: Arena,
    config: CarConfig,
    scene: Scene,
    car: Cuboid,
    sonars: SonarArray,
    /// A clear pose for each start (for regions: the first clear one found).
    fallback: Vec<Pose2>,
}

impl Fixed {
    /// True when the car at `pose` keeps `2 * skin` from every floor obstacle.
    fn is_clear(&self, pose: Pose2) -> bool {
        let margin = TOUCH_SKINS * self.config.skin;
        pose.is_finite() && self.scene.clearance(&self.car, &pose.to_iso(), margin) >= margin
    }
}

impl World {
    /// A world on `arena` with the car at a start pose drawn from `seed`.
    /// Fails if the config is invalid or a start pose cannot hold the car.
    pub fn new(arena: &Arena, config: CarConfig, seed: u64) -> Result<Self, SimError> {
        config.validate()?;
        let [hx, hy] = config.half_extents();
        let mut fixed = Fixed {
            arena: arena.clone(),
            scene: Scene::new(arena),
            car: Cuboid::new(Vector::new(hx, hy)),
            sonars: SonarArray::new(&config),
            config,
            fallback: Vec::new(),
        };
        let mut probe = seeded(0x5eed);
        for (i, start) in arena.starts.iter().enumerate() {
            let pose = match *start {
                Start::Pose(p) => fixed.is_clear(p).then_some(p),
                Start::Region { .. } => (0..REGION_TRIES)
                    .map(|_| Self::draw(start, &mut probe))
                    .find(|p| fixed.is_clear(*p)),
            };
            let Some(pose) = pose else {
                let n_poses = arena
                    .starts
                    .iter()
                    .filter(|s| matches!(s, Start::Pose(_)))
                    .count();
                let label = match start {
                    Start::Pose(_) => format!("starts[{i}]"),
                    Start::Region { .. } => format!("start_regions[{}]", i - n_poses),
                };
                return Err(SimError::arena(label, "the car does not fit at this start"));
            };
            fixed.fallback.push(pose);
        }
        Ok(Self::on(Arc::new(fixed), seed))
    }

    /// A world on the same arena and config, seeded with `seed`: exactly
    /// `World::new(self.arena(), self.config().clone(), seed)`, sharing this one's
    /// scene, and allocating nothing.
    pub fn with_seed(&self, seed: u64) -> Self {
        Self::on(Arc::clone(&self.fixed), seed)
    }

    fn on(fixed: Arc<Fixed>, seed: u64) -> Self {
        let mut world = World {
            fixed,
            pose: Pose2::default(),
            reading: Reading::default(),
            rng: seeded(seed),
        };
        world.reset(None);
        world
    }

    fn draw(start: &Start, rng: &mut SimRng) -> Pose2 {
        match *start {
            Start::Pose(p) => p,
            Start::Region {
                min,
                max,
                heading_min,
                heading_max,
            } => Pose2::new(
                uniform_in(rng, min[0], max[0]),
                uniform_in(rng, min[1], max[1]),
                uniform_in(rng, heading_min, heading_max),
            ),
        }
    }

    /// Puts the car at a start drawn with the world's generator (re-seeded first
    /// when `seed` is given) and returns the reading there (bumpers clear).
    pub fn reset(&mut self, seed: Option<u64>) -> Reading {
        if let Some(s) = seed {
            self.rng = seeded(s);
        }
        let fixed = &*self.fixed;
        let i = index(&mut self.rng, fixed.arena.starts.len());
        let start = fixed.arena.starts[i];
        let mut pose = fixed.fallback[i];
        if let Start::Region { .. } = start {
            for _ in 0..REGION_TRIES {
                let p = Self::draw(&start, &mut self.rng);
                if fixed.is_clear(p) {
                    pose = p;
                    break;
                }
            }
        }
        self.pose = pose;
        self.reading = self.sense(false, false);
        self.reading
    }

    /// Holds `action` (`0 LF, 1 SF, 2 RF, 3 LR, 4 SR, 5 RR`) for one control step.
    pub fn step(&mut self, action: usize) -> Result<StepOutcome, SimError> {
        if action >= N_ACTIONS {
            return Err(SimError::InvalidAction(action));
        }
        let f = &*self.fixed;
        let kin = Kinematics::of(&f.config, action);
        let moved = kin.drive(&f.config, &f.scene, &f.car, self.pose.to_iso());
        let (mut front, mut rear) = (false, false);
        let mut bump = |p: Vector| {
            if p.x > 1e-3 || (p.x >= -1e-3 && moved.forward) {
                front = true;
            } else {
                rear = true;
            }
        };
        if let Some(p) = moved.contact {
            bump(p);
        }
        if let Some((_, p)) = f
            .scene
            .nearest(&f.car, &moved.pose, TOUCH_SKINS * f.config.skin)
        {
            bump(p);
        }
        self.pose = Pose2::from_iso(&moved.pose);
        self.reading = self.sense(front, rear);
        Ok(StepOutcome {
            reading: self.reading,
            pose: self.pose,
            bumper_front: front,
            bumper_rear: rear,
            hit: front || rear,
            distance_moved: moved.distance,
        })
    }

    fn sense(&mut self, bumper_front: bool, bumper_rear: bool) -> Reading {
        let f = &*self.fixed;
        let sonar = f
            .sonars
            .read(&f.config, &f.scene, &self.pose.to_iso(), &mut self.rng);
        Reading {
            bumper_front,
            bumper_rear,
            sonar,
        }
    }

    /// The car's pose.
    pub fn pose(&self) -> Pose2 {
        self.pose
    }

    /// Moves the car to `pose` (bumpers cleared, sonars re-read); fails if the
    /// pose is not finite or the car would overlap a floor obstacle.
    pub fn set_pose(&mut self, pose: Pose2) -> Result<Reading, SimError> {
        let blocked = |reason| SimError::BlockedPose {
            x: pose.x,
            y: pose.y,
            heading: pose.heading,
            reason,
        };
        if !pose.is_finite() {
            return Err(blocked("not finite"));
        }
        let f = &*self.fixed;
        if f.scene.clearance(&f.car, &pose.to_iso(), f.config.skin) <= 0.0 {
            return Err(blocked("the car overlaps an obstacle"));
        }
        self.pose = Pose2::from_iso(&pose.to_iso());
        self.reading = self.sense(false, false);
        Ok(self.reading)
    }

    /// The last reading (of the last reset, step or set_pose).
    pub fn reading(&self) -> Reading {
        self.reading
    }

    /// The arena.
    pub fn arena(&self) -> &Arena {
        &self.fixed.arena
    }

    /// The car config.
    pub fn config(&self) -> &CarConfig {
        &self.fixed.config
    }

    /// Signed clearance (m) of the car at `pose` to the nearest floor obstacle,
    /// capped at `cap`; negative when overlapping. An independent check for tests.
    pub fn clearance_at(&self, pose: Pose2, cap: f32) -> f32 {
        self.fixed
            .scene
            .clearance(&self.fixed.car, &pose.to_iso(), cap)
    }

    /// World-frame rays (origin, unit direction) of sonar `s` at the current pose (for rendering).
    pub fn sonar_rays(&self, s: usize) -> Vec<([f32; 2], [f32; 2])> {
        let pose: Pose = self.pose.to_iso();
        if s >= N_SONARS {
            return Vec::new();
        }
        self.fixed
            .sonars
            .rays(&pose, s)
            .map(|r| ([r.origin.x, r.origin.y], [r.dir.x, r.dir.y]))
            .collect()
    }

    /// Saves pose, reading and generator state.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            pose: self.pose,
            reading: self.reading,
            rng: self.rng.clone(),
        }
    }

    /// Restores a [`Snapshot`] (of this or an identically built world).
    pub fn restore(&mut self, snapshot: &Snapshot) {
        self.pose = snapshot.pose;
        self.reading = snapshot.reading;
        self.rng = snapshot.rng.clone();
    }
}
