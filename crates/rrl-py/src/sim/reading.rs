//! `rrl.Reading`, `rrl.StepOutcome` and `rrl.Snapshot`: what a world reports
//! (rrl-sim's `world::reading`), and the raw observation layout.

use numpy::PyArray1;
use pyo3::prelude::*;
use rrl_sim::{N_SONARS, Pose2, Reading, Snapshot, StepOutcome};

/// Length of a raw observation: `bumper_front, bumper_rear`, then the five sonar ranges (m).
pub const N_RAW: usize = 2 + N_SONARS;

/// Writes a reading's raw values (bumpers 0/1, sonar ranges in m) into `out[..N_RAW]`.
pub fn raw_into(r: &Reading, out: &mut [f32]) {
    out[0] = f32::from(u8::from(r.bumper_front));
    out[1] = f32::from(u8::from(r.bumper_rear));
    out[2..N_RAW].copy_from_slice(&r.sonar);
}

/// What the car senses: bumpers (touched during the last step) and sonar ranges (m).
#[pyclass(module = "rrl._rrl", name = "Reading", frozen)]
#[derive(Clone, Copy)]
pub struct PyReading {
    pub(crate) inner: Reading,
}

#[pymethods]
impl PyReading {
    #[new]
    #[pyo3(signature = (bumper_front=false, bumper_rear=false, sonar=[3.0; N_SONARS]))]
    fn new(bumper_front: bool, bumper_rear: bool, sonar: [f32; N_SONARS]) -> Self {
        Self {
            inner: Reading {
                bumper_front,
                bumper_rear,
                sonar,
            },
        }
    }

    /// The front half of the car touched an obstacle.
    #[getter]
    fn bumper_front(&self) -> bool {
        self.inner.bumper_front
    }

    /// The rear half of the car touched an obstacle.
    #[getter]
    fn bumper_rear(&self) -> bool {
        self.inner.bumper_rear
    }

    /// Ranges (m) of the left, forward, right, up and rear sonars.
    #[getter]
    fn sonar(&self) -> (f32, f32, f32, f32, f32) {
        let [l, f, r, u, b] = self.inner.sonar;
        (l, f, r, u, b)
    }

    /// Either bumper touched (MODEL.md §4's "hit").
    #[getter]
    fn hit(&self) -> bool {
        self.inner.hit()
    }

    /// `[bumper_front, bumper_rear, left, forward, right, up, rear]` as float32.
    fn raw<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        let mut v = [0.0; N_RAW];
        raw_into(&self.inner, &mut v);
        PyArray1::from_slice(py, &v)
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyReading>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __hash__(&self) -> u64 {
        let mut h = u64::from(self.inner.bumper_front) | u64::from(self.inner.bumper_rear) << 1;
        for d in self.inner.sonar {
            h = h.rotate_left(13) ^ u64::from(d.to_bits());
        }
        h
    }

    fn __repr__(&self) -> String {
        let r = &self.inner;
        format!(
            "Reading(bumper_front={}, bumper_rear={}, sonar={:?})",
            py_bool(r.bumper_front),
            py_bool(r.bumper_rear),
            r.sonar
        )
    }
}

fn py_bool(b: bool) -> &'static str {
    if b { "True" } else { "False" }
}

/// Everything one control step reports.
#[pyclass(module = "rrl._rrl", name = "StepOutcome", frozen)]
pub struct PyStepOutcome {
    pub(crate) inner: StepOutcome,
}

#[pymethods]
impl PyStepOutcome {
    /// The reading after the step.
    #[getter]
    fn reading(&self) -> PyReading {
        PyReading {
            inner: self.inner.reading,
        }
    }

    /// The car's pose after the step: `(x, y, heading)` (m, m, rad).
    #[getter]
    fn pose(&self) -> (f32, f32, f32) {
        pose_tuple(self.inner.pose)
    }

    /// The front bumper touched during the step.
    #[getter]
    fn bumper_front(&self) -> bool {
        self.inner.bumper_front
    }

    /// The rear bumper touched during the step.
    #[getter]
    fn bumper_rear(&self) -> bool {
        self.inner.bumper_rear
    }

    /// Either bumper touched during the step.
    #[getter]
    fn hit(&self) -> bool {
        self.inner.hit
    }

    /// Path length of the body centre during the step (m).
    #[getter]
    fn distance_moved(&self) -> f32 {
        self.inner.distance_moved
    }

    fn __repr__(&self) -> String {
        let (x, y, h) = pose_tuple(self.inner.pose);
        format!(
            "StepOutcome(pose=({x}, {y}, {h}), hit={}, distance_moved={})",
            py_bool(self.inner.hit),
            self.inner.distance_moved
        )
    }
}

pub(crate) fn pose_tuple(p: Pose2) -> (f32, f32, f32) {
    (p.x, p.y, p.heading)
}

/// A saved world state (pose, last reading, generator) for `World.restore`.
#[pyclass(module = "rrl._rrl", name = "Snapshot", frozen)]
pub struct PySnapshot {
    pub(crate) inner: Snapshot,
}

#[pymethods]
impl PySnapshot {
    /// The saved pose `(x, y, heading)`.
    #[getter]
    fn pose(&self) -> (f32, f32, f32) {
        pose_tuple(self.inner.pose)
    }

    /// The saved reading.
    #[getter]
    fn reading(&self) -> PyReading {
        PyReading {
            inner: self.inner.reading,
        }
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PySnapshot>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __hash__(&self) -> u64 {
        u64::from(self.inner.pose.x.to_bits()) << 32 | u64::from(self.inner.pose.y.to_bits())
    }
}
