//! One realization's result as stored in the cache (`results/cache/<key>.json`).
//!
//! Format (JSON, readable with `json.load` + `numpy.asarray` on the `series` columns):
//! see README "Cache format".

use crate::settings::TaskSettings;
use engine::fiber::Diagnostics;
use engine::stats::{KnotSeries, SampleKnot};
use serde::{Deserialize, Serialize};

/// A conformation kept for figures (3D views): positions and its knotted portion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    pub time: f64,
    /// Stored as the knot's name (`?` when the analysis failed).
    pub knot: SampleKnot,
    pub start: i64,
    pub end: i64,
    pub positions: Vec<[f64; 3]>,
}

/// How the realization ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum Outcome {
    Completed,
    /// The engine stopped with a typed error; the series holds the samples before it.
    Failed {
        error: String,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RealizationRecord {
    /// SHA-256 cache key (hex).
    pub key: String,
    pub engine_version: String,
    /// The settings that were hashed: `key` is the SHA-256 of their canonical JSON.
    pub settings: TaskSettings,
    /// Sweep coordinates of this realization's parameter point, e.g. {"rigidity": 1e-3}.
    pub point: serde_json::Map<String, serde_json::Value>,
    pub realization: usize,
    pub seed: u64,
    pub outcome: Outcome,
    pub wall_seconds: f64,
    pub steps: u64,
    /// Worst diagnostics over the run (max length error, min distance …).
    pub diagnostics: Diagnostics,
    /// Samples after the transient.
    pub series: KnotSeries,
    /// A few conformations for figures.
    pub snapshots: Vec<Snapshot>,
}
