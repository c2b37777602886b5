//! The `runner` binary: a thin CLI over the `runner` library.
//!
//! Exit status: 0 success, 1 a runtime failure (I/O, report), 2 an invalid manifest or
//! command line, 130 interrupted by Ctrl-C (finished realizations are kept).

use clap::{Args, Parser, Subcommand};
use runner::cache::Cache;
use runner::execute::{run_tasks, ExecOptions};
use runner::lease::LeaseConfig;
use runner::manifest::{load, LoadOptions};
use runner::plan::Plan;
use runner::results::{self, ResultsFile};
use runner::scan::{compact_results, scan};
#[cfg(feature = "reports")]
use runner::scan::{report_input_with, report_plan};
use runner::shard::{tasks_of, ShardSpec};
use runner::slurm::{self, SlurmOptions};
use runner::status::{plan_summary, status};
use runner::{bench_cmd, knots_cmd, simulate_cmd};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

#[derive(Parser)]
#[command(
    name = "runner",
    version,
    about = "knotflow experiment runner",
    after_help = "`runner MANIFEST.yaml` is short for `runner run MANIFEST.yaml`."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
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
    Simulate(simulate_cmd::SimulateArgs),
    /// Identify knots in chains read from a file.
    Knots(knots_cmd::KnotsArgs),
    /// Measure the integrator's wall time per turnover time (one core).
    Bench(bench_cmd::BenchArgs),
    /// Convergence study: trajectory error, observed orders and cost of numerical settings,
    /// and the knot probability's equivalence across them.
    Converge(runner::converge_cmd::ConvergeArgs),
    /// Two profiles of one manifest, point by point: P, z, χ², failures, recoveries, cost.
    Compare(runner::compare_cmd::CompareArgs),
    /// Finite-time Lyapunov exponents of Table I flows, cached for reports (Favier Fig. 4).
    Ftle(runner::ftle_cmd::FtleArgs),
}

#[derive(Args, Clone)]
struct Common {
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
struct RunArgs {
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
    /// Do not wait for realizations that other runners are computing.
    #[arg(long)]
    no_wait: bool,
    #[command(flatten)]
    lease: LeaseArgs,
    #[command(flatten)]
    out: ReportDirs,
}

#[derive(Args, Clone)]
struct LeaseArgs {
    /// Seconds without a heartbeat after which another runner's claim is stale and taken over
    /// (claims of dead processes on this host are taken over at once).
    #[arg(long, default_value_t = 300, value_name = "SECONDS")]
    lease_timeout: u64,
    /// Allowance for clock differences between hosts, added to the timeout.
    #[arg(long, default_value_t = 60, value_name = "SECONDS")]
    clock_skew: u64,
}

impl LeaseArgs {
    fn config(&self) -> LeaseConfig {
        let mut c = LeaseConfig::with_timeout(Duration::from_secs(self.lease_timeout));
        c.clock_skew = Duration::from_secs(self.clock_skew);
        c
    }
}

#[derive(Args)]
struct PlanArgs {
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
struct StatusArgs {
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
struct SlurmArgs {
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
struct ReportArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    out: ReportDirs,
}

#[derive(Args)]
struct ExportArgs {
    #[command(flatten)]
    common: Common,
    /// Where to write them (default: results/NAME/PROFILE.jsonl; `runner run` writes them there
    /// too, beside its report).
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Args, Clone)]
struct ReportDirs {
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

/// The `templates/` folder to use when none is given: so that `runner path/to/repo/experiments/
/// x.yaml` works from any folder.
#[cfg(feature = "reports")]
fn find_templates(manifest: &Path) -> PathBuf {
    let local = PathBuf::from("templates");
    if local.is_dir() {
        return local;
    }
    let start = manifest
        .canonicalize()
        .unwrap_or_else(|_| manifest.to_path_buf());
    start
        .ancestors()
        .skip(1)
        .map(|d| d.join("templates"))
        .find(|d| d.is_dir())
        .unwrap_or(local)
}

/// `runner x.yaml …` → `runner run x.yaml …`.
fn with_default_subcommand(mut args: Vec<String>) -> Vec<String> {
    if let Some(first) = args.get(1) {
        let lower = first.to_ascii_lowercase();
        if !first.starts_with('-') && (lower.ends_with(".yaml") || lower.ends_with(".yml")) {
            args.insert(1, "run".into());
        }
    }
    args
}

fn main() {
    let cli = Cli::parse_from(with_default_subcommand(std::env::args().collect()));
    let code = match &cli.command {
        Command::Run(a) => cmd_run(a),
        Command::Plan(a) => cmd_plan(a),
        Command::Status(a) => cmd_status(a),
        Command::Report(a) => cmd_report(a),
        Command::ExportResults(a) => cmd_export(a),
        Command::Slurm(a) => cmd_slurm(a),
        Command::Simulate(a) => simulate_cmd::run(a),
        Command::Knots(a) => knots_cmd::run(a),
        Command::Bench(a) => bench_cmd::run(a),
        Command::Converge(a) => runner::converge_cmd::run(a),
        Command::Compare(a) => runner::compare_cmd::run(a),
        Command::Ftle(a) => runner::ftle_cmd::run(a),
    };
    std::process::exit(code);
}

fn load_plan(c: &Common) -> Result<Plan, i32> {
    load(
        &c.manifest,
        &LoadOptions {
            profile: c.profile.clone(),
        },
    )
    .map_err(|e| {
        eprintln!("error: {e}");
        2
    })
}

fn default_jobs(jobs: Option<usize>) -> Result<usize, i32> {
    match jobs {
        Some(0) => {
            eprintln!("error: `--jobs` must be at least 1");
            Err(2)
        }
        Some(j) => Ok(j),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

fn cmd_plan(a: &PlanArgs) -> i32 {
    let (plan, jobs) = match load_plan(&a.common).and_then(|p| Ok((p, default_jobs(a.jobs)?))) {
        Ok(pj) => pj,
        Err(c) => return c,
    };
    let (held, _) = match compact_keys(&plan, a.results.as_deref()) {
        Ok(h) => h,
        Err(c) => return c,
    };
    print!(
        "{}",
        plan_summary(
            &plan,
            &Cache::new(&a.common.cache_dir),
            &held,
            jobs,
            a.shard
        )
    );
    print!("{}", compact_note(&plan, a.results.as_deref()));
    0
}

/// The keys of `plan`'s realizations that its compact results hold (`given`, else the default
/// file; none when the file does not exist yet): `run` and `plan` count them as done, since the
/// report takes them from there. An unreadable file is an error: computing beside it would
/// end in a report that cannot be rendered.
/// Also returns the file's engine numerics version (none without a file).
fn compact_keys(
    plan: &Plan,
    given: Option<&Path>,
) -> Result<(HashSet<String>, Option<String>), i32> {
    match compact_held(plan, given) {
        Ok((held, version)) => Ok((held.into_keys().collect(), version)),
        Err(e) => {
            eprintln!("error: {e} (move it away to compute from the cache alone)");
            Err(1)
        }
    }
}

/// `plan`'s realizations in its compact results (see [`compact_keys`]), each with whether it
/// completed, and the file's engine numerics version (none without a file). Only same keys
/// count: results of another numerics version are not this plan's (`run` computes them
/// again), whatever `report` shows.
fn compact_held(
    plan: &Plan,
    given: Option<&Path>,
) -> Result<(HashMap<String, bool>, Option<String>), results::ResultsError> {
    let path = results_path(plan, given);
    if !path.is_file() {
        return Ok((HashMap::new(), None));
    }
    let file = ResultsFile::read(&path)?;
    let complete: HashMap<&str, bool> = file
        .realizations
        .iter()
        .map(|r| (r.key.as_str(), r.outcome.is_complete()))
        .collect();
    let held = plan
        .tasks
        .iter()
        .filter_map(|t| Some((t.key.clone(), *complete.get(t.key.as_str())?)))
        .collect();
    Ok((held, Some(file.header.engine_version)))
}

/// How much of the plan the compact results hold (empty when there are none), and, for results
/// of another numerics version, that `run` computes them again while `report` shows them.
fn compact_note(plan: &Plan, given: Option<&Path>) -> String {
    let path = results_path(plan, given);
    if !path.is_file() {
        return String::new();
    }
    let file = match ResultsFile::read(&path) {
        Ok(f) => f,
        Err(e) => return format!("warning: {e}\n"),
    };
    let keys: HashSet<&str> = file.realizations.iter().map(|r| r.key.as_str()).collect();
    let held = |p: &Plan| {
        p.tasks
            .iter()
            .filter(|t| keys.contains(t.key.as_str()))
            .count()
    };
    let mut note = format!(
        "compact results {}: {} of {} realizations (reports take them from there; \
         `run` computes only what neither they nor the cache hold)\n",
        path.display(),
        held(plan),
        plan.tasks.len()
    );
    let theirs = &file.header.engine_version;
    if *theirs != plan.engine_version {
        let at_theirs = plan.with_engine_version(theirs).map_or(0, |p| held(&p));
        note.push_str(&format!(
            "note: they were computed with engine numerics `{theirs}`, this runner's are `{}`: \
             `run` computes them again; `report` shows the {at_theirs} of them that belong to \
             this plan at `{theirs}` while the cache holds none at `{}`\n",
            plan.engine_version, plan.engine_version
        ));
    }
    note
}

fn cmd_run(a: &RunArgs) -> i32 {
    let (plan, jobs) = match load_plan(&a.common).and_then(|p| Ok((p, default_jobs(a.jobs)?))) {
        Ok(pj) => pj,
        Err(c) => return c,
    };
    let cache = Cache::new(&a.common.cache_dir);
    let (held, version) = match compact_keys(&plan, a.out.results.as_deref()) {
        Ok(h) => h,
        Err(c) => return c,
    };
    // A version bump exists to recompute: another version's results are not done here.
    if let Some(v) = version.filter(|v| *v != plan.engine_version && !a.quiet) {
        eprintln!(
            "[runner] the compact results were computed with engine numerics `{v}`, this runner's are `{}`: none of them counts as done",
            plan.engine_version
        );
    }
    if a.dry_run {
        print!("{}", plan_summary(&plan, &cache, &held, jobs, a.shard));
        return 0;
    }
    cache.remove_stale_temp_files();
    let before = scan(&plan, &cache, |_, _| ());
    for c in &before.corrupt {
        eprintln!("warning: {c} — it will be recomputed");
    }
    if let Some(e) = before.io_errors.first() {
        eprintln!("error: {e}");
        return 1;
    }
    let mine: Vec<usize> = match a.shard {
        Some(s) => tasks_of(&plan, s),
        None => (0..plan.tasks.len()).collect(),
    };
    // A realization in the compact results is done: the report takes it from there, so a
    // fresh clone does not recompute committed work.
    let in_compact = |i: usize| before.records[i].is_none() && held.contains(&plan.tasks[i].key);
    let pending: Vec<usize> = mine
        .iter()
        .copied()
        .filter(|&i| before.records[i].is_none() && !in_compact(i))
        .collect();
    let cached = mine.len() - pending.len();
    let compact_only = mine.iter().filter(|&&i| in_compact(i)).count();
    let of_compact = if compact_only > 0 {
        format!(" ({compact_only} of them only in the compact results)")
    } else {
        String::new()
    };
    // A checkpoint beside a finished record is left by a runner killed after another one
    // finished the same realization: it will never be used.
    for &i in &mine {
        let key = &plan.tasks[i].key;
        if before.records[i].is_some() && cache.has_checkpoint(key) {
            cache.remove_checkpoint(key);
        }
    }

    // Ctrl-C (or Slurm's time-limit SIGINT): the first stops cleanly (finished realizations
    // are already in the cache; those in progress keep their last checkpoint and release
    // their claims), a second one exits at once. The `ctrlc` crate installs the handler
    // portably without unsafe signal code here.
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let _ = ctrlc::set_handler(move || {
            if stop.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
            eprintln!("\n[runner] stopping: finished realizations are kept; press Ctrl-C again to quit at once");
        });
    }
    let of_shard = a.shard.map_or(String::new(), |s| format!(" (shard {s})"));
    if !a.quiet || a.shard.is_some() {
        eprintln!(
            "[runner] {}{of_shard}: {} realizations, {cached} cached{of_compact}, {} to run on {jobs} threads",
            plan.name,
            mine.len(),
            pending.len()
        );
    }
    let mut opts = ExecOptions::new(jobs, a.quiet, stop.clone());
    opts.lease = Some(a.lease.config());
    opts.wait_for_others = !a.no_wait;
    let summary = run_tasks(&plan, &cache, &pending, &opts);
    eprintln!(
        "[runner] computed {} ({} failed), cached {cached}{of_compact}, computed by other runners {}, left to other runners {}, interrupted {}, errors {}",
        summary.computed,
        summary.failed,
        summary.already_cached,
        summary.claimed_elsewhere,
        summary.interrupted,
        summary.errors.len()
    );
    for e in &summary.errors {
        eprintln!("error: {e}");
    }
    let mut code = if summary.errors.is_empty() { 0 } else { 1 };
    if stop.load(Ordering::SeqCst) || summary.interrupted > 0 {
        return 130;
    }
    if a.shard.is_some() {
        eprintln!("[runner] shard done; `runner report` renders the report once every shard is");
    } else if !a.no_report && !cfg!(feature = "reports") {
        eprintln!("[runner] built without the `reports` feature: no report rendered");
    } else if !a.no_report {
        let rendered = render_cmd(&plan, &a.common.manifest, &cache, &a.out, true);
        // The compact results beside the report, so that the two on disk always agree (and a
        // committed report regenerates from the committed results). A report of another
        // version's compact results (nothing of this one computed) leaves them as they are.
        let out = results_path(&plan, a.out.results.as_deref());
        let exported = match (rendered.code, &rendered.other_numerics) {
            (0, None) => export_to(&plan, &cache, &out),
            (0, Some(v)) => {
                eprintln!(
                    "[runner] {} left as it is (the report shows it at `{v}`): nothing of the plan is computed at `{}` yet",
                    out.display(),
                    plan.engine_version
                );
                0
            }
            _ => 0,
        };
        code = code.max(rendered.code).max(exported);
    }
    code
}

/// The compact results file of `plan`: `given`, else the default path when it exists.
/// `Err` when a file that should be read cannot be. `missing_ok`: a given file that does not
/// exist yet is none (for `run`, which writes it after the report).
#[cfg(feature = "reports")]
fn compact_file(
    plan: &Plan,
    given: Option<&Path>,
    missing_ok: bool,
) -> Result<Option<ResultsFile>, i32> {
    let default = results::default_path(Path::new("results"), &plan.name, &plan.profile);
    let path = match given {
        Some(p) if missing_ok && !p.exists() => return Ok(None),
        Some(p) => p.to_path_buf(),
        None if default.is_file() => default,
        None => return Ok(None),
    };
    ResultsFile::read(&path).map(Some).map_err(|e| {
        eprintln!("error: {e}");
        1
    })
}

/// What [`render_cmd`] did: its exit status, and the numerics version the report shows when
/// not the plan's (the compact results of another version, which `run` must not overwrite).
struct Rendered {
    code: i32,
    other_numerics: Option<String>,
}

#[cfg(not(feature = "reports"))]
fn render_cmd(_: &Plan, _: &Path, _: &Cache, _: &ReportDirs, _: bool) -> Rendered {
    eprintln!(
        "error: this runner was built without the `reports` feature, so it renders no \
         report: build it with the default features (`runner export-results` works without)"
    );
    Rendered {
        code: 2,
        other_numerics: None,
    }
}

#[cfg(feature = "reports")]
fn render_cmd(
    plan: &Plan,
    manifest: &Path,
    cache: &Cache,
    dirs: &ReportDirs,
    missing_ok: bool,
) -> Rendered {
    let fail = |code| Rendered {
        code,
        other_numerics: None,
    };
    let compact = match compact_file(plan, dirs.results.as_deref(), missing_ok) {
        Ok(c) => c,
        Err(code) => return fail(code),
    };
    let shown = match report_plan(plan, cache, compact.as_ref()) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return fail(1);
        }
    };
    if !shown.is_this_runners_numerics() {
        eprintln!(
            "[runner] the compact results were computed with engine numerics `{}`, this runner's are `{}`: the report shows them at `{}` (`runner run` would recompute them)",
            shown.engine_version,
            engine::NUMERICS_VERSION,
            shown.engine_version
        );
    }
    let (input, warnings, from_results) = report_input_with(&shown, cache, compact.as_ref());
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    if from_results > 0 {
        eprintln!(
            "[runner] {from_results} realization(s) read from the compact results, the others from the cache"
        );
    }
    let templates = dirs
        .templates_dir
        .clone()
        .unwrap_or_else(|| find_templates(manifest));
    let code = match runner::report::render(&input, &templates, &dirs.reports_dir) {
        Ok(path) => {
            let (found, planned) = (input.records.len(), input.planned);
            let complete = if found < planned {
                format!(
                    " — partial: {found} of {planned} realizations ({:.0}%) are in the cache or the compact results",
                    100.0 * found as f64 / planned.max(1) as f64
                )
            } else {
                String::new()
            };
            println!("report: {}{complete}", path.display());
            0
        }
        Err(e) => {
            eprintln!("error: report: {e}");
            1
        }
    };
    Rendered {
        code,
        other_numerics: (shown.engine_version != plan.engine_version)
            .then(|| shown.engine_version.clone()),
    }
}

fn cmd_report(a: &ReportArgs) -> i32 {
    match load_plan(&a.common) {
        Ok(plan) => {
            render_cmd(
                &plan,
                &a.common.manifest,
                &Cache::new(&a.common.cache_dir),
                &a.out,
                false,
            )
            .code
        }
        Err(c) => c,
    }
}

/// `--results FILE`, else `results/NAME/PROFILE.jsonl`.
fn results_path(plan: &Plan, given: Option<&Path>) -> PathBuf {
    given.map_or_else(
        || results::default_path(Path::new("results"), &plan.name, &plan.profile),
        Path::to_path_buf,
    )
}

fn cmd_export(a: &ExportArgs) -> i32 {
    match load_plan(&a.common) {
        Ok(plan) => export_to(
            &plan,
            &Cache::new(&a.common.cache_dir),
            &results_path(&plan, a.out.as_deref()),
        ),
        Err(c) => c,
    }
}

/// Writes `plan`'s compact results to `out`, keeping the realizations of an existing file that
/// the cache no longer holds.
fn export_to(plan: &Plan, cache: &Cache, out: &Path) -> i32 {
    let previous = if out.is_file() {
        match ResultsFile::read(out) {
            Ok(f) => Some(f),
            Err(e) => {
                eprintln!("error: {e} (move it away to export from the cache alone)");
                return 1;
            }
        }
    } else {
        None
    };
    let (file, warnings) = compact_results(plan, cache, previous.as_ref());
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let found = file.realizations.len();
    if found == 0 {
        eprintln!(
            "error: nothing to export: no realization of `{}` profile `{}` is in {}",
            plan.name,
            plan.profile,
            cache.dir().display()
        );
        return 1;
    }
    if let Err(e) = file.write(out) {
        eprintln!("error: {e}");
        return 1;
    }
    let size = std::fs::metadata(out).map_or(0, |m| m.len());
    let partial = if found < plan.tasks.len() {
        " — partial"
    } else {
        ""
    };
    println!(
        "compact results: {}: {found} of {} realizations, {:.2} MB{partial}",
        out.display(),
        plan.tasks.len(),
        size as f64 / 1e6
    );
    0
}

fn cmd_status(a: &StatusArgs) -> i32 {
    let plan = match load_plan(&a.common) {
        Ok(p) => p,
        Err(c) => return c,
    };
    let cache = Cache::new(&a.common.cache_dir);
    // Status only reports: an unreadable compact file is said (by the note) and counts nothing.
    let (held, _) = compact_held(&plan, a.results.as_deref()).unwrap_or_default();
    let st = status(&plan, &cache, &held, &a.lease.config(), a.hashes);
    print!("{}", st.render(&plan, &cache));
    print!("{}", compact_note(&plan, a.results.as_deref()));
    0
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

fn cmd_slurm(a: &SlurmArgs) -> i32 {
    let plan = match load_plan(&a.common) {
        Ok(p) => p,
        Err(c) => return c,
    };
    let workdir = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    let log_dir = workdir.join("results/slurm/logs");
    let out = a.out.clone().unwrap_or_else(|| {
        PathBuf::from(format!(
            "results/slurm/{}-{}.sbatch",
            plan.name, plan.profile
        ))
    });
    let runner = std::env::current_exe()
        .and_then(|p| p.canonicalize())
        .unwrap_or_else(|_| PathBuf::from("runner"));
    let command_line = std::env::args()
        .map(|a| {
            if a.contains(char::is_whitespace) {
                format!("'{a}'")
            } else {
                a
            }
        })
        .collect::<Vec<_>>()
        .join(" ");
    let opts = SlurmOptions {
        shards: a.shards,
        partition: a.partition.clone(),
        time: a.time.clone(),
        cpus_per_task: a.cpus_per_task,
        array_limit: a.array_limit,
        runner,
        manifest: absolute(&a.common.manifest),
        cache_dir: absolute(&a.common.cache_dir),
        workdir,
        log_dir: log_dir.clone(),
        lease_timeout_s: a.lease_timeout,
        command_line,
    };
    let text = match slurm::script(&plan, &opts) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    let written = out
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .map_or(Ok(()), std::fs::create_dir_all)
        .and_then(|_| std::fs::create_dir_all(&log_dir))
        .and_then(|_| std::fs::write(&out, &text));
    if let Err(e) = written {
        eprintln!("error: {}: {e}", out.display());
        return 1;
    }
    println!(
        "wrote {} ({} array tasks)",
        out.display(),
        slurm::shard_count(&plan, &opts)
    );
    let slowest =
        slurm::slowest_task_seconds(&plan, slurm::shard_count(&plan, &opts), a.cpus_per_task);
    if a.time.is_none() && slowest * slurm::TIME_MARGIN + slurm::TIME_FLOOR_S > 86400.0 {
        eprintln!(
            "note: the estimated limit is over a day, beyond many partitions' maximum: use more \
             --shards or --cpus-per-task, or give --time and resubmit the tasks that hit it \
             (they resume from their checkpoints)"
        );
    }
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
