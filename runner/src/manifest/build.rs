//! Plan building: each sweep point's scene resolved by [`SceneConfig::resolve`] (the engine's
//! rules), the cost estimate and its limits, then every realization's key and seed.

use super::check::{alone, check_each, clean_serde_message, Block};
use super::error::{Ctx, ManifestError};
use super::profiles::Layered;
use super::yaml_to_json;
use crate::format::{format_bytes, format_seconds};
use crate::plan::{keyed_tasks, Estimate, PlanPoint, Task};
use crate::scene::SceneConfig;
use crate::settings::{AnalysisSettings, RunSettings};
use serde_yaml::Value;
use std::path::Path;

/// Absurd-plan limits: beyond these the manifest is refused before any work.
pub const MAX_TOTAL_CORE_HOURS: f64 = 1e6;
pub const MAX_TASK_CORE_HOURS: f64 = 1e5;
pub const MAX_TASK_BYTES: f64 = 8.0 * 1024.0 * 1024.0 * 1024.0;
pub const MAX_CACHE_BYTES: f64 = 1024.0 * 1024.0 * 1024.0 * 1024.0;
/// Realizations of a plan: each is keyed and held in memory while planning (about 12 µs and
/// 100 bytes each), so 10⁶ plans in seconds. The paper's largest profile has 21 504.
pub const MAX_TASKS: usize = 1_000_000;
/// Sweep points of a plan (each is resolved and checked against the others).
pub const MAX_SWEEP_POINTS: usize = 10_000;

/// The merged blocks a plan is built from.
pub(super) struct Blocks<'a> {
    pub scene: &'a Layered,
    pub sweep: &'a Layered,
    pub run_block: &'a Layered,
    pub scene_keys: &'a [String],
    pub run: &'a RunSettings,
    pub analysis: &'a AnalysisSettings,
}

/// One resolved point per sweep combination; two combinations giving one scene are refused.
pub(super) fn points(
    ctx: &Ctx,
    b: &Blocks,
    combos: &[Vec<(String, Value)>],
    base_dir: &Path,
) -> Result<Vec<PlanPoint>, ManifestError> {
    let (scene, sweep) = (b.scene, b.sweep);
    let mut points: Vec<PlanPoint> = Vec::with_capacity(combos.len());
    let mut seen: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    for combo in combos {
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
        let block = Block {
            name: "scene",
            unknown: "unknown scene key",
            known: b.scene_keys,
            origin: &where_from,
        };
        // A swept value is checked here first, so that the error names its sweep key.
        check_each(ctx, &block, &map, &alone::<SceneConfig>)?;
        let config: SceneConfig = serde_yaml::from_value(Value::Mapping(map))
            .map_err(|e| ctx.err("scene", clean_serde_message(&e)))?;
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
        // Hashed by the scene's canonical text, so that checking stays linear in the points.
        let identity =
            serde_json::to_string(&resolved.spec).map_err(|e| ctx.err("scene", e.to_string()))?;
        if let Some(other) = seen.get(&identity).map(|&j| &points[j]) {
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
                    serde_json::Value::Object(other.coords.clone()),
                    serde_json::Value::Object(coords)
                ),
            ));
        }
        let (task_seconds, _, _) = Estimate::task(&resolved.spec, b.run, b.analysis);
        seen.insert(identity, points.len());
        points.push(PlanPoint {
            coords,
            spec: resolved.spec,
            task_seconds,
            size: None,
        });
    }
    Ok(points)
}

/// The plan's cost, refused beyond the limits before anything is hashed.
pub(super) fn estimate(
    ctx: &Ctx,
    b: &Blocks,
    points: &[PlanPoint],
) -> Result<Estimate, ManifestError> {
    let (run, run_l) = (b.run, b.run_block);
    let task_count = points.len().saturating_mul(run.realizations);
    if task_count > MAX_TASKS {
        return Err(ctx.err(
            &run_l.origin_of("realizations", "run"),
            format!("{task_count} realizations in total is beyond {MAX_TASKS}"),
        ));
    }
    let mut estimate = Estimate::default();
    for p in points {
        estimate.add_point(&p.spec, run, b.analysis, run.realizations);
    }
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
    Ok(estimate)
}

/// A target's largest reach within the same limits as a fixed plan's, so that no round can
/// grow past what a manifest could ask for directly: its most realizations, each point's
/// budget / `duration`, and its longest realization, the largest budget over the fewest
/// realizations that are extended ([`crate::settings::MIN_REALIZATIONS_TO_EXTEND`];
/// `run.duration` with `extend: false`). Errors name `run.target.max_turnover_times` (or its
/// `budget_law`, where that sets a budget).
pub(super) fn check_target_reach(
    ctx: &Ctx,
    b: &Blocks,
    points: &[PlanPoint],
) -> Result<(), ManifestError> {
    let Some(target) = &b.run.target else {
        return Ok(());
    };
    let origin = b.run_block.origin_of("target", "run");
    let key = match target.budget_law {
        Some(_) => format!("{origin}.budget_law"),
        None => format!("{origin}.max_turnover_times"),
    };
    let budgets: Vec<f64> = points.iter().map(|p| target.budget_at(&p.coords)).collect();
    let largest = budgets
        .iter()
        .copied()
        .fold(target.max_turnover_times, f64::max);
    let tasks: f64 = budgets
        .iter()
        .map(|budget| (budget / b.run.duration).floor())
        .sum();
    if tasks > MAX_TASKS as f64 {
        return Err(ctx.err(&key, format!("a round could hold {tasks:.0} realizations, beyond {MAX_TASKS}: lower the budget or raise run.duration")));
    }
    let extended = crate::settings::MIN_REALIZATIONS_TO_EXTEND.max(b.run.realizations) as f64;
    let mut longest = b.run.clone();
    if target.extend {
        longest.duration = b.run.duration.max(largest / extended);
    }
    let mut whole = Estimate::default();
    for (p, budget) in points.iter().zip(&budgets) {
        let (seconds, bytes, _) = Estimate::task(&p.spec, &longest, b.analysis);
        whole.max_task_seconds = whole.max_task_seconds.max(seconds);
        whole.max_task_bytes = whole.max_task_bytes.max(bytes);
        whole.core_seconds += seconds / longest.duration * budget;
    }
    if whole.max_task_bytes > MAX_TASK_BYTES
        || whole.max_task_seconds > MAX_TASK_CORE_HOURS * 3600.0
    {
        return Err(ctx.err(&key, format!("a realization extended to {} turnover times would hold about {} and take {} of CPU (limits {} and {MAX_TASK_CORE_HOURS} core-hours): lower the budget", longest.duration, format_bytes(whole.max_task_bytes), format_seconds(whole.max_task_seconds), format_bytes(MAX_TASK_BYTES))));
    }
    if whole.core_seconds > MAX_TOTAL_CORE_HOURS * 3600.0 {
        return Err(ctx.err(&key, format!("the budget of every point would take about {} of CPU (limit {MAX_TOTAL_CORE_HOURS} core-hours)", format_seconds(whole.core_seconds))));
    }
    Ok(())
}

/// The laws of a swept parameter (`run.transient_law`, `run.target.budget_law`) against the
/// points: each a function of a swept number, and the transient ending before each point's
/// realizations do.
pub(super) fn check_swept_laws(
    ctx: &Ctx,
    b: &Blocks,
    sweep_keys: &[String],
    points: &[PlanPoint],
) -> Result<(), ManifestError> {
    let transient_key = b.run_block.origin_of("transient_law", "run");
    let budget_key = format!("{}.budget_law", b.run_block.origin_of("target", "run"));
    let laws = [
        (b.run.transient_law.as_ref(), &transient_key),
        (
            b.run.target.as_ref().and_then(|t| t.budget_law.as_ref()),
            &budget_key,
        ),
    ];
    for (law, key) in laws {
        if let Some(law) = law {
            check_law_argument(ctx, law, key, sweep_keys, points)?;
        }
    }
    if b.run.transient_law.is_none() {
        return Ok(());
    }
    for p in points {
        let transient = b.run.transient_at(&p.coords);
        if transient >= b.run.duration {
            let coords = serde_json::Value::Object(p.coords.clone());
            return Err(ctx.err(
                &format!("{transient_key}.points"),
                format!(
                    "gives a transient of {transient} at sweep point {coords}, not below run.duration = {}",
                    b.run.duration
                ),
            ));
        }
    }
    Ok(())
}

/// `law.by` is swept, and a number at every point.
fn check_law_argument(
    ctx: &Ctx,
    law: &crate::settings::SweptLaw,
    key: &str,
    sweep_keys: &[String],
    points: &[PlanPoint],
) -> Result<(), ManifestError> {
    if !sweep_keys.contains(&law.by) {
        return Err(ctx.err(
            &format!("{key}.by"),
            format!(
                "`{}` is not swept here (swept: {}): the law is a function of a swept parameter",
                law.by,
                if sweep_keys.is_empty() {
                    "none".to_string()
                } else {
                    sweep_keys.join(", ")
                }
            ),
        ));
    }
    for p in points {
        if p.coords
            .get(&law.by)
            .and_then(serde_json::Value::as_f64)
            .is_none()
        {
            let coords = serde_json::Value::Object(p.coords.clone());
            return Err(ctx.err(
                &format!("{key}.by"),
                format!("`{}` is not a number at sweep point {coords}", law.by),
            ));
        }
    }
    Ok(())
}

/// Every realization of every point, with its key and seed at engine numerics `engine`.
pub(super) fn tasks(
    ctx: &Ctx,
    b: &Blocks,
    points: &[PlanPoint],
    engine: &str,
) -> Result<Vec<Task>, ManifestError> {
    let run = b.run.identity(crate::settings::KeyScheme::Trajectory);
    keyed_tasks(points, &run, b.run.realizations, b.analysis, engine)
        .map_err(|e| ctx.err("scene", e.to_string()))
}
