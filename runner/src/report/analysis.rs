//! From cached records to per-point statistics and fits (no file output here).

pub use super::favier::paper_values::{paper_values, PaperValue};
pub use crate::format::flow_label;
use crate::record::{Outcome, RealizationRecord};
pub use crate::selection::{
    example_realization, retain_snapshots, scene_of, transition_example, transition_size,
};
use engine::fiber::SceneSpec;
use engine::stats::{
    fit_amplitude, fit_points, knot_events, knot_probability, knot_sizes, test_published, FitError,
    FitGuard, FitModel, FitPoint, JointTest, KnotSeries, KnotTypeCounts, Lifetimes,
    ProbabilityEstimate, RealizationCounts,
};
use serde_json::{Map, Value};
use std::cmp::Ordering;
use std::collections::BTreeMap;

/// All realizations of one sweep point and their statistics.
#[derive(Clone, Debug)]
pub struct PointStats<'a> {
    pub point: Map<String, Value>,
    /// `key = value, …` in manifest order (`(single point)` without a sweep).
    pub label: String,
    pub flow: String,
    pub scene: Option<SceneSpec>,
    pub records: Vec<&'a RealizationRecord>,
    pub failed: usize,
    /// Completed after recovery (every sample produced; they all count).
    pub recovered: usize,
    pub estimate: ProbabilityEstimate,
    pub types: KnotTypeCounts,
    pub lifetimes: Lifetimes,
    pub sizes: Vec<f64>,
    pub counts: Vec<RealizationCounts>,
}

impl PointStats<'_> {
    /// Numeric sweep coordinate `key`, or the scene's value for physics keys.
    pub fn coordinate(&self, key: &str) -> Option<f64> {
        if let Some(v) = self.point.get(key).and_then(Value::as_f64) {
            return Some(v);
        }
        let physics = &self.scene.as_ref()?.physics;
        match key {
            "rigidity" => Some(physics.rigidity),
            "length" => Some(physics.length),
            "stokes" => Some(physics.stokes),
            "radius" => Some(physics.radius),
            _ => None,
        }
    }

    pub fn contact(&self) -> bool {
        self.scene
            .as_ref()
            .is_none_or(|s| s.physics.contact_force.is_some())
    }

    pub fn series(&self) -> Vec<&KnotSeries> {
        self.records.iter().map(|r| &r.series).collect()
    }
}

/// A snapshot's knot as the report names it: `None` when its realization's samples were not
/// knot-analysed (`analysis: {knots: false}`), whatever the record stores (records written
/// before the knot could be left out stored the unknot there).
pub fn snapshot_knot<'a>(
    record: &RealizationRecord,
    snapshot: &'a crate::record::Snapshot,
) -> Option<&'a engine::stats::SampleKnot> {
    snapshot
        .knot
        .as_ref()
        .filter(|_| record.settings.analysis.knots)
}

pub fn format_value(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Number(n) => n
            .as_f64()
            .map_or_else(|| n.to_string(), crate::format::short_number),
        other => other.to_string(),
    }
}

fn compare_values(a: Option<&Value>, b: Option<&Value>) -> Ordering {
    match (a.and_then(Value::as_f64), b.and_then(Value::as_f64)) {
        (Some(x), Some(y)) => x.total_cmp(&y),
        _ => format_value(a.unwrap_or(&Value::Null)).cmp(&format_value(b.unwrap_or(&Value::Null))),
    }
}

/// Groups records by sweep point (sorted by the sweep keys in manifest order) and computes
/// each point's statistics.
pub fn group_points<'a>(
    records: &'a [RealizationRecord],
    sweep_keys: &[String],
) -> Vec<PointStats<'a>> {
    let mut groups: Vec<(String, Vec<&'a RealizationRecord>)> = Vec::new();
    for r in records {
        let key = serde_json::to_string(&r.point).unwrap_or_default();
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(r),
            None => groups.push((key, vec![r])),
        }
    }
    let mut points: Vec<PointStats<'a>> = groups
        .into_iter()
        .map(|(_, recs)| point_stats(recs, sweep_keys))
        .collect();
    points.sort_by(|a, b| {
        sweep_keys
            .iter()
            .map(|k| compare_values(a.point.get(k), b.point.get(k)))
            .find(|o| o.is_ne())
            .unwrap_or(Ordering::Equal)
    });
    points
}

/// The statistics of one sweep point from its records (in any order).
fn point_stats<'a>(mut recs: Vec<&'a RealizationRecord>, sweep_keys: &[String]) -> PointStats<'a> {
    recs.sort_by_key(|r| r.realization);
    let point = recs[0].point.clone();
    let scene = scene_of(recs[0]);
    let flow = match point.get("flow") {
        Some(Value::String(s)) => s.clone(),
        Some(v @ Value::Number(_)) => v.to_string(),
        _ => scene
            .as_ref()
            .map_or_else(|| "?".into(), |s| flow_label(&s.flow)),
    };
    let label = point_label(&point, sweep_keys);
    let series: Vec<&KnotSeries> = recs.iter().map(|r| &r.series).collect();
    let mut lifetimes = Lifetimes::default();
    for s in &series {
        lifetimes.extend(Lifetimes::from_series(s));
    }
    let counts = series
        .iter()
        .map(|s| RealizationCounts {
            samples: s.len(),
            knotted: (0..s.len()).filter(|&i| s.is_knotted(i)).count(),
            events: knot_events(s),
        })
        .collect();
    PointStats {
        failed: recs
            .iter()
            .filter(|r| matches!(r.outcome, Outcome::Failed { .. }))
            .count(),
        recovered: recs
            .iter()
            .filter(|r| matches!(r.outcome, Outcome::Recovered { .. }))
            .count(),
        estimate: knot_probability(&series),
        types: KnotTypeCounts::from_series(&series),
        sizes: knot_sizes(&series),
        lifetimes,
        counts,
        point,
        label,
        flow,
        scene,
        records: recs,
    }
}

/// A point's label: its coordinates, the sweep keys first in manifest order, or "(single
/// point)" without any.
pub(crate) fn point_label(point: &serde_json::Map<String, Value>, sweep_keys: &[String]) -> String {
    let mut label_keys: Vec<&String> = sweep_keys
        .iter()
        .filter(|k| point.contains_key(*k))
        .collect();
    label_keys.extend(point.keys().filter(|k| !sweep_keys.contains(k)));
    if label_keys.is_empty() {
        "(single point)".to_string()
    } else {
        label_keys
            .iter()
            .map(|k| format!("{k} = {}", format_value(&point[*k])))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

pub use crate::settings::abscissa;

/// The paper's law on our axes: its quoted parameters, with the amplitude A (which it does not
/// quote) fitted to our points with λc and δ held at its values.
pub fn paper_curve(model: FitModel, paper: &[PaperValue], points: &[FitPoint]) -> Option<Vec<f64>> {
    let get = |name: &str| paper.iter().find(|v| v.parameter == name).map(|v| v.value);
    match model {
        FitModel::GammaExponential => Some(vec![get("alpha")?, get("beta")?]),
        FitModel::LengthPowerLaw => {
            let shape = [get("lambda_c")?, get("delta")?];
            let a = fit_amplitude(model, points, &shape)?;
            Some(vec![a, shape[0], shape[1]])
        }
    }
}

/// The paper's values of `model`'s parameters in its order, `None` for one it does not quote
/// (the amplitude of the length law); `None` without a full set to test.
fn published_set(model: FitModel, paper: &[PaperValue]) -> Option<Vec<Option<f64>>> {
    let get = |name: &str| paper.iter().find(|v| v.parameter == name).map(|v| v.value);
    let set: Vec<Option<f64>> = model.parameter_names().iter().map(|n| get(n)).collect();
    set[1..].iter().all(Option::is_some).then_some(set)
}

/// The joint test of the paper's parameter set on a fitted curve's points (the intervals'
/// guard and bootstrap seed).
fn paper_joint_test(
    model: FitModel,
    paper: &[PaperValue],
    points: &[FitPoint],
    guard: &FitGuard,
    seed: u64,
) -> Option<Result<JointTest, FitError>> {
    let published = published_set(model, paper)?;
    Some(test_published(model, points, &published, guard, seed))
}

/// One fitted (or refused) curve.
#[derive(Debug)]
pub struct CurveFit {
    pub model: FitModel,
    /// The coordinates shared by the curve's points (all but the abscissa), e.g. `flow = L7`.
    pub curve: String,
    pub flow: String,
    pub contact: bool,
    /// Indices into the point list.
    pub members: Vec<usize>,
    pub outcome: Result<engine::stats::fit::Fit, FitError>,
    /// The paper's quoted values for this curve, if any.
    pub paper: Option<Vec<PaperValue>>,
    /// Parameters of the paper's law on these points (see [`paper_curve`]).
    pub paper_params: Option<Vec<f64>>,
    /// The joint test of the paper's values (see `paper_joint_test`); `None` where the fit was
    /// refused or the paper quotes no full set.
    pub joint: Option<Result<JointTest, FitError>>,
}

/// Curve label of a point: its coordinates except `exclude`, plus contact when off.
pub fn curve_label(p: &PointStats, sweep_keys: &[String], exclude: &str) -> String {
    let mut parts: Vec<String> = sweep_keys
        .iter()
        .filter(|k| k.as_str() != exclude)
        .filter_map(|k| p.point.get(k).map(|v| format!("{k} = {}", format_value(v))))
        .collect();
    if !p.point.contains_key("flow") {
        parts.insert(0, format!("flow = {}", p.flow));
    }
    if !p.contact() && !p.point.contains_key("contact_force") {
        parts.push("no contact".into());
    }
    parts.join(", ")
}

/// The point with knots whose `key` is nearest `target` (of those at the same distance, the one
/// with the most knotted samples, then the first), when `key` is swept over two or more values.
pub fn nearest_with_knots(
    points: &[PointStats],
    sweep_keys: &[String],
    key: &str,
    target: f64,
) -> Option<usize> {
    let mut values: Vec<f64> = points.iter().filter_map(|p| p.coordinate(key)).collect();
    values.sort_by(f64::total_cmp);
    values.dedup();
    if !sweep_keys.iter().any(|k| k == key) || values.len() < 2 {
        return None;
    }
    (0..points.len())
        .filter(|&i| points[i].types.knotted > 0)
        .filter_map(|i| Some((i, (points[i].coordinate(key)? - target).abs())))
        .min_by(|a, b| {
            a.1.total_cmp(&b.1)
                .then(points[b.0].types.knotted.cmp(&points[a.0].types.knotted))
                .then(a.0.cmp(&b.0))
        })
        .map(|(i, _)| i)
}

/// Whether swept key `a` determines `b` over the points (equal values of `a` come with equal
/// values of `b`) while `b` takes at least two values. The keys of a zipped sweep determine
/// one another (fig8: r₀ sets the points per unit length); in a product sweep none does.
fn determines(points: &[PointStats], a: &str, b: &str) -> bool {
    let value = |p: &PointStats, k: &str| p.point.get(k).cloned();
    let varies = points
        .iter()
        .any(|p| value(p, b) != points.first().and_then(|q| value(q, b)));
    varies
        && points.iter().all(|p| {
            points
                .iter()
                .all(|q| value(p, a) != value(q, a) || value(p, b) == value(q, b))
        })
}

/// Whether P is drawn against swept key `key`: not when it follows another key (is determined
/// by one that it does not determine), and of keys that determine each other only the first in
/// the manifest's order. A zipped sweep has one abscissa, its first key.
pub fn is_abscissa(points: &[PointStats], sweep_keys: &[String], key: &str) -> bool {
    let at = sweep_keys.iter().position(|k| k == key);
    !sweep_keys.iter().enumerate().any(|(j, other)| {
        other != key
            && determines(points, other, key)
            && (!determines(points, key, other) || at.is_some_and(|i| j < i))
    })
}

/// Curves of points along `key`: groups of points sharing every other coordinate, except the
/// keys that `key` determines (they move along the abscissa with it).
pub fn curves_along(
    points: &[PointStats],
    sweep_keys: &[String],
    key: &str,
) -> Vec<(String, Vec<usize>)> {
    let label_keys: Vec<String> = sweep_keys
        .iter()
        .filter(|k| k.as_str() == key || !determines(points, key, k))
        .cloned()
        .collect();
    let mut curves: Vec<(String, Vec<usize>)> = Vec::new();
    for (i, p) in points.iter().enumerate() {
        if p.coordinate(key).is_none() {
            continue;
        }
        let label = curve_label(p, &label_keys, key);
        match curves.iter_mut().find(|(l, _)| *l == label) {
            Some((_, v)) => v.push(i),
            None => curves.push((label, vec![i])),
        }
    }
    for (_, members) in &mut curves {
        members.sort_by(|&a, &b| {
            points[a]
                .coordinate(key)
                .unwrap_or(0.0)
                .total_cmp(&points[b].coordinate(key).unwrap_or(0.0))
        });
    }
    curves
}

/// The fits to make: those named in the manifest, else the laws whose abscissa is swept.
pub fn fits_to_make(names: &[String], sweep_keys: &[String]) -> (Vec<FitModel>, Vec<String>) {
    let mut unknown = Vec::new();
    let models: Vec<FitModel> = if names.is_empty() {
        [FitModel::GammaExponential, FitModel::LengthPowerLaw]
            .into_iter()
            .filter(|m| sweep_keys.iter().any(|k| k == abscissa(*m)))
            .collect()
    } else {
        names
            .iter()
            .filter_map(|n| {
                let m = FitModel::from_name(n);
                if m.is_none() {
                    unknown.push(n.clone());
                }
                m
            })
            .collect()
    };
    (models, unknown)
}

/// Fits every curve along each model's abscissa, on the stretch `fit_range` gives it (all of
/// it without an entry). Seeds are fixed so that a report is reproducible from the cache.
pub fn fit_curves(
    points: &[PointStats],
    sweep_keys: &[String],
    models: &[FitModel],
    fit_range: &BTreeMap<String, [f64; 2]>,
    guard: &FitGuard,
) -> Vec<CurveFit> {
    let mut out = Vec::new();
    for &model in models {
        let key = abscissa(model);
        let in_range = |i: &usize| {
            fit_range.get(key).is_none_or(|&[lo, hi]| {
                points[*i]
                    .coordinate(key)
                    .is_some_and(|x| lo <= x && x <= hi)
            })
        };
        for (ci, (curve, along)) in curves_along(points, sweep_keys, key)
            .into_iter()
            .enumerate()
        {
            let first = &points[along[0]];
            let members: Vec<usize> = along.iter().copied().filter(in_range).collect();
            let fit_input: Vec<FitPoint> = members
                .iter()
                .map(|&i| FitPoint {
                    x: points[i].coordinate(key).unwrap_or(f64::NAN),
                    sigma: points[i].estimate.fit_sigma(),
                    realizations: points[i].counts.clone(),
                })
                .collect();
            let outcome = if members.len() < 2 {
                Err(FitError::TooThin(match fit_range.get(key) {
                    Some([lo, hi]) => format!(
                        "{} point(s) with {key} in report.fit_range [{lo}, {hi}]",
                        members.len()
                    ),
                    None => format!("{key} takes a single value on this curve"),
                }))
            } else {
                fit_points(model, &fit_input, guard, 0x5eed + ci as u64)
            };
            let paper = paper_values(model, &first.flow, first.contact());
            let paper_params = paper
                .as_ref()
                .and_then(|p| paper_curve(model, p, &fit_input));
            let joint = match (&outcome, &paper) {
                (Ok(_), Some(p)) => {
                    paper_joint_test(model, p, &fit_input, guard, 0x5eed + ci as u64)
                }
                _ => None,
            };
            out.push(CurveFit {
                model,
                curve,
                flow: first.flow.clone(),
                contact: first.contact(),
                members,
                outcome,
                paper,
                paper_params,
                joint,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::{Outcome, RealizationRecord};
    use engine::fiber::{Diagnostics, Initial, Numerics, Physics};
    use engine::flow::FlowSpec;

    fn record_with(scene: SceneSpec) -> RealizationRecord {
        RealizationRecord {
            key: "k".into(),
            engine_version: "v".into(),
            settings: crate::settings::TaskSettings {
                analysis: crate::settings::AnalysisSettings {
                    knot: engine::knot::KnotOptions::default(),
                    snapshots: 6,
                    knots: true,
                    transition_interval: None,
                },
                engine: "v".into(),
                realization: 0,
                run: crate::settings::RunIdentity {
                    duration: Some(1.0),
                    transient: Some(0.0),
                    samples_per_time: 4.0,
                },
                scene,
            },
            point: Map::new(),
            realization: 0,
            seed: 0,
            duration: None,
            outcome: Outcome::Completed,
            computed: None,
            wall_seconds: 0.0,
            steps: 0,
            diagnostics: Diagnostics::default(),
            series: KnotSeries::new(),
            snapshots: Vec::new(),
            transition: Vec::new(),
            knot_limits: Vec::new(),
        }
    }

    #[test]
    fn scene_and_flow_label_are_read_from_typed_settings() {
        let spec = SceneSpec {
            flow: FlowSpec::from_label("L11").unwrap().normalised().unwrap(),
            physics: Physics::default(),
            numerics: Numerics::default(),
            initial: Initial::RandomStraight,
        };
        let scene = scene_of(&record_with(spec.clone())).expect("scene found");
        assert_eq!(scene, spec);
        assert_eq!(flow_label(&scene.flow), "L11");
        // Table I prints four decimals: the unnormalised row still matches its label.
        assert_eq!(flow_label(&FlowSpec::from_label("L7").unwrap()), "L7");
        assert_eq!(
            flow_label(&FlowSpec::Abc([1.0, 0.0, 0.0])),
            "ABC(1.000, 0.000, 0.000)"
        );
        assert_eq!(flow_label(&FlowSpec::None), "none");
    }
}
