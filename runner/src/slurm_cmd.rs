//! `runner slurm`: an sbatch script for a job array over a manifest's shards ([`crate::slurm`]
//! writes it), written and, if asked, submitted.

use crate::plan::Plan;
use crate::run_cmd::{load_plan, ManifestArgs};
use crate::slurm::{self, SlurmOptions};
use std::path::{Path, PathBuf};

/// `runner slurm`.
#[derive(Clone, Debug)]
pub struct SlurmCmdOptions {
    pub common: ManifestArgs,
    /// Array tasks (`None`: enough for about 8 hours each).
    pub shards: Option<usize>,
    pub partition: Option<String>,
    /// Time limit per task in a Slurm format (`None`: from the cost estimate, with a margin).
    pub time: Option<String>,
    pub cpus_per_task: usize,
    pub array_limit: Option<usize>,
    /// `None`: `results/slurm/NAME-PROFILE.sbatch`.
    pub out: Option<PathBuf>,
    pub lease_timeout: u64,
    pub submit: bool,
    /// The command line that wrote the script (recorded in it).
    pub command_line: String,
}

/// An absolute path (the compute nodes do not share the caller's working folder).
fn absolute(p: &Path) -> PathBuf {
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir()
            .map(|d| d.join(p))
            .unwrap_or_else(|_| p.to_path_buf())
    }
}

/// `runner slurm`.
pub fn run(a: &SlurmCmdOptions) -> i32 {
    let plan = match load_plan(&a.common) {
        Ok(p) => p,
        Err(c) => return c,
    };
    let Some((plan, decided_points)) = current_round(plan, &a.common.cache_dir) else {
        return 0;
    };
    let workdir = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    let opts = SlurmOptions {
        decided_points,
        ..slurm_options(a, workdir)
    };
    let out = a.out.clone().unwrap_or_else(|| {
        PathBuf::from(format!(
            "results/slurm/{}-{}.sbatch",
            plan.name, plan.profile
        ))
    });
    if let Err(code) = write_script(&plan, &opts, &out) {
        return code;
    }
    warn_if_over_a_day(&plan, &opts, a);
    if !a.submit {
        println!("submit it with: sbatch {}", out.display());
        return 0;
    }
    match slurm::submit(&out) {
        Ok(id) => {
            println!("submitted job {id}");
            0
        }
        Err(e) => {
            eprintln!("error: {e}");
            1
        }
    }
}

/// The plan the array computes: for a target plan its next round, decided from the cache
/// (printed), with the points already decided (their work is done), or `None` when every point
/// is decided and there is nothing to submit.
fn current_round(plan: Plan, cache_dir: &Path) -> Option<(Plan, Vec<usize>)> {
    let results = crate::report_cmd::results_path(&plan, None);
    let cache = crate::cache::Cache::new(cache_dir);
    match crate::target::at_current_round(&plan, &cache, &results) {
        Some((_, targets)) if crate::target::all_decided(&targets) => {
            print!("{}", crate::target::render(&plan, &targets));
            println!("every point has met its target or spent its budget: nothing to submit (`runner report` renders it)");
            None
        }
        Some((round, targets)) => {
            print!("{}", crate::target::render(&plan, &targets));
            let decided = (targets.iter().enumerate())
                .filter(|(_, t)| t.standing != crate::target::Standing::Running)
                .map(|(i, _)| i)
                .collect();
            Some((round, decided))
        }
        None => Some((plan, Vec::new())),
    }
}

/// The script's settings from the command line, run from `workdir`.
fn slurm_options(a: &SlurmCmdOptions, workdir: PathBuf) -> SlurmOptions {
    let runner = std::env::current_exe()
        .and_then(|p| p.canonicalize())
        .unwrap_or_else(|_| PathBuf::from("runner"));
    SlurmOptions {
        shards: a.shards,
        partition: a.partition.clone(),
        time: a.time.clone(),
        cpus_per_task: a.cpus_per_task,
        array_limit: a.array_limit,
        runner,
        manifest: absolute(&a.common.manifest),
        cache_dir: absolute(&a.common.cache_dir),
        log_dir: workdir.join("results/slurm/logs"),
        workdir,
        lease_timeout_s: a.lease_timeout,
        command_line: a.command_line.clone(),
        decided_points: Vec::new(),
    }
}

/// Writes the job-array script to `out` (and creates the log folder); the exit status on
/// failure: 2 for a plan the script cannot hold, 1 for I/O.
fn write_script(plan: &Plan, opts: &SlurmOptions, out: &Path) -> Result<(), i32> {
    let text = slurm::script(plan, opts).map_err(|e| {
        eprintln!("error: {e}");
        2
    })?;
    let written = out
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .map_or(Ok(()), std::fs::create_dir_all)
        .and_then(|_| std::fs::create_dir_all(&opts.log_dir))
        .and_then(|_| std::fs::write(out, &text));
    if let Err(e) = written {
        eprintln!("error: {}: {e}", out.display());
        return Err(1);
    }
    println!(
        "wrote {} ({} array tasks)",
        out.display(),
        slurm::shard_count(plan, opts)
    );
    Ok(())
}

/// A note when the estimated time limit exceeds a day, which many partitions refuse.
fn warn_if_over_a_day(plan: &Plan, opts: &SlurmOptions, a: &SlurmCmdOptions) {
    let work = slurm::task_work(plan, &opts.decided_points);
    let slowest =
        slurm::slowest_task_seconds(plan, slurm::shard_count(plan, opts), a.cpus_per_task, &work);
    if a.time.is_none() && slowest * slurm::TIME_MARGIN + slurm::TIME_FLOOR_S > 86400.0 {
        eprintln!(
            "note: the estimated limit is over a day, beyond many partitions' maximum: use more \
             --shards or --cpus-per-task, or give --time and resubmit the tasks that hit it \
             (they resume from their checkpoints)"
        );
    }
}
