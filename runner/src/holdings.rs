//! `runner status`'s count of the statistics held per configuration (issue 24): for each point
//! of a plan, the turnover times the cache and every committed compact results file hold of
//! its configuration ([`crate::settings::TaskSettings::configuration`]), whichever manifest
//! computed them; and a report's list of the other committed results of its points'
//! configurations ([`elsewhere`]).

use crate::cache::Cache;
use crate::key::CanonicalError;
use crate::plan::{KeyScheme, Plan, PointIdentity, TaskSettings};
use crate::record::RealizationRecord;
use crate::results::ResultsFile;
use std::collections::{BTreeMap, HashMap};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Realizations and the turnover times they were simulated to.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Held {
    pub realizations: usize,
    pub turnover_times: f64,
}

impl Held {
    fn add(&mut self, r: &RealizationRecord) {
        self.realizations += 1;
        self.turnover_times += r.simulated_duration();
    }
}

/// What one point's configuration has, where.
#[derive(Clone, Debug, PartialEq)]
pub struct PointHoldings {
    /// Trajectory-keyed records in the cache (indices 0.. as long as they are found, and every
    /// index of the plan).
    pub cache: Held,
    /// Per committed file and numerics version: trajectory-keyed realizations (format 2), and
    /// duration-keyed ones (format 1, their own seeds: independent of every other file's).
    pub results: Vec<(PathBuf, String, Held, Held)>,
}

/// The holdings of every point of `plan`, from `cache` and the `*.jsonl` files in the
/// subfolders of `results_root`; unreadable files are named in the warnings.
pub fn holdings(
    plan: &Plan,
    cache: &Cache,
    results_root: &Path,
) -> (Vec<PointHoldings>, Vec<String>) {
    let mut warnings = Vec::new();
    let identity = plan.run.identity(KeyScheme::Trajectory);
    let configurations = configurations(plan);
    type PerFile = BTreeMap<(PathBuf, String), (Held, Held)>;
    let mut by_configuration: HashMap<&str, PerFile> = HashMap::new();
    for path in compact_files(results_root) {
        let file = match ResultsFile::read(&path) {
            Ok(f) => f,
            Err(e) => {
                warnings.push(e.to_string());
                continue;
            }
        };
        for r in &file.realizations {
            let Ok(c) = r.settings.configuration() else {
                continue;
            };
            let Some(ours) = configurations.iter().flatten().find(|x| **x == c) else {
                continue;
            };
            let (trajectory, legacy) = by_configuration
                .entry(ours.as_str())
                .or_default()
                .entry((path.clone(), r.engine_version.clone()))
                .or_default();
            match r.format() {
                1 => legacy.add(r),
                _ => trajectory.add(r),
            }
        }
    }
    let points = plan
        .points
        .iter()
        .enumerate()
        .map(|(pi, p)| {
            let mut in_cache = Held::default();
            if let Ok(id) =
                PointIdentity::new(&p.spec, &identity, &plan.analysis, &plan.engine_version)
            {
                for index in 0.. {
                    match cache.load_record(&id.realization(index).0) {
                        Ok(Some(r)) => in_cache.add(&r),
                        _ if index < plan.run.realizations => {}
                        _ => break,
                    }
                }
            }
            let results = configurations[pi]
                .as_deref()
                .and_then(|c| by_configuration.get(c))
                .map(|files| {
                    files
                        .iter()
                        .map(|((f, v), (t, l))| (f.clone(), v.clone(), t.clone(), l.clone()))
                        .collect()
                })
                .unwrap_or_default();
            PointHoldings {
                cache: in_cache,
                results,
            }
        })
        .collect();
    (points, warnings)
}

/// Another committed results file's realizations of one point's configuration, as a report
/// lists them beside its own (issue 24): where else the same statistics are held.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Elsewhere {
    /// Index into the plan's points.
    #[serde(skip)]
    pub point: usize,
    /// That point's sweep coordinates.
    #[serde(skip)]
    pub coords: serde_json::Map<String, serde_json::Value>,
    /// The file under the results folder, without `.jsonl`: `NAME/PROFILE`.
    pub results: String,
    pub engine_version: String,
    /// Record format: 1 (keyed with the duration, the file's own seeds) or 2.
    pub format: u32,
    pub realizations: usize,
    /// Turnover times simulated, transients included.
    pub turnover_times: f64,
    /// Start-corrected P of these realizations and its 95 % interval (`None` where not finite).
    pub p: Option<f64>,
    pub interval_95: Option<[f64; 2]>,
}

/// The configuration of each point of `plan` (`None` where it cannot be hashed), by `of`.
fn configurations_by(
    plan: &Plan,
    of: fn(&TaskSettings) -> Result<String, CanonicalError>,
) -> Vec<Option<String>> {
    let identity = plan.run.identity(KeyScheme::Trajectory);
    let configuration = |pi: usize| {
        let task = plan.tasks.iter().find(|t| t.point == pi)?;
        let mut s = plan.settings(task);
        s.run = identity.clone();
        of(&s).ok()
    };
    (0..plan.points.len()).map(configuration).collect()
}

/// The configuration of each point of `plan` ([`TaskSettings::configuration`]).
fn configurations(plan: &Plan) -> Vec<Option<String>> {
    configurations_by(plan, TaskSettings::configuration)
}

/// What P's statistics depend on: the configuration with the analysis settings that change
/// only what a record keeps, not whether a sample is knotted, at fixed values — the
/// conformations kept (`snapshots`, `transition_interval`) and whether the knotted portion is
/// located (`knot.locate`). So that realizations of the same trajectories and knot indicator
/// (scene, sampling, closure, knot analysis on or off) are listed together, whichever
/// manifest kept which conformations.
pub fn statistics_configuration(s: &TaskSettings) -> Result<String, CanonicalError> {
    let mut s = s.clone();
    s.analysis.snapshots = 0;
    s.analysis.transition_interval = None;
    s.analysis.knot.locate = true;
    s.configuration()
}

/// For each point of `plan`, the realizations of its statistics' configuration
/// ([`statistics_configuration`]) in every compact results file under `results_root` but
/// `own` (the report's own) and those of the plan's own name and profile, per file, numerics
/// version and record format, with their P: records of format 1 as they are (their transient
/// is in their key), those of format 2 after the point's transient. Unreadable files are left out
/// (`runner status` names them). Ordered by point, then file, version and format; only
/// committed files are read, so that a report lists the same whatever the cache holds.
pub fn elsewhere(plan: &Plan, results_root: &Path, own: Option<&Path>) -> Vec<Elsewhere> {
    let configurations = configurations_by(plan, statistics_configuration);
    let own = own.and_then(|p| p.canonicalize().ok());
    type Group = (usize, PathBuf, String, u32);
    let mut groups: BTreeMap<Group, Vec<RealizationRecord>> = BTreeMap::new();
    for path in compact_files(results_root) {
        if own.is_some() && path.canonicalize().ok() == own {
            continue;
        }
        let Ok(file) = ResultsFile::read(&path) else {
            continue;
        };
        // The plan's own results, wherever they are read from, are not another's.
        if (file.header.name.as_str(), file.header.profile.as_str())
            == (plan.name.as_str(), plan.profile.as_str())
        {
            continue;
        }
        for r in file.realizations {
            let Ok(c) = statistics_configuration(&r.settings) else {
                continue;
            };
            for (pi, _) in
                (configurations.iter().enumerate()).filter(|(_, x)| x.as_ref() == Some(&c))
            {
                let group = (pi, path.clone(), r.engine_version.clone(), r.format());
                groups.entry(group).or_default().push(r.clone());
            }
        }
    }
    groups
        .into_iter()
        .map(|((point, path, engine_version, format), records)| {
            let turnover_times = records
                .iter()
                .map(RealizationRecord::simulated_duration)
                .sum();
            let read: Vec<RealizationRecord> = records
                .into_iter()
                .filter_map(|r| {
                    let mut run = plan.run_of(point);
                    run.duration = r.simulated_duration();
                    r.prefix(&run)
                })
                .collect();
            let series: Vec<&engine::stats::KnotSeries> = read.iter().map(|r| &r.series).collect();
            let e = engine::stats::knot_probability(&series);
            let (low, high) = e.interval_95();
            let results = path
                .strip_prefix(results_root)
                .unwrap_or(&path)
                .with_extension("")
                .display()
                .to_string();
            Elsewhere {
                point,
                coords: plan.points[point].coords.clone(),
                results,
                engine_version,
                format,
                realizations: read.len(),
                turnover_times,
                p: e.interval.p.is_finite().then_some(e.interval.p),
                interval_95: (low.is_finite() && high.is_finite()).then_some([low, high]),
            }
        })
        .collect()
}

/// `<root>/<name>/<profile>.jsonl`, sorted.
fn compact_files(root: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root)
        .into_iter()
        .flatten()
        .flatten()
        .flat_map(|d| std::fs::read_dir(d.path()).into_iter().flatten().flatten())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "jsonl"))
        .collect();
    files.sort();
    files
}

/// The holdings as `runner status` prints them, each point under its label; results of a
/// numerics version other than `engine` are marked with theirs.
pub fn render(points: &[PointHoldings], labels: &[String], engine: &str) -> String {
    let mut out = String::from(
        "held per configuration (the same settings share realizations across manifests):\n",
    );
    // The turnover times are summed over the realizations, which may differ in length.
    let held = |h: &Held| {
        format!(
            "{} realizations, {} turnover times in all",
            h.realizations, h.turnover_times
        )
    };
    for (p, label) in points.iter().zip(labels) {
        let _ = write!(out, "  {label}: cache {}", held(&p.cache));
        for (f, version, trajectory, legacy) in &p.results {
            let mut notes: Vec<&str> = Vec::new();
            if version != engine {
                notes.push(version);
            }
            for (h, format) in [(trajectory, None), (legacy, Some("format 1, own seeds"))] {
                if h.realizations == 0 {
                    continue;
                }
                let notes: Vec<&str> = notes.iter().copied().chain(format).collect();
                let _ = write!(out, "; {} {}", f.display(), held(h));
                if !notes.is_empty() {
                    let _ = write!(out, " ({})", notes.join(", "));
                }
            }
        }
        out.push('\n');
    }
    out
}
