//! One realization's result as stored in the cache (`results/cache/<key>.json`).
//!
//! Format (JSON, readable with `json.load` + `numpy.asarray` on the `series` columns):
//! see README "Cache format".

pub mod prefix;
pub mod transition;

use crate::provenance::Computed;
use crate::settings::TaskSettings;
use engine::fiber::{Diagnostics, FiberError, Recovery};
use engine::stats::{KnotSeries, SampleKnot};
use serde::{Deserialize, Serialize};

/// A conformation kept for figures (3D views): positions and its knotted portion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    pub time: f64,
    /// Stored as the knot's name (`?` when the analysis failed); `null` when the samples were
    /// not knot-analysed (`analysis: {knots: false}`).
    #[serde(default)]
    pub knot: Option<SampleKnot>,
    pub start: i64,
    pub end: i64,
    pub positions: Vec<[f64; 3]>,
}

/// How the realization ended: the one definition that the cache, `runner status` and the
/// reports use.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum Outcome {
    Completed,
    /// Completed, after returning to an earlier sample with a smaller step at least once (see
    /// `Numerics::recovery_levels`); every sample was produced and all of them count.
    Recovered {
        recoveries: Vec<Recovery>,
    },
    /// The engine stopped with a typed error that recovery could not overcome; the series holds
    /// the samples before `time`.
    Failed {
        error: String,
        #[serde(default)]
        time: Option<f64>,
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        recoveries: Vec<Recovery>,
    },
}

impl Outcome {
    /// From the engine's end state: the error that stopped the run (if any) and the
    /// recoveries made on the way.
    pub fn new(error: Option<&FiberError>, recoveries: &[Recovery]) -> Self {
        match error {
            None if recoveries.is_empty() => Outcome::Completed,
            None => Outcome::Recovered {
                recoveries: recoveries.to_vec(),
            },
            Some(e) => Outcome::Failed {
                error: e.to_string(),
                time: e.time(),
                recoveries: recoveries.to_vec(),
            },
        }
    }

    /// The returns to an earlier sample with a smaller step, in order (none when completed
    /// without one).
    pub fn recoveries(&self) -> &[Recovery] {
        match self {
            Outcome::Completed => &[],
            Outcome::Recovered { recoveries } | Outcome::Failed { recoveries, .. } => recoveries,
        }
    }

    /// Whether every sample up to the duration was produced.
    pub fn is_complete(&self) -> bool {
        !matches!(self, Outcome::Failed { .. })
    }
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
    /// Turnover times the trajectory was simulated to (record format 2; absent in format 1,
    /// whose key holds it as `settings.run.duration`). See [`RealizationRecord::format`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    pub outcome: Outcome,
    /// Which code computed it and when (absent in records written before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub computed: Option<Computed>,
    /// Seconds of computing (one core), summed over resumed attempts.
    pub wall_seconds: f64,
    pub steps: u64,
    /// Worst diagnostics over the run (max length error, min distance …).
    pub diagnostics: Diagnostics,
    /// Samples after the transient.
    pub series: KnotSeries,
    /// A few conformations for figures.
    pub snapshots: Vec<Snapshot>,
    /// The three frames of a tight-knot transition (`analysis.transition_interval`; Favier
    /// Fig. 6b), in time order; absent when not asked for or no located knot was framed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub transition: Vec<Snapshot>,
    /// Samples whose knot analysis the budget cut short (`analysis.budget`, issue 26): each
    /// is `unknown` in `series`, and here with its reason. Absent when there were none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub knot_limits: Vec<KnotLimit>,
}

/// One sample the knot budget cut short.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KnotLimit {
    pub time: f64,
    /// Crossings of the reduced diagram.
    pub crossings: usize,
    pub reason: engine::knot::LimitReason,
    /// Invariants not computed.
    pub skipped: Vec<engine::knot::Invariant>,
    /// |Δ(−1)| in decimal, when computed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub determinant: Option<String>,
}

impl KnotLimit {
    /// From a report the budget limited, at sample time `time`.
    pub fn new(time: f64, r: &engine::knot::KnotReport) -> Option<Self> {
        let l = r.limited.as_ref()?;
        Some(Self {
            time,
            crossings: r.crossings,
            reason: l.reason,
            skipped: l.skipped.clone(),
            determinant: l.determinant.clone(),
        })
    }
}

/// A test record of one unknotted and one knotted sample whose key is that of its settings
/// (realization `r`, simulated to t = 1, `wall` seconds of computing).
#[cfg(test)]
pub(crate) fn test_record(r: usize, wall: f64) -> RealizationRecord {
    let mut series = KnotSeries::new();
    series.push(0.0, &engine::knot::KnotName::Unknot, None);
    series.push(0.25, &"3_1".parse().unwrap(), Some((2, 9, 0.1 + 0.2)));
    let settings = crate::settings::TaskSettings {
        analysis: Default::default(),
        engine: engine::NUMERICS_VERSION.into(),
        realization: r,
        run: crate::settings::RunIdentity {
            duration: None,
            transient: None,
            samples_per_time: 4.0,
        },
        scene: engine::fiber::SceneSpec {
            flow: engine::flow::FlowSpec::from_label("L7").unwrap(),
            physics: Default::default(),
            numerics: Default::default(),
            initial: engine::fiber::Initial::RandomStraight,
        },
    };
    RealizationRecord {
        key: settings.key().unwrap(),
        engine_version: engine::NUMERICS_VERSION.into(),
        settings,
        point: serde_json::Map::new(),
        realization: r,
        seed: 7,
        duration: Some(1.0),
        outcome: Outcome::Completed,
        computed: None,
        wall_seconds: wall,
        steps: 10,
        diagnostics: Diagnostics {
            min_distance: f64::MAX,
            ..Default::default()
        },
        series,
        snapshots: vec![],
        transition: vec![],
        knot_limits: Vec::new(),
    }
}
