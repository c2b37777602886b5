//! Experiment manifests: raw YAML → validated [`Plan`].
//!
//! Phase 1 parses YAML into `serde_yaml::Value` and checks every block against its raw serde type
//! (`deny_unknown_fields`), key by key, so that an error names the key, its line and — for an
//! unknown key — the nearest valid one. Phase 2 merges the selected profile, expands the sweep,
//! resolves each point's scene with [`crate::scene::SceneConfig::resolve`], hashes every realization and
//! estimates the cost. Nothing is computed and no file is written. Schema: README "Manifests".
//!
//! One module per job: [`lines`] (YAML positions), [`suggest`] ("did you mean"), `check` (the
//! per-key check every block goes through), `raw` (the serde types), `profiles`, `sweep`,
//! `blocks` (run/analysis/scene rules) and `build` (points, estimate, keys).

mod blocks;
mod build;
mod check;
mod error;
pub mod lines;
mod profiles;
mod raw;
pub mod suggest;
mod sweep;

pub use build::{
    MAX_CACHE_BYTES, MAX_TASKS, MAX_TASK_BYTES, MAX_TASK_CORE_HOURS, MAX_TOTAL_CORE_HOURS,
};
pub use error::ManifestError;
pub use lines::LineIndex;
pub use profiles::BASE_PROFILE;
pub use raw::{Combine, RawAnalysisExtra, RawManifest, RawProfile, RawRun};
pub use suggest::{did_you_mean, edit_distance};

use crate::plan::Plan;
use crate::settings::ReportSettings;
use check::{describe, parse_block};
use engine::stats::fit::FitModel;
use error::Ctx;
use serde_yaml::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Options for [`load`].
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// `--profile`; `None` uses the manifest's `default_profile` (or the base values).
    pub profile: Option<String>,
}

/// Reads and validates a manifest file.
pub fn load(path: &Path, opts: &LoadOptions) -> Result<Plan, ManifestError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ManifestError {
        file: file.clone(),
        key: "manifest".into(),
        line: None,
        message: format!("cannot read the file: {e}"),
        hint: None,
    })?;
    let base_dir = path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    parse(&text, &file, &base_dir, opts)
}

/// Parses and validates manifest text. `base_dir` resolves relative paths (initial curves).
/// Long because it is the pipeline in order (YAML, profile layers, blocks, sweep, points,
/// estimate, tasks), each step one call; it reads as the manifest's reference does.
pub fn parse(
    text: &str,
    file: &str,
    base_dir: &Path,
    opts: &LoadOptions,
) -> Result<Plan, ManifestError> {
    let lines = LineIndex::new(text);
    let ctx = Ctx {
        file: file.to_string(),
        lines: &lines,
    };
    let doc: Value = serde_yaml::from_str(text).map_err(|e| {
        let line = e.location().map(|l| l.line());
        let key = line
            .and_then(|l| lines.key_at(l))
            .unwrap_or("manifest")
            .to_string();
        ManifestError {
            file: file.to_string(),
            key,
            line,
            message: format!(
                "invalid YAML: {}",
                e.to_string().split(" at line ").next().unwrap_or("")
            ),
            hint: None,
        }
    })?;
    let top = match doc {
        Value::Mapping(m) => m,
        Value::Null => {
            return Err(ctx.err(
                "manifest",
                "the file is empty: expected keys name, scene, run, …",
            ))
        }
        other => {
            return Err(ctx.err(
                "manifest",
                format!("expected a mapping of keys, found {}", describe(&other)),
            ))
        }
    };
    let raw: RawManifest = parse_block(&ctx, "", &top)?;

    let name = raw
        .name
        .clone()
        .ok_or_else(|| ctx.err("name", "is required (used for the report's file name)"))?;
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        return Err(ctx.err(
            "name",
            format!("`{name}` must be non-empty and use only letters, digits, `_` and `-`"),
        ));
    }

    let sel = profiles::select(&ctx, &raw, opts.profile.as_deref())?;
    let scene = sel.layer("scene", raw.scene.as_ref(), |p| p.scene.as_ref());
    let scene_keys = blocks::scene_keys();
    blocks::check_scene(&ctx, &scene, &scene_keys)?;
    let run_block = sel.layer("run", raw.run.as_ref(), |p| p.run.as_ref());
    let run = blocks::resolve_run(&ctx, &run_block)?;
    let analysis_block = sel.layer("analysis", raw.analysis.as_ref(), |p| p.analysis.as_ref());
    let analysis = blocks::resolve_analysis(&ctx, &analysis_block)?;
    let report: ReportSettings = match &raw.report {
        Some(m) => parse_block(&ctx, "report", m)?,
        None => ReportSettings::default(),
    };
    check_transition(&ctx, &analysis_block, &run, &analysis, &report)?;
    check_fit_range(&ctx, &report)?;

    let sweep = sel.layer("sweep", raw.sweep.as_ref(), |p| p.sweep.as_ref());
    let combine = sel
        .profile
        .as_ref()
        .and_then(|(_, p)| p.combine)
        .or(raw.combine)
        .unwrap_or_default();
    let explicit_sweep = raw.sweep.is_some() || sel.part(|p| p.sweep.as_ref()).is_some();
    let axes = sweep::expand_sweep(&ctx, &sweep, &scene_keys, explicit_sweep)?;
    let combos = sweep::combine_axes(&ctx, &sweep, &axes, combine)?;

    let blocks = build::Blocks {
        scene: &scene,
        sweep: &sweep,
        run_block: &run_block,
        scene_keys: &scene_keys,
        run: &run,
        analysis: &analysis,
    };
    let points = build::points(&ctx, &blocks, &combos, base_dir)?;
    // Estimate before hashing, so that an absurd plan is refused cheaply.
    let estimate = build::estimate(&ctx, &blocks, &points)?;
    build::check_target_reach(&ctx, &blocks, &points)?;
    let sweep_keys: Vec<String> = axes.iter().map(|(k, _)| k.clone()).collect();
    build::check_swept_laws(&ctx, &blocks, &sweep_keys, &points)?;
    // A manifest's plan is keyed at this runner's numerics: the one it can compute.
    let engine_version = engine::NUMERICS_VERSION;
    let tasks = build::tasks(&ctx, &blocks, &points, engine_version)?;

    let profile = sel.requested.unwrap_or_else(|| BASE_PROFILE.into());
    let default_profile = raw.default_profile.as_deref().unwrap_or(BASE_PROFILE);
    let report_stem = if profile == default_profile {
        name.clone()
    } else {
        format!("{name}.{profile}")
    };
    Ok(Plan {
        name: name.clone(),
        title: raw.title.clone().unwrap_or(name),
        description: raw.description.clone().unwrap_or_default(),
        profile,
        report_stem,
        manifest_text: text.to_string(),
        run,
        analysis,
        report,
        sweep_keys,
        points,
        tasks,
        estimate,
        engine_version: engine_version.into(),
        key_scheme: crate::settings::KeyScheme::Trajectory,
    })
}

/// The tight-knot transition: frames at least a sample interval apart, and its report panel
/// only where the frames are kept (else the figure could never be drawn).
fn check_transition(
    ctx: &Ctx,
    analysis_block: &profiles::Layered,
    run: &crate::settings::RunSettings,
    analysis: &crate::settings::AnalysisSettings,
    report: &ReportSettings,
) -> Result<(), ManifestError> {
    let interval = 1.0 / run.samples_per_time;
    if let Some(t) = analysis.transition_interval {
        if t < interval * (1.0 - 1e-9) {
            return Err(ctx.err(
                &analysis_block.origin_of("transition_interval", "analysis"),
                format!(
                    "{t} is shorter than the sample interval 1/run.samples_per_time = {interval}: frames are taken from the samples"
                ),
            ));
        }
    }
    if report
        .panels
        .contains(&crate::settings::Panel::TightTransition)
        && analysis.transition_interval.is_none()
    {
        let mut e = ctx.err(
            "report.panels",
            "`tight_transition` draws the frames that `analysis.transition_interval` keeps, and it is not set",
        );
        e.hint = Some("set `analysis.transition_interval: 10` (turnover times between frames, as in Favier Fig. 6b)".into());
        return Err(e);
    }
    Ok(())
}

/// Each `report.fit_range` entry names a law's abscissa and an interval with finite ends in
/// increasing order.
fn check_fit_range(ctx: &Ctx, report: &ReportSettings) -> Result<(), ManifestError> {
    let abscissas: Vec<&str> = [FitModel::GammaExponential, FitModel::LengthPowerLaw]
        .into_iter()
        .map(crate::settings::abscissa)
        .collect();
    for (key, &[lo, hi]) in &report.fit_range {
        let field = format!("report.fit_range.{key}");
        if !abscissas.contains(&key.as_str()) {
            return Err(ctx.err(
                &field,
                format!(
                    "`{key}` is no fitted law's abscissa: expected one of {}",
                    abscissas.join(", ")
                ),
            ));
        }
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(ctx.err(
                &field,
                format!("[{lo}, {hi}] is not an interval: two finite numbers, the lower first"),
            ));
        }
    }
    Ok(())
}

/// YAML scalar/list → JSON (for sweep coordinates in records).
pub fn yaml_to_json(v: &Value) -> serde_json::Value {
    serde_json::to_value(v).unwrap_or(serde_json::Value::Null)
}

/// Names of the scene keys a manifest accepts (for docs and tests).
pub fn manifest_scene_keys() -> BTreeSet<String> {
    blocks::scene_keys().into_iter().collect()
}

/// A small manifest and its plan, for the tests here and in [`crate::key`].
#[cfg(test)]
pub(crate) mod test_support {
    use super::*;

    pub fn plan(text: &str) -> Result<Plan, ManifestError> {
        parse(text, "test.yaml", Path::new("."), &LoadOptions::default())
    }

    pub const BASE: &str = "name: t\nscene:\n  flow: L7\n  points: 16\n  contact_force: off\nrun:\n  duration: 2\n  realizations: 2\n";
}

#[cfg(test)]
mod tests {
    use super::test_support::{plan, BASE};
    use super::*;

    #[test]
    fn line_index_follows_nesting() {
        let idx = LineIndex::new("name: a\nscene:\n  rigidity: 1\n  flow: L7\nprofiles:\n  quick:\n    run:\n      duration: 3 # c\n");
        assert_eq!(idx.line_of("scene.rigidity"), Some(3));
        assert_eq!(idx.line_of("profiles.quick.run.duration"), Some(8));
        assert_eq!(idx.line_of("scene.flow.abc"), Some(4));
        assert_eq!(idx.key_at(7), Some("profiles.quick.run"));
    }

    #[test]
    fn edit_distance_known_values() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("rigidty", "rigidity"), 1);
        assert_eq!(
            did_you_mean("rigidty", ["length", "rigidity"]),
            Some("did you mean `rigidity`?".into())
        );
        assert_eq!(did_you_mean("zzzzzz", ["length", "rigidity"]), None);
    }

    #[test]
    fn product_and_zip() {
        let p = plan(&format!(
            "{BASE}sweep:\n  rigidity: [1e-3, 1e-2]\n  length: [3, 4, 5]\n"
        ))
        .unwrap();
        assert_eq!(p.points.len(), 6);
        assert_eq!(p.tasks.len(), 12);
        assert_eq!(p.sweep_keys, vec!["rigidity", "length"]);
        let z = plan(&format!(
            "{BASE}combine: zip\nsweep:\n  rigidity: [1e-3, 1e-2]\n  length: [3, 4]\n"
        ))
        .unwrap();
        assert_eq!(z.points.len(), 2);
        assert_eq!(z.points[1].spec.physics.rigidity, 1e-2);
        assert_eq!(z.points[1].spec.physics.length, 4.0);
        let e = plan(&format!(
            "{BASE}combine: zip\nsweep:\n  rigidity: [1e-3, 1e-2]\n  length: [3, 4, 5]\n"
        ))
        .unwrap_err();
        assert_eq!(e.key, "sweep.length");
    }

    #[test]
    fn log_and_linear_ranges() {
        let p = plan(&format!(
            "{BASE}sweep:\n  rigidity: {{log: [1e-4, 1e-1], points: 4}}\n"
        ))
        .unwrap();
        let g: Vec<f64> = p.points.iter().map(|q| q.spec.physics.rigidity).collect();
        assert_eq!(g, vec![1e-4, 1e-3, 1e-2, 1e-1]);
        let p = plan(&format!(
            "{BASE}sweep:\n  length: {{linear: [2, 3], points: 3}}\n"
        ))
        .unwrap();
        let l: Vec<f64> = p.points.iter().map(|q| q.spec.physics.length).collect();
        assert_eq!(l, vec![2.0, 2.5, 3.0]);
    }

    #[test]
    fn profiles_override_and_are_named_in_errors() {
        let text = format!("{BASE}default_profile: quick\nprofiles:\n  quick:\n    run:\n      duration: 1\n  paper:\n    run:\n      duration: -5\n");
        let q = plan(&text).unwrap();
        assert_eq!(q.run.duration, 1.0);
        assert_eq!(q.profile, "quick");
        let b = parse(
            &text,
            "t",
            Path::new("."),
            &LoadOptions {
                profile: Some("base".into()),
            },
        )
        .unwrap();
        assert_eq!((b.run.duration, b.profile.as_str()), (2.0, "base"));
        // The default profile's report is NAME.md; another's NAME.PROFILE.md, so that a run of
        // one profile never overwrites another's report.
        let name = &q.name;
        assert_eq!(q.report_stem, *name);
        assert_eq!(b.report_stem, format!("{name}.base"));
        assert_eq!(plan(BASE).unwrap().report_stem, *name);
        let e = parse(
            &text,
            "t",
            Path::new("."),
            &LoadOptions {
                profile: Some("paper".into()),
            },
        )
        .unwrap_err();
        assert_eq!(e.key, "profiles.paper.run.duration");
        assert_eq!(e.line, Some(16));
        let e = parse(
            &text,
            "t",
            Path::new("."),
            &LoadOptions {
                profile: Some("papr".into()),
            },
        )
        .unwrap_err();
        assert_eq!(e.key, "--profile");
        assert_eq!(e.hint.as_deref(), Some("did you mean `paper`?"));
    }

    #[test]
    fn semantic_errors_name_key_and_line() {
        let e = plan(&BASE.replace("points: 16", "points: 16\n  rigidity: -1")).unwrap_err();
        assert_eq!((e.key.as_str(), e.line), ("scene.rigidity", Some(5)));
        let e = plan(&BASE.replace("points: 16", "points: 16\n  rigidty: 1")).unwrap_err();
        assert_eq!(e.key, "scene.rigidty");
        assert_eq!(e.hint.as_deref(), Some("did you mean `rigidity`?"));
        let e = plan(&format!("{BASE}sweep:\n  rigidity: [1e-3, -2]\n")).unwrap_err();
        assert_eq!((e.key.as_str(), e.line), ("sweep.rigidity", Some(10)));
    }
}
