//! `rrl.VecWorld`: N worlds stepped in one call with the GIL released (for vector envs).

use numpy::{PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rrl_sim::{Coding, N_SONARS, StepOutcome, VecWorld};

use crate::core::config;
use crate::error::{IntoPyResult, Kind, raise, sim_to_py};
use crate::sim::batch::{self, fill_rows, shape_error};
use crate::sim::teacher::{PyTeacher, r_to_f64};
use crate::sim::world::{N_RAW, PyWorld, raw_into};

/// `VecWorld(num_worlds, arena="room", seed=0, **config)`: `num_worlds` independent
/// worlds on one arena and config (the keywords of `World`); world `i` is seeded
/// with `seed + i`, so it runs exactly as `World(arena, seed + i, **config)`.
#[pyclass(module = "rrl._rrl", name = "VecWorld")]
pub struct PyVecWorld {
    inner: VecWorld,
    coding: Coding,
    /// The last outcome of each world (a reset gives a still, bump-free one).
    outcomes: Vec<StepOutcome>,
    actions: Vec<usize>,
    active: Vec<bool>,
}

fn still(w: &rrl_sim::World) -> StepOutcome {
    let reading = w.reading();
    StepOutcome {
        reading,
        pose: w.pose(),
        bumper_front: reading.bumper_front,
        bumper_rear: reading.bumper_rear,
        hit: reading.hit(),
        distance_moved: 0.0,
    }
}

/// An empty `Vec` with room for `n`, or `TooLarge` naming `num_worlds`.
fn room<T>(n: usize) -> PyResult<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| sim_to_py(rrl_sim::SimError::TooLarge { what: "num_worlds" }))?;
    Ok(v)
}

#[pymethods]
impl PyVecWorld {
    #[new]
    #[pyo3(
        signature = (num_worlds, arena=None, seed=None, **config),
        text_signature = "(num_worlds, arena=None, seed=0, **config)"
    )]
    fn new(
        py: Python<'_>,
        num_worlds: &Bound<'_, PyAny>,
        arena: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
        config: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let bad = |name: &str, v: &Bound<'_, PyAny>, what: &str| {
            let msg = format!("invalid `{name}`: {what}, got {v}");
            raise(py, Kind::InvalidConfig, msg)
        };
        let n =
            config::integer::<usize>(num_worlds).map_err(|w| bad("num_worlds", num_worlds, w))?;
        let seed = match seed {
            Some(s) => config::integer::<u64>(s).map_err(|w| bad("seed", s, w))?,
            None => 0,
        };
        let room_name = pyo3::types::PyString::new(py, "room");
        let arena = arena.unwrap_or(room_name.as_any());
        let (arena, car, coding) = PyWorld::build(py, arena, config)?;
        let (mut outcomes, mut actions, mut active) = (room(n)?, room(n)?, room(n)?);
        let inner = VecWorld::new(&arena, car, n, seed).py()?;
        outcomes.extend(inner.worlds().iter().map(still));
        actions.resize(n, 0);
        active.resize(n, true);
        Ok(Self {
            inner,
            coding,
            outcomes,
            actions,
            active,
        })
    }

    /// Number of worlds.
    pub fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// Number of worlds.
    #[getter]
    fn num_worlds(&self) -> usize {
        self.inner.len()
    }

    /// Length of a coded observation row.
    #[getter]
    fn n_inputs(&self) -> usize {
        self.coding.n_inputs()
    }

    /// Resets every world (world `i` re-seeded with `seed + i` when `seed` is given).
    #[pyo3(signature = (seed=None))]
    fn reset(&mut self, py: Python<'_>, seed: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        let seed = config::seed(py, "seed", seed)?;
        let mut readings = room(self.inner.len())?;
        readings.resize(self.inner.len(), rrl_sim::Reading::default());
        self.inner.reset(seed, &mut readings).py()?;
        self.outcomes = self.inner.worlds().iter().map(still).collect();
        Ok(())
    }

    /// Resets world `index` alone (re-seeded with `seed` when given, else continuing
    /// its own generator).
    #[pyo3(signature = (index, seed=None))]
    fn reset_world(
        &mut self,
        py: Python<'_>,
        index: &Bound<'_, PyAny>,
        seed: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let index = config::index(py, "world", index, self.inner.len())?;
        let seed = config::seed(py, "seed", seed)?;
        let w = &mut self.inner.worlds_mut()[index];
        w.reset(seed);
        self.outcomes[index] = still(w);
        Ok(())
    }

    /// Steps world `i` with `actions[i]`, only where `active[i]` (default: all), with
    /// the GIL released; first puts the worlds with `reset[i]` back at a start (as
    /// `reset_world(i)`, for a vector env's autoreset). When `teacher` and `rewards`
    /// (float64, length N) are given (both or neither), writes each active world's R
    /// into `rewards` and 0 for the others. Every argument is checked first
    /// (`ShapeMismatch`, `InvalidAction`, `InvalidConfig`): on error no world has
    /// moved or been reset.
    #[pyo3(signature = (actions, active=None, teacher=None, rewards=None, reset=None))]
    fn step(
        &mut self,
        py: Python<'_>,
        actions: &Bound<'_, PyAny>,
        active: Option<Vec<bool>>,
        teacher: Option<PyRef<'_, PyTeacher>>,
        rewards: Option<Bound<'_, PyArray1<f64>>>,
        reset: Option<Vec<bool>>,
    ) -> PyResult<()> {
        let n = self.inner.len();
        for (name, mask) in [("active", &active), ("reset", &reset)] {
            if let Some(m) = mask.as_ref().filter(|m| m.len() != n) {
                return Err(shape_error(py, name, &[n], &[m.len()]));
            }
        }
        if teacher.is_some() != rewards.is_some() {
            let msg = "`teacher` and `rewards` go together: give both or neither".to_string();
            return Err(raise(py, Kind::InvalidConfig, msg));
        }
        if let Some(r) = rewards.as_ref().filter(|r| r.len() != n) {
            return Err(shape_error(py, "rewards", &[n], r.shape()));
        }
        let mut rw = rewards.as_ref().map(|r| r.try_readwrite()).transpose()?;
        match active {
            Some(a) => self.active.copy_from_slice(&a),
            None => self.active.iter_mut().for_each(|a| *a = true),
        }
        batch::read_actions(py, actions, &self.active, &mut self.actions)?;
        // Nothing below is refused for its arguments: the worlds move from here on.
        for (i, _) in reset.iter().flatten().enumerate().filter(|(_, r)| **r) {
            let w = &mut self.inner.worlds_mut()[i];
            w.reset(None);
            self.outcomes[i] = still(w);
        }
        let (inner, acts, on, outcomes) = (
            &mut self.inner,
            &self.actions,
            &self.active,
            &mut self.outcomes,
        );
        py.detach(|| inner.step_active(acts, on, outcomes)).py()?;
        if let (Some(t), Some(rw)) = (teacher, rw.as_mut()) {
            let mut view = rw.as_array_mut();
            for (i, o) in self.outcomes.iter().enumerate() {
                view[i] = if self.active[i] {
                    r_to_f64(t.inner.reinforcement(self.actions[i], &o.reading))
                } else {
                    0.0
                };
            }
        }
        Ok(())
    }

    /// Codes every world's last reading into `out`, a float32 array of shape
    /// `(N, n_inputs)` (no allocation when it is C-contiguous; any memory order is
    /// written in its logical order).
    fn encode(&self, py: Python<'_>, out: &Bound<'_, PyAny>) -> PyResult<()> {
        let (worlds, coding) = (self.inner.worlds(), &self.coding);
        fill_rows(py, "out", out, worlds.len(), coding.n_inputs(), |i, row| {
            coding.encode(&worlds[i].reading(), row).py()
        })
    }

    /// Writes every world's raw reading (`bumper_front, bumper_rear`, five ranges in m)
    /// into `out`, a float32 array of shape `(N, 7)` (any memory order).
    fn read_raw(&self, py: Python<'_>, out: &Bound<'_, PyAny>) -> PyResult<()> {
        let worlds = self.inner.worlds();
        fill_rows(py, "out", out, worlds.len(), N_RAW, |i, row| {
            raw_into(&worlds[i].reading(), row);
            Ok(())
        })
    }

    /// The last outcome of every world as arrays: `pose` (N, 3) float32, `bumper_front`,
    /// `bumper_rear`, `hit` (N,) bool, `sonar` (N, 5) float32, `distance_moved` (N,)
    /// float64. A world just reset reports its start: no bump, distance 0.
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let o = &self.outcomes;
        let d = PyDict::new(py);
        let pose: Vec<f32> = o
            .iter()
            .flat_map(|o| [o.pose.x, o.pose.y, o.pose.heading])
            .collect();
        d.set_item("pose", PyArray1::from_vec(py, pose).reshape([o.len(), 3])?)?;
        let flag = |f: fn(&StepOutcome) -> bool| PyArray1::from_iter(py, o.iter().map(f));
        d.set_item("bumper_front", flag(|o| o.bumper_front))?;
        d.set_item("bumper_rear", flag(|o| o.bumper_rear))?;
        d.set_item("hit", flag(|o| o.hit))?;
        let sonar: Vec<f32> = o.iter().flat_map(|o| o.reading.sonar).collect();
        d.set_item(
            "sonar",
            PyArray1::from_vec(py, sonar).reshape([o.len(), N_SONARS])?,
        )?;
        let dist = o.iter().map(|o| f64::from(o.distance_moved));
        d.set_item("distance_moved", PyArray1::from_iter(py, dist))?;
        Ok(d)
    }

    /// A copy of world `index` as an `rrl.World` (for inspection or rendering).
    fn world(&self, py: Python<'_>, index: &Bound<'_, PyAny>) -> PyResult<PyWorld> {
        let index = config::index(py, "world", index, self.inner.len())?;
        let w = &self.inner.worlds()[index];
        Ok(PyWorld::from_parts(w.clone(), self.coding))
    }

    fn __repr__(&self) -> String {
        format!(
            "VecWorld(num_worlds={}, arena={:?})",
            self.inner.len(),
            self.inner.worlds()[0].arena().name
        )
    }
}

impl PyVecWorld {
    /// World `index`, if it exists.
    pub fn world_ref(&self, index: usize) -> Option<&rrl_sim::World> {
        self.inner.worlds().get(index)
    }
}

/// Register `VecWorld`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyVecWorld>()
}
