//! The rule every family's arena passes before [`Arena::family`] returns it, and
//! the choice of its fixed start pose.
//!
//! A draw is valid when, for the paper's car (`CarConfig::default()`):
//!
//! 1. `World::new` accepts it: every start pose, and a pose drawn from every
//!    start region, holds the car;
//! 2. the fixed start pose (the arena's first start) keeps [`START_CLEARANCE`]
//!    from every floor obstacle, and from it at least one of the six actions
//!    moves the car [`START_MOVE`] or more without a bumper contact;
//! 3. the arena has at least [`MIN_FREE_CELLS`] free [`CELL`]-m cells
//!    ([`crate::CellGrid`]) and every one of them is reached by the flood fill
//!    from the start pose's cell alone: the start regions, which cover the free
//!    floor, hold no pocket that the start cannot reach.

use crate::arena::{Arena, Start};
use crate::config::{CarConfig, N_ACTIONS};
use crate::rng::{SimRng, index};
use crate::world::World;
use crate::world::pose::Pose2;

use super::layout::Rect;
use super::layout::point_in;

/// Side of the cells whose connectivity is checked (m): the coverage measure's.
pub(crate) const CELL: f32 = 0.5;
/// Least clearance (m) of the car at the fixed start pose.
pub(crate) const START_CLEARANCE: f32 = 0.15;
/// Least distance (m) one action must move the car from the fixed start pose.
pub(crate) const START_MOVE: f32 = 0.2;
/// Least number of free cells (2 m² at 0.5 m).
pub(crate) const MIN_FREE_CELLS: usize = 8;
/// Candidate poses tried for the fixed start before the draw is given up.
const START_TRIES: usize = 200;

/// Checks the rule of this module; the reason of the first failure otherwise.
pub(crate) fn check(arena: &Arena) -> Result<(), &'static str> {
    let mut world =
        World::new(arena, CarConfig::default(), 0).map_err(|_| "a start does not hold the car")?;
    let Some(Start::Pose(pose)) = arena.starts.first().copied() else {
        return Err("the first start is not a pose");
    };
    if !start_ok(&mut world, pose) {
        return Err("the car cannot leave the start pose");
    }
    let grid = arena.cell_grid(CELL).map_err(|_| "grid")?;
    let free = arena.free_cell_indices(CELL).map_err(|_| "grid")?;
    if free.len() < MIN_FREE_CELLS {
        return Err("too little free floor");
    }
    let seed = grid
        .cell_of(pose.x, pose.y)
        .ok_or("start outside the grid")?;
    let reached = arena.flood(&grid, &[seed]);
    if free.iter().any(|&i| !reached[i]) {
        return Err("free floor the start cannot reach");
    }
    Ok(())
}

/// True when `pose` keeps [`START_CLEARANCE`] and some action moves the car
/// [`START_MOVE`] without contact. Leaves the world at `pose`.
fn start_ok(world: &mut World, pose: Pose2) -> bool {
    if world.clearance_at(pose, START_CLEARANCE) < START_CLEARANCE || world.set_pose(pose).is_err()
    {
        return false;
    }
    let at_start = world.snapshot();
    (0..N_ACTIONS).any(|a| {
        let moved = world
            .step(a)
            .is_ok_and(|o| !o.hit && o.distance_moved >= START_MOVE);
        world.restore(&at_start);
        moved
    })
}

/// A fixed start pose for `arena` (which holds only the start regions): a point
/// drawn in a region, heading along an axis, that passes [`start_ok`].
pub(crate) fn choose_start(rng: &mut SimRng, arena: &Arena) -> Option<Pose2> {
    let mut world = World::new(arena, CarConfig::default(), 0).ok()?;
    for _ in 0..START_TRIES {
        let Start::Region { min, max, .. } = arena.starts[index(rng, arena.starts.len())] else {
            continue;
        };
        let [x, y] = point_in(rng, &Rect { lo: min, hi: max }, [0.0, 0.0]);
        let heading = [0.0f32, 1.0, 2.0, -1.0][index(rng, 4)] * core::f32::consts::FRAC_PI_2;
        let pose = Pose2::new(x, y, heading);
        if start_ok(&mut world, pose) {
            return Some(pose);
        }
    }
    None
}
