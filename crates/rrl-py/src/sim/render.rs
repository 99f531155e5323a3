//! `rrl.render`: a world drawn into an RGB image (room, car, sonar rays).

use numpy::{PyArray1, PyArray3, PyArrayMethods};
use pyo3::prelude::*;

use crate::error::{Kind, raise};
use crate::sim::vec_world::PyVecWorld;
use crate::sim::world::PyWorld;

/// Largest image side accepted (pixels).
const MAX_SIDE: usize = 8192;

/// `render(world, width=480, height=320, index=0) -> ndarray (height, width, 3) uint8`:
/// the arena (walls black, floor obstacles grey, tall ones light blue), the car (red,
/// yellow nose) and its sonar rays (green, up to their reading). `world` is a `World`,
/// or a `VecWorld` with `index` the world to draw.
#[pyfunction]
#[pyo3(signature = (world, width=480, height=320, index=0))]
pub fn render<'py>(
    py: Python<'py>,
    world: &Bound<'py, PyAny>,
    width: usize,
    height: usize,
    index: usize,
) -> PyResult<Bound<'py, PyArray3<u8>>> {
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
        let msg = format!("image size must be in 1..={MAX_SIDE}, got {width} x {height}");
        return Err(raise(py, Kind::InvalidConfig, msg));
    }
    let px = if let Ok(w) = world.cast::<PyWorld>() {
        let w = w.try_borrow()?;
        let inner = &w.inner;
        py.detach(|| rrl_sim::render::render(inner, width, height))
    } else if let Ok(v) = world.cast::<PyVecWorld>() {
        let v = v.try_borrow()?;
        let Some(w) = v.world_ref(index) else {
            let msg = format!("world index {index} out of range 0..{}", v.__len__());
            return Err(raise(py, Kind::ShapeMismatch, msg));
        };
        py.detach(|| rrl_sim::render::render(w, width, height))
    } else {
        let tname = world.get_type().name()?;
        let msg = format!("render needs an rrl.World or rrl.VecWorld, got {tname}");
        return Err(raise(py, Kind::InvalidConfig, msg));
    };
    PyArray1::from_vec(py, px).reshape([height, width, 3])
}

/// Register `render`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(render, m)?)
}
