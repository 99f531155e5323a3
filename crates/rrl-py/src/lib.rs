//! Python bindings of rrl (`rrl._rrl`). `core/` mirrors rrl-core's public modules
//! (`config`, `network`, `state`) and `sim/` rrl-sim's (`arena`, `car_config` for the
//! sim's `config`, `coding`, `render`, `teacher`, `vec_world`, `world`,
//! `closed_loop`), one file each; `error` maps the errors of both to the named
//! exceptions. No learning or physics logic lives here.

mod core;
mod error;
mod sim;

use pyo3::prelude::*;

#[pymodule]
fn _rrl(m: &Bound<'_, PyModule>) -> PyResult<()> {
    use crate::core::{config, network, state};
    use crate::sim::{arena, car_config, closed_loop, coding, render, teacher, vec_world, world};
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
        "DEMONSTRATION_REWARD",
        f64::from(rrl_core::DEMONSTRATION_REWARD),
    )?;
    m.add(
        "ACTION_DESCRIPTIONS",
        rrl_core::actions::DESCRIPTIONS.to_vec(),
    )?;
    m.add("PARAMETER_NAMES", config::names())?;
    Ok(())
}
