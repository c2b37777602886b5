//! One realization's integrator: its state, construction, restore and accessors. The step
//! itself is in [`super::step`] (the order of its stages), the models' terms in
//! [`super::model`], the sampled run and its recovery in [`super::recovery`].

use super::checks::Checks;
use super::contact::ContactModel;
use super::fd::Derivatives;
use super::fields::Fields;
use super::grid::grid_points;
use super::implicit::ImplicitSolve;
use super::initial::initial_positions;
use super::model::{self, FiberModel};
use super::projection::ConstraintProjection;
use super::stepper::{Extrapolation, History};
use super::tension::TensionSolve;
use super::validate::validate_samples_per_time;
use super::*;
use crate::flow::Flow;

pub use super::timers::StageTimers;

/// Full integrator state: restoring it continues bit-identically.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Checkpoint {
    /// Steps taken at the current dt.
    pub step: u64,
    /// Index of the next sample to emit.
    pub next_sample: usize,
    /// Positions, newest first (up to bdf_order levels).
    pub x: History<[f64; 3]>,
    /// Velocities, newest first.
    pub v: History<[f64; 3]>,
    /// Explicit terms, newest first.
    pub explicit: History<[f64; 3]>,
    /// Tension, newest first.
    pub tension: History<f64>,
    /// Worst diagnostics so far.
    pub worst: Diagnostics,
    /// Grid points N (checked against the scene on restore).
    pub points: usize,
    /// The step in use: the scene's dt / 2^refinement.
    pub dt: f64,
    /// How many times dt is halved now (recovery after a failed step).
    #[cfg_attr(feature = "serde", serde(default))]
    pub refinement: u32,
    /// Samples left at this refinement before dt is doubled again.
    #[cfg_attr(feature = "serde", serde(default))]
    pub refined_samples_left: u32,
    /// Every recovery so far.
    #[cfg_attr(feature = "serde", serde(default))]
    pub recoveries: Vec<Recovery>,
}

/// One realization's integrator: the fiber state, its flow and its step history.
/// Single-threaded and deterministic for a given scene and seed.
pub struct Simulation {
    pub(super) physics: Physics,
    pub(super) numerics: Numerics,
    pub(super) model: Box<dyn FiberModel>,
    pub(super) flow: Box<dyn Flow>,
    pub(super) s: Vec<f64>,
    pub(super) ops: Derivatives,
    /// The step in use and the scene's (unrefined) step and steps per sample.
    pub(super) dt: f64,
    pub(super) base_dt: f64,
    pub(super) steps_per_sample: u64,
    pub(super) base_steps_per_sample: u64,
    pub(super) penalty_rate: f64,
    pub(super) contact: Option<ContactModel>,
    /// The stages' own state and buffers, in the order of a step.
    pub(super) fields: Fields,
    pub(super) tension: TensionSolve,
    pub(super) extrapolation: Extrapolation,
    pub(super) implicit: ImplicitSolve,
    /// The constraint correction's buffers, when `Numerics::constraint_corrections` > 0.
    pub(super) projection: Option<ConstraintProjection>,
    pub(super) checks: Checks,
    /// X^n, kept for the strand-passage check against X^{n+1}.
    pub(super) prev_x: Vec<[f64; 3]>,
    pub(super) state: Checkpoint,
    pub(super) timers: StageTimers,
}

fn invalid(field: &str, message: String) -> FiberError {
    FiberError::InvalidSetting {
        field: field.into(),
        message,
    }
}

impl Simulation {
    /// New realization from `spec` and `seed`, sampled `samples_per_time` times per turnover time.
    pub fn new(spec: &SceneSpec, seed: u64, samples_per_time: f64) -> Result<Self, FiberError> {
        let mut sim = Self::empty(spec, samples_per_time)?;
        let (s, length) = (&sim.s, spec.physics.length);
        let x0 = initial_positions(&spec.initial, s, length, seed);
        let n = x0.len();
        sim.state.x.push(x0, spec.numerics.bdf_order);
        sim.state.v.push(vec![[0.0; 3]; n], spec.numerics.bdf_order);
        sim.state.worst = sim.diagnostics();
        Ok(sim)
    }

    /// Restores a realization from a checkpoint taken with the same `spec`.
    pub fn restore(
        spec: &SceneSpec,
        cp: &Checkpoint,
        samples_per_time: f64,
    ) -> Result<Self, FiberError> {
        let mut sim = Self::empty(spec, samples_per_time)?;
        let refined_dt = sim.base_dt / f64::powi(2.0, cp.refinement as i32);
        if cp.points != spec.numerics.points || cp.dt != refined_dt {
            return Err(FiberError::CheckpointMismatch(format!(
                "checkpoint has N = {}, dt = {}; scene has N = {}, dt = {}",
                cp.points, cp.dt, spec.numerics.points, refined_dt
            )));
        }
        if cp.refinement > spec.numerics.recovery_levels {
            return Err(FiberError::CheckpointMismatch(format!(
                "checkpoint is refined {} times; the scene allows recovery_levels = {}",
                cp.refinement, spec.numerics.recovery_levels
            )));
        }
        let ok = |len: usize| len == spec.numerics.points;
        if cp.x.levels.is_empty()
            || !cp
                .x
                .levels
                .iter()
                .chain(&cp.v.levels)
                .chain(&cp.explicit.levels)
                .all(|l| ok(l.len()))
            || !cp.tension.levels.iter().all(|l| ok(l.len()))
        {
            return Err(FiberError::CheckpointMismatch(
                "history levels have the wrong length".into(),
            ));
        }
        sim.state = cp.clone();
        sim.apply_refinement();
        Ok(sim)
    }

    fn empty(spec: &SceneSpec, samples_per_time: f64) -> Result<Self, FiberError> {
        let p = spec.physics.clone();
        let num = spec.numerics.clone();
        let (contact_guess, contact_tolerance) = (num.contact_guess, num.contact_tolerance);
        // Every rule lives in `validate.rs`; the resolution rule is the runner's to enforce.
        spec.validate_runnable()?;
        validate_samples_per_time(samples_per_time)?;
        let flow = spec
            .flow
            .build()
            .map_err(|e| invalid("flow", e.to_string()))?;
        let n = num.points;
        let s = grid_points(p.length, n, num.grid_clustering);
        let ops = Derivatives::new(&s, num.fd_order);
        let interval = 1.0 / samples_per_time;
        let steps_per_sample = (interval / num.dt * (1.0 - 1e-12)).ceil().max(1.0) as u64;
        let dt = interval / steps_per_sample as f64;
        let initial_is_curve = matches!(spec.initial, Initial::Curve(_));
        let checks = Checks::new(&s, p.length, &num, initial_is_curve);
        let contact = p.contact_force.map(|f0| {
            ContactModel::new(f0, p.radius, num.contact_spreading, &s, &checks.quad)
                .normalised_to(p.contact_normalised_to)
        });
        let projection = (num.constraint_corrections > 0).then(|| ConstraintProjection::new(n));
        Ok(Self {
            penalty_rate: p.penalty.min(0.5 / dt),
            base_dt: dt,
            base_steps_per_sample: steps_per_sample,
            model: model::for_physics(&p),
            physics: p,
            numerics: num,
            flow,
            dt,
            steps_per_sample,
            contact,
            fields: Fields::new(n),
            tension: TensionSolve::new(&ops, n),
            extrapolation: Extrapolation::new(n),
            implicit: ImplicitSolve::new(&ops, n)
                .with_contact_solver(contact_guess, contact_tolerance),
            projection,
            checks,
            prev_x: vec![[0.0; 3]; n],
            state: Checkpoint {
                step: 0,
                next_sample: 0,
                x: History::new(),
                v: History::new(),
                explicit: History::new(),
                tension: History::new(),
                worst: Diagnostics::default(),
                points: n,
                dt,
                refinement: 0,
                refined_samples_left: 0,
                recoveries: Vec::new(),
            },
            timers: StageTimers::default(),
            ops,
            s,
        })
    }

    /// Simulated time (turnover times).
    pub fn time(&self) -> f64 {
        self.state.step as f64 * self.dt
    }
    /// The effective time step.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// The length-penalty rate actually used (K capped at 1/(2 dt)).
    pub fn penalty_rate(&self) -> f64 {
        self.penalty_rate
    }
    /// Grid-point positions now (unwrapped, not folded into the periodic cell).
    pub fn positions(&self) -> &[[f64; 3]] {
        self.state.x.newest()
    }
    /// Grid-point velocities now.
    pub fn velocities(&self) -> &[[f64; 3]] {
        self.state.v.newest()
    }
    /// Arc-length coordinate of each grid point (the non-uniform grid).
    pub fn arclength(&self) -> &[f64] {
        &self.s
    }
    /// Wall time spent per stage so far.
    pub fn timers(&self) -> &StageTimers {
        &self.timers
    }
    /// Adds time spent outside the integrator on this realization's samples (knot analysis).
    pub fn add_knot_time(&mut self, seconds: f64) {
        self.timers.knots += seconds;
    }
    /// Implicit-contact corrections solved and their GMRES iterations in all.
    pub fn contact_solve_stats(&self) -> (u64, u64) {
        let c = &self.implicit.coupling;
        (c.solves, c.total_iterations)
    }
    /// Implicit-contact corrections solved and their pairs in all.
    pub fn contact_pair_stats(&self) -> (u64, u64) {
        let c = &self.implicit.coupling;
        (c.solves, c.total_pairs)
    }

    /// Contact neighbour-list statistics: (rebuilds so far, current candidate pairs); zeros
    /// when contact is off.
    pub fn contact_list_stats(&self) -> (u64, usize) {
        self.contact
            .as_ref()
            .map_or((0, 0), |c| (c.rebuilds, c.candidates()))
    }

    /// Worst diagnostics since the start (max errors, min distance, max contacts).
    pub fn worst_diagnostics(&self) -> &Diagnostics {
        &self.state.worst
    }

    /// Diagnostics of the current state.
    pub fn diagnostics(&self) -> Diagnostics {
        let x = self.state.x.newest();
        let contact = self.contact.as_ref();
        self.checks
            .diagnostics(&self.ops, x, contact, self.state.step)
    }

    /// Every recovery so far (returns to an earlier sample with a smaller step).
    pub fn recoveries(&self) -> &[Recovery] {
        &self.state.recoveries
    }

    /// The full state, from which [`Simulation::restore`] continues bit-identically.
    pub fn checkpoint(&self) -> Checkpoint {
        self.state.clone()
    }
}
