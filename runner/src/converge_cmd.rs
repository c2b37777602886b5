//! `runner converge STUDY.yaml`: the speed–accuracy trade, measured (issue 10).
//!
//! Trajectory part: every setting of every study integrates the same start (the scene's seed)
//! for a short `horizon`, before chaos amplifies differences, and is compared with the study's
//! reference setting at the two free ends X(0) and X(λ) — grid points on every grid, so no
//! interpolation error enters. Observed orders come from the error ratios of consecutive
//! settings. Each run reports its relative length error, minimum contact distance, the
//! effective penalty rate min(K, 1/(2 dt)) and its wall time per turnover time (one core,
//! runs one after another).
//!
//! Probability part (optional): the knot probability of every point of a manifest run
//! separately (`runner run`), read from its committed compact results and the cache as
//! `runner report` reads them, with its 95 % interval (start-corrected, issue 21), and an
//! equivalence test (two one-sided tests at 5 %: the 90 % interval of P − P_ref within
//! ±margin · P_ref) against a reference point.

use crate::cache::Cache;
use crate::manifest::{self, LoadOptions};
#[cfg(feature = "reports")]
use crate::plots::{line_plot, Line, Scale};
use crate::scan::records_by_point;
use crate::scene::SceneConfig;
use engine::fiber::{Simulation, StageTimers};
use engine::stats::hypothesis::{difference_interval_90, equivalence, Bracketed, Outcome};
use engine::stats::knot_probability;
use serde::{Deserialize, Serialize};
use serde_yaml::{Mapping, Value};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The options of `runner converge` (parsed by the binary's `cli`).
#[derive(Debug, Clone)]
pub struct ConvergeArgs {
    /// The study file (YAML, see experiments/studies/convergence_orders.yaml).
    pub study: PathBuf,
    /// Where the report goes (`<name>.md` and `<name>/`).
    pub reports_dir: PathBuf,
    /// Cache folder holding the probability manifest's realizations.
    pub cache_dir: PathBuf,
    /// Override the study's horizon (turnover times).
    pub horizon: Option<f64>,
    /// Profile of the probability manifests (default: the study's `probability.profile`),
    /// e.g. `equivalence` once a Slurm job has computed it.
    pub profile: Option<String>,
}

/// The study file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    name: String,
    title: String,
    #[serde(default)]
    description: String,
    /// Turnover times integrated by every setting.
    horizon: f64,
    /// Scene keys shared by every study (a `runner simulate` scene, `seed` included).
    scene: Mapping,
    studies: Vec<Study>,
    probability: Option<ProbabilityStudy>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Study {
    name: String,
    #[serde(default)]
    description: String,
    /// Scene keys of this study over the shared ones.
    #[serde(default)]
    scene: Mapping,
    /// The scene key varied.
    vary: String,
    values: Vec<Value>,
    /// The value of `vary` that serves as the reference …
    reference: Option<Value>,
    /// … or scene keys of a separate reference run (over the study's scene).
    reference_scene: Option<Mapping>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ProbabilityStudy {
    /// Manifest paths, relative to the study file; their points are tested together.
    manifests: Vec<PathBuf>,
    profile: Option<String>,
    /// Sweep coordinates of the reference point, e.g. `{accuracy: fine}`.
    reference: serde_json::Map<String, serde_json::Value>,
    /// Equivalence margin as a fraction of the reference's P (e.g. 0.2).
    margin: f64,
}

/// One integrated setting.
#[derive(Debug, Clone, Serialize)]
struct RunResult {
    study: String,
    value: String,
    points: usize,
    dt: f64,
    fd_order: usize,
    bdf_order: usize,
    penalty_rate: f64,
    /// Max over the two free ends of |X − X_ref| at the horizon; `None` for the reference.
    error: Option<f64>,
    /// Observed order against the previous value (`None` where it does not apply).
    order: Option<f64>,
    length_error: f64,
    min_distance: Option<f64>,
    seconds_per_turnover: f64,
    stages: StageTimers,
    failure: Option<String>,
    #[serde(skip)]
    ends: Option<[[f64; 3]; 2]>,
}

fn text_of(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => serde_yaml::to_string(other)
            .unwrap_or_default()
            .trim()
            .to_string(),
    }
}

/// The resolution parameter a study's order refers to, from the varied key.
fn step_of(key: &str, r: &RunResult) -> Option<f64> {
    match key {
        "dt" => Some(r.dt),
        "points_per_length" | "points" => Some(1.0 / r.points as f64),
        _ => None,
    }
}

fn run_setting(
    base: &Mapping,
    study: &Study,
    value: &Value,
    horizon: f64,
    dir: &Path,
) -> Result<RunResult, String> {
    let mut map = base.clone();
    for (k, v) in &study.scene {
        map.insert(k.clone(), v.clone());
    }
    map.insert(Value::String(study.vary.clone()), value.clone());
    map.insert("duration".into(), Value::from(horizon));
    let config: SceneConfig = serde_yaml::from_value(Value::Mapping(map))
        .map_err(|e| format!("study `{}`: {e}", study.name))?;
    let scene = config.resolve(dir).map_err(|e| {
        format!(
            "study `{}`, {} = {}: {e}",
            study.name,
            study.vary,
            text_of(value)
        )
    })?;
    let spec = &scene.spec;
    let mut sim = Simulation::new(spec, scene.seed, scene.samples_per_time)
        .map_err(|e| format!("study `{}`: {e}", study.name))?;
    let clock = Instant::now();
    let outcome = sim.run_sampled(horizon, &mut |_| true);
    let wall = clock.elapsed().as_secs_f64();
    let x = sim.positions();
    let worst = sim.worst_diagnostics();
    let finite = x.iter().flatten().all(|v| v.is_finite());
    Ok(RunResult {
        study: study.name.clone(),
        value: text_of(value),
        points: spec.numerics.points,
        dt: sim.dt(),
        fd_order: spec.numerics.fd_order,
        bdf_order: spec.numerics.bdf_order,
        penalty_rate: sim.penalty_rate(),
        error: None,
        order: None,
        length_error: worst.length_error,
        min_distance: (spec.physics.contact_force.is_some() && worst.min_distance.is_finite())
            .then_some(worst.min_distance),
        seconds_per_turnover: wall / sim.time().max(f64::MIN_POSITIVE),
        stages: sim.timers().clone(),
        failure: outcome.err().map(|e| e.to_string()),
        ends: (finite && sim.time() >= horizon - 1e-9).then(|| [x[0], x[x.len() - 1]]),
    })
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// One point of the probability manifests: its coordinates (with the manifest's path), P, and
/// its realizations, failed realizations and wall seconds.
struct ProbabilityRow {
    coords: serde_json::Map<String, serde_json::Value>,
    est: engine::stats::ProbabilityEstimate,
    realizations: usize,
    failed: usize,
    wall: f64,
}

/// P and its 95 % interval at every point of the probability manifest, and the equivalence
/// verdicts.
fn probability_section(
    p: &ProbabilityStudy,
    profile: Option<String>,
    dir: &Path,
    cache: &Cache,
) -> Result<String, String> {
    let mut rows = Vec::new();
    let mut profiles = Vec::new();
    for m in &p.manifests {
        profiles.push(probability_rows(m, profile.clone(), dir, cache, &mut rows)?);
    }
    let reference = rows
        .iter()
        .find(|r| p.reference.iter().all(|(k, v)| r.coords.get(k) == Some(v)));
    let mut out = format!(
        "## Knot probability\n\n{}; P corrected for the unknotted start, with its 95 % interval (issue 21). Equivalence: two one-sided tests at 5 % — the 90 % interval of P − P_ref (each side's error the intervals' half-widths / 1.96) must lie within ±{:.0} % of P_ref; *different* where P − P_ref excludes 0 at 95 %.\n\n| point | realizations | failed (samples stop at the failure; a high fraction biases P) | samples | P | 95 % interval | CPU s | P − P_ref (90 % interval) | equivalent to the reference? |\n|---|---|---|---|---|---|---|---|---|\n",
        profiles.join(", "),
        100.0 * p.margin
    );
    for row in &rows {
        out.push_str(&probability_line(p.margin, reference, row));
    }
    Ok(out)
}

/// Appends the points of manifest `m` to `rows`; returns its description for the header.
fn probability_rows(
    m: &Path,
    profile: Option<String>,
    dir: &Path,
    cache: &Cache,
    rows: &mut Vec<ProbabilityRow>,
) -> Result<String, String> {
    let plan = manifest::load(&dir.join(m), &LoadOptions { profile }).map_err(|e| e.to_string())?;
    let (plan, by_point) = records_by_point(&plan, cache, Path::new("results"))?;
    for (point, records) in plan.points.iter().zip(&by_point) {
        let series: Vec<_> = records.iter().map(|r| &r.series).collect();
        let mut coords = point.coords.clone();
        coords.insert("manifest".into(), m.display().to_string().into());
        rows.push(ProbabilityRow {
            coords,
            est: knot_probability(&series),
            realizations: records.len(),
            failed: records
                .iter()
                .filter(|r| matches!(r.outcome, crate::record::Outcome::Failed { .. }))
                .count(),
            wall: records.iter().map(|r| r.wall_seconds).sum(),
        });
    }
    Ok(format!(
        "`{}` (profile `{}`, {} realizations × {} turnover times per point, `{}`)",
        m.display(),
        plan.profile,
        plan.run.realizations,
        plan.run.duration,
        plan.engine_version
    ))
}

/// One point's line of the probability table, compared with the `reference` point within
/// `margin` (a fraction of its P).
fn probability_line(
    margin: f64,
    reference: Option<&ProbabilityRow>,
    row: &ProbabilityRow,
) -> String {
    let ProbabilityRow {
        coords,
        est,
        realizations: n,
        failed,
        wall,
    } = row;
    let label = serde_json::Value::Object(coords.clone()).to_string();
    let b = Bracketed::of(est);
    let (interval, verdict) = match reference {
        _ if est.samples == 0 => ("—".to_string(), "not run".to_string()),
        Some(r) if &r.coords == coords => ("—".into(), "(reference)".into()),
        Some(r) if r.est.samples > 0 => versus_reference(margin, &r.est, b),
        _ => ("—".into(), "reference not run".into()),
    };
    let (pv, ev) = if est.samples == 0 {
        ("—".to_string(), "—".to_string())
    } else {
        (
            format!("{:.3e}", b.p),
            format!("[{:.2e}, {:.2e}]", b.low, b.high),
        )
    };
    let cpu = if *n == 0 {
        "—".to_string()
    } else {
        format!("{wall:.0}")
    };
    format!(
        "| {label} | {n} | {failed} | {} | {pv} | {ev} | {cpu} | {interval} | {verdict} |\n",
        est.samples
    )
}

/// P − P_ref with its 90 % interval, and the equivalence verdict within `margin` × P_ref.
fn versus_reference(
    margin: f64,
    re: &engine::stats::ProbabilityEstimate,
    b: Bracketed,
) -> (String, String) {
    let r = Bracketed::of(re);
    let d = b.p - r.p;
    let (lo, hi) = difference_interval_90(r, b);
    let m = margin * r.p;
    let verdict = if re.knotted == 0 {
        "cannot be established: no knot in the reference".to_string()
    } else {
        match equivalence(r, b, m) {
            Outcome::Supported => format!("yes (margin ±{m:.2e})"),
            Outcome::Contradicted => "no: they differ at 95 %".to_string(),
            Outcome::NotConstrained => {
                format!("cannot be established at this scale: the interval is wider than ±{m:.2e}")
            }
        }
    };
    (format!("{d:+.2e} [{lo:+.2e}, {hi:+.2e}]"), verdict)
}

/// Runs the command; returns the process exit status.
pub fn run(args: &ConvergeArgs) -> i32 {
    match converge(args) {
        Ok(path) => {
            println!("report: {}", path.display());
            0
        }
        Err(e) => {
            eprintln!("error: {e}");
            2
        }
    }
}

fn converge(args: &ConvergeArgs) -> Result<PathBuf, String> {
    let text = std::fs::read_to_string(&args.study)
        .map_err(|e| format!("{}: {e}", args.study.display()))?;
    let study: StudyFile =
        serde_yaml::from_str(&text).map_err(|e| format!("{}: {e}", args.study.display()))?;
    let horizon = args.horizon.unwrap_or(study.horizon);
    if !(horizon.is_finite() && horizon > 0.0) {
        return Err(format!("`horizon` must be a number > 0, got {horizon}"));
    }
    let dir = args.study.parent().unwrap_or(Path::new("."));
    let mut results: Vec<RunResult> = Vec::new();
    for s in &study.studies {
        results.extend(run_study(&study.scene, s, horizon, dir)?);
    }
    let out_dir = args.reports_dir.join(&study.name);
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let mut md = format!(
        "# {}\n\n{}\n\nGenerated by `runner converge {}`. Every setting integrates the same start for **{horizon} turnover times** (short enough that chaos has not amplified the differences: see the observed orders) and is compared with its study's reference at the two free ends. Cost: wall seconds per turnover time on one core of this 2-core machine, runs one after another (other work on the machine inflates them).\n\n",
        study.title,
        study.description.trim(),
        args.study.display()
    );
    let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for s in &study.studies {
        let rs: Vec<&RunResult> = results.iter().filter(|r| r.study == s.name).collect();
        md.push_str(&study_table(s, &rs));
        let points: Vec<(f64, f64)> = rs
            .iter()
            .filter_map(|r| Some((r.seconds_per_turnover, r.error?)))
            .collect();
        if !points.is_empty() {
            lines.push((s.name.clone(), points));
        }
    }
    md.push_str(&pareto(&out_dir, &study.name, lines)?);
    if let Some(p) = &study.probability {
        let cache = Cache::new(&args.cache_dir);
        let profile = args.profile.clone().or_else(|| p.profile.clone());
        md.push_str(&probability_section(p, profile, dir, &cache)?);
    }
    let json = serde_json::to_string_pretty(&results).map_err(|e| e.to_string())?;
    std::fs::write(out_dir.join("results.json"), json).map_err(|e| e.to_string())?;
    let path = args.reports_dir.join(format!("{}.md", study.name));
    std::fs::write(&path, md).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}

/// Runs one study's settings and its reference, then measures each against the reference and
/// the observed order between neighbouring values.
fn run_study(
    base: &Mapping,
    s: &Study,
    horizon: f64,
    dir: &Path,
) -> Result<Vec<RunResult>, String> {
    let mut runs = Vec::new();
    for v in &s.values {
        eprintln!("{}: {} = {}", s.name, s.vary, text_of(v));
        runs.push(run_setting(base, s, v, horizon, dir)?);
    }
    let at = match (&s.reference, &s.reference_scene) {
        (Some(r), None) => s.values.iter().position(|v| v == r).ok_or_else(|| {
            format!(
                "study `{}`: the reference {} is not among its values",
                s.name,
                text_of(r)
            )
        })?,
        (None, Some(extra)) => {
            runs.push(reference_run(base, s, extra, horizon, dir)?);
            runs.len() - 1
        }
        _ => {
            return Err(format!(
                "study `{}`: give exactly one of `reference` and `reference_scene`",
                s.name
            ))
        }
    };
    let reference = runs[at].ends;
    for (i, r) in runs.iter_mut().enumerate() {
        if i != at {
            r.error = match (r.ends, reference) {
                (Some(a), Some(b)) => Some(distance(a[0], b[0]).max(distance(a[1], b[1]))),
                _ => None,
            };
        }
    }
    for i in 1..s.values.len() {
        let (a, b) = (&runs[i - 1], &runs[i]);
        let order = match (a.error, b.error, step_of(&s.vary, a), step_of(&s.vary, b)) {
            (Some(ea), Some(eb), Some(ha), Some(hb)) if ea > 0.0 && eb > 0.0 && ha != hb => {
                Some((ea / eb).ln() / (ha / hb).ln())
            }
            _ => None,
        };
        runs[i].order = order;
    }
    Ok(runs)
}

/// The separate reference run of a study: its scene with the `extra` keys over it.
fn reference_run(
    base: &Mapping,
    s: &Study,
    extra: &Mapping,
    horizon: f64,
    dir: &Path,
) -> Result<RunResult, String> {
    let mut with = Study {
        name: s.name.clone(),
        description: String::new(),
        scene: s.scene.clone(),
        vary: s.vary.clone(),
        values: Vec::new(),
        reference: None,
        reference_scene: None,
    };
    for (k, v) in extra {
        with.scene.insert(k.clone(), v.clone());
    }
    // The reference keeps the study's first value of `vary` unless it sets it.
    let value = extra
        .get(s.vary.as_str())
        .or(s.values.first())
        .cloned()
        .unwrap_or(Value::Null);
    eprintln!("{}: reference", s.name);
    let mut r = run_setting(base, &with, &value, horizon, dir)?;
    r.value = "reference".into();
    Ok(r)
}

/// A study's section: its description and the table of its runs `rs`.
fn study_table(s: &Study, rs: &[&RunResult]) -> String {
    let mut md = format!(
        "## {}\n\n{}\n\nVaried: `{}`; reference: {}.\n\n| {} | N | dt | FD | BDF | penalty rate | end error | observed order | length error | min distance | s per turnover time | outcome |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        s.name,
        s.description.trim(),
        s.vary,
        s.reference.as_ref().map_or("the reference run (below)".into(), text_of),
        s.vary
    );
    for r in rs {
        let opt = |v: Option<f64>, f: &dyn Fn(f64) -> String| v.map_or("—".into(), f);
        md.push_str(&format!(
            "| {} | {} | {:.3e} | {} | {} | {:.0} | {} | {} | {:.2e} | {} | {:.3} | {} |\n",
            r.value,
            r.points,
            r.dt,
            r.fd_order,
            r.bdf_order,
            r.penalty_rate,
            if r.error.is_none()
                && r.failure.is_none()
                && r.ends.is_some()
                && (r.value == "reference"
                    || s.reference.as_ref().is_some_and(|v| text_of(v) == r.value))
            {
                "(reference)".to_string()
            } else {
                opt(r.error, &|e| format!("{e:.2e}"))
            },
            opt(r.order, &|o| format!("{o:.2}")),
            r.length_error,
            opt(r.min_distance, &|d| format!("{d:.4}")),
            r.seconds_per_turnover,
            r.failure.as_deref().unwrap_or("completed")
        ));
    }
    md.push('\n');
    md
}

/// The error-against-cost figure (SVG and its CSV), and the report's paragraph on it.
#[cfg(feature = "reports")]
fn pareto(
    out_dir: &Path,
    name: &str,
    lines: Vec<(String, Vec<(f64, f64)>)>,
) -> Result<String, String> {
    let lines: Vec<Line> = lines
        .into_iter()
        .map(|(label, points)| Line {
            label,
            points,
            errors: Vec::new(),
            bin_width: None,
        })
        .collect();
    line_plot(
        &out_dir.join("pareto.svg"),
        "Error against cost (every setting of every study)",
        "wall seconds per turnover time",
        "end-point error at the horizon",
        (Scale::Log, Scale::Log),
        &lines,
        None,
    )
    .map_err(|e| e.to_string())?;
    Ok(format!(
        "## Error against cost\n\n![Pareto plot]({name}/pareto.svg)\n\nData: `{name}/pareto.csv`.\n\n"
    ))
}

/// Without the `reports` feature there is no plotting library: the tables stand alone.
#[cfg(not(feature = "reports"))]
fn pareto(_: &Path, _: &str, _: Vec<(String, Vec<(f64, f64)>)>) -> Result<String, String> {
    Ok("## Error against cost\n\n(no figure: this runner was built without the `reports` feature)\n\n".into())
}
