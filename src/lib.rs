//! knotflow: re-exports the engine and runner so that `tests/` can drive the pipeline end to end.
pub use engine;
pub use runner;

/// The README's Rust snippet, compiled and run as a doc test so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
