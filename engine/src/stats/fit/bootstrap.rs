//! Fits with bootstrap intervals over realizations, the guards that refuse a fit the data
//! cannot constrain, and amplitude-only fits of a given shape.

use super::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Pooled variance inflation κ = Var(p̂) / (p̂(1−p̂)/n) over the points with 0 < p̂ < 1: the
/// factor by which correlation between samples widens the binomial variance (≈ the
/// integrated autocorrelation time). Pooled, because per point it is as noisy as the counts.
pub(super) fn variance_inflation(points: &[FitPoint]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for p in points {
        let (q, n) = (p.probability(), p.samples() as f64);
        if q > 0.0 && q < 1.0 && p.sigma.is_finite() {
            num += p.sigma * p.sigma * n;
            den += q * (1.0 - q);
        }
    }
    if den > 0.0 {
        (num / den).max(1.0)
    } else {
        1.0
    }
}

/// A fit whose weights come from the model, not the data (iteratively reweighted): first with
/// the measured error bars, then with σ_i² = κ f_i (1 − f_i) / n_i at the fitted f_i. Weights
/// taken from each point's own count favour points that fluctuate low (a low count has a small
/// error bar) and bias the fit; model weights do not, and they are smooth in the bootstrap.
/// f_i is floored at 1/(2 n_i) so that points where the model vanishes keep a finite weight.
pub(super) fn fit_reweighted(
    model: FitModel,
    x: &[f64],
    y: &[f64],
    sigma: &[f64],
    n: &[f64],
    inflation: f64,
) -> Result<LmResult, FitError> {
    let mut fit = fit_once(model, x, y, sigma)?;
    let f = bounded(model, lambda_c_bound(model, x, y));
    for _ in 0..4 {
        let weights: Vec<f64> = x
            .iter()
            .zip(n)
            .map(|(&xi, &ni)| {
                let fi = model
                    .evaluate(&fit.params, xi)
                    .clamp(0.5 / ni, 1.0 - 0.5 / ni);
                (inflation * fi * (1.0 - fi) / ni).sqrt()
            })
            .collect();
        fit = levenberg_marquardt(&f, x, y, &weights, &fit.params)?;
    }
    Ok(fit)
}

/// When a data set cannot constrain a fit: the guard gives a reason instead of a number.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FitGuard {
    /// Points with at least one knotted sample needed (default 5: with three parameters,
    /// fewer leave the fit at the mercy of one point).
    pub min_points_with_knots: usize,
    /// Points fitted minus parameters, at least (default 2: with 0 the curve passes through
    /// every point and χ² says nothing; with 1 it hardly does).
    pub min_dof: usize,
    /// Knotting events needed over all points (default 10).
    pub min_events: usize,
    /// Largest condition number of the parameters' correlation matrix (default 1e10: beyond
    /// it, parameters are redundant and the asymptotic errors are noise).
    pub max_condition: f64,
    /// Bootstrap replicates (default 200).
    pub bootstrap: usize,
    /// Fraction of the replicates that must converge (default 0.5): fewer, and the
    /// intervals describe only the replicates the solver could handle.
    pub min_bootstrap_fraction: f64,
}

impl Default for FitGuard {
    fn default() -> Self {
        Self {
            min_points_with_knots: 5,
            min_dof: 2,
            min_events: 10,
            max_condition: 1e10,
            bootstrap: 200,
            min_bootstrap_fraction: 0.5,
        }
    }
}

/// A fitted law with its intervals.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Fit {
    /// The law fitted.
    pub model: FitModel,
    /// Best-fit parameters, in [`FitModel::parameter_names`] order.
    pub params: Vec<f64>,
    /// √diag of the asymptotic covariance (JᵀWJ)⁻¹.
    pub std_errors: Vec<f64>,
    /// Central 68 % bootstrap interval (16th–84th percentile) per parameter.
    pub interval_68: Vec<(f64, f64)>,
    /// Central 95 % bootstrap interval (2.5th–97.5th percentile) per parameter.
    pub interval_95: Vec<(f64, f64)>,
    /// χ² of the best fit with the model weights.
    pub chi2: f64,
    /// Degrees of freedom: points fitted minus parameters.
    pub dof: usize,
    /// Abscissae of the points fitted.
    pub x_used: Vec<f64>,
    /// Bootstrap replicates that converged (out of [`FitGuard::bootstrap`]).
    pub bootstrap_converged: usize,
    /// Upper bound of each parameter, if any (λc: the smallest λ with knots).
    pub upper_bounds: Vec<Option<f64>>,
    /// Parameters that ended at their bound: the data do not constrain them.
    pub at_bound: Vec<bool>,
    /// Condition number of the parameters' correlation matrix.
    pub condition: f64,
}

impl Fit {
    /// Whether the fit's bound, not the data, limits parameter k: it ended at the bound, or its
    /// 95 % interval reaches it (fig5's λc [1.17, 3.00] under the bound 3, issue 21).
    pub fn limited_by_bound(&self, k: usize) -> bool {
        self.at_bound[k]
            || self.upper_bounds[k].is_some_and(|b| self.interval_95[k].1 >= b * (1.0 - 1e-9))
    }

    /// The first parameter that its bound limits, if any. Its partners' intervals then hold
    /// only with it pushed against the bound: λc and δ are strongly correlated, and with λc
    /// held at the smallest knotted λ the bootstrap's δ comes out lower than it would.
    pub fn bound_limited(&self) -> Option<usize> {
        (0..self.params.len()).find(|&k| self.limited_by_bound(k))
    }

    /// The verdict on a published value of parameter k: unconstrained where any parameter of
    /// the fit is limited by its bound, or k's 95 % interval is not finite or is wider than its
    /// value ([`Verdict::of`]).
    pub fn verdict(&self, k: usize, published: f64) -> Verdict {
        let limited = self.bound_limited().is_some();
        Verdict::of(self.params[k], self.interval_95[k], limited, published)
    }

    /// Whether the data constrain parameter k (its [`Self::verdict`] is not unconstrained).
    pub fn constrains(&self, k: usize) -> bool {
        self.verdict(k, self.params[k]) != Verdict::Unconstrained
    }
}

/// Fits `model` to the points, with bootstrap over realizations (seeded ChaCha8).
///
/// Weights: iteratively reweighted from the model, σ_i² = κ f_i (1 − f_i) / n_i, with κ the
/// variance inflation pooled over points from their error bars. Each bootstrap replicate draws
/// each point's realizations with replacement and refits the same way.
///
/// Every point with a finite P is fitted (for [`FitModel::LengthPowerLaw`] those below λc
/// contribute through the model's zero); a caller that fits a stretch of the abscissa passes
/// only its points.
pub fn fit_points(
    model: FitModel,
    points: &[FitPoint],
    guard: &FitGuard,
    seed: u64,
) -> Result<Fit, FitError> {
    let points = points_to_fit(points);
    enough_to_fit(model, &points, guard)?;
    let m = model.parameter_names().len();
    let x: Vec<f64> = points.iter().map(|p| p.x).collect();
    let sigma: Vec<f64> = points.iter().map(|p| p.sigma).collect();
    let y: Vec<f64> = points.iter().map(FitPoint::probability).collect();
    let n: Vec<f64> = points.iter().map(|p| p.samples() as f64).collect();
    let inflation = variance_inflation(&points);
    let best = fit_reweighted(model, &x, &y, &sigma, &n, inflation)?;
    if best.condition.is_nan() || best.condition > guard.max_condition {
        return Err(FitError::IllConditioned(format!(
            "the parameters' correlation matrix has condition number {:.1e} (above {:.0e}): \
             the points cannot tell the parameters apart",
            best.condition, guard.max_condition
        )));
    }
    let replicates = bootstrap(model, &points, &sigma, inflation, guard, seed)?;
    let bound = lambda_c_bound(model, &x, &y);
    let upper_bounds: Vec<Option<f64>> =
        (0..m).map(|k| if k == 1 { bound } else { None }).collect();
    let at_bound = (0..m)
        .map(|k| at_its_bound(upper_bounds[k], best.params[k]))
        .collect();
    let interval_95 = percentile_intervals(&replicates, m, 0.025, 0.975);
    within_ranges(model, &interval_95)?;
    Ok(Fit {
        model,
        std_errors: (0..m).map(|k| best.covariance[k][k].sqrt()).collect(),
        interval_68: percentile_intervals(&replicates, m, 0.16, 0.84),
        interval_95,
        params: best.params,
        chi2: best.chi2,
        dof: x.len().saturating_sub(m),
        x_used: x,
        bootstrap_converged: replicates.len(),
        upper_bounds,
        at_bound,
        condition: best.condition,
    })
}

/// The solver stops short of a bound it pushes against: within 1e-3 of it counts as on it.
pub(super) fn at_its_bound(bound: Option<f64>, value: f64) -> bool {
    bound.is_some_and(|b| b - value < 1e-3 * b.abs().max(1.0))
}

/// The points with a finite P, in order of x.
pub(super) fn points_to_fit(points: &[FitPoint]) -> Vec<FitPoint> {
    let mut points: Vec<FitPoint> = points
        .iter()
        .filter(|p| p.probability().is_finite())
        .cloned()
        .collect();
    points.sort_by(|a, b| a.x.total_cmp(&b.x));
    points
}

/// Refuses too thin a set of points: too few with knots, too few degrees of freedom or too
/// few knotting events.
pub(super) fn enough_to_fit(
    model: FitModel,
    points: &[FitPoint],
    guard: &FitGuard,
) -> Result<(), FitError> {
    let with_knots = points.iter().filter(|p| p.probability() > 0.0).count();
    let needed = guard
        .min_points_with_knots
        .max(model.parameter_names().len());
    if with_knots < needed {
        return Err(FitError::TooThin(format!(
            "{with_knots} point(s) with knots, at least {needed} needed"
        )));
    }
    let m = model.parameter_names().len();
    if points.len() < m + guard.min_dof {
        return Err(FitError::TooThin(format!(
            "{} point(s) leave {} degree(s) of freedom for {m} parameters, at least {} needed",
            points.len(),
            points.len().saturating_sub(m),
            guard.min_dof
        )));
    }
    let events: usize = points.iter().map(FitPoint::events).sum();
    if events < guard.min_events {
        return Err(FitError::TooThin(format!(
            "{events} knotting event(s), at least {} needed",
            guard.min_events
        )));
    }
    Ok(())
}

/// The parameters of the bootstrap replicates that converged, refused when fewer than the
/// guard's fraction did. A replicate with fewer points with knots than parameters is skipped.
fn bootstrap(
    model: FitModel,
    points: &[FitPoint],
    sigma: &[f64],
    inflation: f64,
    guard: &FitGuard,
    seed: u64,
) -> Result<Vec<Vec<f64>>, FitError> {
    let mut replicates: Vec<Vec<f64>> = Vec::new();
    for_each_replicate(model, points, sigma, inflation, guard, seed, |_, _, fit| {
        replicates.push(fit.params.clone())
    });
    let wanted = (guard.min_bootstrap_fraction * guard.bootstrap as f64).ceil() as usize;
    if replicates.len() < wanted {
        return Err(FitError::NoConvergence(format!(
            "only {} of {} bootstrap replicates converged, at least {wanted} needed for intervals",
            replicates.len(),
            guard.bootstrap
        )));
    }
    Ok(replicates)
}

/// Calls `each(y, n, fit)` for every bootstrap replicate (seeded ChaCha8) that has at least as
/// many points with knots as parameters and whose reweighted fit converges: the intervals and
/// the joint test draw the same replicates from the same seed.
pub(super) fn for_each_replicate(
    model: FitModel,
    points: &[FitPoint],
    sigma: &[f64],
    inflation: f64,
    guard: &FitGuard,
    seed: u64,
    mut each: impl FnMut(&[f64], &[f64], &LmResult),
) {
    let x: Vec<f64> = points.iter().map(|p| p.x).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for _ in 0..guard.bootstrap {
        let (yb, nb): (Vec<f64>, Vec<f64>) = points.iter().map(|p| resampled(p, &mut rng)).unzip();
        if yb.iter().filter(|&&v| v > 0.0).count() < model.parameter_names().len() {
            continue;
        }
        if let Ok(f) = fit_reweighted(model, &x, &yb, sigma, &nb, inflation) {
            each(&yb, &nb, &f);
        }
    }
}

/// One point's P and sample count with its realizations drawn with replacement.
fn resampled(p: &FitPoint, rng: &mut ChaCha8Rng) -> (f64, f64) {
    let r = p.realizations.len();
    let (mut n, mut k) = (0usize, 0usize);
    for _ in 0..r {
        let c = p.realizations[rng.gen_range(0..r)];
        n += c.samples;
        k += c.knotted;
    }
    if n == 0 {
        (0.0, 1.0)
    } else {
        (k as f64 / n as f64, n as f64)
    }
}

/// Each parameter's interval between the `lo` and `hi` quantiles of the replicates.
fn percentile_intervals(replicates: &[Vec<f64>], m: usize, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    (0..m)
        .map(|k| {
            let mut v: Vec<f64> = replicates.iter().map(|r| r[k]).collect();
            v.sort_by(f64::total_cmp);
            (quantile(&v, lo), quantile(&v, hi))
        })
        .collect()
}

/// Refuses intervals that leave the range a parameter can take ([`FitModel::parameter_ranges`]):
/// bootstrap replicates that run off (fig2a L11: α up to 2e136, where α = P(Γ = 0) ≤ 1) make
/// an interval that only says the points do not bound the parameter.
fn within_ranges(model: FitModel, interval_95: &[(f64, f64)]) -> Result<(), FitError> {
    let names = model.parameter_names();
    for (k, (&(lo, hi), &(min, max))) in
        interval_95.iter().zip(model.parameter_ranges()).enumerate()
    {
        if !(lo.is_finite() && hi.is_finite() && lo >= min && hi <= max) {
            return Err(FitError::Unbounded(format!(
                "the bootstrap's 95 % interval of {} is [{lo:.3e}, {hi:.3e}], outside the range \
                 [{min}, {max}] it can take: its replicates run off, so these points do not bound it",
                names[k]
            )));
        }
    }
    Ok(())
}

pub(super) fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let pos = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64)
}

/// One LM fit from a data-driven start.
pub fn fit_once(
    model: FitModel,
    x: &[f64],
    y: &[f64],
    sigma: &[f64],
) -> Result<LmResult, FitError> {
    let f = bounded(model, lambda_c_bound(model, x, y));
    match model {
        FitModel::GammaExponential => {
            // Start: weighted line through ln P against Γ² (points with P > 0).
            let (xs, ys, ws): (Vec<f64>, Vec<f64>, Vec<f64>) = multiunzip(
                x.iter()
                    .zip(y)
                    .zip(sigma)
                    .filter(|((_, &yi), _)| yi > 0.0)
                    .map(|((&xi, &yi), &si)| (xi * xi, yi.ln(), (yi / si).powi(2))),
            );
            let (intercept, slope) = weighted_line(&xs, &ys, &ws)
                .ok_or_else(|| FitError::TooThin("fewer than 2 points with knots".into()))?;
            let start = [intercept.exp(), (-slope).max(0.0)];
            levenberg_marquardt(&f, x, y, sigma, &start)
        }
        FitModel::LengthPowerLaw => {
            // Start: scan λc below the first point with knots; for each, a line through
            // ln P against ln(λ − λc); keep the best χ² in P.
            let first_knotted = first_knotted(x, y);
            let span = x.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - x.iter().copied().fold(f64::INFINITY, f64::min);
            let mut best: Option<(f64, [f64; 3])> = None;
            for i in 1..=200 {
                let lc = first_knotted
                    - span.max(first_knotted.abs() * 0.5).max(1e-6) * (i as f64 / 200.0);
                let (xs, ys, ws): (Vec<f64>, Vec<f64>, Vec<f64>) = multiunzip(
                    x.iter()
                        .zip(y)
                        .zip(sigma)
                        .filter(|((&xi, &yi), _)| yi > 0.0 && xi > lc)
                        .map(|((&xi, &yi), &si)| ((xi - lc).ln(), yi.ln(), (yi / si).powi(2))),
                );
                if let Some((a, d)) = weighted_line(&xs, &ys, &ws) {
                    let theta = [a.exp(), lc, d];
                    let chi2: f64 = x
                        .iter()
                        .zip(y)
                        .zip(sigma)
                        .map(|((&xi, &yi), &si)| ((yi - model.evaluate(&theta, xi)) / si).powi(2))
                        .sum();
                    if chi2.is_finite() && best.is_none_or(|(c, _)| chi2 < c) {
                        best = Some((chi2, theta));
                    }
                }
            }
            let (_, start) =
                best.ok_or_else(|| FitError::TooThin("fewer than 2 points with knots".into()))?;
            levenberg_marquardt(&f, x, y, sigma, &start)
        }
    }
}

pub(super) fn multiunzip(
    it: impl Iterator<Item = (f64, f64, f64)>,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut out = (Vec::new(), Vec::new(), Vec::new());
    for (a, b, c) in it {
        out.0.push(a);
        out.1.push(b);
        out.2.push(c);
    }
    out
}

/// Weighted least-squares line y = a + b x; `None` with fewer than 2 distinct x.
pub(super) fn weighted_line(x: &[f64], y: &[f64], w: &[f64]) -> Option<(f64, f64)> {
    let sw: f64 = w.iter().sum();
    if x.len() < 2 || sw <= 0.0 {
        return None;
    }
    let mx = x.iter().zip(w).map(|(a, b)| a * b).sum::<f64>() / sw;
    let my = y.iter().zip(w).map(|(a, b)| a * b).sum::<f64>() / sw;
    let sxx: f64 = x.iter().zip(w).map(|(a, b)| b * (a - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = x
        .iter()
        .zip(y)
        .zip(w)
        .map(|((a, c), b)| b * (a - mx) * (c - my))
        .sum();
    let slope = sxy / sxx;
    Some((my - slope * mx, slope))
}

/// The amplitude A of `model` with every other parameter held at `shape` (e.g. the paper's λc
/// and δ, which it quotes without A): weighted linear least squares, A = Σ w y g / Σ w g² with
/// g = f(x; 1, shape…), reweighted from the model as [`fit_points`] does. `None` when no point
/// has g > 0 or no point has knots.
pub fn fit_amplitude(model: FitModel, points: &[FitPoint], shape: &[f64]) -> Option<f64> {
    let mut theta = vec![1.0];
    theta.extend_from_slice(shape);
    let data: Vec<(f64, f64, f64, f64)> = points
        .iter()
        .filter(|p| p.samples() > 0)
        .map(|p| {
            (
                model.evaluate(&theta, p.x),
                p.probability(),
                p.sigma,
                p.samples() as f64,
            )
        })
        .collect();
    amplitude_reweighted(&data, variance_inflation(points))
}

/// The amplitude of least squares over (g, y, σ, n) = (law at unit amplitude, P, error bar,
/// samples) per point: first weighted by the error bars, then reweighted from the model.
pub(super) fn amplitude_reweighted(data: &[(f64, f64, f64, f64)], inflation: f64) -> Option<f64> {
    let solve = |weights: &dyn Fn(f64, f64, f64) -> f64| -> Option<f64> {
        let (mut num, mut den) = (0.0, 0.0);
        for &(g, y, s, n) in data {
            let w = weights(g, s, n);
            num += w * y * g;
            den += w * g * g;
        }
        (den > 0.0 && num > 0.0).then(|| num / den)
    };
    let mut a = solve(&|_, s, _| if s > 0.0 { 1.0 / (s * s) } else { 0.0 })?;
    for _ in 0..4 {
        a = solve(&|g, _, n| {
            let f = (a * g).clamp(0.5 / n, 1.0 - 0.5 / n);
            n / (inflation * f * (1.0 - f))
        })?;
    }
    Some(a)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 21: fig2a's L11 α had the 95 % interval [6.9e-4, 2.2e136] and was printed as
    /// "unconstrained"; an α above 1 (= P at Γ = 0) is no value at all, so it is a refusal.
    #[test]
    fn intervals_outside_a_parameters_range_are_refused() {
        let gamma = FitModel::GammaExponential;
        let err = within_ranges(gamma, &[(6.9e-4, 2.22e136), (1e3, 1e5)]).unwrap_err();
        assert!(
            matches!(&err, FitError::Unbounded(m) if m.contains("alpha") && m.contains("2.220e136")),
            "{err}"
        );
        assert!(within_ranges(gamma, &[(6.9e-4, 2.1e-3), (1e3, 1e5)]).is_ok());
        // Just above 1, a negative rate, a non-finite end: each is refused, naming its parameter.
        for (interval, name) in [
            ([(1e-3, 1.01), (1e3, 1e5)], "alpha"),
            ([(1e-3, 0.5), (-1.0, 1e5)], "beta"),
            ([(1e-3, 0.5), (1e3, f64::INFINITY)], "beta"),
        ] {
            let err = within_ranges(gamma, &interval).unwrap_err();
            assert!(err.to_string().contains(name), "{err}");
        }
        let power = FitModel::LengthPowerLaw;
        // λc and δ may take any value (λc has its own bound); A may not be negative.
        assert!(within_ranges(power, &[(1e-5, 3.0), (-40.0, 2.0), (0.5, 60.0)]).is_ok());
        assert!(within_ranges(power, &[(-1e-5, 3.0), (1.0, 2.0), (0.5, 6.0)]).is_err());
    }
}
