//! `rrl.Coding`: a reading into the network's input vector (MODEL.md §2).

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use rrl_sim::{Coding, Reading};

use crate::error::{IntoPyResult, Kind, raise};
use crate::sim::world::PyReading;

/// `Coding(k=4, d_max=3.0)`: bumpers, then `k` Gaussian units per sonar over
/// `[0, d_max]` (m); `n_inputs = 2 + 5 k`.
#[pyclass(module = "rrl._rrl", name = "Coding", frozen)]
#[derive(Clone, Copy)]
pub struct PyCoding {
    pub(crate) inner: Coding,
}

/// Writes `coding(reading)` into `out` (a contiguous 1-D float32 array of length
/// `n_inputs`, no allocation) or into a new array, which it returns.
pub fn encode_into<'py>(
    py: Python<'py>,
    coding: &Coding,
    reading: &Reading,
    out: Option<Bound<'py, PyArray1<f32>>>,
) -> PyResult<Bound<'py, PyArray1<f32>>> {
    let out = match out {
        Some(o) => o,
        None => PyArray1::zeros(py, coding.n_inputs(), false),
    };
    {
        let mut rw = out.try_readwrite()?;
        let Ok(slice) = rw.as_slice_mut() else {
            let msg = "out must be a contiguous 1-D float32 array".to_string();
            return Err(raise(py, Kind::ShapeMismatch, msg));
        };
        coding.encode(reading, slice).py()?;
    }
    Ok(out)
}

#[pymethods]
impl PyCoding {
    #[new]
    #[pyo3(signature = (k=4, d_max=3.0))]
    fn new(k: usize, d_max: f32) -> PyResult<Self> {
        Ok(Self {
            inner: Coding::new(k, d_max).py()?,
        })
    }

    /// Gaussian units per sonar (K).
    #[getter]
    fn k(&self) -> usize {
        self.inner.k
    }

    /// Range of the last centre (m).
    #[getter]
    fn d_max(&self) -> f32 {
        self.inner.d_max
    }

    /// Length of the input vector, `2 + 5 K`.
    #[getter]
    fn n_inputs(&self) -> usize {
        self.inner.n_inputs()
    }

    /// The coded reading, written into `out` when given (float32, length `n_inputs`).
    #[pyo3(signature = (reading, out=None))]
    fn encode<'py>(
        &self,
        py: Python<'py>,
        reading: PyRef<'py, PyReading>,
        out: Option<Bound<'py, PyArray1<f32>>>,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        encode_into(py, &self.inner, &reading.inner, out)
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyCoding>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __hash__(&self) -> u64 {
        (self.inner.k as u64) << 32 | u64::from(self.inner.d_max.to_bits())
    }

    fn __repr__(&self) -> String {
        format!("Coding(k={}, d_max={})", self.inner.k, self.inner.d_max)
    }
}

/// Register `Coding`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCoding>()
}
