//! The raw manifest blocks: serde types that only parse (`deny_unknown_fields`); their field
//! names are also the lists of valid keys for suggestions.

use serde::{Deserialize, Serialize};
use serde_yaml::Mapping;

/// Top-level manifest keys.
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawManifest {
    /// File-name-safe identifier; reports are written as `<name>.md`.
    pub name: Option<String>,
    pub title: Option<String>,
    pub description: Option<String>,
    /// Profile used when `--profile` is not given (default: none, the base values).
    pub default_profile: Option<String>,
    /// Scene keys (see [`SceneConfig`](crate::scene::SceneConfig)), except `duration`, `samples_per_time`, `seed`.
    pub scene: Option<Mapping>,
    pub run: Option<Mapping>,
    pub analysis: Option<Mapping>,
    /// Scene key → list of values, `{log: [a, b], points: n}` or `{linear: [a, b], points: n}`.
    pub sweep: Option<Mapping>,
    /// How several swept keys combine: `product` (default) or `zip`.
    pub combine: Option<Combine>,
    /// Named overrides of `scene`, `run`, `analysis`, `sweep` and `combine`.
    pub profiles: Option<Mapping>,
    pub report: Option<Mapping>,
}

/// The raw `run:` block.
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRun {
    /// Turnover times per realization. Default 100.
    pub duration: Option<f64>,
    /// Initial time not analysed. Default 0.
    pub transient: Option<f64>,
    /// A later transient at some points: `{by: <swept key>, points: [[value, transient], …]}`.
    pub transient_law: Option<RawSweptLaw>,
    /// Samples per turnover time. Default 4 (the paper's).
    pub samples_per_time: Option<f64>,
    /// Realizations per sweep point. Default 1.
    pub realizations: Option<usize>,
    /// Checkpoint interval in turnover times. Default 100.
    pub checkpoint_every: Option<f64>,
    /// A precision instead of a count: `{relative_error, max_turnover_times, extend, budget_law}`.
    pub target: Option<RawTarget>,
}

/// The raw `run.transient_law:` and `run.target.budget_law:` blocks.
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSweptLaw {
    pub by: String,
    pub points: Vec<[f64; 2]>,
}

/// The raw `run.target:` block (`relative_error` and `max_turnover_times` required).
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawTarget {
    pub relative_error: f64,
    pub max_turnover_times: f64,
    /// Whether rounds may lengthen realizations. Default true.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extend: Option<bool>,
    /// A larger budget at some points: `{by: <swept key>, points: [[value, budget], …]}`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub budget_law: Option<RawSweptLaw>,
}

/// The raw `analysis:` block: the engine's [`KnotOptions`](engine::knot::KnotOptions) keys plus `snapshots`.
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAnalysisExtra {
    /// Knotted conformations kept per realization (first of each knot type). Default 6.
    pub snapshots: Option<usize>,
    /// Knot-analyse every sample after the transient. Default true; `false` for scenes that
    /// need only the dynamics (no knot series, no snapshots; the knot options are then not
    /// part of the cache key).
    pub knots: Option<bool>,
    /// Turnover times between the three conformations kept of a tight-knot transition
    /// (Favier Fig. 6b; needs `locate: true`). Default: none kept.
    pub transition_interval: Option<f64>,
}

/// One profile.
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawProfile {
    pub scene: Option<Mapping>,
    pub run: Option<Mapping>,
    pub analysis: Option<Mapping>,
    pub sweep: Option<Mapping>,
    pub combine: Option<Combine>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Combine {
    #[default]
    Product,
    Zip,
}
