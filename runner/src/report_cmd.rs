//! `runner report` and `runner export-results`: a manifest's report rendered from its compact
//! results and the cache (nothing computed), and the compact results written.

use crate::cache::Cache;
use crate::gather::compact_results;
#[cfg(feature = "reports")]
use crate::gather::{report_input_with, report_plan};
use crate::plan::Plan;
use crate::results::{self, ResultsFile};
use crate::run_cmd::{load_plan_at_round, load_plan_at_shown_round, ManifestArgs};
use std::path::{Path, PathBuf};

/// Where a report reads compact results and templates, and where it is written.
#[derive(Clone, Debug)]
pub struct ReportDirs {
    /// Compact results: the report takes every realization they hold from them, the others
    /// from the cache; `run` computes none of them again and writes it (`None`: the default
    /// file, `results/NAME/PROFILE.jsonl`).
    pub results: Option<PathBuf>,
    pub reports_dir: PathBuf,
    /// `None`: `templates/` here, else in the nearest folder above the manifest that has one.
    pub templates_dir: Option<PathBuf>,
}

/// `runner report`.
#[derive(Clone, Debug)]
pub struct ReportOptions {
    pub common: ManifestArgs,
    pub out: ReportDirs,
}

/// `runner export-results`.
#[derive(Clone, Debug)]
pub struct ExportOptions {
    pub common: ManifestArgs,
    /// `None`: `results/NAME/PROFILE.jsonl`.
    pub out: Option<PathBuf>,
}

/// The `templates/` folder to use when none is given: so that `runner path/to/repo/experiments/
/// x.yaml` works from any folder.
#[cfg(feature = "reports")]
pub fn find_templates(manifest: &Path) -> PathBuf {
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

/// The compact results file of `plan`: `given`, else the default path when it exists.
/// `Err` when a file that should be read cannot be. `missing_ok`: a given file that does not
/// exist yet is none (for `run`, which writes it after the report).
#[cfg(feature = "reports")]
pub fn compact_file(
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
/// not the plan's (the compact results of another version or key scheme, which `run` must not
/// overwrite).
pub struct Rendered {
    pub code: i32,
    pub other_numerics: Option<String>,
}

#[cfg(not(feature = "reports"))]
pub fn render_cmd(_: &Plan, _: &Path, _: &Cache, _: &ReportDirs, _: bool) -> Rendered {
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
/// Renders `plan`'s report (see [`ReportDirs`]) and says where it is and how complete.
pub fn render_cmd(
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
    if shown.key_scheme != plan.key_scheme {
        eprintln!(
            "[runner] the report shows realizations keyed {} (`runner run` would compute them again, keyed {})",
            crate::gather::scheme_words(shown.key_scheme),
            crate::gather::scheme_words(plan.key_scheme)
        );
    }
    let (mut input, warnings, from_results) = report_input_with(&shown, cache, compact.as_ref());
    // The other committed results of the same configurations: those under `results/` here.
    let own = results_path(plan, dirs.results.as_deref());
    input.elsewhere = crate::holdings::elsewhere(&shown, Path::new("results"), Some(&own));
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
    let code = match crate::report::render(&input, &templates, &dirs.reports_dir) {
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
        other_numerics: (shown.engine_version != plan.engine_version
            || shown.key_scheme != plan.key_scheme)
            .then(|| shown.engine_version.clone()),
    }
}

/// `runner report`.
pub fn report(a: &ReportOptions) -> i32 {
    match load_plan_at_shown_round(&a.common, a.out.results.as_deref()) {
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
pub fn results_path(plan: &Plan, given: Option<&Path>) -> PathBuf {
    given.map_or_else(
        || results::default_path(Path::new("results"), &plan.name, &plan.profile),
        Path::to_path_buf,
    )
}

/// `runner export-results`.
pub fn export(a: &ExportOptions) -> i32 {
    match load_plan_at_round(&a.common, a.out.as_deref()) {
        Ok(plan) => export_to(
            &plan,
            &Cache::new(&a.common.cache_dir),
            &results_path(&plan, a.out.as_deref()),
        ),
        Err(c) => c,
    }
}

/// Writes `plan`'s compact results to `out`, keeping the realizations of an existing file that
/// the cache no longer holds, and, for a target, those of rounds that some points reached
/// ahead of the plan's.
pub fn export_to(plan: &Plan, cache: &Cache, out: &Path) -> i32 {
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
    // A target's points each at the furthest round they reached: a lockstep plan would drop
    // the realizations of a point run ahead of the others.
    let furthest = crate::target::furthest_plan(plan, cache, previous.as_ref());
    let exported = furthest.as_ref().unwrap_or(plan);
    let (file, warnings) = compact_results(exported, cache, previous.as_ref());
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
    let partial = if found < exported.tasks.len() {
        " — partial"
    } else {
        ""
    };
    println!(
        "compact results: {}: {found} of {} realizations, {:.2} MB{partial}",
        out.display(),
        exported.tasks.len(),
        size as f64 / 1e6
    );
    0
}
