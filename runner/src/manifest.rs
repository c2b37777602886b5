//! Experiment manifests: raw YAML → validated [`Plan`].
//!
//! Phase 1 parses YAML into `serde_yaml::Value` and checks every block against its raw serde type
//! (`deny_unknown_fields`), key by key, so that an error names the key, its line and — for an
//! unknown key — the nearest valid one. Phase 2 merges the selected profile, expands the sweep,
//! resolves each point's scene with [`SceneConfig::resolve`], hashes every realization and
//! estimates the cost. Nothing is computed and no file is written. Schema: README "Manifests".

use crate::plan::{AnalysisSettings, Estimate, Plan, PlanPoint, PointIdentity, RunSettings, Task};
use crate::report::ReportSettings;
use crate::scene::SceneConfig;
use engine::knot::KnotOptions;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_yaml::{Mapping, Value};
use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};

/// An invalid manifest: which key, on which line, what is wrong and how to fix it.
#[derive(Debug, Clone, PartialEq)]
pub struct ManifestError {
    pub file: String,
    /// Dotted key path (`scene.rigidity`, `sweep.length`, `profiles.quick.run.duration`).
    pub key: String,
    /// 1-based line, when known.
    pub line: Option<usize>,
    pub message: String,
    pub hint: Option<String>,
}

impl std::fmt::Display for ManifestError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{l}: `{}`: {}", self.file, self.key, self.message)?,
            None => write!(f, "{}: `{}`: {}", self.file, self.key, self.message)?,
        }
        if let Some(h) = &self.hint {
            write!(f, "\n  hint: {h}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ManifestError {}

/// Top-level manifest keys.
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawManifest {
    /// File-name-safe identifier; reports are written as `<name>.md`.
    pub name: Option<String>,
    pub title: Option<String>,
    pub description: Option<String>,
    /// Profile used when `--profile` is not given (default: none, the base values).
    pub default_profile: Option<String>,
    /// Scene keys (see [`SceneConfig`]), except `duration`, `samples_per_time`, `seed`.
    pub scene: Option<Mapping>,
    pub run: Option<Mapping>,
    pub analysis: Option<Mapping>,
    /// Scene key → list of values, `{log: [a, b], points: n}` or `{linear: [a, b], points: n}`.
    pub sweep: Option<Mapping>,
    /// How several swept keys combine: `product` (default) or `zip`.
    pub combine: Option<Combine>,
    /// Named overrides of `scene`, `run`, `analysis`, `sweep` and `combine`.
    pub profiles: Option<Mapping>,
    pub report: Option<Mapping>,
}

/// The raw `run:` block.
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRun {
    /// Turnover times per realization. Default 100.
    pub duration: Option<f64>,
    /// Initial time not analysed. Default 0.
    pub transient: Option<f64>,
    /// Samples per turnover time. Default 4 (the paper's).
    pub samples_per_time: Option<f64>,
    /// Realizations per sweep point. Default 1.
    pub realizations: Option<usize>,
    /// Checkpoint interval in turnover times. Default 100.
    pub checkpoint_every: Option<f64>,
}

/// The raw `analysis:` block: the engine's [`KnotOptions`] keys plus `snapshots`.
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAnalysisExtra {
    /// Knotted conformations kept per realization (first of each knot type). Default 6.
    pub snapshots: Option<usize>,
}

/// One profile.
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawProfile {
    pub scene: Option<Mapping>,
    pub run: Option<Mapping>,
    pub analysis: Option<Mapping>,
    pub sweep: Option<Mapping>,
    pub combine: Option<Combine>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Combine {
    #[default]
    Product,
    Zip,
}

/// Scene keys a manifest may not set: they belong to `run` or are derived.
const SCENE_FORBIDDEN: [(&str, &str); 3] = [
    ("duration", "set `run.duration` instead"),
    ("samples_per_time", "set `run.samples_per_time` instead"),
    (
        "seed",
        "seeds are derived from each realization's cache key",
    ),
];

/// The name of "no profile": the manifest's own values.
pub const BASE_PROFILE: &str = "base";

/// Absurd-plan limits: beyond these the manifest is refused before any work.
pub const MAX_TOTAL_CORE_HOURS: f64 = 1e6;
pub const MAX_TASK_CORE_HOURS: f64 = 1e5;
pub const MAX_TASK_BYTES: f64 = 8.0 * 1024.0 * 1024.0 * 1024.0;
pub const MAX_CACHE_BYTES: f64 = 1024.0 * 1024.0 * 1024.0 * 1024.0;
pub const MAX_TASKS: usize = 10_000_000;

/// Dotted key path → line (1-based), from the block structure of the text.
#[derive(Debug, Default)]
pub struct LineIndex {
    lines: HashMap<String, usize>,
    /// (line, path) in file order, for errors located by line.
    by_line: Vec<(usize, String)>,
}

impl LineIndex {
    pub fn new(text: &str) -> Self {
        let mut idx = LineIndex::default();
        let mut stack: Vec<(usize, String)> = Vec::new();
        for (no, raw) in text.lines().enumerate() {
            let content = raw.split(" #").next().unwrap_or("");
            let trimmed = content.trim_start();
            if trimmed.is_empty() || trimmed.starts_with('#') || trimmed.starts_with('-') {
                continue;
            }
            let indent = content.len() - trimmed.len();
            let Some(colon) = trimmed.find(':') else {
                continue;
            };
            let key = trimmed[..colon]
                .trim()
                .trim_matches(|c| c == '"' || c == '\'');
            if key.is_empty() || key.contains(|c: char| c.is_whitespace() || c == '{' || c == '[') {
                continue;
            }
            while stack.last().is_some_and(|(i, _)| *i >= indent) {
                stack.pop();
            }
            let path = match stack.last() {
                Some((_, p)) => format!("{p}.{key}"),
                None => key.to_string(),
            };
            idx.lines.entry(path.clone()).or_insert(no + 1);
            idx.by_line.push((no + 1, path.clone()));
            stack.push((indent, path));
        }
        idx
    }

    /// Line of `path`, or of its nearest listed parent.
    pub fn line_of(&self, path: &str) -> Option<usize> {
        let mut p = path;
        loop {
            if let Some(l) = self.lines.get(p) {
                return Some(*l);
            }
            p = &p[..p.rfind('.')?];
        }
    }

    /// The key whose line is `line` or the nearest before it.
    pub fn key_at(&self, line: usize) -> Option<&str> {
        self.by_line
            .iter()
            .rev()
            .find(|(l, _)| *l <= line)
            .map(|(_, p)| p.as_str())
    }
}

/// Levenshtein distance (for "did you mean").
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The closest candidate within a small edit distance.
pub fn did_you_mean<'a>(
    word: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<String> {
    let limit = (word.chars().count() / 3).max(2);
    // A truncated key (`rigid`) counts as close whatever its distance.
    let prefix = |c: &str| word.chars().count() >= 3 && c.starts_with(word);
    candidates
        .into_iter()
        .map(|c| (if prefix(c) { 1 } else { edit_distance(word, c) }, c))
        .filter(|(d, _)| *d <= limit)
        .min()
        .map(|(_, c)| format!("did you mean `{c}`?"))
}

struct Ctx<'a> {
    file: String,
    lines: &'a LineIndex,
}

impl Ctx<'_> {
    fn err(&self, key: &str, message: impl Into<String>) -> ManifestError {
        ManifestError {
            file: self.file.clone(),
            key: key.to_string(),
            line: self.lines.line_of(key),
            message: message.into(),
            hint: None,
        }
    }
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// The field names of a raw type (all `Option`s serialise as null, so every key appears).
fn field_names<T: Serialize + Default>() -> Vec<String> {
    match serde_yaml::to_value(T::default()) {
        Ok(Value::Mapping(m)) => m
            .keys()
            .filter_map(|k| k.as_str().map(String::from))
            .collect(),
        _ => Vec::new(),
    }
}

/// serde messages mention the Rust type names; keep the part that helps a manifest author.
fn clean_serde_message(e: &serde_yaml::Error) -> String {
    let msg = e.to_string();
    let msg = msg.split(" at line ").next().unwrap_or(&msg).to_string();
    msg.replace("usize", "a non-negative integer")
        .replace("u64", "a non-negative integer")
        .replace("f64", "a number")
        .replace("enum Combine", "`product` or `zip`")
        .replace("struct ", "")
}

/// Checks a block's keys against `known` (unknown keys get a hint).
fn check_keys(
    ctx: &Ctx,
    prefix: &str,
    map: &Mapping,
    known: &[String],
) -> Result<(), ManifestError> {
    for k in map.keys() {
        let Some(name) = k.as_str() else {
            return Err(ctx.err(prefix, format!("keys must be names, found {}", describe(k))));
        };
        if !known.iter().any(|n| n == name) {
            let mut e = ctx.err(
                &join(prefix, name),
                format!(
                    "unknown key in `{}`",
                    if prefix.is_empty() {
                        "manifest"
                    } else {
                        prefix
                    }
                ),
            );
            e.hint = did_you_mean(name, known.iter().map(String::as_str))
                .or_else(|| Some(format!("valid keys: {}", known.join(", "))));
            return Err(e);
        }
    }
    Ok(())
}

/// Deserialises a block into `T`, checking each key on its own first so that an error names it.
fn parse_block<T: DeserializeOwned + Serialize + Default>(
    ctx: &Ctx,
    prefix: &str,
    map: &Mapping,
) -> Result<T, ManifestError> {
    check_keys(ctx, prefix, map, &field_names::<T>())?;
    for (k, v) in map {
        let mut single = Mapping::new();
        single.insert(k.clone(), v.clone());
        if let Err(e) = serde_yaml::from_value::<T>(Value::Mapping(single)) {
            let key = join(prefix, k.as_str().unwrap_or("?"));
            return Err(ctx.err(&key, clean_serde_message(&e)));
        }
    }
    serde_yaml::from_value(Value::Mapping(map.clone()))
        .map_err(|e| ctx.err(prefix, clean_serde_message(&e)))
}

fn describe(v: &Value) -> String {
    match v {
        Value::Null => "nothing".into(),
        Value::Bool(b) => format!("`{b}`"),
        Value::Number(n) => format!("`{n}`"),
        Value::String(s) => format!("`{s}`"),
        Value::Sequence(_) => "a list".into(),
        Value::Mapping(_) => "a mapping".into(),
        Value::Tagged(_) => "a tagged value".into(),
    }
}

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

/// One value's origin, so that an error found after merging names the key the author wrote.
#[derive(Clone)]
struct Layered {
    map: Mapping,
    origin: HashMap<String, String>,
}

impl Layered {
    fn new(prefix: &str, map: Option<&Mapping>) -> Self {
        let map = map.cloned().unwrap_or_default();
        let origin = map
            .keys()
            .filter_map(|k| k.as_str())
            .map(|k| (k.to_string(), join(prefix, k)))
            .collect();
        Self { map, origin }
    }
    fn overlay(&mut self, prefix: &str, map: Option<&Mapping>) {
        for (k, v) in map.into_iter().flatten() {
            if let Some(name) = k.as_str() {
                self.origin.insert(name.to_string(), join(prefix, name));
            }
            self.map.insert(k.clone(), v.clone());
        }
    }
    fn origin_of(&self, key: &str, default_prefix: &str) -> String {
        self.origin
            .get(key)
            .cloned()
            .unwrap_or_else(|| join(default_prefix, key))
    }
}

/// Parses and validates manifest text. `base_dir` resolves relative paths (initial curves).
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

    // Profiles: check every one's structure, resolve only the selected one.
    let mut profiles: Vec<(String, RawProfile)> = Vec::new();
    for (k, v) in raw.profiles.iter().flatten() {
        let pname = k
            .as_str()
            .ok_or_else(|| ctx.err("profiles", "profile names must be strings"))?
            .to_string();
        let prefix = format!("profiles.{pname}");
        let map = v.as_mapping().ok_or_else(|| {
            ctx.err(
                &prefix,
                format!(
                    "expected a mapping of scene/run/analysis/sweep overrides, found {}",
                    describe(v)
                ),
            )
        })?;
        let p: RawProfile = parse_block(&ctx, &prefix, map)?;
        profiles.push((pname, p));
    }
    let selected = opts.profile.clone().or(raw.default_profile.clone());
    let profile = match &selected {
        None => None,
        Some(p) => match profiles.iter().find(|(n, _)| n == p) {
            Some(found) => Some(found),
            // `base` (unless a profile has that name) selects the values without overrides.
            None if p == BASE_PROFILE => None,
            None => {
                let key = if opts.profile.is_some() {
                    "--profile"
                } else {
                    "default_profile"
                };
                let mut e = ctx.err(key, format!("no profile `{p}` in this manifest"));
                let names: Vec<&str> = profiles.iter().map(|(n, _)| n.as_str()).collect();
                e.hint = did_you_mean(p, names.iter().copied()).or_else(|| {
                    Some(format!(
                        "profiles: {}",
                        if names.is_empty() {
                            "none".to_string()
                        } else {
                            names.join(", ")
                        }
                    ))
                });
                return Err(e);
            }
        },
    };
    let pprefix = profile
        .map(|(n, _)| format!("profiles.{n}"))
        .unwrap_or_default();
    let prof = |f: fn(&RawProfile) -> Option<&Mapping>| profile.and_then(|(_, p)| f(p));

    // Scene.
    let mut scene = Layered::new("scene", raw.scene.as_ref());
    scene.overlay(&format!("{pprefix}.scene"), prof(|p| p.scene.as_ref()));
    for (k, why) in SCENE_FORBIDDEN {
        if scene.map.contains_key(k) {
            let mut e = ctx.err(&scene.origin_of(k, "scene"), "is not a manifest scene key");
            e.hint = Some(why.to_string());
            return Err(e);
        }
    }
    let scene_keys: Vec<String> = field_names::<SceneConfig>()
        .into_iter()
        .filter(|k| !SCENE_FORBIDDEN.iter().any(|(f, _)| f == k))
        .collect();
    check_scene_keys(&ctx, &scene, &scene_keys)?;

    // Run.
    let mut run_l = Layered::new("run", raw.run.as_ref());
    run_l.overlay(&format!("{pprefix}.run"), prof(|p| p.run.as_ref()));
    let run = resolve_run(&ctx, &run_l)?;

    // Analysis.
    let mut an = Layered::new("analysis", raw.analysis.as_ref());
    an.overlay(
        &format!("{pprefix}.analysis"),
        prof(|p| p.analysis.as_ref()),
    );
    let analysis = resolve_analysis(&ctx, &an)?;

    // Report.
    let report: ReportSettings = match &raw.report {
        Some(m) => parse_block(&ctx, "report", m)?,
        None => ReportSettings::default(),
    };

    // Sweep.
    let mut sweep = Layered::new("sweep", raw.sweep.as_ref());
    sweep.overlay(&format!("{pprefix}.sweep"), prof(|p| p.sweep.as_ref()));
    let combine = profile
        .and_then(|(_, p)| p.combine)
        .or(raw.combine)
        .unwrap_or_default();
    let explicit_sweep = raw.sweep.is_some() || prof(|p| p.sweep.as_ref()).is_some();
    let axes = expand_sweep(&ctx, &sweep, &scene_keys, explicit_sweep)?;
    let combos = combine_axes(&ctx, &sweep, &axes, combine)?;

    // Points.
    let mut points = Vec::with_capacity(combos.len());
    for combo in &combos {
        let mut map = scene.map.clone();
        let mut coords = serde_json::Map::new();
        for (k, v) in combo {
            map.insert(Value::String(k.clone()), v.clone());
            coords.insert(k.clone(), yaml_to_json(v));
        }
        let where_from = |k: &str| -> String {
            if combo.iter().any(|(c, _)| c == k) {
                sweep.origin_of(k, "sweep")
            } else {
                scene.origin_of(k, "scene")
            }
        };
        let config: SceneConfig =
            serde_yaml::from_value(Value::Mapping(map.clone())).map_err(|e| {
                // Per-key check to name the culprit.
                for (k, v) in &map {
                    let mut single = Mapping::new();
                    single.insert(k.clone(), v.clone());
                    if let Err(e) = serde_yaml::from_value::<SceneConfig>(Value::Mapping(single)) {
                        return ctx.err(
                            &where_from(k.as_str().unwrap_or("?")),
                            clean_serde_message(&e),
                        );
                    }
                }
                ctx.err("scene", clean_serde_message(&e))
            })?;
        let resolved = config.resolve(base_dir).map_err(|e| {
            let top = e.key.split('.').next().unwrap_or(&e.key).to_string();
            let mut key = where_from(&top);
            if let Some(rest) = e.key.strip_prefix(&top).filter(|r| !r.is_empty()) {
                key.push_str(rest);
            }
            let at = if coords.is_empty() {
                String::new()
            } else {
                format!(
                    " (at sweep point {})",
                    serde_json::Value::Object(coords.clone())
                )
            };
            ctx.err(&key, format!("{}{at}", e.message))
        })?;
        points.push(PlanPoint {
            coords,
            spec: resolved.spec,
        });
    }
    for (i, a) in points.iter().enumerate() {
        if let Some(b) = points[..i].iter().find(|b| b.spec == a.spec) {
            let key = sweep
                .map
                .keys()
                .next()
                .and_then(Value::as_str)
                .map(|k| sweep.origin_of(k, "sweep"))
                .unwrap_or_else(|| "sweep".into());
            return Err(ctx.err(
                &key,
                format!(
                    "points {} and {} give the same scene: remove the duplicate",
                    serde_json::Value::Object(b.coords.clone()),
                    serde_json::Value::Object(a.coords.clone())
                ),
            ));
        }
    }

    // Estimate before hashing, so that an absurd plan is refused cheaply.
    let task_count = points.len().saturating_mul(run.realizations);
    if task_count > MAX_TASKS {
        return Err(ctx.err(
            &run_l.origin_of("realizations", "run"),
            format!("{task_count} realizations in total is beyond {MAX_TASKS}"),
        ));
    }
    let mut estimate = Estimate {
        core_seconds: 0.0,
        max_task_seconds: 0.0,
        max_task_bytes: 0.0,
        cache_bytes: 0.0,
    };
    for p in &points {
        let (s, b, c) = Estimate::task(&p.spec, &run, &analysis);
        let r = run.realizations as f64;
        estimate.core_seconds += s * r;
        estimate.max_task_seconds = estimate.max_task_seconds.max(s);
        estimate.max_task_bytes = estimate.max_task_bytes.max(b);
        estimate.cache_bytes += c * r;
    }
    use crate::plan::{format_bytes, format_seconds};
    if estimate.max_task_bytes > MAX_TASK_BYTES {
        return Err(ctx.err(&run_l.origin_of("duration", "run"), format!("one realization would hold about {} in memory (limit {}): shorten run.duration, lower run.samples_per_time or scene.points", format_bytes(estimate.max_task_bytes), format_bytes(MAX_TASK_BYTES))));
    }
    if estimate.max_task_seconds > MAX_TASK_CORE_HOURS * 3600.0 {
        return Err(ctx.err(&run_l.origin_of("duration", "run"), format!("one realization would take about {} of CPU (limit {MAX_TASK_CORE_HOURS} core-hours)", format_seconds(estimate.max_task_seconds))));
    }
    if estimate.core_seconds > MAX_TOTAL_CORE_HOURS * 3600.0 {
        return Err(ctx.err(&run_l.origin_of("realizations", "run"), format!("the plan would take about {} of CPU (limit {MAX_TOTAL_CORE_HOURS} core-hours): fewer realizations, sweep points or a shorter duration", format_seconds(estimate.core_seconds))));
    }
    if estimate.cache_bytes > MAX_CACHE_BYTES {
        return Err(ctx.err(
            &run_l.origin_of("realizations", "run"),
            format!(
                "the cache would grow by about {} (limit {})",
                format_bytes(estimate.cache_bytes),
                format_bytes(MAX_CACHE_BYTES)
            ),
        ));
    }

    let mut tasks = Vec::with_capacity(task_count);
    for (pi, p) in points.iter().enumerate() {
        let point_id = PointIdentity::new(&p.spec, &run, &analysis)
            .map_err(|e| ctx.err("scene", e.to_string()))?;
        for r in 0..run.realizations {
            let (key, seed, settings) = point_id.realization(r);
            tasks.push(Task {
                key,
                seed,
                point: pi,
                realization: r,
                settings,
            });
        }
    }

    Ok(Plan {
        name,
        title: raw
            .title
            .clone()
            .unwrap_or_else(|| raw.name.clone().unwrap_or_default()),
        description: raw.description.clone().unwrap_or_default(),
        profile: selected.unwrap_or_else(|| "base".into()),
        manifest_text: text.to_string(),
        run,
        analysis,
        report,
        sweep_keys: axes.iter().map(|(k, _)| k.clone()).collect(),
        points,
        tasks,
        estimate,
    })
}

fn check_scene_keys(ctx: &Ctx, scene: &Layered, known: &[String]) -> Result<(), ManifestError> {
    for (k, v) in &scene.map {
        let Some(name) = k.as_str() else {
            return Err(ctx.err(
                "scene",
                format!("keys must be names, found {}", describe(k)),
            ));
        };
        let key = scene.origin_of(name, "scene");
        if !known.iter().any(|n| n == name) {
            let mut e = ctx.err(&key, "unknown scene key");
            e.hint = did_you_mean(name, known.iter().map(String::as_str))
                .or_else(|| Some(format!("valid keys: {}", known.join(", "))));
            return Err(e);
        }
        let mut single = Mapping::new();
        single.insert(k.clone(), v.clone());
        if let Err(e) = serde_yaml::from_value::<SceneConfig>(Value::Mapping(single)) {
            return Err(ctx.err(&key, clean_serde_message(&e)));
        }
    }
    Ok(())
}

fn resolve_run(ctx: &Ctx, l: &Layered) -> Result<RunSettings, ManifestError> {
    // Check per key with the key's own origin.
    let known = field_names::<RawRun>();
    for (k, v) in &l.map {
        let name = k.as_str().unwrap_or("?");
        let key = l.origin_of(name, "run");
        if !known.iter().any(|n| n == name) {
            let mut e = ctx.err(&key, "unknown key in `run`");
            e.hint = did_you_mean(name, known.iter().map(String::as_str))
                .or_else(|| Some(format!("valid keys: {}", known.join(", "))));
            return Err(e);
        }
        let mut single = Mapping::new();
        single.insert(k.clone(), v.clone());
        if let Err(e) = serde_yaml::from_value::<RawRun>(Value::Mapping(single)) {
            return Err(ctx.err(&key, clean_serde_message(&e)));
        }
    }
    let raw: RawRun = serde_yaml::from_value(Value::Mapping(l.map.clone()))
        .map_err(|e| ctx.err("run", clean_serde_message(&e)))?;
    let key = |k: &str| l.origin_of(k, "run");
    let finite_pos = |k: &str, v: f64| -> Result<f64, ManifestError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(ctx.err(&key(k), format!("must be a finite number > 0, got {v}")))
        }
    };
    let duration = finite_pos("duration", raw.duration.unwrap_or(100.0))?;
    let transient = raw.transient.unwrap_or(0.0);
    if !(transient.is_finite() && transient >= 0.0 && transient < duration) {
        return Err(ctx.err(
            &key("transient"),
            format!("must be ≥ 0 and below run.duration = {duration}, got {transient}"),
        ));
    }
    let samples_per_time = finite_pos("samples_per_time", raw.samples_per_time.unwrap_or(4.0))?;
    let realizations = raw.realizations.unwrap_or(1);
    if realizations == 0 {
        return Err(ctx.err(&key("realizations"), "must be at least 1"));
    }
    let checkpoint_every = finite_pos("checkpoint_every", raw.checkpoint_every.unwrap_or(100.0))?;
    Ok(RunSettings {
        duration,
        transient,
        samples_per_time,
        realizations,
        checkpoint_every,
    })
}

fn resolve_analysis(ctx: &Ctx, l: &Layered) -> Result<AnalysisSettings, ManifestError> {
    let defaults = match serde_yaml::to_value(KnotOptions::default()) {
        Ok(Value::Mapping(m)) => m,
        _ => Mapping::new(),
    };
    let knot_keys: Vec<String> = defaults
        .keys()
        .filter_map(|k| k.as_str().map(String::from))
        .collect();
    let mut known = knot_keys.clone();
    known.extend(field_names::<RawAnalysisExtra>());
    let mut knot = defaults.clone();
    let mut extra = Mapping::new();
    for (k, v) in &l.map {
        let name = k.as_str().unwrap_or("?");
        let key = l.origin_of(name, "analysis");
        if !known.iter().any(|n| n == name) {
            let mut e = ctx.err(&key, "unknown key in `analysis`");
            e.hint = did_you_mean(name, known.iter().map(String::as_str))
                .or_else(|| Some(format!("valid keys: {}", known.join(", "))));
            return Err(e);
        }
        if knot_keys.iter().any(|n| n == name) {
            let mut trial = defaults.clone();
            trial.insert(k.clone(), v.clone());
            if let Err(e) = serde_yaml::from_value::<KnotOptions>(Value::Mapping(trial)) {
                return Err(ctx.err(&key, clean_serde_message(&e)));
            }
            knot.insert(k.clone(), v.clone());
        } else {
            let mut single = Mapping::new();
            single.insert(k.clone(), v.clone());
            if let Err(e) = serde_yaml::from_value::<RawAnalysisExtra>(Value::Mapping(single)) {
                return Err(ctx.err(&key, clean_serde_message(&e)));
            }
            extra.insert(k.clone(), v.clone());
        }
    }
    let knot: KnotOptions = serde_yaml::from_value(Value::Mapping(knot))
        .map_err(|e| ctx.err("analysis", clean_serde_message(&e)))?;
    let extra: RawAnalysisExtra = serde_yaml::from_value(Value::Mapping(extra))
        .map_err(|e| ctx.err("analysis", clean_serde_message(&e)))?;
    let snapshots = extra.snapshots.unwrap_or(6);
    if snapshots > 1000 {
        return Err(ctx.err(
            &l.origin_of("snapshots", "analysis"),
            format!("{snapshots} snapshots per realization is too many (limit 1000)"),
        ));
    }
    Ok(AnalysisSettings { knot, snapshots })
}

/// Rounds to 12 significant digits so that generated sweep values are clean and identical on
/// every platform whatever its `powf`.
fn tidy(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}

fn expand_sweep(
    ctx: &Ctx,
    sweep: &Layered,
    scene_keys: &[String],
    explicit: bool,
) -> Result<Vec<(String, Vec<Value>)>, ManifestError> {
    if explicit && sweep.map.is_empty() {
        return Err(ctx.err(
            "sweep",
            "is empty: list at least one scene key with its values, or remove `sweep`",
        ));
    }
    let mut axes = Vec::new();
    for (k, v) in &sweep.map {
        let Some(name) = k.as_str() else {
            return Err(ctx.err("sweep", "keys must be scene key names"));
        };
        let key = sweep.origin_of(name, "sweep");
        if !scene_keys.iter().any(|n| n == name) {
            let mut e = ctx.err(&key, "is not a scene key that can be swept");
            e.hint = did_you_mean(name, scene_keys.iter().map(String::as_str))
                .or_else(|| Some(format!("scene keys: {}", scene_keys.join(", "))));
            return Err(e);
        }
        let values = match v {
            Value::Sequence(s) if s.is_empty() => return Err(ctx.err(&key, "empty list of values: give at least one")),
            Value::Sequence(s) => s.clone(),
            Value::Mapping(m) => range_values(ctx, &key, m)?,
            other => return Err(ctx.err(&key, format!("expected a list of values, {{log: [a, b], points: n}} or {{linear: [a, b], points: n}}, found {}", describe(other)))),
        };
        for (i, a) in values.iter().enumerate() {
            if values[..i].contains(a) {
                return Err(ctx.err(&key, format!("value {} appears twice", describe(a))));
            }
        }
        axes.push((name.to_string(), values));
    }
    Ok(axes)
}

fn range_values(ctx: &Ctx, key: &str, m: &Mapping) -> Result<Vec<Value>, ManifestError> {
    let kind = ["log", "linear"]
        .into_iter()
        .find(|k| m.contains_key(*k))
        .ok_or_else(|| {
            ctx.err(
                key,
                "a range needs `log: [a, b]` or `linear: [a, b]` and `points: n`",
            )
        })?;
    for k in m.keys() {
        let name = k.as_str().unwrap_or("?");
        if name != kind && name != "points" {
            let mut e = ctx.err(&format!("{key}.{name}"), "unknown key in a sweep range");
            e.hint = did_you_mean(name, ["log", "linear", "points"])
                .or_else(|| Some("a range has `log` or `linear`, and `points`".into()));
            return Err(e);
        }
    }
    let bounds = m
        .get(kind)
        .and_then(Value::as_sequence)
        .filter(|s| s.len() == 2)
        .and_then(|s| Some([s[0].as_f64()?, s[1].as_f64()?]))
        .filter(|[a, b]| a.is_finite() && b.is_finite())
        .ok_or_else(|| {
            ctx.err(
                &format!("{key}.{kind}"),
                "expected two finite numbers [a, b]",
            )
        })?;
    let n = m
        .get("points")
        .ok_or_else(|| ctx.err(key, "a range needs `points: n`"))?
        .as_u64()
        .filter(|&n| n >= 1)
        .ok_or_else(|| ctx.err(&format!("{key}.points"), "expected an integer ≥ 1"))?;
    if n > 100_000 {
        return Err(ctx.err(
            &format!("{key}.points"),
            format!("{n} points is too many for a sweep (limit 100000)"),
        ));
    }
    let [a, b] = bounds;
    if kind == "log" && (a <= 0.0 || b <= 0.0) {
        return Err(ctx.err(
            &format!("{key}.log"),
            format!("bounds of a log range must be > 0, got [{a}, {b}]"),
        ));
    }
    let n = n as usize;
    let values = (0..n)
        .map(|i| {
            let t = if n == 1 {
                0.0
            } else {
                i as f64 / (n - 1) as f64
            };
            let x = if kind == "log" {
                a * (b / a).powf(t)
            } else {
                a + (b - a) * t
            };
            Value::from(tidy(x))
        })
        .collect();
    Ok(values)
}

fn combine_axes(
    ctx: &Ctx,
    sweep: &Layered,
    axes: &[(String, Vec<Value>)],
    combine: Combine,
) -> Result<Vec<Vec<(String, Value)>>, ManifestError> {
    if axes.is_empty() {
        return Ok(vec![Vec::new()]);
    }
    match combine {
        Combine::Zip => {
            let n = axes[0].1.len();
            for (k, v) in axes {
                if v.len() != n {
                    return Err(ctx.err(
                        &sweep.origin_of(k, "sweep"),
                        format!(
                            "has {} values but `{}` has {n}: `combine: zip` needs equal lengths",
                            v.len(),
                            axes[0].0
                        ),
                    ));
                }
            }
            Ok((0..n)
                .map(|i| {
                    axes.iter()
                        .map(|(k, v)| (k.clone(), v[i].clone()))
                        .collect()
                })
                .collect())
        }
        Combine::Product => {
            let total = axes
                .iter()
                .try_fold(1usize, |acc, (_, v)| acc.checked_mul(v.len()));
            if total.is_none_or(|t| t > MAX_TASKS) {
                return Err(ctx.err("sweep", "the product of the sweep lists is too large"));
            }
            let mut combos: Vec<Vec<(String, Value)>> = vec![Vec::new()];
            for (k, values) in axes {
                combos = combos
                    .into_iter()
                    .flat_map(|c| {
                        values.iter().map(move |v| {
                            let mut c = c.clone();
                            c.push((k.clone(), v.clone()));
                            c
                        })
                    })
                    .collect();
            }
            Ok(combos)
        }
    }
}

/// YAML scalar/list → JSON (for sweep coordinates in records).
pub fn yaml_to_json(v: &Value) -> serde_json::Value {
    serde_json::to_value(v).unwrap_or(serde_json::Value::Null)
}

/// Names of the scene keys a manifest accepts (for docs and tests).
pub fn manifest_scene_keys() -> BTreeSet<String> {
    field_names::<SceneConfig>()
        .into_iter()
        .filter(|k| !SCENE_FORBIDDEN.iter().any(|(f, _)| f == k))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(text: &str) -> Result<Plan, ManifestError> {
        parse(text, "test.yaml", Path::new("."), &LoadOptions::default())
    }

    const BASE: &str = "name: t\nscene:\n  flow: L7\n  points: 16\n  contact_force: off\nrun:\n  duration: 2\n  realizations: 2\n";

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
    fn keys_ignore_title_and_depend_on_values() {
        let a = plan(BASE).unwrap();
        let b = plan(&format!(
            "{BASE}title: Another title\ndescription: words\nreport:\n  fits: [x]\n"
        ))
        .unwrap();
        assert_eq!(a.tasks, b.tasks);
        let c = plan(&BASE.replace("duration: 2", "duration: 3")).unwrap();
        assert_ne!(a.tasks[0].key, c.tasks[0].key);
        assert_ne!(a.tasks[0].key, a.tasks[1].key);
        assert_ne!(a.tasks[0].seed, a.tasks[1].seed);
        // `length: 4` and `length: 4.0` are the same scene.
        let d = plan(&BASE.replace("flow: L7", "flow: L7\n  length: 4")).unwrap();
        let e = plan(&BASE.replace("flow: L7", "flow: L7\n  length: 4.0")).unwrap();
        assert_eq!(d.tasks, e.tasks);
        // Changing checkpoint_every does not change keys.
        let f = plan(&BASE.replace(
            "realizations: 2",
            "realizations: 2\n  checkpoint_every: 0.5",
        ))
        .unwrap();
        assert_eq!(a.tasks, f.tasks);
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
