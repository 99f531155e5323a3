//! What Python hands a step: the inputs (any 1-D array or sequence of real numbers)
//! and the reward (a real number or `None`), read and checked before rrl-core sees them.

use numpy::{PyArray1, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::core::config;
use crate::error::{Kind, raise, to_py};

/// Read `inputs` that are not a contiguous float32 array into `buf` (cleared first),
/// as f32; a finite value beyond f32's range is `InputTooLarge`, not infinite.
pub(crate) fn read_into(
    py: Python<'_>,
    inputs: &Bound<'_, PyAny>,
    buf: &mut Vec<f32>,
) -> PyResult<()> {
    buf.clear();
    let xs = inputs_f64(py, inputs)?;
    if let Some(index) = xs.iter().position(|&x| beyond_f32(x)) {
        return Err(to_py(rrl_core::Error::InputTooLarge { index }));
    }
    buf.try_reserve(xs.len())
        .map_err(|_| to_py(rrl_core::Error::TooLarge { what: "inputs" }))?;
    buf.extend(xs.iter().map(|&x| x as f32));
    Ok(())
}

/// The inputs as f64: a 1-D numpy array of integers, floats or bools (bools only 0 or
/// 1), or a sequence of Python numbers; anything else (datetimes, complex numbers,
/// strings, objects) is `InvalidInput`.
fn inputs_f64(py: Python<'_>, inputs: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let not_numbers = |what: String| raise(py, Kind::InvalidInput, what);
    let Ok(arr) = inputs.cast::<PyUntypedArray>() else {
        return inputs
            .extract::<Vec<f64>>()
            .map_err(|_| not_numbers("inputs must be a 1-D sequence of numbers".to_string()));
    };
    if arr.ndim() != 1 {
        let msg = format!("inputs must be 1-D, got shape {:?}", arr.shape());
        return Err(raise(py, Kind::ShapeMismatch, msg));
    }
    let dtype = arr.dtype();
    let kind: char = dtype.getattr("kind")?.extract()?;
    if !matches!(kind, 'f' | 'i' | 'u' | 'b') {
        let msg = format!("inputs must be numbers (int, float or bool), got dtype {dtype}");
        return Err(not_numbers(msg));
    }
    if kind == 'b' {
        let bytes = inputs.call_method1("view", ("uint8",))?;
        let bytes = bytes.cast::<PyArray1<u8>>()?.try_readonly()?;
        if bytes.as_array().iter().any(|&b| b > 1) {
            return Err(not_numbers(
                "a bool input holds a byte other than 0 or 1".into(),
            ));
        }
    }
    let as_f64 = inputs.call_method1("astype", ("float64",))?;
    let arr = as_f64.cast::<PyArray1<f64>>()?.try_readonly()?;
    Ok(arr.as_array().iter().copied().collect())
}

/// A reward from Python: `None` (no reinforcement), or a real number (not a bool, a
/// string or an object without `__float__`). A finite value beyond f32's range (1e300)
/// is too large, not "infinite" as its f32 conversion would make it.
pub(crate) fn reward_of(
    py: Python<'_>,
    reward: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<f32>> {
    let Some(r) = reward.filter(|r| !r.is_none()) else {
        return Ok(None);
    };
    let x = config::real(r).map_err(|_| {
        let tname = r
            .get_type()
            .name()
            .map_or_else(|_| "?".into(), |n| n.to_string());
        raise(
            py,
            Kind::InvalidInput,
            format!("reward must be a number or None, got {tname}"),
        )
    })?;
    if beyond_f32(x) {
        return Err(to_py(rrl_core::Error::RewardTooLarge));
    }
    Ok(Some(x as f32))
}

/// Finite, but infinite as an f32: too large, not "NaN or infinite".
fn beyond_f32(x: f64) -> bool {
    x.is_finite() && (x as f32).is_infinite()
}
