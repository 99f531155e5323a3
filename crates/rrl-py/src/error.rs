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
use rrl_sim::SimError;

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
    /// A state that breaks MODEL.md §1.1's invariants (`ValueError`).
    InvalidState,
    /// A computation overflowed (`ArithmeticError`).
    NumericalError,
    /// An arena file or name that cannot be loaded (`ValueError`).
    InvalidArena,
    /// An action index outside `0..6` (`ValueError`).
    InvalidAction,
    /// A car pose that overlaps an obstacle or is not finite (`ValueError`).
    BlockedPose,
    /// Reading a file failed (`OSError`).
    FileError,
    /// The file does not exist (`FileError`, `FileNotFoundError`).
    MissingFile,
    /// A checkpoint that is truncated, corrupted or of another version (`ValueError`).
    Checkpoint,
    /// Sizes that need more memory than can be had (`InvalidConfig`, `MemoryError`).
    TooLarge,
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
            Kind::InvalidArena => "InvalidArena",
            Kind::InvalidAction => "InvalidAction",
            Kind::BlockedPose => "BlockedPose",
            Kind::FileError => "FileError",
            Kind::MissingFile => "MissingFile",
            Kind::Checkpoint => "CheckpointError",
            Kind::TooLarge => "TooLarge",
        }
    }
}

/// The one mapping from core errors to exception classes.
pub fn kind_of(err: &Error) -> Kind {
    match err {
        Error::InvalidParameter { .. } => Kind::InvalidConfig,
        Error::InputLength { .. } | Error::StateShape { .. } => Kind::ShapeMismatch,
        Error::NonFiniteInput { .. }
        | Error::NonFiniteReward
        | Error::InvalidReading { .. }
        | Error::InputTooLarge { .. }
        | Error::RewardTooLarge => Kind::InvalidInput,
        Error::ActionOutOfRange { .. } => Kind::InvalidAction,
        Error::TooLarge { .. } => Kind::TooLarge,
        Error::InvalidState { .. } => Kind::InvalidState,
        Error::NumericalOverflow { .. } => Kind::NumericalError,
        Error::Checkpoint { .. } => Kind::Checkpoint,
        // `Error` is non-exhaustive: a variant added later is still an RrlError.
        _ => Kind::Base,
    }
}

/// The one mapping from simulator errors to exception classes.
pub fn sim_kind_of(err: &SimError) -> Kind {
    match err {
        SimError::InvalidConfig { .. } => Kind::InvalidConfig,
        SimError::InvalidAction(_) => Kind::InvalidAction,
        SimError::ArenaSyntax(_) | SimError::InvalidArena { .. } => Kind::InvalidArena,
        SimError::UnknownName {
            kind: "arena" | "arena family",
            ..
        } => Kind::InvalidArena,
        SimError::UnknownName { .. } => Kind::InvalidConfig,
        SimError::BlockedPose { .. } => Kind::BlockedPose,
        SimError::BufferSize { .. } => Kind::ShapeMismatch,
        SimError::Io(e) => io_kind(e),
        SimError::TeacherSyntax(_) => Kind::InvalidConfig,
        SimError::InvalidReading { .. } => Kind::InvalidInput,
        SimError::TooLarge { .. } => Kind::TooLarge,
        // `SimError` is non-exhaustive: a variant added later is still an RrlError.
        _ => Kind::Base,
    }
}

/// `MissingFile` for a file that does not exist, `FileError` for any other failed read.
pub(crate) fn io_kind(err: &std::io::Error) -> Kind {
    match err.kind() {
        std::io::ErrorKind::NotFound => Kind::MissingFile,
        _ => Kind::FileError,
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

/// Convert a simulator error, keeping its message (which names the field, or
/// carries the TOML parser's line and column).
pub fn sim_to_py(err: SimError) -> PyErr {
    Python::attach(|py| raise(py, sim_kind_of(&err), err.to_string()))
}

/// As [`sim_to_py`], the message prefixed with `context` (e.g. the file path).
pub fn sim_to_py_in(context: &str, err: SimError) -> PyErr {
    Python::attach(|py| raise(py, sim_kind_of(&err), format!("{context}: {err}")))
}

/// A checkpoint that could not be read (`FileError`) or was refused (the core error's
/// class), the message prefixed with the path.
pub fn load_to_py(path: &std::path::Path, err: rrl_core::checkpoint::LoadError) -> PyErr {
    use rrl_core::checkpoint::LoadError;
    let at = path.display();
    Python::attach(|py| match err {
        LoadError::Io(e) => raise(py, io_kind(&e), format!("cannot read checkpoint {at}: {e}")),
        LoadError::Invalid(e) => raise(py, kind_of(&e), format!("{at}: {e}")),
    })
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

impl<T> IntoPyResult<T> for Result<T, SimError> {
    fn py(self) -> PyResult<T> {
        self.map_err(sim_to_py)
    }
}

/// Exposed for the tests: the exception class name each simulator error maps to.
#[pyfunction]
pub fn _sim_error_kinds() -> Vec<(String, &'static str)> {
    let samples = [
        rrl_sim::CarConfig {
            speed: -1.0,
            ..rrl_sim::CarConfig::default()
        }
        .validate()
        .unwrap_err(),
        SimError::InvalidAction(6),
        rrl_sim::Arena::from_toml_str("walls = 3").unwrap_err(),
        rrl_sim::Arena::from_toml_str("").unwrap_err(),
        rrl_sim::Arena::builtin("nowhere").unwrap_err(),
        rrl_sim::Arena::family("attic", 0).unwrap_err(),
        rrl_sim::Teacher::builtin("policy9").unwrap_err(),
        SimError::BlockedPose {
            x: 0.0,
            y: 0.0,
            heading: 0.0,
            reason: "the car overlaps an obstacle",
        },
        SimError::BufferSize {
            name: "out",
            expected: 22,
            got: 3,
        },
        SimError::Io(std::io::Error::from(std::io::ErrorKind::NotFound)),
        SimError::Io(std::io::Error::from(std::io::ErrorKind::PermissionDenied)),
        rrl_sim::Teacher::from_toml_str("[[rules]").unwrap_err(),
        SimError::InvalidReading { sonar: 2 },
        SimError::TooLarge { what: "num_worlds" },
    ];
    samples
        .iter()
        .map(|e| (e.to_string(), sim_kind_of(e).name()))
        .collect()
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
        Error::InvalidReading { sonar: 1 },
        Error::InputTooLarge { index: 3 },
        Error::RewardTooLarge,
        Error::TooLarge { what: "log" },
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
        Error::Checkpoint {
            problem: "truncated payload",
        },
    ];
    samples
        .iter()
        .map(|e| (e.to_string(), kind_of(e).name()))
        .collect()
}

/// Register the error helpers.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_error_kinds, m)?)?;
    m.add_function(wrap_pyfunction!(_sim_error_kinds, m)?)
}
