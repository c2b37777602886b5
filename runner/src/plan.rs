//! The resolved plan of a manifest: every realization to run, its key and seed, and the cost
//! estimate. Built by [`crate::manifest::load`]; nothing here touches the file system.

use crate::key::CanonicalError;
pub use crate::key::PointIdentity;
pub use crate::settings::{
    AnalysisSettings, KeyScheme, ReportSettings, RunIdentity, RunSettings, TaskSettings,
};
use engine::fiber::SceneSpec;
use serde::Serialize;

/// One parameter point of the sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanPoint {
    /// Swept keys and their values, in sweep order (empty without a sweep).
    pub coords: serde_json::Map<String, serde_json::Value>,
    pub spec: SceneSpec,
    /// Estimated core-seconds of one realization (see [`Estimate::task`]).
    pub task_seconds: f64,
    /// This point's own count and length, where a precision target sized it
    /// ([`crate::target`]); `None`: the run block's.
    pub size: Option<PointSize>,
}

/// How many realizations of a point, each simulated how long.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointSize {
    pub realizations: usize,
    /// Turnover times per realization.
    pub duration: f64,
}

impl PointSize {
    /// Turnover times of all the point's realizations, transients included.
    pub fn turnover_times(&self) -> f64 {
        self.realizations as f64 * self.duration
    }
}

/// One realization of one point.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    pub key: String,
    pub seed: u64,
    /// Index into [`Plan::points`].
    pub point: usize,
    /// Realization index within its point.
    pub realization: usize,
}

/// Rough cost of a plan (see [`Estimate::task`] for the model).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Estimate {
    /// Core-seconds for all tasks.
    pub core_seconds: f64,
    /// Largest single-realization cost (core-seconds).
    pub max_task_seconds: f64,
    /// Largest resident memory of one realization (bytes).
    pub max_task_bytes: f64,
    /// Cache size of all records (bytes).
    pub cache_bytes: f64,
}

/// Integrator cost of one turnover time at N = 256 and dt = 2e-3 without contact (seconds);
/// scales as N / dt. Contact adds `CONTACT_SECONDS_PER_LENGTH` × λ on top (see below).
pub const SECONDS_PER_TURNOVER_N256: f64 = 0.03;
/// Extra cost per unit of fiber length with contact on (seconds per turnover time at N = 256,
/// dt = 2e-3): long fibers spend more of their time in dense contact (more pairs, recoveries at
/// half the step). Fitted to the realizations' own wall times, two at a time on this 2-core
/// machine (the way `-j 2` runs them): quickstart (λ = 4–6, 200 turnover times) 0.055 per
/// N = 256; stress benchmark (3000 turnover times) 0.072, 0.112, 0.118 and 0.13 at λ = 6, 8, 10
/// and 12. The earlier single constant (0.046 at dt = 2e-3, a straight-fiber bench) predicted
/// half of what long dense-contact runs took.
pub const CONTACT_SECONDS_PER_LENGTH: f64 = 0.009;
/// Cost of analysing one conformation of N = 256 points (seconds); scales as N. Measured by
/// the knot benchmark: 0.1 ms to identify at N = 256, 0.7 ms at N = 1536, more when a knot is
/// located (1.2 ms at N = 256).
pub const SECONDS_PER_ANALYSIS_N256: f64 = 0.0005;
/// Bytes of JSON per stored sample (six columns written as text).
pub const RECORD_BYTES_PER_SAMPLE: f64 = 64.0;

impl Estimate {
    /// Adds a point of `realizations` realizations, each costing [`Estimate::task`]; returns
    /// the core-seconds of one.
    pub fn add_point(
        &mut self,
        spec: &SceneSpec,
        run: &RunSettings,
        analysis: &AnalysisSettings,
        realizations: usize,
    ) -> f64 {
        let (seconds, bytes, cache) = Estimate::task(spec, run, analysis);
        let r = realizations as f64;
        self.core_seconds += seconds * r;
        self.max_task_seconds = self.max_task_seconds.max(seconds);
        self.max_task_bytes = self.max_task_bytes.max(bytes);
        self.cache_bytes += cache * r;
        seconds
    }

    /// Cost of one realization: duration × (0.03 s + 0.009 s × λ with contact) × (N/256) ×
    /// (2e-3/dt) for the integrator plus samples × 0.5 ms × (N/256) for knot analysis (when
    /// on). Memory: the series (40 B per sample) plus
    /// the state and history (~16 copies of N points) plus the snapshots and transition frames.
    pub fn task(
        spec: &SceneSpec,
        run: &RunSettings,
        analysis: &AnalysisSettings,
    ) -> (f64, f64, f64) {
        let n = spec.numerics.points as f64;
        let scale = n / 256.0;
        let samples = ((run.duration - run.transient) * run.samples_per_time).max(0.0) + 1.0;
        let contact = if spec.physics.contact_force.is_some() {
            CONTACT_SECONDS_PER_LENGTH * spec.physics.length
        } else {
            0.0
        };
        let per_turnover =
            (SECONDS_PER_TURNOVER_N256 + contact) * scale * (2e-3 / spec.numerics.dt);
        let seconds = run.duration * per_turnover
            + if analysis.knots {
                samples * SECONDS_PER_ANALYSIS_N256 * scale
            } else {
                0.0
            };
        // Transition frames: three latest and three best in memory, three in the record.
        let frames = if analysis.transition_interval.is_some() {
            crate::record::transition::FRAMES as f64
        } else {
            0.0
        };
        let bytes =
            samples * 40.0 + n * 24.0 * (16.0 + analysis.snapshots as f64 + 1.0 + 2.0 * frames);
        let cache = samples * RECORD_BYTES_PER_SAMPLE
            + n * 72.0 * (analysis.snapshots as f64 + 1.0 + frames);
        (seconds, bytes, cache)
    }
}

/// Everything a run needs, validated.
#[derive(Clone, Debug)]
pub struct Plan {
    pub name: String,
    pub title: String,
    pub description: String,
    /// Selected profile (`base` when none).
    pub profile: String,
    /// File stem of the report: the manifest's name for its default profile, `NAME.PROFILE`
    /// for any other, so that the reports of two profiles never overwrite each other.
    pub report_stem: String,
    pub manifest_text: String,
    pub run: RunSettings,
    pub analysis: AnalysisSettings,
    pub report: ReportSettings,
    pub sweep_keys: Vec<String>,
    pub points: Vec<PlanPoint>,
    pub tasks: Vec<Task>,
    pub estimate: Estimate,
    /// The engine numerics version hashed into every key (the one place a plan's keys take
    /// it from): [`engine::NUMERICS_VERSION`] from the manifest; an earlier one only to find
    /// the results an earlier runner computed ([`Plan::with_engine_version`]).
    pub engine_version: String,
    /// Which run settings the keys hold: [`KeyScheme::Trajectory`] from a manifest; the
    /// duration-keyed scheme only to find records of format 1 ([`Plan::with_key_scheme`]).
    pub key_scheme: KeyScheme,
}

impl Plan {
    /// The run settings of point `point`: the run block's, at the point's own size if it has
    /// one, read from its own transient ([`RunSettings::transient_at`]).
    pub fn run_of(&self, point: usize) -> RunSettings {
        let mut run = self.run.clone();
        run.transient = self.run.transient_at(&self.points[point].coords);
        if let Some(size) = self.points[point].size {
            run.duration = size.duration;
            run.realizations = size.realizations;
        }
        run
    }

    /// The hashed identity of `task`, as stored in its record. Built on demand rather than
    /// kept per task: a plan may hold millions of tasks that share a few scenes.
    pub fn settings(&self, task: &Task) -> TaskSettings {
        TaskSettings {
            analysis: self.analysis.clone(),
            engine: self.engine_version.clone(),
            realization: task.realization,
            run: self.run.identity(self.key_scheme),
            scene: self.points[task.point].spec.clone(),
        }
    }

    /// Whether this runner may compute the plan's realizations: its numerics, and keys that
    /// name trajectories (a duration-keyed plan only finds what an earlier runner stored).
    pub fn is_computable(&self) -> bool {
        self.is_this_runners_numerics() && self.key_scheme == KeyScheme::Trajectory
    }

    /// The plan at the points `keep` selects (`runner run --only`): their tasks under the same
    /// keys, and the cost of those alone.
    pub fn restricted(&self, keep: &[bool]) -> Plan {
        let mut index = vec![None; self.points.len()];
        let mut points = Vec::new();
        let mut estimate = Estimate::default();
        for (i, p) in self.points.iter().enumerate().filter(|(i, _)| keep[*i]) {
            index[i] = Some(points.len());
            points.push(p.clone());
            let run = self.run_of(i);
            estimate.add_point(&p.spec, &run, &self.analysis, run.realizations);
        }
        let tasks = self
            .tasks
            .iter()
            .filter_map(|t| {
                Some(Task {
                    point: index[t.point]?,
                    ..t.clone()
                })
            })
            .collect();
        Plan {
            points,
            tasks,
            estimate,
            ..self.clone()
        }
    }

    /// The same plan under key scheme `scheme` (see [`Plan::with_engine_version`]).
    pub fn with_key_scheme(&self, scheme: KeyScheme) -> Result<Plan, CanonicalError> {
        let run = self.run.identity(scheme);
        Ok(Plan {
            tasks: keyed_tasks(
                &self.points,
                &run,
                self.run.realizations,
                &self.analysis,
                &self.engine_version,
            )?,
            key_scheme: scheme,
            ..self.clone()
        })
    }

    /// Whether this runner computes the plan's numerics: only then may its realizations be
    /// computed (a record under an earlier version's key would claim numerics it was not
    /// computed with).
    pub fn is_this_runners_numerics(&self) -> bool {
        self.engine_version == engine::NUMERICS_VERSION
    }

    /// The same plan keyed at engine numerics `engine`: the keys under which a runner of that
    /// version stored these realizations (reports render them; nothing is computed with it).
    pub fn with_engine_version(&self, engine: &str) -> Result<Plan, CanonicalError> {
        Ok(Plan {
            tasks: keyed_tasks(
                &self.points,
                &self.run.identity(self.key_scheme),
                self.run.realizations,
                &self.analysis,
                engine,
            )?,
            engine_version: engine.to_string(),
            ..self.clone()
        })
    }
}

/// `realizations` realizations of every point (a sized point: its own count), keyed by `run`
/// at engine numerics `engine`.
pub fn keyed_tasks(
    points: &[PlanPoint],
    run: &RunIdentity,
    realizations: usize,
    analysis: &AnalysisSettings,
    engine: &str,
) -> Result<Vec<Task>, CanonicalError> {
    let mut tasks = Vec::with_capacity(points.len() * realizations);
    for (pi, p) in points.iter().enumerate() {
        let point_id = PointIdentity::new(&p.spec, run, analysis, engine)?;
        let count = p.size.map_or(realizations, |s| s.realizations);
        tasks.extend((0..count).map(|r| {
            let (key, seed) = point_id.realization(r);
            Task {
                key,
                seed,
                point: pi,
                realization: r,
            }
        }));
    }
    Ok(tasks)
}
