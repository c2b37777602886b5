//! The integrator of one realization.
//!
//! Order of operations in one step from level n to n+1 (fixed; determinism depends on it):
//! 1. derivatives X_s … X_ssss of X^n and V_s of V^n (FD on the non-uniform grid);
//! 2. flow u(X^n) and ∇u(X^n) (skipped for a quiescent fluid);
//! 3. contact forces F_c(X^n) from the cell list (skipped when contact is off);
//! 4. tension T^n from its boundary-value problem (banded solve);
//! 5. explicit terms E^n (model-dependent); push E^n and T^n into their histories;
//! 6. extrapolate E*, T* (b_j) and the BDF sums Σ a_j X, Σ a_j V;
//! 7. assemble the implicit operator c0 I + Γ D4 − L_{T*} with free-end rows, factor, solve
//!    for X^{n+1} (three right-hand sides, one matrix); V^{n+1} from the BDF formula;
//! 8. checks: finite values, length error, strand passage (contact on only).
//!
//! Inertial model (St > 0), with V = X_t and D = I − ½ X_s X_sᵀ:
//!   St V_t + V + Γ X_ssss − (T X_s)_s = u − ½ X_s X_s·(u − V) + F_c,
//! the left side implicit (isotropic, so one scalar banded matrix serves x, y and z), the right
//! side explicit. Tension (T = 0 at the ends), from ∂_s(eq)·X_s and the twice-differentiated
//! constraint, with the length penalty entering as a target for ë, e = ½(|X_s|² − 1):
//!   T_ss − |X_ss|² T = St(ë* − |V_s|²) − Γ(3|X_sss|² + 4 X_ss·X_ssss) − ½ X_s·(u_s − V_s)
//!                      + ½ X_ss·(u − V) − X_s·∂_s F_c,    ë* = −2κ ė − κ² e,  ė = X_s·V_s
//! (the ½ X_s·V_s = ½ ė term vanishes for the exact constraint; keeping it makes the discrete
//! constraint follow ë* instead of an extra drag-damped version of it).
//!
//! Stability, measured: BDF3 is only A(α)-stable, and with St > 0 the weakly damped bending
//! oscillations (eigenvalues −1/2St ± i√(Γk⁴/St)) fall inside its instability lobe (Re z ≥
//! −0.083) when dt < St/6; such settings are rejected with an error. BDF1/2 are A-stable.
//! Overdamped model (St = 0): X_t = u + (I + X_s X_sᵀ)[(T X_s)_s − Γ X_ssss + F_c], with
//! −Γ X_ssss and 2 T_s X_s + T X_ss implicit and the tangential bending part
//! X_s·X_ssss = −3 X_ss·X_sss explicit; tension (Tornberg & Shelley 2004, eq. 24):
//!   2T_ss − |X_ss|² T = K|X_s|(1 − |X_s|) − X_s·u_s − Γ(6|X_sss|² + 7 X_ss·X_ssss)
//!                       − 2 X_s·∂_s F_c − X_ss·F_c.
//! In both, κ (the penalty K capped at 1/(2 dt)) stands for K: the penalty acts through
//! explicitly extrapolated tension, and a relaxation faster than the step cannot be followed.
//! Measured on L7, λ = 4, Γ = 1e-3 with contact, BDF2, dt = 2e-3: a cap of 1/dt diverges in
//! 20 steps, 1/(4 dt) lets the length error reach 1e-3 in dense contact, 1/(2 dt) keeps it
//! below 1e-5. The rate used is reported in the summary as `penalty_rate`.

use super::banded::BandedLu;
use super::contact::{find_crossing, ContactModel};
use super::fd::Derivatives;
use super::grid::grid_points;
use super::implicit_contact::{ContactCoupling, ForceResponse};
use super::initial::initial_positions;
use super::stepper::{coefficients, combine, combine3, History};
use super::*;
use crate::flow::Flow;
use std::time::Instant;

/// Wall time spent per term of a step (seconds, accumulated). Reading the clock costs about
/// 20 ns, ten times a step: below 1e-3 of a step at N = 256, and it never touches the numbers.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StageTimers {
    /// Finite-difference derivatives X_s … X_ssss and V_s.
    pub derivatives: f64,
    /// Flow velocity and gradient at the grid points.
    pub flow: f64,
    /// Contact neighbour search: the Verlet displacement check and cell-list rebuilds.
    pub contact_search: f64,
    /// Contact pair forces, their spreading and derivative, and the implicit-contact
    /// linearisation on the right-hand side.
    pub contact_forces: f64,
    /// The implicit-contact Woodbury correction (GMRES on the pairs' capacitance system).
    pub contact_implicit: f64,
    /// Tension boundary-value problem: assembly, factorisation, solve.
    pub tension: f64,
    /// Explicit terms, BDF sums, and the bending operator's assembly, factorisation and solve.
    pub bending: f64,
    /// Finite values and the length and stretch errors.
    pub checks: f64,
    /// Strand-passage test between the old and the new state (contact on only).
    pub crossings: f64,
    /// Knot analysis of the samples, for callers that analyse them (`runner bench --knots`).
    pub knots: f64,
}

impl StageTimers {
    /// Sum of all terms.
    pub fn total(&self) -> f64 {
        self.terms().iter().map(|(_, v)| v).sum()
    }

    /// (name, seconds) of every term, in the order of a step.
    pub fn terms(&self) -> [(&'static str, f64); 10] {
        [
            ("flow", self.flow),
            ("derivatives", self.derivatives),
            ("contact search", self.contact_search),
            ("contact forces", self.contact_forces),
            ("implicit contact (Woodbury)", self.contact_implicit),
            ("tension solve", self.tension),
            ("bending + implicit solve", self.bending),
            ("checks (length, finite)", self.checks),
            ("crossing checks", self.crossings),
            ("knot analysis", self.knots),
        ]
    }
}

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

struct Scratch {
    xs: Vec<[f64; 3]>,
    xss: Vec<[f64; 3]>,
    xsss: Vec<[f64; 3]>,
    xssss: Vec<[f64; 3]>,
    vs: Vec<[f64; 3]>,
    u: Vec<[f64; 3]>,
    us: Vec<[f64; 3]>,
    fc: Vec<[f64; 3]>,
    fcs: Vec<[f64; 3]>,
    e: Vec<[f64; 3]>,
    rhs: Vec<[f64; 3]>,
    sum_x: Vec<[f64; 3]>,
    sum_v: Vec<[f64; 3]>,
    t: Vec<[f64; 1]>,
    t_star: Vec<f64>,
    t_s: Vec<f64>,
    prev_x: Vec<[f64; 3]>,
    /// Contact force with the model's mobility (F_c, or (I + X_s X_sᵀ) F_c when overdamped).
    fc_mobile: Vec<[f64; 3]>,
    coupling: ContactCoupling,
}

impl Scratch {
    fn new(n: usize) -> Self {
        let z3 = vec![[0.0; 3]; n];
        Self {
            xs: z3.clone(),
            xss: z3.clone(),
            xsss: z3.clone(),
            xssss: z3.clone(),
            vs: z3.clone(),
            u: z3.clone(),
            us: z3.clone(),
            fc: z3.clone(),
            fcs: z3.clone(),
            e: z3.clone(),
            rhs: z3.clone(),
            sum_x: z3.clone(),
            sum_v: z3.clone(),
            t: vec![[0.0]; n],
            t_star: vec![0.0; n],
            t_s: vec![0.0; n],
            fc_mobile: z3.clone(),
            prev_x: z3,
            coupling: ContactCoupling::default(),
        }
    }
}

/// One realization's integrator: the fiber state, its flow and its step history. Single-threaded and deterministic for a given scene and seed.
pub struct Simulation {
    physics: Physics,
    numerics: Numerics,
    flow: Box<dyn Flow>,
    s: Vec<f64>,
    /// Trapezoid quadrature weights on the grid.
    quad: Vec<f64>,
    ops: Derivatives,
    /// The step in use and the scene's (unrefined) step and steps per sample.
    dt: f64,
    base_dt: f64,
    steps_per_sample: u64,
    base_steps_per_sample: u64,
    penalty_rate: f64,
    contact: Option<ContactModel>,
    implicit_lu: BandedLu,
    tension_lu: BandedLu,
    state: Checkpoint,
    scratch: Scratch,
    timers: StageTimers,
    initial_is_curve: bool,
}

/// `[f(0), f(1), f(2)]`, always inlined (`[0, 1, 2].map` was not, in the step's hot loops).
#[inline(always)]
fn map3(f: impl Fn(usize) -> f64) -> [f64; 3] {
    [f(0), f(1), f(2)]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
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
        let x0 = initial_positions(
            &spec.initial,
            &sim.s,
            spec.physics.length,
            spec.physics.radius,
            seed,
        )?;
        let n = x0.len();
        sim.state.x.push(x0, spec.numerics.bdf_order);
        sim.state.v.push(vec![[0.0; 3]; n], spec.numerics.bdf_order);
        sim.state.worst = sim.diagnostics_now();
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
        let positive = |f: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(invalid(f, format!("must be > 0, got {v}")))
            }
        };
        positive("rigidity", p.rigidity)?;
        positive("length", p.length)?;
        positive("radius", p.radius)?;
        positive("dt", num.dt)?;
        positive("samples_per_time", samples_per_time)?;
        if !(p.stokes.is_finite() && p.stokes >= 0.0) {
            return Err(invalid("stokes", format!("must be ≥ 0, got {}", p.stokes)));
        }
        if !(p.penalty.is_finite() && p.penalty >= 0.0) {
            return Err(invalid(
                "penalty",
                format!("must be ≥ 0, got {}", p.penalty),
            ));
        }
        if ![2, 4, 6].contains(&num.fd_order) {
            return Err(invalid(
                "fd_order",
                format!("must be 2, 4 or 6, got {}", num.fd_order),
            ));
        }
        if !(1..=3).contains(&num.bdf_order) {
            return Err(invalid(
                "bdf_order",
                format!("must be 1, 2 or 3, got {}", num.bdf_order),
            ));
        }
        if num.points < num.fd_order + 6 {
            return Err(invalid(
                "points",
                format!("{} is too few for fd_order {}", num.points, num.fd_order),
            ));
        }
        spec.validate()?;
        let flow = spec
            .flow
            .build()
            .map_err(|e| invalid("flow", e.to_string()))?;
        let n = num.points;
        let s = grid_points(p.length, n, num.grid_clustering);
        let mut quad = vec![0.0; n];
        for i in 0..n - 1 {
            let h = s[i + 1] - s[i];
            quad[i] += 0.5 * h;
            quad[i + 1] += 0.5 * h;
        }
        let ops = Derivatives::new(&s, num.fd_order);
        // Exact band half-widths of the two operators, from the stencil rows they use.
        let bands = |rows: &[(usize, &super::fd::Stencil, usize)]| {
            rows.iter().fold((0, 0), |(kl, ku), &(row, op, at)| {
                let (lo, _) = op.row(at);
                (
                    kl.max(row.saturating_sub(lo)),
                    ku.max((lo + op.width - 1).saturating_sub(row)),
                )
            })
        };
        let [o1, o2, o3, o4] = &ops.d;
        let mut implicit_rows = vec![
            (0, o2, 0),
            (1, o3, 0),
            (n - 2, o3, n - 1),
            (n - 1, o2, n - 1),
        ];
        let mut tension_rows = Vec::new();
        for i in 1..n - 1 {
            if (2..n - 2).contains(&i) {
                implicit_rows.extend([(i, o4, i), (i, o2, i), (i, o1, i)]);
            }
            tension_rows.push((i, o2, i));
        }
        let (ikl, iku) = bands(&implicit_rows);
        let (tkl, tku) = bands(&tension_rows);
        // Each row's last column, so that the factorisation skips the band's structural zeros.
        let extents = |rows: &[(usize, &super::fd::Stencil, usize)]| {
            let mut last: Vec<usize> = (0..n).collect();
            for &(row, op, at) in rows {
                let (lo, _) = op.row(at);
                last[row] = last[row].max(lo + op.width - 1);
            }
            last
        };
        let mut implicit_lu = BandedLu::new(n, ikl, iku);
        implicit_lu.set_row_extents(&extents(&implicit_rows));
        let mut tension_lu = BandedLu::new(n, tkl, tku);
        tension_lu.set_row_extents(&extents(&tension_rows));
        let interval = 1.0 / samples_per_time;
        let steps_per_sample = (interval / num.dt * (1.0 - 1e-12)).ceil().max(1.0) as u64;
        let dt = interval / steps_per_sample as f64;
        let contact = p
            .contact_force
            .map(|f0| ContactModel::new(f0, p.radius, num.contact_spreading, &s, &quad));
        Ok(Self {
            penalty_rate: p.penalty.min(0.5 / dt),
            base_dt: dt,
            base_steps_per_sample: steps_per_sample,
            physics: p,
            numerics: num,
            flow,
            quad,
            dt,
            steps_per_sample,
            contact,
            implicit_lu,
            tension_lu,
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
            scratch: Scratch::new(n),
            timers: StageTimers::default(),
            initial_is_curve: matches!(spec.initial, Initial::Curve(_)),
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
        let c = &self.scratch.coupling;
        (c.solves, c.total_iterations)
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
        self.diagnostics_now()
    }

    fn diagnostics_now(&self) -> Diagnostics {
        let x = self.state.x.newest();
        let mut xs = vec![[0.0; 3]; x.len()];
        self.ops.d[0].apply3(x, &mut xs);
        let (length_error, max_stretch_error) = self.length_errors(&xs);
        let (min_distance, active_contacts) = match &self.contact {
            Some(c) => (c.min_distance.min(c.range), c.pairs.len()),
            None => (f64::MAX, 0),
        };
        Diagnostics {
            length_error,
            max_stretch_error,
            min_distance,
            active_contacts,
            steps: self.state.step,
        }
    }

    fn length_errors(&self, xs: &[[f64; 3]]) -> (f64, f64) {
        let mut len = 0.0;
        let mut worst: f64 = 0.0;
        for (w, d) in self.quad.iter().zip(xs) {
            let m = dot(*d, *d).sqrt();
            len += w * m;
            worst = worst.max((m - 1.0).abs());
        }
        (
            (len - self.physics.length).abs() / self.physics.length,
            worst,
        )
    }

    /// Every recovery so far (returns to an earlier sample with a smaller step).
    pub fn recoveries(&self) -> &[Recovery] {
        &self.state.recoveries
    }

    /// Sets dt, the steps per sample and the penalty rate from `state.refinement`.
    fn apply_refinement(&mut self) {
        let factor = 1u64 << self.state.refinement;
        self.dt = self.base_dt / factor as f64;
        self.steps_per_sample = self.base_steps_per_sample * factor;
        self.penalty_rate = self.physics.penalty.min(0.5 / self.dt);
        self.state.dt = self.dt;
    }

    /// Changes the refinement level by ±1 at the current step, keeping the time exact (dt is
    /// halved or doubled exactly). The BDF restarts at first order from the newest X and V,
    /// since the history levels are spaced by the old step.
    fn change_refinement(&mut self, finer: bool) {
        if finer {
            self.state.refinement += 1;
            self.state.step *= 2;
        } else {
            debug_assert!(
                self.state.step.is_multiple_of(2),
                "coarsening off a sample boundary"
            );
            self.state.refinement -= 1;
            self.state.step /= 2;
        }
        for h in [&mut self.state.x, &mut self.state.v] {
            h.levels.truncate(1);
        }
        self.state.explicit.levels.clear();
        self.state.tension.levels.clear();
        self.state.refined_samples_left = self.numerics.recovery_samples;
        self.apply_refinement();
    }

    /// Integrates until time `until`, calling `on_sample` at every sample time reached (sample 0
    /// is t = 0). `on_sample` returns `false` to stop early.
    ///
    /// A failed step (instability or strand passage) sends the run back to the last sample (or
    /// to where this call began) with dt halved, up to `recovery_levels` halvings; after
    /// `recovery_samples` good samples dt is doubled again, one level at a time. Each return is
    /// recorded in [`Simulation::recoveries`]. The samples already handed out are never
    /// repeated, and everything depends only on the state, so runs stay deterministic.
    pub fn run_sampled(
        &mut self,
        until: f64,
        on_sample: &mut dyn FnMut(&Sample) -> bool,
    ) -> Result<(), FiberError> {
        let mut rollback = self.state.clone();
        loop {
            if self.state.step == self.state.next_sample as u64 * self.steps_per_sample {
                if self.state.refinement > 0 {
                    if self.state.refined_samples_left == 0 {
                        self.change_refinement(false);
                    } else {
                        self.state.refined_samples_left -= 1;
                    }
                }
                let diagnostics = self.diagnostics_now();
                let sample = Sample {
                    index: self.state.next_sample,
                    time: self.time(),
                    positions: self.state.x.newest(),
                    arclength: &self.s,
                    diagnostics,
                };
                self.state.next_sample += 1;
                if !on_sample(&sample) {
                    return Ok(());
                }
                rollback.clone_from(&self.state);
            }
            // After the sample: returning to the coarse step there changes dt.
            let last_step = (until / self.dt).round() as u64;
            if self.state.step >= last_step {
                return Ok(());
            }
            match self.step() {
                Ok(()) => {}
                Err(e @ (FiberError::Unstable { .. } | FiberError::SelfCrossing { .. }))
                    if rollback.refinement < self.numerics.recovery_levels =>
                {
                    let failed_at = self.time();
                    self.state.clone_from(&rollback);
                    self.apply_refinement();
                    self.change_refinement(true);
                    let record = Recovery {
                        failed_at,
                        restarted_at: self.time(),
                        dt: self.dt,
                        cause: e.to_string(),
                    };
                    self.state.recoveries.push(record);
                    rollback.clone_from(&self.state);
                }
                Err(e) => return Err(e),
            }
        }
    }

    /// Advances one step.
    pub fn step(&mut self) -> Result<(), FiberError> {
        let order = self.numerics.bdf_order;
        if order >= 3 && self.state.x.levels.len() < order {
            self.start_step()
        } else {
            self.advance(order)
        }
    }

    /// One step of a BDF of order ≥ 3 whose history is still short (at t = 0, and after every
    /// change of dt). Its own ramp, one BDF1 step then one BDF2 step, leaves an error O(dt²)
    /// that would cap the global order at 2. So the step is taken as m = ⌈dt^(−1/2)⌉ BDF2
    /// substeps, whose ramp error O((dt/m)²) = O(dt³) keeps the global order at 3 for about 2m
    /// steps' work per start. BDF2 substeps, because BDF3 at dt/m could fall in its unstable
    /// window (dt < St/6). The penalty rate stays that of dt: substeps solve the same model.
    fn start_step(&mut self) -> Result<(), FiberError> {
        let (dt, step, order) = (self.dt, self.state.step, self.numerics.bdf_order);
        let substeps = (1.0 / dt).sqrt().ceil().max(2.0) as u64;
        let mut history = (
            self.state.x.clone(),
            self.state.v.clone(),
            std::mem::take(&mut self.state.explicit),
            std::mem::take(&mut self.state.tension),
        );
        for h in [&mut self.state.x, &mut self.state.v] {
            h.levels.truncate(1);
        }
        self.dt = dt / substeps as f64;
        // time() = step · dt stays the same instant.
        self.state.step = step * substeps;
        let mut at_start = None;
        let mut result = Ok(());
        for j in 0..substeps {
            result = self.advance(2);
            if result.is_err() {
                break;
            }
            if j == 0 {
                // The explicit terms and tension of the start level, for the coarse history.
                at_start = Some((
                    self.state.explicit.newest().to_vec(),
                    self.state.tension.newest().to_vec(),
                ));
            }
        }
        self.dt = dt;
        self.state.step = step + 1;
        self.state.worst.steps = self.state.step;
        let (mut x, mut v, mut explicit, mut tension) = {
            history.0.push_from(self.state.x.newest(), order);
            history.1.push_from(self.state.v.newest(), order);
            history
        };
        if let Some((e, t)) = at_start.filter(|_| result.is_ok()) {
            explicit.push(e, order);
            tension.push(t, order);
        }
        std::mem::swap(&mut self.state.x, &mut x);
        std::mem::swap(&mut self.state.v, &mut v);
        std::mem::swap(&mut self.state.explicit, &mut explicit);
        std::mem::swap(&mut self.state.tension, &mut tension);
        result
    }

    /// One step of the BDF of order `max_order` (lower while the history is shorter).
    fn advance(&mut self, max_order: usize) -> Result<(), FiberError> {
        let n = self.numerics.points;
        let order = max_order.min(self.state.x.levels.len());
        let (a0, a, b) = coefficients(order);
        let st = self.physics.stokes;
        let gamma = self.physics.rigidity;
        let dt = self.dt;
        let time = self.time();
        let inertial = st > 0.0;

        // 1. Derivatives.
        let clock = Instant::now();
        let sc = &mut self.scratch;
        {
            let x = self.state.x.newest();
            let [d1, d2, d3, d4] = &self.ops.d;
            d1.apply3(x, &mut sc.xs);
            d2.apply3(x, &mut sc.xss);
            d3.apply3(x, &mut sc.xsss);
            d4.apply3(x, &mut sc.xssss);
            if inertial {
                d1.apply3(self.state.v.newest(), &mut sc.vs);
            }
        }
        let mut lap = clock.elapsed().as_secs_f64();
        self.timers.derivatives += lap;

        // 2. Flow.
        let clock = Instant::now();
        if self.flow.is_quiescent() {
            sc.u.iter_mut().for_each(|v| *v = [0.0; 3]);
            sc.us.iter_mut().for_each(|v| *v = [0.0; 3]);
        } else {
            let x = self.state.x.newest();
            for i in 0..n {
                let (u, g) = self.flow.velocity_and_gradient(x[i], time);
                sc.u[i] = u;
                let t = sc.xs[i];
                sc.us[i] = map3(|r| g[r][0] * t[0] + g[r][1] * t[1] + g[r][2] * t[2]);
            }
        }
        lap = clock.elapsed().as_secs_f64();
        self.timers.flow += lap;

        // 3. Contact.
        // Only steps with a pair in range carry contact terms (F_c is then non-zero).
        let mut contact_on = false;
        if let Some(c) = &mut self.contact {
            let clock = Instant::now();
            c.update_candidates(self.state.x.newest(), &self.s);
            let mid = Instant::now();
            self.timers.contact_search += (mid - clock).as_secs_f64();
            contact_on = c.forces(self.state.x.newest(), &mut sc.fc);
            if contact_on {
                self.ops.d[0].apply3(&sc.fc, &mut sc.fcs);
            }
            self.timers.contact_forces += mid.elapsed().as_secs_f64();
        }

        // 4. Tension.
        let clock = Instant::now();
        let kappa = self.penalty_rate;
        self.tension_lu.clear();
        let d1 = &self.ops.d[0];
        let d2 = &self.ops.d[1];
        let tension_scale = if inertial { 1.0 } else { 2.0 };
        for i in 1..n - 1 {
            let (lo, w) = d2.row(i);
            self.tension_lu.add_row(i, lo, w, tension_scale);
            let (xs, xss, xsss, xssss) = (sc.xs[i], sc.xss[i], sc.xsss[i], sc.xssss[i]);
            self.tension_lu.add(i, i, -dot(xss, xss));
            let bend = |c3: f64, c4: f64| gamma * (c3 * dot(xsss, xsss) + c4 * dot(xss, xssss));
            let stretch = dot(xs, xs).sqrt();
            let (fc, fcs) = if contact_on {
                (sc.fc[i], sc.fcs[i])
            } else {
                ([0.0; 3], [0.0; 3])
            };
            sc.t[i][0] = if inertial {
                let v = self.state.v.newest()[i];
                let vs = sc.vs[i];
                let e = 0.5 * (dot(xs, xs) - 1.0);
                let edot = dot(xs, vs);
                let eddot = -2.0 * kappa * edot - kappa * kappa * e;
                let w = map3(|k| sc.u[i][k] - v[k]);
                st * (eddot - dot(vs, vs)) - bend(3.0, 4.0) - 0.5 * (dot(xs, sc.us[i]) - edot)
                    + 0.5 * dot(xss, w)
                    - dot(xs, fcs)
            } else {
                kappa * stretch * (1.0 - stretch)
                    - dot(xs, sc.us[i])
                    - bend(6.0, 7.0)
                    - 2.0 * dot(xs, fcs)
                    - dot(xss, fc)
            };
        }
        for i in [0, n - 1] {
            self.tension_lu.add(i, i, 1.0);
            sc.t[i][0] = 0.0;
        }
        self.tension_lu.factor().map_err(|e| FiberError::Unstable {
            time,
            cause: format!("tension operator singular at row {}", e.row),
            diagnostics: self.state.worst.clone(),
        })?;
        self.tension_lu.solve(&mut sc.t);
        for (o, t) in sc.t_s.iter_mut().zip(&sc.t) {
            *o = t[0]; // t_s is free until step 6: reuse it to hand T^n to the history
        }
        self.timers.tension += clock.elapsed().as_secs_f64();

        // 5. Explicit terms.
        let clock = Instant::now();
        // Explicit contact is extrapolated with the other explicit terms; implicit contact is
        // not: it enters step 7 linearised about X^n.
        let implicit_contact = self.numerics.implicit_contact;
        for i in 0..n {
            let t = sc.xs[i];
            sc.e[i] = if inertial {
                let v = self.state.v.newest()[i];
                let w = map3(|k| sc.u[i][k] - v[k]);
                let tw = dot(t, w);
                map3(|k| sc.u[i][k] - 0.5 * t[k] * tw)
            } else {
                let tang = 3.0 * gamma * dot(sc.xss[i], sc.xsss[i]);
                map3(|k| sc.u[i][k] + t[k] * tang)
            };
            if contact_on {
                let fc = sc.fc[i];
                let tf = if inertial { 0.0 } else { dot(t, fc) };
                sc.fc_mobile[i] = map3(|k| fc[k] + t[k] * tf);
                if !implicit_contact {
                    (0..3).for_each(|k| sc.e[i][k] += sc.fc_mobile[i][k]);
                }
            }
        }
        let depth = max_order;
        self.state.explicit.push_from(&sc.e, depth);
        self.state.tension.push_from(&sc.t_s, depth);

        // 6. Extrapolations and BDF sums.
        combine3(&self.state.explicit, b, &mut sc.e);
        combine(&self.state.tension, b, &mut sc.t_star);
        combine3(&self.state.x, a, &mut sc.sum_x);
        combine3(&self.state.v, a, &mut sc.sum_v);
        d1.apply(&sc.t_star, &mut sc.t_s);

        // 7. Implicit solve.
        let (c0, cx, cv) = if inertial {
            (
                st * a0 * a0 / (dt * dt) + a0 / dt,
                st * a0 / (dt * dt) + 1.0 / dt,
                st / dt,
            )
        } else {
            (a0 / dt, 1.0 / dt, 0.0)
        };
        let ts_factor = if inertial { 1.0 } else { 2.0 };
        let lu = &mut self.implicit_lu;
        lu.clear();
        let [d1, d2, d3, d4] = &self.ops.d;
        for i in 2..n - 2 {
            lu.add(i, i, c0);
            let (lo, w) = d4.row(i);
            lu.add_row(i, lo, w, gamma);
            let (lo, w) = d2.row(i);
            lu.add_row(i, lo, w, -sc.t_star[i]);
            let (lo, w) = d1.row(i);
            lu.add_row(i, lo, w, -ts_factor * sc.t_s[i]);
            sc.rhs[i] = map3(|k| sc.e[i][k] + cx * sc.sum_x[i][k] + cv * sc.sum_v[i][k]);
            if contact_on && implicit_contact {
                (0..3).for_each(|k| sc.rhs[i][k] += sc.fc_mobile[i][k]);
            }
        }
        let interior = 2..n - 2;
        sc.coupling.pairs.clear();
        if let (true, true, Some(c)) = (contact_on, self.numerics.implicit_contact, &self.contact) {
            let lin_clock = Instant::now();
            sc.coupling.pairs.extend_from_slice(&c.pairs);
            ContactCoupling::add_linearisation(
                &c.pairs,
                c,
                ForceResponse::of_stokes(st),
                self.state.x.newest(),
                &sc.xs,
                interior.clone(),
                &mut sc.rhs,
            );
            let lin = lin_clock.elapsed().as_secs_f64();
            self.timers.contact_forces += lin;
            self.timers.bending -= lin; // counted once, under contact forces
        }
        // Free ends: X_ss = 0 and X_sss = 0 replace the equations of the two end points.
        for (row, op, at) in [
            (0, d2, 0),
            (1, d3, 0),
            (n - 2, d3, n - 1),
            (n - 1, d2, n - 1),
        ] {
            let (lo, w) = op.row(at);
            for (k, wk) in w.iter().enumerate() {
                lu.add(row, lo + k, *wk);
            }
            sc.rhs[row] = [0.0; 3];
        }
        lu.factor().map_err(|e| FiberError::Unstable {
            time,
            cause: format!("implicit operator singular at row {}", e.row),
            diagnostics: self.state.worst.clone(),
        })?;
        lu.solve(&mut sc.rhs);
        if let (Some(c), false) = (&self.contact, sc.coupling.pairs.is_empty()) {
            let wb_clock = Instant::now();
            let response = ForceResponse::of_stokes(st);
            let ok = sc
                .coupling
                .correct(lu, c, response, &sc.xs, interior, &mut sc.rhs);
            let wb = wb_clock.elapsed().as_secs_f64();
            self.timers.contact_implicit += wb;
            self.timers.bending -= wb; // counted once, under the Woodbury term
            if !ok {
                return Err(FiberError::Unstable {
                    time,
                    cause: "contact capacitance matrix singular".into(),
                    diagnostics: self.state.worst.clone(),
                });
            }
        }
        let x_new = &sc.rhs;
        sc.prev_x.copy_from_slice(self.state.x.newest());
        for i in 0..n {
            sc.sum_v[i] = map3(|k| (a0 * x_new[i][k] - sc.sum_x[i][k]) / dt);
        }
        self.state.x.push_from(x_new, depth);
        self.state.v.push_from(&sc.sum_v, depth);
        self.state.step += 1;
        self.timers.bending += clock.elapsed().as_secs_f64();

        // 8. Checks.
        let clock = Instant::now();
        let result = self.check(time + dt);
        self.timers.checks += clock.elapsed().as_secs_f64();
        result
    }

    fn check(&mut self, time: f64) -> Result<(), FiberError> {
        let x = self.state.x.newest();
        if let Some(i) = x.iter().position(|p| !p.iter().all(|v| v.is_finite())) {
            return Err(FiberError::Unstable {
                time,
                cause: format!("non-finite position at grid point {i}"),
                diagnostics: self.state.worst.clone(),
            });
        }
        let diag = self.diagnostics_now();
        let w = &mut self.state.worst;
        w.length_error = w.length_error.max(diag.length_error);
        w.max_stretch_error = w.max_stretch_error.max(diag.max_stretch_error);
        w.min_distance = if w.steps == 0 && w.min_distance == 0.0 {
            diag.min_distance
        } else {
            w.min_distance.min(diag.min_distance)
        };
        w.active_contacts = w.active_contacts.max(diag.active_contacts);
        w.steps = diag.steps;
        if diag.length_error > self.numerics.max_length_error || !diag.length_error.is_finite() {
            // A given curve that breaks the free-end conditions or has kinks fails at once.
            let hint = if self.initial_is_curve && self.state.step <= 10 {
                "; the initial curve must be smooth and straight at both ends (free ends need X_ss = X_sss = 0)"
            } else {
                ""
            };
            return Err(FiberError::Unstable {
                time,
                cause: format!(
                    "relative length error {:.3e} exceeds max_length_error {:.1e}{hint}",
                    diag.length_error, self.numerics.max_length_error
                ),
                diagnostics: diag,
            });
        }
        if diag.max_stretch_error > self.numerics.max_stretch_error {
            return Err(FiberError::Unstable {
                time,
                cause: format!(
                    "local stretch error {:.3e} exceeds max_stretch_error {:.1e}",
                    diag.max_stretch_error, self.numerics.max_stretch_error
                ),
                diagnostics: diag,
            });
        }
        if let Some(c) = &self.contact {
            let clock = Instant::now();
            let crossing =
                find_crossing(&self.scratch.prev_x, x, c.pairs.iter().map(|p| (p.i, p.j)));
            let lap = clock.elapsed().as_secs_f64();
            self.timers.crossings += lap;
            self.timers.checks -= lap; // counted once, under crossings
            if let Some((i, j)) = crossing {
                return Err(FiberError::SelfCrossing {
                    time,
                    i,
                    j,
                    diagnostics: diag,
                });
            }
        }
        Ok(())
    }

    /// The full state, from which [`Simulation::restore`] continues bit-identically.
    pub fn checkpoint(&self) -> Checkpoint {
        self.state.clone()
    }
}
