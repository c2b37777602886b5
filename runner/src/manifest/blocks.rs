//! Validation of the scene, run and analysis blocks after merging: each key against its type,
//! then the run block's own rules.

use super::check::{alone, check_each, clean_serde_message, field_names, Block};
use super::error::{Ctx, ManifestError};
use super::profiles::Layered;
use super::raw::{RawAnalysisExtra, RawRun};
use crate::scene::SceneConfig;
use crate::settings::{AnalysisSettings, RunSettings, SweptLaw, Target};
use engine::knot::KnotOptions;
use serde_yaml::{Mapping, Value};

/// Scene keys a manifest may not set: they belong to `run` or are derived.
pub(super) const SCENE_FORBIDDEN: [(&str, &str); 3] = [
    ("duration", "set `run.duration` instead"),
    ("samples_per_time", "set `run.samples_per_time` instead"),
    (
        "seed",
        "seeds are derived from each realization's cache key",
    ),
];

/// The scene keys a manifest may set (and sweep).
pub(super) fn scene_keys() -> Vec<String> {
    field_names::<SceneConfig>()
        .into_iter()
        .filter(|k| !SCENE_FORBIDDEN.iter().any(|(f, _)| f == k))
        .collect()
}

/// Every key of the merged scene block, each value against [`SceneConfig`].
pub(super) fn check_scene(
    ctx: &Ctx,
    scene: &Layered,
    known: &[String],
) -> Result<(), ManifestError> {
    for (k, why) in SCENE_FORBIDDEN {
        if scene.map.contains_key(k) {
            let mut e = ctx.err(&scene.origin_of(k, "scene"), "is not a manifest scene key");
            e.hint = Some(why.to_string());
            return Err(e);
        }
    }
    let origin = |k: &str| scene.origin_of(k, "scene");
    let block = Block {
        name: "scene",
        unknown: "unknown scene key",
        known,
        origin: &origin,
    };
    check_each(ctx, &block, &scene.map, &alone::<SceneConfig>)
}

pub(super) fn resolve_run(ctx: &Ctx, l: &Layered) -> Result<RunSettings, ManifestError> {
    let known = field_names::<RawRun>();
    let origin = |k: &str| l.origin_of(k, "run");
    let block = Block {
        name: "run",
        unknown: "unknown key in `run`",
        known: &known,
        origin: &origin,
    };
    check_each(ctx, &block, &l.map, &alone::<RawRun>)?;
    let raw: RawRun = serde_yaml::from_value(Value::Mapping(l.map.clone()))
        .map_err(|e| ctx.err("run", clean_serde_message(&e)))?;
    let finite_pos = |k: &str, v: f64| -> Result<f64, ManifestError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(ctx.err(&origin(k), format!("must be a finite number > 0, got {v}")))
        }
    };
    let duration = finite_pos("duration", raw.duration.unwrap_or(100.0))?;
    let transient = raw.transient.unwrap_or(0.0);
    if !(transient.is_finite() && transient >= 0.0 && transient < duration) {
        return Err(ctx.err(
            &origin("transient"),
            format!("must be ≥ 0 and below run.duration = {duration}, got {transient}"),
        ));
    }
    let transient_law = match &raw.transient_law {
        Some(law) => Some(check_swept_law(
            ctx,
            &origin("transient_law"),
            law,
            TRANSIENT_LAW,
        )?),
        None => None,
    };
    // The engine's rule: the scene is sampled at this rate.
    let samples_per_time = raw.samples_per_time.unwrap_or(4.0);
    engine::fiber::validate_samples_per_time(samples_per_time)
        .map_err(|e| ctx.err(&origin("samples_per_time"), e.message))?;
    let realizations = raw.realizations.unwrap_or(1);
    if realizations == 0 {
        return Err(ctx.err(&origin("realizations"), "must be at least 1"));
    }
    let checkpoint_every = finite_pos("checkpoint_every", raw.checkpoint_every.unwrap_or(100.0))?;
    let target = match &raw.target {
        Some(t) => Some(check_target(
            ctx,
            &origin("target"),
            t,
            realizations,
            duration,
        )?),
        None => None,
    };
    Ok(RunSettings {
        duration,
        transient,
        transient_law,
        samples_per_time,
        realizations,
        checkpoint_every,
        target,
    })
}

/// What a [`SweptLaw`] sets, for its messages: the setting's name and an example.
struct LawKind {
    setting: &'static str,
    hint: &'static str,
}

const TRANSIENT_LAW: LawKind = LawKind {
    setting: "transient",
    hint: "e.g. `transient_law: {by: length, points: [[10, 300], [12, 500]]}`: 300 up to λ = 10, rising linearly to 500 at λ = 12",
};

const BUDGET_LAW: LawKind = LawKind {
    setting: "budget",
    hint: "e.g. `budget_law: {by: length, points: [[2, 40000], [2.5, 160000], [3, 40000]]}`: 160 000 turnover times at λ = 2.5, max_turnover_times elsewhere",
};

/// A `run.transient_law` or `run.target.budget_law` on its own: finite anchors in increasing
/// value, settings finite and ≥ 0 (that `by` is swept, and what the law gives at each point,
/// is checked with the points).
fn check_swept_law(
    ctx: &Ctx,
    key: &str,
    law: &super::raw::RawSweptLaw,
    kind: LawKind,
) -> Result<SweptLaw, ManifestError> {
    let fail = |why: String| {
        let mut e = ctx.err(&format!("{key}.points"), why);
        e.hint = Some(kind.hint.into());
        e
    };
    let setting = kind.setting;
    if law.points.is_empty() {
        return Err(fail(format!(
            "must hold at least one [value, {setting}] pair"
        )));
    }
    for (i, &[x, t]) in law.points.iter().enumerate() {
        if !(x.is_finite() && t.is_finite() && t >= 0.0) {
            return Err(fail(format!(
                "pair {i} is [{x}, {t}]: the value must be finite and the {setting} a finite number ≥ 0"
            )));
        }
        if i > 0 && x <= law.points[i - 1][0] {
            return Err(fail(format!(
                "the values must increase: pair {i} ({x}) does not follow {}",
                law.points[i - 1][0]
            )));
        }
    }
    Ok(SweptLaw {
        by: law.by.clone(),
        points: law.points.iter().map(|&[x, t]| (x, t)).collect(),
    })
}

/// `run.target`: a relative error a 95 % interval can reach, and a budget that holds at least
/// the first round (`realizations` × `duration`, which a target run starts from).
fn check_target(
    ctx: &Ctx,
    key: &str,
    t: &super::raw::RawTarget,
    realizations: usize,
    duration: f64,
) -> Result<Target, ManifestError> {
    let e = t.relative_error;
    if !(e.is_finite() && e > 0.0 && e < 1.0) {
        let mut err = ctx.err(
            &format!("{key}.relative_error"),
            format!("must be a number in (0, 1), got {e}"),
        );
        err.hint = Some("0.15 asks for P within ±15 % at 95 %".into());
        return Err(err);
    }
    let budget = t.max_turnover_times;
    let first_round = realizations as f64 * duration;
    if !(budget.is_finite() && budget >= first_round) {
        let mut err = ctx.err(
            &format!("{key}.max_turnover_times"),
            format!(
                "must be a finite number of at least the first round, run.realizations × run.duration = {realizations} × {duration} = {first_round}, got {budget}"
            ),
        );
        err.hint = Some(
            "raise the budget, or lower run.realizations or run.duration (the first round's)"
                .into(),
        );
        return Err(err);
    }
    let budget_law = match &t.budget_law {
        Some(law) => Some(check_swept_law(
            ctx,
            &format!("{key}.budget_law"),
            law,
            BUDGET_LAW,
        )?),
        None => None,
    };
    Ok(Target {
        relative_error: e,
        max_turnover_times: budget,
        extend: t.extend.unwrap_or(true),
        budget_law,
    })
}

/// The analysis block: the engine's [`KnotOptions`] keys (over its defaults) plus the runner's
/// own ([`RawAnalysisExtra`]).
pub(super) fn resolve_analysis(ctx: &Ctx, l: &Layered) -> Result<AnalysisSettings, ManifestError> {
    let defaults = match serde_yaml::to_value(KnotOptions::default()) {
        Ok(Value::Mapping(m)) => m,
        _ => Mapping::new(),
    };
    let mut knot_keys: Vec<String> = defaults
        .keys()
        .filter_map(|k| k.as_str().map(String::from))
        .collect();
    // Left out of the defaults' serialized form (and the cache key) while it is the default.
    knot_keys.push("budget".into());
    let mut known = knot_keys.clone();
    known.extend(field_names::<RawAnalysisExtra>());
    let is_knot = |k: &Value| knot_keys.iter().any(|n| Some(n.as_str()) == k.as_str());
    let origin = |k: &str| l.origin_of(k, "analysis");
    let block = Block {
        name: "analysis",
        unknown: "unknown key in `analysis`",
        known: &known,
        origin: &origin,
    };
    // KnotOptions has no optional fields: a knot key is tried over the defaults.
    let parse_one = |k: &Value, v: &Value| {
        if is_knot(k) {
            let mut trial = defaults.clone();
            trial.insert(k.clone(), v.clone());
            serde_yaml::from_value::<KnotOptions>(Value::Mapping(trial)).map(|_| ())
        } else {
            alone::<RawAnalysisExtra>(k, v)
        }
    };
    check_each(ctx, &block, &l.map, &parse_one)?;
    let mut knot = defaults.clone();
    let mut extra = Mapping::new();
    for (k, v) in &l.map {
        let into = if is_knot(k) { &mut knot } else { &mut extra };
        into.insert(k.clone(), v.clone());
    }
    let knot: KnotOptions = serde_yaml::from_value(Value::Mapping(knot))
        .map_err(|e| ctx.err("analysis", clean_serde_message(&e)))?;
    let extra: RawAnalysisExtra = serde_yaml::from_value(Value::Mapping(extra))
        .map_err(|e| ctx.err("analysis", clean_serde_message(&e)))?;
    if let Err(e) = knot.budget.validate() {
        return Err(ctx.err(&format!("{}.{}", origin("budget"), e.field), e.to_string()));
    }
    let snapshots = extra.snapshots.unwrap_or(6);
    if snapshots > 1000 {
        return Err(ctx.err(
            &origin("snapshots"),
            format!("{snapshots} snapshots per realization is too many (limit 1000)"),
        ));
    }
    let knots = extra.knots.unwrap_or(true);
    if let Some(t) = extra.transition_interval {
        let key = origin("transition_interval");
        if !(t.is_finite() && t > 0.0) {
            return Err(ctx.err(&key, format!("must be a finite number > 0, got {t}")));
        }
        // The frames are chosen by knot size: a knot must be analysed and located.
        if !knots || !knot.locate {
            let mut e = ctx.err(
                &key,
                "needs the knots analysed and located (their size chooses the frames)",
            );
            e.hint = Some("set `analysis.locate: true` (and leave `knots` on)".into());
            return Err(e);
        }
    }
    // Without analysis the knot options change nothing: keep them out of the key.
    let knot = if knots { knot } else { KnotOptions::default() };
    let snapshots = if knots { snapshots } else { 0 };
    Ok(AnalysisSettings {
        knot,
        snapshots,
        knots,
        transition_interval: extra.transition_interval,
    })
}
