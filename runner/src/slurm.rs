//! `runner slurm`: an sbatch script for a job array, one task per shard, each task running
//! `runner run --shard $SLURM_ARRAY_TASK_ID/N --jobs $SLURM_CPUS_PER_TASK` on the shared cache.
//!
//! The time limit comes from the plan's estimate: the largest shard's core-seconds spread over
//! the task's cores (Graham's bound for list scheduling, load/c + (1 − 1/c)·largest
//! realization), times [`TIME_MARGIN`], plus [`TIME_FLOOR_S`] for start-up. Two minutes before
//! the limit Slurm sends SIGINT (`--signal=B:INT@120`), and before a preemption SIGTERM: the
//! runner stops cleanly, keeping its checkpoints and releasing its claims, and a requeued
//! (`--requeue`) or resubmitted task skips what is cached and resumes the rest.

use crate::format::{format_bytes, format_seconds};
use crate::plan::Plan;
use crate::shard::partition;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Safety factor on the estimated wall time: the cost model was measured on one machine, and
/// cluster cores differ (and share memory bandwidth).
pub const TIME_MARGIN: f64 = 1.5;
/// Added to every limit: start-up, plan building, cache scan.
pub const TIME_FLOOR_S: f64 = 600.0;
/// Each core's memory: the estimate times this, plus a base for the process.
pub const MEMORY_MARGIN: f64 = 2.0;
pub const MEMORY_BASE_MIB: f64 = 256.0;
/// Target wall time per task when `--shards` is not given.
pub const DEFAULT_TASK_HOURS: f64 = 8.0;

#[derive(Debug, thiserror::Error)]
pub enum SlurmError {
    #[error("`--time {0}`: expected minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS (Slurm's formats)")]
    BadTime(String),
    #[error("`--{0}` must be at least 1")]
    Zero(&'static str),
    #[error("`--partition {0}`: a Slurm partition name has no spaces or quotes")]
    BadPartition(String),
    #[error("{0}: {1}")]
    Io(PathBuf, std::io::Error),
    #[error("cannot run sbatch: {0} (is Slurm installed here? The script is written: submit it with `sbatch` on a login node)")]
    NoSbatch(std::io::Error),
    #[error("sbatch failed ({status}): {stderr}")]
    Sbatch { status: String, stderr: String },
}

/// What the script runs and where.
#[derive(Clone, Debug)]
pub struct SlurmOptions {
    /// `None`: enough shards for about [`DEFAULT_TASK_HOURS`] per task.
    pub shards: Option<usize>,
    pub partition: Option<String>,
    /// A Slurm time limit; `None`: from the estimate.
    pub time: Option<String>,
    pub cpus_per_task: usize,
    /// At most this many tasks at once (`--array=0-N%K`).
    pub array_limit: Option<usize>,
    /// Absolute paths, as the compute nodes see them.
    pub runner: PathBuf,
    pub manifest: PathBuf,
    pub cache_dir: PathBuf,
    pub workdir: PathBuf,
    pub log_dir: PathBuf,
    /// Passed on to `runner run --lease-timeout`.
    pub lease_timeout_s: u64,
    /// The command line that wrote the script (a comment at its top).
    pub command_line: String,
    /// Points of a precision-targeted plan already decided (target met or budget spent),
    /// indices into `plan.points`: their realizations are all done, so the array's time limit
    /// and default shard count leave their work out.
    pub decided_points: Vec<usize>,
}

/// Seconds → Slurm's `D-HH:MM:SS`, rounded up to whole minutes.
pub fn format_time(seconds: f64) -> String {
    let total = (seconds.max(60.0) / 60.0).ceil() as u64 * 60;
    let (d, h, m) = (total / 86400, total % 86400 / 3600, total % 3600 / 60);
    format!("{d}-{h:02}:{m:02}:00")
}

/// Parses Slurm's time formats into seconds (so that a typo fails here, not at sbatch).
pub fn parse_time(s: &str) -> Result<u64, SlurmError> {
    let bad = || SlurmError::BadTime(s.to_string());
    let num = |x: &str| -> Result<u64, SlurmError> {
        if x.is_empty() || !x.chars().all(|c| c.is_ascii_digit()) {
            return Err(bad());
        }
        x.parse().map_err(|_| bad())
    };
    let (days, rest) = match s.split_once('-') {
        Some((d, r)) => (Some(num(d)?), r),
        None => (None, s),
    };
    let parts: Vec<u64> = rest.split(':').map(num).collect::<Result<_, _>>()?;
    let secs = match (days, parts.as_slice()) {
        (None, [m]) => m * 60,
        (None, [m, s]) => m * 60 + s,
        (None, [h, m, s]) => h * 3600 + m * 60 + s,
        (Some(d), [h]) => d * 86400 + h * 3600,
        (Some(d), [h, m]) => d * 86400 + h * 3600 + m * 60,
        (Some(d), [h, m, s]) => d * 86400 + h * 3600 + m * 60 + s,
        _ => return Err(bad()),
    };
    if secs == 0 {
        return Err(bad());
    }
    Ok(secs)
}

/// The estimated core-seconds of each task of `plan` (in plan order) that the array computes:
/// the cost model's, and none for the tasks of the `decided` points.
pub fn task_work(plan: &Plan, decided: &[usize]) -> Vec<f64> {
    plan.tasks
        .iter()
        .map(|t| {
            if decided.contains(&t.point) {
                0.0
            } else {
                plan.points[t.point].task_seconds
            }
        })
        .collect()
}

/// The number of shards used for `opts` (given, or from [`DEFAULT_TASK_HOURS`] of the work
/// left).
pub fn shard_count(plan: &Plan, opts: &SlurmOptions) -> usize {
    let per_task = DEFAULT_TASK_HOURS * 3600.0 * opts.cpus_per_task as f64;
    let work: f64 = task_work(plan, &opts.decided_points).iter().sum();
    opts.shards
        .unwrap_or_else(|| (work / per_task).ceil() as usize)
        .clamp(1, plan.tasks.len().max(1))
}

/// The estimated wall time of the slowest array task (seconds), before the margin: each
/// shard of `runner run --shard`'s partition holds the `work` of its tasks ([`task_work`]).
pub fn slowest_task_seconds(plan: &Plan, shards: usize, cpus: usize, work: &[f64]) -> f64 {
    let (shard_of, _) = partition(plan, shards);
    let c = cpus.max(1) as f64;
    let count = shard_of.iter().max().map_or(1, |s| s + 1);
    let mut loads = vec![0.0f64; count];
    let mut largest = vec![0.0f64; count];
    for (i, &s) in shard_of.iter().enumerate() {
        loads[s] += work[i];
        largest[s] = largest[s].max(work[i]);
    }
    loads
        .iter()
        .zip(&largest)
        .map(|(l, p)| l / c + (1.0 - 1.0 / c) * p)
        .fold(0.0, f64::max)
}

/// A value quoted for bash.
fn quote(p: &Path) -> String {
    let s = p.display().to_string();
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// The sbatch script.
/// Long because it writes the script top to bottom, in the order sbatch reads it.
pub fn script(plan: &Plan, opts: &SlurmOptions) -> Result<String, SlurmError> {
    for (name, v) in [
        ("cpus-per-task", Some(opts.cpus_per_task)),
        ("array-limit", opts.array_limit),
        ("shards", opts.shards),
    ] {
        if v == Some(0) {
            return Err(SlurmError::Zero(name));
        }
    }
    if let Some(p) = &opts.partition {
        if p.is_empty() || p.contains(|c: char| c.is_whitespace() || c == '\'' || c == '"') {
            return Err(SlurmError::BadPartition(p.clone()));
        }
    }
    let shards = shard_count(plan, opts);
    let cpus = opts.cpus_per_task;
    let work = task_work(plan, &opts.decided_points);
    let slowest = slowest_task_seconds(plan, shards, cpus, &work);
    let limit = match &opts.time {
        Some(t) => format_time(parse_time(t)? as f64),
        None => format_time(slowest * TIME_MARGIN + TIME_FLOOR_S),
    };
    let mem_mib =
        (plan.estimate.max_task_bytes / 1048576.0 * MEMORY_MARGIN + MEMORY_BASE_MIB).ceil();
    let job = format!("knotflow-{}-{}", plan.name, plan.profile);
    let mut s = String::new();
    let _ = writeln!(s, "#!/bin/bash");
    let _ = writeln!(s, "# Written by: {}", opts.command_line);
    let _ = writeln!(
        s,
        "# Plan: {} realizations, estimated {} of CPU ({} per realization at most).",
        plan.tasks.len(),
        format_seconds(plan.estimate.core_seconds),
        format_seconds(plan.estimate.max_task_seconds)
    );
    if !opts.decided_points.is_empty() {
        let _ = writeln!(
            s,
            "# {} point(s) already met their target or spent their budget: their realizations are done, and the limit counts only the others' ({} of CPU).",
            opts.decided_points.len(),
            format_seconds(work.iter().sum())
        );
    }
    let _ = writeln!(
        s,
        "# {shards} shards balanced by estimated cost; the slowest takes ~{} on {cpus} core(s);",
        format_seconds(slowest)
    );
    match &opts.time {
        Some(_) => {
            let _ = writeln!(s, "# time limit as given with --time.");
        }
        None => {
            let _ = writeln!(
                s,
                "# time limit = {TIME_MARGIN} x that + {} min. Memory: ~{} per realization, x{MEMORY_MARGIN} + {MEMORY_BASE_MIB} MiB.",
                TIME_FLOOR_S / 60.0,
                format_bytes(plan.estimate.max_task_bytes)
            );
        }
    }
    let _ = writeln!(s, "# A task that hits its limit, is preempted or fails can be resubmitted (all: `sbatch THIS`,");
    let _ = writeln!(s, "# some: `sbatch --array=3,17 THIS`): cached realizations are skipped, interrupted ones resume");
    let _ = writeln!(
        s,
        "# from their checkpoints, and claims of dead tasks are taken over. When all are done:"
    );
    let _ = writeln!(
        s,
        "#   {} report {} --profile {} --cache-dir {}",
        quote(&opts.runner),
        quote(&opts.manifest),
        plan.profile,
        quote(&opts.cache_dir)
    );
    let _ = writeln!(s, "#SBATCH --job-name={job}");
    let limit_suffix = opts.array_limit.map_or(String::new(), |k| format!("%{k}"));
    let _ = writeln!(s, "#SBATCH --array=0-{}{limit_suffix}", shards - 1);
    let _ = writeln!(s, "#SBATCH --ntasks=1");
    let _ = writeln!(s, "#SBATCH --cpus-per-task={cpus}");
    let _ = writeln!(s, "#SBATCH --mem-per-cpu={mem_mib}M");
    let _ = writeln!(s, "#SBATCH --time={limit}");
    if let Some(p) = &opts.partition {
        let _ = writeln!(s, "#SBATCH --partition={p}");
    }
    let _ = writeln!(s, "#SBATCH --signal=B:INT@120");
    let _ = writeln!(s, "#SBATCH --requeue");
    let _ = writeln!(s, "#SBATCH --open-mode=append");
    let log = opts
        .log_dir
        .join(format!("{}-{}-%A_%a.out", plan.name, plan.profile));
    let _ = writeln!(s, "#SBATCH --output={}", log.display());
    let _ = writeln!(s);
    let _ = writeln!(s, "set -euo pipefail");
    let _ = writeln!(s, "cd {}", quote(&opts.workdir));
    let _ = writeln!(
        s,
        "# exec: the runner receives the time-limit signal itself and stops cleanly."
    );
    let _ = writeln!(
        s,
        "exec {} run {} --profile {} --cache-dir {} \\",
        quote(&opts.runner),
        quote(&opts.manifest),
        plan.profile,
        quote(&opts.cache_dir)
    );
    let _ = writeln!(
        s,
        "    --shard \"$SLURM_ARRAY_TASK_ID/{shards}\" --jobs \"${{SLURM_CPUS_PER_TASK:-1}}\" \\"
    );
    let _ = writeln!(s, "    --lease-timeout {}", opts.lease_timeout_s);
    Ok(s)
}

/// Submits `script` with `sbatch --parsable` and returns the job id.
pub fn submit(script: &Path) -> Result<String, SlurmError> {
    let out = std::process::Command::new("sbatch")
        .arg("--parsable")
        .arg(script)
        .output()
        .map_err(SlurmError::NoSbatch)?;
    if !out.status.success() {
        return Err(SlurmError::Sbatch {
            status: out.status.to_string(),
            stderr: String::from_utf8_lossy(&out.stderr).trim().to_string(),
        });
    }
    // `--parsable` prints `id` or `id;cluster`.
    let text = String::from_utf8_lossy(&out.stdout);
    Ok(text.trim().split(';').next().unwrap_or("").to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifest::{parse, LoadOptions};

    fn plan() -> Plan {
        let text = "name: t\nscene:\n  flow: L7\n  points_per_length: 32\n  contact_force: off\nrun:\n  duration: 50\n  realizations: 5\nsweep:\n  length: [2, 4, 8]\n";
        parse(text, "t.yaml", Path::new("."), &LoadOptions::default()).unwrap()
    }

    fn options() -> SlurmOptions {
        SlurmOptions {
            shards: Some(4),
            partition: None,
            time: None,
            cpus_per_task: 1,
            array_limit: None,
            runner: "/opt/it's/runner".into(),
            manifest: "/m.yaml".into(),
            cache_dir: "/c".into(),
            workdir: "/w".into(),
            log_dir: "/w/logs".into(),
            lease_timeout_s: 300,
            command_line: "runner slurm".into(),
            decided_points: Vec::new(),
        }
    }

    #[test]
    fn the_limit_is_the_slowest_shard_with_its_margin() {
        let plan = plan();
        let (shard_of, loads) = partition(&plan, 4);
        let largest = plan
            .points
            .iter()
            .map(|p| p.task_seconds)
            .fold(0.0, f64::max);
        // One core: the shard's whole load; two cores: Graham's bound.
        let max_load = loads.iter().cloned().fold(0.0, f64::max);
        let work = task_work(&plan, &[]);
        // (summed in plan order, the partition's loads in cost order)
        let one = slowest_task_seconds(&plan, 4, 1, &work);
        assert!(
            (one - max_load).abs() < 1e-9 * max_load,
            "{one} vs {max_load}"
        );
        let two = slowest_task_seconds(&plan, 4, 2, &work);
        assert!(
            two < max_load && two >= max_load / 2.0,
            "{two} vs {max_load}"
        );
        assert!(two <= max_load / 2.0 + largest / 2.0 + 1e-9);
        assert_eq!(shard_of.len(), plan.tasks.len());
        let text = script(&plan, &options()).unwrap();
        let want = format_time(max_load * TIME_MARGIN + TIME_FLOOR_S);
        assert!(text.contains(&format!("#SBATCH --time={want}\n")), "{text}");
        // A path with a quote survives bash quoting.
        assert!(text.contains("exec '/opt/it'\\''s/runner' run"), "{text}");
        // --time is normalised to D-HH:MM:SS; --shards past the plan size is clamped.
        let mut o = options();
        o.time = Some("90".into());
        o.shards = Some(1000);
        let text = script(&plan, &o).unwrap();
        assert!(text.contains("#SBATCH --time=0-01:30:00\n"), "{text}");
        assert!(text.contains("#SBATCH --array=0-14\n"), "{text}");
    }

    /// A precision target's round: the points already decided are done, and the limit counts
    /// only the undecided points' work in each shard of the same partition.
    #[test]
    fn the_limit_counts_only_the_undecided_points() {
        let plan = plan();
        let (shard_of, _) = partition(&plan, 4);
        // The longest point (λ = 8) decided: every shard keeps its tasks of λ = 2 and 4 only.
        let decided = vec![2];
        let work = task_work(&plan, &decided);
        let mut loads = [0.0f64; 4];
        for (i, t) in plan.tasks.iter().enumerate() {
            if t.point != 2 {
                loads[shard_of[i]] += plan.points[t.point].task_seconds;
            }
        }
        let max_load = loads.iter().cloned().fold(0.0, f64::max);
        assert_eq!(slowest_task_seconds(&plan, 4, 1, &work), max_load);
        let all = slowest_task_seconds(&plan, 4, 1, &task_work(&plan, &[]));
        assert!(max_load < all, "{max_load} vs {all}");
        let mut o = options();
        o.decided_points = decided;
        let text = script(&plan, &o).unwrap();
        let want = format_time(max_load * TIME_MARGIN + TIME_FLOOR_S);
        assert!(text.contains(&format!("#SBATCH --time={want}\n")), "{text}");
        assert!(
            text.contains("# 1 point(s) already met their target"),
            "{text}"
        );
        // Every point decided: nothing left but the floor.
        o.decided_points = vec![0, 1, 2];
        let text = script(&plan, &o).unwrap();
        let floor = format_time(TIME_FLOOR_S);
        assert!(
            text.contains(&format!("#SBATCH --time={floor}\n")),
            "{text}"
        );
    }

    #[test]
    fn slurm_times_round_trip() {
        assert_eq!(format_time(1.0), "0-00:01:00");
        assert_eq!(format_time(3601.0), "0-01:01:00");
        assert_eq!(format_time(2.0 * 86400.0 + 59.0), "2-00:01:00");
        for (t, s) in [
            ("30", 1800),
            ("1:30", 90),
            ("2:00:00", 7200),
            ("1-12", 129600),
            ("1-00:30", 88200),
            ("3-01:02:03", 262923),
        ] {
            assert_eq!(parse_time(t).unwrap(), s, "{t}");
        }
        for bad in ["", "1h", "1-", "-3", "0", "1:2:3:4", "a:00"] {
            assert!(parse_time(bad).is_err(), "{bad}");
        }
        let t = parse_time(&format_time(100_000.0)).unwrap();
        assert!((100_000..100_060).contains(&t));
    }
}
