//! `runner plan` and `runner status`: what a manifest would run, and how far the cache is,
//! per parameter point: completed, failed, running (a live claim), stale claims (their holder
//! died: the next runner takes them over), paused (a checkpoint and no claim) and missing.

use crate::cache::result_digest;
use crate::cache::Cache;
use crate::format::{format_bytes, format_seconds};
use crate::lease::{host_name, inspect, LeaseConfig, LeaseState};
use crate::plan::{Plan, PlanPoint};
use crate::scan::scan;
use crate::shard::{partition, ShardSpec};
use std::collections::{BTreeMap, HashMap, HashSet};
use std::fmt::Write;

pub(crate) fn coords_label(p: &PlanPoint) -> String {
    if p.coords.is_empty() {
        "(single point)".to_string()
    } else {
        serde_json::Value::Object(p.coords.clone()).to_string()
    }
}

/// `runner plan`: the plan, what is cached and the cost of the rest (of one shard, if given).
/// A realization whose key is in `held` (the compact results' keys) counts as cached: `run`
/// does not compute it again. `target_round`: the round a plan with a target is at (its
/// points are then sized by the target, not by the run block).
pub fn plan_summary(
    plan: &Plan,
    cache: &Cache,
    held: &HashSet<String>,
    jobs: usize,
    shard: Option<ShardSpec>,
    target_round: Option<usize>,
) -> String {
    let scan = scan(plan, cache, |_, _| ());
    let in_shard = shard_members(plan, shard);
    let mut out = plan_header(plan, target_round);
    let in_cache: Vec<bool> = scan.records.iter().map(Option::is_some).collect();
    let mut tally = PlanTally::default();
    for (pi, p) in plan.points.iter().enumerate() {
        let PointTally { total, cached } =
            tally.add_point(plan, cache, held, &in_cache, &in_shard, pi);
        if total == 0 {
            continue;
        }
        let _ = writeln!(
            out,
            "  {}: N = {}, ~{} per realization, {cached}/{total} cached",
            coords_label(p),
            p.spec.numerics.points,
            format_seconds(p.task_seconds)
        );
    }
    out.push_str(&tally.total_line(plan, jobs, shard));
    for c in &scan.corrupt {
        let _ = writeln!(out, "warning: {c}");
    }
    out
}

/// Whether each task of `plan` is in `shard` (all of them without one).
fn shard_members(plan: &Plan, shard: Option<ShardSpec>) -> Vec<bool> {
    match shard {
        Some(s) => partition(plan, s.count)
            .0
            .iter()
            .map(|&i| i == s.index)
            .collect(),
        None => vec![true; plan.tasks.len()],
    }
}

/// The plan's name and its run block.
fn plan_header(plan: &Plan, target_round: Option<usize>) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} — {} (profile {})",
        plan.name, plan.title, plan.profile
    );
    if let Some(round) = target_round {
        // The run block's duration and count are only the first round's size.
        let _ = writeln!(
            out,
            "run: precision target, round {round} (each point's realizations and duration under `target:`), transient {}{}, {} samples per turnover time, checkpoint every {}",
            plan.run.transient, later_transients(plan), plan.run.samples_per_time, plan.run.checkpoint_every
        );
        return out;
    }
    let _ = writeln!(
        out,
        "run: duration {} (transient {}{}), {} samples per turnover time, {} realizations per point, checkpoint every {}",
        plan.run.duration, plan.run.transient, later_transients(plan), plan.run.samples_per_time, plan.run.realizations, plan.run.checkpoint_every
    );
    out
}

/// `; 500 at {"length":12}, … by run.transient_law` for the points read from later than
/// `run.transient`; empty without any.
fn later_transients(plan: &Plan) -> String {
    let later: Vec<String> = (0..plan.points.len())
        .map(|i| (i, plan.run_of(i).transient))
        .filter(|&(_, t)| t > plan.run.transient)
        .map(|(i, t)| {
            format!(
                "{t} at {}",
                serde_json::Value::Object(plan.points[i].coords.clone())
            )
        })
        .collect();
    if later.is_empty() {
        String::new()
    } else {
        format!("; {} by run.transient_law", later.join(", "))
    }
}

/// Core-seconds left of one realization of point `pi` whose computation resumes at `from`
/// (turnover times; 0 without a checkpoint): the part of its run still to integrate, against
/// the point's own length (a precision target lengthens points past the run block's).
pub fn work_left(plan: &Plan, pi: usize, from: f64) -> f64 {
    let duration = plan.run_of(pi).duration;
    let left = (1.0 - from / duration).clamp(0.0, 1.0);
    plan.points[pi].task_seconds * left
}

/// One point's realizations in the shard, and how many of them are cached.
struct PointTally {
    total: usize,
    cached: usize,
}

/// What `runner plan` adds up over the points: realizations planned and cached, and the
/// CPU seconds of the rest.
#[derive(Default)]
struct PlanTally {
    planned: usize,
    cached: usize,
    /// Of `cached`: held only in the compact results.
    compact: usize,
    /// Of those to run: resumed from a checkpoint.
    extended: usize,
    pending_seconds: f64,
}

impl PlanTally {
    /// Counts point `pi`'s tasks in the shard (`in_cache`: whether the cache holds each task).
    fn add_point(
        &mut self,
        plan: &Plan,
        cache: &Cache,
        held: &HashSet<String>,
        in_cache: &[bool],
        in_shard: &[bool],
        pi: usize,
    ) -> PointTally {
        let (mut total, mut here) = (0, 0);
        for (i, t) in plan.tasks.iter().enumerate() {
            if t.point != pi || !in_shard[i] {
                continue;
            }
            total += 1;
            let only_compact = !in_cache[i] && held.contains(&t.key);
            let done = in_cache[i] || only_compact;
            here += usize::from(done);
            self.compact += usize::from(only_compact);
            if !done {
                // A checkpoint (a stopped run, or a shorter trajectory's end state) is
                // where the computation resumes: only the rest costs.
                let from = cache.load_checkpoint(&t.key).map_or(0.0, |c| c.last_time);
                self.extended += usize::from(from > 0.0);
                self.pending_seconds += work_left(plan, pi, from);
            }
        }
        self.planned += total;
        self.cached += here;
        PointTally {
            total,
            cached: here,
        }
    }

    /// The `total:` line: counts, the CPU and wall estimate, the cache size.
    fn total_line(&self, plan: &Plan, jobs: usize, shard: Option<ShardSpec>) -> String {
        let of_shard = shard.map_or(String::new(), |s| format!(" in shard {s}"));
        let in_compact = if self.compact > 0 {
            format!(" ({} of them only in the compact results)", self.compact)
        } else {
            String::new()
        };
        let resumed = if self.extended > 0 {
            format!(
                " ({} of them resumed or extended from their checkpoints)",
                self.extended
            )
        } else {
            String::new()
        };
        format!(
            "total: {} realizations{of_shard}, {} cached{in_compact}, {} to run{resumed}; estimated {} of CPU, ~{} wall on {jobs} cores; cache of the whole plan ~{}\n",
            self.planned,
            self.cached,
            self.planned - self.cached,
            format_seconds(self.pending_seconds),
            format_seconds(self.pending_seconds / jobs as f64),
            format_bytes(plan.estimate.cache_bytes)
        )
    }
}

/// Counts of one parameter point (or of the whole plan).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    pub completed: usize,
    pub failed: usize,
    /// Live claims: a runner is computing them now.
    pub running: usize,
    /// Claims whose holder stopped refreshing them.
    pub stale: usize,
    /// A checkpoint and no claim: a stopped run, resumed by the next runner.
    pub paused: usize,
    pub missing: usize,
    /// Of `completed` and `failed`: held only in the compact results (as `run` counts them).
    pub compact: usize,
}

impl Counts {
    fn add(&mut self, o: &Counts) {
        self.completed += o.completed;
        self.failed += o.failed;
        self.running += o.running;
        self.stale += o.stale;
        self.paused += o.paused;
        self.missing += o.missing;
        self.compact += o.compact;
    }
}

impl std::fmt::Display for Counts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} completed, {} failed, {} running, {} stale claims, {} paused, {} missing",
            self.completed, self.failed, self.running, self.stale, self.paused, self.missing
        )?;
        if self.compact > 0 {
            write!(
                f,
                " ({} of the completed and failed only in the compact results)",
                self.compact
            )?;
        }
        Ok(())
    }
}

/// The state of a plan in a cache.
pub struct Status {
    pub points: Vec<(String, Counts)>,
    pub total: Counts,
    /// Live claims per holder (`host pid`).
    pub holders: BTreeMap<String, usize>,
    /// `key digest` per task, when asked for (`-` for missing ones).
    pub hashes: Option<Vec<String>>,
    pub warnings: Vec<String>,
}

/// Reads the state of every task of `plan` from `cache` (records, then the compact results'
/// realizations in `held`, key → completed, then leases, then checkpoints): a realization held
/// only in the compact results is done, as `run` and `plan` count it. `hashes`: also each
/// cache record's result digest.
pub fn status(
    plan: &Plan,
    cache: &Cache,
    held: &HashMap<String, bool>,
    lease: &LeaseConfig,
    hashes: bool,
) -> Status {
    let scan = scan(plan, cache, |_, r| {
        let digest = hashes.then(|| result_digest(&r));
        (r.outcome.is_complete(), digest)
    });
    let host = host_name();
    let mut points = vec![Counts::default(); plan.points.len()];
    let mut holders = BTreeMap::new();
    for (t, r) in plan.tasks.iter().zip(&scan.records) {
        let c = &mut points[t.point];
        match r {
            Some((true, _)) => c.completed += 1,
            Some(_) => c.failed += 1,
            None if held.contains_key(&t.key) => {
                c.compact += 1;
                if held[&t.key] {
                    c.completed += 1
                } else {
                    c.failed += 1
                }
            }
            None => match inspect(cache, &t.key, lease, &host) {
                Some(LeaseState::Live(l)) => {
                    c.running += 1;
                    *holders
                        .entry(format!("{} pid {}", l.host, l.pid))
                        .or_insert(0) += 1;
                }
                Some(LeaseState::Stale(_)) => c.stale += 1,
                None if cache.has_checkpoint(&t.key) => c.paused += 1,
                None => c.missing += 1,
            },
        }
    }
    let mut total = Counts::default();
    for c in &points {
        total.add(c);
    }
    let hashes = hashes.then(|| {
        plan.tasks
            .iter()
            .zip(&scan.records)
            .map(|(t, r)| {
                let d = r.as_ref().and_then(|(_, d)| d.clone());
                format!("{} {}", t.key, d.unwrap_or_else(|| "-".into()))
            })
            .collect()
    });
    let mut warnings = scan.corrupt;
    warnings.extend(scan.io_errors);
    Status {
        points: plan.points.iter().map(coords_label).zip(points).collect(),
        total,
        holders,
        hashes,
        warnings,
    }
}

impl Status {
    pub fn render(&self, plan: &Plan, cache: &Cache) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{} (profile {}), cache {}",
            plan.name,
            plan.profile,
            cache.dir().display()
        );
        for (label, c) in &self.points {
            let _ = writeln!(out, "  {label}: {c}");
        }
        let _ = writeln!(out, "total: {} of {}", self.total, plan.tasks.len());
        for (holder, n) in &self.holders {
            let _ = writeln!(out, "running on {holder}: {n}");
        }
        for w in &self.warnings {
            let _ = writeln!(out, "warning: {w}");
        }
        for h in self.hashes.iter().flatten() {
            let _ = writeln!(out, "{h}");
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifest::{parse, LoadOptions};
    use crate::plan::PointSize;
    use std::path::Path;

    #[test]
    fn the_header_names_the_points_read_from_a_later_transient() {
        let text = "name: t\nscene:\n  points: 32\n  contact_force: off\nrun:\n  duration: 2\n  transient: 0.5\n  transient_law: {by: length, points: [[1, 0.25], [1.5, 1.5]]}\nsweep:\n  length: [1, 1.25, 1.5]\n";
        let plan = parse(text, "t.yaml", Path::new("."), &LoadOptions::default()).unwrap();
        let header = plan_header(&plan, None);
        assert!(
            header.contains(r#"(transient 0.5; 0.875 at {"length":1.25}, 1.5 at {"length":1.5} by run.transient_law)"#),
            "{header}"
        );
        let plain = text.replace(
            "  transient_law: {by: length, points: [[1, 0.25], [1.5, 1.5]]}\n",
            "",
        );
        let plan = parse(&plain, "t.yaml", Path::new("."), &LoadOptions::default()).unwrap();
        assert!(plan_header(&plan, None).contains("(transient 0.5),"));
    }

    /// A target's round that lengthens a point past the run block's duration costs the turnover
    /// times it adds: the rest of the point's own length, not of the first round's (issue 24).
    #[test]
    fn an_extended_point_costs_the_turnover_times_it_adds() {
        let text = "name: t\nscene:\n  flow: L7\n  points: 64\n  contact_force: off\nrun:\n  duration: 100\n  realizations: 8\n  target: {relative_error: 0.2, max_turnover_times: 10000}\nsweep:\n  length: [2, 4]\n";
        let base = parse(text, "t.yaml", Path::new("."), &LoadOptions::default()).unwrap();
        let size = |duration| PointSize {
            realizations: 8,
            duration,
        };
        // Point 0 lengthened from 100 to 200, then to 400; point 1 still at 100.
        for (from, to) in [(100.0, 200.0), (200.0, 400.0)] {
            let plan = crate::target::sized_plan(&base, &[size(to), size(100.0)]);
            let fresh = work_left(&plan, 0, 0.0);
            let extension = work_left(&plan, 0, from);
            assert!(extension > 0.0, "{extension}");
            // Half of the run is left: half its cost.
            assert!(
                (extension - 0.5 * fresh).abs() < 1e-12 * fresh,
                "{extension} {fresh}"
            );
            // Proportional to the turnover times added, at the cost model's rate per turnover
            // time (its knot analysis aside).
            let per_turnover = plan.points[0].task_seconds / to;
            assert!((extension / (to - from) - per_turnover).abs() < 1e-12 * per_turnover);
        }
        // A point at its first round's length and a finished realization cost what they did.
        let plan = crate::target::sized_plan(&base, &[size(200.0), size(100.0)]);
        assert_eq!(work_left(&plan, 1, 0.0), plan.points[1].task_seconds);
        assert_eq!(work_left(&plan, 1, 100.0), 0.0);
    }
}
