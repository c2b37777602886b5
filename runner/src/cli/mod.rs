//! The command line: every subcommand's arguments (clap) and their translation into the
//! library's plain options. The library has no clap; `main.rs` only parses and dispatches.

mod tools;

use clap::{Args, Parser, Subcommand};
use runner::lease::LeaseConfig;
use runner::report_cmd;
use runner::run_cmd::{self, ManifestArgs};
use runner::shard::ShardSpec;
use runner::{bench_cmd, knots_cmd, simulate_cmd, slurm_cmd};
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;

#[derive(Parser)]
#[command(
    name = "runner",
    version,
    about = "knotflow experiment runner",
    after_help = "`runner MANIFEST.yaml` is short for `runner run MANIFEST.yaml`."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Run a manifest: compute every realization not in the cache, then render the report.
    Run(RunArgs),
    /// Show what a manifest would run, what is cached and the estimated cost.
    Plan(PlanArgs),
    /// Show how much of a manifest is cached, failed or in progress.
    Status(StatusArgs),
    /// Render a manifest's report from its compact results and the cache (nothing is
    /// computed).
    Report(ReportArgs),
    /// Write a manifest's compact results (what its report needs, meant to be committed).
    ExportResults(ExportArgs),
    /// Write an sbatch script for a Slurm job array over the manifest's shards.
    Slurm(SlurmArgs),
    /// Run one scene and write its conformations.
    Simulate(tools::SimulateArgs),
    /// Identify knots in chains read from a file.
    Knots(tools::KnotsArgs),
    /// Measure the integrator's wall time per turnover time (one core).
    Bench(tools::BenchArgs),
    /// Convergence study: trajectory error, observed orders and cost of numerical settings,
    /// and the knot probability's equivalence across them.
    Converge(tools::ConvergeArgs),
    /// Two profiles of one manifest, point by point: P, z, χ², failures, recoveries, cost.
    Compare(tools::CompareArgs),
    /// Finite-time Lyapunov exponents of Table I flows, cached for reports (Favier Fig. 4).
    Ftle(tools::FtleArgs),
}

#[derive(Args, Clone)]
pub struct Common {
    /// The experiment manifest (YAML).
    manifest: PathBuf,
    /// Profile of the manifest to use (default: the manifest's `default_profile`).
    #[arg(long)]
    profile: Option<String>,
    /// Cache folder.
    #[arg(long, default_value = "results/cache")]
    cache_dir: PathBuf,
}

#[derive(Args)]
pub struct RunArgs {
    #[command(flatten)]
    common: Common,
    /// Realizations computed at once (default: the number of cores).
    #[arg(long, short)]
    jobs: Option<usize>,
    /// Print the plan and stop.
    #[arg(long)]
    dry_run: bool,
    /// Do not render the report at the end.
    #[arg(long)]
    no_report: bool,
    /// No progress output.
    #[arg(long, short)]
    quiet: bool,
    /// Run only shard I of N (I from 0): a cost-balanced part of the plan. Implies --no-report.
    #[arg(long, value_name = "I/N")]
    shard: Option<ShardSpec>,
    /// Run only the sweep points whose KEY takes one of the values (repeat for several keys;
    /// the same keys and targets as the whole plan). Implies --no-report.
    #[arg(long, value_name = "KEY=V1,V2")]
    only: Vec<runner::run_cmd::PointFilter>,
    /// Do not wait for realizations that other runners are computing.
    #[arg(long)]
    no_wait: bool,
    #[command(flatten)]
    lease: LeaseArgs,
    #[command(flatten)]
    out: ReportDirs,
}

#[derive(Args, Clone)]
pub struct LeaseArgs {
    /// Seconds without a heartbeat after which another runner's claim is stale and taken over
    /// (claims of dead processes on this host are taken over at once).
    #[arg(long, default_value_t = 300, value_name = "SECONDS")]
    lease_timeout: u64,
    /// Allowance for clock differences between hosts, added to the timeout.
    #[arg(long, default_value_t = 60, value_name = "SECONDS")]
    clock_skew: u64,
}

impl LeaseArgs {
    pub fn config(&self) -> LeaseConfig {
        let mut c = LeaseConfig::with_timeout(Duration::from_secs(self.lease_timeout));
        c.clock_skew = Duration::from_secs(self.clock_skew);
        c
    }
}

#[derive(Args)]
pub struct PlanArgs {
    #[command(flatten)]
    common: Common,
    /// Compact results whose realizations count as done (default: results/NAME/PROFILE.jsonl).
    #[arg(long, value_name = "FILE")]
    results: Option<PathBuf>,
    /// Cores assumed for the wall-time estimate (default: the number of cores).
    #[arg(long, short)]
    jobs: Option<usize>,
    /// Show only shard I of N.
    #[arg(long, value_name = "I/N")]
    shard: Option<ShardSpec>,
}

#[derive(Args)]
pub struct StatusArgs {
    #[command(flatten)]
    common: Common,
    /// Compact results whose realizations count as done (default: results/NAME/PROFILE.jsonl).
    #[arg(long, value_name = "FILE")]
    results: Option<PathBuf>,
    /// List every realization with its key and the result digest of its cache record (wall
    /// time excluded; `-` when the cache holds none).
    #[arg(long)]
    hashes: bool,
    #[command(flatten)]
    lease: LeaseArgs,
}

#[derive(Args)]
pub struct SlurmArgs {
    #[command(flatten)]
    common: Common,
    /// Array tasks (default: enough for about 8 hours each).
    #[arg(long)]
    shards: Option<usize>,
    #[arg(long)]
    partition: Option<String>,
    /// Time limit per task in a Slurm format (default: from the cost estimate, with a margin).
    #[arg(long)]
    time: Option<String>,
    /// Cores per task: realizations computed at once by each task.
    #[arg(long, default_value_t = 1)]
    cpus_per_task: usize,
    /// At most this many tasks running at once.
    #[arg(long)]
    array_limit: Option<usize>,
    /// Where the script is written (default: results/slurm/NAME-PROFILE.sbatch).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Claim timeout passed to each task's runner.
    #[arg(long, default_value_t = 300, value_name = "SECONDS")]
    lease_timeout: u64,
    /// Submit the script with sbatch and print the job id.
    #[arg(long)]
    submit: bool,
}

#[derive(Args)]
pub struct ReportArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    out: ReportDirs,
}

#[derive(Args)]
pub struct ExportArgs {
    #[command(flatten)]
    common: Common,
    /// Where to write them (default: results/NAME/PROFILE.jsonl; `runner run` writes them there
    /// too, beside its report).
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Args, Clone)]
pub struct ReportDirs {
    /// Compact results: the report takes every realization they hold from them, the others
    /// from the cache; `run` computes none of them again (move the file away to recompute
    /// them) and writes it (default: results/NAME/PROFILE.jsonl).
    #[arg(long, value_name = "FILE")]
    results: Option<PathBuf>,
    /// Where reports are written.
    #[arg(long, default_value = "results/reports")]
    reports_dir: PathBuf,
    /// Where report templates are read (default: `templates/` in the current folder, else
    /// in the nearest folder above the manifest that has one).
    #[arg(long)]
    templates_dir: Option<PathBuf>,
}

/// `runner x.yaml …` → `runner run x.yaml …`.
pub fn with_default_subcommand(mut args: Vec<String>) -> Vec<String> {
    if let Some(first) = args.get(1) {
        let lower = first.to_ascii_lowercase();
        if !first.starts_with('-') && (lower.ends_with(".yaml") || lower.ends_with(".yml")) {
            args.insert(1, "run".into());
        }
    }
    args
}

impl Common {
    fn manifest(&self) -> ManifestArgs {
        ManifestArgs {
            manifest: self.manifest.clone(),
            profile: self.profile.clone(),
            cache_dir: self.cache_dir.clone(),
        }
    }
}

impl ReportDirs {
    fn dirs(&self) -> report_cmd::ReportDirs {
        report_cmd::ReportDirs {
            results: self.results.clone(),
            reports_dir: self.reports_dir.clone(),
            templates_dir: self.templates_dir.clone(),
        }
    }
}

/// The command line as the user typed it (quoted where it has spaces), for the sbatch script.
fn command_line() -> String {
    std::env::args()
        .map(|a| {
            if a.contains(char::is_whitespace) {
                format!("'{a}'")
            } else {
                a
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Runs the parsed command; returns the exit status.
pub fn dispatch(command: &Command) -> i32 {
    match command {
        Command::Run(a) => run_cmd::run(&run_cmd::RunOptions {
            common: a.common.manifest(),
            jobs: a.jobs,
            dry_run: a.dry_run,
            no_report: a.no_report,
            quiet: a.quiet,
            shard: a.shard,
            only: a.only.clone(),
            no_wait: a.no_wait,
            lease: a.lease.config(),
            out: a.out.dirs(),
            stop: Arc::new(AtomicBool::new(false)),
            handle_interrupts: true,
        }),
        Command::Plan(a) => run_cmd::plan(&run_cmd::PlanOptions {
            common: a.common.manifest(),
            results: a.results.clone(),
            jobs: a.jobs,
            shard: a.shard,
        }),
        Command::Status(a) => run_cmd::status_cmd(&run_cmd::StatusOptions {
            common: a.common.manifest(),
            results: a.results.clone(),
            hashes: a.hashes,
            lease: a.lease.config(),
        }),
        Command::Report(a) => report_cmd::report(&report_cmd::ReportOptions {
            common: a.common.manifest(),
            out: a.out.dirs(),
        }),
        Command::ExportResults(a) => report_cmd::export(&report_cmd::ExportOptions {
            common: a.common.manifest(),
            out: a.out.clone(),
        }),
        Command::Slurm(a) => slurm_cmd::run(&slurm_cmd::SlurmCmdOptions {
            common: a.common.manifest(),
            shards: a.shards,
            partition: a.partition.clone(),
            time: a.time.clone(),
            cpus_per_task: a.cpus_per_task,
            array_limit: a.array_limit,
            out: a.out.clone(),
            lease_timeout: a.lease_timeout,
            submit: a.submit,
            command_line: command_line(),
        }),
        Command::Simulate(a) => simulate_cmd::run(&a.options()),
        Command::Knots(a) => knots_cmd::run(&a.options()),
        Command::Bench(a) => bench_cmd::run(&a.options()),
        Command::Converge(a) => runner::converge_cmd::run(&a.options()),
        Command::Compare(a) => runner::compare_cmd::run(&a.options()),
        Command::Ftle(a) => runner::ftle_cmd::run(&a.options()),
    }
}
