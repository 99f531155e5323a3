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

mod arena;
mod arena_file;
mod builtin;
mod car;
mod cells;
pub mod closed_loop;
mod coding;
mod config;
mod crossing;
mod error;
pub mod families;
mod pose;
mod random_arena;
pub mod render;
mod rng;
mod scene;
pub mod schedule;
mod sonar;
pub mod teacher;
mod vec_world;
mod world;

pub use arena::{Arena, Layer, Obstacle, Shape, Start};
pub use cells::CellGrid;
pub use coding::Coding;
pub use config::{CarConfig, N_ACTIONS, N_SONARS, SONAR_NAMES, SonarConfig, SonarLayer};
pub use error::SimError;
pub use families::{FAMILIES, MAX_DRAWS};
pub use pose::Pose2;
pub use random_arena::RandomArenaParams;
pub use rng::SimRng;
pub use teacher::Teacher;
pub use vec_world::VecWorld;
pub use world::{Reading, Snapshot, StepOutcome, World};
