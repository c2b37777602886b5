//! Reading a plan's records back from the cache: for `plan`, `status`, `run` (what is left
//! to do) and `report`. The folder is the index: one record file per key, read one at a time.

use crate::cache::{Cache, CacheError};
use crate::plan::{Plan, Task};
use crate::record::RealizationRecord;
use crate::report::{render_report_with, ReportError, ReportInput};
use std::path::{Path, PathBuf};

/// What the cache holds for each task of a plan: `f` of each valid record (records are parsed
/// one at a time and dropped unless `f` keeps them).
pub struct CacheScan<T> {
    /// One entry per task of the plan, in plan order.
    pub records: Vec<Option<T>>,
    /// Records that are truncated, foreign or under the wrong name (recomputed by `run`).
    pub corrupt: Vec<String>,
    /// Records that could not be read at all.
    pub io_errors: Vec<String>,
}

impl<T> CacheScan<T> {
    pub fn found(&self) -> usize {
        self.records.iter().filter(|r| r.is_some()).count()
    }
}

pub fn scan<T>(
    plan: &Plan,
    cache: &Cache,
    f: impl Fn(&Task, RealizationRecord) -> T,
) -> CacheScan<T> {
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

/// The report's input: the plan's records found in the cache (a partial cache gives a partial
/// report that says how many realizations it holds), and the warnings met reading them.
pub fn report_input(plan: &Plan, cache: &Cache) -> (ReportInput, Vec<String>) {
    // A record may have been computed by another manifest with the same scene: its sweep
    // coordinates are those of this plan.
    let scan = scan(plan, cache, |t, mut r| {
        r.point = plan.points[t.point].coords.clone();
        r
    });
    let mut warnings = scan.corrupt.clone();
    warnings.extend(scan.io_errors.iter().cloned());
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
        records: scan.records.into_iter().flatten().collect(),
        ftle: Vec::new(),
    };
    let mut flows: Vec<String> = input
        .records
        .iter()
        .map(|r| crate::report::analysis::flow_label(&r.settings.scene.flow))
        .collect();
    flows.sort();
    flows.dedup();
    let input = ReportInput {
        ftle: crate::ftle_cmd::cached(cache.dir(), &flows),
        ..input
    };
    (input, warnings)
}

/// Renders `plan`'s report from the cache alone into `reports_dir`.
pub fn render(
    input: &ReportInput,
    templates: &Path,
    reports_dir: &Path,
) -> Result<PathBuf, ReportError> {
    render_report_with(input, templates, reports_dir, Some(unknotting_number))
}

/// Unknotting number of a prime knot name as the analyser prints it (`3_1`, `+5_2`, `-7_4`),
/// from the KnotInfo table; `None` for composites and for knots whose number is only bounded.
pub fn unknotting_number(name: &str) -> Option<u32> {
    let t = engine::knot::table::table();
    t.unknotting(&name.parse().ok()?)?.exact()
}
