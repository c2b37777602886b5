//! Flows (the `flow` scene key, parsed by the runner) and their finite-time Lyapunov exponent.

use crate::sim::to_yaml;
use engine::flow::{finite_time_lyapunov, Flow as EngineFlow, FlowSpec, TABLE_I};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A background flow: a Table I label (`L7`, `111`, `RF`), `none`, or a dict
/// `{"abc": [A, B, C]}`, `{"angles": [phi, psi]}`, `{"uniform": [..]}`, `{"linear": [[..]]*3}`.
#[pyclass(frozen, module = "knotflow")]
pub struct Flow {
    spec: FlowSpec,
    flow: Box<dyn EngineFlow>,
}

fn xyz(points: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<[f64; 3]>> {
    crate::curves::points(points, "points")
}

#[pymethods]
impl Flow {
    #[new]
    fn new(spec: &Bound<'_, PyAny>) -> PyResult<Self> {
        let value = to_yaml(spec, "flow")?;
        let spec =
            runner::scene::parse_flow(&value).map_err(|e| PyValueError::new_err(e.to_string()))?;
        let flow = spec
            .build()
            .map_err(|e| PyValueError::new_err(format!("flow: {e}")))?;
        Ok(Self { spec, flow })
    }

    /// Velocities `(M, 3)` at `points` `(M, 3)` and time `t`.
    #[pyo3(signature = (points, t=0.0))]
    fn velocity<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
        t: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let p = xyz(&points)?;
        let v: Vec<[f64; 3]> = p.iter().map(|&x| self.flow.velocity(x, t)).collect();
        crate::curves::to_array(py, &v)
    }

    /// Velocity gradients `(M, 3, 3)`, `g[m, i, j] = ∂u_i/∂x_j` at `points[m]`.
    #[pyo3(signature = (points, t=0.0))]
    fn gradient<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
        t: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let p = xyz(&points)?;
        let flat: Vec<f64> = p
            .iter()
            .flat_map(|&x| self.flow.gradient(x, t).into_iter().flatten())
            .collect();
        Ok(PyArray1::from_vec(py, flat)
            .reshape([points.shape()[0], 3, 3])?
            .into_any())
    }

    /// Finite-time Lyapunov exponent over `horizon` turnover times, from `tracers` tracers
    /// drawn in the unit cell with `seed` (what `runner ftle` computes): a dict with `mean`,
    /// `std_error`, `tracers`, `horizon`. The GIL is released while it integrates.
    #[pyo3(signature = (horizon=10.0, tracers=256, seed=1))]
    fn ftle<'py>(
        &self,
        py: Python<'py>,
        horizon: f64,
        tracers: usize,
        seed: u64,
    ) -> PyResult<Bound<'py, PyDict>> {
        if !(horizon.is_finite() && horizon > 0.0) {
            return Err(PyValueError::new_err(format!(
                "horizon: must be a finite number > 0, got {horizon}"
            )));
        }
        if tracers == 0 {
            return Err(PyValueError::new_err("tracers: must be at least 1"));
        }
        let flow = &self.flow;
        let e = py.allow_threads(|| finite_time_lyapunov(flow.as_ref(), horizon, tracers, seed));
        let d = PyDict::new(py);
        d.set_item("mean", e.mean)?;
        d.set_item("std_error", e.std_error)?;
        d.set_item("tracers", e.tracers)?;
        d.set_item("horizon", e.horizon)?;
        Ok(d)
    }

    /// The flow as the runner stores it (`{"abc": [A, B, C]}` normalised, …).
    #[getter]
    fn spec<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v =
            serde_json::to_value(&self.spec).map_err(|e| PyValueError::new_err(e.to_string()))?;
        crate::sim::json_to_py(py, &v)
    }

    fn __repr__(&self) -> String {
        format!("Flow({:?})", self.spec)
    }
}

/// Favier's Table I: `{label: {"abc": [A, B, C], "phi": φ, "psi": ψ, "ftle_reference": λ}}`.
#[pyfunction]
fn table_i<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for row in TABLE_I.iter() {
        let d = PyDict::new(py);
        d.set_item("abc", row.abc().to_vec())?;
        d.set_item("phi", row.phi)?;
        d.set_item("psi", row.psi)?;
        d.set_item("ftle_reference", row.ftle_reference)?;
        out.set_item(row.label, d)?;
    }
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Flow>()?;
    m.add_function(wrap_pyfunction!(table_i, m)?)?;
    Ok(())
}
