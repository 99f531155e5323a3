//! `rrl-sim`: a radio-controlled car with two bumpers and five sonars in a 2-D
//! arena, on rapier2d's geometry (parry ray casts and shape casts), for the
//! reinforcement-learning controller of Fagg, Lotspeich, Hoff & Bekey.
//!
//! ```
//! use rrl_sim::{Arena, CarConfig, Coding, Teacher, World};
//! let arena = Arena::builtin("room").unwrap();
//! let mut world = World::new(&arena, CarConfig::default(), 7).unwrap();
//! let coding = Coding::default();
//! let teacher = Teacher::policy3b();
//! let mut inputs = vec![0.0f32; coding.n_inputs()];
//! let outcome = world.step(1).unwrap(); // straight forward for one second
//! coding.encode(&outcome.reading, &mut inputs).unwrap();
//! let r = teacher.reinforcement(1, &outcome.reading);
//! assert!(r == 0.8 || r == -1.0);
//! ```

//! The crate is in three rooms: `arena` (the TOML format, the shipped and generated
//! arenas, the seeded families, the free-cell grid), `world` (the scene, the car's
//! motion, the sonars, [`World`] and [`VecWorld`], rendering) and `control` (the
//! coding, the teachers, schedules and the closed loop); `config` holds the car's
//! parameters. The public paths below are re-exports and do not follow the rooms.

mod arena;
mod config;
mod control;
mod error;
mod rng;
mod world;

pub use arena::cells::CellGrid;
pub use arena::families;
pub use arena::random::RandomArenaParams;
pub use arena::{Arena, Layer, Obstacle, Shape, Start};
pub use config::{CarConfig, N_ACTIONS, N_SONARS, SONAR_NAMES, SonarConfig, SonarLayer};
pub use control::coding::Coding;
pub use control::demonstrator::Demonstrator;
pub use control::teacher::Teacher;
pub use control::{closed_loop, demonstrator, schedule, teacher};
pub use error::SimError;
pub use families::{FAMILIES, MAX_DRAWS};
pub use rng::SimRng;
pub use world::pose::Pose2;
pub use world::render;
pub use world::vec_world::VecWorld;
pub use world::{Reading, Snapshot, StepOutcome, World};
