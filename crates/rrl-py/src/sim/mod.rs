//! Bindings of rrl-sim, one file per module they bind: `arena` (`Arena`, families)
//! with `arena_items` (its obstacles and starts as dicts),
//! `car_config` (the sim's `config`: `CarConfig` and the coding as keywords), `coding`,
//! `teacher`, `world` with `reading`, `vec_world` with `batch` (its per-world arrays),
//! `render` and `closed_loop`.

pub(crate) mod arena;
pub(crate) mod arena_items;
pub(crate) mod batch;
pub(crate) mod car_config;
pub(crate) mod closed_loop;
pub(crate) mod coding;
pub(crate) mod reading;
pub(crate) mod render;
pub(crate) mod teacher;
pub(crate) mod vec_world;
pub(crate) mod world;
