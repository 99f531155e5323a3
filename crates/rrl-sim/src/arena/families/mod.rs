//! Seeded arena families: rooms drawn from distributions, so that a learner can
//! be tuned on some draws and judged on others.
//!
//! `Arena::family(name, seed)` draws one arena of family `name`. Lengths in
//! metres; every range below is drawn uniformly from the seed's stream.
//!
//! | family | what it draws |
//! | --- | --- |
//! | `furnished` | a 5-8 m × 3.5-6 m room; 1-4 cabinets (layer both, 0.35-0.6 deep, 0.6-1.8 long) against the walls; with probability 0.6 a short interior wall (0.8-2 m) from a wall; 1-2 tables (tall top 0.8-1.6 × 0.6-0.9 m, four legs r 0.015-0.03 m) with 0-4 chairs drawn up to them; 0-2 more chairs (seat 0.4-0.5 m, legs r 0.01-0.02 m); 0-3 low boxes (floor, sides 0.2-0.6 m) |
//! | `maze` | a 6-10 m × 5-8 m floor cut by interior walls into a grid of 2-4 × 2-3 rooms of 1.7-3.2 m joined by a random spanning tree and 10% more openings (loops); each opening a door of 1.3-2 m, or the whole wall removed (15%) |
//! | `hall` | an 8-12 m × 6-9 m hall with pillars (layer both), all square boxes of side 0.2-0.6 m or all circles of diameter 0.2-0.6 m: a grid (spacing 2-4 m), one or two rows along the hall, or 6-20 scattered; at least 1.2 m between pillars and from the walls |
//! | `forest` | a 5-9 m × 4-7 m floor with a forest of single legs (r 0.01-0.03 m, up to 0.8-1.6 per m², at least 0.5-0.8 m apart edge to edge, 0.3 m from the walls) and 0-4 tables or chairs (tall top on four legs) |
//! | `polygon` | a non-rectangular room: an L, T or U, or an irregular shape, of blocks 1.6-3 m on a 3 × 3 grid (walls along the union's boundary); or a star-shaped concave polygon of 7-11 corners at 2-4.5 m from its centre; 0-2 low boxes |
//!
//! Between floor-level obstacles the generators keep at least 0.6 m (1.2 m
//! between pillars, 1.3 m doors), except between the legs of one piece of
//! furniture, or of a table and the chairs at it, which the car may or may not
//! fit through; cabinets stand against a wall, in a corner or at least 0.6 m
//! from it. Boxes are axis-aligned and the drawing uses only the crate's
//! generator, `+ - * /`, `sqrt` and libm, so that the same name and seed give
//! the same arena bit for bit on every platform (`tests/families.rs` pins a
//! fingerprint of the first draws).
//!
//! The arena's starts are a fixed pose (first) and start regions over its free
//! floor. Every draw is checked before it is returned, for the paper's car
//! (`CarConfig::default()`):
//!
//! 1. `World::new` accepts it (every start holds the car);
//! 2. the fixed start pose keeps 0.15 m from every floor obstacle, and one of the
//!    six actions moves the car 0.2 m or more from it without a bumper contact;
//! 3. it has at least 8 free 0.5 m cells ([`crate::CellGrid`]) and the flood fill
//!    from the start pose's cell alone reaches every one of them, so the start
//!    regions hold no pocket the start cannot reach.
//!
//! A draw that fails is redrawn from the same seed's stream, up to [`MAX_DRAWS`]
//! times, then [`Arena::family`] fails. (Few do: 3 of the 1,500 arenas of seeds
//! 0..200 and 1000..1100 needed a second draw.) The check drives the car with
//! parry's geometry, whose last bits could differ where a platform's `sin`/`cos`
//! differ; the accepted arena could then differ only if a check's margin were
//! met to within rounding.
//!
//! ```
//! use rrl_sim::Arena;
//! let a = Arena::family("maze", 17).unwrap();
//! assert_eq!(a.name, "maze-17");
//! assert_eq!(a, Arena::family("maze", 17).unwrap());
//! assert!(Arena::family("attic", 1).unwrap_err().to_string().contains("furnished"));
//! ```

mod forest;
mod furnished;
mod furniture;
mod hall;
mod layout;
mod maze;
mod polygon;
pub(crate) mod validity;

use crate::arena::{Arena, Start};
use crate::error::SimError;
use crate::rng::{SimRng, seeded};
use layout::Draft;

/// Names accepted by [`Arena::family`], in the order of the module docs.
pub const FAMILIES: &[&str] = &["furnished", "maze", "hall", "forest", "polygon"];

/// Draws of one seed before [`Arena::family`] gives up.
pub const MAX_DRAWS: usize = 32;

/// The generator of a family: a draft arena from the seed's stream.
type Generator = fn(&mut SimRng) -> Draft;

fn generator(name: &str) -> Option<Generator> {
    Some(match name {
        "furnished" => furnished::draw,
        "maze" => maze::draw,
        "hall" => hall::draw,
        "forest" => forest::draw,
        "polygon" => polygon::draw,
        _ => return None,
    })
}

impl Arena {
    /// Arena `seed` of family `name` (one of [`FAMILIES`]), named `{name}-{seed}`.
    /// The same name and seed give the identical arena. Fails for an unknown name
    /// (listing the known ones), or when no draw of [`MAX_DRAWS`] passes
    /// the validity rule.
    pub fn family(name: &str, seed: u64) -> Result<Self, SimError> {
        let generate = generator(name).ok_or_else(|| SimError::UnknownName {
            kind: "arena family",
            name: name.to_owned(),
            known: FAMILIES.join(", "),
        })?;
        let mut rng = seeded(seed);
        let mut why = "";
        for _ in 0..MAX_DRAWS {
            match finish(generate(&mut rng), name, seed, &mut rng) {
                Ok(arena) => return Ok(arena),
                Err(reason) => why = reason,
            }
        }
        Err(SimError::arena(
            "family",
            format!("`{name}` seed {seed}: no valid arena in {MAX_DRAWS} draws (last: {why})"),
        ))
    }
}

/// Chooses the fixed start pose of `draft`, builds the arena and checks it.
fn finish(draft: Draft, name: &str, seed: u64, rng: &mut SimRng) -> Result<Arena, &'static str> {
    let label = format!("{name}-{seed}");
    let bare = Arena::from_parts(&label, draft.obstacles.clone(), draft.regions.clone())
        .map_err(|_| "the parts do not make an arena")?;
    let pose = validity::choose_start(rng, &bare).ok_or("no clear start pose")?;
    let mut starts = vec![Start::Pose(pose)];
    starts.extend(draft.regions);
    let mut arena = Arena::from_parts(&label, draft.obstacles, starts)
        .map_err(|_| "the start pose is not in the arena")?;
    arena.description = format!("{name} family, seed {seed}: {}", draft.summary);
    validity::check(&arena)?;
    Ok(arena)
}
