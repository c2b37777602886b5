//! Finite-time Lyapunov exponents of a flow (Favier Fig. 5 uses those of Alexakis 2011).
//!
//! For each tracer we integrate the trajectory dx/dt = u(x, t) together with the deformation
//! gradient dF/dt = ∇u(x, t) F, F(0) = I, by classical RK4. The tracer's FTLE is
//! ln σ_max(F(T)) / T with σ_max the largest singular value of F (nalgebra's 3×3 SVD; the
//! square root of the largest eigenvalue of the Cauchy–Green tensor FᵀF). To avoid overflow over long horizons F is
//! renormalised by its Frobenius norm every step and the logarithms of the scales are summed;
//! a scalar rescaling leaves the singular directions unchanged, so this is exact.

use super::Flow;
use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Mean and spread of the FTLE over tracers.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FtleEstimate {
    /// Mean FTLE over the tracers (per turnover time).
    pub mean: f64,
    /// Standard deviation over tracers / √tracers (NaN for one tracer).
    pub std_error: f64,
    /// Number of tracers.
    pub tracers: usize,
    /// Integration horizon T (turnover times).
    pub horizon: f64,
}

/// Largest RK4 step (turnover times). ABC gradients are at most 2π in size, so the RK4 error
/// per unit time, ~ (2π dt)⁴ / 120, stays below 1e-7.
const MAX_STEP: f64 = 5e-3;

/// FTLE of one tracer started at `x0`.
fn tracer_ftle(flow: &dyn Flow, x0: [f64; 3], horizon: f64) -> f64 {
    let steps = (horizon / MAX_STEP).ceil().max(1.0) as usize;
    let h = horizon / steps as f64;
    let mut x = Vector3::from(x0);
    let mut f = Matrix3::identity();
    let mut log_scale = 0.0;
    let rhs = |x: &Vector3<f64>, f: &Matrix3<f64>, t: f64| {
        let (u, g) = flow.velocity_and_gradient([x[0], x[1], x[2]], t);
        (Vector3::from(u), Matrix3::from_fn(|i, j| g[i][j]) * f)
    };
    for n in 0..steps {
        let t = n as f64 * h;
        let (k1x, k1f) = rhs(&x, &f, t);
        let (k2x, k2f) = rhs(&(x + 0.5 * h * k1x), &(f + 0.5 * h * k1f), t + 0.5 * h);
        let (k3x, k3f) = rhs(&(x + 0.5 * h * k2x), &(f + 0.5 * h * k2f), t + 0.5 * h);
        let (k4x, k4f) = rhs(&(x + h * k3x), &(f + h * k3f), t + h);
        x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        f += h / 6.0 * (k1f + 2.0 * k2f + 2.0 * k3f + k4f);
        let norm = f.norm();
        log_scale += norm.ln();
        f /= norm;
    }
    // σ_max of F directly (its SVD), rather than the square root of FᵀF's largest eigenvalue:
    // no squaring of the condition number.
    let sigma_max = f.singular_values().max();
    (log_scale + sigma_max.ln()) / horizon
}

/// FTLE over `horizon` turnover times, averaged over `tracers` tracers drawn uniformly in the
/// unit cell [0, 1)³ from a ChaCha8 stream seeded with `seed`. `std_error` is the standard
/// deviation over tracers divided by √tracers (NaN for a single tracer). A horizon that is not
/// finite and positive, or no tracers, gives NaN.
///
/// ```
/// use engine::flow::{finite_time_lyapunov, FlowSpec, LinearFlow};
///
/// // u = (x, −y, 0) stretches at rate 1: the FTLE is 1.
/// let hyperbolic = LinearFlow([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 0.0]]);
/// let e = finite_time_lyapunov(&hyperbolic, 2.0, 4, 1);
/// assert!((e.mean - 1.0).abs() < 1e-9);
///
/// // The chaotic L10 flow of Table I keeps a positive exponent.
/// let l10 = FlowSpec::from_label("L10").unwrap().build().unwrap();
/// assert!(finite_time_lyapunov(l10.as_ref(), 1.0, 8, 7).mean > 0.0);
/// ```
pub fn finite_time_lyapunov(
    flow: &dyn Flow,
    horizon: f64,
    tracers: usize,
    seed: u64,
) -> FtleEstimate {
    if !(horizon.is_finite() && horizon > 0.0) || tracers == 0 {
        return FtleEstimate {
            mean: f64::NAN,
            std_error: f64::NAN,
            tracers,
            horizon,
        };
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let values: Vec<f64> = (0..tracers)
        .map(|_| {
            let x0 = [rng.gen::<f64>(), rng.gen::<f64>(), rng.gen::<f64>()];
            tracer_ftle(flow, x0, horizon)
        })
        .collect();
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let std_error = if values.len() > 1 {
        (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt()
    } else {
        f64::NAN
    };
    FtleEstimate {
        mean,
        std_error,
        tracers,
        horizon,
    }
}
