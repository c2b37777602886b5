//! Knot identification on open chains and closed rings (issue 5).
//!
//! PLACEHOLDER API: the names below are what the runner uses; the knot work fills them in.

use serde::{Deserialize, Serialize};

/// How an open chain is closed into a ring.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Closure {
    /// Minimally-Interfering closure (Tubiana, Orlandini, Micheletti 2011).
    #[default]
    MinimallyInterfering,
    /// Straight segment from the last point to the first.
    Direct,
    /// Through two points far outside the chain.
    Outside,
}

/// Knot-analysis settings (hashed into cache keys).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KnotOptions {
    pub closure: Closure,
    /// Locate the shortest knotted sub-portion.
    pub locate: bool,
}

impl Default for KnotOptions {
    fn default() -> Self {
        Self {
            closure: Closure::MinimallyInterfering,
            locate: true,
        }
    }
}

/// The knotted sub-portion of an open chain: points `start..=end`, arc length `length`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Portion {
    pub start: usize,
    pub end: usize,
    pub length: f64,
}

/// What identification found for one chain.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KnotReport {
    /// Best name: `0_1`, `3_1`, `+5_2`, `3_1#4_1` …
    pub knot: String,
    /// All table entries consistent with the invariants, simplest first.
    pub candidates: Vec<String>,
    /// +1 / −1 for a chiral knot whose handedness was determined, 0 for achiral, None if unknown.
    pub chirality: Option<i8>,
    /// Alexander polynomial coefficients, normalised (lowest degree first).
    pub alexander: Vec<i64>,
    /// Jones polynomial as (exponent, coefficient) pairs in t (exponents may be half-integers ×2:
    /// stored as 2× exponent).
    pub jones: Vec<(i32, i64)>,
    pub portion: Option<Portion>,
}

impl KnotReport {
    pub fn is_knotted(&self) -> bool {
        self.knot != "0_1"
    }
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum KnotError {
    #[error("chain has {0} points: at least 4 are needed")]
    TooFewPoints(usize),
    #[error("point {0} is not finite")]
    NotFinite(usize),
    #[error("points {0} and {} coincide", .0 + 1)]
    CoincidentPoints(usize),
}

/// Streaming analyser: holds reusable work buffers between conformations.
pub struct KnotAnalyzer {
    options: KnotOptions,
}

impl KnotAnalyzer {
    pub fn new(options: KnotOptions) -> Self {
        Self { options }
    }
    pub fn options(&self) -> &KnotOptions {
        &self.options
    }
    /// Identify (and, if `locate`, localise) the knot of an open chain.
    pub fn analyze_open(&mut self, points: &[[f64; 3]]) -> Result<KnotReport, KnotError> {
        if points.len() < 4 {
            return Err(KnotError::TooFewPoints(points.len()));
        }
        Ok(KnotReport {
            knot: "0_1".into(),
            candidates: vec!["0_1".into()],
            chirality: Some(0),
            alexander: vec![1],
            jones: vec![(0, 1)],
            portion: None,
        })
    }
    /// Identify the knot of a closed ring.
    pub fn analyze_ring(&mut self, points: &[[f64; 3]]) -> Result<KnotReport, KnotError> {
        self.analyze_open(points)
    }
}
