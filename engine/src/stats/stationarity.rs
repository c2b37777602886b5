//! Has the analysed part of each realization reached the stationary state? A fiber starts
//! straight, and its knotting rate grows for a few hundred turnover times
//! (docs/accuracy-and-performance.md, "The approach to the stationary state"): a transient too
//! short biases P low in every realization alike, which the interval of P, built from the scatter
//! between realizations, cannot see. The check compares each realization's first third with the
//! rest: their difference, paired within realizations, has an error that the scatter between
//! realizations measures honestly even when knots live long.

use super::quantiles::student_t_quantile;

/// Fraction of each realization's analysed samples that forms its early part.
pub const EARLY_FRACTION: f64 = 1.0 / 3.0;

/// What the first third of the realizations says against the rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EarlyLate {
    /// Knotted fraction of the early parts, pooled over the realizations.
    pub early: f64,
    /// Knotted fraction of the late parts, pooled.
    pub late: f64,
    /// Mean over realizations of (early − late).
    pub difference: f64,
    /// Its 95 % half-width: Student's t with R − 1 degrees of freedom on the realizations'
    /// own differences.
    pub half_width_95: f64,
    /// Realizations compared.
    pub realizations: usize,
}

/// Which way the early part differs, at 95 % (two-sided).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Drift {
    /// The early part's P is significantly lower: the transient is too short.
    EarlyLow,
    /// Significantly higher.
    EarlyHigh,
    /// No significant difference.
    None,
}

impl EarlyLate {
    /// The difference's sign where its 95 % interval excludes zero.
    pub fn drift(&self) -> Drift {
        if self.difference + self.half_width_95 < 0.0 {
            Drift::EarlyLow
        } else if self.difference - self.half_width_95 > 0.0 {
            Drift::EarlyHigh
        } else {
            Drift::None
        }
    }
}

/// Knotted samples and samples of a part of a realization.
type Count = (usize, usize);

/// The comparison over `realizations` (knotted indicators after the transient). `None` with
/// fewer than 3 realizations of at least 6 samples, or without a knotted sample: there is then
/// nothing to compare.
pub fn early_against_late<S: AsRef<[bool]>>(realizations: &[S]) -> Option<EarlyLate> {
    let count = |s: &[bool]| (s.iter().filter(|&&k| k).count(), s.len());
    let (early, late): (Vec<Count>, Vec<Count>) = realizations
        .iter()
        .map(|r| r.as_ref())
        .filter(|r| r.len() >= 6)
        .map(|r| {
            let split = (r.len() as f64 * EARLY_FRACTION).round() as usize;
            (count(&r[..split]), count(&r[split..]))
        })
        .unzip();
    let r = early.len();
    let knotted: usize = early.iter().chain(&late).map(|c| c.0).sum();
    if r < 3 || knotted == 0 {
        return None;
    }
    let fraction = |(k, n): Count| k as f64 / n as f64;
    let pooled =
        |parts: &[Count]| fraction(parts.iter().fold((0, 0), |(a, b), &(k, n)| (a + k, b + n)));
    let differences: Vec<f64> = early
        .iter()
        .zip(&late)
        .map(|(&e, &l)| fraction(e) - fraction(l))
        .collect();
    let mean = differences.iter().sum::<f64>() / r as f64;
    let variance = differences.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (r as f64 - 1.0);
    Some(EarlyLate {
        early: pooled(&early),
        late: pooled(&late),
        difference: mean,
        half_width_95: student_t_quantile(0.975, r as f64 - 1.0) * (variance / r as f64).sqrt(),
        realizations: r,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_knot_free_first_third_is_flagged_low() {
        // Knotted one sample in four, but never in the first third of the realization.
        let r: Vec<Vec<bool>> = (0..5)
            .map(|j| (0..300).map(|i| i >= 100 && (i + j) % 4 == 0).collect())
            .collect();
        let e = early_against_late(&r).unwrap();
        assert_eq!(e.early, 0.0);
        assert!((e.late - 0.25).abs() < 0.01, "{e:?}");
        assert_eq!(e.drift(), Drift::EarlyLow);
    }

    #[test]
    fn the_same_fraction_throughout_is_not_flagged() {
        let r: Vec<Vec<bool>> = (0..5)
            .map(|j| (0..300).map(|i| (i + j) % 4 == 0).collect())
            .collect();
        let e = early_against_late(&r).unwrap();
        assert!((e.early - e.late).abs() < 0.01, "{e:?}");
        assert_eq!(e.drift(), Drift::None);
    }

    #[test]
    fn too_little_to_compare_is_none() {
        assert_eq!(early_against_late(&[vec![true; 30], vec![false; 30]]), None);
        assert_eq!(early_against_late(&[[false; 30]; 4]), None);
    }
}
