//! `rrl.Network`: the learning controller, one step at a time.

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rrl_core::{Network, NetworkConfig};

use crate::core::config;
use crate::core::inputs::{self, reward_of};
use crate::core::state::{self, array_of};
use crate::error::{IntoPyResult, Kind, io_kind, raise, to_py};

/// The learning controller of MODEL.md §1: `Network(n_inputs=22, n_features=250,
/// n_actions=6, seed=0, **params)`, params named as in MODEL.md §1 (`alpha`, `lambda_`, ...).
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
        let mut buf = core::mem::take(&mut self.buf);
        let read = inputs::read_into(py, inputs, &mut buf);
        let out = read.and_then(|()| f(&mut self.inner, &buf));
        self.buf = buf;
        out
    }
}

#[pymethods]
impl PyNetwork {
    #[new]
    #[pyo3(
        signature = (n_inputs=None, n_features=None, n_actions=None, seed=None, **params),
        text_signature = "(n_inputs=22, n_features=250, n_actions=6, seed=0, **params)"
    )]
    fn new(
        py: Python<'_>,
        n_inputs: Option<&Bound<'_, PyAny>>,
        n_features: Option<&Bound<'_, PyAny>>,
        n_actions: Option<&Bound<'_, PyAny>>,
        seed: Option<&Bound<'_, PyAny>>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let seed = config::seed(py, "seed", seed)?.unwrap_or(0);
        let (ni, nf, na) = (
            config::size(py, "n_inputs", n_inputs, 22)?,
            config::size(py, "n_features", n_features, 250)?,
            config::size(py, "n_actions", n_actions, 6)?,
        );
        let cfg = config::from_kwargs(py, NetworkConfig::with_sizes(ni, nf, na), params)?;
        let inner = Network::new(cfg, seed).py()?;
        let mut buf = Vec::new();
        buf.try_reserve_exact(ni)
            .map_err(|_| to_py(rrl_core::Error::TooLarge { what: "n_inputs" }))?;
        Ok(Self {
            inner,
            seed: Some(seed),
            buf,
        })
    }

    /// One step of MODEL.md §1.2. `inputs`: the input vector now (float32 arrays are used
    /// without a copy); `reward`: the teacher's R for the previous action (None = 0).
    /// Returns the action, 0..n_actions. With `action` given, the step is MODEL.md §1.3's
    /// demonstrated step: that action is taken in place of the network's choice, and the
    /// controller also learns from `demonstration_reward` (ρ, default
    /// `DEMONSTRATION_REWARD`); an action outside 0..n_actions is `InvalidAction` with
    /// nothing changed.
    #[pyo3(signature = (inputs, reward=None, action=None, demonstration_reward=None))]
    fn step(
        &mut self,
        py: Python<'_>,
        inputs: &Bound<'_, PyAny>,
        reward: Option<&Bound<'_, PyAny>>,
        action: Option<&Bound<'_, PyAny>>,
        demonstration_reward: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<usize> {
        let reward = reward_of(py, reward)?;
        let rho = reward_of(py, demonstration_reward)?;
        let Some(action) = action.filter(|a| !a.is_none()) else {
            if rho.is_some() {
                return Err(raise(
                    py,
                    Kind::InvalidInput,
                    "demonstration_reward is given without an action".to_string(),
                ));
            }
            return self.with_inputs(py, inputs, |net, x| Ok(net.step(x, reward).py()?.action));
        };
        let n_actions = self.inner.config().n_actions;
        let bad = |what: String| raise(py, Kind::InvalidAction, what);
        if action.is_instance_of::<pyo3::types::PyBool>() {
            return Err(bad("action must be an integer, got bool".to_string()));
        }
        let a: i64 = action.extract().map_err(|_| {
            let tname = action
                .get_type()
                .name()
                .map_or_else(|_| "?".into(), |n| n.to_string());
            bad(format!("action must be an integer, got {tname}"))
        })?;
        let a = usize::try_from(a).map_err(|_| {
            bad(format!(
                "demonstrated action {a} is not an action of this network \
                 (n_actions = {n_actions}: 0..{n_actions})"
            ))
        })?;
        let rho = rho.unwrap_or(rrl_core::DEMONSTRATION_REWARD);
        self.with_inputs(py, inputs, |net, x| {
            Ok(net.demonstrate(x, reward, a, rho).py()?.action)
        })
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
        d.set_item("z", array_of(py, r.z)?)?;
        d.set_item("f", array_of(py, r.f)?)?;
        d.set_item("winners", array_of(py, r.winners)?)?;
        d.set_item("g", array_of(py, r.g)?)?;
        d.set_item("votes", array_of(py, r.votes)?)?;
        d.set_item("r_internal", f64::from(r.r_internal))?;
        d.set_item("prediction", f64::from(r.prediction))?;
        d.set_item("action", r.action)?;
        Ok(d)
    }

    /// MODEL.md §1.1's state: a dict of numpy arrays (copies).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.inner.try_state().py()?;
        state::to_dict(py, s, self.inner.config())
    }

    /// Replace the state; shapes, dtypes and invariants are checked first, and a
    /// `ValueError` subclass names the offending key. On error nothing changes.
    fn set_state(&mut self, py: Python<'_>, state: &Bound<'_, PyAny>) -> PyResult<()> {
        let s = state::from_dict(py, &state::as_dict(py, state)?, self.inner.config())?;
        self.inner.set_state(s).py()
    }

    /// Start a new episode: traces, `g` and `p` to 0, `has_prev` false; weights stay.
    fn reset_traces(&mut self) {
        self.inner.reset_traces();
    }

    /// M_j of eq. 23 for every feature, in (0, 1].
    fn plasticity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f32>>> {
        array_of(py, self.inner.plasticity())
    }

    /// The resolved configuration, as a dict of MODEL.md names.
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

    /// Save a checkpoint (config, state and generator; MODEL.md §1.1 plus the noise stream)
    /// to `path`, atomically: a crash mid-save leaves the previous file intact.
    fn save(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        let bytes = rrl_core::checkpoint::try_encode(&self.inner).py()?;
        rrl_core::checkpoint::write_atomic(&path, &bytes).map_err(|e| {
            let msg = format!("cannot write checkpoint {}: {e}", path.display());
            raise(py, io_kind(&e), msg)
        })
    }

    /// Load a checkpoint written by `save` (or by the onboard controller). Truncated,
    /// corrupted, wrong-version or wrong-size files raise `CheckpointError`.
    /// Only a regular file is read, its header first (a device, a pipe or a file that
    /// is not a checkpoint is refused before its content is read).
    #[staticmethod]
    fn load(path: std::path::PathBuf) -> PyResult<Self> {
        let inner =
            rrl_core::checkpoint::load(&path).map_err(|e| crate::error::load_to_py(&path, e))?;
        Ok(Self {
            inner,
            seed: None,
            buf: Vec::new(),
        })
    }

    /// The checkpoint as pretty JSON, for inspection (load checkpoints with `load`).
    fn to_json(&self) -> String {
        rrl_core::checkpoint::to_json(&self.inner)
    }

    /// The checkpoint as bytes (what `save` writes).
    fn to_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyBytes>> {
        let bytes = rrl_core::checkpoint::try_encode(&self.inner).py()?;
        Ok(pyo3::types::PyBytes::new(py, &bytes))
    }

    /// A network from checkpoint bytes.
    #[staticmethod]
    fn from_bytes(data: &[u8]) -> PyResult<Self> {
        let inner = rrl_core::checkpoint::decode(data).py()?;
        Ok(Self {
            inner,
            seed: None,
            buf: Vec::new(),
        })
    }

    /// An independent copy (same state and generator: it continues identically).
    fn copy(&self) -> PyResult<Self> {
        Ok(Self {
            inner: self.inner.try_clone().py()?,
            seed: self.seed,
            buf: Vec::new(),
        })
    }

    fn __copy__(&self) -> PyResult<Self> {
        self.copy()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> PyResult<Self> {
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
