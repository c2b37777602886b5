//! Statistics of knotting (issue 4): probabilities with error bars, fits, knot-type ratios,
//! lifetimes and sizes. Independent of the runner: it works on [`KnotSeries`].

use crate::knot::{KnotName, KnotNameError};
use std::fmt;
use std::str::FromStr;

pub mod consistency;
pub mod fit;
pub mod hypothesis;
pub mod interval;
pub mod knot_types;
pub mod lifetimes;
pub mod probability;
pub mod quantiles;
pub mod stationarity;

pub use consistency::{chi2_survival, standardised_difference};
pub use fit::{
    fit_amplitude, fit_points, test_published, FitError, FitGuard, FitModel, FitPoint, JointTest,
    RealizationCounts, Verdict,
};
pub use hypothesis::{
    common_mean, difference_z, equivalence, mode_over_groups, spearman, Bracketed, CommonMean,
    CountDifference, Mode, Outcome, RankCorrelation,
};
pub use interval::{interval_from_indicators, IntervalEstimate, IntervalMethod, StartBias};
pub use knot_types::KnotTypeCounts;
pub use lifetimes::{knot_events, knot_sizes, log_binned_pdf, Lifetimes, Pdf, TREFOIL_ROPELENGTH};
pub use probability::{
    knot_probability, probability_from_indicators, probability_with_sampling, Correlation,
    NotMeasured, ProbabilityEstimate,
};
pub use quantiles::{poisson_limits_95, student_t_quantile};
pub use stationarity::{early_against_late, Drift, EarlyLate};

/// What the analysis of one sample gave: a knot name, or a failure (e.g. coincident points).
/// Stored as the name, or `?` for a failure.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum SampleKnot {
    /// The identified knot.
    Knot(KnotName),
    /// The analysis failed; the sample has no knot type.
    AnalysisFailed,
}

impl SampleKnot {
    /// The knot name, if the analysis succeeded.
    pub fn name(&self) -> Option<&KnotName> {
        match self {
            Self::Knot(k) => Some(k),
            Self::AnalysisFailed => None,
        }
    }
}

impl fmt::Display for SampleKnot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Knot(k) => write!(f, "{k}"),
            Self::AnalysisFailed => write!(f, "?"),
        }
    }
}

impl FromStr for SampleKnot {
    type Err = KnotNameError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s == "?" {
            return Ok(Self::AnalysisFailed);
        }
        s.parse().map(Self::Knot)
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for SampleKnot {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for SampleKnot {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = <std::borrow::Cow<'de, str>>::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// Per-sample knot state of one realization, stored column-wise so that numpy users can load
/// each column as an array. `kinds[knot[i]]` is the knot at sample i (`kinds[0]` is `0_1`).
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct KnotSeries {
    /// Sample times (turnover times).
    pub time: Vec<f64>,
    /// Index into `kinds` per sample.
    pub knot: Vec<u32>,
    /// Distinct knots seen, `kinds[0]` the unknot.
    pub kinds: Vec<SampleKnot>,
    /// First grid index of the knotted portion, −1 when unknotted or not located.
    pub start: Vec<i64>,
    /// Last grid index of the knotted portion, −1 when unknotted or not located.
    pub end: Vec<i64>,
    /// Arc length of the knotted portion, 0 when unknotted or not located.
    pub size: Vec<f64>,
}

impl KnotSeries {
    /// An empty series (`kinds` holds the unknot).
    pub fn new() -> Self {
        Self {
            kinds: vec![SampleKnot::Knot(KnotName::Unknot)],
            ..Default::default()
        }
    }

    /// Appends one analysed sample with its knotted portion `(start, end, arc length)`.
    pub fn push(&mut self, time: f64, knot: &KnotName, portion: Option<(usize, usize, f64)>) {
        self.push_sample(time, SampleKnot::Knot(knot.clone()), portion);
    }

    /// Appends a sample whose analysis failed.
    pub fn push_failed(&mut self, time: f64) {
        self.push_sample(time, SampleKnot::AnalysisFailed, None);
    }

    fn push_sample(&mut self, time: f64, knot: SampleKnot, portion: Option<(usize, usize, f64)>) {
        let index = match self.kinds.iter().position(|k| *k == knot) {
            Some(i) => i,
            None => {
                self.kinds.push(knot);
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

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }
    /// No samples.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
    /// The knot at sample `i`.
    pub fn knot_at(&self, i: usize) -> &SampleKnot {
        &self.kinds[self.knot[i] as usize]
    }
    /// Sample `i` is not the unknot (a failed analysis counts as knotted, as it always has:
    /// the statistics see only "unknot or not").
    pub fn is_knotted(&self, i: usize) -> bool {
        self.knot[i] != 0
    }
}
