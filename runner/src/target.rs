//! Precision-targeted runs (issue 24, item 3): `run.target` asks for a relative error of P
//! instead of a count, and the runner sizes each point in rounds.
//!
//! A round is a fixed size (R realizations, each D turnover times) run through the ordinary
//! execute path. The size of round r + 1 is [`decide`]d from realizations 0..R of round r at
//! length D only, a prefix in index order, so that it depends on neither `-j` nor the order in
//! which realizations finish; and a realization's key is the one a fixed run gives its index, so
//! that target runs pool with fixed runs and with the cache. Every round lives in the cache:
//! [`standing`] replays the rounds from the first one each time, so an interrupted run, a
//! shard, `runner plan` or `runner slurm` all find the same current round.

use crate::cache::Cache;
use crate::plan::{Estimate, Plan, PointIdentity, PointSize};
use crate::record::RealizationRecord;
use crate::results::ResultsFile;
use crate::settings::{RunSettings, Target};
use engine::stats::{knot_probability, KnotSeries, Lifetimes};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fmt::Write;

/// Extend the realizations rather than add some while their analysed length is below this
/// many of the point's slower time, the mean knot lifetime or the mean time between knotting
/// episodes: each realization starts unknotted, and P from runs short against either is
/// biased low by more than the start correction can be trusted to remove.
pub const EXTEND_BELOW_LIFETIMES: f64 = 10.0;
/// A round at most doubles the realizations or their length, so that the number of rounds
/// grows as the logarithm of the budget and no round overshoots a target by much.
pub const GROWTH: f64 = 2.0;
pub use crate::settings::MIN_REALIZATIONS_TO_EXTEND;
/// Rounds replayed at most (2⁶⁴ realizations are out of reach well before).
const MAX_ROUNDS: usize = 64;

/// What a round decision sees of one point: realizations 0..R at length D.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observed {
    pub size: PointSize,
    pub transient: f64,
    pub samples_per_time: f64,
    /// The start-corrected estimate and its 95 % interval
    /// ([`engine::stats::ProbabilityEstimate::interval_95`]).
    pub p: f64,
    pub low: f64,
    pub high: f64,
    pub knotted: usize,
    /// Knotting episodes (runs of knotted samples, cut at the realizations' ends).
    pub episodes: usize,
    /// Mean duration of the knotting episodes seen (censored ones at their measured length);
    /// `None` without any.
    pub mean_lifetime: Option<f64>,
    /// Computing seconds per turnover time that these realizations took (their CPU times, or
    /// their wall times where a record has none, over the turnover times they were
    /// integrated); `None` where none was timed.
    pub seconds_per_turnover: Option<f64>,
}

impl Observed {
    /// The statistics of `records` (a point's realizations at `size`, each read at its length).
    pub fn of(size: PointSize, run: &RunSettings, records: &[RealizationRecord]) -> Self {
        let series: Vec<&KnotSeries> = records.iter().map(|r| &r.series).collect();
        let estimate = knot_probability(&series);
        let (low, high) = estimate.interval_95();
        let mut lifetimes = Lifetimes::default();
        for s in &series {
            lifetimes.extend(Lifetimes::from_series(s));
        }
        let all: Vec<f64> = lifetimes
            .complete
            .iter()
            .chain(&lifetimes.censored)
            .copied()
            .collect();
        // CPU seconds where every record measured them (the work, whatever the load), else
        // wall seconds (the work and the waits for a core).
        let reached: f64 = records.iter().map(|r| r.reached_duration()).sum();
        let cpu: Option<f64> = records
            .iter()
            .map(|r| r.computed.as_ref()?.cpu_seconds)
            .sum();
        let seconds = cpu.unwrap_or_else(|| records.iter().map(|r| r.wall_seconds).sum());
        Observed {
            size,
            transient: run.transient,
            samples_per_time: run.samples_per_time,
            p: estimate.interval.p,
            low,
            high,
            knotted: estimate.knotted,
            episodes: estimate.interval.runs,
            mean_lifetime: (!all.is_empty()).then(|| all.iter().sum::<f64>() / all.len() as f64),
            seconds_per_turnover: (seconds > 0.0 && reached > 0.0).then(|| seconds / reached),
        }
    }

    /// Half-width of the 95 % interval over the estimate it brackets; `None` when P is zero (or
    /// unmeasured): no relative precision is reached then, only an upper bound.
    pub fn relative_error(&self) -> Option<f64> {
        let e = 0.5 * (self.high - self.low) / self.p;
        (self.p > 0.0 && e.is_finite()).then_some(e)
    }
}

/// What to do with a point after a round.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Decision {
    /// Its interval is as narrow as the target asks.
    Met,
    /// Not met, and no larger round fits the budget.
    BudgetSpent,
    /// Run this size next.
    Next(PointSize),
}

/// Whether the realizations `seen` are long against the point's slower time, the mean knot
/// lifetime or the mean time between knotting episodes ([`EXTEND_BELOW_LIFETIMES`] × it), with
/// at least [`MIN_REALIZATIONS_TO_EXTEND`] of them to say so; never without an episode (nothing
/// sets the time scale then).
pub fn is_long(seen: &Observed) -> bool {
    let size = seen.size;
    let analysed = size.duration - seen.transient;
    size.realizations >= MIN_REALIZATIONS_TO_EXTEND && seen.episodes > 0 && {
        let recurrence = analysed * size.realizations as f64 / seen.episodes as f64;
        let slowest = seen.mean_lifetime.unwrap_or(0.0).max(recurrence);
        analysed >= EXTEND_BELOW_LIFETIMES * slowest
    }
}

/// The next round of a point from what its last round `seen`: at fewer than
/// [`MIN_REALIZATIONS_TO_EXTEND`] realizations add some; then extend while the realizations
/// are short against the knot lifetimes or the time between episodes (not [`is_long`]), else
/// add realizations, as many as the error's 1/√R scaling asks (at least one, at most
/// [`GROWTH`] ×); each within the budget, the other way when the preferred one does not fit
/// (while the length is not fixed).
///
/// `fixed_length`: the realizations are never lengthened again, only added — with
/// `target.extend: false`, and from the first round at which they were long ([`standing`]
/// passes it): so that once a point's realizations are long enough, its statistics grow by new
/// realizations only, which no machine has to recompute from t = 0 (compact results hold no
/// end state, and the cache may be gone). Decided from the rounds' statistics alone, never
/// from what the cache holds, so that a machine with the cache and one without count the same
/// realizations. A pure function, so that every runner that sees the same prefix decides the
/// same.
pub fn decide(target: &Target, seen: &Observed, fixed_length: bool) -> Decision {
    let error = seen.relative_error();
    if error.is_some_and(|e| e <= target.relative_error) {
        return Decision::Met;
    }
    let size = seen.size;
    let long = is_long(seen);
    // Without an episode nothing sets the time scale: extend (the start bias is the risk).
    let short = size.realizations >= MIN_REALIZATIONS_TO_EXTEND && !long;
    let wanted = error.map_or(usize::MAX, |e| {
        let ratio = e / target.relative_error;
        (size.realizations as f64 * ratio * ratio).ceil() as usize
    });
    let extend = || extended(size, target.max_turnover_times, seen.samples_per_time);
    let add = || added(size, target.max_turnover_times, wanted);
    let next = if fixed_length || long {
        add()
    } else if short {
        extend().or_else(add)
    } else {
        add().or_else(extend)
    };
    next.map_or(Decision::BudgetSpent, Decision::Next)
}

/// The same realizations [`GROWTH`] × longer, or as long as the budget allows (on the sample
/// grid); `None` if that is no longer.
fn extended(size: PointSize, budget: f64, samples_per_time: f64) -> Option<PointSize> {
    let most = budget / size.realizations as f64;
    let duration =
        ((GROWTH * size.duration).min(most) * samples_per_time + 1e-9).floor() / samples_per_time;
    (duration > size.duration).then_some(PointSize { duration, ..size })
}

/// `wanted` realizations, at least one more and at most [`GROWTH`] × as many, within the
/// budget; `None` if not even one more fits.
fn added(size: PointSize, budget: f64, wanted: usize) -> Option<PointSize> {
    let r = size.realizations;
    let fit = (budget / size.duration + 1e-9).floor() as usize;
    let most = ((GROWTH * r as f64) as usize).min(fit);
    let realizations = wanted.max(r + 1).min(most);
    (realizations > r).then_some(PointSize {
        realizations,
        ..size
    })
}

/// Where a point's target stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Standing {
    /// Its current round is not all in the cache yet.
    Running,
    Met,
    BudgetSpent,
}

/// One point's target: its current size, the round it is in (1: the first) and the
/// statistics of its last complete round.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointTarget {
    pub size: PointSize,
    pub round: usize,
    pub standing: Standing,
    pub observed: Option<Observed>,
}

/// Every point's target, replayed from the first round over the cache and the compact results
/// `results` (each realization read at its round's length). A plan without a target: `None`.
pub fn standing(
    plan: &Plan,
    cache: &Cache,
    results: Option<&ResultsFile>,
) -> Option<Vec<PointTarget>> {
    replayed_standing(plan, cache, results, true)
}

/// `plan` with each point at the furthest round the cache and `results` hold of it, without
/// the lockstep of [`standing`]: what compact results keep, so that a point run ahead of the
/// others (`runner run --only`) loses nothing when only they survive (replayed, it waits at
/// the others' round, and a later round finds its realizations). `None` without a target.
pub fn furthest_plan(plan: &Plan, cache: &Cache, results: Option<&ResultsFile>) -> Option<Plan> {
    let targets = replayed_standing(plan, cache, results, false)?;
    Some(current_plan(plan, &targets))
}

/// [`standing`], with the points in lockstep or each as far as it goes.
fn replayed_standing(
    plan: &Plan,
    cache: &Cache,
    results: Option<&ResultsFile>,
    lockstep: bool,
) -> Option<Vec<PointTarget>> {
    let target = plan.run.target.as_ref()?;
    let compact: HashMap<&str, &RealizationRecord> = results
        .map(|f| f.realizations.iter().map(|r| (r.key.as_str(), r)).collect())
        .unwrap_or_default();
    let load = |key: &str| match cache.load_record(key) {
        Ok(Some(r)) => Some(r),
        _ => compact.get(key).map(|r| (*r).clone()),
    };
    let free: Vec<PointTarget> = (0..plan.points.len())
        .map(|point| replay_point(plan, target, point, &load, None))
        .collect();
    if !lockstep {
        return Some(free);
    }
    // The rounds go in lockstep: a point that the cache holds further (pooled from another
    // manifest, or one shard's part of a round done before another's has started) waits at
    // the others' round, so that every shard of a round sees the same plan.
    let Some(round) = free
        .iter()
        .filter(|t| t.standing == Standing::Running)
        .map(|t| t.round)
        .min()
    else {
        return Some(free);
    };
    Some(
        free.into_iter()
            .enumerate()
            .map(|(point, t)| {
                if t.round > round {
                    replay_point(plan, target, point, &load, Some(round))
                } else {
                    t
                }
            })
            .collect(),
    )
}

/// One point's rounds, from the run block's size, while each is complete in `load`, and up to
/// round `last` (it is then `Running` at that round, complete or not).
fn replay_point(
    plan: &Plan,
    target: &Target,
    point: usize,
    load: &dyn Fn(&str) -> Option<RealizationRecord>,
    last: Option<usize>,
) -> PointTarget {
    let target = &target.at(&plan.points[point].coords);
    let mut size = PointSize {
        realizations: plan.run.realizations,
        duration: plan.run.duration,
    };
    let mut observed = None;
    // Once fixed, the realizations' length stays (see `decide`).
    let mut fixed_length = !target.extend;
    let identity = PointIdentity::new(
        &plan.points[point].spec,
        &plan.run.identity(plan.key_scheme),
        &plan.analysis,
        &plan.engine_version,
    );
    for round in 1..=MAX_ROUNDS {
        let mut run = plan.run_of(point);
        run.duration = size.duration;
        let records: Option<Vec<RealizationRecord>> = match &identity {
            Ok(id) => (0..size.realizations)
                .map(|i| load(&id.realization(i).0)?.prefix(&run))
                .collect(),
            Err(_) => None,
        };
        let Some(records) = records else {
            return PointTarget {
                size,
                round,
                standing: Standing::Running,
                observed,
            };
        };
        let seen = Observed::of(size, &run, &records);
        observed = Some(seen);
        let decision = decide(target, &seen, fixed_length);
        fixed_length = fixed_length || is_long(&seen);
        if last == Some(round) && matches!(decision, Decision::Next(_)) {
            return PointTarget {
                size,
                round,
                standing: Standing::Running,
                observed,
            };
        }
        match decision {
            Decision::Next(next) => size = next,
            end => {
                let standing = if end == Decision::Met {
                    Standing::Met
                } else {
                    Standing::BudgetSpent
                };
                return PointTarget {
                    size,
                    round,
                    standing,
                    observed,
                };
            }
        }
    }
    PointTarget {
        size,
        round: MAX_ROUNDS,
        standing: Standing::BudgetSpent,
        observed,
    }
}

/// `plan` with point i at `sizes[i]`: its realizations rekeyed (index i keeps its key), the
/// cost of each point and of the whole recomputed.
pub fn sized_plan(plan: &Plan, sizes: &[PointSize]) -> Plan {
    let mut sized = plan.clone();
    sized.estimate = Estimate::default();
    for (p, size) in sized.points.iter_mut().zip(sizes) {
        p.size = Some(*size);
        let mut run = plan.run.clone();
        run.duration = size.duration;
        p.task_seconds = sized
            .estimate
            .add_point(&p.spec, &run, &plan.analysis, size.realizations);
    }
    let rekeyed = crate::plan::keyed_tasks(
        &sized.points,
        &sized.run.identity(sized.key_scheme),
        sized.run.realizations,
        &sized.analysis,
        &sized.engine_version,
    );
    // The plan's own keys were built from the same settings: this cannot fail where they did not.
    sized.tasks = rekeyed.unwrap_or_default();
    sized
}

/// The plan at every point's current round: what `run` computes next and what reports show.
pub fn current_plan(plan: &Plan, targets: &[PointTarget]) -> Plan {
    let sizes: Vec<PointSize> = targets.iter().map(|t| t.size).collect();
    sized_plan(plan, &sizes)
}

/// A target plan at its current round, replayed over the cache and the compact results at
/// `results_file` (where readable: an unreadable one is refused by the command that reads it),
/// with every point's target; `None` for a plan without a target.
pub fn at_current_round(
    plan: &Plan,
    cache: &Cache,
    results_file: &std::path::Path,
) -> Option<(Plan, Vec<PointTarget>)> {
    plan.run.target.as_ref()?;
    replayed(plan, cache, readable(results_file).as_ref())
}

/// The compact results at `file`, where readable.
fn readable(file: &std::path::Path) -> Option<ResultsFile> {
    file.is_file()
        .then(|| ResultsFile::read(file).ok())
        .flatten()
}

/// `plan` at the round its points stand at, with their targets.
fn replayed(
    plan: &Plan,
    cache: &Cache,
    compact: Option<&ResultsFile>,
) -> Option<(Plan, Vec<PointTarget>)> {
    let targets = standing(plan, cache, compact)?;
    Some((current_plan(plan, &targets), targets))
}

/// [`at_current_round`] at the numerics its report shows ([`crate::gather::report_plan`]):
/// after a numerics bump, a campaign whose compact results are of an earlier version is
/// replayed at theirs, so that its report shows the rounds it ran, not this runner's first.
/// What `report` and `compare` read; `run`, `status` and `export-results` keep
/// [`at_current_round`], the rounds this runner would compute.
pub fn at_shown_round(
    plan: &Plan,
    cache: &Cache,
    results_file: &std::path::Path,
) -> Option<(Plan, Vec<PointTarget>)> {
    plan.run.target.as_ref()?;
    let compact = readable(results_file);
    let shown = crate::gather::report_plan(plan, cache, compact.as_ref()).ok()?;
    replayed(&shown, cache, compact.as_ref())
}

/// The round the plan is at: that of its running points (they go in lockstep), else the last
/// round any point ran.
pub fn current_round(targets: &[PointTarget]) -> usize {
    targets.iter().map(|t| t.round).max().unwrap_or(1)
}

/// Whether every point has met its target or spent its budget.
pub fn all_decided(targets: &[PointTarget]) -> bool {
    targets.iter().all(|t| t.standing != Standing::Running)
}

/// One point's target as the compact results and `runner run` record it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TargetSummary {
    pub point: serde_json::Map<String, serde_json::Value>,
    pub relative_error_target: f64,
    pub max_turnover_times: f64,
    pub standing: Standing,
    pub rounds: usize,
    pub realizations: usize,
    pub duration: f64,
    /// Turnover times of the point's realizations, transients included.
    pub turnover_times: f64,
    pub p: Option<f64>,
    pub interval_95: Option<[f64; 2]>,
    /// Reached relative error (`None` at P = 0).
    pub relative_error: Option<f64>,
    /// The 95 % upper bound of a point without knots.
    pub upper_bound_95: Option<f64>,
}

/// The summaries of every point (those of the last complete round's statistics).
pub fn summaries(plan: &Plan, targets: &[PointTarget]) -> Vec<TargetSummary> {
    let Some(target) = &plan.run.target else {
        return Vec::new();
    };
    plan.points
        .iter()
        .zip(targets)
        .map(|(p, t)| {
            let o = t.observed;
            TargetSummary {
                point: p.coords.clone(),
                relative_error_target: target.relative_error,
                max_turnover_times: target.budget_at(&p.coords),
                standing: t.standing,
                rounds: t.round,
                realizations: t.size.realizations,
                duration: t.size.duration,
                turnover_times: t.size.turnover_times(),
                p: o.map(|o| o.p).filter(|p| p.is_finite()),
                interval_95: o
                    .filter(|o| o.low.is_finite() && o.high.is_finite())
                    .map(|o| [o.low, o.high]),
                relative_error: o.and_then(|o| o.relative_error()),
                upper_bound_95: o.filter(|o| o.knotted == 0).map(|o| o.high),
            }
        })
        .collect()
}

/// A point as the command lines name it: its sweep coordinates.
fn point_label(p: &crate::plan::PlanPoint) -> String {
    if p.coords.is_empty() {
        "(single point)".to_string()
    } else {
        serde_json::Value::Object(p.coords.clone()).to_string()
    }
}

/// The points whose budget the target's `budget_law` raises, for the header lines: `, and
/// B at {point}, …`; empty without a law or where it raises none.
fn raised_budgets(plan: &Plan, target: &Target) -> String {
    let raised: Vec<String> = plan
        .points
        .iter()
        .map(|p| (p, target.budget_at(&p.coords)))
        .filter(|&(_, b)| b > target.max_turnover_times)
        .map(|(p, b)| format!("{b} at {}", point_label(p)))
        .collect();
    if raised.is_empty() {
        String::new()
    } else {
        format!(" ({} by run.target.budget_law)", raised.join(", "))
    }
}

/// The targets as `runner run`, `plan` and `status` print them, one line per point.
pub fn render(plan: &Plan, targets: &[PointTarget]) -> String {
    let Some(target) = &plan.run.target else {
        return String::new();
    };
    let mut out = format!(
        "target: relative error {} of P (95 % half-width / P), at most {} turnover times per point{}\n",
        target.relative_error,
        target.max_turnover_times,
        raised_budgets(plan, target)
    );
    for ((s, p), t) in summaries(plan, targets)
        .iter()
        .zip(&plan.points)
        .zip(targets)
    {
        let standing = match s.standing {
            Standing::Met => "met".to_string(),
            Standing::BudgetSpent => "budget spent".to_string(),
            Standing::Running => format!(
                "round {} of {} × {} to run",
                s.rounds, s.realizations, s.duration
            ),
        };
        // The statistics are those of the last complete round.
        let last = t.observed.map(|o| o.size);
        let stats = match (s.p, s.interval_95, s.relative_error, s.upper_bound_95) {
            (_, _, _, Some(b)) => format!("no knot: P < {} (95 %)", crate::format::sig(b)),
            (Some(p), Some([lo, hi]), e, None) => format!(
                "P = {} [{}, {}], relative error {}",
                crate::format::sig(p),
                crate::format::sig(lo),
                crate::format::sig(hi),
                e.map_or("–".into(), |e| format!("{:.3}", e))
            ),
            _ => "no statistics".into(),
        };
        let spent = last.map_or("nothing complete yet".into(), |l| {
            format!(
                "after {} × {} = {} turnover times",
                l.realizations,
                l.duration,
                crate::format::sig(l.turnover_times())
            )
        });
        let _ = writeln!(out, "  {}: {standing}; {spent}: {stats}", point_label(p),);
    }
    out
}

/// Turnover times a point needs for `target`, from what `seen` measured on `spent` turnover
/// times: the interval narrows as 1/√T whether realizations are added or extended, so
/// T = spent × (error / target)², at least what is spent and at most the budget; the budget
/// where no relative error is measured (P = 0: only a bound is reached).
/// Also returns the uncapped need (`None` without a relative error).
pub fn turnover_times_needed(
    target: &Target,
    seen: Option<&Observed>,
    spent: f64,
) -> (f64, Option<f64>) {
    let needed = seen
        .and_then(Observed::relative_error)
        .map(|e| (spent * (e / target.relative_error).powi(2)).max(spent));
    let capped = needed
        .unwrap_or(target.max_turnover_times)
        .min(target.max_turnover_times);
    (capped, needed)
}

/// The statistics of a committed results file's realizations of `plan`'s point `point`,
/// whatever their key (another numerics version, or format 1 with its own seeds and length):
/// a pilot for an estimate, never realizations of the plan.
fn committed_pilot(plan: &Plan, point: usize, file: &ResultsFile) -> Option<Observed> {
    let spec = serde_json::to_value(&plan.points[point].spec).ok()?;
    let records: Vec<RealizationRecord> = file
        .realizations
        .iter()
        .filter(|r| r.settings.run.samples_per_time == plan.run.samples_per_time)
        .filter(|r| serde_json::to_value(&r.settings.scene).ok().as_ref() == Some(&spec))
        .cloned()
        .collect();
    let first = records.first()?;
    let size = PointSize {
        realizations: records.len(),
        duration: first.simulated_duration(),
    };
    let mut run = plan.run_of(point);
    run.transient = first.settings.run.transient.unwrap_or(run.transient);
    Some(Observed::of(size, &run, &records))
}

/// `runner plan`'s estimate of a target plan, one line per point: the turnover times each
/// point needs ([`turnover_times_needed`]) and their CPU by the cost model, from the point's
/// last complete round in the cache (or compact results), else from the realizations of the
/// same scene in `committed`, else the budget (the cost model alone knows no P).
pub fn estimate(
    plan: &Plan,
    targets: &[PointTarget],
    committed: Option<(&str, &ResultsFile)>,
) -> String {
    let Some(target) = &plan.run.target else {
        return String::new();
    };
    let mut out = format!(
        "estimate of the target (relative error {}, at most {} turnover times per point{}):\n",
        target.relative_error,
        target.max_turnover_times,
        raised_budgets(plan, target)
    );
    let mut total = (0.0, 0.0);
    for (i, (p, t)) in plan.points.iter().zip(targets).enumerate() {
        let pilot = committed.and_then(|(name, f)| Some((name, committed_pilot(plan, i, f)?)));
        let (seen, spent, source) = match (t.observed, &pilot) {
            (Some(o), _) => (
                Some(o),
                o.size.turnover_times(),
                format!("cache pilot {} × {}", o.size.realizations, o.size.duration),
            ),
            (None, Some((name, o))) => (
                Some(*o),
                o.size.turnover_times(),
                format!(
                    "committed pilot {name}: {} × {}",
                    o.size.realizations, o.size.duration
                ),
            ),
            (None, None) => (None, 0.0, "no pilot: the budget".into()),
        };
        let point_target = target.at(&p.coords);
        let (needed, uncapped) = turnover_times_needed(&point_target, seen.as_ref(), spent);
        let capped = match uncapped {
            Some(u) if u > needed => {
                format!(" (the budget; the target needs ~{})", crate::format::sig(u))
            }
            _ => String::new(),
        };
        // CPU per turnover time as the pilot measured it (the cost model's constants date from
        // an older engine and miss fixed per-sample costs at small N), else the cost model's
        // (`plan` is at its first round).
        let (per_turnover, rate) = match seen.and_then(|o| o.seconds_per_turnover) {
            Some(s) => (s, "CPU at the pilot's rate"),
            None => (p.task_seconds / plan.run.duration, "CPU by the cost model"),
        };
        let cpu = needed * per_turnover;
        total = (total.0 + needed, total.1 + cpu);
        let measured = match seen.and_then(|o| o.relative_error().map(|e| (o.p, e))) {
            Some((p, e)) => format!("P = {}, relative error {:.3}", crate::format::sig(p), e),
            None if seen.is_some() => "no knot in the pilot".into(),
            None => "no P known".into(),
        };
        let _ = writeln!(
            out,
            "  {}: {} turnover times{capped}, {} {rate} ({source}; {measured})",
            point_label(p),
            crate::format::sig(needed),
            crate::format::format_seconds(cpu),
        );
    }
    let _ = writeln!(
        out,
        "  total: {} turnover times, {} CPU (at the pilots' rates, else by the cost model)",
        crate::format::sig(total.0),
        crate::format::format_seconds(total.1)
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const TARGET: Target = Target {
        relative_error: 0.2,
        max_turnover_times: 10_000.0,
        extend: true,
        budget_law: None,
    };

    fn seen(realizations: usize, duration: f64, p: f64, half: f64, life: Option<f64>) -> Observed {
        Observed {
            size: PointSize {
                realizations,
                duration,
            },
            transient: 10.0,
            samples_per_time: 4.0,
            p,
            low: p - half,
            high: p + half,
            knotted: if p > 0.0 { 100 } else { 0 },
            episodes: if p > 0.0 { 200 } else { 0 },
            mean_lifetime: life,
            seconds_per_turnover: None,
        }
    }

    fn next(d: Decision) -> (usize, f64) {
        match d {
            Decision::Next(s) => (s.realizations, s.duration),
            other => panic!("expected a next round, got {other:?}"),
        }
    }

    #[test]
    fn a_narrow_enough_interval_meets_the_target() {
        assert_eq!(
            decide(&TARGET, &seen(4, 100.0, 0.1, 0.019, Some(1.0)), false),
            Decision::Met
        );
        // Just wider than asked: not met.
        assert_ne!(
            decide(&TARGET, &seen(4, 100.0, 0.1, 0.021, Some(1.0)), false),
            Decision::Met
        );
    }

    /// Runs short against the lifetimes are extended, at most doubled; long ones get more
    /// realizations, as many as 1/√R asks but at most twice as many.
    #[test]
    fn short_runs_are_extended_long_ones_multiplied() {
        // Analysed 90 < 10 × 20: extend (at 8 realizations; at 4 realizations are added first).
        assert_eq!(
            next(decide(
                &TARGET,
                &seen(8, 100.0, 0.1, 0.05, Some(20.0)),
                false
            )),
            (8, 200.0)
        );
        assert_eq!(
            next(decide(
                &TARGET,
                &seen(4, 100.0, 0.1, 0.05, Some(20.0)),
                false
            )),
            (8, 100.0)
        );
        // Error 0.25 vs 0.2: (0.25/0.2)² × 4 = 6.25 → 7 realizations.
        assert_eq!(
            next(decide(
                &TARGET,
                &seen(4, 100.0, 0.1, 0.025, Some(1.0)),
                false
            )),
            (7, 100.0)
        );
        // Far from the target: at most doubled.
        assert_eq!(
            next(decide(
                &TARGET,
                &seen(4, 100.0, 0.1, 0.09, Some(1.0)),
                false
            )),
            (8, 100.0)
        );
        // Short-lived knots, but few episodes: 720 analysed turnover times over 8 episodes
        // is one per 90, and 90 < 10 × 90: extend.
        let rare = Observed {
            episodes: 8,
            ..seen(8, 100.0, 0.1, 0.09, Some(1.0))
        };
        assert_eq!(next(decide(&TARGET, &rare, false)), (8, 200.0));
    }

    /// The budget caps a round, the other way is taken when one does not fit, and a point
    /// that fits no larger round has spent its budget.
    #[test]
    fn the_budget_caps_every_round() {
        let tight = Target {
            max_turnover_times: 1000.0,
            ..TARGET
        };
        // 8 × 100 spent: 10 realizations fit, not 16.
        assert_eq!(
            next(decide(&tight, &seen(8, 100.0, 0.1, 0.09, Some(1.0)), false)),
            (10, 100.0)
        );
        // Extending 8 × 100 → 8 × 125 (the budget over 8, on the sample grid).
        assert_eq!(
            next(decide(
                &tight,
                &seen(8, 100.0, 0.1, 0.09, Some(50.0)),
                false
            )),
            (8, 125.0)
        );
        // 10 × 100 is the whole budget: spent, knots or none.
        assert_eq!(
            decide(&tight, &seen(10, 100.0, 0.1, 0.09, Some(50.0)), false),
            Decision::BudgetSpent
        );
        assert_eq!(
            decide(&tight, &seen(10, 100.0, 0.0, 0.003, None), false),
            Decision::BudgetSpent
        );
    }

    /// A fixed length (`extend: false`, or realizations once long) only ever adds
    /// realizations: a short round adds instead of extending, and a long one that no more
    /// realizations fit has spent its budget rather than lengthening them.
    #[test]
    fn a_fixed_length_only_adds_realizations() {
        // Short (90 < 10 × 20): extended when free, added (as 1/√R asks, at most 2 ×) when fixed.
        let short = seen(8, 100.0, 0.1, 0.05, Some(20.0));
        assert_eq!(next(decide(&TARGET, &short, false)), (8, 200.0));
        assert_eq!(next(decide(&TARGET, &short, true)), (16, 100.0));
        // Long (90 ≥ 10 × 4.5), 10 × 100 of a budget of 1050: no realization more fits, and
        // the 50 turnover times left do not lengthen them.
        let tight = Target {
            max_turnover_times: 1050.0,
            ..TARGET
        };
        let long = seen(10, 100.0, 0.1, 0.09, Some(1.0));
        assert!(is_long(&long) && !is_long(&short));
        assert_eq!(decide(&tight, &long, false), Decision::BudgetSpent);
        // Without an episode nothing is long.
        assert!(!is_long(&seen(16, 100.0, 0.0, 0.001, None)));
    }

    /// The need scales as the error squared, capped at the budget; at P = 0 it is the budget.
    #[test]
    fn the_estimate_scales_the_pilot_by_the_error_squared() {
        let pilot = seen(4, 100.0, 0.1, 0.04, Some(1.0));
        // Error 0.4 against 0.2 on 400 turnover times: 4 × 400.
        let (t, u) = turnover_times_needed(&TARGET, Some(&pilot), 400.0);
        assert!((t - 1600.0).abs() < 1e-9 && u == Some(t), "{t} {u:?}");
        let tight = Target {
            max_turnover_times: 1000.0,
            ..TARGET
        };
        assert_eq!(turnover_times_needed(&tight, Some(&pilot), 400.0).0, 1000.0);
        let none = seen(4, 100.0, 0.0, 0.01, None);
        assert_eq!(
            turnover_times_needed(&TARGET, Some(&none), 400.0),
            (10_000.0, None)
        );
        assert_eq!(turnover_times_needed(&TARGET, None, 0.0), (10_000.0, None));
    }

    /// Without a knot no relative error is reached, nor a time scale: once there are enough
    /// realizations they are extended, doubling, up to the budget.
    #[test]
    fn a_point_without_knots_grows_to_its_budget() {
        let o = seen(8, 100.0, 0.0, 0.001, None);
        assert_eq!(o.relative_error(), None);
        assert_eq!(next(decide(&TARGET, &o, false)), (8, 200.0));
        assert_eq!(
            next(decide(&TARGET, &seen(2, 100.0, 0.0, 0.001, None), false)),
            (4, 100.0)
        );
        // NaN (no samples at all) is no relative error either.
        assert_eq!(seen(4, 100.0, f64::NAN, 0.1, None).relative_error(), None);
    }
}
