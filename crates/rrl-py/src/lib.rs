//! Python bindings of rrl (`rrl._rrl`). Files mirror the core's public modules
//! (`config`, `error`, `network`, `state`); no learning logic lives here.

mod config;
mod error;
mod network;
mod state;

use pyo3::prelude::*;

#[pymodule]
fn _rrl(m: &Bound<'_, PyModule>) -> PyResult<()> {
    error::register(m)?;
    config::register(m)?;
    network::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("STATE_KEYS", state::KEYS.to_vec())?;
    m.add("PARAMETER_NAMES", config::names())?;
    Ok(())
}
