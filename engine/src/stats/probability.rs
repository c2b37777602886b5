//! Knot probability at one parameter point, with three error bars:
//!
//! - **binomial** √(p(1−p)/n): the paper's, exact only if every sample were independent;
//! - **between realizations**: the cluster-sampling variance of the ratio estimator
//!   p = Σk_r / Σn_r over realizations r (independent by construction), valid for any
//!   correlation within a realization;
//! - **batch means**: each series cut into contiguous batches longer than the correlation time;
//!   the spread of batch fractions gives the error of their mean.
//!
//! The integrated autocorrelation time τ (in samples, Sokal's self-consistent window) gives the
//! effective sample size n_eff = n / τ.
//!
//! Beside them, [`ProbabilityEstimate::interval`] holds the estimate and 95 % interval of
//! issue 21 (corrected for the unknotted start, t quantiles for few realizations, Poisson limits
//! on the knotting episodes; see [`super::interval`]), and [`ProbabilityEstimate::correlation`]
//! says when τ, n_eff and the honest error were not measured at all.

use super::interval::{interval_from_indicators, IntervalEstimate, IntervalMethod};
use super::KnotSeries;
use std::fmt;

/// Knot probability of one parameter point and its error bars.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ProbabilityEstimate {
    /// Fraction of knotted samples over all realizations.
    pub p: f64,
    /// Samples in total.
    pub samples: usize,
    /// Knotted samples in total.
    pub knotted: usize,
    /// Realizations with at least one sample.
    pub realizations: usize,
    /// √(p(1−p)/n), treating samples as independent (the paper's error bar).
    pub binomial_error: f64,
    /// Standard error from the spread of per-realization fractions; `None` with < 2 realizations.
    pub between_realizations_error: Option<f64>,
    /// Standard error from batch means within series; `None` with < 2 batches.
    pub batch_means_error: Option<f64>,
    /// Batch length used for `batch_means_error` (samples).
    pub batch_length: usize,
    /// Integrated autocorrelation time of the knotted indicator, in samples (1 = independent).
    pub autocorrelation_time: f64,
    /// n / τ.
    pub effective_samples: f64,
    /// The estimate corrected for the realizations' start and its 95 % interval (issue 21).
    pub interval: IntervalEstimate,
}

/// Why a point's correlation time, effective sample size and honest error were not measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum NotMeasured {
    /// The point has no samples.
    NoSamples,
    /// No sample is knotted: the indicator is constant, so nothing correlates.
    NoKnottedSample,
    /// Every sample is knotted: the indicator is constant, so nothing correlates.
    NoUnknottedSample,
}

impl fmt::Display for NotMeasured {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::NoSamples => "no samples",
            Self::NoKnottedSample => {
                "no knotted sample: the indicator is constant, so its correlation time, \
                 effective sample size and error are not measured"
            }
            Self::NoUnknottedSample => {
                "every sample knotted: the indicator is constant, so its correlation time, \
                 effective sample size and error are not measured"
            }
        })
    }
}

/// What the correlation within realizations measured, where it could be measured.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Correlation {
    /// Integrated autocorrelation time of the knotted indicator (samples).
    pub autocorrelation_time: f64,
    /// n / τ.
    pub effective_samples: f64,
    /// [`ProbabilityEstimate::honest_error`].
    pub honest_error: f64,
}

/// Fewest realizations for which the between-realization error is preferred as the honest one.
pub const MIN_REALIZATIONS_FOR_SPREAD: usize = 4;

impl ProbabilityEstimate {
    /// The 95 % upper bound 3/n of a point without a knotted sample (the rule of three, n
    /// taken as independent); `None` when it has knots or no samples.
    pub fn upper_bound_95(&self) -> Option<f64> {
        (self.knotted == 0 && self.samples > 0).then(|| 3.0 / self.samples as f64)
    }

    /// The 95 % interval of P (issue 21): it covers at ≥ 0.90 on the synthetic processes of
    /// `tests/integration/stats_coverage.rs` (see [`super::interval`] for how). It brackets
    /// [`IntervalEstimate::p`], the start-corrected estimate, which can exceed [`Self::p`].
    /// (NaN, NaN) without samples.
    pub fn interval_95(&self) -> (f64, f64) {
        (self.interval.low, self.interval.high)
    }

    /// The 95 % upper bound of a point without a knotted sample, counting correlation: the
    /// rule of three on the effective number of independent samples n / τ, τ assumed to be one
    /// turnover time (the flow's decorrelation time; nothing at such a point measures it, and
    /// knots that would live ℓ turnover times make the bound ℓ times larger). `None` when the
    /// point has knots or no samples.
    pub fn upper_bound_95_correlated(&self) -> Option<f64> {
        match self.interval.method {
            IntervalMethod::RuleOfThree { .. } if self.knotted == 0 => Some(self.interval.high),
            _ => None,
        }
    }

    /// τ, n_eff and the honest error, or why they were not measured (a constant indicator has
    /// nothing to correlate: the fields of `self` then hold placeholders, not measurements).
    pub fn correlation(&self) -> Result<Correlation, NotMeasured> {
        if self.samples == 0 {
            Err(NotMeasured::NoSamples)
        } else if self.knotted == 0 {
            Err(NotMeasured::NoKnottedSample)
        } else if self.knotted == self.samples {
            Err(NotMeasured::NoUnknottedSample)
        } else {
            Ok(Correlation {
                autocorrelation_time: self.autocorrelation_time,
                effective_samples: self.effective_samples,
                honest_error: self.honest_error(),
            })
        }
    }

    /// The error bar that accounts for correlation. With at least
    /// [`MIN_REALIZATIONS_FOR_SPREAD`] realizations and batch means as well, the larger of the
    /// two: either alone can come out low (the spread of a few realizations has few degrees of
    /// freedom; batch means miss correlations longer than a batch). Otherwise batch means, else
    /// the spread between realizations, else the binomial error inflated by √τ.
    pub fn honest_error(&self) -> f64 {
        match self.honest_choice() {
            Some((e, _)) => e,
            None => self.binomial_error * self.autocorrelation_time.max(1.0).sqrt(),
        }
    }

    /// Which estimate [`Self::honest_error`] used, for reports.
    pub fn honest_error_method(&self) -> &'static str {
        self.honest_choice().map_or("binomial × √τ", |(_, m)| m)
    }

    fn honest_choice(&self) -> Option<(f64, &'static str)> {
        const BETWEEN: &str = "between realizations";
        const BATCH: &str = "batch means";
        match (self.between_realizations_error, self.batch_means_error) {
            (Some(a), Some(b)) if self.realizations >= MIN_REALIZATIONS_FOR_SPREAD => {
                Some(if a >= b { (a, BETWEEN) } else { (b, BATCH) })
            }
            (_, Some(b)) => Some((b, BATCH)),
            (Some(a), None) => Some((a, BETWEEN)),
            (None, None) => None,
        }
    }

    /// Error bar to weight fits with: the 95 % interval's width over 3.92 (issue 21: the
    /// honest error runs low with few realizations and long-lived knots), floored for points
    /// with no (or only) knotted samples by the binomial error of (k + ½)/(n_eff + 1), so that
    /// a zero count still carries information instead of an infinite weight.
    pub fn fit_sigma(&self) -> f64 {
        let n_eff = self.effective_samples.max(1.0);
        let p_floor = (self.p * n_eff + 0.5) / (n_eff + 1.0);
        let floor = (p_floor * (1.0 - p_floor) / n_eff).sqrt();
        let (low, high) = self.interval_95();
        let width = (high - low) / (2.0 * super::hypothesis::Z_95);
        if width.is_finite() {
            width.max(floor)
        } else {
            floor
        }
    }
}

/// Knot probability from the series of all realizations at one parameter point.
///
/// ```
/// use engine::knot::KnotName;
/// use engine::stats::{knot_probability, KnotSeries};
///
/// let trefoil: KnotName = "+3_1".parse().unwrap();
/// let mut a = KnotSeries::new();
/// for i in 0..4 {
///     let knot = if i < 3 { &KnotName::Unknot } else { &trefoil };
///     a.push(0.25 * i as f64, knot, None);
/// }
/// let mut b = KnotSeries::new();
/// b.push(0.0, &trefoil, Some((10, 60, 1.5))); // knotted portion: points 10..=60
/// let p = knot_probability(&[&a, &b]);
/// assert_eq!((p.samples, p.knotted, p.realizations), (5, 2, 2));
/// assert_eq!(p.p, 0.4);
/// ```
pub fn knot_probability(series: &[&KnotSeries]) -> ProbabilityEstimate {
    let indicators: Vec<Vec<bool>> = series
        .iter()
        .filter(|s| !s.is_empty())
        .map(|s| (0..s.len()).map(|i| s.is_knotted(i)).collect())
        .collect();
    // Samples per turnover time, from the densest series' mean spacing.
    let per_turnover = series
        .iter()
        .filter(|s| s.len() >= 2)
        .map(|s| (s.len() - 1) as f64 / (s.time[s.len() - 1] - s.time[0]))
        .filter(|r| r.is_finite() && *r > 0.0)
        .fold(None, |best: Option<f64>, r| {
            Some(best.map_or(r, |b| b.max(r)))
        });
    probability_with_sampling(&indicators, per_turnover.unwrap_or(1.0))
}

/// Same as [`knot_probability`] on plain knotted/unknotted sequences (one per realization),
/// their samples taken as one turnover time apart (see [`probability_with_sampling`]).
pub fn probability_from_indicators(realizations: &[Vec<bool>]) -> ProbabilityEstimate {
    probability_with_sampling(realizations, 1.0)
}

/// [`probability_from_indicators`] for samples `samples_per_turnover` to a turnover time: a
/// point without knots is then bounded on n_eff = n / samples_per_turnover independent samples
/// (see [`ProbabilityEstimate::upper_bound_95_correlated`]).
pub fn probability_with_sampling(
    realizations: &[Vec<bool>],
    samples_per_turnover: f64,
) -> ProbabilityEstimate {
    let realizations: Vec<&Vec<bool>> = realizations.iter().filter(|r| !r.is_empty()).collect();
    let samples: usize = realizations.iter().map(|r| r.len()).sum();
    let knotted: usize = realizations
        .iter()
        .map(|r| r.iter().filter(|&&k| k).count())
        .sum();
    let r_count = realizations.len();
    let interval = interval_from_indicators(&realizations, samples_per_turnover);
    if samples == 0 {
        return ProbabilityEstimate {
            p: f64::NAN,
            samples,
            knotted,
            realizations: 0,
            binomial_error: f64::NAN,
            between_realizations_error: None,
            batch_means_error: None,
            batch_length: 0,
            autocorrelation_time: f64::NAN,
            effective_samples: 0.0,
            interval,
        };
    }
    let n = samples as f64;
    let p = knotted as f64 / n;
    let binomial_error = (p * (1.0 - p) / n).sqrt();

    // Ratio estimator variance: R/(R−1) Σ n_r² (f_r − p)² / (Σ n_r)².
    let between_realizations_error = (r_count >= 2).then(|| {
        let ss: f64 = realizations
            .iter()
            .map(|r| {
                let nr = r.len() as f64;
                let kr = r.iter().filter(|&&k| k).count() as f64;
                (kr - p * nr).powi(2)
            })
            .sum();
        let rf = r_count as f64;
        (rf / (rf - 1.0) * ss).sqrt() / n
    });

    let tau = autocorrelation_time(&realizations, p);
    let (batch_means_error, batch_length) = batch_means(&realizations, tau);

    ProbabilityEstimate {
        p,
        samples,
        knotted,
        realizations: r_count,
        binomial_error,
        between_realizations_error,
        batch_means_error,
        batch_length,
        autocorrelation_time: tau,
        effective_samples: n / tau,
        interval,
    }
}

/// Integrated autocorrelation time τ = 1 + 2 Σ_{k=1}^{M} ρ_k of the indicator, pooled over
/// realizations (lags never cross a realization boundary). The window M is the smallest with
/// M ≥ 5 τ(M) (Sokal 1997), which keeps the noise of the far tail out. Returns 1 for a constant
/// series (no variance: nothing to correlate). The window is capped at half the longest series:
/// a τ that reaches the cap is a lower bound, and the batch-means and between-realization
/// errors, which need no window, are then the ones to trust. Autocovariances come from FFTs
/// (O(n log n)), so long, strongly correlated series stay cheap.
fn autocorrelation_time(realizations: &[&Vec<bool>], p: f64) -> f64 {
    let longest = realizations.iter().map(|r| r.len()).max().unwrap_or(0);
    let total: usize = realizations.iter().map(|r| r.len()).sum();
    let centred: Vec<Vec<f64>> = realizations
        .iter()
        .map(|r| r.iter().map(|&k| f64::from(u8::from(k)) - p).collect())
        .collect();
    let c0: f64 = centred.iter().flatten().map(|x| x * x).sum();
    if c0 <= 0.0 {
        return 1.0;
    }
    let variance = c0 / total as f64;
    let pairs = |lag: usize| -> usize { centred.iter().map(|r| r.len().saturating_sub(lag)).sum() };
    // Short windows: direct sums (cheaper than an FFT when τ is a few samples).
    let mut tau = 1.0;
    let direct_lags = DIRECT_LAGS.min(longest / 2);
    for lag in 1..direct_lags {
        let c: f64 = centred
            .iter()
            .filter(|r| r.len() > lag)
            .map(|r| r.iter().zip(&r[lag..]).map(|(a, b)| a * b).sum::<f64>())
            .sum();
        tau += 2.0 * c / pairs(lag) as f64 / variance;
        if lag as f64 >= 5.0 * tau {
            return tau.max(1.0);
        }
    }
    // Long windows: all lags at once by FFT.
    let mut products = vec![0.0; longest];
    for r in &centred {
        for (lag, c) in autocovariance_sums(r).into_iter().enumerate() {
            products[lag] += c;
        }
    }
    let start = direct_lags.max(1);
    for (lag, product) in products.iter().enumerate().take(longest / 2).skip(start) {
        tau += 2.0 * product / pairs(lag) as f64 / variance;
        if lag as f64 >= 5.0 * tau {
            break;
        }
    }
    tau.max(1.0)
}

/// Lags summed directly before switching to FFTs.
const DIRECT_LAGS: usize = 64;

/// Σ_t x_t x_{t+l} for every lag l < len, by zero-padded FFT (Wiener–Khinchin).
fn autocovariance_sums(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    if n == 0 {
        return Vec::new();
    }
    let m = (2 * n).next_power_of_two();
    let mut re = vec![0.0; m];
    let mut im = vec![0.0; m];
    re[..n].copy_from_slice(x);
    fft(&mut re, &mut im, false);
    for k in 0..m {
        re[k] = re[k] * re[k] + im[k] * im[k];
        im[k] = 0.0;
    }
    fft(&mut re, &mut im, true);
    re.truncate(n);
    re
}

/// In-place iterative radix-2 FFT (length a power of two); `inverse` includes the 1/m.
fn fft(re: &mut [f64], im: &mut [f64], inverse: bool) {
    let m = re.len();
    let mut j = 0;
    for i in 1..m {
        let mut bit = m >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let sign = if inverse { 1.0 } else { -1.0 };
    let mut len = 2;
    while len <= m {
        let angle = sign * 2.0 * std::f64::consts::PI / len as f64;
        let (w_im, w_re) = angle.sin_cos();
        for start in (0..m).step_by(len) {
            let (mut u_re, mut u_im) = (1.0, 0.0);
            for k in 0..len / 2 {
                let (a, b) = (start + k, start + k + len / 2);
                let t_re = re[b] * u_re - im[b] * u_im;
                let t_im = re[b] * u_im + im[b] * u_re;
                re[b] = re[a] - t_re;
                im[b] = im[a] - t_im;
                re[a] += t_re;
                im[a] += t_im;
                let next = u_re * w_re - u_im * w_im;
                u_im = u_re * w_im + u_im * w_re;
                u_re = next;
            }
        }
        len <<= 1;
    }
    if inverse {
        let scale = 1.0 / m as f64;
        re.iter_mut().for_each(|v| *v *= scale);
        im.iter_mut().for_each(|v| *v *= scale);
    }
}

/// Batch means: batches of length b = max(⌈10τ⌉, ⌊√n_shortest⌋), shortened to half the data
/// when that would leave fewer than two batches. Batches never cross realizations; a series' tail shorter than b
/// is left out of this estimate only (it still counts in p).
fn batch_means(realizations: &[&Vec<bool>], tau: f64) -> (Option<f64>, usize) {
    let total: usize = realizations.iter().map(|r| r.len()).sum();
    let shortest = realizations.iter().map(|r| r.len()).min().unwrap_or(0);
    let mut b = ((10.0 * tau).ceil() as usize)
        .max((shortest as f64).sqrt() as usize)
        .max(1);
    if total / b < 2 {
        b = (total / 2).max(1);
    }
    let means: Vec<f64> = realizations
        .iter()
        .flat_map(|r| r.chunks_exact(b))
        .map(|c| c.iter().filter(|&&k| k).count() as f64 / b as f64)
        .collect();
    let m = means.len();
    if m < 2 {
        return (None, b);
    }
    let mean = means.iter().sum::<f64>() / m as f64;
    let var = means.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (m as f64 - 1.0);
    (Some((var / m as f64).sqrt()), b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_of_three_bounds_only_points_without_knots() {
        let none = probability_from_indicators(&[vec![false; 300], vec![false; 300]]);
        assert_eq!(none.upper_bound_95(), Some(3.0 / 600.0));
        let some = probability_from_indicators(&[vec![false; 299], vec![true]]);
        assert_eq!(some.upper_bound_95(), None);
        assert_eq!(probability_from_indicators(&[]).upper_bound_95(), None);
    }

    /// A point without knots: τ, n_eff and the honest error are reported as not measured (not
    /// as the placeholders τ = 1, n_eff = n); its correlated bound counts n / τ_assumed.
    #[test]
    fn a_point_without_knots_has_no_measured_correlation() {
        let none = probability_with_sampling(&[vec![false; 400], vec![false; 400]], 4.0);
        assert_eq!(none.correlation(), Err(NotMeasured::NoKnottedSample));
        assert_eq!(none.upper_bound_95(), Some(3.0 / 800.0));
        assert_eq!(none.upper_bound_95_correlated(), Some(3.0 / 200.0));
        assert_eq!(none.interval_95(), (0.0, 3.0 / 200.0));
        let all = probability_from_indicators(&[vec![true; 10]]);
        assert_eq!(all.correlation(), Err(NotMeasured::NoUnknottedSample));
        assert_eq!(all.upper_bound_95_correlated(), None);
        assert_eq!(
            probability_from_indicators(&[]).correlation(),
            Err(NotMeasured::NoSamples)
        );
        let some = probability_from_indicators(&vec![vec![false, true, false, false]; 3]);
        let c = some.correlation().expect("knotted and unknotted samples");
        assert_eq!(c.honest_error, some.honest_error());
        assert_eq!(some.upper_bound_95_correlated(), None);
        assert!(NotMeasured::NoKnottedSample
            .to_string()
            .contains("not measured"));
    }

    #[test]
    fn fft_autocovariance_matches_the_direct_sum() {
        let x: Vec<f64> = (0..37).map(|i| ((i * 7919) % 13) as f64 - 6.0).collect();
        let fast = autocovariance_sums(&x);
        for lag in 0..x.len() {
            let direct: f64 = x.iter().zip(&x[lag..]).map(|(a, b)| a * b).sum();
            // Round-off of an m-point FFT: a few ε · m · Σx².
            assert!(
                (fast[lag] - direct).abs() < 1e-10 * (1.0 + direct.abs()),
                "lag {lag}: {} vs {direct}",
                fast[lag]
            );
        }
    }
}
