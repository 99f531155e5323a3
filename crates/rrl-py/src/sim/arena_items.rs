//! An arena's obstacles and starts as Python dicts (`Arena.obstacles()`,
//! `Arena.starts()`), in the field names of rrl-sim's arena files.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rrl_sim::{Layer, Obstacle, Shape, Start};

fn layer_name(l: Layer) -> &'static str {
    match l {
        Layer::Floor => "floor",
        Layer::Tall => "tall",
        Layer::Both => "both",
    }
}

pub(crate) fn pair(p: [f32; 2]) -> (f32, f32) {
    (p[0], p[1])
}

/// The obstacles as dicts: `shape` (`segment`, `box`, `circle`), `layer`, and the
/// shape's geometry (m, rad).
pub(crate) fn obstacles<'py>(
    py: Python<'py>,
    obstacles: &[Obstacle],
) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for o in obstacles {
        let d = PyDict::new(py);
        d.set_item("layer", layer_name(o.layer))?;
        match o.shape {
            Shape::Segment { a, b } => {
                d.set_item("shape", "segment")?;
                d.set_item("a", pair(a))?;
                d.set_item("b", pair(b))?;
            }
            Shape::Box {
                center,
                half_extents,
                rotation,
            } => {
                d.set_item("shape", "box")?;
                d.set_item("center", pair(center))?;
                d.set_item("half_extents", pair(half_extents))?;
                d.set_item("rotation", rotation)?;
            }
            Shape::Circle { center, radius } => {
                d.set_item("shape", "circle")?;
                d.set_item("center", pair(center))?;
                d.set_item("radius", radius)?;
            }
        }
        out.append(d)?;
    }
    Ok(out)
}

/// The starts as dicts: `{"pose": (x, y, heading)}` or
/// `{"min": .., "max": .., "heading": (lo, hi)}` (m, rad).
pub(crate) fn starts<'py>(py: Python<'py>, starts: &[Start]) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for s in starts {
        let d = PyDict::new(py);
        match *s {
            Start::Pose(p) => d.set_item("pose", (p.x, p.y, p.heading))?,
            Start::Region {
                min,
                max,
                heading_min,
                heading_max,
            } => {
                d.set_item("min", pair(min))?;
                d.set_item("max", pair(max))?;
                d.set_item("heading", (heading_min, heading_max))?;
            }
        }
        out.append(d)?;
    }
    Ok(out)
}
