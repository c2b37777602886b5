//! The engine's rules on a scene's settings, in one place: [`Physics::validate`],
//! [`Numerics::validate`], [`Initial::validate`] and [`SceneSpec::validate`], each refusal a
//! [`SettingError`] that names the field, its value and the fix. [`Simulation::new`] checks
//! them (all but the contact resolution, [`SceneSpec::validate_resolution`]); the runner calls
//! [`SceneSpec::validate`] at plan time and only maps the field to its manifest key and line.
//!
//! [`Simulation::new`]: super::Simulation::new

use super::grid::{points_for_spacing, widest_spacing};
use super::initial::{free_free_mode, free_free_wavenumber};
use super::{FiberError, Initial, Numerics, Physics, SceneSpec, DEFAULT_CONTACT_TOLERANCE};
use std::f64::consts::PI;

/// Largest grid a realization may have: far beyond any experiment (λ = 24 at 64 per unit
/// length is 1536), and small enough that no setting can take the machine's memory.
pub const MAX_POINTS: usize = 200_000;

/// Most halvings of dt after a failed step: 2^30 steps per step is already past any use, and
/// the step counter must not overflow.
pub const MAX_RECOVERY_LEVELS: u32 = 30;

/// Most tension corrections per step ([`Numerics::constraint_corrections`]): each is a banded
/// solve and a response of the implicit operator; past a few they change nothing.
pub const MAX_CONSTRAINT_CORRECTIONS: u32 = 8;

/// A setting of a scene, named as the engine's types name it (the runner maps each to its
/// manifest key).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Setting {
    /// [`Physics::stokes`].
    Stokes,
    /// [`Physics::rigidity`].
    Rigidity,
    /// [`Physics::length`].
    Length,
    /// [`Physics::radius`].
    Radius,
    /// [`Physics::contact_force`].
    ContactForce,
    /// [`Physics::contact_normalised_to`].
    ContactNormalisedTo,
    /// [`Physics::penalty`].
    Penalty,
    /// [`Numerics::points`].
    Points,
    /// [`Numerics::fd_order`].
    FdOrder,
    /// [`Numerics::bdf_order`].
    BdfOrder,
    /// [`Numerics::dt`].
    Dt,
    /// [`Numerics::grid_clustering`].
    GridClustering,
    /// [`Numerics::max_length_error`].
    MaxLengthError,
    /// [`Numerics::max_stretch_error`].
    MaxStretchError,
    /// [`Numerics::recovery_levels`].
    RecoveryLevels,
    /// [`Numerics::contact_spreading`].
    ContactSpreading,
    /// [`Numerics::constraint_corrections`].
    ConstraintCorrections,
    /// [`Numerics::contact_tolerance`].
    ContactTolerance,
    /// The mode number of [`Initial::Mode`].
    InitialMode,
    /// The amplitude of [`Initial::Mode`].
    InitialAmplitude,
    /// The points of [`Initial::Curve`].
    InitialCurve,
    /// Samples per turnover time (an argument of [`super::Simulation::new`]).
    SamplesPerTime,
}

impl Setting {
    /// The field's name: the struct field's (`fd_order`), dotted inside [`Initial`]
    /// (`initial.mode`).
    pub fn name(self) -> &'static str {
        match self {
            Setting::Stokes => "stokes",
            Setting::Rigidity => "rigidity",
            Setting::Length => "length",
            Setting::Radius => "radius",
            Setting::ContactForce => "contact_force",
            Setting::ContactNormalisedTo => "contact_normalised_to",
            Setting::Penalty => "penalty",
            Setting::Points => "points",
            Setting::FdOrder => "fd_order",
            Setting::BdfOrder => "bdf_order",
            Setting::Dt => "dt",
            Setting::GridClustering => "grid_clustering",
            Setting::MaxLengthError => "max_length_error",
            Setting::MaxStretchError => "max_stretch_error",
            Setting::RecoveryLevels => "recovery_levels",
            Setting::ContactSpreading => "contact_spreading",
            Setting::ConstraintCorrections => "constraint_corrections",
            Setting::ContactTolerance => "contact_tolerance",
            Setting::InitialMode => "initial.mode",
            Setting::InitialAmplitude => "initial.amplitude",
            Setting::InitialCurve => "initial.curve",
            Setting::SamplesPerTime => "samples_per_time",
        }
    }
}

impl std::fmt::Display for Setting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A setting outside its valid range, refused before any step.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("invalid setting `{field}`: {message}")]
pub struct SettingError {
    /// The setting at fault.
    pub field: Setting,
    /// Its value, as the message writes it.
    pub value: String,
    /// What is wrong, the value, and what to use instead.
    pub message: String,
}

impl SettingError {
    fn new(field: Setting, value: impl std::fmt::Display, message: String) -> Self {
        Self {
            field,
            value: value.to_string(),
            message,
        }
    }
}

impl From<SettingError> for FiberError {
    fn from(e: SettingError) -> Self {
        FiberError::InvalidSetting {
            field: e.field.name().into(),
            message: e.message,
        }
    }
}

fn positive(field: Setting, v: f64) -> Result<(), SettingError> {
    if v.is_finite() && v > 0.0 {
        return Ok(());
    }
    Err(SettingError::new(
        field,
        v,
        format!("must be a finite number > 0, got {v}"),
    ))
}

fn non_negative(field: Setting, v: f64) -> Result<(), SettingError> {
    if v.is_finite() && v >= 0.0 {
        return Ok(());
    }
    Err(SettingError::new(
        field,
        v,
        format!("must be a finite number ≥ 0, got {v}"),
    ))
}

impl Physics {
    /// Each parameter's range, and the contact exclusion against the length.
    pub fn validate(&self) -> Result<(), SettingError> {
        non_negative(Setting::Stokes, self.stokes)?;
        positive(Setting::Rigidity, self.rigidity)?;
        positive(Setting::Length, self.length)?;
        positive(Setting::Radius, self.radius)?;
        if let Some(f0) = self.contact_force {
            if !(f0.is_finite() && f0 > 0.0) {
                return Err(SettingError::new(
                    Setting::ContactForce,
                    f0,
                    format!("must be a finite number > 0, got {f0}; to turn contact off, give no contact force (`off` in a manifest)"),
                ));
            }
        }
        non_negative(Setting::Penalty, self.penalty)?;
        if let Some(n) = self.contact_normalised_to {
            positive(Setting::ContactNormalisedTo, n)?;
            if self.contact_force.is_none() {
                return Err(SettingError::new(
                    Setting::ContactNormalisedTo,
                    n,
                    "normalises the contact law, but contact is off (no contact_force): give a contact force or leave this out".to_string(),
                ));
            }
        }
        // Contact ignores points closer than π r0 along the fiber: with π r0 ≥ λ/2 no two
        // points of the fiber could ever repel.
        if self.contact_force.is_some() && PI * self.radius >= 0.5 * self.length {
            return Err(SettingError::new(
                Setting::Radius,
                self.radius,
                format!(
                    "r0 = {} is not small against the length λ = {}: contact excludes points closer than π r0 = {:.3} along the fiber, which is at least half of it; use radius < λ/(2π) = {:.3e} (the paper: 1e-2) or turn contact_force off",
                    self.radius,
                    self.length,
                    PI * self.radius,
                    self.length / (2.0 * PI)
                ),
            ));
        }
        Ok(())
    }
}

impl Numerics {
    /// Each setting's range; the grid against the FD stencils.
    pub fn validate(&self) -> Result<(), SettingError> {
        let (fd, bdf, n) = (self.fd_order, self.bdf_order, self.points);
        if ![2, 4, 6].contains(&fd) {
            let message = format!("must be 2, 4 or 6, got {fd}");
            return Err(SettingError::new(Setting::FdOrder, fd, message));
        }
        if !(1..=3).contains(&bdf) {
            let message = format!("must be 1, 2 or 3, got {bdf}");
            return Err(SettingError::new(Setting::BdfOrder, bdf, message));
        }
        // The one-sided end stencils of X_ssss need fd_order + 4 points, and the free-end rows
        // two more.
        let min = fd + 6;
        if n < min {
            let message = format!("{n} is too few: at least {min} for fd_order {fd}");
            return Err(SettingError::new(Setting::Points, n, message));
        }
        if n > MAX_POINTS {
            let message = format!(
                "{n} is beyond what one fiber realization can hold sensibly (limit {MAX_POINTS})"
            );
            return Err(SettingError::new(Setting::Points, n, message));
        }
        positive(Setting::Dt, self.dt)?;
        let c = self.grid_clustering;
        if !(0.0..1.0).contains(&c) {
            let message = format!("must be in [0, 1), got {c} (0 is a uniform grid)");
            return Err(SettingError::new(Setting::GridClustering, c, message));
        }
        positive(Setting::MaxLengthError, self.max_length_error)?;
        positive(Setting::MaxStretchError, self.max_stretch_error)?;
        let levels = self.recovery_levels;
        if levels > MAX_RECOVERY_LEVELS {
            let message = format!(
                "{levels} halvings of dt is beyond use (limit {MAX_RECOVERY_LEVELS}; the default is 3)"
            );
            return Err(SettingError::new(Setting::RecoveryLevels, levels, message));
        }
        let k = self.constraint_corrections;
        if k > MAX_CONSTRAINT_CORRECTIONS {
            let message = format!(
                "{k} corrections per step is beyond use (limit {MAX_CONSTRAINT_CORRECTIONS}; 0 turns them off)"
            );
            return Err(SettingError::new(
                Setting::ConstraintCorrections,
                k,
                message,
            ));
        }
        let tolerance = self.contact_tolerance;
        if !(tolerance > 0.0 && tolerance < 1.0) {
            let message = format!(
                "must lie in (0, 1), got {tolerance} (a fraction of the contact system's right side; the default is {DEFAULT_CONTACT_TOLERANCE:e})"
            );
            return Err(SettingError::new(
                Setting::ContactTolerance,
                tolerance,
                message,
            ));
        }
        positive(Setting::ContactSpreading, self.contact_spreading)
    }
}

impl Initial {
    /// The mode's number and amplitude (for a fiber of length `length`), and a curve's
    /// geometry against the fiber (`radius`; [`super::check_curve`], whose point it reports).
    pub fn validate(&self, length: f64, radius: f64) -> Result<(), SettingError> {
        match self {
            Initial::RandomStraight => Ok(()),
            Initial::Mode { mode, amplitude } => {
                if *mode == 0 {
                    let message = "modes are numbered from 1, got 0".to_string();
                    return Err(SettingError::new(Setting::InitialMode, mode, message));
                }
                let field = Setting::InitialAmplitude;
                if !amplitude.is_finite() {
                    let message = format!("must be a finite number, got {amplitude}");
                    return Err(SettingError::new(field, amplitude, message));
                }
                // y = (a/2) φ(s) with |φ'| largest at the ends: the slope must stay below 1
                // for x' = √(1 − y'²) to exist.
                let slope = free_free_mode(free_free_wavenumber(*mode), length, 0.0).1;
                if (amplitude / 2.0).abs() * slope.abs() >= 1.0 {
                    let message = format!(
                        "{amplitude} is too large for mode {mode}: slope exceeds 1; use |amplitude| < {:.3e}",
                        2.0 / slope.abs()
                    );
                    return Err(SettingError::new(field, amplitude, message));
                }
                Ok(())
            }
            Initial::Curve(curve) => super::check_curve(curve, length, radius).map_err(|e| {
                let message = format!("point {}: {}", e.point, e.message);
                SettingError::new(Setting::InitialCurve, e.point, message)
            }),
        }
    }
}

impl SceneSpec {
    /// Every rule of the engine on the settings, checked before any computing (the runner
    /// calls this at plan time, so nothing is refused only after hours of work): those of
    /// [`SceneSpec::validate_runnable`] and the contact resolution.
    pub fn validate(&self) -> Result<(), SettingError> {
        self.validate_runnable()?;
        self.validate_resolution()
    }

    /// The rules without which the integrator cannot run, or is known to be unstable:
    /// physics, numerics, the initial state and the BDF3 window. [`super::Simulation::new`]
    /// checks these.
    pub fn validate_runnable(&self) -> Result<(), SettingError> {
        let (p, num) = (&self.physics, &self.numerics);
        p.validate()?;
        num.validate()?;
        if p.stokes > 0.0 && num.bdf_order == 3 && num.dt < p.stokes / 6.0 {
            return Err(SettingError::new(
                Setting::Dt,
                num.dt,
                format!(
                    "{} is inside BDF3's unstable window at St = {}, dt < St/6 = {:.3e} (its stability region misses the weakly damped bending oscillations): use dt ≥ {:.3e} or bdf_order 2",
                    num.dt, p.stokes, p.stokes / 6.0, p.stokes / 6.0
                ),
            ));
        }
        self.initial.validate(p.length, p.radius)
    }

    /// With contact on, the grid must resolve the contact range: a spacing above 2 r0 lets
    /// strands pass between grid points unseen. Not checked by [`super::Simulation::new`]
    /// (short tests and examples run coarse grids, whose crossings the strand-passage check
    /// still reports).
    pub fn validate_resolution(&self) -> Result<(), SettingError> {
        let (p, num) = (&self.physics, &self.numerics);
        if p.contact_force.is_none() {
            return Ok(());
        }
        let (n, c, range) = (num.points, num.grid_clustering, 2.0 * p.radius);
        // Bounded before any grid of the needed size is built: a radius of 1e-9 would ask
        // for billions of points (issue 26).
        let estimate = p.length * (1.0 + c) / range;
        // NaN (from an overflowing product) is refused too.
        if estimate.is_nan() || estimate > MAX_POINTS as f64 {
            return Err(SettingError::new(
                Setting::Radius,
                p.radius,
                format!(
                    "{:e} needs about {estimate:.1e} grid points for contact to see every crossing (spacing ≤ 2·radius; limit {MAX_POINTS}): use radius ≥ {:.1e} or turn contact_force off",
                    p.radius,
                    p.length * (1.0 + c) / (2.0 * MAX_POINTS as f64)
                ),
            ));
        }
        let widest = widest_spacing(p.length, n, c);
        if widest > range {
            let needed = points_for_spacing(p.length, range, c);
            return Err(SettingError::new(
                Setting::Points,
                n,
                format!("{n} points leave a grid spacing of {widest:.4} > 2·radius = {range:.4}, so contact could miss crossings: use at least {needed} points (or turn contact_force off)"),
            ));
        }
        Ok(())
    }
}

/// Samples per turnover time, an argument of [`super::Simulation::new`].
pub fn validate_samples_per_time(samples_per_time: f64) -> Result<(), SettingError> {
    positive(Setting::SamplesPerTime, samples_per_time)
}
