//! Every core error mapped to a named Python exception, in one place.
//!
//! The exception classes live in `rrl/errors.py` (so that they can subclass both
//! `rrl.RrlError` and the built-in that fits, e.g. `ValueError`); this module looks
//! them up once and raises them.

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;
use rrl_core::Error;

/// The Python exception classes, by name in `rrl.errors`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `rrl.errors.RrlError`, the base class.
    Base,
    /// A configuration parameter outside its range (`ValueError`).
    InvalidConfig,
    /// An array of the wrong length or shape (`ValueError`).
    ShapeMismatch,
    /// A NaN or infinite input or reward (`ValueError`).
    InvalidInput,
    /// A state that breaks SPEC 1.1's invariants (`ValueError`).
    InvalidState,
    /// A computation overflowed (`ArithmeticError`).
    NumericalError,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Base => "RrlError",
            Kind::InvalidConfig => "InvalidConfig",
            Kind::ShapeMismatch => "ShapeMismatch",
            Kind::InvalidInput => "InvalidInput",
            Kind::InvalidState => "InvalidState",
            Kind::NumericalError => "NumericalError",
        }
    }
}

/// The one mapping from core errors to exception classes.
pub fn kind_of(err: &Error) -> Kind {
    match err {
        Error::InvalidParameter { .. } => Kind::InvalidConfig,
        Error::InputLength { .. } | Error::StateShape { .. } => Kind::ShapeMismatch,
        Error::NonFiniteInput { .. } | Error::NonFiniteReward => Kind::InvalidInput,
        Error::InvalidState { .. } => Kind::InvalidState,
        Error::NumericalOverflow { .. } => Kind::NumericalError,
        // `Error` is non-exhaustive: a variant added later is still an RrlError.
        _ => Kind::Base,
    }
}

/// A Python exception of class `kind` with `message`.
pub fn raise(py: Python<'_>, kind: Kind, message: String) -> PyErr {
    static MODULE: PyOnceLock<Py<PyModule>> = PyOnceLock::new();
    let class = MODULE
        .get_or_try_init(py, || py.import("rrl.errors").map(Bound::unbind))
        .and_then(|m| m.bind(py).getattr(kind.name()))
        .and_then(|c| c.cast_into::<PyType>().map_err(PyErr::from));
    match class {
        Ok(class) => PyErr::from_type(class, message),
        Err(e) => PyRuntimeError::new_err(format!(
            "{message} (and rrl.errors could not be loaded: {e})"
        )),
    }
}

/// Convert a core error, keeping its message (which names the parameter or key).
pub fn to_py(err: Error) -> PyErr {
    Python::attach(|py| raise(py, kind_of(&err), err.to_string()))
}

/// `Result<T, rrl_core::Error>` → `PyResult<T>`.
pub trait IntoPyResult<T> {
    /// Map the error through [`to_py`].
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPyResult<T> for Result<T, Error> {
    fn py(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}

/// Exposed for the tests: the exception class name each core error maps to.
#[pyfunction]
pub fn _error_kinds() -> Vec<(String, &'static str)> {
    let samples = [
        Error::InvalidParameter {
            name: "alpha",
            expected: "finite and >= 0",
        },
        Error::InputLength {
            expected: 22,
            got: 3,
        },
        Error::NonFiniteInput { index: 0 },
        Error::NonFiniteReward,
        Error::NumericalOverflow { quantity: "z" },
        Error::StateShape {
            key: "w_in",
            expected: 1,
            got: 2,
        },
        Error::InvalidState {
            key: "w_in",
            problem: "negative weight",
        },
    ];
    samples
        .iter()
        .map(|e| (e.to_string(), kind_of(e).name()))
        .collect()
}

/// Register the error helpers.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_error_kinds, m)?)
}
