//! Knot lifetimes (Favier Fig. 6b) and sizes (Fig. 7a), with log-binned PDFs.
//!
//! A lifetime is the duration of a run of consecutive knotted samples (whatever the knot type:
//! a 3_1 turning into a 5_2 without untying is one knot). It is measured as
//! `t_last − t_first + Δt` with Δt the sample interval, so that a knot seen in one sample lives
//! Δt. A run still knotted at the last sample is **right-censored**: its true lifetime is longer
//! than measured. Censored runs are returned apart and left out of the PDF (which is then biased
//! low for lifetimes comparable to the run duration; the report says how many were censored).
//! A run already knotted at the first sample (the series starts after the transient) is
//! left-censored and treated the same way.

use super::KnotSeries;

/// Ideal ropelength of the trefoil (Denne et al. 2006, quoted in Favier Fig. 6a): its length in
/// units of the tube *diameter*. The tube here has diameter 2 r0 (contact acts below 2 r0), so
/// the bound on a knot's arc length is `TREFOIL_ROPELENGTH · 2 r0`; Favier's caption writes
/// 16.372 r0.
pub const TREFOIL_ROPELENGTH: f64 = 16.372;

/// Knot runs of one series.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Lifetimes {
    /// Lifetimes of knots seen to appear and disappear.
    pub complete: Vec<f64>,
    /// Measured (lower-bound) lifetimes of knots present at the start or end of the series.
    pub censored: Vec<f64>,
}

impl Lifetimes {
    /// The knotted runs of one series: a run's lifetime is its number of samples times the
    /// sample interval; runs touching either end of the series are censored.
    pub fn from_series(series: &KnotSeries) -> Self {
        let mut out = Self::default();
        let n = series.len();
        let dt = sample_interval(series);
        let mut i = 0;
        while i < n {
            if !series.is_knotted(i) {
                i += 1;
                continue;
            }
            let first = i;
            while i < n && series.is_knotted(i) {
                i += 1;
            }
            let last = i - 1;
            let life = series.time[last] - series.time[first] + dt;
            if first == 0 || last == n - 1 {
                out.censored.push(life);
            } else {
                out.complete.push(life);
            }
        }
        out
    }

    /// Appends another series' runs.
    pub fn extend(&mut self, other: Lifetimes) {
        self.complete.extend(other.complete);
        self.censored.extend(other.censored);
    }

    /// Number of knotting events (runs), censored or not.
    pub fn events(&self) -> usize {
        self.complete.len() + self.censored.len()
    }
}

/// Median spacing between samples (robust to a missing sample); 0 for fewer than 2 samples.
pub fn sample_interval(series: &KnotSeries) -> f64 {
    let mut d: Vec<f64> = series.time.windows(2).map(|w| w[1] - w[0]).collect();
    if d.is_empty() {
        return 0.0;
    }
    d.sort_by(f64::total_cmp);
    d[d.len() / 2]
}

/// Number of runs of knotted samples in a series.
pub fn knot_events(series: &KnotSeries) -> usize {
    (0..series.len())
        .filter(|&i| series.is_knotted(i) && (i == 0 || !series.is_knotted(i - 1)))
        .count()
}

/// Sizes (arc length of the knotted portion) of every knotted, located sample.
pub fn knot_sizes(series: &[&KnotSeries]) -> Vec<f64> {
    series
        .iter()
        .flat_map(|s| {
            (0..s.len())
                .filter(|&i| s.is_knotted(i) && s.size[i] > 0.0)
                .map(|i| s.size[i])
        })
        .collect()
}

/// A probability density on bins.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Pdf {
    /// Bin edges (bins + 1 of them).
    pub edges: Vec<f64>,
    /// Density per bin: count / (total · width); integrates to 1 over the bins.
    pub density: Vec<f64>,
    /// Counts per bin.
    pub counts: Vec<usize>,
    /// Values counted (finite, within the edges).
    pub total: usize,
}

impl Pdf {
    /// Geometric (log) or arithmetic bin centres.
    pub fn centres(&self, log: bool) -> Vec<f64> {
        self.edges
            .windows(2)
            .map(|w| {
                if log {
                    (w[0] * w[1]).sqrt()
                } else {
                    0.5 * (w[0] + w[1])
                }
            })
            .collect()
    }
}

/// PDF with logarithmically spaced bins between the smallest and largest positive values.
/// `None` when there are no positive values.
pub fn log_binned_pdf(values: &[f64], bins_per_decade: usize) -> Option<Pdf> {
    let positive: Vec<f64> = values
        .iter()
        .copied()
        .filter(|v| v.is_finite() && *v > 0.0)
        .collect();
    let lo = positive.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = positive.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if positive.is_empty() {
        return None;
    }
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo / 1.5, hi * 1.5)
    };
    let decades = (hi / lo).log10();
    let bins = ((decades * bins_per_decade as f64).ceil() as usize).max(1);
    let edges: Vec<f64> = (0..=bins)
        .map(|k| lo * 10f64.powf(decades * k as f64 / bins as f64))
        .collect();
    Some(histogram(&positive, edges, true))
}

/// PDF with `bins` equal bins over [lo, hi]. `None` when there are no finite values.
pub fn linear_pdf(values: &[f64], bins: usize) -> Option<Pdf> {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    if finite.is_empty() {
        return None;
    }
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, hi + 0.5)
    };
    let bins = bins.max(1);
    let edges: Vec<f64> = (0..=bins)
        .map(|k| lo + (hi - lo) * k as f64 / bins as f64)
        .collect();
    Some(histogram(&finite, edges, false))
}

fn histogram(values: &[f64], edges: Vec<f64>, log: bool) -> Pdf {
    let bins = edges.len() - 1;
    let (lo, hi) = (edges[0], edges[bins]);
    let mut counts = vec![0usize; bins];
    for &v in values {
        let f = if log {
            (v / lo).ln() / (hi / lo).ln()
        } else {
            (v - lo) / (hi - lo)
        };
        let k = ((f * bins as f64).floor() as isize).clamp(0, bins as isize - 1) as usize;
        counts[k] += 1;
    }
    let total = values.len();
    let density = counts
        .iter()
        .zip(edges.windows(2))
        .map(|(&c, w)| c as f64 / (total as f64 * (w[1] - w[0])))
        .collect();
    Pdf {
        edges,
        density,
        counts,
        total,
    }
}
