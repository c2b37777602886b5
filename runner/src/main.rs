//! The `runner` binary: a thin CLI over the `runner` library.
//!
//! Exit status: 0 success, 1 a runtime failure (I/O, report), 2 an invalid manifest or
//! command line, 130 interrupted by Ctrl-C (finished realizations are kept).

use clap::{Args, Parser, Subcommand};
use runner::cache::{result_digest, Cache, CacheError};
use runner::execute::{run_tasks, ExecOptions};
use runner::manifest::{load, LoadOptions};
use runner::plan::{format_bytes, format_seconds, Plan, Task};
use runner::record::RealizationRecord;
use runner::report::{render_report_with, ReportInput};
use runner::{bench_cmd, knots_cmd, simulate_cmd};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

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
    /// Render a manifest's report from the cache only (nothing is computed).
    Report(ReportArgs),
    /// Run one scene and write its conformations.
    Simulate(simulate_cmd::SimulateArgs),
    /// Identify knots in chains read from a file.
    Knots(knots_cmd::KnotsArgs),
    /// Measure the integrator's wall time per turnover time (one core).
    Bench(bench_cmd::BenchArgs),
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
    #[command(flatten)]
    out: ReportDirs,
}

#[derive(Args)]
struct PlanArgs {
    #[command(flatten)]
    common: Common,
    /// Cores assumed for the wall-time estimate (default: the number of cores).
    #[arg(long, short)]
    jobs: Option<usize>,
}

#[derive(Args)]
struct StatusArgs {
    #[command(flatten)]
    common: Common,
    /// List every realization with its key and result digest (wall time excluded).
    #[arg(long)]
    hashes: bool,
}

#[derive(Args)]
struct ReportArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    out: ReportDirs,
}

#[derive(Args, Clone)]
struct ReportDirs {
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
        Command::Simulate(a) => simulate_cmd::run(a),
        Command::Knots(a) => knots_cmd::run(a),
        Command::Bench(a) => bench_cmd::run(a),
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

/// What the cache holds for each task of the plan: `f` of each valid record (records are
/// parsed one at a time and dropped unless `f` keeps them).
struct CacheScan<T> {
    records: Vec<Option<T>>,
    corrupt: Vec<String>,
    io_errors: Vec<String>,
}

fn scan<T>(plan: &Plan, cache: &Cache, f: impl Fn(&Task, RealizationRecord) -> T) -> CacheScan<T> {
    let mut s = CacheScan {
        records: Vec::with_capacity(plan.tasks.len()),
        corrupt: Vec::new(),
        io_errors: Vec::new(),
    };
    for t in &plan.tasks {
        match cache.load_record(&t.key) {
            Ok(r) => s.records.push(r.map(|r| f(t, r))),
            Err(e @ CacheError::Corrupt { .. }) => {
                s.corrupt.push(e.to_string());
                s.records.push(None);
            }
            Err(e) => {
                s.io_errors.push(e.to_string());
                s.records.push(None);
            }
        }
    }
    s
}

fn print_plan(plan: &Plan, cache: &Cache, jobs: usize) {
    let scan = scan(plan, cache, |_, _| ());
    println!("{} — {} (profile {})", plan.name, plan.title, plan.profile);
    println!(
        "run: duration {} (transient {}), {} samples per turnover time, {} realizations per point, checkpoint every {}",
        plan.run.duration, plan.run.transient, plan.run.samples_per_time, plan.run.realizations, plan.run.checkpoint_every
    );
    let mut pending_seconds = 0.0;
    for (pi, p) in plan.points.iter().enumerate() {
        let (secs, _, _) = runner::plan::Estimate::task(&p.spec, &plan.run, &plan.analysis);
        let cached = plan
            .tasks
            .iter()
            .zip(&scan.records)
            .filter(|(t, r)| t.point == pi && r.is_some())
            .count();
        let total = plan.run.realizations;
        pending_seconds += secs * (total - cached) as f64;
        let coords = if p.coords.is_empty() {
            "(single point)".to_string()
        } else {
            serde_json::Value::Object(p.coords.clone()).to_string()
        };
        println!(
            "  {coords}: N = {}, ~{} per realization, {cached}/{total} cached",
            p.spec.numerics.points,
            format_seconds(secs)
        );
    }
    let cached = scan.records.iter().filter(|r| r.is_some()).count();
    println!(
        "total: {} realizations, {cached} cached, {} to run; estimated {} of CPU, ~{} wall on {jobs} cores; cache ~{}",
        plan.tasks.len(),
        plan.tasks.len() - cached,
        format_seconds(pending_seconds),
        format_seconds(pending_seconds / jobs as f64),
        format_bytes(plan.estimate.cache_bytes)
    );
    for c in &scan.corrupt {
        println!("warning: {c}");
    }
}

fn cmd_plan(a: &PlanArgs) -> i32 {
    let (plan, jobs) = match load_plan(&a.common).and_then(|p| Ok((p, default_jobs(a.jobs)?))) {
        Ok(pj) => pj,
        Err(c) => return c,
    };
    print_plan(&plan, &Cache::new(&a.common.cache_dir), jobs);
    0
}

fn cmd_run(a: &RunArgs) -> i32 {
    let (plan, jobs) = match load_plan(&a.common).and_then(|p| Ok((p, default_jobs(a.jobs)?))) {
        Ok(pj) => pj,
        Err(c) => return c,
    };
    let cache = Cache::new(&a.common.cache_dir);
    if a.dry_run {
        print_plan(&plan, &cache, jobs);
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
    let pending: Vec<usize> = (0..plan.tasks.len())
        .filter(|&i| before.records[i].is_none())
        .collect();
    let cached = plan.tasks.len() - pending.len();
    // A checkpoint beside a finished record is left by a runner killed after another one
    // finished the same realization: it will never be used.
    for (t, r) in plan.tasks.iter().zip(&before.records) {
        if r.is_some() && cache.has_checkpoint(&t.key) {
            cache.remove_checkpoint(&t.key);
        }
    }

    // Ctrl-C: the first stops cleanly (finished realizations are already in the cache; those in
    // progress keep their last checkpoint), a second one exits at once. The `ctrlc` crate
    // installs the handler portably without unsafe signal code here.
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
    if !a.quiet {
        eprintln!(
            "[runner] {}: {} realizations, {cached} cached, {} to run on {jobs} threads",
            plan.name,
            plan.tasks.len(),
            pending.len()
        );
    }
    let summary = run_tasks(
        &plan,
        &cache,
        &pending,
        &ExecOptions {
            jobs,
            quiet: a.quiet,
            stop: stop.clone(),
        },
    );
    eprintln!(
        "[runner] computed {} ({} failed), cached {}, interrupted {}, errors {}",
        summary.computed,
        summary.failed,
        cached + summary.already_cached,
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
    if !a.no_report {
        code = code.max(render(&plan, &a.common.manifest, &cache, &a.out));
    }
    code
}

fn render(plan: &Plan, manifest: &Path, cache: &Cache, dirs: &ReportDirs) -> i32 {
    // A record may have been computed by another manifest with the same scene: its sweep
    // coordinates are those of this plan.
    let scan = scan(plan, cache, |t, mut r| {
        r.point = plan.points[t.point].coords.clone();
        r
    });
    for c in &scan.corrupt {
        eprintln!("warning: {c}");
    }
    let records: Vec<RealizationRecord> = scan.records.into_iter().flatten().collect();
    let input = ReportInput {
        name: plan.name.clone(),
        title: plan.title.clone(),
        description: plan.description.clone(),
        profile: plan.profile.clone(),
        manifest_text: plan.manifest_text.clone(),
        engine_version: engine::NUMERICS_VERSION.to_string(),
        sweep_keys: plan.sweep_keys.clone(),
        duration: plan.run.duration,
        transient: plan.run.transient,
        samples_per_time: plan.run.samples_per_time,
        settings: plan.report.clone(),
        planned: plan.tasks.len(),
        records,
    };
    if input.records.len() < input.planned {
        eprintln!(
            "[runner] report: {} of {} realizations are in the cache",
            input.records.len(),
            input.planned
        );
    }
    let templates = dirs
        .templates_dir
        .clone()
        .unwrap_or_else(|| find_templates(manifest));
    match render_report_with(
        &input,
        &templates,
        &dirs.reports_dir,
        Some(unknotting_number),
    ) {
        Ok(path) => {
            println!("report: {}", path.display());
            0
        }
        Err(e) => {
            eprintln!("error: report: {e}");
            1
        }
    }
}

fn cmd_report(a: &ReportArgs) -> i32 {
    match load_plan(&a.common) {
        Ok(plan) => render(
            &plan,
            &a.common.manifest,
            &Cache::new(&a.common.cache_dir),
            &a.out,
        ),
        Err(c) => c,
    }
}

fn cmd_status(a: &StatusArgs) -> i32 {
    let plan = match load_plan(&a.common) {
        Ok(p) => p,
        Err(c) => return c,
    };
    let cache = Cache::new(&a.common.cache_dir);
    let hashes = a.hashes;
    let scan = scan(&plan, &cache, |_, r| {
        let digest = hashes.then(|| result_digest(&r));
        (r.outcome.is_complete(), digest)
    });
    println!(
        "{} (profile {}), cache {}",
        plan.name,
        plan.profile,
        display(cache.dir())
    );
    let (mut done, mut failed, mut partial) = (0, 0, 0);
    for (pi, p) in plan.points.iter().enumerate() {
        let mut c = [0usize; 4]; // completed, failed, in progress, missing
        for (t, r) in plan
            .tasks
            .iter()
            .zip(&scan.records)
            .filter(|(t, _)| t.point == pi)
        {
            let slot = match r {
                Some((true, _)) => 0,
                Some(_) => 1,
                None if cache.has_checkpoint(&t.key) => 2,
                None => 3,
            };
            c[slot] += 1;
        }
        done += c[0];
        failed += c[1];
        partial += c[2];
        let coords = if p.coords.is_empty() {
            "(single point)".to_string()
        } else {
            serde_json::Value::Object(p.coords.clone()).to_string()
        };
        println!(
            "  {coords}: {} completed, {} failed, {} in progress, {} missing",
            c[0], c[1], c[2], c[3]
        );
    }
    let total = plan.tasks.len();
    println!(
        "total: {done} completed, {failed} failed, {partial} in progress, {} missing of {total}",
        total - done - failed
    );
    for c in &scan.corrupt {
        println!("warning: {c}");
    }
    if a.hashes {
        for (t, r) in plan.tasks.iter().zip(&scan.records) {
            let digest = r
                .as_ref()
                .and_then(|(_, d)| d.clone())
                .unwrap_or_else(|| "-".into());
            println!("{} {digest}", t.key);
        }
    }
    0
}

fn display(p: &Path) -> String {
    p.display().to_string()
}

/// Unknotting number of a prime knot name as the analyser prints it (`3_1`, `+5_2`, `-7_4`),
/// from the KnotInfo table; `None` for composites and for knots whose number is only bounded.
fn unknotting_number(name: &str) -> Option<u32> {
    let base = name.trim_start_matches(['+', '-']);
    engine::knot::table::table()
        .get(base)?
        .unknotting
        .parse()
        .ok()
}
