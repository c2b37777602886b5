//! A report's input, gathered: the plan's realizations from its committed compact results
//! and the cache (at the numerics version they were computed with), the FTLE of their flows,
//! and the plan's metadata. Also the compact results of a plan, which hold what a report would
//! show. The layer below reports: nothing here renders.

use crate::cache::Cache;
use crate::key::CanonicalError;
use crate::plan::Plan;
use crate::record::RealizationRecord;
use crate::results::{Header, ResultsFile};
use crate::scan::scan;
use crate::settings::{KeyScheme, ReportSettings};
use std::borrow::Cow;
use std::collections::HashMap;

/// Everything a report needs; built by the runner from the manifest and the cache.
#[derive(Clone, Debug, Default)]
pub struct ReportInput {
    /// The manifest's name.
    pub name: String,
    /// File stem of the report and of its figure folder ([`crate::plan::Plan::report_stem`]);
    /// `None`: the name.
    pub stem: Option<String>,
    pub title: String,
    pub description: String,
    pub profile: String,
    /// The manifest as written (YAML text).
    pub manifest_text: String,
    /// The realizations' engine numerics version (that of the plan's keys).
    pub engine_version: String,
    /// This runner's, when it differs from `engine_version` (a report of results computed by
    /// an earlier runner): the report says so, and that `runner run` would recompute them.
    pub runner_engine_version: Option<String>,
    /// Names of the swept parameters, in manifest order.
    pub sweep_keys: Vec<String>,
    pub duration: f64,
    /// The least transient of any point; a point's own is [`ReportInput::transient_at`].
    pub transient: f64,
    pub transient_law: Option<crate::settings::SweptLaw>,
    pub samples_per_time: f64,
    pub settings: ReportSettings,
    /// Every realization of the plan found in the cache (missing ones are simply absent).
    pub records: Vec<RealizationRecord>,
    /// Realizations planned in total (to say how many are missing).
    pub planned: usize,
    /// Cached FTLE of the flows in the records (`runner ftle`); the report integrates nothing.
    pub ftle: Vec<crate::ftle::FtleResult>,
    /// Per point, where a `run.target` plan's precision target stands (empty without one).
    pub targets: Vec<crate::target::TargetSummary>,
    /// The realizations of the points' configurations in other committed compact results
    /// ([`crate::holdings::elsewhere`]; empty unless the caller looked).
    pub elsewhere: Vec<crate::holdings::Elsewhere>,
}

impl ReportInput {
    /// File stem of the report and of its figure folder.
    pub fn file_stem(&self) -> &str {
        self.stem.as_deref().unwrap_or(&self.name)
    }

    /// The transient the point at `coords` was read from.
    pub fn transient_at(&self, coords: &serde_json::Map<String, serde_json::Value>) -> f64 {
        crate::settings::law_at(self.transient, self.transient_law.as_ref(), coords)
    }
}

/// The plan whose realizations a report shows. Compact results computed by an earlier (or
/// other) numerics version, or keyed with their durations (record format 1, before issue 24),
/// are shown as they were keyed, `plan` rekeyed to find them, so that neither a version bump
/// nor the change of key scheme leaves a committed report unrenderable until it is
/// recomputed; without compact results, an old cache's duration-keyed records likewise. Unless
/// the cache already holds some of `plan`'s realizations: they are the newer results, and one
/// report shows one keying. Nothing is ever computed with the rekeyed plan.
pub fn report_plan<'a>(
    plan: &'a Plan,
    cache: &Cache,
    results: Option<&ResultsFile>,
) -> Result<Cow<'a, Plan>, CanonicalError> {
    let holds_some = |p: &Plan| p.tasks.iter().any(|t| cache.has_record(&t.key));
    if holds_some(plan) {
        return Ok(Cow::Borrowed(plan));
    }
    let (engine, scheme) = match results {
        Some(f) => (
            f.header.engine_version.as_str(),
            crate::results::scheme_of_version(f.header.version),
        ),
        None => (plan.engine_version.as_str(), KeyScheme::DurationKeyed),
    };
    if (engine, scheme) == (plan.engine_version.as_str(), plan.key_scheme) {
        return Ok(Cow::Borrowed(plan));
    }
    let shown = plan.with_engine_version(engine)?.with_key_scheme(scheme)?;
    if results.is_none() && !holds_some(&shown) {
        return Ok(Cow::Borrowed(plan));
    }
    Ok(Cow::Owned(shown))
}

/// How a key scheme keys realizations, in words.
pub fn scheme_words(scheme: KeyScheme) -> &'static str {
    match scheme {
        KeyScheme::DurationKeyed => "with their run durations (record format 1)",
        KeyScheme::Trajectory => "by trajectory (record format 2)",
    }
}

/// The report's input: the plan's records found in the cache (a partial cache gives a partial
/// report that says how many realizations it holds), and the warnings met reading them.
pub fn report_input(plan: &Plan, cache: &Cache) -> (ReportInput, Vec<String>) {
    let (input, warnings, _) = report_input_with(plan, cache, None);
    (input, warnings)
}

/// [`report_input`] with compact results: every realization they hold is taken from them (so
/// that a committed report regenerates from its committed results whatever the cache holds),
/// the others from the cache; FTLE results from the cache, else from them. Also returns how
/// many realizations came from them.
pub fn report_input_with(
    plan: &Plan,
    cache: &Cache,
    results: Option<&ResultsFile>,
) -> (ReportInput, Vec<String>, usize) {
    // A record may have been computed by another manifest with the same scene: its sweep
    // coordinates are those of this plan.
    let scan = scan(plan, cache, |t, mut r| {
        r.point = plan.points[t.point].coords.clone();
        r
    });
    let mut warnings = scan.corrupt.clone();
    warnings.extend(scan.io_errors.iter().cloned());
    // Those long enough for the plan, read at its length (as the cache's are).
    let point_of: HashMap<&str, usize> = plan
        .tasks
        .iter()
        .map(|t| (t.key.as_str(), t.point))
        .collect();
    let compact: HashMap<&str, RealizationRecord> = results
        .map(|f| {
            f.realizations
                .iter()
                .filter_map(|r| {
                    let run = plan.run_of(*point_of.get(r.key.as_str())?);
                    Some((r.key.as_str(), r.clone().prefix(&run)?))
                })
                .collect()
        })
        .unwrap_or_default();
    if let Some(f) = results {
        warnings.extend(mismatch(plan, &f.header, scan.found()));
    }
    let mut from_results = 0;
    let records: Vec<RealizationRecord> = scan
        .records
        .into_iter()
        .zip(&plan.tasks)
        .filter_map(|(cached, t)| match compact.get(t.key.as_str()) {
            // The committed record first: the cache's has the same results bit for bit (the
            // key fixes them) but its own provenance and timings, which would change the report.
            Some(r) => {
                let mut r = r.clone();
                r.point = plan.points[t.point].coords.clone();
                from_results += 1;
                Some(r)
            }
            None => cached,
        })
        .collect();
    let ftle = ftle_of_flows(plan, cache, results, &records);
    let input = ReportInput {
        name: plan.name.clone(),
        stem: Some(plan.report_stem.clone()),
        title: plan.title.clone(),
        description: plan.description.clone(),
        profile: plan.profile.clone(),
        manifest_text: plan.manifest_text.clone(),
        engine_version: plan.engine_version.clone(),
        runner_engine_version: (!plan.is_this_runners_numerics())
            .then(|| engine::NUMERICS_VERSION.to_string()),
        sweep_keys: plan.sweep_keys.clone(),
        // A target sizes each point: the longest one's (a fixed plan's is the run block's).
        duration: (0..plan.points.len())
            .map(|i| plan.run_of(i).duration)
            .fold(plan.run.duration, f64::max),
        transient: plan.run.transient,
        transient_law: plan.run.transient_law.clone(),
        samples_per_time: plan.run.samples_per_time,
        settings: plan.report.clone(),
        planned: plan.tasks.len(),
        records,
        ftle,
        targets: crate::target::standing(plan, cache, results)
            .map(|t| crate::target::summaries(plan, &t))
            .unwrap_or_default(),
        elsewhere: Vec::new(),
    };
    (input, warnings, from_results)
}

/// Why compact results with header `h` do not (all) belong to `plan`, if they do not; `found`
/// is the number of realizations the cache holds.
fn mismatch(plan: &Plan, h: &Header, found: usize) -> Option<String> {
    if h.engine_version != plan.engine_version {
        Some(format!(
            "the compact results were computed with engine numerics `{}`, this plan is keyed at `{}`: none of them belong to it, only the {} realization(s) the cache holds at `{}` are used",
            h.engine_version,
            plan.engine_version,
            found,
            plan.engine_version
        ))
    } else if crate::results::scheme_of_version(h.version) != plan.key_scheme {
        Some(format!(
            "the compact results (version {}) are keyed {}, this plan {}: none of them belong to it, only the {} realization(s) the cache holds are used",
            h.version,
            scheme_words(crate::results::scheme_of_version(h.version)),
            scheme_words(plan.key_scheme),
            found,
        ))
    } else if (h.name.as_str(), h.profile.as_str()) != (&plan.name, &plan.profile) {
        Some(format!(
            "the compact results are those of `{}` profile `{}`, not of `{}` profile `{}`; only realizations with the same settings are used",
            h.name, h.profile, plan.name, plan.profile
        ))
    } else {
        None
    }
}

/// The FTLE result of each flow the records use (in order of flow label), from the cache, else
/// from the compact results.
fn ftle_of_flows(
    plan: &Plan,
    cache: &Cache,
    results: Option<&ResultsFile>,
    records: &[RealizationRecord],
) -> Vec<crate::ftle::FtleResult> {
    let mut flows: Vec<String> = records
        .iter()
        .map(|r| crate::format::flow_label(&r.settings.scene.flow))
        .collect();
    flows.sort();
    flows.dedup();
    flows
        .iter()
        .filter_map(|f| {
            // Keyed like the realizations: an earlier version's results carry its FTLE.
            let settings = crate::ftle::FtleSettings {
                engine: plan.engine_version.clone(),
                ..crate::ftle::FtleSettings::default_for(f)?
            };
            crate::ftle::load(cache.dir(), &settings).or_else(|| {
                results?
                    .header
                    .ftle
                    .iter()
                    .find(|r| r.settings == settings)
                    .cloned()
            })
        })
        .collect()
}

/// The compact results of `plan`: its realizations from `previous` where it holds them (so
/// that exporting again never changes or loses committed realizations), else from the cache,
/// with the conformations the report keeps. Returns them with the warnings met and the number of realizations found.
pub fn compact_results(
    plan: &Plan,
    cache: &Cache,
    previous: Option<&ResultsFile>,
) -> (ResultsFile, Vec<String>) {
    // Every sample from the least transient, so that the file serves any later law as well
    // (the plan is copied only when it has a law).
    let read: Cow<Plan> = match plan.run.transient_law {
        Some(_) => {
            let mut floor = plan.clone();
            floor.run.transient_law = None;
            Cow::Owned(floor)
        }
        None => Cow::Borrowed(plan),
    };
    let (mut input, warnings, _) = report_input_with(&read, cache, previous);
    crate::selection::retain_snapshots(&mut input.records);
    // The targets' standing as the plan reads its points.
    if plan.run.transient_law.is_some() {
        input.targets = crate::target::standing(plan, cache, previous)
            .map(|t| crate::target::summaries(plan, &t))
            .unwrap_or_default();
    }
    let header = Header {
        format: crate::results::FORMAT.into(),
        version: crate::results::version_of(plan.key_scheme),
        name: plan.name.clone(),
        profile: plan.profile.clone(),
        engine_version: plan.engine_version.clone(),
        realizations: input.records.len(),
        ftle: input.ftle,
        targets: input.targets,
    };
    (
        ResultsFile {
            header,
            realizations: input.records,
        },
        warnings,
    )
}

/// The realizations of every point of `plan` as a report sees them ([`report_input_with`]:
/// its committed compact results, `results/NAME/PROFILE.jsonl` under `results_root`, first, at
/// their numerics version while the cache holds none at this runner's, [`report_plan`]; then
/// the cache). Returns the plan they are keyed by and, per point, its records in realization
/// order.
pub fn records_by_point(
    plan: &Plan,
    cache: &Cache,
    results_root: &std::path::Path,
) -> Result<(Plan, Vec<Vec<RealizationRecord>>), String> {
    let path = crate::results::default_path(results_root, &plan.name, &plan.profile);
    let compact = if path.is_file() {
        Some(ResultsFile::read(&path).map_err(|e| e.to_string())?)
    } else {
        None
    };
    let plan = report_plan(plan, cache, compact.as_ref())
        .map_err(|e| e.to_string())?
        .into_owned();
    let (input, _, _) = report_input_with(&plan, cache, compact.as_ref());
    let mut by_point = vec![Vec::new(); plan.points.len()];
    for r in input.records {
        // Records carry their point's coordinates (set from the plan).
        if let Some(i) = plan.points.iter().position(|p| p.coords == r.point) {
            by_point[i].push(r);
        }
    }
    Ok((plan, by_point))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::execute::{run_tasks, ExecOptions};
    use crate::manifest::parse;
    use std::sync::atomic::AtomicBool;
    use std::sync::Arc;

    /// Two lengths, the longer read from t = 1.5 by the law, the shorter from the floor 0.5.
    fn plan() -> Plan {
        let text = "name: t\nscene:\n  points: 32\n  contact_force: off\nrun:\n  duration: 2\n  transient: 0.5\n  transient_law: {by: length, points: [[1, 0.25], [1.5, 1.5]]}\n  realizations: 2\nsweep:\n  length: [1, 1.5]\n";
        parse(
            text,
            "t.yaml",
            std::path::Path::new("."),
            &Default::default(),
        )
        .unwrap()
    }

    fn first_times(records: &[RealizationRecord], length: f64) -> Vec<f64> {
        records
            .iter()
            .filter(|r| r.point["length"].as_f64() == Some(length))
            .map(|r| r.series.time[0])
            .collect()
    }

    #[test]
    fn each_point_is_read_from_its_own_transient_and_compact_results_keep_the_floor() {
        let plan = plan();
        assert_eq!(plan.run_of(0).transient, 0.5);
        assert_eq!(plan.run_of(1).transient, 1.5);
        let dir = tempfile::tempdir().unwrap();
        let cache = Cache::new(dir.path());
        let opts = ExecOptions::new(1, true, Arc::new(AtomicBool::new(false)));
        let tasks: Vec<usize> = (0..plan.tasks.len()).collect();
        assert_eq!(run_tasks(&plan, &cache, &tasks, &opts).computed, 4);
        let (input, warnings) = report_input(&plan, &cache);
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(first_times(&input.records, 1.0), [0.5, 0.5]);
        assert_eq!(first_times(&input.records, 1.5), [1.5, 1.5]);
        // 4 samples per turnover time: t = 1.5, 1.75, 2.
        assert!(input
            .records
            .iter()
            .all(|r| r.series.len() == if r.point["length"] == 1.5 { 3 } else { 7 }));
        // The compact results hold both points from the floor, and read back as the cache does.
        let (compact, _) = compact_results(&plan, &cache, None);
        assert_eq!(first_times(&compact.realizations, 1.5), [0.5, 0.5]);
        let empty = Cache::new(dir.path().join("empty"));
        let (again, _, from_results) = report_input_with(&plan, &empty, Some(&compact));
        assert_eq!(from_results, 4);
        assert_eq!(first_times(&again.records, 1.5), [1.5, 1.5]);
        let lengths =
            |i: &ReportInput| i.records.iter().map(|r| r.series.len()).collect::<Vec<_>>();
        assert_eq!(lengths(&again), lengths(&input));
    }
}
