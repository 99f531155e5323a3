//! `rrl.Arena`: an obstacle layout and its start poses (shipped, from a file, or random).

use std::path::PathBuf;

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyList;
use rrl_sim::{Arena, RandomArenaParams};

use crate::error::{IntoPyResult, Kind, raise, sim_to_py_in};
use crate::sim::arena_items::{self, pair};

/// An arena: `Arena.builtin("lab")`, `Arena.from_file(path)`, `Arena.from_toml(text)`,
/// `Arena.random(seed)`, `Arena.family("maze", seed)` or `Arena.load(name_or_path)`.
/// Immutable.
#[pyclass(module = "rrl._rrl", name = "Arena", frozen)]
#[derive(Clone)]
pub struct PyArena {
    pub(crate) inner: Arena,
}

fn from_file(path: PathBuf) -> PyResult<Arena> {
    Arena::from_path(&path).map_err(|e| sim_to_py_in(&format!("{}", path.display()), e))
}

/// An arena from an `Arena`, a shipped arena's name, or a file path.
pub fn resolve(spec: &Bound<'_, PyAny>) -> PyResult<Arena> {
    if let Ok(a) = spec.cast::<PyArena>() {
        return Ok(a.get().inner.clone());
    }
    if let Ok(name) = spec.extract::<String>()
        && Arena::builtin_names().contains(&name.as_str())
    {
        return Arena::builtin(&name).py();
    }
    let Ok(path) = spec.extract::<PathBuf>() else {
        let tname = spec.get_type().name()?;
        let msg = format!("arena must be an rrl.Arena, a shipped name or a path, got {tname}");
        return Err(raise(spec.py(), Kind::InvalidArena, msg));
    };
    if !path.exists() {
        let msg = format!(
            "no shipped arena named `{}` (known: {}) and no such file",
            path.display(),
            Arena::builtin_names().join(", ")
        );
        return Err(raise(spec.py(), Kind::InvalidArena, msg));
    }
    from_file(path)
}

#[pymethods]
impl PyArena {
    /// A shipped arena by name (see `Arena.names()`).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        Ok(Self {
            inner: Arena::builtin(name).py()?,
        })
    }

    /// Reads and validates an arena file (TOML, format in rrl-sim's `arena` module).
    /// Errors name the file and carry the parser's line and column or the bad field.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        Ok(Self {
            inner: from_file(path)?,
        })
    }

    /// Parses and validates an arena from TOML text.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        Ok(Self {
            inner: Arena::from_toml_str(text).py()?,
        })
    }

    /// A shipped arena's name, or else a file path.
    #[staticmethod]
    fn load(spec: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self {
            inner: resolve(spec)?,
        })
    }

    /// A random walled room with boxes and legs, from `seed`. Keywords: `width`,
    /// `height` (m), `n_boxes`, `n_legs`, `box_size` and `leg_radius` (min, max in m),
    /// `tall_fraction`, `clear_radius` (m).
    #[staticmethod]
    #[pyo3(signature = (seed, *, width=None, height=None, n_boxes=None, n_legs=None,
        box_size=None, leg_radius=None, tall_fraction=None, clear_radius=None))]
    #[allow(clippy::too_many_arguments)]
    fn random(
        seed: u64,
        width: Option<f32>,
        height: Option<f32>,
        n_boxes: Option<usize>,
        n_legs: Option<usize>,
        box_size: Option<[f32; 2]>,
        leg_radius: Option<[f32; 2]>,
        tall_fraction: Option<f32>,
        clear_radius: Option<f32>,
    ) -> PyResult<Self> {
        let d = RandomArenaParams::default();
        let params = RandomArenaParams {
            width: width.unwrap_or(d.width),
            height: height.unwrap_or(d.height),
            n_boxes: n_boxes.unwrap_or(d.n_boxes),
            n_legs: n_legs.unwrap_or(d.n_legs),
            box_size: box_size.unwrap_or(d.box_size),
            leg_radius: leg_radius.unwrap_or(d.leg_radius),
            tall_fraction: tall_fraction.unwrap_or(d.tall_fraction),
            clear_radius: clear_radius.unwrap_or(d.clear_radius),
        };
        Ok(Self {
            inner: Arena::random(seed, &params).py()?,
        })
    }

    /// Arena `seed` of family `name` (`Arena.families()`), named `{name}-{seed}`: a
    /// room drawn from the family's distribution and checked (reachable free floor,
    /// a start that holds the car and lets it move). Same name and seed, same arena.
    #[staticmethod]
    fn family(name: &str, seed: u64) -> PyResult<Self> {
        Ok(Self {
            inner: Arena::family(name, seed).py()?,
        })
    }

    /// Names of the seeded arena families.
    #[staticmethod]
    fn families() -> Vec<&'static str> {
        rrl_sim::FAMILIES.to_vec()
    }

    /// Names of the shipped arenas.
    #[staticmethod]
    fn names() -> Vec<&'static str> {
        Arena::builtin_names()
    }

    /// The TOML source of a shipped arena (to copy and edit).
    #[staticmethod]
    fn builtin_source(py: Python<'_>, name: &str) -> PyResult<&'static str> {
        Arena::builtin_source(name).ok_or_else(|| {
            let msg = format!(
                "unknown arena `{name}` (known: {})",
                Arena::builtin_names().join(", ")
            );
            raise(py, Kind::InvalidArena, msg)
        })
    }

    /// The arena's name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// Free-text description.
    #[getter]
    fn description(&self) -> &str {
        &self.inner.description
    }

    /// Axis-aligned bounds `((x_min, y_min), (x_max, y_max))` of all obstacles (m).
    #[getter]
    fn bounds(&self) -> ((f32, f32), (f32, f32)) {
        let (lo, hi) = self.inner.bounds;
        (pair(lo), pair(hi))
    }

    /// Number of obstacles (a polyline wall counts one per segment).
    #[getter]
    fn n_obstacles(&self) -> usize {
        self.inner.obstacles.len()
    }

    /// Number of starts (poses and regions).
    #[getter]
    fn n_starts(&self) -> usize {
        self.inner.starts.len()
    }

    /// The obstacles as dicts: `shape` (`segment`, `box`, `circle`), `layer`, and the
    /// shape's geometry (m, rad).
    fn obstacles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        arena_items::obstacles(py, &self.inner.obstacles)
    }

    /// The starts as dicts: `{"pose": (x, y, heading)}` or
    /// `{"min": .., "max": .., "heading": (lo, hi)}` (m, rad).
    fn starts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        arena_items::starts(py, &self.inner.starts)
    }

    /// True when the point (m) lies inside a floor-level obstacle.
    fn point_blocked(&self, x: f32, y: f32) -> bool {
        self.inner.point_blocked([x, y])
    }

    /// Centres (m) of the arena's free `cell`-m grid cells, as a float32 array of
    /// shape (n, 2), in cell-index order: cells whose centre is in no floor-level
    /// obstacle, reached by a 4-neighbour flood fill from the starts that crosses no
    /// floor obstacle (rrl-sim's `CellGrid`). All 96 for `room` at 0.5 m.
    #[pyo3(signature = (cell=0.5))]
    fn free_cells<'py>(&self, py: Python<'py>, cell: f32) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let centres = self.inner.free_cells(cell).py()?;
        let n = centres.len();
        PyArray1::from_vec(py, centres.into_flattened()).reshape([n, 2])
    }

    /// Indices (ascending, int64) of the free cells, as `cell_of` numbers them.
    #[pyo3(signature = (cell=0.5))]
    fn free_cell_indices<'py>(
        &self,
        py: Python<'py>,
        cell: f32,
    ) -> PyResult<Bound<'py, PyArray1<i64>>> {
        let free = self.inner.free_cell_indices(cell).py()?;
        Ok(PyArray1::from_iter(py, free.into_iter().map(|i| i as i64)))
    }

    /// The `cell`-m grid: `((x0, y0), (nx, ny))`, its origin (the bounds minimum,
    /// m) and shape; cell `(ix, iy)` covers `[x0 + ix cell, x0 + (ix + 1) cell)` and has
    /// index `iy * nx + ix`.
    #[pyo3(signature = (cell=0.5))]
    fn cell_grid(&self, cell: f32) -> PyResult<((f32, f32), (usize, usize))> {
        let g = self.inner.cell_grid(cell).py()?;
        Ok((pair(g.origin), (g.nx, g.ny)))
    }

    /// Index of the `cell`-m grid cell holding (x, y) m, or None outside the grid.
    #[pyo3(signature = (x, y, cell=0.5))]
    fn cell_of(&self, x: f32, y: f32, cell: f32) -> PyResult<Option<usize>> {
        Ok(self.inner.cell_grid(cell).py()?.cell_of(x, y))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyArena>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.inner.name.hash(&mut h);
        self.inner.obstacles.len().hash(&mut h);
        h.finish()
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "Arena(name={:?}, obstacles={}, starts={})",
            self.inner.name,
            self.inner.obstacles.len(),
            self.inner.starts.len()
        )
    }
}

/// Register `Arena`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyArena>()
}
