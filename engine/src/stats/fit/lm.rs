//! The Levenberg–Marquardt solver (see the module above for the method).

use super::*;
use nalgebra::{DMatrix, DVector};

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

pub(super) fn finish(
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
pub(super) fn weighted_system(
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
pub(super) fn reduce(jw: DMatrix<f64>, rw: DVector<f64>) -> (DMatrix<f64>, DVector<f64>) {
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
pub(super) fn damped_step(
    r: &DMatrix<f64>,
    qtr: &DVector<f64>,
    scale: &[f64],
    mu: f64,
) -> Option<Vec<f64>> {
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
pub(super) fn covariance_of(jw: &DMatrix<f64>) -> Option<(DMatrix<f64>, f64)> {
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
