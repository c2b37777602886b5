//! The fiber engine from Python. A `Simulation` takes the scene keys of `runner simulate`'s
//! YAML, resolved by the runner's own `SceneConfig::resolve` (same rules, same messages), and
//! runs the engine's `Simulation` exactly as `runner simulate` does, so the trajectories are
//! bit-identical.

use crate::curves;
use crate::knots::{self, Analysis, Knot};
use engine::fiber::{Checkpoint as EngineCheckpoint, Diagnostics, FiberError};
use engine::knot::KnotOptions;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyKeyboardInterrupt, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use runner::scene::{ResolvedScene, SceneConfig};
use serde_yaml::Value;

/// A Python value as the YAML value a scene file would hold; `key` names it in errors.
pub fn to_yaml(v: &Bound<'_, PyAny>, key: &str) -> PyResult<Value> {
    if v.is_none() {
        return Ok(Value::Null);
    }
    if v.is_instance_of::<PyBool>() {
        return Ok(Value::Bool(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() || v.hasattr("__index__")? && !v.is_instance_of::<PyFloat>() {
        if let Ok(i) = v.extract::<i64>() {
            return Ok(Value::Number(i.into()));
        }
        if let Ok(u) = v.extract::<u64>() {
            return Ok(Value::Number(u.into()));
        }
    }
    if let Ok(f) = v.extract::<f64>() {
        return Ok(Value::Number(f.into()));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(Value::String(v.extract()?));
    }
    if let Ok(d) = v.downcast::<PyDict>() {
        let mut m = serde_yaml::Mapping::new();
        for (k, x) in d.iter() {
            let name: String = k
                .extract()
                .map_err(|_| PyTypeError::new_err(format!("{key}: keys must be strings")))?;
            let sub = format!("{key}.{name}");
            m.insert(Value::String(name), to_yaml(&x, &sub)?);
        }
        return Ok(Value::Mapping(m));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() || v.hasattr("tolist")? {
        let items = if v.hasattr("tolist")? {
            v.call_method0("tolist")?
        } else {
            v.clone()
        };
        if let Ok(items) = items.try_iter() {
            let seq = items
                .enumerate()
                .map(|(i, x)| to_yaml(&x?, &format!("{key}[{i}]")))
                .collect::<PyResult<Vec<_>>>()?;
            return Ok(Value::Sequence(seq));
        }
    }
    Err(PyTypeError::new_err(format!(
        "{key}: cannot use a {} as a scene value (expected a number, string, bool, list or dict)",
        v.get_type().name()?
    )))
}

/// The scene keys resolved by the runner; `base` resolves relative `initial.file` paths.
pub fn resolve(keys: Option<&Bound<'_, PyDict>>) -> PyResult<ResolvedScene> {
    let mut map = serde_yaml::Mapping::new();
    if let Some(keys) = keys {
        for (k, v) in keys.iter() {
            let k: String = k.extract()?;
            let value = to_yaml(&v, &k)?;
            map.insert(Value::String(k), value);
        }
    }
    let config: SceneConfig = match serde_yaml::from_value(Value::Mapping(map.clone())) {
        Ok(c) => c,
        Err(e) => {
            // serde names an unknown key; a wrongly typed value is found by trying each key.
            for (k, v) in &map {
                let mut one = serde_yaml::Mapping::new();
                one.insert(k.clone(), v.clone());
                if let Err(e1) = serde_yaml::from_value::<SceneConfig>(Value::Mapping(one)) {
                    let k = k.as_str().unwrap_or("?");
                    if !e1.to_string().contains("unknown field") {
                        return Err(PyTypeError::new_err(format!("`{k}`: {e1}")));
                    }
                }
            }
            return Err(PyTypeError::new_err(e.to_string()));
        }
    };
    let base = std::env::current_dir().unwrap_or_default();
    config
        .resolve(&base)
        .map_err(|e| PyValueError::new_err(e.to_string()))
}

fn fiber_error(e: FiberError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn diagnostics_dict<'py>(py: Python<'py>, d: &Diagnostics) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("length_error", d.length_error)?;
    out.set_item("max_stretch_error", d.max_stretch_error)?;
    out.set_item("min_distance", d.min_distance)?;
    out.set_item("active_contacts", d.active_contacts)?;
    out.set_item("steps", d.steps)?;
    Ok(out)
}

/// JSON text to Python objects (through the json module, which keeps floats exact).
pub fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// The integrator's full state; `Simulation.restore` continues from it bit-identically.
/// Picklable, and `to_json` / `from_json` give the text the engine serialises.
#[pyclass(frozen, module = "knotflow")]
#[derive(Clone)]
pub struct Checkpoint {
    inner: EngineCheckpoint,
}

#[pymethods]
impl Checkpoint {
    /// Simulated steps at the current step size.
    #[getter]
    fn step(&self) -> u64 {
        self.inner.step
    }
    /// Grid points N.
    #[getter]
    fn points(&self) -> usize {
        self.inner.points
    }
    /// The checkpoint as JSON text (floats exact).
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.inner).map_err(|e| PyValueError::new_err(e.to_string()))
    }
    /// A checkpoint from `to_json`'s text.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        serde_json::from_str(text)
            .map(|inner| Self { inner })
            .map_err(|e| PyValueError::new_err(format!("checkpoint: {e}")))
    }
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let from_json = py.get_type::<Checkpoint>().getattr("from_json")?;
        let args = PyTuple::new(py, [self.to_json()?])?;
        PyTuple::new(py, [from_json.into_any(), args.into_any()])
    }
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .downcast::<Checkpoint>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }
}

/// One realization of an elastic fiber in a flow, integrated by the knotflow engine.
///
/// The keyword arguments are the scene keys of `runner simulate`'s YAML file, checked by the
/// runner's own rules with its messages (a wrong type raises TypeError, a value out of range
/// ValueError, both naming the key): flow (`"L7"`, `111`, `"RF"`, `"none"`, `{"abc": [A, B, C]}`,
/// `{"angles": [phi, psi]}`, `{"uniform": [..]}`, `{"linear": [[..]] * 3}`), stokes, rigidity,
/// length, radius, contact_force (a number or `"off"`), penalty, accuracy (`draft`, `standard`,
/// `fine`), points, points_per_length, fd_order, bdf_order, dt, grid_clustering,
/// max_length_error, max_stretch_error, recovery_levels, recovery_samples, implicit_contact,
/// contact_spreading, constraint_corrections, contact_guess, contact_tolerance, initial (`"random_straight"`, `{"mode": n, "amplitude": a}`,
/// `{"file": path}`), duration (the default of `run`), samples_per_time, seed.
///
/// The same keys and seed give bit-identical trajectories to `runner simulate` (and at any
/// thread count). Example:
///
///     sim = knotflow.Simulation(flow="L7", length=6.0, stokes=1e-2, seed=0)
///     run = sim.run(20.0)            # to t = 20; run.positions is (S, N, 3)
///     cp = sim.checkpoint(); sim.run(40.0); sim.restore(cp)   # back to t = 20
///
/// Ctrl-C during `run` raises KeyboardInterrupt at the next sample; the simulation stays at
/// that sample and the next `run` continues from it.
#[pyclass(module = "knotflow")]
pub struct Simulation {
    scene: ResolvedScene,
    sim: engine::fiber::Simulation,
    /// Samples handed out so far (a rerun of `run` never repeats one).
    started: bool,
}

/// What one `run` produced, as numpy arrays (S samples, N points).
#[pyclass(frozen, module = "knotflow")]
pub struct Run {
    /// Sample times `(S,)`, turnover times.
    #[pyo3(get)]
    times: PyObject,
    /// Conformations `(S, N, 3)`.
    #[pyo3(get)]
    positions: PyObject,
    /// Knot name per sample (`0_1`, `+3_1`, …; `?` where the analysis failed); None when the
    /// run was made with `knots=False`.
    #[pyo3(get)]
    knots: PyObject,
    /// Located portions: `start` and `end` `(S,)` (−1 where none), `length` `(S,)` (0 where
    /// none), as the results files store them.
    #[pyo3(get)]
    start: PyObject,
    #[pyo3(get)]
    end: PyObject,
    #[pyo3(get)]
    length: PyObject,
    /// Per-sample diagnostics: a dict of `(S,)` arrays `length_error`, `max_stretch_error`,
    /// `min_distance`, `active_contacts`, `steps`.
    #[pyo3(get)]
    diagnostics: PyObject,
    /// `completed`, `recovered` (a failed step was retried with a smaller dt) or `failed`.
    #[pyo3(get)]
    status: String,
    /// Why the run failed (`status == "failed"`), else None.
    #[pyo3(get)]
    error: Option<String>,
}

#[pymethods]
impl Run {
    fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
        self.times.bind(py).len()
    }
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Run(samples={}, status='{}')",
            self.times.bind(py).len()?,
            self.status
        ))
    }
}

struct Collected {
    times: Vec<f64>,
    positions: Vec<Vec<[f64; 3]>>,
    diagnostics: Vec<Diagnostics>,
}

#[pymethods]
impl Simulation {
    #[new]
    #[pyo3(signature = (**scene))]
    fn new(scene: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let scene = resolve(scene)?;
        let sim = engine::fiber::Simulation::new(&scene.spec, scene.seed, scene.samples_per_time)
            .map_err(fiber_error)?;
        Ok(Self {
            scene,
            sim,
            started: false,
        })
    }

    /// Integrates to time `duration` (turnover times; default the scene's `duration`) and
    /// returns a `Run` of the samples reached: times `(S,)`, positions `(S, N, 3)`, knots
    /// (names per sample, analysed in parallel after the integration unless `knots` is False,
    /// with `closure` and, if `locate`, the knotted portions in start/end/length),
    /// diagnostics (a dict of `(S,)` arrays), status and error. A later call continues from
    /// where this one stopped (its first sample is the next one, never a repeat).
    /// `samples_per_time` may only change before the first run.
    #[pyo3(signature = (duration=None, samples_per_time=None, knots=true, closure="minimally_interfering", locate=true))]
    fn run(
        &mut self,
        py: Python<'_>,
        duration: Option<f64>,
        samples_per_time: Option<f64>,
        knots: bool,
        closure: &str,
        locate: bool,
    ) -> PyResult<Run> {
        let closure = knots::closure(closure)?;
        let until = duration.unwrap_or(self.scene.duration);
        if !(until.is_finite() && until >= 0.0) {
            return Err(PyValueError::new_err(format!(
                "duration: must be a finite number ≥ 0, got {until}"
            )));
        }
        if let Some(spt) = samples_per_time {
            self.set_samples_per_time(spt)?;
        }
        self.started = true;
        let (collected, result) = self.integrate(py, until)?;
        let analysed = knots.then(|| analyse(py, &collected.positions, closure, locate));
        let outcome = runner::record::Outcome::new(result.as_ref().err(), self.sim.recoveries());
        let status = match &outcome {
            runner::record::Outcome::Completed => "completed",
            runner::record::Outcome::Recovered { .. } => "recovered",
            runner::record::Outcome::Failed { .. } => "failed",
        };
        build_run(py, collected, analysed, status, result.err())
    }

    /// The current state: time, dt, positions `(N, 3)`, velocities `(N, 3)`, arc length `(N,)`,
    /// diagnostics and recoveries so far.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("time", self.sim.time())?;
        d.set_item("dt", self.sim.dt())?;
        d.set_item("positions", curves::to_array(py, self.sim.positions())?)?;
        d.set_item("velocities", curves::to_array(py, self.sim.velocities())?)?;
        d.set_item("arclength", PyArray1::from_slice(py, self.sim.arclength()))?;
        d.set_item(
            "diagnostics",
            diagnostics_dict(py, &self.sim.diagnostics())?,
        )?;
        d.set_item(
            "worst_diagnostics",
            diagnostics_dict(py, self.sim.worst_diagnostics())?,
        )?;
        let recoveries = serde_json::to_value(self.sim.recoveries())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        d.set_item("recoveries", json_to_py(py, &recoveries)?)?;
        Ok(d)
    }

    /// Simulated time (turnover times).
    #[getter]
    fn time(&self) -> f64 {
        self.sim.time()
    }

    /// The scene as resolved (every default filled in), as the runner's summary.json writes it.
    #[getter]
    fn scene<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v =
            serde_json::to_value(&self.scene).map_err(|e| PyValueError::new_err(e.to_string()))?;
        json_to_py(py, &v)
    }

    /// The full integrator state, to `restore` later (in this or an equal Simulation).
    fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            inner: self.sim.checkpoint(),
        }
    }

    /// Continues from `checkpoint`, which must come from a simulation of the same scene.
    fn restore(&mut self, checkpoint: &Checkpoint) -> PyResult<()> {
        self.sim = engine::fiber::Simulation::restore(
            &self.scene.spec,
            &checkpoint.inner,
            self.scene.samples_per_time,
        )
        .map_err(|e| PyValueError::new_err(format!("checkpoint: {e}")))?;
        self.started = true;
        Ok(())
    }

    fn __repr__(&self) -> String {
        format!(
            "Simulation(t={}, points={}, seed={})",
            self.sim.time(),
            self.scene.spec.numerics.points,
            self.scene.seed
        )
    }
}

impl Simulation {
    /// Samples `spt` times per turnover time: a fresh simulation of the scene, allowed only
    /// before the first run.
    fn set_samples_per_time(&mut self, spt: f64) -> PyResult<()> {
        if spt == self.scene.samples_per_time {
            return Ok(());
        }
        if self.started {
            return Err(PyValueError::new_err(format!(
                "samples_per_time: this simulation samples {} times per turnover time since it started; give samples_per_time to Simulation(...) or before the first run",
                self.scene.samples_per_time
            )));
        }
        let mut scene = self.scene.clone();
        scene.samples_per_time = spt;
        let sim =
            engine::fiber::Simulation::new(&scene.spec, scene.seed, spt).map_err(fiber_error)?;
        (self.scene, self.sim) = (scene, sim);
        Ok(())
    }

    /// Integrates to time `until` without the GIL, collecting every sample, and returns them
    /// with the integration's result; Ctrl-C stops at a sample (a `KeyboardInterrupt` saying
    /// where), and the state stays there.
    fn integrate(
        &mut self,
        py: Python<'_>,
        until: f64,
    ) -> PyResult<(Collected, Result<(), FiberError>)> {
        let mut collected = Collected {
            times: Vec::new(),
            positions: Vec::new(),
            diagnostics: Vec::new(),
        };
        let mut interrupted: Option<PyErr> = None;
        let sim = &mut self.sim;
        let result = py.allow_threads(|| {
            sim.run_sampled(until, &mut |s| {
                collected.times.push(s.time);
                collected.positions.push(s.positions.to_vec());
                collected.diagnostics.push(s.diagnostics.clone());
                // Ctrl-C: the state stays at this sample, so a later `run` goes on from it.
                match Python::with_gil(|py| py.check_signals()) {
                    Ok(()) => true,
                    Err(e) => {
                        interrupted = Some(e);
                        false
                    }
                }
            })
        });
        if let Some(e) = interrupted {
            if e.is_instance_of::<PyKeyboardInterrupt>(py) {
                return Err(PyKeyboardInterrupt::new_err(format!(
                    "run interrupted at t = {} ({} samples); the simulation continues from there on the next run()",
                    self.sim.time(),
                    collected.times.len()
                )));
            }
            return Err(e);
        }
        Ok((collected, result))
    }
}

/// The knots of open chains, analysed in parallel without the GIL; None where the analysis
/// failed.
fn analyse(
    py: Python<'_>,
    positions: &[Vec<[f64; 3]>],
    closure: engine::knot::Closure,
    locate: bool,
) -> Vec<Option<Knot>> {
    let options = KnotOptions {
        closure,
        locate,
        ..KnotOptions::default()
    };
    let how = Analysis {
        closed: false,
        homfly_budget: None,
    };
    py.allow_threads(|| {
        knots::analyze_all(positions, &options, how)
            .into_iter()
            .map(Result::ok)
            .collect()
    })
}

fn build_run(
    py: Python<'_>,
    c: Collected,
    analysed: Option<Vec<Option<Knot>>>,
    status: &str,
    error: Option<FiberError>,
) -> PyResult<Run> {
    let s = c.times.len();
    let n = c.positions.first().map_or(0, Vec::len);
    let flat: Vec<f64> = c.positions.iter().flatten().flatten().copied().collect();
    let positions = PyArray1::from_vec(py, flat).reshape([s, n, 3])?;
    let (mut start, mut end, mut length) = (vec![-1i64; s], vec![-1i64; s], vec![0.0; s]);
    let knots = match &analysed {
        Some(list) => {
            let mut names = Vec::with_capacity(s);
            for (i, k) in list.iter().enumerate() {
                match k {
                    Some(k) => {
                        names.push(k.name().to_string());
                        if let Some((a, b, l)) = k.portion_span() {
                            (start[i], end[i], length[i]) = (a as i64, b as i64, l);
                        }
                    }
                    None => names.push("?".to_string()),
                }
            }
            names.into_pyobject(py)?.into_any().unbind()
        }
        None => py.None(),
    };
    let diag = PyDict::new(py);
    let column = |f: fn(&Diagnostics) -> f64| c.diagnostics.iter().map(f).collect::<Vec<_>>();
    diag.set_item(
        "length_error",
        PyArray1::from_vec(py, column(|d| d.length_error)),
    )?;
    diag.set_item(
        "max_stretch_error",
        PyArray1::from_vec(py, column(|d| d.max_stretch_error)),
    )?;
    diag.set_item(
        "min_distance",
        PyArray1::from_vec(py, column(|d| d.min_distance)),
    )?;
    diag.set_item(
        "active_contacts",
        PyArray1::from_vec(
            py,
            c.diagnostics
                .iter()
                .map(|d| d.active_contacts as i64)
                .collect(),
        ),
    )?;
    diag.set_item(
        "steps",
        PyArray1::from_vec(py, c.diagnostics.iter().map(|d| d.steps).collect()),
    )?;
    Ok(Run {
        times: PyArray1::from_vec(py, c.times).into_any().unbind(),
        positions: positions.into_any().unbind(),
        knots,
        start: PyArray1::from_vec(py, start).into_any().unbind(),
        end: PyArray1::from_vec(py, end).into_any().unbind(),
        length: PyArray1::from_vec(py, length).into_any().unbind(),
        diagnostics: diag.into_any().unbind(),
        status: status.to_string(),
        error: error.map(|e| e.to_string()),
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Simulation>()?;
    m.add_class::<Checkpoint>()?;
    m.add_class::<Run>()?;
    Ok(())
}
