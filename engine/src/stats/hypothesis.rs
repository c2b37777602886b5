//! Stated tests with three outcomes (issue 21): a claim is *supported* only where the same
//! data could have *contradicted* it, and is *not constrained* otherwise. Every test here works
//! on the 95 % intervals of [`super::ProbabilityEstimate::interval_95`] (asymmetric: the error
//! toward the other value is the half-width on that side / 1.96), or on counts per realization
//! (independent by construction, so their spread is an honest error whatever the correlation
//! within one).

use super::consistency::chi2_survival;
use super::quantiles::student_t_quantile;
use super::ProbabilityEstimate;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The normal quantile of a two-sided 95 % test.
pub const Z_95: f64 = 1.959_963_984_540_054;
/// The normal quantile of a one-sided 95 % test (each half of an equivalence test).
pub const Z_90: f64 = 1.644_853_626_951_472_6;

/// What a stated test concluded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The data support the statement and could have contradicted it.
    Supported,
    /// The data contradict the statement.
    Contradicted,
    /// The data cannot tell.
    NotConstrained,
}

/// A probability with its 95 % interval, as the tests read it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bracketed {
    /// The (start-corrected) estimate.
    pub p: f64,
    /// Lower 95 % limit.
    pub low: f64,
    /// Upper 95 % limit.
    pub high: f64,
}

impl Bracketed {
    /// The estimate's corrected P and its [`ProbabilityEstimate::interval_95`].
    pub fn of(e: &ProbabilityEstimate) -> Self {
        let (low, high) = e.interval_95();
        Self {
            p: e.interval.p,
            low,
            high,
        }
    }

    /// The standard error toward `x`: the interval's half-width on that side over 1.96.
    pub fn sigma_toward(&self, x: f64) -> f64 {
        if x < self.p {
            (self.p - self.low) / Z_95
        } else {
            (self.high - self.p) / Z_95
        }
    }
}

/// (a − b) over its standard error, each side's error taken toward the other value; `None`
/// when neither has an error.
pub fn difference_z(a: Bracketed, b: Bracketed) -> Option<f64> {
    let s = a.sigma_toward(b.p).hypot(b.sigma_toward(a.p));
    (s > 0.0 && s.is_finite()).then(|| (a.p - b.p) / s)
}

/// `a` exceeds `b` at 95 % (two-sided).
pub fn significantly_above(a: Bracketed, b: Bracketed) -> bool {
    difference_z(a, b).is_some_and(|z| z > Z_95)
}

/// Estimates against their common (weighted) mean.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommonMean {
    /// The weighted mean.
    pub mean: f64,
    /// Standard error of the mean (from the weights).
    pub std_error: f64,
    /// Σ ((p − mean) / σ)².
    pub chi2: f64,
    /// Estimates − 1.
    pub dof: usize,
    /// P(χ²_dof ≥ chi2).
    pub p_value: f64,
}

/// The weighted mean of `estimates` and their χ² about it, each estimate weighted by its
/// error toward the mean (found by fixed-point iteration from the plain mean). `None` with
/// fewer than two estimates or one without an error.
pub fn common_mean(estimates: &[Bracketed]) -> Option<CommonMean> {
    if estimates.len() < 2 {
        return None;
    }
    let mut mean = estimates.iter().map(|e| e.p).sum::<f64>() / estimates.len() as f64;
    let mut weight_sum = 0.0;
    // The map from mean to weighted mean is a contraction between the estimates: 50 steps
    // leave it converged far below the digits reported.
    for _ in 0..50 {
        let sigmas: Vec<f64> = estimates.iter().map(|e| e.sigma_toward(mean)).collect();
        if sigmas.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
            return None;
        }
        weight_sum = sigmas.iter().map(|s| 1.0 / (s * s)).sum();
        mean = estimates
            .iter()
            .zip(&sigmas)
            .map(|(e, s)| e.p / (s * s))
            .sum::<f64>()
            / weight_sum;
    }
    let chi2 = estimates
        .iter()
        .map(|e| ((e.p - mean) / e.sigma_toward(mean)).powi(2))
        .sum();
    let dof = estimates.len() - 1;
    Some(CommonMean {
        mean,
        std_error: weight_sum.sqrt().recip(),
        chi2,
        dof,
        p_value: chi2_survival(chi2, dof),
    })
}

/// b − a with its standard errors downwards and upwards (each side's error toward the other).
pub fn difference(a: Bracketed, b: Bracketed) -> (f64, f64, f64) {
    let up = b
        .sigma_toward(f64::INFINITY)
        .hypot(a.sigma_toward(f64::NEG_INFINITY));
    let down = b
        .sigma_toward(f64::NEG_INFINITY)
        .hypot(a.sigma_toward(f64::INFINITY));
    (b.p - a.p, down, up)
}

/// The 90 % interval of b − a: what [`equivalence`] holds against its margin.
pub fn difference_interval_90(a: Bracketed, b: Bracketed) -> (f64, f64) {
    let (d, down, up) = difference(a, b);
    (d - Z_90 * down, d + Z_90 * up)
}

/// Equivalence of two estimates within ±`margin` (two one-sided tests at 5 %: the 90 %
/// interval of b − a inside the margin), or a significant difference (95 %), or neither.
pub fn equivalence(a: Bracketed, b: Bracketed, margin: f64) -> Outcome {
    let (d, down, up) = difference(a, b);
    if d + Z_90 * up <= margin && d - Z_90 * down >= -margin {
        Outcome::Supported
    } else if d - Z_95 * down > 0.0 || d + Z_95 * up < 0.0 {
        Outcome::Contradicted
    } else {
        Outcome::NotConstrained
    }
}

/// The ratio b / a with its 95 % interval, on the log scale: each side's σ(ln P) is the width
/// of its 95 % interval in ln P over 2 × 1.96 (the intervals are asymmetric in P, nearly
/// symmetric in ln P), the two added in quadrature. `None` where either side has no lower
/// limit above 0 (no knot, or an interval reaching 0): no ratio is bounded then.
pub fn ratio_interval_95(a: Bracketed, b: Bracketed) -> Option<(f64, f64, f64)> {
    let sigma_ln = |x: Bracketed| {
        (x.p > 0.0 && x.low > 0.0 && x.high.is_finite())
            .then(|| (x.high.ln() - x.low.ln()) / (2.0 * Z_95))
    };
    let s = sigma_ln(a)?.hypot(sigma_ln(b)?);
    let r = b.p / a.p;
    Some((r, r * (-Z_95 * s).exp(), r * (Z_95 * s).exp()))
}

/// Several pairs' ratios b / a pooled as one ([`pooled_ratio_95`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PooledRatio {
    /// The pooled ratio.
    pub ratio: f64,
    /// Lower 95 % limit.
    pub low: f64,
    /// Upper 95 % limit.
    pub high: f64,
    /// The pairs that bound a ratio.
    pub pairs: usize,
    /// Σ ((ln r − ln ratio) / σ)² over them: whether one ratio describes them all.
    pub chi2: f64,
    /// P(χ²_{pairs − 1} ≥ chi2); 1 for a single pair.
    pub p_value: f64,
}

/// The ratios b / a of several pairs pooled as one (the same ratio at every pair assumed):
/// the inverse-variance mean of their ln ratios, with its 95 % interval and the χ² of the
/// ratios about it; the pairs without a bounded ratio are left out. `None` where none has one.
pub fn pooled_ratio_95(pairs: &[(Bracketed, Bracketed)]) -> Option<PooledRatio> {
    let logs: Vec<(f64, f64)> = pairs
        .iter()
        .filter_map(|&(a, b)| ratio_interval_95(a, b))
        .map(|(r, low, high)| (r.ln(), (high.ln() - low.ln()) / (2.0 * Z_95)))
        .collect();
    let weights: f64 = logs.iter().map(|(_, s)| 1.0 / (s * s)).sum();
    if logs.is_empty() || !(weights > 0.0 && weights.is_finite()) {
        return None;
    }
    let mean = logs.iter().map(|(l, s)| l / (s * s)).sum::<f64>() / weights;
    let half = Z_95 / weights.sqrt();
    let chi2 = logs.iter().map(|(l, s)| ((l - mean) / s).powi(2)).sum();
    let dof = logs.len() - 1;
    Some(PooledRatio {
        ratio: mean.exp(),
        low: (mean - half).exp(),
        high: (mean + half).exp(),
        pairs: logs.len(),
        chi2,
        p_value: if dof == 0 {
            1.0
        } else {
            chi2_survival(chi2, dof)
        },
    })
}

/// Two counts compared over realizations: Σ a_r − Σ b_r with the larger of its spread between
/// realizations and its Poisson error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CountDifference {
    /// Σ a_r.
    pub a: usize,
    /// Σ b_r.
    pub b: usize,
    /// Standard error of a − b.
    pub std_error: f64,
    /// The quantile the difference must exceed in standard errors: Student's t on R − 1 degrees
    /// of freedom where the spread between realizations is the larger error, else 1.96.
    pub critical: f64,
}

impl CountDifference {
    /// From (a_r, b_r) of each realization.
    pub fn of(per_realization: &[(usize, usize)]) -> Self {
        let a: usize = per_realization.iter().map(|c| c.0).sum();
        let b: usize = per_realization.iter().map(|c| c.1).sum();
        let r = per_realization.len();
        let poisson = (a + b) as f64;
        let between = if r >= 2 {
            let mean = (a as f64 - b as f64) / r as f64;
            let ss: f64 = per_realization
                .iter()
                .map(|&(x, y)| (x as f64 - y as f64 - mean).powi(2))
                .sum();
            r as f64 / (r as f64 - 1.0) * ss
        } else {
            0.0
        };
        let (variance, critical) = if between > poisson {
            (between, student_t_quantile(0.975, r as f64 - 1.0))
        } else {
            (poisson, Z_95)
        };
        Self {
            a,
            b,
            std_error: variance.sqrt(),
            critical,
        }
    }

    /// a > b at 95 %.
    pub fn a_leads(&self) -> bool {
        self.a as f64 - self.b as f64 > self.critical * self.std_error
    }

    /// b > a at 95 %.
    pub fn b_leads(&self) -> bool {
        self.b as f64 - self.a as f64 > self.critical * self.std_error
    }
}

/// Ranks (1-based, ties given their mean rank).
fn ranks(x: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&i, &j| x[i].total_cmp(&x[j]));
    let mut out = vec![0.0; x.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && x[order[j + 1]] == x[order[i]] {
            j += 1;
        }
        let rank = 0.5 * (i + j) as f64 + 1.0;
        for &k in &order[i..=j] {
            out[k] = rank;
        }
        i = j + 1;
    }
    out
}

fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    sxy / (sxx * syy).sqrt()
}

/// Spearman's rank correlation with its permutation p-values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RankCorrelation {
    /// Spearman's ρ.
    pub rho: f64,
    /// P(ρ ≥ observed) under exchangeable pairs (one-sided, "increases").
    pub p_increasing: f64,
    /// P(ρ ≤ observed) (one-sided, "decreases").
    pub p_decreasing: f64,
    /// Random permutations drawn.
    pub permutations: usize,
}

/// Spearman's ρ of (x, y) and its one-sided p-values from `permutations` random permutations
/// of y (seeded ChaCha8; the observed ordering counted as one of them, so p ≥ 1/(m + 1)).
/// `None` with fewer than 3 pairs or a constant column.
pub fn spearman(x: &[f64], y: &[f64], permutations: usize, seed: u64) -> Option<RankCorrelation> {
    if x.len() != y.len() || x.len() < 3 {
        return None;
    }
    let (rx, mut ry) = (ranks(x), ranks(y));
    let rho = pearson(&rx, &ry);
    if !rho.is_finite() {
        return None;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut above, mut below) = (1usize, 1usize);
    // Ties in ρ count on both sides (a tolerance for round-off in equal rank sums).
    let tolerance = 1e-12;
    for _ in 0..permutations {
        ry.shuffle(&mut rng);
        let r = pearson(&rx, &ry);
        above += usize::from(r >= rho - tolerance);
        below += usize::from(r <= rho + tolerance);
    }
    let m = (permutations + 1) as f64;
    Some(RankCorrelation {
        rho,
        p_increasing: above as f64 / m,
        p_decreasing: below as f64 / m,
        permutations,
    })
}

/// The mode of values pooled over groups (histogram bins of width `bin` from 0), with a 95 %
/// bootstrap interval over groups (realizations, resampled with replacement; seeded).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mode {
    /// Centre of the fullest bin.
    pub mode: f64,
    /// Lower 95 % limit (a bin's edge).
    pub low: f64,
    /// Upper 95 % limit (a bin's edge).
    pub high: f64,
    /// Values pooled.
    pub values: usize,
}

fn fullest_bin(groups: &[&Vec<f64>], bin: f64) -> Option<f64> {
    let mut counts: Vec<usize> = Vec::new();
    for v in groups.iter().flat_map(|g| g.iter()) {
        let k = (v / bin).floor().max(0.0) as usize;
        if k >= counts.len() {
            counts.resize(k + 1, 0);
        }
        counts[k] += 1;
    }
    // The first of equal bins: deterministic.
    let (k, &n) = counts
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(&a.0)))?;
    (n > 0).then_some((k as f64 + 0.5) * bin)
}

/// [`Mode`] of `groups` with `resamples` bootstrap replicates.
pub fn mode_over_groups(
    groups: &[Vec<f64>],
    bin: f64,
    resamples: usize,
    seed: u64,
) -> Option<Mode> {
    let all: Vec<&Vec<f64>> = groups.iter().collect();
    let mode = fullest_bin(&all, bin)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut replicates: Vec<f64> = (0..resamples)
        .filter_map(|_| {
            let pick: Vec<&Vec<f64>> = (0..groups.len())
                .map(|_| *all.choose(&mut rng).expect("groups"))
                .collect();
            fullest_bin(&pick, bin)
        })
        .collect();
    replicates.sort_by(f64::total_cmp);
    let at = |q: f64| replicates[((q * (replicates.len() - 1) as f64).round()) as usize];
    let (low, high) = if replicates.is_empty() {
        (mode, mode)
    } else {
        (at(0.025).min(mode), at(0.975).max(mode))
    };
    Some(Mode {
        mode,
        low: low - 0.5 * bin,
        high: high + 0.5 * bin,
        values: groups.iter().map(Vec::len).sum(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b(p: f64, low: f64, high: f64) -> Bracketed {
        Bracketed { p, low, high }
    }

    #[test]
    fn the_error_toward_the_other_value_is_that_sides_half_width() {
        let x = b(0.1, 0.05, 0.3);
        assert!((x.sigma_toward(0.0) - 0.05 / Z_95).abs() < 1e-15);
        assert!((x.sigma_toward(1.0) - 0.2 / Z_95).abs() < 1e-15);
        // 0.3 vs 0.1: (0.2) / √((0.05/1.96)² + (0.2/1.96)²) = 1.90: not significant.
        let y = b(0.3, 0.25, 0.5);
        let z = difference_z(y, x).unwrap();
        assert!((z - 0.2 / (0.05f64.hypot(0.2) / Z_95)).abs() < 1e-12, "{z}");
        assert!(!significantly_above(y, x));
        assert!(significantly_above(b(0.5, 0.45, 0.6), x));
        assert_eq!(difference_z(b(0.1, 0.1, 0.1), b(0.2, 0.2, 0.2)), None);
    }

    /// The ratio's interval from log-symmetric intervals: exp(±1.96 √(σ_a² + σ_b²)) about
    /// b / a; pooling two equal pairs narrows it by √2; an unbounded side gives none.
    #[test]
    fn ratio_intervals_add_the_log_widths() {
        let e = |p: f64, s: f64| b(p, p * (-Z_95 * s).exp(), p * (Z_95 * s).exp());
        let (r, low, high) = ratio_interval_95(e(0.02, 0.3), e(0.04, 0.4)).unwrap();
        assert!((r - 2.0).abs() < 1e-12);
        assert!((high / r - (Z_95 * 0.5f64).exp()).abs() < 1e-12, "{high}");
        assert!((r / low - (Z_95 * 0.5f64).exp()).abs() < 1e-12, "{low}");
        let pair = (e(0.02, 0.3), e(0.04, 0.4));
        let pooled = pooled_ratio_95(&[pair, pair]).unwrap();
        assert!((pooled.ratio - 2.0).abs() < 1e-12);
        let half = (pooled.high / pooled.low).ln() / 2.0;
        assert!((half - Z_95 * 0.5 / 2f64.sqrt()).abs() < 1e-12, "{half}");
        assert_eq!((pooled.pairs, pooled.chi2, pooled.p_value), (2, 0.0, 1.0));
        // Ratios 2 and 0.5, each with σ(ln r) = 0.5, about 1: χ² = 2 (ln 2 / 0.5)² = 3.84 on 1 dof.
        let other = (e(0.04, 0.3), e(0.02, 0.4));
        let split = pooled_ratio_95(&[pair, other]).unwrap();
        assert!((split.ratio - 1.0).abs() < 1e-12);
        assert!(
            (split.chi2 - 2.0 * (2f64.ln() / 0.5).powi(2)).abs() < 1e-9,
            "{split:?}"
        );
        assert!(split.p_value < 0.05 && split.p_value > 0.049, "{split:?}");
        assert_eq!(ratio_interval_95(b(0.0, 0.0, 0.01), e(0.04, 0.4)), None);
        assert_eq!(ratio_interval_95(b(0.01, 0.0, 0.03), e(0.04, 0.4)), None);
        assert_eq!(pooled_ratio_95(&[(b(0.0, 0.0, 0.01), e(0.04, 0.4))]), None);
    }

    /// Equal symmetric errors: the weighted mean is the plain one and χ² = Σ z²; k = 2 gives
    /// the closed form e^(−χ²/2).
    #[test]
    fn common_mean_of_equal_errors_is_the_plain_mean() {
        let s = 0.01 * Z_95;
        let e = [b(0.10, 0.10 - s, 0.10 + s), b(0.12, 0.12 - s, 0.12 + s)];
        let c = common_mean(&e).unwrap();
        assert!((c.mean - 0.11).abs() < 1e-12);
        assert!((c.chi2 - 2.0).abs() < 1e-9, "{}", c.chi2);
        assert!((c.p_value - chi2_survival(2.0, 1)).abs() < 1e-12);
        assert!((c.std_error - 0.01 / 2f64.sqrt()).abs() < 1e-12);
        // A far outlier fails.
        let far = [e[0], e[1], b(0.3, 0.3 - s, 0.3 + s)];
        assert!(common_mean(&far).unwrap().p_value < 1e-6);
        assert_eq!(common_mean(&e[..1]), None);
    }

    /// All three ways: tight equal estimates are equivalent, tight distinct ones differ, wide
    /// ones cannot tell.
    #[test]
    fn equivalence_comes_out_each_of_three_ways() {
        let tight = |p: f64| b(p, p - 0.005, p + 0.005);
        assert_eq!(
            equivalence(tight(0.1), tight(0.102), 0.02),
            Outcome::Supported
        );
        assert_eq!(
            equivalence(tight(0.1), tight(0.15), 0.02),
            Outcome::Contradicted
        );
        let wide = |p: f64| b(p, p - 0.05, p + 0.05);
        assert_eq!(
            equivalence(wide(0.1), wide(0.11), 0.02),
            Outcome::NotConstrained
        );
    }

    #[test]
    fn count_differences_use_the_larger_of_spread_and_poisson() {
        // Even counts: Poisson error √(a + b) decides.
        let even = CountDifference::of(&[(10, 2), (11, 3), (9, 2), (10, 3)]);
        assert_eq!((even.a, even.b), (40, 10));
        assert!((even.std_error - 50f64.sqrt()).abs() < 1e-12);
        assert_eq!(even.critical, Z_95);
        assert!(even.a_leads() && !even.b_leads());
        // One realization holds every b: the spread decides, with t on 3 degrees of freedom.
        let lumpy = CountDifference::of(&[(2, 0), (1, 0), (2, 40), (1, 0)]);
        assert!((lumpy.critical - 3.182_446_305_284_26).abs() < 1e-9);
        assert!(!lumpy.a_leads() && !lumpy.b_leads(), "{lumpy:?}");
    }

    #[test]
    fn ranks_share_ties() {
        assert_eq!(ranks(&[3.0, 1.0, 3.0, 2.0]), vec![3.5, 1.0, 3.5, 2.0]);
    }

    /// Perfectly increasing pairs: ρ = 1 and p_increasing ≈ 1/n! (here the floor 1/(m+1));
    /// reversed: ρ = −1; a shuffle of 20 independent values: p well above 0.05.
    #[test]
    fn spearman_and_its_permutation_p_values() {
        let x: Vec<f64> = (0..12).map(f64::from).collect();
        let up = spearman(&x, &x.iter().map(|v| v * v).collect::<Vec<_>>(), 2000, 1).unwrap();
        assert!((up.rho - 1.0).abs() < 1e-12);
        assert!((up.p_increasing - 1.0 / 2001.0).abs() < 1e-12);
        assert!(up.p_decreasing > 0.99);
        let down = spearman(&x, &x.iter().map(|v| -v).collect::<Vec<_>>(), 2000, 1).unwrap();
        assert!((down.rho + 1.0).abs() < 1e-12 && down.p_decreasing < 0.001);
        let y = [5.0, 1.0, 9.0, 3.0, 7.0, 2.0, 8.0, 4.0, 6.0, 0.0, 11.0, 10.0];
        let none = spearman(&x, &y, 4000, 2).unwrap();
        assert!(none.rho.abs() < 0.6);
        assert!(spearman(&x, &[1.0; 12], 10, 1).is_none());
    }

    /// Four groups peaked at 0.5 give a mode interval about 0.5; the interval widens when the
    /// groups disagree.
    #[test]
    fn mode_of_groups_with_a_bootstrap_interval() {
        let peaked: Vec<Vec<f64>> = (0..4)
            .map(|g| {
                (0..50)
                    .map(|i| 0.5 + 0.001 * ((i + g) % 9) as f64)
                    .collect()
            })
            .collect();
        let m = mode_over_groups(&peaked, 0.1, 400, 3).unwrap();
        assert!((m.mode - 0.55).abs() < 1e-12, "{m:?}");
        assert!((m.low - 0.5).abs() < 1e-12 && (m.high - 0.6).abs() < 1e-12);
        let split = vec![
            vec![0.15; 30],
            vec![0.85; 31],
            vec![0.15; 30],
            vec![0.85; 31],
        ];
        let s = mode_over_groups(&split, 0.1, 400, 3).unwrap();
        assert!(s.low < 0.2 && s.high > 0.8, "{s:?}");
        assert!(mode_over_groups(&[], 0.1, 10, 1).is_none());
    }
}
