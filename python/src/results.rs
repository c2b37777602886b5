//! Compact results files (`results/<name>/<profile>.jsonl`) read by the runner's own reader,
//! handed to Python as columns; and the engine's probability estimator.

use crate::sim::json_to_py;
use engine::stats::KnotSeries;
use engine::stats::{probability_from_indicators, IntervalMethod};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use runner::record::{Outcome, RealizationRecord};
use runner::results::{ResultsError, ResultsFile};
use std::path::PathBuf;

/// Reads `path`: a dict with `header` (the file's header), `realizations` (one dict per
/// realization) and `samples` (columns over every sample, `record` the realization's row).
#[pyfunction]
fn read_results<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let file = py
        .allow_threads(|| ResultsFile::read(&path))
        .map_err(|e| match e {
            ResultsError::Io { .. } => PyOSError::new_err(e.to_string()),
            other => PyValueError::new_err(other.to_string()),
        })?;
    let header =
        serde_json::to_value(&file.header).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let out = PyDict::new(py);
    out.set_item("header", json_to_py(py, &header)?)?;
    let mut realizations = Vec::with_capacity(file.realizations.len());
    let mut samples = SampleColumns::default();
    for (i, r) in file.realizations.iter().enumerate() {
        realizations.push(realization_dict(py, r)?);
        samples.push(i as i64, &r.series);
    }
    out.set_item("realizations", realizations)?;
    out.set_item("samples", samples.into_dict(py)?)?;
    Ok(out)
}

/// One realization's row of `realizations`: its point, seed, outcome, counts, settings and
/// snapshots.
fn realization_dict<'py>(py: Python<'py>, r: &RealizationRecord) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let point = serde_json::Value::Object(r.point.clone());
    d.set_item("point", json_to_py(py, &point)?)?;
    d.set_item("realization", r.realization)?;
    d.set_item("seed", r.seed)?;
    d.set_item("key", &r.key)?;
    let (status, error) = match &r.outcome {
        Outcome::Completed => ("completed", None),
        Outcome::Recovered { .. } => ("recovered", None),
        Outcome::Failed { error, .. } => ("failed", Some(error.clone())),
    };
    d.set_item("outcome", status)?;
    d.set_item("error", error)?;
    d.set_item("recoveries", r.outcome.recoveries().len())?;
    d.set_item("wall_seconds", r.wall_seconds)?;
    d.set_item("steps", r.steps)?;
    d.set_item("samples", r.series.len())?;
    let knotted = (0..r.series.len())
        .filter(|&k| r.series.is_knotted(k))
        .count();
    d.set_item("knotted", knotted)?;
    d.set_item("samples_per_time", r.settings.run.samples_per_time)?;
    // How far the trajectory was simulated; the transient is in the key of format 1 records
    // only (format 2 holds every sample from t = 0: None).
    d.set_item("duration", r.simulated_duration())?;
    d.set_item("transient", r.settings.run.transient)?;
    let scene = serde_json::to_value(&r.settings.scene)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    d.set_item("scene", json_to_py(py, &scene)?)?;
    let mut snapshots = Vec::with_capacity(r.snapshots.len());
    for snap in &r.snapshots {
        let sd = PyDict::new(py);
        sd.set_item("time", snap.time)?;
        sd.set_item("knot", snap.knot.as_ref().map(|k| k.to_string()))?;
        sd.set_item("start", snap.start)?;
        sd.set_item("end", snap.end)?;
        sd.set_item("positions", crate::curves::to_array(py, &snap.positions)?)?;
        snapshots.push(sd);
    }
    d.set_item("snapshots", snapshots)?;
    Ok(d)
}

/// The `samples` columns: every sample of every realization, `record` its realization's row.
#[derive(Default)]
struct SampleColumns {
    record: Vec<i64>,
    time: Vec<f64>,
    knot: Vec<String>,
    start: Vec<i64>,
    end: Vec<i64>,
    size: Vec<f64>,
}

impl SampleColumns {
    fn push(&mut self, record: i64, s: &KnotSeries) {
        for k in 0..s.len() {
            self.record.push(record);
            self.time.push(s.time[k]);
            self.knot.push(s.knot_at(k).to_string());
            self.start.push(s.start[k]);
            self.end.push(s.end[k]);
            self.size.push(s.size[k]);
        }
    }

    fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let samples = PyDict::new(py);
        samples.set_item("record", PyArray1::from_vec(py, self.record))?;
        samples.set_item("time", PyArray1::from_vec(py, self.time))?;
        samples.set_item("knot", self.knot)?;
        samples.set_item("start", PyArray1::from_vec(py, self.start))?;
        samples.set_item("end", PyArray1::from_vec(py, self.end))?;
        samples.set_item("length", PyArray1::from_vec(py, self.size))?;
        Ok(samples)
    }
}

/// The engine's knot-probability estimate from one knotted/unknotted indicator sequence per
/// realization (in time order), as the reports compute it: a dict of its fields plus
/// `honest_error`, `honest_error_method`, `fit_sigma` and `upper_bound_95`.
#[pyfunction]
fn probability<'py>(
    py: Python<'py>,
    realizations: Vec<PyReadonlyArray1<'py, bool>>,
) -> PyResult<Bound<'py, PyDict>> {
    let indicators: Vec<Vec<bool>> = realizations
        .iter()
        .map(|r| r.as_array().iter().copied().collect())
        .collect();
    let e = py.allow_threads(|| probability_from_indicators(&indicators));
    let d = PyDict::new(py);
    d.set_item("p", e.p)?;
    d.set_item("honest_error", e.honest_error())?;
    d.set_item("honest_error_method", e.honest_error_method())?;
    d.set_item("binomial_error", e.binomial_error)?;
    d.set_item("between_realizations_error", e.between_realizations_error)?;
    d.set_item("batch_means_error", e.batch_means_error)?;
    d.set_item("batch_length", e.batch_length)?;
    d.set_item("autocorrelation_time", e.autocorrelation_time)?;
    d.set_item("effective_samples", e.effective_samples)?;
    d.set_item("samples", e.samples)?;
    d.set_item("knotted", e.knotted)?;
    d.set_item("realizations", e.realizations)?;
    d.set_item("upper_bound_95", e.upper_bound_95())?;
    d.set_item("fit_sigma", e.fit_sigma())?;
    // The start-corrected estimate and its 95 % interval (engine::stats::interval).
    let (low, high) = e.interval_95();
    d.set_item("p_corrected", e.interval.p)?;
    d.set_item("interval_95_low", low)?;
    d.set_item("interval_95_high", high)?;
    let method = match e.interval.method {
        IntervalMethod::Realizations { dof } => format!("realizations (t, {dof} dof)"),
        IntervalMethod::Runs => "runs (Poisson)".to_string(),
        IntervalMethod::RuleOfThree { .. } => "rule of three".to_string(),
        IntervalMethod::Empty => "no samples".to_string(),
    };
    d.set_item("interval_method", method)?;
    d.set_item("upper_bound_95_correlated", e.upper_bound_95_correlated())?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_results, m)?)?;
    m.add_function(wrap_pyfunction!(probability, m)?)?;
    Ok(())
}
