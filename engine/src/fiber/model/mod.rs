//! The fiber models: what differs between the inertial (St > 0, [`Inertial`]) and the
//! overdamped (St = 0, [`Overdamped`]) equations of motion. The stages of a step
//! (`super::step`) are the same for both; they ask the model for its terms through
//! [`FiberModel`] and never branch on which one it is. A new model is a new file here.
//!
//! In both, κ (the penalty K capped at 1/(2 dt)) stands for K: the penalty acts through
//! explicitly extrapolated tension, and a relaxation faster than the step cannot be followed.
//! Measured on L7, λ = 4, Γ = 1e-3 with contact, BDF2, dt = 2e-3: a cap of 1/dt diverges in
//! 20 steps, 1/(4 dt) lets the length error reach 1e-3 in dense contact, 1/(2 dt) keeps it
//! below 1e-5. The rate used is reported in the summary as `penalty_rate`.

mod inertial;
mod overdamped;

pub(super) use inertial::Inertial;
pub(super) use overdamped::Overdamped;

use super::fd::Stencil;
use super::fields::Fields;
use super::implicit_contact::ForceResponse;
use super::Physics;

/// Weights of the implicit operator c0 I + Γ D4 − … and of the BDF sums on its right side,
/// E* + cx Σ a_j X^{n+1−j} + cv Σ a_j V^{n+1−j}.
#[derive(Clone, Copy, Debug)]
pub(super) struct BdfWeights {
    pub c0: f64,
    pub cx: f64,
    pub cv: f64,
}

/// The terms of one model, over the whole grid (one call per stage, not per point).
pub(super) trait FiberModel: Send + Sync {
    /// Derivatives of V^n the model's terms read (V_s for the inertial model); the derivative
    /// stage calls it after X_s … X_ssss.
    fn velocity_derivatives(&self, d1: &Stencil, v: &[[f64; 3]], vs: &mut [[f64; 3]]);

    /// Weight w of T_ss in the tension equation w T_ss − |X_ss|² T = rhs, and of T_s X_s in
    /// the implicit operator's −w T_s ∂_s.
    fn tension_weight(&self) -> f64;

    /// Right side of the tension equation at the interior points 1..n−1 (`rhs[i][0]`).
    fn tension_rhs(&self, f: &Fields, v: &[[f64; 3]], kappa: f64, rhs: &mut [[f64; 1]]);

    /// Explicit terms E^n at every point, contact excluded.
    fn explicit_terms(&self, f: &Fields, v: &[[f64; 3]], e: &mut [[f64; 3]]);

    /// The contact force `fc` as the position equation applies it (through the mobility, at
    /// tangents `xs`), into `out`.
    fn mobile_forces(&self, xs: &[[f64; 3]], fc: &[[f64; 3]], out: &mut [[f64; 3]]);

    /// How the implicit-contact correction applies a linearised pair force.
    fn force_response(&self) -> ForceResponse;

    /// The BDF weights for leading coefficient `a0` and step `dt`.
    fn bdf_weights(&self, a0: f64, dt: f64) -> BdfWeights;
}

/// The model of `physics`: inertial for St > 0, overdamped for St = 0 (the one place that
/// reads the Stokes number to choose).
pub(super) fn for_physics(physics: &Physics) -> Box<dyn FiberModel> {
    if physics.stokes > 0.0 {
        Box::new(Inertial {
            stokes: physics.stokes,
            rigidity: physics.rigidity,
        })
    } else {
        Box::new(Overdamped {
            rigidity: physics.rigidity,
        })
    }
}
