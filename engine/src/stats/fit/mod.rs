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

//!
//! One module per job: [`lm`] (the solver), [`laws`] (the two laws and the data they are
//! fitted to), [`bootstrap`] (fits with intervals, guards and amplitude fits), [`joint`] (the joint test of
//! published values) and [`verdict`].
//! Every item is re-exported here, so `engine::stats::fit::X` paths are unchanged.

pub mod bootstrap;
pub mod joint;
pub mod laws;
pub mod lm;
pub mod verdict;

pub use bootstrap::{fit_amplitude, fit_once, fit_points, Fit, FitGuard};
pub use joint::{test_published, JointTest};
pub use laws::{lambda_c_bound, FitModel, FitPoint, RealizationCounts};
pub use lm::{levenberg_marquardt, LmResult};
pub use verdict::Verdict;

use laws::*;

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
    /// A parameter's bootstrap interval runs out of the range it can take (α above 1): the
    /// points do not bound it, and no interval would mean anything.
    #[error("not bounded by the data: {0}")]
    Unbounded(String),
    /// A parameter sits at its bound, or the bootstrap pushes it there, where a test's
    /// resampled distribution collapses (the replicates are pinned with the hypothesis).
    #[error("at its bound: {0}")]
    AtBound(String),
    /// The parameters' correlation matrix is singular or too ill-conditioned to trust.
    #[error("ill-conditioned fit: {0}")]
    IllConditioned(String),
}
