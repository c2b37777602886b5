//! The joint test of a published parameter set: does the law at the paper's values (its
//! amplitude refitted where the paper quotes none) describe the points as well as our best fit?
//!
//! Marginal intervals test one parameter at a time at the others' fitted values, and λc and δ
//! are strongly correlated: a δ interval holds only near the fitted λc, and not at all when λc
//! is pushed against its bound. The joint test compares the two laws by their quasi-likelihood
//! deviance, T = D(published) − D(best), and calibrates T by the bootstrap over realizations
//! that the intervals use. Each replicate tests the *original best fit's* values, which hold in
//! the resampled world, so the replicates' T* are T's distribution under a true hypothesis,
//! with this data's correlation at every point (the pooled κ that scales D cancels; it is not
//! trusted per point, where lifetimes differ a hundredfold along λ).
//!
//! Not where most replicates put λc at its bound (the smallest λ with knots): their best fits
//! sit there with the hypothesis they test, T* collapse towards 0, and any T would look
//! significant.

use super::bootstrap::{
    amplitude_reweighted, at_its_bound, enough_to_fit, fit_reweighted, for_each_replicate,
    points_to_fit, variance_inflation,
};
use super::*;

/// The outcome of [`test_published`].
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct JointTest {
    /// The parameters held at published values, in [`FitModel::parameter_names`] order.
    pub tested: Vec<String>,
    /// The law's parameters under the hypothesis (the amplitude refitted where untested).
    pub params: Vec<f64>,
    /// T = D(published) − D(best), in units of the pooled variance inflation.
    pub statistic: f64,
    /// Bootstrap p-value, (1 + #{T* ≥ T}) / (1 + replicates).
    pub p_value: f64,
    /// Bootstrap replicates that gave a T*.
    pub replicates: usize,
    /// Replicates whose best fit put λc at its bound (0 for laws without one).
    pub pinned: usize,
}

impl JointTest {
    /// Rejected at 95 %.
    pub fn rejects(&self) -> bool {
        self.p_value < 0.05
    }
}

/// Tests the published values (`None`: not published) of `model`'s parameters on `points`.
/// Only the amplitude (parameter 0) may be unpublished: it is then refitted with the others
/// held. Refused as [`fit_points`] refuses a fit (the same guard), and when fewer than the
/// guard's fraction of replicates give a statistic.
pub fn test_published(
    model: FitModel,
    points: &[FitPoint],
    published: &[Option<f64>],
    guard: &FitGuard,
    seed: u64,
) -> Result<JointTest, FitError> {
    let names = model.parameter_names();
    if published.len() != names.len() || published[1..].iter().any(Option::is_none) {
        return Err(FitError::InvalidInput(format!(
            "a joint test needs published values of every parameter but the amplitude ({})",
            names[1..].join(", ")
        )));
    }
    let points = points_to_fit(points);
    enough_to_fit(model, &points, guard)?;
    let x: Vec<f64> = points.iter().map(|p| p.x).collect();
    let sigma: Vec<f64> = points.iter().map(|p| p.sigma).collect();
    let y: Vec<f64> = points.iter().map(FitPoint::probability).collect();
    let n: Vec<f64> = points.iter().map(|p| p.samples() as f64).collect();
    let inflation = variance_inflation(&points);
    let data = Sample {
        model,
        x: &x,
        sigma: &sigma,
        inflation,
    };
    let best = fit_reweighted(model, &x, &y, &sigma, &n, inflation)?.params;
    // λc at the smallest knotted λ (no other law has a bound).
    let pinned = |params: &[f64], y: &[f64]| at_its_bound(lambda_c_bound(model, &x, y), params[1]);
    let shape: Vec<f64> = published[1..].iter().flatten().copied().collect();
    let hypothesis = data
        .under(published[0], &shape, &y, &n)
        .ok_or_else(|| FitError::TooThin("the published law is zero at every point".into()))?;
    let statistic = (data.deviance(&hypothesis, &y, &n) - data.deviance(&best, &y, &n)).max(0.0);

    // In the resampled world the original best fit is the truth: test its values.
    let (best_amplitude, best_shape) = (published[0].map(|_| best[0]), &best[1..]);
    // Resampling r realizations gives (r − 1)/r of their sampling variance, and T scales as
    // its inverse: stretch T* back (r, the fewest realizations at any point).
    let r = points
        .iter()
        .map(|p| p.realizations.len())
        .min()
        .unwrap_or(1) as f64;
    let stretch = if r > 1.0 { r / (r - 1.0) } else { 1.0 };
    let mut exceed = 0usize;
    let mut replicates = 0usize;
    let mut pinned_replicates = 0usize;
    for_each_replicate(
        model,
        &points,
        &sigma,
        inflation,
        guard,
        seed,
        |yb, nb, fit| {
            pinned_replicates += usize::from(pinned(&fit.params, yb));
            let Some(held) = data.under(best_amplitude, best_shape, yb, nb) else {
                return;
            };
            let t = stretch
                * (data.deviance(&held, yb, nb) - data.deviance(&fit.params, yb, nb)).max(0.0);
            replicates += 1;
            exceed += usize::from(t >= statistic);
        },
    );
    let wanted = (guard.min_bootstrap_fraction * guard.bootstrap as f64).ceil() as usize;
    if replicates < wanted.max(1) {
        return Err(FitError::NoConvergence(format!(
            "only {replicates} of {} bootstrap replicates gave a test statistic, at least {wanted} \
             needed",
            guard.bootstrap
        )));
    }
    // Replicates pinned at the bound fit the hypothesis they test as well as any: with most of
    // them there, T* collapse towards 0 and any T looks significant. The calibration was
    // measured with up to half pinned (engine test of the test's size).
    if 2 * pinned_replicates > replicates {
        return Err(pinned_refusal(pinned_replicates, replicates));
    }
    Ok(JointTest {
        tested: (0..names.len())
            .filter(|&k| published[k].is_some())
            .map(|k| names[k].to_string())
            .collect(),
        params: hypothesis,
        statistic,
        p_value: (1 + exceed) as f64 / (1 + replicates) as f64,
        replicates,
        pinned: pinned_replicates,
    })
}

/// Why a test is not made with λc pinned at its bound in `pinned` of `of` replicates.
fn pinned_refusal(pinned: usize, of: usize) -> FitError {
    FitError::AtBound(format!(
        "{pinned} of {of} bootstrap fits put λc at its bound (the smallest λ with knots), too \
         many to calibrate the test"
    ))
}

/// The abscissae, error bars and pooled inflation shared by the original points and every
/// replicate.
struct Sample<'a> {
    model: FitModel,
    x: &'a [f64],
    sigma: &'a [f64],
    inflation: f64,
}

impl Sample<'_> {
    /// The law's parameters with the shape held and the amplitude `amplitude`, or refitted to
    /// (y, n) when `None`; `None` when the held law vanishes at every point.
    fn under(
        &self,
        amplitude: Option<f64>,
        shape: &[f64],
        y: &[f64],
        n: &[f64],
    ) -> Option<Vec<f64>> {
        let a = match amplitude {
            Some(a) => a,
            None => {
                let mut unit = vec![1.0];
                unit.extend_from_slice(shape);
                let data: Vec<(f64, f64, f64, f64)> = (0..self.x.len())
                    .map(|i| {
                        (
                            self.model.evaluate(&unit, self.x[i]),
                            y[i],
                            self.sigma[i],
                            n[i],
                        )
                    })
                    .collect();
                amplitude_reweighted(&data, self.inflation)?
            }
        };
        let mut params = vec![a];
        params.extend_from_slice(shape);
        Some(params)
    }

    /// The binomial deviance 2 Σ n [y ln(y/f) + (1−y) ln((1−y)/(1−f))] over κ, with f floored
    /// at 1/(2n) as the fit's weights are (a law that vanishes where knots were seen pays for it).
    fn deviance(&self, params: &[f64], y: &[f64], n: &[f64]) -> f64 {
        let term = |a: f64, b: f64| if a > 0.0 { a * (a / b).ln() } else { 0.0 };
        (0..self.x.len())
            .map(|i| {
                let f = self
                    .model
                    .evaluate(params, self.x[i])
                    .clamp(0.5 / n[i], 1.0 - 0.5 / n[i]);
                2.0 * n[i] * (term(y[i], f) + term(1.0 - y[i], 1.0 - f))
            })
            .sum::<f64>()
            / self.inflation
    }
}
