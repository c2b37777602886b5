//! Weighted nonlinear least squares (Levenberg–Marquardt) for the paper's two laws,
//! P(Γ) = α exp(−βΓ²) and P(λ) = A (λ − λc)^δ, with bootstrap intervals over realizations.
//!
//! The solver minimises χ² = Σ ((y_i − f(x_i; θ)) / σ_i)² with Marquardt's scaled damping. Each
//! step is the least-squares solution of the augmented system [J̃; √μ D] δθ ≈ [r̃; 0], with
//! J̃ = W^½ J, r̃ = W^½ r and D the column norms of J̃, solved by Householder QR (nalgebra):
//! this is the damped normal equations (J̃ᵀJ̃ + μ D²) δθ = J̃ᵀ r̃ without forming J̃ᵀJ̃, whose
//! condition number is the square of J̃'s (Moré 1978, "The Levenberg–Marquardt algorithm:
//! implementation and theory"). The covariance (J̃ᵀJ̃)⁻¹ = R⁻¹R⁻ᵀ comes from the same QR. The
//! Jacobian is by central differences (one-sided at a bound).

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Why a fit could not be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum FitError {
    /// Too few points with knots or degrees of freedom for the law.
    #[error("too thin for a fit: {0}")]
    TooThin(String),
    /// Levenberg–Marquardt, or too many bootstrap replicates, did not converge.
    #[error("fit did not converge: {0}")]
    NoConvergence(String),
    /// Non-finite or non-positive input (an abscissa, an error bar).
    #[error("invalid fit input: {0}")]
    InvalidInput(String),
    /// The parameters' correlation matrix is singular or too ill-conditioned to trust.
    #[error("ill-conditioned fit: {0}")]
    IllConditioned(String),
}

/// How a fitted parameter compares with a published value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Verdict {
    /// The published value lies inside our 95 % interval.
    Consistent,
    /// It lies outside an interval that does constrain the parameter.
    Inconsistent,
    /// The data do not constrain the parameter: it ended at a bound, or its 95 % interval is
    /// wider than its value.
    Unconstrained,
}

impl Verdict {
    /// The verdict on `published` for a parameter fitted to `value` with 95 % interval `interval_95`; `at_bound` when the fit ended at the parameter's bound.
    pub fn of(value: f64, interval_95: (f64, f64), at_bound: bool, published: f64) -> Self {
        let (lo, hi) = interval_95;
        if at_bound || !(lo.is_finite() && hi.is_finite()) || hi - lo > value.abs() {
            Verdict::Unconstrained
        } else if lo <= published && published <= hi {
            Verdict::Consistent
        } else {
            Verdict::Inconsistent
        }
    }
    /// `consistent`, `inconsistent` or `unconstrained`.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Consistent => "consistent",
            Verdict::Inconsistent => "inconsistent",
            Verdict::Unconstrained => "unconstrained",
        }
    }
}

/// Result of [`levenberg_marquardt`].
#[derive(Clone, Debug, PartialEq)]
pub struct LmResult {
    /// Parameters at the minimum.
    pub params: Vec<f64>,
    /// χ² at the minimum.
    pub chi2: f64,
    /// (JᵀWJ)⁻¹ at the optimum (asymptotic covariance, not rescaled by χ²/dof); NaN when J̃
    /// is rank-deficient.
    pub covariance: Vec<Vec<f64>>,
    /// Condition number of the correlation matrix (the covariance scaled to unit diagonal):
    /// large when parameters are nearly redundant; infinite when J̃ is rank-deficient.
    pub condition: f64,
    /// Iterations taken.
    pub iterations: usize,
}

/// Minimises Σ ((y − model(θ, x)) / σ)² from `start`. `model` may return NaN outside its
/// domain: such trial steps are rejected.
pub fn levenberg_marquardt(
    model: &dyn Fn(&[f64], f64) -> f64,
    x: &[f64],
    y: &[f64],
    sigma: &[f64],
    start: &[f64],
) -> Result<LmResult, FitError> {
    if x.len() != y.len() || x.len() != sigma.len() {
        return Err(FitError::InvalidInput(
            "x, y and sigma differ in length".into(),
        ));
    }
    if sigma.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
        return Err(FitError::InvalidInput(
            "every sigma must be finite and > 0".into(),
        ));
    }
    let m = start.len();
    let chi2_of = |theta: &[f64]| -> f64 {
        x.iter()
            .zip(y)
            .zip(sigma)
            .map(|((&xi, &yi), &si)| ((yi - model(theta, xi)) / si).powi(2))
            .sum()
    };
    let mut theta = start.to_vec();
    let mut chi2 = chi2_of(&theta);
    if !chi2.is_finite() {
        return Err(FitError::InvalidInput(
            "model is not finite at the start point".into(),
        ));
    }
    let mut mu = 1e-3;
    let mut iterations = 0;
    let max_iterations = 500;
    loop {
        iterations += 1;
        let (jw, rw) = weighted_system(model, &theta, x, y, sigma);
        let scale: Vec<f64> = (0..m).map(|k| jw.column(k).norm().max(1e-150)).collect();
        // ‖J̃δ − r̃‖² = ‖Rδ − Qᵀr̃‖² + const: one QR of J̃ per iteration, then each damping
        // trial only factors the small [R; √μ D].
        let (r, qtr) = reduce(jw, rw);
        let mut improved = false;
        for _ in 0..40 {
            let Some(step) = damped_step(&r, &qtr, &scale, mu) else {
                mu *= 10.0;
                continue;
            };
            let trial: Vec<f64> = theta.iter().zip(&step).map(|(t, s)| t + s).collect();
            let trial_chi2 = chi2_of(&trial);
            if trial_chi2.is_finite() && trial_chi2 <= chi2 {
                let relative = (chi2 - trial_chi2) / chi2.max(1e-300);
                let small_step = step
                    .iter()
                    .zip(&trial)
                    .all(|(s, t)| s.abs() <= 1e-10 * t.abs().max(1e-300));
                theta = trial;
                chi2 = trial_chi2;
                mu = (mu / 10.0).max(1e-12);
                improved = true;
                if relative < 1e-12 || small_step {
                    return finish(model, theta, chi2, x, y, sigma, iterations);
                }
                break;
            }
            mu *= 10.0;
        }
        if !improved {
            // No downhill step at any damping: we are at a minimum to working precision.
            return finish(model, theta, chi2, x, y, sigma, iterations);
        }
        if iterations >= max_iterations {
            return Err(FitError::NoConvergence(format!(
                "{max_iterations} iterations, χ² = {chi2:.4e}"
            )));
        }
    }
}

fn finish(
    model: &dyn Fn(&[f64], f64) -> f64,
    theta: Vec<f64>,
    chi2: f64,
    x: &[f64],
    y: &[f64],
    sigma: &[f64],
    iterations: usize,
) -> Result<LmResult, FitError> {
    let m = theta.len();
    let (jw, _) = weighted_system(model, &theta, x, y, sigma);
    let (covariance, condition) = match covariance_of(&jw) {
        Some((c, k)) => (
            (0..m)
                .map(|i| (0..m).map(|j| c[(i, j)]).collect())
                .collect(),
            k,
        ),
        None => (vec![vec![f64::NAN; m]; m], f64::INFINITY),
    };
    Ok(LmResult {
        params: theta,
        chi2,
        covariance,
        condition,
        iterations,
    })
}

/// Central differences with a step relative to each parameter, rows scaled by 1/σ_i (J̃), and
/// the scaled residuals r̃_i = (y_i − f(x_i)) / σ_i.
fn weighted_system(
    model: &dyn Fn(&[f64], f64) -> f64,
    theta: &[f64],
    x: &[f64],
    y: &[f64],
    sigma: &[f64],
) -> (DMatrix<f64>, DVector<f64>) {
    let m = theta.len();
    let mut jw = DMatrix::zeros(x.len(), m);
    let mut rw = DVector::zeros(x.len());
    let mut shifted = theta.to_vec();
    for (i, &xi) in x.iter().enumerate() {
        for k in 0..m {
            let h = 1e-6 * theta[k].abs().max(1e-8);
            shifted[k] = theta[k] + h;
            let plus = model(&shifted, xi);
            shifted[k] = theta[k] - h;
            let minus = model(&shifted, xi);
            shifted[k] = theta[k];
            // One-sided at a bound (the law is NaN beyond it), so that a parameter resting on
            // its bound keeps a finite derivative.
            let d = match (plus.is_finite(), minus.is_finite()) {
                (true, true) => (plus - minus) / (2.0 * h),
                (false, true) => (model(theta, xi) - minus) / h,
                (true, false) => (plus - model(theta, xi)) / h,
                (false, false) => f64::NAN,
            };
            jw[(i, k)] = if d.is_finite() { d / sigma[i] } else { 0.0 };
        }
        rw[i] = (y[i] - model(theta, xi)) / sigma[i];
    }
    (jw, rw)
}

/// R (m×m) and the first m entries of Qᵀr̃ from the QR of J̃ (n×m, padded with zero rows when
/// n < m so that R is square).
fn reduce(jw: DMatrix<f64>, rw: DVector<f64>) -> (DMatrix<f64>, DVector<f64>) {
    let (n, m) = jw.shape();
    let (jw, mut rw) = if n < m {
        (jw.resize_vertically(m, 0.0), rw.resize_vertically(m, 0.0))
    } else {
        (jw, rw)
    };
    let qr = jw.qr();
    qr.q_tr_mul(&mut rw);
    (qr.r(), rw.rows(0, m).into_owned())
}

/// Least-squares solution of [R; √μ diag(scale)] δ ≈ [Qᵀr̃; 0] by QR; `None` if singular.
fn damped_step(r: &DMatrix<f64>, qtr: &DVector<f64>, scale: &[f64], mu: f64) -> Option<Vec<f64>> {
    let m = r.ncols();
    let mut a = DMatrix::zeros(2 * m, m);
    a.view_mut((0, 0), (m, m)).copy_from(r);
    for k in 0..m {
        a[(m + k, k)] = mu.sqrt() * scale[k];
    }
    let mut b = DVector::zeros(2 * m);
    b.rows_mut(0, m).copy_from(qtr);
    let qr = a.qr();
    qr.q_tr_mul(&mut b);
    let r = qr.r();
    if (0..m).any(|k| r[(k, k)].is_nan() || r[(k, k)].abs() <= 1e-300) {
        return None;
    }
    let step = r.solve_upper_triangular(&b.rows(0, m).into_owned())?;
    step.iter()
        .all(|v| v.is_finite())
        .then(|| step.iter().copied().collect())
}

/// (J̃ᵀJ̃)⁻¹ = R⁻¹R⁻ᵀ from the QR of J̃, and the condition number of the corresponding
/// correlation matrix; `None` when J̃ has fewer rows than columns or R is singular.
fn covariance_of(jw: &DMatrix<f64>) -> Option<(DMatrix<f64>, f64)> {
    let (n, m) = jw.shape();
    if n < m {
        return None;
    }
    let r = jw.clone().qr().r();
    let largest = (0..m).map(|k| r[(k, k)].abs()).fold(0.0, f64::max);
    if (0..m).any(|k| r[(k, k)].is_nan() || r[(k, k)].abs() <= 1e-14 * largest) {
        return None;
    }
    let r_inv = r.solve_upper_triangular(&DMatrix::identity(m, m))?;
    let cov = &r_inv * r_inv.transpose();
    let d: Vec<f64> = (0..m).map(|k| cov[(k, k)].sqrt()).collect();
    let corr = DMatrix::from_fn(m, m, |i, j| cov[(i, j)] / (d[i] * d[j]));
    let eig = corr.symmetric_eigenvalues();
    let (lo, hi) = eig
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
    let condition = if lo > 0.0 { hi / lo } else { f64::INFINITY };
    cov.iter()
        .all(|v| v.is_finite())
        .then_some((cov, condition))
}

/// The two laws of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum FitModel {
    /// P(Γ) = α exp(−βΓ²); parameters [α, β].
    GammaExponential,
    /// P(λ) = A (λ − λc)^δ for λ > λc, 0 below; parameters [A, λc, δ].
    LengthPowerLaw,
}

impl FitModel {
    /// Parameter names in order, as `summary.json` and the paper's values use them.
    pub fn parameter_names(self) -> &'static [&'static str] {
        match self {
            FitModel::GammaExponential => &["alpha", "beta"],
            FitModel::LengthPowerLaw => &["A", "lambda_c", "delta"],
        }
    }

    /// The law at `x` (Γ or λ) for `params`.
    pub fn evaluate(self, params: &[f64], x: f64) -> f64 {
        match self {
            FitModel::GammaExponential => params[0] * (-params[1] * x * x).exp(),
            FitModel::LengthPowerLaw => {
                if x > params[1] {
                    params[0] * (x - params[1]).powf(params[2])
                } else {
                    0.0
                }
            }
        }
    }

    /// Parses a manifest name (`gamma_exponential`, `length_power_law`).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "gamma_exponential" => Some(FitModel::GammaExponential),
            "length_power_law" => Some(FitModel::LengthPowerLaw),
            _ => None,
        }
    }

    /// The manifest name (inverse of [`FitModel::from_name`]).
    pub fn name(self) -> &'static str {
        match self {
            FitModel::GammaExponential => "gamma_exponential",
            FitModel::LengthPowerLaw => "length_power_law",
        }
    }
}

/// Counts of one realization at one parameter point: what the bootstrap resamples.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RealizationCounts {
    /// Samples after the transient.
    pub samples: usize,
    /// Knotted samples among them.
    pub knotted: usize,
    /// Distinct knotting events (runs of knotted samples).
    pub events: usize,
}

/// One parameter point of a fit: its abscissa, error bar, and per-realization counts. The error
/// bars start the fit and set the pooled variance inflation; the final weights come from the
/// model (see [`fit_points`]).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FitPoint {
    /// Abscissa: Γ or λ.
    pub x: f64,
    /// Error bar used as the weight (kept fixed across bootstrap replicates).
    pub sigma: f64,
    /// Counts of each realization at this point.
    pub realizations: Vec<RealizationCounts>,
}

impl FitPoint {
    /// Knotted fraction of all samples (NaN without samples).
    pub fn probability(&self) -> f64 {
        let n: usize = self.realizations.iter().map(|r| r.samples).sum();
        let k: usize = self.realizations.iter().map(|r| r.knotted).sum();
        if n == 0 {
            f64::NAN
        } else {
            k as f64 / n as f64
        }
    }
    /// Knotting events over all realizations.
    pub fn events(&self) -> usize {
        self.realizations.iter().map(|r| r.events).sum()
    }
    /// Samples over all realizations.
    pub fn samples(&self) -> usize {
        self.realizations.iter().map(|r| r.samples).sum()
    }
}

/// Pooled variance inflation κ = Var(p̂) / (p̂(1−p̂)/n) over the points with 0 < p̂ < 1: the
/// factor by which correlation between samples widens the binomial variance (≈ the
/// integrated autocorrelation time). Pooled, because per point it is as noisy as the counts.
fn variance_inflation(points: &[FitPoint]) -> f64 {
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
fn fit_reweighted(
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

/// Smallest abscissa with P > 0 (infinite when none).
fn first_knotted(x: &[f64], y: &[f64]) -> f64 {
    x.iter()
        .zip(y)
        .filter(|(_, &yi)| yi > 0.0)
        .map(|(&xi, _)| xi)
        .fold(f64::INFINITY, f64::min)
}

/// The upper bound on λc: knots were seen at the smallest knotted λ, so the threshold lies below
/// it. `None` for laws without a bounded parameter.
pub fn lambda_c_bound(model: FitModel, x: &[f64], y: &[f64]) -> Option<f64> {
    (model == FitModel::LengthPowerLaw).then(|| first_knotted(x, y))
}

/// The law as the solver sees it: NaN (a rejected step) where λc reaches its bound.
fn bounded(model: FitModel, bound: Option<f64>) -> impl Fn(&[f64], f64) -> f64 {
    move |theta: &[f64], xi: f64| match bound {
        Some(b) if theta[1] >= b => f64::NAN,
        _ => model.evaluate(theta, xi),
    }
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

/// Fits `model` to the points, with bootstrap over realizations (seeded ChaCha8).
///
/// Weights: iteratively reweighted from the model, σ_i² = κ f_i (1 − f_i) / n_i, with κ the
/// variance inflation pooled over points from their error bars. Each bootstrap replicate draws
/// each point's realizations with replacement and refits the same way.
///
/// For [`FitModel::GammaExponential`] only the high-Γ side is fitted: points at or beyond the
/// maximum of P. For [`FitModel::LengthPowerLaw`] all points are used (those below λc contribute
/// through the model's zero).
pub fn fit_points(
    model: FitModel,
    points: &[FitPoint],
    guard: &FitGuard,
    seed: u64,
) -> Result<Fit, FitError> {
    let mut points: Vec<FitPoint> = points
        .iter()
        .filter(|p| p.probability().is_finite())
        .cloned()
        .collect();
    points.sort_by(|a, b| a.x.total_cmp(&b.x));
    if model == FitModel::GammaExponential {
        if let Some(peak) = (0..points.len())
            .max_by(|&i, &j| points[i].probability().total_cmp(&points[j].probability()))
        {
            points.drain(..peak);
        }
    }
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

    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut replicates: Vec<Vec<f64>> = Vec::new();
    for _ in 0..guard.bootstrap {
        let (yb, nb): (Vec<f64>, Vec<f64>) = points
            .iter()
            .map(|p| {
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
            })
            .unzip();
        if yb.iter().filter(|&&v| v > 0.0).count() < model.parameter_names().len() {
            continue;
        }
        if let Ok(f) = fit_reweighted(model, &x, &yb, &sigma, &nb, inflation) {
            replicates.push(f.params);
        }
    }
    let wanted = (guard.min_bootstrap_fraction * guard.bootstrap as f64).ceil() as usize;
    if replicates.len() < wanted {
        return Err(FitError::NoConvergence(format!(
            "only {} of {} bootstrap replicates converged, at least {wanted} needed for intervals",
            replicates.len(),
            guard.bootstrap
        )));
    }
    let bound = lambda_c_bound(model, &x, &y);
    let upper_bounds: Vec<Option<f64>> =
        (0..m).map(|k| if k == 1 { bound } else { None }).collect();
    // The solver stops short of a bound it pushes against: within 1e-3 of it counts as on it.
    let at_bound = (0..m)
        .map(|k| upper_bounds[k].is_some_and(|b| b - best.params[k] < 1e-3 * b.abs().max(1.0)))
        .collect();
    let interval = |lo: f64, hi: f64| -> Vec<(f64, f64)> {
        (0..m)
            .map(|k| {
                let mut v: Vec<f64> = replicates.iter().map(|r| r[k]).collect();
                v.sort_by(f64::total_cmp);
                (quantile(&v, lo), quantile(&v, hi))
            })
            .collect()
    };
    Ok(Fit {
        model,
        std_errors: (0..m).map(|k| best.covariance[k][k].sqrt()).collect(),
        interval_68: interval(0.16, 0.84),
        interval_95: interval(0.025, 0.975),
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

fn quantile(sorted: &[f64], q: f64) -> f64 {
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

fn multiunzip(it: impl Iterator<Item = (f64, f64, f64)>) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut out = (Vec::new(), Vec::new(), Vec::new());
    for (a, b, c) in it {
        out.0.push(a);
        out.1.push(b);
        out.2.push(c);
    }
    out
}

/// Weighted least-squares line y = a + b x; `None` with fewer than 2 distinct x.
fn weighted_line(x: &[f64], y: &[f64], w: &[f64]) -> Option<(f64, f64)> {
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
    let inflation = variance_inflation(points);
    let solve = |weights: &dyn Fn(f64, f64, f64) -> f64| -> Option<f64> {
        let (mut num, mut den) = (0.0, 0.0);
        for &(g, y, s, n) in &data {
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
