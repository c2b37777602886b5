//! From cached records to per-point statistics and fits (no file output here).

use crate::record::{Outcome, RealizationRecord};
use engine::fiber::SceneSpec;
use engine::flow::{FlowSpec, TABLE_I};
use engine::stats::{
    fit_amplitude, fit_points, knot_events, knot_probability, knot_sizes, FitError, FitGuard,
    FitModel, FitPoint, KnotSeries, KnotTypeCounts, Lifetimes, ProbabilityEstimate,
    RealizationCounts,
};
use serde_json::{Map, Value};
use std::cmp::Ordering;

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

/// The engine scene of a record (always present since settings are typed; kept as an
/// `Option` so that callers need not change).
pub fn scene_of(record: &RealizationRecord) -> Option<SceneSpec> {
    Some(record.settings.scene.clone())
}

/// The example realization (Favier Fig. 1): at the length nearest the paper's λ = 6, the one
/// with the most located knotted samples (the first of equals, in the order given); its
/// kymograph and its conformations go together. `None` when no knotted portion was located.
pub fn example_realization(records: &[RealizationRecord]) -> Option<usize> {
    let located = |r: &RealizationRecord| {
        (0..r.series.len())
            .filter(|&i| r.series.is_knotted(i) && r.series.start[i] >= 0)
            .count()
    };
    let distance_to_6 = |r: &RealizationRecord| {
        let l = scene_of(r).map_or(f64::INFINITY, |s| s.physics.length);
        ((l - 6.0).abs() * 1e6) as u64
    };
    (0..records.len())
        .filter(|&i| located(&records[i]) > 0)
        .min_by_key(|&i| {
            (
                distance_to_6(&records[i]),
                std::cmp::Reverse(located(&records[i])),
            )
        })
}

/// Size of the knot at a transition's last frame (from the series, as Fig. 6a's sizes are);
/// `None` unless the record holds a whole transition ending at a located knot.
pub fn transition_size(record: &RealizationRecord) -> Option<f64> {
    let [.., last] = record.transition.as_slice() else {
        return None;
    };
    if record.transition.len() != crate::transition::FRAMES || last.start < 0 {
        return None;
    }
    let s = &record.series;
    let i = s.time.iter().position(|&t| t == last.time)?;
    (s.start[i] >= 0).then_some(s.size[i])
}

/// The tight-knot transition a report draws (Favier Fig. 6b): the record whose transition
/// ends at the tightest knot, in ropelength ℓ/(2r₀), over every point; of equals, the one at
/// the length nearest the paper's λ = 6, then the first in the order given. Tightest rather
/// than at λ = 6: a run whose λ = 6 knots all stay loose would otherwise draw a loose knot
/// under the title of a tight one. `None` when no record holds one.
pub fn transition_example(records: &[RealizationRecord]) -> Option<usize> {
    let distance_to_6 = |r: &RealizationRecord| {
        let l = scene_of(r).map_or(f64::INFINITY, |s| s.physics.length);
        (l - 6.0).abs()
    };
    let ropelength = |r: &RealizationRecord, size: f64| {
        let diameter = scene_of(r).map_or(1.0, |s| 2.0 * s.physics.radius);
        size / diameter
    };
    (0..records.len())
        .filter_map(|i| Some((i, ropelength(&records[i], transition_size(&records[i])?))))
        .min_by(|a, b| {
            a.1.total_cmp(&b.1)
                .then(distance_to_6(&records[a.0]).total_cmp(&distance_to_6(&records[b.0])))
                .then(a.0.cmp(&b.0))
        })
        .map(|(i, _)| i)
}

/// Keeps the conformations that a report may draw: every snapshot of the
/// [`example_realization`] and, over the other records in order, the first snapshot of each
/// knot type not kept yet; and the transition frames of the [`transition_example`] only.
/// Reports apply it to records from the cache and the compact results hold only what it keeps;
/// it is idempotent, so both routes draw the same figures.
pub fn retain_snapshots(records: &mut [RealizationRecord]) {
    let tight = transition_example(records);
    for (i, r) in records.iter_mut().enumerate() {
        if Some(i) != tight {
            r.transition.clear();
        }
    }
    let example = example_realization(records);
    let mut seen: Vec<Option<engine::stats::SampleKnot>> = example
        .map(|i| {
            records[i]
                .snapshots
                .iter()
                .map(|s| s.knot.clone())
                .collect()
        })
        .unwrap_or_default();
    for (i, r) in records.iter_mut().enumerate() {
        if Some(i) == example {
            continue;
        }
        r.snapshots.retain(|s| {
            let new = !seen.contains(&s.knot);
            if new {
                seen.push(s.knot.clone());
            }
            new
        });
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

/// Table I label of a flow (coefficients compared after normalisation), else a description.
pub fn flow_label(flow: &FlowSpec) -> String {
    match flow.normalised() {
        Ok(FlowSpec::Abc(c)) => TABLE_I
            .iter()
            .find(|row| {
                let FlowSpec::Abc(d) = FlowSpec::Abc(row.abc())
                    .normalised()
                    .unwrap_or(FlowSpec::None)
                else {
                    return false;
                };
                (0..3).all(|k| (c[k] - d[k]).abs() < 2e-3)
            })
            .map_or_else(
                || format!("ABC({:.3}, {:.3}, {:.3})", c[0], c[1], c[2]),
                |row| row.label.to_string(),
            ),
        Ok(FlowSpec::None) => "none".into(),
        Ok(FlowSpec::Uniform(_)) => "uniform".into(),
        Ok(FlowSpec::Linear(_)) => "linear".into(),
        Err(_) => "invalid".into(),
    }
}

pub fn format_value(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Number(n) => n
            .as_f64()
            .map_or_else(|| n.to_string(), super::format::short_number),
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
        .map(|(_, mut recs)| {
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
            let mut label_keys: Vec<&String> = sweep_keys
                .iter()
                .filter(|k| point.contains_key(*k))
                .collect();
            label_keys.extend(point.keys().filter(|k| !sweep_keys.contains(k)));
            let label = if label_keys.is_empty() {
                "(single point)".to_string()
            } else {
                label_keys
                    .iter()
                    .map(|k| format!("{k} = {}", format_value(&point[*k])))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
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
        })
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

/// The sweep key that a law is a function of.
pub fn abscissa(model: FitModel) -> &'static str {
    match model {
        FitModel::GammaExponential => "rigidity",
        FitModel::LengthPowerLaw => "length",
    }
}

/// A value that the paper quotes, as it prints it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperValue {
    pub parameter: &'static str,
    pub value: f64,
    /// As printed in the caption that is compared.
    pub printed: &'static str,
    /// Where it is printed, and other digits the text gives.
    pub source: &'static str,
}

const fn pv(
    parameter: &'static str,
    value: f64,
    printed: &'static str,
    source: &'static str,
) -> PaperValue {
    PaperValue {
        parameter,
        value,
        printed,
        source,
    }
}

/// Values that Favier quotes for a law, flow and contact setting (Fig. 2 and Fig. 5a captions).
pub fn paper_values(model: FitModel, flow: &str, contact: bool) -> Option<Vec<PaperValue>> {
    const F2A: &str = "Fig. 2a caption";
    const F2B: &str = "Fig. 2b caption";
    Some(match (model, flow, contact) {
        (FitModel::GammaExponential, "L7", true) => vec![
            pv("alpha", 2.6e-3, "2.6×10⁻³", F2A),
            pv("beta", 9.6e4, "9.6×10⁴", F2A),
        ],
        (FitModel::GammaExponential, "L11", true) => vec![
            pv("alpha", 1.4e-3, "1.4×10⁻³", F2A),
            pv("beta", 2.4e4, "2.4×10⁴", F2A),
        ],
        (FitModel::GammaExponential, "111", true) => vec![
            pv("alpha", 4.2e-4, "4.2×10⁻⁴", F2A),
            pv("beta", 2.1e4, "2.1×10⁴", F2A),
        ],
        (FitModel::LengthPowerLaw, "L7", true) => vec![
            pv(
                "lambda_c",
                2.1,
                "2.1",
                "Fig. 2b and 5a captions (the text of Sec. III C gives 2.07; 2.1 is compared)",
            ),
            pv(
                "delta",
                2.9,
                "2.9",
                "Fig. 2b and 5a captions (the text of Sec. III C gives 2.88; 2.9 is compared)",
            ),
        ],
        (FitModel::LengthPowerLaw, "L11", true) => {
            vec![
                pv("lambda_c", 1.6, "1.6", F2B),
                pv("delta", 4.2, "4.2", F2B),
            ]
        }
        (FitModel::LengthPowerLaw, "111", true) => {
            vec![
                pv("lambda_c", 1.8, "1.8", F2B),
                pv("delta", 2.8, "2.8", F2B),
            ]
        }
        (FitModel::LengthPowerLaw, "L7", false) => vec![
            pv("lambda_c", 2.35, "2.35", "Fig. 5a caption, without contact"),
            pv("delta", 1.98, "1.98", "Fig. 5a caption, without contact"),
        ],
        _ => return None,
    })
}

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

/// Fits every curve along each model's abscissa. Seeds are fixed so that a report is
/// reproducible from the cache.
pub fn fit_curves(
    points: &[PointStats],
    sweep_keys: &[String],
    models: &[FitModel],
    guard: &FitGuard,
) -> Vec<CurveFit> {
    let mut out = Vec::new();
    for &model in models {
        let key = abscissa(model);
        for (ci, (curve, members)) in curves_along(points, sweep_keys, key)
            .into_iter()
            .enumerate()
        {
            let fit_input: Vec<FitPoint> = members
                .iter()
                .map(|&i| FitPoint {
                    x: points[i].coordinate(key).unwrap_or(f64::NAN),
                    sigma: points[i].estimate.fit_sigma(),
                    realizations: points[i].counts.clone(),
                })
                .collect();
            let outcome = if members.len() < 2 {
                Err(FitError::TooThin(format!(
                    "{key} takes a single value on this curve"
                )))
            } else {
                fit_points(model, &fit_input, guard, 0x5eed + ci as u64)
            };
            let first = &points[members[0]];
            let paper = paper_values(model, &first.flow, first.contact());
            let paper_params = paper
                .as_ref()
                .and_then(|p| paper_curve(model, p, &fit_input));
            out.push(CurveFit {
                model,
                curve,
                flow: first.flow.clone(),
                contact: first.contact(),
                members,
                outcome,
                paper,
                paper_params,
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
                    duration: 1.0,
                    transient: 0.0,
                    samples_per_time: 4.0,
                },
                scene,
            },
            point: Map::new(),
            realization: 0,
            seed: 0,
            outcome: Outcome::Completed,
            computed: None,
            wall_seconds: 0.0,
            steps: 0,
            diagnostics: Diagnostics::default(),
            series: KnotSeries::new(),
            snapshots: Vec::new(),
            transition: Vec::new(),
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
