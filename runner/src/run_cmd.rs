//! `runner run`, `runner plan` and `runner status`: what counts as done, what is left to
//! compute, and the run itself. The command line is parsed by the binary (`cli/`); these take
//! plain options, so that the policy is tested here rather than only through the binary.
//!
//! Exit status: 0 success, 1 a runtime failure (I/O, report), 2 an invalid manifest or
//! option, 130 interrupted (finished realizations are kept).

use crate::cache::Cache;
use crate::execute::{run_tasks, ExecOptions};
use crate::lease::LeaseConfig;
use crate::manifest::{load, LoadOptions};
use crate::plan::Plan;
use crate::report_cmd::{export_to, render_cmd, results_path, ReportDirs};
use crate::results::{self, ResultsFile};
use crate::scan::{scan, CacheScan};
use crate::shard::{tasks_of, ShardSpec};
use crate::status::{plan_summary, status};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// The manifest a command reads, with its profile and the cache.
#[derive(Clone, Debug)]
pub struct ManifestArgs {
    pub manifest: PathBuf,
    /// `None`: the manifest's `default_profile`.
    pub profile: Option<String>,
    pub cache_dir: PathBuf,
}

/// `runner run`.
#[derive(Clone, Debug)]
pub struct RunOptions {
    pub common: ManifestArgs,
    /// Realizations computed at once (`None`: the number of cores).
    pub jobs: Option<usize>,
    pub dry_run: bool,
    pub no_report: bool,
    pub quiet: bool,
    pub shard: Option<ShardSpec>,
    /// Only the sweep points these select (`--only KEY=V1,V2`; none: every point). Like a
    /// shard, such a run writes no report and no compact results.
    pub only: Vec<PointFilter>,
    /// Do not wait for realizations that other runners are computing.
    pub no_wait: bool,
    pub lease: LeaseConfig,
    pub out: ReportDirs,
    /// Set (by a Ctrl-C handler) to stop cleanly: realizations in progress keep their last
    /// checkpoint and the run returns 130.
    pub stop: Arc<AtomicBool>,
    /// Install a Ctrl-C handler that sets `stop` ([`stop_on_interrupt`]); the binary does.
    pub handle_interrupts: bool,
}

/// `--only KEY=V1,V2,…`: the sweep points whose coordinate KEY takes one of the values.
#[derive(Clone, Debug, PartialEq)]
pub struct PointFilter {
    pub key: String,
    pub values: Vec<String>,
}

impl std::str::FromStr for PointFilter {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let (key, values) = s
            .split_once('=')
            .ok_or_else(|| format!("`{s}`: expected KEY=V1,V2,… (e.g. length=8,10,12)"))?;
        let values: Vec<String> = values.split(',').map(|v| v.trim().to_string()).collect();
        if key.trim().is_empty() || values.iter().any(String::is_empty) {
            return Err(format!("`{s}`: expected KEY=V1,V2,… (e.g. length=8,10,12)"));
        }
        Ok(PointFilter {
            key: key.trim().to_string(),
            values,
        })
    }
}

/// Which of the plan's points pass every filter. `Err` names a key that is not swept, a value
/// of the wrong kind, or one that no point takes (a typo must not select nothing silently).
pub fn select_points(plan: &Plan, filters: &[PointFilter]) -> Result<Vec<bool>, String> {
    let mut keep = vec![true; plan.points.len()];
    for f in filters {
        if !plan.sweep_keys.contains(&f.key) {
            return Err(format!(
                "--only {}: `{}` is not swept here (swept: {})",
                f.key,
                f.key,
                plan.sweep_keys.join(", ")
            ));
        }
        let coords: Vec<&serde_json::Value> =
            plan.points.iter().map(|p| &p.coords[&f.key]).collect();
        let mut matched = vec![false; coords.len()];
        for v in &f.values {
            let hits: Vec<usize> = (0..coords.len())
                .filter(|&i| coordinate_is(coords[i], v))
                .collect();
            if hits.is_empty() {
                let mut taken: Vec<String> = Vec::new();
                for c in coords.iter().map(|c| display(c)) {
                    if !taken.contains(&c) {
                        taken.push(c);
                    }
                }
                return Err(format!(
                    "--only {}={v}: no point has {} = {v} (it takes {})",
                    f.key,
                    f.key,
                    taken.join(", ")
                ));
            }
            for i in hits {
                matched[i] = true;
            }
        }
        for (k, m) in keep.iter_mut().zip(matched) {
            *k &= m;
        }
    }
    Ok(keep)
}

/// A coordinate against a value as written on the command line: numbers equal to 1e-12
/// relative (so `1e-3` selects 0.001), anything else as its text.
fn coordinate_is(coordinate: &serde_json::Value, written: &str) -> bool {
    match (coordinate.as_f64(), written.parse::<f64>()) {
        (Some(c), Ok(w)) => (c - w).abs() <= 1e-12 * c.abs().max(w.abs()),
        (Some(_), Err(_)) => false,
        _ => display(coordinate) == written,
    }
}

fn display(v: &serde_json::Value) -> String {
    v.as_str().map_or_else(|| v.to_string(), str::to_string)
}

/// `runner plan`.
#[derive(Clone, Debug)]
pub struct PlanOptions {
    pub common: ManifestArgs,
    /// Compact results whose realizations count as done (`None`: the default file).
    pub results: Option<PathBuf>,
    pub jobs: Option<usize>,
    pub shard: Option<ShardSpec>,
}

/// `runner status`.
#[derive(Clone, Debug)]
pub struct StatusOptions {
    pub common: ManifestArgs,
    pub results: Option<PathBuf>,
    /// List every realization with its key and result digest.
    pub hashes: bool,
    pub lease: LeaseConfig,
}

pub fn load_plan(c: &ManifestArgs) -> Result<Plan, i32> {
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

/// [`load_plan`], a plan with a target at its current round ([`crate::target::at_current_round`]
/// over the cache and the compact results `results`, else the default file): what
/// `export-results`, `status` and `slurm` see of it.
pub fn load_plan_at_round(c: &ManifestArgs, results: Option<&Path>) -> Result<Plan, i32> {
    load_plan_replayed(c, results, crate::target::at_current_round)
}

/// [`load_plan_at_round`] at the numerics the report shows
/// ([`crate::target::at_shown_round`]): what `report` sees.
pub fn load_plan_at_shown_round(c: &ManifestArgs, results: Option<&Path>) -> Result<Plan, i32> {
    load_plan_replayed(c, results, crate::target::at_shown_round)
}

type Replay = fn(&Plan, &Cache, &Path) -> Option<(Plan, Vec<crate::target::PointTarget>)>;

fn load_plan_replayed(
    c: &ManifestArgs,
    results: Option<&Path>,
    replay: Replay,
) -> Result<Plan, i32> {
    let plan = load_plan(c)?;
    let file = results_path(&plan, results);
    Ok(replay(&plan, &Cache::new(&c.cache_dir), &file).map_or(plan, |(round, _)| round))
}

/// `--jobs`, else the number of cores; 0 is refused.
pub fn default_jobs(jobs: Option<usize>) -> Result<usize, i32> {
    match jobs {
        Some(0) => {
            eprintln!("error: `--jobs` must be at least 1");
            Err(2)
        }
        Some(j) => Ok(j),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

/// `runner plan`: the plan, what is cached, the estimated cost.
pub fn plan(a: &PlanOptions) -> i32 {
    let (base, jobs) = match load_plan(&a.common).and_then(|p| Ok((p, default_jobs(a.jobs)?))) {
        Ok(pj) => pj,
        Err(c) => return c,
    };
    let file = results_path(&base, a.results.as_deref());
    let cache = Cache::new(&a.common.cache_dir);
    let (plan, targets) = match crate::target::at_current_round(&base, &cache, &file) {
        Some((round, t)) => (round, Some(t)),
        None => (base.clone(), None),
    };
    let (held, _) = match compact_keys(&plan, a.results.as_deref()) {
        Ok(h) => h,
        Err(c) => return c,
    };
    let round = targets.as_deref().map(crate::target::current_round);
    print!(
        "{}",
        plan_summary(
            &plan,
            &Cache::new(&a.common.cache_dir),
            &held,
            jobs,
            a.shard,
            round
        )
    );
    print!("{}", compact_note(&plan, a.results.as_deref()));
    if let Some(targets) = targets {
        print!("{}", crate::target::render(&base, &targets));
        let committed = file
            .is_file()
            .then(|| ResultsFile::read(&file).ok())
            .flatten();
        let name = file.display().to_string();
        print!(
            "{}",
            crate::target::estimate(
                &base,
                &targets,
                committed.as_ref().map(|f| (name.as_str(), f))
            )
        );
    }
    0
}

/// The keys of `plan`'s realizations that its compact results hold (`given`, else the default
/// file; none when the file does not exist yet): `run` and `plan` count them as done, since the
/// report takes them from there. An unreadable file is an error: computing beside it would
/// end in a report that cannot be rendered.
/// Also returns the file's engine numerics version (none without a file).
pub fn compact_keys(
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
pub fn compact_held(
    plan: &Plan,
    given: Option<&Path>,
) -> Result<(HashMap<String, bool>, Option<String>), results::ResultsError> {
    let path = results_path(plan, given);
    if !path.is_file() {
        return Ok((HashMap::new(), None));
    }
    let file = ResultsFile::read(&path)?;
    let by_key: HashMap<&str, &crate::record::RealizationRecord> = file
        .realizations
        .iter()
        .map(|r| (r.key.as_str(), r))
        .collect();
    // A realization shorter than the plan (or its point's size) asks is extended, not done.
    let held = plan
        .tasks
        .iter()
        .filter_map(|t| {
            let r = by_key.get(t.key.as_str())?;
            let duration = plan.points[t.point]
                .size
                .map_or(plan.run.duration, |s| s.duration);
            r.covers(duration)
                .then(|| (t.key.clone(), r.outcome.is_complete()))
        })
        .collect();
    Ok((held, Some(file.header.engine_version)))
}

/// How much of the plan the compact results hold (empty when there are none), and, for results
/// of another numerics version, that `run` computes them again while `report` shows them.
pub fn compact_note(plan: &Plan, given: Option<&Path>) -> String {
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
    let scheme = results::scheme_of_version(file.header.version);
    if scheme != plan.key_scheme {
        note.push_str(&format!(
            "note: they are keyed {}, this runner keys {}: `run` computes them again; `report` \
             shows them while the cache holds none of this plan's realizations\n",
            crate::gather::scheme_words(scheme),
            crate::gather::scheme_words(plan.key_scheme)
        ));
    } else if *theirs != plan.engine_version {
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

/// `runner status`.
pub fn status_cmd(a: &StatusOptions) -> i32 {
    let plan = match load_plan_at_round(&a.common, a.results.as_deref()) {
        Ok(p) => p,
        Err(c) => return c,
    };
    let cache = Cache::new(&a.common.cache_dir);
    // Status only reports: an unreadable compact file is said (by the note) and counts nothing.
    let (held, _) = compact_held(&plan, a.results.as_deref()).unwrap_or_default();
    let st = status(&plan, &cache, &held, &a.lease, a.hashes);
    print!("{}", st.render(&plan, &cache));
    print!("{}", compact_note(&plan, a.results.as_deref()));
    // Committed results of every manifest: the folder above this plan's own file's folder.
    let own = results_path(&plan, a.results.as_deref());
    let root = own
        .parent()
        .and_then(Path::parent)
        .unwrap_or(Path::new("."));
    let (holdings, warnings) = crate::holdings::holdings(&plan, &cache, root);
    let labels: Vec<String> = plan
        .points
        .iter()
        .map(crate::status::coords_label)
        .collect();
    print!(
        "{}",
        crate::holdings::render(&holdings, &labels, &plan.engine_version)
    );
    for w in warnings {
        println!("warning: {w}");
    }
    print!("{}", target_lines(&plan, &cache, a.results.as_deref()));
    0
}

/// Where a target plan's points stand (nothing for a plan without a target).
fn target_lines(plan: &Plan, cache: &Cache, results: Option<&Path>) -> String {
    let file = results_path(plan, results);
    crate::target::at_current_round(plan, cache, &file)
        .map_or_else(String::new, |(_, t)| crate::target::render(plan, &t))
}

/// The realizations a run computes: those of its shard that neither the cache nor the compact
/// results hold.
#[derive(Clone, Debug, PartialEq)]
pub struct Work {
    /// The tasks of this shard (every task without one), as indices into the plan's tasks.
    pub mine: Vec<usize>,
    /// Those still to compute.
    pub pending: Vec<usize>,
    /// Those done: in the cache, or only in the compact results (`compact_only` of them).
    pub cached: usize,
    pub compact_only: usize,
    /// Cache records that are truncated, foreign or misnamed: recomputed.
    pub corrupt: Vec<String>,
}

/// What is left of `plan` (shard `shard`) given the cache and the keys `held` by its compact
/// results. A realization in the compact results is done: the report takes it from there, so a
/// fresh clone does not recompute committed work. Also removes the checkpoints left beside
/// failed records (a failed trajectory is never extended; beside a completed one, a checkpoint
/// is the end state a longer run extends from). `Err`: the corrupt records met and why the
/// cache could not be read.
pub fn pending_work(
    plan: &Plan,
    cache: &Cache,
    held: &HashSet<String>,
    shard: Option<ShardSpec>,
) -> Result<Work, (Vec<String>, String)> {
    let before: CacheScan<bool> = scan(plan, cache, |_, r| r.outcome.is_complete());
    if let Some(e) = before.io_errors.first() {
        return Err((before.corrupt, e.clone()));
    }
    let mine: Vec<usize> = match shard {
        Some(s) => tasks_of(plan, s),
        None => (0..plan.tasks.len()).collect(),
    };
    let in_compact = |i: usize| before.records[i].is_none() && held.contains(&plan.tasks[i].key);
    let pending: Vec<usize> = mine
        .iter()
        .copied()
        .filter(|&i| before.records[i].is_none() && !in_compact(i))
        .collect();
    for &i in &mine {
        let key = &plan.tasks[i].key;
        if before.records[i] == Some(false) && cache.has_checkpoint(key) {
            cache.remove_checkpoint(key);
        }
    }
    Ok(Work {
        cached: mine.len() - pending.len(),
        compact_only: mine.iter().filter(|&&i| in_compact(i)).count(),
        mine,
        pending,
        corrupt: before.corrupt,
    })
}

/// Ctrl-C, Slurm's time-limit SIGINT or the SIGTERM it sends before a preemption (and SIGHUP):
/// the first sets `stop` (finished realizations are already in the cache; those in progress
/// keep their last checkpoint and release their claims, so that a requeued task resumes at
/// once), a second one exits at once. The `ctrlc` crate installs the handler portably without
/// unsafe signal code here.
pub fn stop_on_interrupt(stop: &Arc<AtomicBool>) {
    let stop = stop.clone();
    let _ = ctrlc::set_handler(move || {
        if stop.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        eprintln!(
            "\n[runner] stopping: finished realizations are kept; press Ctrl-C again to quit at once"
        );
    });
}

/// Whether `dir` takes new files (made if missing), probed with a temporary file named like
/// the cache's: a read-only cache or results folder is refused once, before anything is
/// computed, rather than after the work is done.
fn check_writable(dir: &Path, probe: &Path, what: &str) -> Result<(), String> {
    let made = std::fs::create_dir_all(dir).and_then(|()| std::fs::File::create(probe));
    let _ = std::fs::remove_file(probe);
    made.map(|_| ())
        .map_err(|e| format!("{what} is not writable ({e}): nothing computed"))
}

/// The folders this run will write into: the cache's when anything is to be computed, and the
/// compact results' when the run ends by writing them.
fn check_outputs(a: &RunOptions, plan: &Plan, cache: &Cache, work: &Work) -> Result<(), String> {
    if !work.pending.is_empty() {
        let what = format!("the cache folder {}", cache.dir().display());
        check_writable(cache.dir(), &cache.temp_path("probe"), &what)?;
    }
    if a.shard.is_none() && a.only.is_empty() && !a.no_report && cfg!(feature = "reports") {
        let out = results_path(plan, a.out.results.as_deref());
        let dir = out
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let probe = dir.join(format!(".probe.{}.tmp", std::process::id()));
        let what = format!(
            "the folder {} of the compact results {}",
            dir.display(),
            out.display()
        );
        check_writable(dir, &probe, &what)?;
    }
    Ok(())
}

/// `runner run`: computes what [`pending_work`] leaves, then renders the report and writes the
/// compact results beside it (not for a shard, nor with `no_report`). A plan with a target
/// runs round after round (`run_target`).
pub fn run(a: &RunOptions) -> i32 {
    let (plan, jobs) = match load_plan(&a.common).and_then(|p| Ok((p, default_jobs(a.jobs)?))) {
        Ok(pj) => pj,
        Err(c) => return c,
    };
    let plan = if a.only.is_empty() {
        plan
    } else {
        match select_points(&plan, &a.only) {
            Ok(keep) => plan.restricted(&keep),
            Err(e) => {
                eprintln!("error: {e}");
                return 2;
            }
        }
    };
    let cache = Cache::new(&a.common.cache_dir);
    if a.dry_run {
        let results = results_path(&plan, a.out.results.as_deref());
        let (shown, targets, round) = match crate::target::at_current_round(&plan, &cache, &results)
        {
            Some((sized, targets)) => (
                sized,
                crate::target::render(&plan, &targets),
                Some(crate::target::current_round(&targets)),
            ),
            None => (plan.clone(), String::new(), None),
        };
        let (held, _) = match compact_keys(&shown, a.out.results.as_deref()) {
            Ok(h) => h,
            Err(c) => return c,
        };
        print!(
            "{}",
            plan_summary(&shown, &cache, &held, jobs, a.shard, round)
        );
        print!("{targets}");
        return 0;
    }
    cache.remove_stale_temp_files();
    if a.handle_interrupts {
        stop_on_interrupt(&a.stop);
    }
    if plan.run.target.is_some() {
        return run_target(a, &plan, &cache, jobs);
    }
    let code = match compute_pending(a, &plan, &cache, jobs) {
        Ok(_) => 0,
        Err(code) => code,
    };
    if code == 130 {
        return 130;
    }
    code.max(finish(a, &plan, &cache))
}

/// Computes the realizations of `plan` that neither the cache nor the compact results hold
/// (of this shard); `Err`: the exit status of a failure.
fn compute_pending(a: &RunOptions, plan: &Plan, cache: &Cache, jobs: usize) -> Result<(), i32> {
    let (held, version) = compact_keys(plan, a.out.results.as_deref())?;
    // A version bump exists to recompute: another version's results are not done here.
    if let Some(v) = version.filter(|v| *v != plan.engine_version && !a.quiet) {
        eprintln!(
            "[runner] the compact results were computed with engine numerics `{v}`, this runner's are `{}`: none of them counts as done",
            plan.engine_version
        );
    }
    let work = pending_work(plan, cache, &held, a.shard);
    let corrupt = match &work {
        Ok(w) => &w.corrupt,
        Err((corrupt, _)) => corrupt,
    };
    for c in corrupt {
        eprintln!("warning: {c} — it will be recomputed");
    }
    let work = work.map_err(|(_, e)| {
        eprintln!("error: {e}");
        1
    })?;
    if let Err(e) = check_outputs(a, plan, cache, &work) {
        eprintln!("error: {e}");
        return Err(1);
    }
    match compute(a, plan, cache, &work, jobs) {
        0 => Ok(()),
        code => Err(code),
    }
}

/// A precision-targeted run: each round is the plan at every point's current size
/// ([`crate::target::at_current_round`], replayed from the cache), computed like a fixed plan;
/// the next round is decided once it is all in the cache. Ends when every point has met its
/// target or spent its budget (then the report), after one round for a shard (the other
/// shards' realizations decide the next), or when the rest is left to other runners.
fn run_target(a: &RunOptions, plan: &Plan, cache: &Cache, jobs: usize) -> i32 {
    let results = results_path(plan, a.out.results.as_deref());
    let mut previous: Option<Vec<crate::target::PointTarget>> = None;
    loop {
        let Some((round, targets)) = crate::target::at_current_round(plan, cache, &results) else {
            return 2;
        };
        // A round computed (or waited for) in full moves some point on; the same standing
        // again means its rest is claimed by runners this one does not wait for.
        if previous.as_ref() == Some(&targets) {
            eprintln!("[runner] the rest of this round is left to other runners: run again once they are done");
            return 0;
        }
        if crate::target::all_decided(&targets) {
            print!("{}", crate::target::render(plan, &targets));
            return finish(a, &round, cache);
        }
        if !a.quiet {
            eprint!("[runner] {}", crate::target::render(plan, &targets));
        }
        if let Err(code) = compute_pending(a, &round, cache, jobs) {
            return code;
        }
        if a.shard.is_some() {
            eprintln!("[runner] this shard's part of the round is done; the next round is decided once every shard's is (`runner slurm` submits it)");
            return 0;
        }
        previous = Some(targets);
    }
}

/// Runs the pending realizations on `jobs` threads and says what happened; 130 when
/// interrupted, 1 when a realization could not be stored.
fn compute(a: &RunOptions, plan: &Plan, cache: &Cache, work: &Work, jobs: usize) -> i32 {
    let (cached, compact_only) = (work.cached, work.compact_only);
    let of_compact = if compact_only > 0 {
        format!(" ({compact_only} of them only in the compact results)")
    } else {
        String::new()
    };
    let of_shard = a.shard.map_or(String::new(), |s| format!(" (shard {s})"));
    if !a.quiet || a.shard.is_some() {
        eprintln!(
            "[runner] {}{of_shard}: {} realizations, {cached} cached{of_compact}, {} to run on {jobs} threads",
            plan.name,
            work.mine.len(),
            work.pending.len()
        );
    }
    let mut opts = ExecOptions::new(jobs, a.quiet, a.stop.clone());
    opts.lease = Some(a.lease.clone());
    opts.wait_for_others = !a.no_wait;
    let summary = run_tasks(plan, cache, &work.pending, &opts);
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
    if a.stop.load(Ordering::SeqCst) || summary.interrupted > 0 {
        return 130;
    }
    if summary.errors.is_empty() {
        0
    } else {
        1
    }
}

/// After a run: the report and, beside it, the compact results, so that the two on disk always
/// agree (and a committed report regenerates from the committed results). A report of another
/// version's compact results (nothing of this one computed) leaves them as they are.
fn finish(a: &RunOptions, plan: &Plan, cache: &Cache) -> i32 {
    if a.shard.is_some() {
        eprintln!("[runner] shard done; `runner report` renders the report once every shard is");
        return 0;
    }
    if a.no_report {
        return 0;
    }
    if !a.only.is_empty() {
        eprintln!("[runner] --only ran a part of the plan: no report or compact results written (`runner report` renders what the cache holds)");
        return 0;
    }
    if !cfg!(feature = "reports") {
        eprintln!("[runner] built without the `reports` feature: no report rendered");
        return 0;
    }
    let rendered = render_cmd(plan, &a.common.manifest, cache, &a.out, true);
    let out = results_path(plan, a.out.results.as_deref());
    let exported = match (rendered.code, &rendered.other_numerics) {
        (0, None) => export_to(plan, cache, &out),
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
    rendered.code.max(exported)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifest::test_support::{plan, BASE};

    /// `--only` keeps the points whose coordinates it names, their tasks under the same keys
    /// and their cost; a key not swept or a value no point takes is refused, naming it.
    #[test]
    fn a_point_selection_keeps_the_named_points_and_their_keys() {
        let p = plan(&format!(
            "{BASE}sweep:\n  flow: [L7, L11]\n  rigidity: [1.0e-3, 2.0e-3, 4.0e-3]\n"
        ))
        .unwrap();
        let only = |args: &[&str]| -> Result<Plan, String> {
            let filters: Vec<PointFilter> = args.iter().map(|a| a.parse().unwrap()).collect();
            Ok(p.restricted(&select_points(&p, &filters)?))
        };
        let part = only(&["rigidity=1e-3,0.004", "flow=L11"]).unwrap();
        let coords: Vec<String> = part
            .points
            .iter()
            .map(|q| format!("{}/{}", q.coords["flow"], q.coords["rigidity"]))
            .collect();
        assert_eq!(coords, ["\"L11\"/0.001", "\"L11\"/0.004"]);
        let kept: Vec<&crate::plan::Task> = p
            .tasks
            .iter()
            .filter(|t| part.tasks.iter().any(|u| u.key == t.key))
            .collect();
        assert_eq!(kept.len(), 4);
        for (t, u) in kept.iter().zip(&part.tasks) {
            assert_eq!(
                (&t.key, t.seed, t.realization),
                (&u.key, u.seed, u.realization)
            );
            assert_eq!(p.points[t.point].coords, part.points[u.point].coords);
        }
        let whole = p.estimate.core_seconds;
        assert!((part.estimate.core_seconds - whole / 3.0).abs() < 1e-9 * whole);
        for (args, says) in [
            (
                ["radius=0.01"],
                "`radius` is not swept here (swept: flow, rigidity)",
            ),
            (
                ["rigidity=3e-3"],
                "no point has rigidity = 3e-3 (it takes 0.001, 0.002, 0.004)",
            ),
            (["flow=L9"], "no point has flow = L9"),
            (["rigidity=abc"], "no point has rigidity = abc"),
        ] {
            let e = only(&args).unwrap_err();
            assert!(e.contains(says), "{e}");
        }
        assert!("rigidity".parse::<PointFilter>().is_err());
        assert!("rigidity=1e-3,".parse::<PointFilter>().is_err());
    }

    /// What counts as done: a realization in the compact results is not computed again, and
    /// a shard sees only its own tasks.
    #[test]
    fn compact_results_count_as_done_and_shards_split_the_rest() {
        let p = plan(BASE).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::new(dir.path());
        let none = pending_work(&p, &cache, &HashSet::new(), None).unwrap();
        assert_eq!(
            (none.mine.len(), none.pending.len(), none.cached),
            (2, 2, 0)
        );
        let held: HashSet<String> = [p.tasks[1].key.clone()].into();
        let w = pending_work(&p, &cache, &held, None).unwrap();
        assert_eq!(w.pending, vec![0]);
        assert_eq!((w.cached, w.compact_only), (1, 1));
        let shards: Vec<Work> = (0..2)
            .map(|i| {
                let s: ShardSpec = format!("{i}/2").parse().unwrap();
                pending_work(&p, &cache, &HashSet::new(), Some(s)).unwrap()
            })
            .collect();
        let mut all: Vec<usize> = shards.iter().flat_map(|w| w.mine.clone()).collect();
        all.sort();
        assert_eq!(all, vec![0, 1]);
    }

    /// No compact results file: nothing is held, and the note says nothing.
    #[test]
    fn without_compact_results_nothing_is_held() {
        let p = plan(BASE).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("none.jsonl");
        let (held, version) = compact_held(&p, Some(&missing)).unwrap();
        assert!(held.is_empty() && version.is_none());
        assert_eq!(compact_note(&p, Some(&missing)), "");
        // An unreadable file is an error, not an empty set (computing beside it would end in
        // a report that cannot be rendered).
        std::fs::write(&missing, "not json\n").unwrap();
        assert!(compact_held(&p, Some(&missing)).is_err());
    }
}
