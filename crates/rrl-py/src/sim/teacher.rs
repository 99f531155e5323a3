//! `rrl.Teacher`: the reinforcement policy of MODEL.md §4 (an ordered list of rules).

use std::path::PathBuf;

use pyo3::prelude::*;
use rrl_sim::{SimError, Teacher};

use crate::error::{IntoPyResult, Kind, raise, sim_to_py, sim_to_py_in};
use crate::sim::world::PyReading;

/// A teacher: `Teacher("3b")` (a shipped policy: `policy1`, `policy2`, `policy3a`,
/// `policy3b`, `exploration`, also `1`, `2`, `3A`, `3B`), `Teacher.from_toml(text)`,
/// `Teacher.from_file(path)` or `Teacher.from_rules([...])`. Immutable.
#[pyclass(module = "rrl._rrl", name = "Teacher", frozen)]
#[derive(Clone)]
pub struct PyTeacher {
    pub(crate) inner: Teacher,
}

fn from_json(text: &str) -> Result<Teacher, SimError> {
    let t: Teacher = serde_json::from_str(text).map_err(|e| SimError::InvalidConfig {
        field: "teacher".to_string(),
        reason: e.to_string(),
    })?;
    t.validate()?;
    Ok(t)
}

/// R as a Python float: the shortest decimal that reads back as the same f32
/// (`0.8`, not `0.800000011920929`), so that rewards print as MODEL.md §4's table.
pub fn r_to_f64(r: f32) -> f64 {
    format!("{r}").parse().unwrap_or(f64::from(r))
}

/// A teacher from a `Teacher`, a shipped policy's name, a TOML text with `[[rules]]`,
/// or a path to such a file.
pub fn resolve(spec: &Bound<'_, PyAny>) -> PyResult<Teacher> {
    if let Ok(t) = spec.cast::<PyTeacher>() {
        return Ok(t.get().inner.clone());
    }
    if let Ok(s) = spec.extract::<String>() {
        if s.contains("[[rules]]") {
            return Teacher::from_toml_str(&s).py();
        }
        if Teacher::builtin(&s).is_ok() || !std::path::Path::new(&s).exists() {
            return Teacher::builtin(&s).py();
        }
    }
    let Ok(path) = spec.extract::<PathBuf>() else {
        let tname = spec.get_type().name()?;
        let msg = format!(
            "teacher must be an rrl.Teacher, a policy name, TOML rules or a path, got {tname}"
        );
        return Err(raise(spec.py(), Kind::InvalidConfig, msg));
    };
    read_file(path)
}

fn read_file(path: PathBuf) -> PyResult<Teacher> {
    let ctx = format!("{}", path.display());
    let text = std::fs::read_to_string(&path).map_err(|e| sim_to_py_in(&ctx, SimError::Io(e)))?;
    Teacher::from_toml_str(&text).map_err(|e| sim_to_py_in(&ctx, e))
}

#[pymethods]
impl PyTeacher {
    /// A shipped policy by name (case-insensitive; `policy` prefix optional).
    #[new]
    #[pyo3(signature = (name="policy3b"))]
    fn new(name: &str) -> PyResult<Self> {
        Ok(Self {
            inner: Teacher::builtin(name).py()?,
        })
    }

    /// Resolves a name, TOML rules text, a path, or a `Teacher`.
    #[staticmethod]
    fn load(spec: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self {
            inner: resolve(spec)?,
        })
    }

    /// Parses and validates `[[rules]]` from TOML text.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        Ok(Self {
            inner: Teacher::from_toml_str(text).py()?,
        })
    }

    /// Reads a TOML file of `[[rules]]`.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        Ok(Self {
            inner: read_file(path)?,
        })
    }

    /// Rules as Python data, e.g. `[{"when": {"hit": "any"}, "r": -1.0},
    /// {"when": "otherwise", "r": 0.8}]`.
    #[staticmethod]
    fn from_rules(py: Python<'_>, rules: &Bound<'_, PyAny>) -> PyResult<Self> {
        let d = pyo3::types::PyDict::new(py);
        d.set_item("rules", rules)?;
        let text: String = py.import("json")?.call_method1("dumps", (d,))?.extract()?;
        Ok(Self {
            inner: from_json(&text).py()?,
        })
    }

    /// The rules as Python data (the input of `from_rules`).
    fn rules<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(&self.inner.rules)
            .map_err(|e| raise(py, Kind::Base, format!("cannot serialise the rules: {e}")))?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// Names of the shipped policies.
    #[staticmethod]
    fn names() -> Vec<&'static str> {
        Teacher::builtin_names().to_vec()
    }

    /// R for `action` given the reading after it: the first matching rule's `r`, else 0
    /// (as the shortest decimal of the f32, e.g. `0.8`).
    fn reinforcement(&self, action: usize, reading: PyRef<'_, PyReading>) -> PyResult<f64> {
        if action >= rrl_sim::N_ACTIONS {
            return Err(sim_to_py(SimError::InvalidAction(action)));
        }
        Ok(r_to_f64(self.inner.reinforcement(action, &reading.inner)))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyTeacher>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __hash__(&self) -> u64 {
        self.inner.rules.len() as u64
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }

    fn __repr__(&self) -> String {
        match Teacher::builtin_names()
            .iter()
            .find(|n| Teacher::builtin(n).is_ok_and(|t| t == self.inner))
        {
            Some(n) => format!("Teacher({n:?})"),
            None => format!("Teacher(<{} rules>)", self.inner.rules.len()),
        }
    }
}

/// Register `Teacher`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTeacher>()
}
