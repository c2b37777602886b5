//! Running a plan: each realization integrates its scene, analyses every sample after the
//! transient as it is produced, checkpoints every `checkpoint_every` turnover times, and ends
//! as one record in the cache. Realizations run in parallel on `--jobs` threads that take them
//! from one queue in [`completion_order`]; each one is single-threaded and depends only on its
//! key, so results do not depend on `--jobs` or on that order.
//!
//! With claims on ([`ExecOptions::lease`]), a realization is computed only under a lease (see
//! [`crate::lease`]): one claimed by another runner is skipped, then looked at again every
//! heartbeat until it is in the cache or its lease goes stale and this runner takes it over.

use crate::cache::{Cache, CacheError, CheckpointFile, CHECKPOINT_FORMAT};
use crate::lease::{Claim, Claims, LeaseConfig};
use crate::plan::{Plan, Task};
use crate::progress::Progress;
use crate::record::transition::TransitionCapture;
use crate::record::{Outcome, RealizationRecord, Snapshot};
use engine::fiber::{Diagnostics, FiberError, Sample, Simulation};
use engine::knot::KnotAnalyzer;
use engine::knot::KnotName;
use engine::stats::{KnotSeries, SampleKnot};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Test hook: milliseconds to sleep per sample, read from this variable, so that tests can
/// interrupt a run at a random point whatever the integrator's speed.
pub const SAMPLE_DELAY_ENV: &str = "KNOTFLOW_TEST_SAMPLE_DELAY_MS";

#[derive(Clone, Debug)]
pub struct ExecOptions {
    pub jobs: usize,
    pub quiet: bool,
    /// Set (by the Ctrl-C handler) to stop: realizations in progress stop at their next sample
    /// and keep their last checkpoint.
    pub stop: Arc<AtomicBool>,
    /// Claim each realization before computing it (`None`: no leases, for a private cache).
    pub lease: Option<LeaseConfig>,
    /// Wait for realizations claimed by other runners (and take over those whose claim goes
    /// stale), so that the cache is complete when this runner ends.
    pub wait_for_others: bool,
}

impl ExecOptions {
    /// Claims on, waiting for other runners: what `runner run` does.
    pub fn new(jobs: usize, quiet: bool, stop: Arc<AtomicBool>) -> Self {
        Self {
            jobs,
            quiet,
            stop,
            lease: Some(LeaseConfig::default()),
            wait_for_others: true,
        }
    }
}

/// How one realization ended in this run.
#[derive(Debug)]
pub enum TaskEnd {
    /// Another runner (or an earlier run) had already stored it.
    AlreadyCached,
    Completed,
    /// Stored with `Outcome::Failed`.
    Failed(String),
    Interrupted,
    /// Another runner holds a live claim on it.
    ClaimedElsewhere,
    Error(CacheError),
}

#[derive(Debug, Default)]
pub struct RunSummary {
    pub computed: usize,
    pub failed: usize,
    pub already_cached: usize,
    pub interrupted: usize,
    /// Claimed by other runners and not in the cache when this one stopped waiting.
    pub claimed_elsewhere: usize,
    /// Leases this runner lost to a takeover while computing (its heartbeat stalled).
    pub leases_lost: usize,
    pub errors: Vec<String>,
}

/// Runs `tasks` (indices into `plan.tasks`) on a pool of `opts.jobs` threads.
pub fn run_tasks(plan: &Plan, cache: &Cache, tasks: &[usize], opts: &ExecOptions) -> RunSummary {
    if !tasks.is_empty() {
        if let Some(why) = uncomputable_plan(plan) {
            return RunSummary {
                errors: vec![why],
                ..RunSummary::default()
            };
        }
    }
    let progress = Progress::new(tasks.len() as u64, sample_count(plan, tasks), opts.quiet);
    let delay = sample_delay_from_env();
    let claims = opts.lease.clone().map(|c| Claims::new(cache, c));
    let claims = claims.as_ref();
    // One shared queue, not rayon's halving split: every worker takes the next task when it
    // finishes one, so the threads work on the same point and finish it before the next.
    let pass = |todo: &[usize]| {
        let next = AtomicUsize::new(0);
        let worker = || {
            let mut ends = Vec::new();
            loop {
                let at = next.fetch_add(1, Ordering::SeqCst);
                let Some(&i) = todo.get(at) else { break };
                let task = &plan.tasks[i];
                let end = run_one(plan, task, cache, claims, &opts.stop, &progress, delay);
                let label = task_label(plan, task);
                match &end {
                    TaskEnd::Completed => progress.task_done(&format!("done {label}")),
                    TaskEnd::Failed(e) => progress.task_done(&format!("FAILED {label}: {e}")),
                    TaskEnd::AlreadyCached => progress.task_done(""),
                    TaskEnd::Interrupted | TaskEnd::ClaimedElsewhere => {}
                    TaskEnd::Error(e) => progress.task_done(&format!("ERROR {label}: {e}")),
                }
                ends.push((at, i, end));
            }
            ends
        };
        let threads = opts.jobs.min(todo.len()).max(1);
        let mut ends: Vec<(usize, usize, TaskEnd)> = std::thread::scope(|scope| {
            let workers: Vec<_> = (0..threads).map(|_| scope.spawn(worker)).collect();
            workers
                .into_iter()
                .flat_map(|w| w.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
                .collect()
        });
        // In queue order, so that the tasks left to retry keep the completion order.
        ends.sort_by_key(|&(at, _, _)| at);
        ends.into_iter()
            .map(|(_, i, end)| (i, end))
            .collect::<Vec<_>>()
    };
    let mut s = RunSummary::default();
    let finished = AtomicBool::new(false);
    let lost = AtomicUsize::new(0);
    std::thread::scope(|scope| {
        if let Some(c) = claims {
            let (finished, lost) = (&finished, &lost);
            scope.spawn(move || heartbeat_loop(c, finished, lost));
        }
        let mut todo = completion_order(plan, tasks);
        let mut first = true;
        loop {
            let busy = tally(&mut s, pass(&todo));
            let stopped = opts.stop.load(Ordering::SeqCst);
            if busy.is_empty() || !opts.wait_for_others || stopped {
                s.claimed_elsewhere = busy.len();
                break;
            }
            if first {
                progress.println(&format!(
                    "[runner] waiting for {} realizations claimed by other runners",
                    busy.len()
                ));
                first = false;
            }
            let poll = claims.map_or(Duration::from_secs(1), |c| c.config.heartbeat);
            sleep_unless(poll, &opts.stop);
            todo = busy;
        }
        finished.store(true, Ordering::SeqCst);
    });
    progress.finish();
    s.leases_lost = lost.load(Ordering::SeqCst);
    s
}

/// The order in which `tasks` are computed: grouped by point, the points most expensive per
/// realization first (ties in plan order), each point's realizations in index order. A point's
/// statistics change only once all its realizations are in, so it is finished before the next
/// is started, and the longest point is not left for last (when it would run alone on one
/// thread while the others are idle).
pub fn completion_order(plan: &Plan, tasks: &[usize]) -> Vec<usize> {
    let mut order = tasks.to_vec();
    order.sort_by(|&a, &b| {
        let (ta, tb) = (&plan.tasks[a], &plan.tasks[b]);
        let cost = |t: &Task| plan.points[t.point].task_seconds;
        cost(tb)
            .total_cmp(&cost(ta))
            .then(ta.point.cmp(&tb.point))
            .then(ta.realization.cmp(&tb.realization))
    });
    order
}

/// Why `plan` cannot be computed here, if it cannot. A plan keyed at another runner's
/// numerics only finds that runner's results: computing it here would store this engine's
/// results under those keys.
fn uncomputable_plan(plan: &Plan) -> Option<String> {
    if plan.is_computable() {
        return None;
    }
    Some(if plan.is_this_runners_numerics() {
        "the plan is keyed with run durations (record format 1): nothing computed".into()
    } else {
        format!(
            "the plan is keyed at engine numerics `{}`, this runner computes `{}`: nothing computed",
            plan.engine_version,
            engine::NUMERICS_VERSION
        )
    })
}

/// The samples the progress bar counts for `tasks`: one per sampling interval plus the first.
fn sample_count(plan: &Plan, tasks: &[usize]) -> u64 {
    tasks
        .iter()
        .map(|&i| {
            let duration = task_duration(plan, &plan.tasks[i]);
            (duration * plan.run.samples_per_time).floor() as u64 + 1
        })
        .sum()
}

/// The artificial per-sample delay the test hook asks for, if any.
fn sample_delay_from_env() -> Option<Duration> {
    std::env::var(SAMPLE_DELAY_ENV)
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
        .filter(|ms| *ms > 0.0)
        .map(|ms| Duration::from_secs_f64(ms / 1000.0))
}

/// Adds one pass's task ends to `s`; returns the tasks another runner holds, to retry.
fn tally(s: &mut RunSummary, ends: Vec<(usize, TaskEnd)>) -> Vec<usize> {
    let mut busy = Vec::new();
    for (i, e) in ends {
        match e {
            TaskEnd::AlreadyCached => s.already_cached += 1,
            TaskEnd::Completed => s.computed += 1,
            TaskEnd::Failed(_) => {
                s.computed += 1;
                s.failed += 1
            }
            TaskEnd::Interrupted => s.interrupted += 1,
            TaskEnd::ClaimedElsewhere => busy.push(i),
            TaskEnd::Error(e) => s.errors.push(e.to_string()),
        }
    }
    busy
}

/// Sleeps `d`, waking early when `flag` is set.
fn sleep_unless(d: Duration, flag: &AtomicBool) {
    let end = Instant::now() + d;
    while !flag.load(Ordering::SeqCst) {
        let now = Instant::now();
        if now >= end {
            break;
        }
        std::thread::sleep((end - now).min(Duration::from_millis(100)));
    }
}

/// Refreshes the leases every heartbeat until the run ends.
fn heartbeat_loop(claims: &Claims, finished: &AtomicBool, lost: &AtomicUsize) {
    while !finished.load(Ordering::SeqCst) {
        sleep_unless(claims.config.heartbeat, finished);
        for key in claims.heartbeat() {
            lost.fetch_add(1, Ordering::SeqCst);
            // Always printed, quiet or not: it means heartbeats were missed.
            eprintln!(
                "[runner] warning: the claim on {} was taken over by another runner (this one \
                 missed its heartbeats): it stops computing it and waits for that runner",
                &key[..12.min(key.len())]
            );
        }
    }
}

/// `point {rigidity: 0.001} #3 (ab12cd34)`.
pub fn task_label(plan: &Plan, task: &Task) -> String {
    let coords = &plan.points[task.point].coords;
    let point = if coords.is_empty() {
        String::new()
    } else {
        format!("{} ", serde_json::Value::Object(coords.clone()))
    };
    format!(
        "{point}#{} ({})",
        task.realization,
        &task.key[..12.min(task.key.len())]
    )
}

/// The per-realization state that a checkpoint carries besides the integrator.
struct Accumulator {
    last_sample: Option<usize>,
    series: KnotSeries,
    snapshots: Vec<Snapshot>,
    worst: Diagnostics,
    last_positions: Vec<[f64; 3]>,
    last_time: f64,
    last_knot: (SampleKnot, i64, i64),
    /// When the first attempt began (UTC).
    started: String,
    /// Frames of a tight-knot transition, when the analysis asks for them.
    transition: Option<TransitionCapture>,
    knot_limits: Vec<crate::record::KnotLimit>,
}

impl Accumulator {
    /// A realization's state before its first sample.
    fn fresh(plan: &Plan) -> Self {
        Accumulator {
            last_sample: None,
            series: KnotSeries::new(),
            snapshots: Vec::new(),
            worst: Diagnostics {
                min_distance: f64::INFINITY,
                ..Default::default()
            },
            last_positions: Vec::new(),
            last_time: 0.0,
            last_knot: (SampleKnot::Knot(KnotName::Unknot), -1, -1),
            started: crate::provenance::utc_now(),
            transition: plan
                .analysis
                .transition_interval
                .map(TransitionCapture::new),
            knot_limits: Vec::new(),
        }
    }

    /// The state a checkpoint carries.
    fn from_checkpoint(cp: CheckpointFile, plan: &Plan) -> Self {
        let knot = cp
            .series
            .knot
            .last()
            .map(|&k| cp.series.kinds[k as usize].clone())
            .unwrap_or(SampleKnot::Knot(KnotName::Unknot));
        let (s, e) = (
            cp.series.start.last().copied().unwrap_or(-1),
            cp.series.end.last().copied().unwrap_or(-1),
        );
        Accumulator {
            last_sample: cp.last_sample,
            series: cp.series,
            snapshots: cp.snapshots,
            worst: cp.worst,
            last_positions: cp.last_positions,
            last_time: cp.last_time,
            last_knot: (knot, s, e),
            // A checkpoint written before starts were recorded: this attempt's start.
            started: cp.started.unwrap_or_else(crate::provenance::utc_now),
            transition: cp.transition.or_else(|| {
                plan.analysis
                    .transition_interval
                    .map(TransitionCapture::new)
            }),
            knot_limits: cp.knot_limits,
        }
    }

    /// Folds in one sample: diagnostics, positions, and (with an analyser) its knot, portion,
    /// transition frame and snapshot.
    fn take(
        &mut self,
        s: &Sample,
        analyzer: Option<&mut KnotAnalyzer>,
        max_snapshots: usize,
        eps: f64,
    ) {
        self.last_sample = Some(s.index);
        worse(&mut self.worst, &s.diagnostics);
        self.last_positions.clear();
        self.last_positions.extend_from_slice(s.positions);
        self.last_time = s.time;
        // Every sample from t = 0: the transient is the reader's choice (issue 24).
        let Some(analyzer) = analyzer else { return };
        match analyzer.analyze_open(s.positions) {
            Ok(rep) => {
                // Cut short by the budget: `unknown` in the series, the reason here.
                self.knot_limits
                    .extend(crate::record::KnotLimit::new(s.time, &rep));
                let portion = rep.portion.as_ref().map(|p| (p.start, p.end, p.length));
                self.series.push(s.time, &rep.knot, portion);
                let (ps, pe) = portion.map_or((-1, -1), |(a, b, _)| (a as i64, b as i64));
                let knot = SampleKnot::Knot(rep.knot.clone());
                if let Some(c) = self.transition.as_mut() {
                    c.offer(s.time, s.positions, &knot, portion, eps);
                }
                self.last_knot = (knot.clone(), ps, pe);
                if rep.is_knotted()
                    && self.snapshots.len() < max_snapshots
                    && !self
                        .snapshots
                        .iter()
                        .any(|sn| sn.knot.as_ref() == Some(&knot))
                {
                    self.snapshots.push(Snapshot {
                        time: s.time,
                        knot: Some(knot),
                        start: ps,
                        end: pe,
                        positions: s.positions.to_vec(),
                    });
                }
            }
            Err(_) => {
                self.series.push_failed(s.time);
                if let Some(c) = self.transition.as_mut() {
                    c.offer(s.time, s.positions, &SampleKnot::AnalysisFailed, None, eps);
                }
                self.last_knot = (SampleKnot::AnalysisFailed, -1, -1);
            }
        }
    }

    /// The checkpoint of this state with the integrator's, after `spent` of work.
    fn checkpoint(&self, key: &str, sim: &Simulation, spent: Spent) -> CheckpointFile {
        CheckpointFile {
            format: CHECKPOINT_FORMAT,
            key: key.to_string(),
            simulation: sim.checkpoint(),
            last_sample: self.last_sample,
            series: self.series.clone(),
            snapshots: self.snapshots.clone(),
            worst: storable(self.worst.clone()),
            last_positions: self.last_positions.clone(),
            last_time: self.last_time,
            wall_seconds: spent.wall,
            cpu_seconds: spent.cpu,
            started: Some(self.started.clone()),
            transition: self.transition.clone(),
            knot_limits: self.knot_limits.clone(),
        }
    }
}

/// Folds one sample's diagnostics into the worst so far. A NaN error counts as the worst
/// possible (f64::MAX, what a checkpoint stores), so that a resumed run folds identically.
fn worse(w: &mut Diagnostics, d: &Diagnostics) {
    let bad = |x: f64| if x.is_nan() { f64::MAX } else { x };
    w.length_error = w.length_error.max(bad(d.length_error));
    w.max_stretch_error = w.max_stretch_error.max(bad(d.max_stretch_error));
    if !d.min_distance.is_nan() {
        w.min_distance = w.min_distance.min(d.min_distance);
    }
    w.active_contacts = w.active_contacts.max(d.active_contacts);
    w.steps = w.steps.max(d.steps);
}

/// JSON has no infinities: "no close pair" (infinite distance) is stored as f64::MAX, and a
/// NaN from a blown-up state as f64::MAX too (the outcome says it failed).
fn storable(mut d: Diagnostics) -> Diagnostics {
    for v in [
        &mut d.length_error,
        &mut d.max_stretch_error,
        &mut d.min_distance,
    ] {
        if !v.is_finite() {
            *v = f64::MAX;
        }
    }
    d
}

/// How long `task` is simulated: its point's own length where a precision target sized it.
fn task_duration(plan: &Plan, task: &Task) -> f64 {
    plan.points[task.point]
        .size
        .map_or(plan.run.duration, |s| s.duration)
}

/// One realization: skipped if cached as long as asked, claimed (with claims on), computed
/// or extended, stored.
fn run_one(
    plan: &Plan,
    task: &Task,
    cache: &Cache,
    claims: Option<&Claims>,
    stop: &AtomicBool,
    progress: &Progress,
    delay: Option<Duration>,
) -> TaskEnd {
    let cached = |cache: &Cache| match cache.load_record(&task.key) {
        Ok(Some(r)) if r.covers(task_duration(plan, task)) => Some(TaskEnd::AlreadyCached),
        // Shorter than asked: extended from its end state.
        Ok(_) | Err(CacheError::Corrupt { .. }) => None,
        Err(e) => Some(TaskEnd::Error(e)),
    };
    if let Some(end) = cached(cache) {
        return end;
    }
    let Some(claims) = claims else {
        return compute(plan, task, cache, stop, &|| false, progress, delay);
    };
    match claims.try_claim(&task.key) {
        Ok(Claim::Won) => {}
        Ok(Claim::Busy(_)) => return TaskEnd::ClaimedElsewhere,
        Err(e) => return TaskEnd::Error(e),
    }
    // Another runner may have stored it between the check above and the claim.
    let end = match cached(cache) {
        Some(end) => end,
        // A claim taken over by another runner (this one missed its heartbeats) is abandoned
        // at the next sample, and looked at again with the others' claims.
        None => compute(
            plan,
            task,
            cache,
            stop,
            &|| !claims.holds(&task.key),
            progress,
            delay,
        ),
    };
    claims.release(&task.key);
    end
}

/// A realization restored from its checkpoint: the integrator, the accumulated state and the
/// wall time already spent.
struct Resumed {
    sim: Simulation,
    acc: Accumulator,
    spent_before: Spent,
}

/// A realization's work so far: elapsed seconds of its thread, and its CPU seconds where the
/// thread clock and every earlier attempt measured them.
#[derive(Clone, Copy, Debug)]
struct Spent {
    wall: f64,
    cpu: Option<f64>,
}

/// The clocks of one attempt, from its start.
struct Clock {
    started: Instant,
    cpu_started: Option<f64>,
}

impl Clock {
    fn start() -> Self {
        Self {
            started: Instant::now(),
            cpu_started: crate::provenance::thread_cpu_seconds(),
        }
    }

    /// `before` plus this attempt's work up to now.
    fn spent(&self, before: Spent) -> Spent {
        let cpu = before
            .cpu
            .zip(self.cpu_started)
            .and_then(|(b, s)| crate::provenance::thread_cpu_seconds().map(|now| b + (now - s)));
        Spent {
            wall: before.wall + self.started.elapsed().as_secs_f64(),
            cpu,
        }
    }
}

/// Where a realization's trajectory stands, if a checkpoint holds it: a run in progress, or
/// the end of a stored record, from which a longer request extends it.
fn resume(plan: &Plan, task: &Task, cache: &Cache, progress: &Progress) -> Option<Resumed> {
    let spec = &plan.points[task.point].spec;
    let cp = cache.load_checkpoint(&task.key)?;
    let sim = Simulation::restore(spec, &cp.simulation, plan.run.samples_per_time).ok()?;
    let spent_before = Spent {
        wall: cp.wall_seconds,
        cpu: cp.cpu_seconds,
    };
    let acc = Accumulator::from_checkpoint(cp, plan);
    progress.samples(acc.last_sample.map_or(0, |i| i as u64 + 1));
    progress.println(&format!(
        "[runner] resuming {} from its checkpoint at t = {}",
        task_label(plan, task),
        sim.time()
    ));
    Some(Resumed {
        sim,
        acc,
        spent_before,
    })
}

/// Runs one realization to its duration, checkpointing on the way. Long because its stepping
/// loop's exits (interrupted, claim lost, failed, stalled, done) each end the task differently.
fn compute(
    plan: &Plan,
    task: &Task,
    cache: &Cache,
    stop: &AtomicBool,
    lost: &dyn Fn() -> bool,
    progress: &Progress,
    delay: Option<Duration>,
) -> TaskEnd {
    // A corrupt record (truncated, foreign) is replaced.
    if matches!(
        cache.load_record(&task.key),
        Err(CacheError::Corrupt { .. })
    ) {
        if let Err(e) = cache.remove_record(&task.key) {
            return TaskEnd::Error(e);
        }
    }
    let clock = Clock::start();
    let fresh = Spent {
        wall: 0.0,
        cpu: Some(0.0),
    };
    let spec = &plan.points[task.point].spec;
    let run = &plan.run;
    let spt = run.samples_per_time;

    // A checkpoint one past the request (an extension killed after its record was read) is
    // carried to its own time rather than thrown away.
    let mut duration = task_duration(plan, task);
    let (mut sim, mut acc, spent_before) = match resume(plan, task, cache, progress) {
        Some(r) => {
            duration = duration.max(r.sim.time());
            (r.sim, r.acc, r.spent_before)
        }
        None => match Simulation::new(spec, task.seed, spt) {
            Ok(sim) => (sim, Accumulator::fresh(plan), fresh),
            Err(e) => {
                return finish(
                    plan,
                    task,
                    cache,
                    Accumulator::fresh(plan),
                    (None, duration),
                    Outcome::new(Some(&e), &[]),
                    clock.spent(fresh),
                )
            }
        },
    };

    let mut analyzer = KnotAnalyzer::new(plan.analysis.knot.clone());
    let max_snapshots = plan.analysis.snapshots;
    let analyse = plan.analysis.knots;
    // Times within a millionth of a sample interval are the same time (the engine's clock may
    // carry rounding from summing steps).
    let eps = 1e-6 / spt;
    let mut interrupted = false;
    let mut abandoned = false;
    let mut error: Option<FiberError> = None;
    while sim.time() < duration - eps {
        let t0 = sim.time();
        let chunk_end = (((t0 + eps) / run.checkpoint_every).floor() + 1.0) * run.checkpoint_every;
        let until = chunk_end.min(duration);
        let result = sim.run_sampled(until, &mut |s: &Sample| {
            if stop.load(Ordering::Relaxed) {
                interrupted = true;
                return false;
            }
            if lost() {
                abandoned = true;
                return false;
            }
            // Already processed before a restore. By time, not index: the clock is what a
            // checkpoint is sure to carry.
            if acc.last_sample.is_some() && s.time <= acc.last_time + eps {
                return true;
            }
            acc.take(s, analyse.then_some(&mut analyzer), max_snapshots, eps);
            progress.samples(1);
            if let Some(d) = delay {
                std::thread::sleep(d);
            }
            true
        });
        if abandoned {
            return TaskEnd::ClaimedElsewhere;
        }
        if interrupted {
            // Keep the last checkpoint: the state mid-chunk is not saved, so a resume replays
            // exactly the steps an uninterrupted run takes.
            return TaskEnd::Interrupted;
        }
        if let Err(e) = result {
            // The state that failed is part of the worst diagnostics.
            if let FiberError::Unstable { diagnostics, .. }
            | FiberError::SelfCrossing { diagnostics, .. } = &e
            {
                worse(&mut acc.worst, diagnostics);
            }
            error = Some(e);
            break;
        }
        if sim.time() <= t0 {
            if sim.time() >= duration - 0.5 / spt {
                break; // the clock stopped just short of the duration: the last sample is in
            }
            error = Some(FiberError::Unstable {
                time: t0,
                cause: "the integrator made no progress".into(),
                diagnostics: sim.diagnostics(),
            });
            break;
        }
        // Also at the end: the state a longer request extends from.
        let spent = clock.spent(spent_before);
        if let Err(e) = cache.write_checkpoint(&acc.checkpoint(&task.key, &sim, spent)) {
            return TaskEnd::Error(e);
        }
    }
    let steps = sim.diagnostics().steps;
    let outcome = Outcome::new(error.as_ref(), sim.recoveries());
    finish(
        plan,
        task,
        cache,
        acc,
        (Some(steps), duration),
        outcome,
        clock.spent(spent_before),
    )
}

fn finish(
    plan: &Plan,
    task: &Task,
    cache: &Cache,
    mut acc: Accumulator,
    (steps, duration): (Option<u64>, f64),
    outcome: Outcome,
    spent: Spent,
) -> TaskEnd {
    if !acc.last_positions.is_empty() {
        let (knot, start, end) = acc.last_knot.clone();
        acc.snapshots.push(Snapshot {
            time: acc.last_time,
            // Not analysed: no knot type (the accumulator's initial unknot is no finding).
            knot: plan.analysis.knots.then_some(knot),
            start,
            end,
            positions: std::mem::take(&mut acc.last_positions),
        });
    }
    // A record must stay readable JSON: drop any conformation with a non-finite coordinate.
    let finite =
        |s: &Snapshot| s.time.is_finite() && s.positions.iter().flatten().all(|x| x.is_finite());
    acc.snapshots.retain(finite);
    let mut transition = acc
        .transition
        .take()
        .map_or_else(Vec::new, TransitionCapture::into_frames);
    // All three frames or none: a transition with a hole is not one.
    if !transition.iter().all(finite) {
        transition.clear();
    }
    let steps = steps.unwrap_or(0);
    acc.worst.steps = steps;
    let rec = RealizationRecord {
        key: task.key.clone(),
        engine_version: plan.engine_version.clone(),
        settings: plan.settings(task),
        point: plan.points[task.point].coords.clone(),
        realization: task.realization,
        seed: task.seed,
        duration: Some(duration),
        outcome: outcome.clone(),
        computed: Some(crate::provenance::Computed::by_this_build(
            acc.started,
            spent.cpu,
        )),
        wall_seconds: spent.wall,
        steps,
        diagnostics: storable(acc.worst),
        series: acc.series,
        snapshots: acc.snapshots,
        transition,
        knot_limits: acc.knot_limits,
    };
    match cache.store_record(&rec) {
        Ok(_) => match outcome {
            // A failed trajectory ends there: nothing will extend it.
            Outcome::Failed { error, .. } => {
                cache.remove_checkpoint(&task.key);
                TaskEnd::Failed(error)
            }
            _ => TaskEnd::Completed,
        },
        Err(e) => TaskEnd::Error(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifest::{parse, LoadOptions};
    use std::path::Path;

    fn plan() -> Plan {
        let text = "name: t\nscene:\n  length: 1\n  points: 32\n  contact_force: off\nrun:\n  duration: 2\n  transient: 1\n  realizations: 2\n  checkpoint_every: 0.5\n";
        parse(text, "t.yaml", Path::new("."), &LoadOptions::default()).unwrap()
    }

    /// All of a point's realizations before the next point's, the costliest point first (ties
    /// in plan order), realizations in index order, whatever order the tasks are given in.
    #[test]
    fn realizations_run_point_by_point_costliest_first() {
        let text = "name: t\nscene:\n  flow: L7\n  points_per_length: 32\n  contact_force: off\nrun:\n  duration: 2\n  realizations: 3\nsweep:\n  flow: [L7, L11]\n  length: [2, 8, 4]\n";
        let plan = parse(text, "t.yaml", Path::new("."), &LoadOptions::default()).unwrap();
        let lengths: Vec<f64> = plan.points.iter().map(|p| p.spec.physics.length).collect();
        assert_eq!(lengths, [2.0, 8.0, 4.0, 2.0, 8.0, 4.0]);
        // Points 1 and 4 (λ = 8) cost the same: plan order between them.
        assert_eq!(plan.points[1].task_seconds, plan.points[4].task_seconds);
        let mut tasks: Vec<usize> = (0..plan.tasks.len()).rev().collect();
        tasks.retain(|&i| i != 4); // point 1, #1: already cached
        let order: Vec<(usize, usize)> = completion_order(&plan, &tasks)
            .into_iter()
            .map(|i| (plan.tasks[i].point, plan.tasks[i].realization))
            .collect();
        let expected = [
            (1, 0),
            (1, 2),
            (4, 0),
            (4, 1),
            (4, 2),
            (2, 0),
            (2, 1),
            (2, 2),
            (5, 0),
            (5, 1),
            (5, 2),
            (0, 0),
            (0, 1),
            (0, 2),
            (3, 0),
            (3, 1),
            (3, 2),
        ];
        assert_eq!(order, expected);
    }

    #[test]
    fn a_stopped_run_stores_nothing() {
        let plan = plan();
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::new(dir.path());
        let opts = ExecOptions::new(1, true, Arc::new(AtomicBool::new(true)));
        let s = run_tasks(&plan, &cache, &[0, 1], &opts);
        assert_eq!((s.computed, s.interrupted), (0, 2));
        assert!(!cache.has_record(&plan.tasks[0].key));
    }

    /// A plan rekeyed at another version finds that version's results; computing it would
    /// store this engine's results under them, so nothing is computed.
    #[test]
    fn a_plan_keyed_at_other_numerics_computes_nothing() {
        let plan = plan().with_engine_version("knotflow-numerics-0").unwrap();
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::new(dir.path());
        let opts = ExecOptions::new(1, true, Arc::new(AtomicBool::new(false)));
        let s = run_tasks(&plan, &cache, &[0, 1], &opts);
        assert_eq!(s.computed, 0);
        assert_eq!(s.errors.len(), 1);
        assert!(
            s.errors[0].contains("keyed at engine numerics `knotflow-numerics-0`"),
            "{:?}",
            s.errors
        );
        assert!(!cache.has_record(&plan.tasks[0].key));
    }

    #[test]
    fn records_hold_the_samples_after_the_transient() {
        let plan = plan();
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::new(dir.path());
        let opts = ExecOptions::new(2, true, Arc::new(AtomicBool::new(false)));
        let s = run_tasks(&plan, &cache, &[0, 1], &opts);
        assert_eq!((s.computed, s.errors.len()), (2, 0));
        let stored = cache.load_record(&plan.tasks[1].key).unwrap().unwrap();
        // The trajectory holds every sample from t = 0; the plan reads those at t = 1, …, 2.
        assert_eq!(stored.series.len(), 9);
        assert_eq!(stored.duration, Some(2.0));
        let rec = stored.prefix(&plan.run).unwrap();
        let expected = [1.0, 1.25, 1.5, 1.75, 2.0];
        assert_eq!(rec.series.len(), expected.len());
        for (t, e) in rec.series.time.iter().zip(expected) {
            assert!((t - e).abs() < 1e-9, "{t} vs {e}");
        }
        assert_eq!(rec.seed, plan.tasks[1].seed);
        assert_eq!(rec.realization, 1);
        assert_eq!(rec.settings, plan.settings(&plan.tasks[1]));
        let last = rec.snapshots.last().unwrap();
        assert!((last.time - 2.0).abs() < 1e-9);
        assert_eq!(last.positions.len(), 32);
        // The end state stays, for a longer run to extend.
        assert!(cache.has_checkpoint(&plan.tasks[1].key));
        // Rerunning finds both in the cache.
        let again = run_tasks(&plan, &cache, &[0, 1], &opts);
        assert_eq!((again.computed, again.already_cached), (0, 2));
    }
}
