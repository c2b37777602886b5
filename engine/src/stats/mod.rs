//! Statistics of knotting (issue 4): probabilities with error bars, fits, knot-type ratios,
//! lifetimes and sizes. Independent of the runner: it works on [`KnotSeries`].

use serde::{Deserialize, Serialize};

pub mod fit;
pub mod knot_types;
pub mod lifetimes;
pub mod probability;

pub use fit::{
    fit_amplitude, fit_points, FitError, FitGuard, FitModel, FitPoint, RealizationCounts, Verdict,
};
pub use knot_types::{parse_knot_name, KnotType, KnotTypeCounts};
pub use lifetimes::{knot_events, knot_sizes, log_binned_pdf, Lifetimes, Pdf, TREFOIL_ROPELENGTH};
pub use probability::{knot_probability, probability_from_indicators, ProbabilityEstimate};

/// Per-sample knot state of one realization, stored column-wise so that numpy users can load
/// each column as an array. `kinds[knot[i]]` is the knot name at sample i (`kinds[0]` is `0_1`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct KnotSeries {
    /// Sample times (turnover times).
    pub time: Vec<f64>,
    /// Index into `kinds` per sample.
    pub knot: Vec<u32>,
    /// Distinct knot names seen, `kinds[0] == "0_1"`.
    pub kinds: Vec<String>,
    /// First grid index of the knotted portion, −1 when unknotted or not located.
    pub start: Vec<i64>,
    /// Last grid index of the knotted portion, −1 when unknotted or not located.
    pub end: Vec<i64>,
    /// Arc length of the knotted portion, 0 when unknotted or not located.
    pub size: Vec<f64>,
}

impl KnotSeries {
    pub fn new() -> Self {
        Self {
            kinds: vec!["0_1".to_string()],
            ..Default::default()
        }
    }

    /// Appends one sample.
    pub fn push(&mut self, time: f64, knot: &str, portion: Option<(usize, usize, f64)>) {
        let index = match self.kinds.iter().position(|k| k == knot) {
            Some(i) => i,
            None => {
                self.kinds.push(knot.to_string());
                self.kinds.len() - 1
            }
        };
        self.time.push(time);
        self.knot.push(index as u32);
        let (s, e, l) = portion.map_or((-1, -1, 0.0), |(s, e, l)| (s as i64, e as i64, l));
        self.start.push(s);
        self.end.push(e);
        self.size.push(l);
    }

    pub fn len(&self) -> usize {
        self.time.len()
    }
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
    /// Knot name at sample `i`.
    pub fn knot_name(&self, i: usize) -> &str {
        &self.kinds[self.knot[i] as usize]
    }
    pub fn is_knotted(&self, i: usize) -> bool {
        self.knot[i] != 0
    }
}
