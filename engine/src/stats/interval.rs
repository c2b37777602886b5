//! A 95 % interval for the knot probability that covers (issue 21). Checked on alternating
//! renewal processes with known P (exponential, lognormal and Pareto knotted lifetimes, 4 to
//! 64 realizations, stationary and unknotted starts) in `tests/integration/stats_coverage.rs`.
//!
//! What made the old P ± 1.96 × honest error cover as little as 44 %, and the answer to each:
//!
//! - **Few realizations.** The spread between realizations (independent whatever the
//!   correlation within one) is taken by the jackknife, with Student's t on R − 1 degrees of
//!   freedom, on the scale of P^0.2 (skewed estimates of a small positive P reach further up
//!   than down).
//! - **Heavy-tailed lifetimes.** The knotted samples come in runs; a few long runs carry most of
//!   them, and a sample that missed the rare long ones looks precise. The runs give a second
//!   error: with n runs of lengths L, the knotted total has relative variance
//!   (1 − P)² (1 + CV²)/n (renewal–reward), CV² taken as the largest of the runs' own, that of a
//!   lognormal with the runs' spread of ln L (which a sample without its tail still shows), and
//!   1 (exponential lifetimes, when there are too few runs to tell). Its interval is the exact
//!   (Garwood) Poisson interval of the effective count ν = n / ((1 − P)² (1 + CV²)), which is
//!   also what keeps a point with a handful of knotting episodes honest.
//! - **The unknotted start.** For any stationary binary process E[x_t | x_0] = P + (x_0 − P) ρ(t),
//!   so a realization of n samples holds in expectation P n + (x_0 − P) A knotted samples, with
//!   A = Σ_{t<n} ρ(t) the memory of its first sample: a straight (unknotted) start biases P low
//!   by A/n. The estimate solves the moment equation P = (Σ k_r − Σ x0_r A) / (Σ n_r − Σ A)
//!   instead. For memoryless unknotted waits A = (1 − P)(g + ½), g = E[min(R, n)] the mean
//!   residual life of a knot; the runs of a window of w samples give ⟨L²⟩/2⟨L⟩ = (1/w)∫_0^w g,
//!   and where g still grows as s^γ (heavy tails), g(n) is (1 + γ) times that, γ from the
//!   runs of the realizations' halves.
//!
//! Where knots live longer than [`FLAG_RUN_FRACTION`] of a realization that correction is itself
//! uncertain (a tail is seen only up to the realization's length; for Pareto α = 1.5 lifetimes
//! it removes about 40 % of the bias). Such a point is flagged with the size of its correction,
//! and its upper limit allows for [`FLAG_ALLOWANCE`] times the correction on top of it.

use super::quantiles::{poisson_limits_95, student_t_quantile};
use std::fmt;

/// What one realization contributes to the estimate (sums over its samples and runs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct RealizationSums {
    /// Samples.
    samples: f64,
    /// Knotted samples (the sum of the run lengths).
    knotted: f64,
    /// Its first sample is knotted.
    starts_knotted: bool,
    /// Runs of knotted samples.
    runs: usize,
    /// Σ L² over its runs (samples²).
    run_squares: f64,
    /// Σ L² with the runs cut where the realization's second half begins.
    half_run_squares: f64,
    /// Σ ln L and Σ (ln L)² over its runs.
    log_runs: f64,
    log_run_squares: f64,
    /// The longest run (samples).
    longest_run: f64,
}

impl RealizationSums {
    fn of(series: &[bool]) -> Self {
        let mut sums = Self {
            samples: series.len() as f64,
            starts_knotted: series.first() == Some(&true),
            ..Self::default()
        };
        let half = series.len() / 2;
        let (mut run, mut half_run) = (0.0f64, 0.0f64);
        // A trailing `false` closes the last run.
        for (i, &knotted) in series.iter().chain([&false]).enumerate() {
            if i == half || !knotted {
                sums.half_run_squares += half_run * half_run;
                half_run = 0.0;
            }
            if knotted {
                run += 1.0;
                half_run += 1.0;
            } else if run > 0.0 {
                sums.knotted += run;
                sums.runs += 1;
                sums.run_squares += run * run;
                sums.log_runs += run.ln();
                sums.log_run_squares += run.ln().powi(2);
                sums.longest_run = sums.longest_run.max(run);
                run = 0.0;
            }
        }
        sums
    }
}

/// Longest run, as a fraction of the shortest realization, beyond which the start correction
/// is flagged as uncertain.
pub const FLAG_RUN_FRACTION: f64 = 0.1;

/// How many times its start correction a flagged point's upper limit allows on top of it
/// (measured: the correction removes ~40 % of the bias for Pareto α = 1.5 lifetimes of mean
/// 1/13 of the realization, all of it for exponential ones).
pub const FLAG_ALLOWANCE: f64 = 3.0;

/// The transform P^λ on which the between-realization interval is symmetric.
const SCALE_POWER: f64 = 0.2;

/// A point whose start correction is uncertain: by how much its plain fraction is low.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StartBias {
    /// The correction applied, relative to the plain fraction of knotted samples:
    /// P_corrected / P_plain − 1.
    pub correction: f64,
    /// How far the plain fraction may be low, relative to itself, that the interval allows
    /// for: (1 + [`FLAG_ALLOWANCE`]) × `correction`.
    pub may_be_low_by: f64,
    /// The longest knotted run as a fraction of the shortest realization.
    pub longest_run_fraction: f64,
}

impl fmt::Display for StartBias {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "knots live up to {:.0} % of a realization: from its unknotted start the plain \
             fraction is low by ~{:.0} % (corrected), and may be low by up to {:.0} %",
            100.0 * self.longest_run_fraction,
            100.0 * self.correction,
            100.0 * self.may_be_low_by
        )
    }
}

/// How an [`IntervalEstimate`]'s limits were found.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum IntervalMethod {
    /// The wider of Student's t on the jackknife error between realizations and the Poisson
    /// interval of the runs' effective count.
    Realizations {
        /// Degrees of freedom of t (realizations − 1).
        dof: usize,
    },
    /// One realization: the Poisson interval of the runs' effective count alone.
    Runs,
    /// No knotted (or no unknotted) sample: the rule of three on the effective number of
    /// independent samples, n / τ with τ assumed (nothing measures it).
    RuleOfThree {
        /// The effective number of independent samples.
        effective_samples: f64,
    },
    /// No samples.
    Empty,
}

/// The knot probability of a point with its 95 % interval.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct IntervalEstimate {
    /// The estimate corrected for the realizations' first samples (the plain fraction where
    /// knots are short-lived, or the realizations start stationary).
    pub p: f64,
    /// Lower 95 % limit.
    pub low: f64,
    /// Upper 95 % limit.
    pub high: f64,
    /// Runs of knotted samples (knotting episodes, cut at the realizations' ends).
    pub runs: usize,
    /// Their effective count ν = n / ((1 − P)² (1 + CV²)) (see the module doc).
    pub effective_runs: f64,
    /// How the limits were found.
    pub method: IntervalMethod,
    /// Set where knots live long enough that the start correction is uncertain.
    pub start_bias: Option<StartBias>,
}

#[derive(Clone, Copy)]
struct Totals {
    samples: f64,
    knotted: f64,
    runs: usize,
    run_squares: f64,
    half_run_squares: f64,
    log_runs: f64,
    log_run_squares: f64,
}

fn totals<'a>(sums: impl Iterator<Item = &'a RealizationSums>) -> Totals {
    sums.fold(
        Totals {
            samples: 0.0,
            knotted: 0.0,
            runs: 0,
            run_squares: 0.0,
            half_run_squares: 0.0,
            log_runs: 0.0,
            log_run_squares: 0.0,
        },
        |t, s| Totals {
            samples: t.samples + s.samples,
            knotted: t.knotted + s.knotted,
            runs: t.runs + s.runs,
            run_squares: t.run_squares + s.run_squares,
            half_run_squares: t.half_run_squares + s.half_run_squares,
            log_runs: t.log_runs + s.log_runs,
            log_run_squares: t.log_run_squares + s.log_run_squares,
        },
    )
}

/// The moment estimate of P corrected for the realizations' first samples.
fn corrected<'a>(sums: impl Iterator<Item = &'a RealizationSums> + Clone) -> f64 {
    let t = totals(sums.clone());
    if t.knotted <= 0.0 || t.knotted >= t.samples {
        return t.knotted / t.samples;
    }
    let plain = t.knotted / t.samples;
    let growth = if t.half_run_squares > 0.0 {
        (t.run_squares / t.half_run_squares).log2().clamp(0.0, 1.0)
    } else {
        0.0
    };
    let memory = (1.0 - plain) * ((1.0 + growth) * 0.5 * t.run_squares / t.knotted + 0.5);
    // ρ ≤ 1 and the runs that measure A are no longer than a realization: A ≤ n/2 keeps the
    // denominator positive.
    let memory_of = |s: &RealizationSums| memory.min(0.5 * s.samples);
    let numerator = t.knotted
        - sums
            .clone()
            .filter(|s| s.starts_knotted)
            .map(memory_of)
            .sum::<f64>();
    let denominator = t.samples - sums.map(memory_of).sum::<f64>();
    (numerator / denominator).clamp(0.0, 1.0)
}

/// Effective count of the runs, ν = n / ((1 − p)² (1 + CV²)).
fn effective_runs(t: &Totals, p: f64) -> f64 {
    let n = t.runs as f64;
    let own = n * t.run_squares / (t.knotted * t.knotted) - 1.0;
    let log_variance = if t.runs >= 3 {
        ((t.log_run_squares - t.log_runs * t.log_runs / n) / (n - 1.0)).max(0.0)
    } else {
        0.0
    };
    let cv2 = own.max(log_variance.exp() - 1.0).max(1.0);
    n / ((1.0 - p).powi(2) * (1.0 + cv2))
}

/// The estimate and its 95 % interval straight from knotted/unknotted sequences (one per
/// realization; empty ones are left out), without the correlation analysis of
/// [`super::probability_with_sampling`], whose `interval` it equals. `samples_per_turnover`
/// sets n_eff = n / samples_per_turnover for a point without a knotted sample.
pub fn interval_from_indicators<S: AsRef<[bool]>>(
    realizations: &[S],
    samples_per_turnover: f64,
) -> IntervalEstimate {
    let sums: Vec<RealizationSums> = realizations
        .iter()
        .map(|r| r.as_ref())
        .filter(|r| !r.is_empty())
        .map(RealizationSums::of)
        .collect();
    interval_estimate(&sums, samples_per_turnover)
}

/// The estimate and its interval from the realizations' sums; `assumed_tau` (samples) gives
/// the effective sample size n / τ of a point without a knotted (or an unknotted) sample.
fn interval_estimate(sums: &[RealizationSums], assumed_tau: f64) -> IntervalEstimate {
    let t = totals(sums.iter());
    let mut out = IntervalEstimate {
        p: f64::NAN,
        low: f64::NAN,
        high: f64::NAN,
        runs: t.runs,
        effective_runs: 0.0,
        method: IntervalMethod::Empty,
        start_bias: None,
    };
    if t.samples <= 0.0 {
        return out;
    }
    if t.knotted == 0.0 || t.knotted == t.samples {
        rule_of_three(&mut out, t.samples, t.knotted == 0.0, assumed_tau);
        return out;
    }
    let plain = t.knotted / t.samples;
    let p = corrected(sums.iter());
    out.p = p;

    // The runs' Poisson interval.
    let nu = effective_runs(&t, p);
    out.effective_runs = nu;
    let (count_low, count_high) = poisson_limits_95(nu);
    let (mut low, mut high) = (p * count_low / nu, p * count_high / nu);

    let r = sums.len();
    if r >= 2 {
        let (t_low, t_high) = jackknife_interval(sums, p);
        low = low.min(t_low);
        high = high.max(t_high);
        out.method = IntervalMethod::Realizations { dof: r - 1 };
    } else {
        out.method = IntervalMethod::Runs;
    }

    out.start_bias = start_bias(sums, p, plain);
    if out.start_bias.is_some() {
        high += FLAG_ALLOWANCE * (p - plain);
    }
    out.low = low.max(0.0);
    out.high = high.min(1.0);
    out
}

/// A point whose samples are all unknotted (`none`) or all knotted: P is 0 or 1, bounded on
/// the other side by the rule of three on the effective sample size.
fn rule_of_three(out: &mut IntervalEstimate, samples: f64, none: bool, assumed_tau: f64) {
    let effective_samples = samples / assumed_tau.max(1.0);
    let bound = (3.0 / effective_samples).min(1.0);
    out.p = if none { 0.0 } else { 1.0 };
    (out.low, out.high) = if none {
        (0.0, bound)
    } else {
        (1.0 - bound, 1.0)
    };
    out.method = IntervalMethod::RuleOfThree { effective_samples };
}

/// The 95 % interval of the jackknife over (two or more) realizations: the variance of the
/// whole estimator, correction included, symmetric on P^λ and mapped back.
fn jackknife_interval(sums: &[RealizationSums], p: f64) -> (f64, f64) {
    let r = sums.len();
    let leave_out: Vec<f64> = (0..r)
        .map(|i| {
            corrected(
                sums.iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .map(|(_, s)| s),
            )
        })
        .collect();
    let m = r as f64;
    let mean = leave_out.iter().sum::<f64>() / m;
    let variance = (m - 1.0) / m * leave_out.iter().map(|x| (x - mean).powi(2)).sum::<f64>();
    let half = student_t_quantile(0.975, m - 1.0) * variance.sqrt();
    // Half-width λ P^(λ−1) × half on P^λ.
    let g = p.powf(SCALE_POWER);
    let dg = SCALE_POWER * p.powf(SCALE_POWER - 1.0) * half;
    let t_low = if g > dg {
        (g - dg).powf(1.0 / SCALE_POWER)
    } else {
        0.0
    };
    (t_low, (g + dg).powf(1.0 / SCALE_POWER))
}

/// The flag on a start-corrected `p` above the `plain` fraction when the longest knotted run
/// is a large share of the shortest realization.
fn start_bias(sums: &[RealizationSums], p: f64, plain: f64) -> Option<StartBias> {
    let shortest = sums.iter().map(|s| s.samples).fold(f64::INFINITY, f64::min);
    let longest_run = sums.iter().map(|s| s.longest_run).fold(0.0, f64::max);
    let longest_run_fraction = longest_run / shortest;
    if longest_run_fraction > FLAG_RUN_FRACTION && p > plain {
        let correction = p / plain - 1.0;
        Some(StartBias {
            correction,
            may_be_low_by: (1.0 + FLAG_ALLOWANCE) * correction,
            longest_run_fraction,
        })
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_count_runs_and_cut_them_at_the_half() {
        // Runs of 2, 3 (crossing the half at index 4) and 1; the last closes at the end.
        let s = RealizationSums::of(&[true, true, false, true, true, true, false, true]);
        assert_eq!((s.samples, s.knotted, s.runs), (8.0, 6.0, 3));
        assert!(s.starts_knotted);
        assert_eq!(s.run_squares, 4.0 + 9.0 + 1.0);
        // Cut at 4: the run of 3 becomes 1 + 2.
        assert_eq!(s.half_run_squares, 4.0 + 1.0 + 4.0 + 1.0);
        assert_eq!(s.longest_run, 3.0);
        assert!((s.log_runs - (2.0f64.ln() + 3.0f64.ln())).abs() < 1e-15);
    }

    /// Short runs and stationary-looking starts: no correction, no flag, and the interval
    /// contains the estimate.
    #[test]
    fn short_runs_need_no_correction() {
        let series: Vec<bool> = (0..4000).map(|i| i % 10 == 3).collect();
        let sums = vec![RealizationSums::of(&series); 6];
        let e = interval_estimate(&sums, 1.0);
        // A = (1 − 0.1)(½ + ½) = 0.9 samples against 4000: the correction is 2.2e-4 relative.
        assert!((e.p / 0.1 - 1.0 - 0.9 / 4000.0).abs() < 1e-6, "{}", e.p);
        assert!(e.start_bias.is_none());
        assert!(e.low <= e.p && e.p <= e.high);
        assert_eq!(e.method, IntervalMethod::Realizations { dof: 5 });
    }

    #[test]
    fn points_without_knots_get_the_rule_of_three_on_n_over_tau() {
        let sums = vec![RealizationSums::of(&[false; 400]); 3];
        let e = interval_estimate(&sums, 4.0);
        assert_eq!((e.p, e.low), (0.0, 0.0));
        assert_eq!(e.high, 3.0 / 300.0);
        assert_eq!(
            e.method,
            IntervalMethod::RuleOfThree {
                effective_samples: 300.0
            }
        );
        let all = interval_estimate(&[RealizationSums::of(&[true; 400])], 4.0);
        assert_eq!((all.p, all.low, all.high), (1.0, 1.0 - 3.0 / 100.0, 1.0));
        assert_eq!(interval_estimate(&[], 4.0).method, IntervalMethod::Empty);
    }

    /// One long knot from an unknotted start: the estimate is corrected upwards, flagged, and
    /// the upper limit allows for more.
    #[test]
    fn a_long_knot_after_an_unknotted_start_is_corrected_and_flagged() {
        let with_knot: Vec<bool> = (0..1000).map(|i| (300..600).contains(&i)).collect();
        let without = vec![false; 1000];
        let sums = [
            RealizationSums::of(&with_knot),
            RealizationSums::of(&without),
            RealizationSums::of(&without),
            RealizationSums::of(&with_knot),
        ];
        let e = interval_estimate(&sums, 1.0);
        let plain = 600.0 / 4000.0;
        assert!(e.p > plain, "{} vs {plain}", e.p);
        let flag = e
            .start_bias
            .expect("a run of 30 % of the realization is flagged");
        assert!((flag.correction - (e.p / plain - 1.0)).abs() < 1e-12);
        assert!((flag.longest_run_fraction - 0.3).abs() < 1e-12);
        assert!(e.high >= e.p + FLAG_ALLOWANCE * (e.p - plain) - 1e-12);
        assert!(flag.to_string().contains("30 %"), "{flag}");
    }
}
