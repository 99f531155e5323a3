//! `rrl.World`: one car in an arena, stepped one action at a time (its `Reading`,
//! `StepOutcome` and `Snapshot` are in `reading`, as rrl-sim's are).

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rrl_sim::{Coding, N_SONARS, Pose2, World};

use crate::error::{IntoPyResult, Kind, raise};
use crate::sim::arena::{self, PyArena};
use crate::sim::car_config;
use crate::sim::coding::{PyCoding, encode_into};
use crate::sim::reading::pose_tuple;
pub use crate::sim::reading::{N_RAW, PyReading, PySnapshot, PyStepOutcome, raw_into};

/// An action from Python: an integer in `0..6`, else `InvalidAction`.
pub fn action_of(py: Python<'_>, action: &Bound<'_, PyAny>) -> PyResult<usize> {
    let a: i64 = action.extract().map_err(|_| {
        let msg = format!(
            "action must be an integer in 0..6, got {}",
            action
                .get_type()
                .name()
                .map_or_else(|_| "?".into(), |n| n.to_string())
        );
        raise(py, Kind::InvalidAction, msg)
    })?;
    match usize::try_from(a) {
        Ok(a) if a < rrl_sim::N_ACTIONS => Ok(a),
        _ => {
            let msg = format!("invalid action {a}: actions are 0 LF, 1 SF, 2 RF, 3 LR, 4 SR, 5 RR");
            Err(raise(py, Kind::InvalidAction, msg))
        }
    }
}

/// `World(arena="room", seed=0, **config)`: one car on an arena (an `Arena`, a
/// shipped name or a file path), with the sensor coding. `config` takes the flat
/// car/sensor keywords of `car_config_names()` (`speed`, `sonar_noise`, `d_max`,
/// `units_per_sonar`, `sonars={...}`, ...). Same arena, config and seed give the
/// same trajectory bit for bit.
#[pyclass(module = "rrl._rrl", name = "World")]
pub struct PyWorld {
    pub(crate) inner: World,
    pub(crate) coding: Coding,
    seed: u64,
}

impl PyWorld {
    /// Wraps a world and its coding.
    pub fn from_parts(inner: World, coding: Coding) -> Self {
        Self {
            inner,
            coding,
            seed: 0,
        }
    }

    /// Builds the world and coding from the constructor's arguments.
    pub fn build(
        py: Python<'_>,
        arena: &Bound<'_, PyAny>,
        config: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<(rrl_sim::Arena, rrl_sim::CarConfig, Coding)> {
        let (car, coding) = car_config::from_kwargs(py, config)?;
        let arena = arena::resolve(arena)?;
        Ok((arena, car, coding))
    }
}

#[pymethods]
impl PyWorld {
    #[new]
    #[pyo3(
        signature = (arena=None, seed=None, **config),
        text_signature = "(arena=None, seed=0, **config)"
    )]
    fn new(
        py: Python<'_>,
        arena: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
        config: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let seed = crate::core::config::seed(py, "seed", seed)?.unwrap_or(0);
        let room = pyo3::types::PyString::new(py, "room");
        let (arena, car, coding) = Self::build(py, arena.unwrap_or(room.as_any()), config)?;
        let inner = World::new(&arena, car, seed).py()?;
        Ok(Self {
            inner,
            coding,
            seed,
        })
    }

    /// Puts the car at a start drawn with the world's generator (re-seeded first when
    /// `seed` is given) and returns the reading there (bumpers clear).
    #[pyo3(signature = (seed=None))]
    fn reset(&mut self, py: Python<'_>, seed: Option<&Bound<'_, PyAny>>) -> PyResult<PyReading> {
        let seed = crate::core::config::seed(py, "seed", seed)?;
        if let Some(s) = seed {
            self.seed = s;
        }
        Ok(PyReading {
            inner: self.inner.reset(seed),
        })
    }

    /// Holds `action` (`0 LF, 1 SF, 2 RF, 3 LR, 4 SR, 5 RR`) for one control step.
    /// Raises `InvalidAction` for anything else; the world then does not move.
    fn step(&mut self, py: Python<'_>, action: &Bound<'_, PyAny>) -> PyResult<PyStepOutcome> {
        let a = action_of(py, action)?;
        Ok(PyStepOutcome {
            inner: self.inner.step(a).py()?,
        })
    }

    /// The car's pose `(x, y, heading)` (m, m, rad in (-pi, pi]).
    #[getter]
    fn pose(&self) -> (f32, f32, f32) {
        pose_tuple(self.inner.pose())
    }

    /// Moves the car (bumpers cleared, sonars re-read) and returns the new reading;
    /// raises `BlockedPose` if the car would overlap a floor obstacle.
    fn set_pose(&mut self, x: f32, y: f32, heading: f32) -> PyResult<PyReading> {
        Ok(PyReading {
            inner: self.inner.set_pose(Pose2::new(x, y, heading)).py()?,
        })
    }

    /// The last reading (of the last reset, step or set_pose).
    #[getter]
    fn reading(&self) -> PyReading {
        PyReading {
            inner: self.inner.reading(),
        }
    }

    /// Saves pose, reading and generator state.
    fn snapshot(&self) -> PySnapshot {
        PySnapshot {
            inner: self.inner.snapshot(),
        }
    }

    /// Restores a snapshot of this (or an identically built) world.
    fn restore(&mut self, snapshot: PyRef<'_, PySnapshot>) {
        self.inner.restore(&snapshot.inner);
    }

    /// The last reading coded for the network (MODEL.md §2), written into `out` when given
    /// (a contiguous float32 array of length `n_inputs`; no allocation), else a new array.
    #[pyo3(signature = (out=None))]
    fn encode<'py>(
        &self,
        py: Python<'py>,
        out: Option<Bound<'py, PyArray1<f32>>>,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        encode_into(py, &self.coding, &self.inner.reading(), out)
    }

    /// The last reading raw: `[bumper_front, bumper_rear, left, forward, right, up, rear]`
    /// (0/1, then metres), written into `out` when given (float32, length 7).
    #[pyo3(signature = (out=None))]
    fn read_raw<'py>(
        &self,
        py: Python<'py>,
        out: Option<Bound<'py, PyArray1<f32>>>,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let out = out.unwrap_or_else(|| PyArray1::zeros(py, N_RAW, false));
        {
            let mut rw = out.try_readwrite()?;
            match rw.as_slice_mut() {
                Ok(s) if s.len() == N_RAW => raw_into(&self.inner.reading(), s),
                _ => {
                    let msg = format!("out must be a contiguous float32 array of length {N_RAW}");
                    return Err(raise(py, Kind::ShapeMismatch, msg));
                }
            }
        }
        Ok(out)
    }

    /// Length of the coded input vector.
    #[getter]
    fn n_inputs(&self) -> usize {
        self.coding.n_inputs()
    }

    /// The sensor coding.
    #[getter]
    fn coding(&self) -> PyCoding {
        PyCoding { inner: self.coding }
    }

    /// The arena (a copy).
    #[getter]
    fn arena(&self) -> PyArena {
        PyArena {
            inner: self.inner.arena().clone(),
        }
    }

    /// The resolved car, sensor and coding config, as keywords (`World(**w.config)`).
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        car_config::to_dict(py, self.inner.config(), &self.coding)
    }

    /// The seed of the last seeded reset (or of construction).
    #[getter]
    fn seed(&self) -> u64 {
        self.seed
    }

    /// Signed clearance (m) of the car at a pose to the nearest floor obstacle,
    /// capped at `cap`; negative when overlapping.
    #[pyo3(signature = (x, y, heading, cap=1.0))]
    fn clearance_at(&self, x: f32, y: f32, heading: f32, cap: f32) -> f32 {
        self.inner.clearance_at(Pose2::new(x, y, heading), cap)
    }

    /// World-frame rays `((ox, oy), (dx, dy))` of sonar `s` (0..5) at the current pose.
    #[allow(clippy::type_complexity)]
    fn sonar_rays(&self, py: Python<'_>, s: usize) -> PyResult<Vec<((f32, f32), (f32, f32))>> {
        if s >= N_SONARS {
            let msg = format!("sonar index {s} out of range 0..{N_SONARS}");
            return Err(raise(py, Kind::InvalidConfig, msg));
        }
        let pair = |p: [f32; 2]| (p[0], p[1]);
        let rays = self.inner.sonar_rays(s);
        Ok(rays.into_iter().map(|(o, d)| (pair(o), pair(d))).collect())
    }

    /// An independent copy (same state and generator: it continues identically).
    fn copy(&self) -> Self {
        Self {
            inner: self.inner.clone(),
            coding: self.coding,
            seed: self.seed,
        }
    }

    fn __copy__(&self) -> Self {
        self.copy()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.copy()
    }

    fn __reduce__(&self, py: Python<'_>) -> PyResult<Bound<'_, PyTuple>> {
        Err(raise(
            py,
            Kind::Base,
            "rrl.World is not picklable; rebuild it from arena, config and seed".to_string(),
        ))
    }

    fn __repr__(&self) -> String {
        let p = self.inner.pose();
        format!(
            "World(arena={:?}, seed={}, pose=({}, {}, {}))",
            self.inner.arena().name,
            self.seed,
            p.x,
            p.y,
            p.heading
        )
    }
}

/// Register `World`, `Reading`, `StepOutcome`, `Snapshot`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyWorld>()?;
    m.add_class::<PyReading>()?;
    m.add_class::<PyStepOutcome>()?;
    m.add_class::<PySnapshot>()?;
    m.add("N_RAW", N_RAW)?;
    m.add("SONAR_NAMES", rrl_sim::SONAR_NAMES.to_vec())?;
    m.add("N_ACTIONS", rrl_sim::N_ACTIONS)
}
