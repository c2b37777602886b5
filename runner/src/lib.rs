//! The knotflow runner: manifests, cache, execution, reports. The `runner` binary is a thin
//! layer over this library.

pub mod bench_cmd;
pub mod cache;
pub mod compare_cmd;
pub mod converge_cmd;
pub mod execute;
pub mod export;
pub mod format;
pub mod ftle;
pub mod ftle_cmd;
pub mod gather;
pub mod holdings;
pub mod key;
pub mod knots_cmd;
pub mod lease;
pub mod manifest;
pub mod plan;
#[cfg(feature = "reports")]
pub mod plots;
pub mod progress;
pub mod provenance;
pub mod record;
pub mod report;
pub mod report_cmd;
pub mod results;
pub mod run_cmd;
pub mod scan;
pub mod scene;
pub mod selection;
pub mod settings;
pub mod shard;
pub mod simulate_cmd;
pub mod slurm;
pub mod slurm_cmd;
pub mod status;
pub mod target;

/// The old name of [`key`]'s serialisation half, kept so that existing paths still resolve.
pub use key as canonical;
/// The old name of [`lease`].
pub use lease as claim;
/// The old path of [`record::transition`].
pub use record::transition;
