//! knotflow: re-exports the engine and runner so that `tests/` can drive the pipeline end to end.
pub use engine;
pub use runner;
