//! The fiber model (Favier, section II): St X_tt − (T X_s)_s + Γ X_ssss = D (u − X_t) + F_c.
//!
//! Public surface used by the runner:
//! - [`Physics`], [`Numerics`], [`Initial`] and [`SceneSpec`]: the resolved, serializable settings
//!   (exactly what a cache key hashes).
//! - [`Simulation`]: the integrator state; [`Simulation::run_sampled`] streams [`Sample`]s.
//! - [`Checkpoint`]: full integrator state, restore-and-continue is bit-identical.
//! - [`SettingError`]: a refused setting, naming the [`Setting`]; every rule is in
//!   `validate.rs` ([`SceneSpec::validate`]).
//!
//! Files, in the order of a step (`step.rs` writes the order down):
//! - `simulation.rs`: [`Simulation`], its state, construction and restore;
//! - `model/`: the two models, `inertial.rs` (St > 0) and `overdamped.rs` (St = 0), each with
//!   its equations of motion and tension, behind one trait;
//! - `fields.rs`: stages 1–2, derivatives and flow at the grid points;
//! - `contact.rs`: stage 3, the cell list and pair forces (`implicit_contact.rs`: their
//!   Woodbury correction in stage 7);
//! - `tension.rs`: stage 4, the tension boundary-value problem;
//! - `stepper.rs`: stages 5–6, the BDF coefficients, histories and sums;
//! - `implicit.rs`: stage 7, the implicit solve for X^{n+1};
//! - `checks.rs`: stage 8, the checks and the diagnostics;
//! - `recovery.rs`: the sampled run and its recovery from failed steps;
//! - `timers.rs`: wall time per stage; `validate.rs`: the rules on the settings;
//! - `fd.rs`, `grid.rs`, `banded.rs`, `initial.rs`, `presets.rs`, `bench.rs`: finite
//!   differences, the grid, banded LU, initial states, accuracy presets, the benchmark.

use crate::flow::FlowSpec;

/// Physical parameters of one scene (dimensionless, as in the paper).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Physics {
    /// Stokes number St (inertia / viscous drag). 0 selects the overdamped model. Paper: 1e-2.
    pub stokes: f64,
    /// Bending rigidity Γ. Paper: 1e-5 … 1.
    pub rigidity: f64,
    /// Fiber length λ = L_f / L_u.
    pub length: f64,
    /// Fiber radius r0 (contact range is 2 r0). Paper: 1e-2.
    pub radius: f64,
    /// Contact force magnitude F0; `None` turns contact off (a "ghost" fiber). Paper: 1e3.
    pub contact_force: Option<f64>,
    /// Length penalty K in ∂_t|X_s| = K (1 − |X_s|). Paper: 1e3.
    pub penalty: f64,
    /// The contact law per unit length instead of per pair of grid points: `Some(n)` gives
    /// every pair the weight q_i q_j n (q the quadrature weights) instead of the paper's
    /// ½(q_i + q_j), so that the force density on a pressed strand, Σ_j q_j n f(d_ij) ≈ n ∫ f du,
    /// has a continuum limit and equals the paper's at n grid points per unit length (the
    /// paper's per-pair sum grows with the resolution: docs/model.md, "Contact stiffness and
    /// resolution"). `None` (default): the paper's law. Left out of the serialised settings
    /// (and so of the cache key) when `None`.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub contact_normalised_to: Option<f64>,
}

impl Default for Physics {
    fn default() -> Self {
        Self {
            stokes: 1e-2,
            rigidity: 1e-3,
            length: 4.0,
            radius: 1e-2,
            contact_force: Some(1e3),
            penalty: 1e3,
            contact_normalised_to: None,
        }
    }
}

/// Numerical settings: every field changes the result, so all of them are hashed.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Numerics {
    /// Grid points N. Cost O(N) per step; accuracy ~ (λ/N)^fd_order.
    pub points: usize,
    /// Finite-difference order: 2, 4 or 6 (default 6).
    pub fd_order: usize,
    /// BDF/extrapolation order: 1, 2 or 3. Default 2, measured: BDF2 is A-stable and runs L7,
    /// λ = 4, Γ = 1e-3 with contact at dt = 2e-3 for 100 turnover times (length error 1.4e-5);
    /// BDF3 (order 3 from an exact history, as in the convergence test; from a cold start, one
    /// BDF1 and one BDF2 step, its global order is 2, with an error 11× below BDF2's:
    /// `experiments/studies/convergence_orders.yaml`) is only A(α)-stable: with St > 0 it needs
    /// dt ≥ St/6 for the bending oscillations, and above that the explicit contact force
    /// destabilises it (failed at t ≈ 10 in the same run). Use 3 for smooth, contact-free work.
    pub bdf_order: usize,
    /// Requested time step (turnover times). The effective step is the largest dt' ≤ dt that
    /// divides the sample interval, so samples fall exactly on steps.
    pub dt: f64,
    /// Grid clustering towards the ends, 0 (uniform) … <1 (strong). Default 0.25:
    /// spacing at the ends is (1 − c), in the middle (1 + c) times the mean spacing.
    pub grid_clustering: f64,
    /// A step whose relative length error exceeds this fails. Default 1e-3, the paper's bound.
    pub max_length_error: f64,
    /// A step whose local stretch error max | |X_s| − 1 | exceeds this fails. Default 5e-2:
    /// accepted dense-contact states stay below ~1e-2, the failures of issue 8 reached 2 to 54.
    pub max_stretch_error: f64,
    /// On a failed step, the run returns to the last sample and retries with dt halved, up to
    /// this many times in a row (dt / 2^levels). 0 ends the realization at the first failure.
    /// Default 3.
    pub recovery_levels: u32,
    /// Samples run at a refined step before dt is doubled again (one level at a time).
    /// Default 4 (one turnover time at the default sampling).
    pub recovery_samples: u32,
    /// Linearly implicit contact (Woodbury correction, `implicit_contact.rs`). Default true.
    /// The explicit force of a pressed pair oscillates at ω dt ≈ 5 at dt = 2e-3 (the cause of
    /// the dense-contact failures of issue 8). Measured, stress profile `local` (L7, Γ = 1e-3,
    /// λ = 6–12, 2 × 400 turnover times each): implicit with `contact_spreading` 1 needed 5
    /// recoveries and kept the minimum distance ≥ 0.0176; explicit with spreading 2 needed 153
    /// and let it fall to 0.0148; both ended 0 of 8 realizations failed, implicit at 1.6× the
    /// CPU time. Off, contact is explicit and extrapolated with the other explicit terms.
    pub implicit_contact: bool,
    /// Width σ of the contact-force spreading kernel, in widest grid spacings (σ is at least
    /// r0). Default 1. Measured on L7, Γ = 1e-3, λ = 6 and 10, dt = 2e-3, 150 turnover times,
    /// no recovery: 2 runs with explicit or implicit contact; 1 needs `implicit_contact`
    /// (explicit failed at λ = 10, t = 136); 0.5 fails either way (an unresolved point force
    /// stretches the fiber faster than the tension responds). A narrower kernel keeps more of
    /// the repulsion of arc-close pairs (their spread forces overlap and cancel less).
    pub contact_spreading: f64,
    /// Tension corrections per step that move X^{n+1} onto the linearised length constraint
    /// (`projection.rs`): 0 (default) keeps the scheme without them, where the constraint
    /// acts only through the extrapolated tension and its penalty rate min(K, 1/(2 dt)).
    /// Measured (L7, Γ = 1e-3, λ = 10 and 12, seeds 1–3, 150 turnover times, no recovery):
    /// 2 at dt = 4e-3 runs all six (length error ≤ 3.4e-5), where 0 fails one at 4e-3; at
    /// 6e-3 three of six still fail, on the stretch bound (docs/accuracy-and-performance.md).
    /// Left out of the serialised settings (and so of the cache key) when 0.
    #[cfg_attr(feature = "serde", serde(default, skip_serializing_if = "is_zero"))]
    pub constraint_corrections: u32,
    /// First guess of the implicit contact's GMRES (`implicit_contact.rs`, [`ContactGuess`]);
    /// the stopping rule (residual ≤ 1e-13 of the right side) is the cold start's. Default
    /// `predicted` since numerics-7 (`zero` before); left out of the serialised settings (and
    /// so of the cache key) at the default, so that a default scene's settings read the same
    /// at every version: a record reads as its own version's default when the field is absent.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "ContactGuess::is_default")
    )]
    pub contact_guess: ContactGuess,
    /// Where the implicit contact's GMRES stops: the residual of the scaled capacitance system
    /// at this fraction of its right side ([`DEFAULT_CONTACT_TOLERANCE`], near rounding, so
    /// that the result does not depend on the iteration path). A looser one takes fewer
    /// iterations, but in dense contact it costs robustness before accuracy: at 1e-6, 16 of
    /// 24 stress realizations needed a recovery against 6 at the default, 1e-9 kept the
    /// default's count (docs/accuracy-and-performance.md); 0 < tolerance < 1. Left out of the
    /// serialised settings (and so of the cache key) at the default.
    #[cfg_attr(
        feature = "serde",
        serde(
            default = "default_contact_tolerance",
            skip_serializing_if = "is_default_contact_tolerance"
        )
    )]
    pub contact_tolerance: f64,
}

/// [`Numerics::contact_tolerance`]'s default, the stopping rule of every numerics version.
pub const DEFAULT_CONTACT_TOLERANCE: f64 = 1e-13;

#[cfg(feature = "serde")]
fn default_contact_tolerance() -> f64 {
    DEFAULT_CONTACT_TOLERANCE
}

#[cfg(feature = "serde")]
fn is_default_contact_tolerance(v: &f64) -> bool {
    v.to_bits() == DEFAULT_CONTACT_TOLERANCE.to_bits()
}

/// The implicit contact's first guess of the pair coefficients ĉ_p = √k_p b_pᵀ X^{n+1} (the
/// scaled pair separation along its normal at the new step).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum ContactGuess {
    /// GMRES from ĉ = 0 (the default up to numerics-6).
    Zero,
    /// The separation predicted from the motion, √k_p b_pᵀ X̃, X̃ = X^n + dt (3 V^n − V^{n−1})/2
    /// (X^n + dt V^n without V^{n−1}): from the state alone, so a resumed run continues bit
    /// for bit. (The previous step's coefficients were also measured, 10 % fewer iterations
    /// against this one's 30 %, and left out: that memory is not in the checkpoint.) The
    /// default since numerics-7.
    #[default]
    Predicted,
}

impl ContactGuess {
    /// Every guess, by name (`runner bench --contact-guess`).
    pub const ALL: [Self; 2] = [Self::Zero, Self::Predicted];

    /// The name in settings files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Zero => "zero",
            Self::Predicted => "predicted",
        }
    }

    /// Whether this is the default (left out of the serialised settings).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// Whether a count is 0 (a setting that is serialised only when it is not).
#[cfg(feature = "serde")]
fn is_zero(v: &u32) -> bool {
    *v == 0
}

impl Default for Numerics {
    fn default() -> Self {
        Self {
            points: 256,
            fd_order: 6,
            bdf_order: 2,
            dt: 2e-3,
            grid_clustering: 0.25,
            max_length_error: 1e-3,
            max_stretch_error: 5e-2,
            recovery_levels: 3,
            recovery_samples: 4,
            implicit_contact: true,
            contact_spreading: 1.0,
            constraint_corrections: 0,
            contact_guess: ContactGuess::Predicted,
            contact_tolerance: DEFAULT_CONTACT_TOLERANCE,
        }
    }
}

/// Initial conformation.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Initial {
    /// Straight, at rest, orientation uniform on the sphere and centre uniform in the unit cell
    /// (drawn from the realization seed with ChaCha).
    RandomStraight,
    /// Straight fiber along x deformed by free–free beam mode `mode` (1, 2, 3 …) of amplitude
    /// `amplitude` in y, at rest.
    Mode {
        /// Mode number, from 1.
        mode: usize,
        /// Largest displacement in y.
        amplitude: f64,
    },
    /// A given curve (resampled to the grid by arc length, rescaled to length λ), at rest.
    Curve(Vec<[f64; 3]>),
}

/// Everything that defines one realization except its seed.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SceneSpec {
    /// The carrier flow.
    pub flow: FlowSpec,
    /// Physical parameters (λ, Γ, St, contact).
    pub physics: Physics,
    /// Discretisation and solver settings.
    pub numerics: Numerics,
    /// Initial conformation.
    pub initial: Initial,
}

/// Health of the current state.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Diagnostics {
    /// |L(t) − λ| / λ with L the polygonal length of the grid points.
    pub length_error: f64,
    /// max over grid points of | |X_s| − 1 |.
    pub max_stretch_error: f64,
    /// Minimum distance between grid points distant along the fiber (contact exclusion applied);
    /// infinite when no such pair is within the search range.
    pub min_distance: f64,
    /// Number of grid-point pairs within 2 r0.
    pub active_contacts: usize,
    /// Steps taken so far.
    pub steps: u64,
}

/// Why a realization stopped.
/// Why a realization could not start or stopped.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum FiberError {
    /// A setting outside its valid range, refused before any step.
    #[error("invalid setting `{field}`: {message}")]
    InvalidSetting {
        /// The setting, as the scene names it.
        field: String,
        /// What is wrong and the valid range.
        message: String,
    },
    /// A step produced a non-finite state or broke a tolerance, and recovery could not help.
    #[error("numerical instability at t = {time}: {cause}")]
    Unstable {
        /// Simulated time of the failure.
        time: f64,
        /// Which check failed.
        cause: String,
        /// The state's health when it failed.
        diagnostics: Diagnostics,
    },
    /// With contact on, two segments passed through each other between samples (the topology changed).
    #[error("self-crossing with contact on between samples at t = {time} (segments {i} and {j})")]
    SelfCrossing {
        /// Simulated time of the sample after the crossing.
        time: f64,
        /// First segment of the crossing pair.
        i: usize,
        /// Second segment.
        j: usize,
        /// The state's health at that sample.
        diagnostics: Diagnostics,
    },
    /// A checkpoint restored into a scene it was not written by.
    #[error("checkpoint does not match this scene: {0}")]
    CheckpointMismatch(String),
}

/// One return to an earlier sample with a smaller step (see [`Numerics::recovery_levels`]).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Recovery {
    /// When the step failed.
    pub failed_at: f64,
    /// The sample time the run returned to.
    pub restarted_at: f64,
    /// The step used from there.
    pub dt: f64,
    /// The failure, as the error would have reported it.
    pub cause: String,
}

impl FiberError {
    /// Simulated time of the failure, for the errors that happen while stepping.
    pub fn time(&self) -> Option<f64> {
        match self {
            FiberError::Unstable { time, .. } | FiberError::SelfCrossing { time, .. } => {
                Some(*time)
            }
            _ => None,
        }
    }
}

/// One streamed conformation.
pub struct Sample<'a> {
    /// Sample number, from 0 at t = 0.
    pub index: usize,
    /// Simulated time (turnover times).
    pub time: f64,
    /// Grid-point positions (N of them).
    pub positions: &'a [[f64; 3]],
    /// Arc-length coordinate of each grid point (non-uniform grid).
    pub arclength: &'a [f64],
    /// Health of the state at this sample.
    pub diagnostics: Diagnostics,
}

mod banded;
pub mod bench;
mod checks;
mod contact;
mod fd;
mod fields;
mod grid;
mod implicit;
mod implicit_contact;
mod initial;
mod model;
mod presets;
mod projection;
mod recovery;
mod simulation;
mod step;
mod stepper;
mod tension;
mod timers;
mod validate;
mod vec3;
pub use contact::find_crossing;
pub use fd::{fornberg_weights, Derivatives, Stencil};
pub use grid::{grid_points, points_for_spacing, widest_spacing};
pub use initial::{
    check_curve, end_layer, free_free_mode, free_free_wavenumber, open_trefoil, packed_helix,
    CurveError,
};
pub use presets::{Accuracy, PresetSettings, DEFAULT_POINTS_PER_LENGTH};
pub use simulation::{Checkpoint, Simulation, StageTimers};
pub use stepper::History;
pub use validate::{
    validate_samples_per_time, Setting, SettingError, MAX_POINTS, MAX_RECOVERY_LEVELS,
};
