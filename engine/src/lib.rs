//! knotflow engine: an inextensible elastic fiber advected by steady (ABC) flows, with
//! self-contact; knot identification on open chains; statistics of knotting.
//!
//! The engine has no CLI, YAML or file-format code: the `runner` crate owns those.

// Index loops mirror the stencil and band formulas they implement.
#![allow(clippy::needless_range_loop)]

pub mod fiber;
pub mod flow;
pub mod knot;
pub mod linalg;
pub mod stats;

/// Version of the engine's numerics. Bump it whenever a change would alter any result for the
/// same settings: it is part of every cache key.
pub const NUMERICS_VERSION: &str = "knotflow-numerics-2";
