//! Python bindings of rrl (`rrl._rrl`). Files mirror the core's public modules
//! (`config`, `error`, `network`, `state`) and the simulator's (`arena`,
//! `car_config` for the sim's `config`, `coding`, `render`, `teacher`, `vec_world`,
//! `world`, `closed_loop`); no learning or physics logic lives here.

mod arena;
mod car_config;
mod closed_loop;
mod coding;
mod config;
mod error;
mod network;
mod render;
mod state;
mod teacher;
mod vec_world;
mod world;

use pyo3::prelude::*;

#[pymodule]
fn _rrl(m: &Bound<'_, PyModule>) -> PyResult<()> {
    error::register(m)?;
    config::register(m)?;
    network::register(m)?;
    car_config::register(m)?;
    arena::register(m)?;
    coding::register(m)?;
    teacher::register(m)?;
    world::register(m)?;
    vec_world::register(m)?;
    render::register(m)?;
    closed_loop::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("STATE_KEYS", state::KEYS.to_vec())?;
    m.add("ACTION_NAMES", rrl_core::actions::NAMES.to_vec())?;
    m.add(
        "ACTION_DESCRIPTIONS",
        rrl_core::actions::DESCRIPTIONS.to_vec(),
    )?;
    m.add("PARAMETER_NAMES", config::names())?;
    Ok(())
}
