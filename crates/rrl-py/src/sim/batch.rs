//! The per-world arrays of `rrl.VecWorld`: outputs written into numpy arrays of any
//! memory order, and the actions read and checked before any world moves.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::error::{Kind, raise};
use crate::sim::world::action_of;

pub(crate) fn shape_error(py: Python<'_>, name: &str, expected: &[usize], got: &[usize]) -> PyErr {
    let msg = format!("`{name}` must be an array of shape {expected:?}, got {got:?}");
    raise(py, Kind::ShapeMismatch, msg)
}

/// A float32 `(n, width)` array from Python, of any memory order; anything else is
/// `ShapeMismatch`.
fn out_array<'py>(
    py: Python<'py>,
    name: &str,
    out: &Bound<'py, PyAny>,
    n: usize,
    width: usize,
) -> PyResult<Bound<'py, PyArray2<f32>>> {
    match out.cast::<PyArray2<f32>>() {
        Ok(a) if a.shape() == [n, width] => Ok(a.clone()),
        Ok(a) => Err(shape_error(py, name, &[n, width], a.shape())),
        Err(_) => {
            let msg = format!("`{name}` must be a float32 array of shape [{n}, {width}]");
            Err(raise(py, Kind::ShapeMismatch, msg))
        }
    }
}

/// Fills `out`, a float32 `(n, width)` array, row `i` from `f(i, row)`: in place when
/// it is C-contiguous, else through its logical indices (a Fortran-ordered or strided
/// array's memory is not row after row).
pub(crate) fn fill_rows(
    py: Python<'_>,
    name: &str,
    out: &Bound<'_, PyAny>,
    n: usize,
    width: usize,
    mut f: impl FnMut(usize, &mut [f32]) -> PyResult<()>,
) -> PyResult<()> {
    let out = out_array(py, name, out, n, width)?;
    let contiguous = out.is_c_contiguous();
    let mut rw = out.try_readwrite()?;
    if contiguous && let Ok(slice) = rw.as_slice_mut() {
        for (i, row) in slice.chunks_exact_mut(width).enumerate() {
            f(i, row)?;
        }
        return Ok(());
    }
    let mut row = vec![0.0f32; width];
    let mut view = rw.as_array_mut();
    for i in 0..n {
        f(i, &mut row)?;
        for (dst, &src) in view.row_mut(i).iter_mut().zip(&row) {
            *dst = src;
        }
    }
    Ok(())
}

/// Checks and stores the actions of the active worlds (0 for the others); an int64
/// array is read without a per-element Python call.
pub(crate) fn read_actions(
    py: Python<'_>,
    actions: &Bound<'_, PyAny>,
    active: &[bool],
    slots: &mut [usize],
) -> PyResult<()> {
    let n = slots.len();
    let check = |a: i64| match usize::try_from(a) {
        Ok(a) if a < rrl_sim::N_ACTIONS => Ok(a),
        _ => {
            let msg = format!("invalid action {a}: actions are 0 LF, 1 SF, 2 RF, 3 LR, 4 SR, 5 RR");
            Err(raise(py, Kind::InvalidAction, msg))
        }
    };
    if let Ok(arr) = actions.cast::<PyArray1<i64>>() {
        let ro = arr.try_readonly()?;
        let view = ro.as_array();
        if view.len() != n {
            return Err(shape_error(py, "actions", &[n], &[view.len()]));
        }
        for ((slot, a), on) in slots.iter_mut().zip(view.iter()).zip(active) {
            *slot = if *on { check(*a)? } else { 0 };
        }
        return Ok(());
    }
    let items: Vec<Bound<'_, PyAny>> = actions.try_iter()?.collect::<PyResult<_>>()?;
    if items.len() != n {
        return Err(shape_error(py, "actions", &[n], &[items.len()]));
    }
    for ((slot, item), on) in slots.iter_mut().zip(&items).zip(active) {
        *slot = if *on { action_of(py, item)? } else { 0 };
    }
    Ok(())
}
