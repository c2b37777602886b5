//! Finite-time Lyapunov exponents of a flow (Favier Fig. 5 uses those of Alexakis 2011).
//!
//! For each tracer we integrate the trajectory dx/dt = u(x, t) together with the deformation
//! gradient dF/dt = ∇u(x, t) F, F(0) = I, by classical RK4. The tracer's FTLE is
//! ln σ_max(F(T)) / T with σ_max the largest singular value (the square root of the largest
//! eigenvalue of the Cauchy–Green tensor FᵀF). To avoid overflow over long horizons F is
//! renormalised by its Frobenius norm every step and the logarithms of the scales are summed;
//! a scalar rescaling leaves the singular directions unchanged, so this is exact.

use super::Flow;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Mean and spread of the FTLE over tracers.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FtleEstimate {
    pub mean: f64,
    pub std_error: f64,
    pub tracers: usize,
    pub horizon: f64,
}

/// Largest RK4 step (turnover times). ABC gradients are at most 2π in size, so the RK4 error
/// per unit time, ~ (2π dt)⁴ / 120, stays below 1e-7.
const MAX_STEP: f64 = 5e-3;

type Mat = [[f64; 3]; 3];

fn mat_mul(a: &Mat, b: &Mat) -> Mat {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn axpy_mat(f: &Mat, h: f64, k: &Mat) -> Mat {
    let mut out = *f;
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] += h * k[i][j];
        }
    }
    out
}

fn axpy_vec(x: [f64; 3], h: f64, k: [f64; 3]) -> [f64; 3] {
    [x[0] + h * k[0], x[1] + h * k[1], x[2] + h * k[2]]
}

/// Largest eigenvalue of a symmetric 3×3 matrix.
fn largest_eigenvalue(a: Mat) -> f64 {
    crate::linalg::symmetric_eigenvalues(a.iter().map(|r| r.to_vec()).collect())
        .into_iter()
        .fold(f64::NEG_INFINITY, f64::max)
}

/// FTLE of one tracer started at `x0`.
fn tracer_ftle(flow: &dyn Flow, x0: [f64; 3], horizon: f64) -> f64 {
    let steps = (horizon / MAX_STEP).ceil().max(1.0) as usize;
    let h = horizon / steps as f64;
    let mut x = x0;
    let mut f: Mat = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut log_scale = 0.0;
    let rhs = |x: [f64; 3], f: &Mat, t: f64| {
        let (u, g) = flow.velocity_and_gradient(x, t);
        (u, mat_mul(&g, f))
    };
    for n in 0..steps {
        let t = n as f64 * h;
        let (k1x, k1f) = rhs(x, &f, t);
        let (k2x, k2f) = rhs(
            axpy_vec(x, 0.5 * h, k1x),
            &axpy_mat(&f, 0.5 * h, &k1f),
            t + 0.5 * h,
        );
        let (k3x, k3f) = rhs(
            axpy_vec(x, 0.5 * h, k2x),
            &axpy_mat(&f, 0.5 * h, &k2f),
            t + 0.5 * h,
        );
        let (k4x, k4f) = rhs(axpy_vec(x, h, k3x), &axpy_mat(&f, h, &k3f), t + h);
        for i in 0..3 {
            x[i] += h / 6.0 * (k1x[i] + 2.0 * k2x[i] + 2.0 * k3x[i] + k4x[i]);
            for j in 0..3 {
                f[i][j] += h / 6.0 * (k1f[i][j] + 2.0 * k2f[i][j] + 2.0 * k3f[i][j] + k4f[i][j]);
            }
        }
        let norm = f.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
        log_scale += norm.ln();
        f.iter_mut().flatten().for_each(|v| *v /= norm);
    }
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| f[k][i] * f[k][j]).sum();
        }
    }
    (log_scale + 0.5 * largest_eigenvalue(c).ln()) / horizon
}

/// FTLE over `horizon` turnover times, averaged over `tracers` tracers drawn uniformly in the
/// unit cell [0, 1)³ from a ChaCha8 stream seeded with `seed`. `std_error` is the standard
/// deviation over tracers divided by √tracers (NaN for a single tracer).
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
