//! `rrl.Network`: the learning controller, one step at a time.

use numpy::{PyArray1, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rrl_core::{Network, NetworkConfig};

use crate::config;
use crate::error::{IntoPyResult, Kind, raise};
use crate::state;

/// The learning controller of SPEC 1: `Network(n_inputs=22, n_features=250,
/// n_actions=6, seed=0, **params)`, params named as in SPEC 1 (`alpha`, `lambda_`, ...).
#[pyclass(module = "rrl._rrl", name = "Network")]
pub struct PyNetwork {
    inner: Network,
    /// The seed it was built with; `None` for a network loaded from a checkpoint.
    seed: Option<u64>,
    /// Conversion buffer for inputs that are not contiguous float32 arrays.
    buf: Vec<f32>,
}

impl PyNetwork {
    /// The core network, for other bindings (the closed loop).
    pub(crate) fn inner_mut(&mut self) -> &mut Network {
        &mut self.inner
    }

    fn with_inputs<R>(
        &mut self,
        py: Python<'_>,
        inputs: &Bound<'_, PyAny>,
        f: impl FnOnce(&mut Network, &[f32]) -> PyResult<R>,
    ) -> PyResult<R> {
        if let Ok(arr) = inputs.cast::<PyArray1<f32>>() {
            let ro = arr.try_readonly()?;
            if let Ok(slice) = ro.as_slice() {
                return f(&mut self.inner, slice); // no copy
            }
        }
        self.buf.clear();
        if let Ok(arr) = inputs.cast::<PyUntypedArray>() {
            if arr.ndim() != 1 {
                let msg = format!("inputs must be 1-D, got shape {:?}", arr.shape());
                return Err(raise(py, Kind::ShapeMismatch, msg));
            }
            let as_f32 = inputs.call_method1("astype", ("float32",))?;
            let arr = as_f32.cast::<PyArray1<f32>>()?.try_readonly()?;
            self.buf.extend(arr.as_array().iter());
        } else {
            let xs: Vec<f64> = inputs.extract().map_err(|_| {
                raise(
                    py,
                    Kind::InvalidInput,
                    "inputs must be a 1-D sequence of numbers".to_string(),
                )
            })?;
            self.buf.extend(xs.iter().map(|&x| x as f32));
        }
        let buf = core::mem::take(&mut self.buf);
        let out = f(&mut self.inner, &buf);
        self.buf = buf;
        out
    }
}

#[pymethods]
impl PyNetwork {
    #[new]
    #[pyo3(signature = (n_inputs=22, n_features=250, n_actions=6, seed=0, **params))]
    fn new(
        py: Python<'_>,
        n_inputs: i64,
        n_features: i64,
        n_actions: i64,
        seed: i128,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let size = |name: &str, n: i64| {
            usize::try_from(n).map_err(|_| {
                raise(
                    py,
                    Kind::InvalidConfig,
                    format!("invalid parameter `{name}`: must be >= 1, got {n}"),
                )
            })
        };
        let seed = u64::try_from(seed).map_err(|_| {
            raise(
                py,
                Kind::InvalidConfig,
                format!("invalid `seed`: must be in [0, 2^64), got {seed}"),
            )
        })?;
        let (ni, nf, na) = (
            size("n_inputs", n_inputs)?,
            size("n_features", n_features)?,
            size("n_actions", n_actions)?,
        );
        let cfg = config::from_kwargs(py, NetworkConfig::with_sizes(ni, nf, na), params)?;
        let inner = Network::new(cfg, seed).py()?;
        Ok(Self {
            inner,
            seed: Some(seed),
            buf: Vec::with_capacity(ni),
        })
    }

    /// One step of SPEC 1.2. `inputs`: the input vector now (float32 arrays are used
    /// without a copy); `reward`: the teacher's R for the previous action (None = 0).
    /// Returns the action, 0..n_actions.
    #[pyo3(signature = (inputs, reward=None))]
    fn step(
        &mut self,
        py: Python<'_>,
        inputs: &Bound<'_, PyAny>,
        reward: Option<f64>,
    ) -> PyResult<usize> {
        let reward = reward.map(|r| r as f32);
        self.with_inputs(py, inputs, |net, x| Ok(net.step(x, reward).py()?.action))
    }

    /// The action the network would choose, without learning (steps 1-6 and 8).
    fn act(&mut self, py: Python<'_>, inputs: &Bound<'_, PyAny>) -> PyResult<usize> {
        self.with_inputs(py, inputs, |net, x| Ok(net.act(x).py()?.action))
    }

    /// The breakdown of the last step: `z, f, winners, g, votes` (arrays),
    /// `r_internal, prediction` (float) and `action` (int).
    fn last_step<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let Some(r) = self.inner.last_report() else {
            return Err(raise(
                py,
                Kind::Base,
                "no step has been taken yet".to_string(),
            ));
        };
        let d = PyDict::new(py);
        d.set_item("z", PyArray1::from_slice(py, r.z))?;
        d.set_item("f", PyArray1::from_slice(py, r.f))?;
        d.set_item("winners", PyArray1::from_slice(py, r.winners))?;
        d.set_item("g", PyArray1::from_slice(py, r.g))?;
        d.set_item("votes", PyArray1::from_slice(py, r.votes))?;
        d.set_item("r_internal", f64::from(r.r_internal))?;
        d.set_item("prediction", f64::from(r.prediction))?;
        d.set_item("action", r.action)?;
        Ok(d)
    }

    /// SPEC 1.1's state: a dict of numpy arrays (copies).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        state::to_dict(py, self.inner.state(), self.inner.config())
    }

    /// Replace the state; shapes, dtypes and invariants are checked first, and a
    /// `ValueError` subclass names the offending key. On error nothing changes.
    fn set_state(&mut self, py: Python<'_>, state: &Bound<'_, PyDict>) -> PyResult<()> {
        let s = state::from_dict(py, state, self.inner.config())?;
        self.inner.set_state(s).py()
    }

    /// Start a new episode: traces, `g` and `p` to 0, `has_prev` false; weights stay.
    fn reset_traces(&mut self) {
        self.inner.reset_traces();
    }

    /// M_j of eq. 23 for every feature, in (0, 1].
    fn plasticity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        PyArray1::from_slice(py, self.inner.plasticity())
    }

    /// The resolved configuration, as a dict of SPEC names.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        config::to_dict(py, self.inner.config())
    }

    /// How W and e are stored, `"dense"` or `"packed"`: chosen when the network is built
    /// (by measurement, or by the environment variable `RRL_LAYOUT`); results never
    /// depend on it.
    #[getter]
    fn layout(&self) -> &'static str {
        self.inner.layout().name()
    }

    /// The seed the network was built with (`None` when loaded from a checkpoint).
    #[getter]
    fn seed(&self) -> Option<u64> {
        self.seed
    }

    /// Number of inputs.
    #[getter]
    fn n_inputs(&self) -> usize {
        self.inner.config().n_inputs
    }

    /// Number of feature detectors.
    #[getter]
    pub(crate) fn n_features(&self) -> usize {
        self.inner.config().n_features
    }

    /// Number of actions.
    #[getter]
    fn n_actions(&self) -> usize {
        self.inner.config().n_actions
    }

    /// Save a checkpoint (config, state and generator; SPEC 1.1 plus the noise stream)
    /// to `path`, atomically: a crash mid-save leaves the previous file intact.
    fn save(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        let bytes = rrl_core::checkpoint::encode(&self.inner);
        rrl_core::checkpoint::write_atomic(&path, &bytes).map_err(|e| {
            let msg = format!("cannot write checkpoint {}: {e}", path.display());
            raise(py, Kind::FileError, msg)
        })
    }

    /// Load a checkpoint written by `save` (or by the onboard controller). Truncated,
    /// corrupted, wrong-version or wrong-size files raise `CheckpointError`.
    #[staticmethod]
    fn load(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        let bytes = std::fs::read(&path).map_err(|e| {
            raise(
                py,
                Kind::FileError,
                format!("cannot read checkpoint {}: {e}", path.display()),
            )
        })?;
        let inner = rrl_core::checkpoint::decode(&bytes).map_err(|e| {
            raise(
                py,
                crate::error::kind_of(&e),
                format!("{}: {e}", path.display()),
            )
        })?;
        let n_in = inner.config().n_inputs;
        Ok(Self {
            inner,
            seed: None,
            buf: Vec::with_capacity(n_in),
        })
    }

    /// The checkpoint as pretty JSON, for inspection (load checkpoints with `load`).
    fn to_json(&self) -> String {
        rrl_core::checkpoint::to_json(&self.inner)
    }

    /// The checkpoint as bytes (what `save` writes).
    fn to_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, pyo3::types::PyBytes> {
        pyo3::types::PyBytes::new(py, &rrl_core::checkpoint::encode(&self.inner))
    }

    /// A network from checkpoint bytes.
    #[staticmethod]
    fn from_bytes(data: &[u8]) -> PyResult<Self> {
        let inner = rrl_core::checkpoint::decode(data).py()?;
        let n_in = inner.config().n_inputs;
        Ok(Self {
            inner,
            seed: None,
            buf: Vec::with_capacity(n_in),
        })
    }

    /// An independent copy (same state and generator: it continues identically).
    fn copy(&self) -> Self {
        Self {
            inner: self.inner.clone(),
            seed: self.seed,
            buf: Vec::new(),
        }
    }

    fn __copy__(&self) -> Self {
        self.copy()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.copy()
    }

    fn __repr__(&self) -> String {
        let c = self.inner.config();
        let seed = self
            .seed
            .map_or_else(|| "loaded".to_string(), |s| s.to_string());
        format!(
            "Network(n_inputs={}, n_features={}, n_actions={}, seed={seed})",
            c.n_inputs, c.n_features, c.n_actions
        )
    }

    fn __reduce__(&self, py: Python<'_>) -> PyResult<Bound<'_, PyTuple>> {
        Err(raise(
            py,
            Kind::Base,
            "rrl.Network is not picklable (nothing loaded from disk may run code); \
             use net.state() / set_state()"
                .to_string(),
        ))
    }
}

/// Register `Network`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyNetwork>()
}
