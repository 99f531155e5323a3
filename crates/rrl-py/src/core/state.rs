//! `state()` / `set_state()` across the boundary: MODEL.md §1.1's keys ↔ numpy arrays.
//!
//! Every key is checked for presence, dtype and shape here and named in the error;
//! the invariants (masks, sums, signs) are checked by `rrl_core::NetworkState::validate`.

use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;
use rrl_core::{NetworkConfig, NetworkState};

use crate::error::{Kind, raise, to_py};

/// MODEL.md §1.1's keys, in its order.
pub const KEYS: [&str; 14] = [
    "w_in",
    "mask_in",
    "w_out",
    "mask_out",
    "elig_in",
    "elig_out",
    "max_z",
    "pred_w",
    "pred_trace",
    "solid",
    "g",
    "p",
    "has_prev",
    "action",
];

fn numpy(py: Python<'_>) -> PyResult<&Bound<'_, PyModule>> {
    static NP: PyOnceLock<Py<PyModule>> = PyOnceLock::new();
    NP.get_or_try_init(py, || py.import("numpy").map(Bound::unbind))
        .map(|m| m.bind(py))
}

/// The state as a dict of numpy arrays (float32, bool masks, 0-d arrays for scalars).
pub fn to_dict<'py>(
    py: Python<'py>,
    s: &NetworkState,
    c: &NetworkConfig,
) -> PyResult<Bound<'py, PyDict>> {
    let (ni, nf, na) = (c.n_inputs, c.n_features, c.n_actions);
    let d = PyDict::new(py);
    let m2 = |v: &[f32], r: usize, k: usize| array_of(py, v)?.reshape([r, k]);
    let b2 = |v: &[bool], r: usize, k: usize| array_of(py, v)?.reshape([r, k]);
    d.set_item("w_in", m2(&s.w_in, ni, nf)?)?;
    d.set_item("mask_in", b2(&s.mask_in, ni, nf)?)?;
    d.set_item("w_out", m2(&s.w_out, nf, na)?)?;
    d.set_item("mask_out", b2(&s.mask_out, nf, na)?)?;
    d.set_item("elig_in", m2(&s.elig_in, ni, nf)?)?;
    d.set_item("elig_out", m2(&s.elig_out, nf, na)?)?;
    for (key, v) in [
        ("max_z", &s.max_z),
        ("pred_w", &s.pred_w),
        ("pred_trace", &s.pred_trace),
        ("solid", &s.solid),
        ("g", &s.g),
    ] {
        d.set_item(key, array_of(py, v)?)?;
    }
    let np = numpy(py)?;
    let scalar =
        |x: Bound<'py, PyAny>, dtype: &str| np.call_method1("asarray", (x, np.getattr(dtype)?));
    d.set_item("p", scalar(s.p.into_pyobject(py)?.into_any(), "float32")?)?;
    d.set_item(
        "has_prev",
        scalar(
            pyo3::types::PyBool::new(py, s.has_prev)
                .to_owned()
                .into_any(),
            "bool_",
        )?,
    )?;
    d.set_item(
        "action",
        scalar(s.action.into_pyobject(py)?.into_any(), "int64")?,
    )?;
    Ok(d)
}

/// A state as a dict: a `dict`, or any mapping (`dict(state)`); anything else is
/// `InvalidState`.
pub fn as_dict<'py>(py: Python<'py>, state: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    if let Ok(d) = state.cast::<PyDict>() {
        return Ok(d.clone());
    }
    let is_mapping = state.hasattr("keys").unwrap_or(false);
    let converted = is_mapping
        .then(|| py.get_type::<PyDict>().call1((state,)))
        .and_then(Result::ok);
    match converted {
        Some(d) => Ok(d.cast_into::<PyDict>()?),
        None => {
            let tname = state.get_type().name()?;
            let msg = format!("a state is a dict of MODEL.md §1.1's keys, got {tname}");
            Err(raise(py, Kind::InvalidState, msg))
        }
    }
}

/// Parse and check a state dict; errors are `ValueError` subclasses naming the key.
pub fn from_dict(
    py: Python<'_>,
    d: &Bound<'_, PyDict>,
    c: &NetworkConfig,
) -> PyResult<NetworkState> {
    for key in d.keys() {
        let Ok(key) = key.extract::<String>() else {
            let msg = format!("state keys are MODEL.md §1.1's names (strings), got {key:?}");
            return Err(raise(py, Kind::InvalidState, msg));
        };
        if !KEYS.contains(&key.as_str()) {
            let msg = format!(
                "unknown state key `{key}`; expected exactly: {}",
                KEYS.join(", ")
            );
            return Err(raise(py, Kind::InvalidState, msg));
        }
    }
    let get = |key: &str| {
        d.get_item(key)?.ok_or_else(|| {
            raise(
                py,
                Kind::InvalidState,
                format!("state key `{key}` is missing"),
            )
        })
    };
    let (ni, nf, na) = (c.n_inputs, c.n_features, c.n_actions);
    let f32s = |key: &str, shape: &[usize]| -> PyResult<Vec<f32>> {
        array::<f32>(py, key, &get(key)?, shape, "float32")
    };
    let bools = |key: &str, shape: &[usize]| -> PyResult<Vec<bool>> {
        let value = get(key)?;
        checked(py, key, &value, shape, "bool")?;
        // Read as bytes: a bool array from `.view(np.bool_)` may hold other bytes,
        // which are not bools in Rust.
        let bytes = value.call_method1("view", ("uint8",))?;
        let bytes = array::<u8>(py, key, &bytes, shape, "uint8")?;
        if bytes.iter().any(|&b| b > 1) {
            let msg = format!("state key `{key}` holds a byte other than 0 or 1 (not a bool)");
            return Err(raise(py, Kind::InvalidState, msg));
        }
        Ok(bytes.into_iter().map(|b| b == 1).collect())
    };
    Ok(NetworkState {
        w_in: f32s("w_in", &[ni, nf])?,
        mask_in: bools("mask_in", &[ni, nf])?,
        w_out: f32s("w_out", &[nf, na])?,
        mask_out: bools("mask_out", &[nf, na])?,
        elig_in: f32s("elig_in", &[ni, nf])?,
        elig_out: f32s("elig_out", &[nf, na])?,
        max_z: f32s("max_z", &[nf])?,
        pred_w: f32s("pred_w", &[nf])?,
        pred_trace: f32s("pred_trace", &[nf])?,
        solid: f32s("solid", &[nf])?,
        g: f32s("g", &[nf])?,
        p: scalar(py, "p", &get("p")?)?,
        has_prev: scalar(py, "has_prev", &get("has_prev")?)?,
        action: scalar(py, "action", &get("action")?)?,
    })
}

/// A numpy array of exactly `dtype` and `shape`, copied out in its logical (row-major)
/// order whatever its memory order: directly when it is C-contiguous, element by
/// element otherwise (a Fortran-ordered array's memory is its transpose).
fn array<T: numpy::Element + Copy>(
    py: Python<'_>,
    key: &str,
    value: &Bound<'_, PyAny>,
    shape: &[usize],
    dtype: &str,
) -> PyResult<Vec<T>> {
    checked(py, key, value, shape, dtype)?;
    let Ok(typed) = value.cast::<PyArrayDyn<T>>() else {
        let got = value.cast::<PyUntypedArray>()?.dtype().str()?;
        let msg = format!("state key `{key}` has dtype {got}, expected {dtype}");
        return Err(raise(py, Kind::InvalidState, msg));
    };
    let ro = typed.try_readonly()?;
    let mut out = Vec::new();
    out.try_reserve_exact(ro.len())
        .map_err(|_| to_py(rrl_core::Error::TooLarge { what: "state" }))?;
    match ro.as_slice() {
        Ok(s) if typed.is_c_contiguous() => out.extend_from_slice(s),
        _ => out.extend(ro.as_array().iter().copied()),
    }
    Ok(out)
}

/// That `value` is a numpy array of `shape`, and of `dtype` (by numpy's name).
fn checked(
    py: Python<'_>,
    key: &str,
    value: &Bound<'_, PyAny>,
    shape: &[usize],
    dtype: &str,
) -> PyResult<()> {
    let Ok(untyped) = value.cast::<PyUntypedArray>() else {
        let tname = value.get_type().name()?;
        let msg = format!("state key `{key}` must be a numpy array of dtype {dtype}, got {tname}");
        return Err(raise(py, Kind::InvalidState, msg));
    };
    if untyped.shape() != shape {
        let msg = format!(
            "state key `{key}` has shape {:?}, expected {:?}",
            untyped.shape(),
            shape
        );
        return Err(raise(py, Kind::ShapeMismatch, msg));
    }
    let name: String = untyped.dtype().getattr("name")?.extract()?;
    if name != dtype {
        let got = untyped.dtype().str()?;
        let msg = format!("state key `{key}` has dtype {got}, expected {dtype}");
        return Err(raise(py, Kind::InvalidState, msg));
    }
    Ok(())
}

/// A Python scalar or a 0-d array, converted to `T`.
fn scalar<'py, T: for<'a> FromPyObject<'a, 'py>>(
    py: Python<'py>,
    key: &str,
    value: &Bound<'py, PyAny>,
) -> PyResult<T> {
    let v = match value.cast::<PyUntypedArray>() {
        Ok(a) if a.ndim() == 0 => value.call_method0("item")?,
        Ok(a) => {
            let msg = format!(
                "state key `{key}` must be a scalar, got shape {:?}",
                a.shape()
            );
            return Err(raise(py, Kind::ShapeMismatch, msg));
        }
        Err(_) => value.clone(),
    };
    v.extract::<T>().map_err(|_| {
        raise(
            py,
            Kind::InvalidState,
            format!("state key `{key}` has the wrong type"),
        )
    })
}

/// A copy of `v` as a numpy array, or `TooLarge` (numpy's own allocation of a large
/// array would panic inside the bindings instead).
pub(crate) fn array_of<'py, T: numpy::Element + Clone>(
    py: Python<'py>,
    v: &[T],
) -> PyResult<Bound<'py, PyArray1<T>>> {
    let mut copy = Vec::new();
    copy.try_reserve_exact(v.len())
        .map_err(|_| to_py(rrl_core::Error::TooLarge { what: "n_features" }))?;
    copy.extend_from_slice(v);
    Ok(PyArray1::from_vec(py, copy))
}
