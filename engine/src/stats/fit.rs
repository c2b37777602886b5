//! Weighted nonlinear least squares (Levenberg–Marquardt) for the paper's two laws,
//! P(Γ) = α exp(−βΓ²) and P(λ) = A (λ − λc)^δ, with bootstrap intervals over realizations.
//!
//! The solver minimises χ² = Σ ((y_i − f(x_i; θ)) / σ_i)² with Marquardt's scaled damping
//! (JᵀWJ + μ diag JᵀWJ) δθ = JᵀW r; the Jacobian is by central differences.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Why a fit could not be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error, Serialize, Deserialize)]
pub enum FitError {
    #[error("too thin for a fit: {0}")]
    TooThin(String),
    #[error("fit did not converge: {0}")]
    NoConvergence(String),
    #[error("invalid fit input: {0}")]
    InvalidInput(String),
}

/// Result of [`levenberg_marquardt`].
#[derive(Clone, Debug, PartialEq)]
pub struct LmResult {
    pub params: Vec<f64>,
    pub chi2: f64,
    /// (JᵀWJ)⁻¹ at the optimum (asymptotic covariance, not rescaled by χ²/dof).
    pub covariance: Vec<Vec<f64>>,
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
        let jac = jacobian(model, &theta, x);
        let (a, g) = normal_equations(&jac, &theta, model, x, y, sigma);
        let mut improved = false;
        for _ in 0..40 {
            let mut damped = a.clone();
            for k in 0..m {
                damped[k][k] += mu * a[k][k].max(1e-300);
            }
            let Some(step) = solve(&damped, &g) else {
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
    let jac = jacobian(model, &theta, x);
    let (a, _) = normal_equations(&jac, &theta, model, x, y, sigma);
    let covariance = invert(&a).unwrap_or_else(|| vec![vec![f64::NAN; theta.len()]; theta.len()]);
    Ok(LmResult {
        params: theta,
        chi2,
        covariance,
        iterations,
    })
}

/// Central differences with a step relative to each parameter.
fn jacobian(model: &dyn Fn(&[f64], f64) -> f64, theta: &[f64], x: &[f64]) -> Vec<Vec<f64>> {
    x.iter()
        .map(|&xi| {
            (0..theta.len())
                .map(|k| {
                    let h = 1e-6 * theta[k].abs().max(1e-8);
                    let mut plus = theta.to_vec();
                    let mut minus = theta.to_vec();
                    plus[k] += h;
                    minus[k] -= h;
                    let d = (model(&plus, xi) - model(&minus, xi)) / (2.0 * h);
                    if d.is_finite() {
                        d
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect()
}

fn normal_equations(
    jac: &[Vec<f64>],
    theta: &[f64],
    model: &dyn Fn(&[f64], f64) -> f64,
    x: &[f64],
    y: &[f64],
    sigma: &[f64],
) -> (Vec<Vec<f64>>, Vec<f64>) {
    let m = theta.len();
    let mut a = vec![vec![0.0; m]; m];
    let mut g = vec![0.0; m];
    for (i, row) in jac.iter().enumerate() {
        let w = 1.0 / (sigma[i] * sigma[i]);
        let r = y[i] - model(theta, x[i]);
        for p in 0..m {
            g[p] += w * row[p] * r;
            for q in 0..m {
                a[p][q] += w * row[p] * row[q];
            }
        }
    }
    (a, g)
}

/// Gaussian elimination with partial pivoting (the systems are 2×2 or 3×3).
fn solve(a: &[Vec<f64>], b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    let mut m: Vec<Vec<f64>> = a
        .iter()
        .zip(b)
        .map(|(r, &bi)| r.iter().copied().chain([bi]).collect())
        .collect();
    for c in 0..n {
        let pivot = (c..n).max_by(|&i, &j| m[i][c].abs().total_cmp(&m[j][c].abs()))?;
        if m[pivot][c].abs() < 1e-300 || !m[pivot][c].is_finite() {
            return None;
        }
        m.swap(c, pivot);
        let pivot_row = m[c].clone();
        for row in m.iter_mut().skip(c + 1) {
            let f = row[c] / pivot_row[c];
            for (x, p) in row.iter_mut().zip(&pivot_row).skip(c) {
                *x -= f * p;
            }
        }
    }
    let mut out = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|k| m[r][k] * out[k]).sum();
        out[r] = (m[r][n] - s) / m[r][r];
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}

fn invert(a: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let n = a.len();
    let columns: Option<Vec<Vec<f64>>> = (0..n)
        .map(|c| {
            let e: Vec<f64> = (0..n).map(|r| f64::from(u8::from(r == c))).collect();
            solve(a, &e)
        })
        .collect();
    let columns = columns?;
    Some(
        (0..n)
            .map(|r| (0..n).map(|c| columns[c][r]).collect())
            .collect(),
    )
}

/// The two laws of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FitModel {
    /// P(Γ) = α exp(−βΓ²); parameters [α, β].
    GammaExponential,
    /// P(λ) = A (λ − λc)^δ for λ > λc, 0 below; parameters [A, λc, δ].
    LengthPowerLaw,
}

impl FitModel {
    pub fn parameter_names(self) -> &'static [&'static str] {
        match self {
            FitModel::GammaExponential => &["alpha", "beta"],
            FitModel::LengthPowerLaw => &["A", "lambda_c", "delta"],
        }
    }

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

    pub fn name(self) -> &'static str {
        match self {
            FitModel::GammaExponential => "gamma_exponential",
            FitModel::LengthPowerLaw => "length_power_law",
        }
    }
}

/// Counts of one realization at one parameter point: what the bootstrap resamples.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RealizationCounts {
    pub samples: usize,
    pub knotted: usize,
    /// Distinct knotting events (runs of knotted samples).
    pub events: usize,
}

/// One parameter point of a fit: its abscissa, error bar, and per-realization counts. The error
/// bars start the fit and set the pooled variance inflation; the final weights come from the
/// model (see [`fit_points`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FitPoint {
    pub x: f64,
    /// Error bar used as the weight (kept fixed across bootstrap replicates).
    pub sigma: f64,
    pub realizations: Vec<RealizationCounts>,
}

impl FitPoint {
    pub fn probability(&self) -> f64 {
        let n: usize = self.realizations.iter().map(|r| r.samples).sum();
        let k: usize = self.realizations.iter().map(|r| r.knotted).sum();
        if n == 0 {
            f64::NAN
        } else {
            k as f64 / n as f64
        }
    }
    pub fn events(&self) -> usize {
        self.realizations.iter().map(|r| r.events).sum()
    }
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
    let f = move |theta: &[f64], xi: f64| model.evaluate(theta, xi);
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

/// When a data set is too thin to fit: the guard reports a reason instead of a number.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FitGuard {
    /// Points with at least one knotted sample needed (more than the parameters).
    pub min_points_with_knots: usize,
    /// Knotting events needed over all points.
    pub min_events: usize,
    /// Bootstrap replicates.
    pub bootstrap: usize,
}

impl Default for FitGuard {
    fn default() -> Self {
        Self {
            min_points_with_knots: 3,
            min_events: 10,
            bootstrap: 200,
        }
    }
}

/// A fitted law with its intervals.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fit {
    pub model: FitModel,
    pub params: Vec<f64>,
    /// √diag of the asymptotic covariance (JᵀWJ)⁻¹.
    pub std_errors: Vec<f64>,
    /// Central 68 % bootstrap interval (16th–84th percentile) per parameter.
    pub interval_68: Vec<(f64, f64)>,
    /// Central 95 % bootstrap interval (2.5th–97.5th percentile) per parameter.
    pub interval_95: Vec<(f64, f64)>,
    pub chi2: f64,
    pub dof: usize,
    /// Abscissae of the points fitted.
    pub x_used: Vec<f64>,
    /// Bootstrap replicates that converged (out of [`FitGuard::bootstrap`]).
    pub bootstrap_converged: usize,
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
    let m = best.params.len();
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
    let f = move |theta: &[f64], xi: f64| model.evaluate(theta, xi);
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
            let first_knotted = x
                .iter()
                .zip(y)
                .filter(|(_, &yi)| yi > 0.0)
                .map(|(&xi, _)| xi)
                .fold(f64::INFINITY, f64::min);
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
