//! `NetworkConfig` across the boundary: keyword arguments ↔ `rrl_core::NetworkConfig`.
//!
//! The Python class `rrl.NetworkConfig` (python/rrl/config.py) documents every field;
//! this module only parses and validates, so that the Rust defaults stay the one
//! source of truth (`paper_config()`).

use pyo3::prelude::*;
use pyo3::types::PyDict;
use rrl_core::NetworkConfig;

use crate::error::{IntoPyResult, Kind, raise};

/// Names of the float parameters, as Python spells them, with a setter each.
type FloatField = (&'static str, fn(&mut NetworkConfig) -> &mut f32);

const FLOATS: [FloatField; 16] = [
    ("gamma", |c| &mut c.gamma),
    ("p_in", |c| &mut c.p_in),
    ("p_out", |c| &mut c.p_out),
    ("noise_f", |c| &mut c.noise_f),
    ("noise_a", |c| &mut c.noise_a),
    ("scale", |c| &mut c.scale),
    ("offset", |c| &mut c.offset),
    ("alpha", |c| &mut c.alpha),
    ("alpha_out", |c| &mut c.alpha_out),
    ("tau", |c| &mut c.tau),
    ("tau_out", |c| &mut c.tau_out),
    ("lambda_", |c| &mut c.lambda),
    ("mu", |c| &mut c.mu),
    ("upsilon", |c| &mut c.upsilon),
    ("accum_rate", |c| &mut c.accum_rate),
    ("direct_punishment", |c| &mut c.direct_punishment),
];

type SizeField = (&'static str, fn(&mut NetworkConfig) -> &mut usize);

const SIZES: [SizeField; 5] = [
    ("n_inputs", |c| &mut c.n_inputs),
    ("n_features", |c| &mut c.n_features),
    ("n_actions", |c| &mut c.n_actions),
    ("neighborhood", |c| &mut c.neighborhood),
    ("local_neighborhood", |c| &mut c.local_neighborhood),
];

/// Every parameter name Python accepts, sizes first.
pub fn names() -> Vec<&'static str> {
    SIZES
        .iter()
        .map(|f| f.0)
        .chain(FLOATS.iter().map(|f| f.0))
        .collect()
}

/// Apply keyword arguments over `base`, then validate. Unknown names, wrong types and
/// out-of-range values raise `InvalidConfig` naming the parameter.
pub fn from_kwargs(
    py: Python<'_>,
    mut base: NetworkConfig,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<NetworkConfig> {
    if let Some(kw) = kwargs {
        for (key, value) in kw.iter() {
            let key: String = key.extract()?;
            set(py, &mut base, &key, &value)?;
        }
    }
    base.validate().py()?;
    Ok(base)
}

/// A Python integer (an `int`, a numpy integer: anything with `__index__`, but not a
/// bool or a float) that fits `T`; `Err` says what is wrong, for a message naming the
/// parameter.
pub fn integer<T: TryFrom<i128>>(value: &Bound<'_, PyAny>) -> Result<T, &'static str> {
    if value.is_instance_of::<pyo3::types::PyBool>() {
        return Err("expected an integer, got a bool");
    }
    let Ok(index) = value.call_method0("__index__") else {
        return Err("expected an integer");
    };
    let n: i128 = index.extract().map_err(|_| "out of range")?;
    T::try_from(n).map_err(|_| "out of range")
}

/// An optional seed from Python: an integer in [0, 2^64), else `InvalidConfig` naming
/// `name` (not pyo3's `TypeError` or `OverflowError`).
pub fn seed(py: Python<'_>, name: &str, value: Option<&Bound<'_, PyAny>>) -> PyResult<Option<u64>> {
    let Some(v) = value.filter(|v| !v.is_none()) else {
        return Ok(None);
    };
    integer::<u64>(v).map(Some).map_err(|what| {
        let msg = format!("invalid `{name}`: must be an integer in [0, 2^64) ({what}), got {v}");
        raise(py, Kind::InvalidConfig, msg)
    })
}

/// An index into `0..n` from Python, else `ShapeMismatch` naming `what`.
pub fn index(py: Python<'_>, what: &str, value: &Bound<'_, PyAny>, n: usize) -> PyResult<usize> {
    match integer::<usize>(value) {
        Ok(i) if i < n => Ok(i),
        _ => Err(raise(
            py,
            Kind::ShapeMismatch,
            format!("{what} index {value} out of range 0..{n}"),
        )),
    }
}

/// A Python real number (an `int`, a `float`, a numpy scalar, but not a bool) as f64;
/// `Err` says what is wrong.
pub fn real(value: &Bound<'_, PyAny>) -> Result<f64, &'static str> {
    // A Python float, the common case (a reward at every step): read directly, without
    // the attribute lookups below (they were a third of a small network's step call).
    if let Ok(f) = value.cast_exact::<pyo3::types::PyFloat>() {
        return Ok(f.value());
    }
    if value.is_instance_of::<pyo3::types::PyBool>() {
        return Err("expected a number, got a bool");
    }
    let is_number =
        value.hasattr("__float__").unwrap_or(false) || value.hasattr("__index__").unwrap_or(false);
    if !is_number || value.is_instance_of::<pyo3::types::PyString>() {
        return Err("expected a number");
    }
    value.extract::<f64>().map_err(|_| "out of range")
}

/// `x` as the f32 the core keeps, refusing what f32 would silently change: a non-zero
/// value below f32's smallest normal magnitude (it would become 0 or subnormal).
/// Magnitudes beyond f32 become infinite and are refused by the core's checks.
pub fn to_f32(x: f64) -> Result<f32, &'static str> {
    let y = x as f32;
    if x != 0.0 && x.is_finite() && y.abs() < f32::MIN_POSITIVE {
        return Err("too small: non-zero values below 1.2e-38 in magnitude round to 0 in f32");
    }
    Ok(y)
}

fn set(py: Python<'_>, c: &mut NetworkConfig, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
    let bad = |what: &str| {
        raise(
            py,
            Kind::InvalidConfig,
            format!("invalid parameter `{key}`: {what}"),
        )
    };
    if let Some((_, field)) = FLOATS.iter().find(|f| f.0 == key) {
        *field(c) = real(value).and_then(to_f32).map_err(bad)?;
        return Ok(());
    }
    if let Some((_, field)) = SIZES.iter().find(|f| f.0 == key) {
        *field(c) = integer::<i64>(value)
            .and_then(|n| usize::try_from(n).map_err(|_| "must be >= 0"))
            .map_err(bad)?;
        return Ok(());
    }
    Err(raise(
        py,
        Kind::InvalidConfig,
        format!(
            "unknown parameter `{key}`; expected one of: {}",
            names().join(", ")
        ),
    ))
}

/// The configuration as a dict of Python names → values.
pub fn to_dict<'py>(py: Python<'py>, c: &NetworkConfig) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let mut c = *c;
    for (name, field) in SIZES {
        d.set_item(name, *field(&mut c))?;
    }
    for (name, field) in FLOATS {
        // f32 → f64 exactly, so the dict round-trips bit for bit.
        d.set_item(name, f64::from(*field(&mut c)))?;
    }
    Ok(d)
}

/// `paper_config() -> dict`: Appendix D's parameters, the defaults of `rrl.NetworkConfig`.
#[pyfunction]
pub fn paper_config(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    to_dict(py, &NetworkConfig::paper())
}

/// `validate_config(**params) -> dict`: the resolved, validated configuration.
#[pyfunction]
#[pyo3(signature = (**params))]
pub fn validate_config<'py>(
    py: Python<'py>,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let c = from_kwargs(py, NetworkConfig::paper(), params)?;
    to_dict(py, &c)
}

/// Register the configuration helpers.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(paper_config, m)?)?;
    m.add_function(wrap_pyfunction!(validate_config, m)?)
}

/// A size given to `Network(...)` (`n_inputs`, ...): an integer ≥ 1, `default` when
/// not given.
pub(crate) fn size(
    py: Python<'_>,
    name: &str,
    v: Option<&Bound<'_, PyAny>>,
    default: usize,
) -> PyResult<usize> {
    let Some(v) = v else { return Ok(default) };
    integer::<usize>(v).map_err(|what| {
        let what = if what == "out of range" {
            "must be an integer >= 1"
        } else {
            what
        };
        raise(
            py,
            Kind::InvalidConfig,
            format!("invalid parameter `{name}`: {what}, got {v}"),
        )
    })
}
