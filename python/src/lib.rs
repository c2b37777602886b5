//! `knotflow._core`: the engine and the runner's readers behind a small pyo3 surface. The Python
//! package (`knotflow/`) wraps it with argument handling, docstrings and pandas tables; nothing
//! here re-implements a rule of the engine or the runner: scenes go through the runner's
//! `SceneConfig::resolve`, curves through the engine's checks, results files through
//! `ResultsFile::read`, probabilities through `engine::stats`.

mod curves;
mod flows;
mod knots;
mod results;
mod sim;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    if let Some(message) = engine::platform::unsupported_cpu_message() {
        return Err(pyo3::exceptions::PyImportError::new_err(message));
    }
    m.add("NUMERICS_VERSION", engine::NUMERICS_VERSION)?;
    m.add("RESULTS_FORMAT", runner::results::FORMAT)?;
    m.add("RESULTS_VERSION", runner::results::VERSION)?;
    knots::register(m)?;
    sim::register(m)?;
    flows::register(m)?;
    results::register(m)?;
    Ok(())
}
