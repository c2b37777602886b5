//! Curves in: `(N, 3)` float64 arrays (the Python layer has already turned lists and other
//! dtypes into such arrays); points out as numpy arrays.

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The points of one curve, copied out of its array. `name` is how errors call it
/// (`curve`, `curves[3]`).
pub fn points(array: &PyReadonlyArray2<'_, f64>, name: &str) -> PyResult<Vec<[f64; 3]>> {
    let shape = array.shape();
    if shape[1] != 3 {
        return Err(PyValueError::new_err(format!(
            "{name}: expected an (N, 3) array of points, got shape ({}, {})",
            shape[0], shape[1]
        )));
    }
    let view = array.as_array();
    Ok(view
        .rows()
        .into_iter()
        .map(|r| [r[0], r[1], r[2]])
        .collect())
}

/// `points` as an `(N, 3)` array.
pub fn to_array<'py>(py: Python<'py>, points: &[[f64; 3]]) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = points.iter().flatten().copied().collect();
    Ok(PyArray1::from_vec(py, flat)
        .reshape([points.len(), 3])?
        .into_any())
}
