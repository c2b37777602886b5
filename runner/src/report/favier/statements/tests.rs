//! Each stated test on synthetic points built so that it must come out each of its three
//! ways (issue 21).
use super::*;
use crate::record::{Outcome, RealizationRecord};
use crate::report::analysis::group_points;
use engine::fiber::{Diagnostics, Initial, Numerics, Physics, SceneSpec};
use engine::flow::FlowSpec;
use engine::knot::KnotName;
use serde_json::{json, Map, Value};

/// Samples of one realization: `None` the unknot, else a knot name with its size.
type Samples = Vec<Option<(&'static str, f64)>>;

/// `n` samples knotted with `name` for `run` of every `period` (P = run / period).
fn periodic(n: usize, period: usize, run: usize, name: &'static str, size: f64) -> Samples {
    (0..n)
        .map(|i| (i % period < run).then_some((name, size)))
        .collect()
}

fn record(
    point: &Value,
    physics: Physics,
    flow: &str,
    index: usize,
    s: &Samples,
) -> RealizationRecord {
    let mut series = KnotSeries::new();
    for (i, k) in s.iter().enumerate() {
        let t = 0.25 * i as f64;
        match k {
            None => series.push(t, &KnotName::Unknot, None),
            Some((name, size)) => {
                let knot: KnotName = name.parse().expect("knot name");
                series.push(t, &knot, Some((0, 10, *size)));
            }
        }
    }
    let scene = SceneSpec {
        flow: FlowSpec::from_label(flow).unwrap().normalised().unwrap(),
        physics,
        numerics: Numerics::default(),
        initial: Initial::RandomStraight,
    };
    RealizationRecord {
        key: format!("k{index}"),
        engine_version: "v".into(),
        settings: crate::settings::TaskSettings {
            analysis: crate::settings::AnalysisSettings {
                knot: engine::knot::KnotOptions::default(),
                snapshots: 0,
                knots: true,
                transition_interval: None,
            },
            engine: "v".into(),
            realization: index,
            run: crate::settings::RunIdentity {
                duration: None,
                transient: None,
                samples_per_time: 4.0,
            },
            scene,
        },
        point: point.as_object().cloned().unwrap_or_else(Map::new),
        realization: index,
        seed: 0,
        duration: Some(1.0),
        outcome: Outcome::Completed,
        computed: None,
        wall_seconds: 0.0,
        steps: 0,
        diagnostics: Diagnostics::default(),
        series,
        snapshots: Vec::new(),
        transition: Vec::new(),
        knot_limits: Vec::new(),
    }
}

/// Four realizations of `samples` at each point (flow, physics, sweep coordinates).
fn records(points: &[(&str, Physics, Value, Samples)]) -> Vec<RealizationRecord> {
    points
        .iter()
        .flat_map(|(flow, physics, point, s)| {
            (0..4).map(move |r| record(point, physics.clone(), flow, r, s))
        })
        .collect()
}

fn physics(length: f64, rigidity: f64, radius: f64) -> Physics {
    Physics {
        length,
        rigidity,
        radius,
        ..Physics::default()
    }
}

fn verdicts(records: &[RealizationRecord], keys: &[&str], claim: &str) -> Vec<String> {
    let keys: Vec<String> = keys.iter().map(|k| k.to_string()).collect();
    let points = group_points(records, &keys);
    claims(&points, &keys, &[])
        .into_iter()
        .filter(|r| r.claim.starts_with(claim))
        .map(|r| r.verdict)
        .collect()
}

const MANY: usize = 4000;

#[test]
fn l7_ranking_needs_significance_both_ways() {
    let by_flow = |l7: Samples, other: Samples| {
        let ph = physics(4.0, 1e-3, 1e-2);
        records(&[
            ("L7", ph.clone(), json!({"flow": "L7"}), l7),
            ("L11", ph.clone(), json!({"flow": "L11"}), other.clone()),
            ("111", ph, json!({"flow": "111"}), other),
        ])
    };
    let high = periodic(MANY, 10, 3, "3_1", 1.0);
    let low = periodic(MANY, 50, 1, "3_1", 1.0);
    let claim = "L7 is the most";
    assert_eq!(
        verdicts(&by_flow(high.clone(), low.clone()), &["flow"], claim),
        [SUPPORTED]
    );
    assert_eq!(
        verdicts(&by_flow(low, high), &["flow"], claim),
        [INCONSISTENT]
    );
    // A lead of one knotted sample in 40: no significance either way. The knots are moved off
    // the first sample: a realization that starts knotted has its start corrected away.
    let off_start = |mut s: Samples| {
        s.rotate_right(10);
        s
    };
    let few = off_start(periodic(40, 20, 1, "3_1", 1.0));
    let fewer = off_start(periodic(40, 40, 1, "3_1", 1.0));
    assert_eq!(
        verdicts(&by_flow(few, fewer), &["flow"], claim),
        [UNCONSTRAINED]
    );
}

#[test]
fn absence_below_1_5_is_tested_below_1_5() {
    let at = |lengths: &[f64], knotted_at_1: bool| {
        let pts: Vec<(&str, Physics, Value, Samples)> = lengths
            .iter()
            .map(|&l| {
                let s = if l > 1.5 || (knotted_at_1 && l == 1.0) {
                    periodic(MANY, 10, 3, "3_1", 1.0)
                } else {
                    vec![None; MANY]
                };
                ("L7", physics(l, 1e-3, 1e-2), json!({"length": l}), s)
            })
            .collect();
        verdicts(&records(&pts), &["length"], "No knot for λ < 1.5")
    };
    assert_eq!(at(&[1.0, 1.25, 2.0], false), [CONSISTENT]);
    assert_eq!(at(&[1.0, 1.25, 2.0], true), [INCONSISTENT]);
    // Starting at 1.5 (as fig2b does) tests nothing below it.
    assert_eq!(at(&[1.5, 2.0], false), [UNCONSTRAINED]);
}

#[test]
fn onset_in_gamma_is_detection_limited_unless_knots_sit_above_it() {
    let sweep = |knots_at: &[f64]| {
        let pts: Vec<(&str, Physics, Value, Samples)> = [1e-3, 1e-2, 1e-1]
            .iter()
            .map(|&g| {
                let s = if knots_at.contains(&g) {
                    periodic(MANY, 10, 3, "3_1", 1.0)
                } else {
                    vec![None; MANY]
                };
                ("L7", physics(4.0, g, 1e-2), json!({"rigidity": g}), s)
            })
            .collect();
        verdicts(&records(&pts), &["rigidity"], "The first knots appear")
    };
    assert_eq!(sweep(&[1e-3, 1e-2]), [CONSISTENT]);
    assert_eq!(sweep(&[1e-3, 1e-2, 1e-1]), [INCONSISTENT]);
    // None at 1e-2, where the paper's own law expects ~1e-3 knotted samples here.
    assert_eq!(sweep(&[1e-3]), [UNCONSTRAINED]);
}

#[test]
fn plateau_is_a_common_mean_that_could_be_rejected() {
    // L7's law is within 2× of α for Γ ≤ 2.7e-3: the points 1e-4, 1e-3 and 2e-3.
    let sweep = |s: [Samples; 3]| {
        let pts: Vec<(&str, Physics, Value, Samples)> = [1e-4, 1e-3, 2e-3]
            .iter()
            .zip(s)
            .map(|(&g, s)| ("L7", physics(4.0, g, 1e-2), json!({"rigidity": g}), s))
            .collect();
        verdicts(&records(&pts), &["rigidity"], "At small Γ")
    };
    let p = || periodic(MANY, 10, 2, "3_1", 1.0);
    assert_eq!(sweep([p(), p(), p()]), [CONSISTENT]);
    assert_eq!(
        sweep([p(), vec![None; MANY], periodic(MANY, 10, 5, "3_1", 1.0)]),
        [INCONSISTENT]
    );
    let rare = || periodic(400, 400, 1, "3_1", 1.0);
    assert_eq!(sweep([rare(), rare(), rare()]), [UNCONSTRAINED]);
}

#[test]
fn trefoil_lead_is_counted_in_episodes_both_ways() {
    let one = |s: Samples| {
        let pts = [("L7", physics(4.0, 1e-3, 1e-2), json!({"length": 4.0}), s)];
        verdicts(&records(&pts), &["length"], "The trefoil")
    };
    let mixed = |trefoils: usize, figure_eights: usize| -> Samples {
        let mut s = Vec::new();
        for k in 0..trefoils + figure_eights {
            s.extend([None, None, None]);
            s.push(Some((if k < trefoils { "3_1" } else { "4_1" }, 1.0)));
        }
        s
    };
    assert_eq!(one(mixed(40, 5)), [CONSISTENT]);
    assert_eq!(one(mixed(5, 40)), [INCONSISTENT]);
    assert_eq!(one(mixed(3, 2)), [UNCONSTRAINED]);
}

#[test]
fn knot_type_leads_by_episodes_three_ways() {
    let maps = |a: usize, b: usize, b_name: &str| -> Vec<BTreeMap<String, usize>> {
        (0..4)
            .map(|_| BTreeMap::from([("6_1".to_string(), a), (b_name.to_string(), b)]))
            .collect()
    };
    let six = |a, b| six_one_over_six_two(&maps(a, b, "6_2")).unwrap().verdict;
    assert_eq!(six(20, 2), SUPPORTED);
    assert_eq!(six(2, 20), INCONSISTENT);
    assert_eq!(six(2, 1), UNCONSTRAINED);
    // 228 of 229 in one realization (fig3): the spread between realizations decides.
    let lumpy = vec![
        BTreeMap::from([("6_2".to_string(), 57)]),
        BTreeMap::from([("6_1".to_string(), 1)]),
        BTreeMap::new(),
        BTreeMap::from([("6_2".to_string(), 1)]),
    ];
    assert_eq!(six_one_over_six_two(&lumpy).unwrap().verdict, UNCONSTRAINED);
    let eight = |a, b| {
        let m: Vec<BTreeMap<String, usize>> = (0..4)
            .map(|_| BTreeMap::from([("8_20".to_string(), a), ("8_8".to_string(), b)]))
            .collect();
        eight_twenty_leads(&m).unwrap().verdict
    };
    assert_eq!(eight(20, 2), SUPPORTED);
    assert_eq!(eight(2, 20), INCONSISTENT);
    assert_eq!(eight(2, 1), UNCONSTRAINED);
}

#[test]
fn size_peak_is_a_mode_interval_against_half_the_length() {
    let at = |sizes: [f64; 2]| {
        let s: Samples = (0..400).map(|i| Some(("3_1", sizes[i % 2]))).collect();
        let pts = [("L7", physics(4.0, 1e-3, 1e-2), json!({"length": 4.0}), s)];
        verdicts(&records(&pts), &["length"], "The knot-size PDF")
    };
    assert_eq!(at([2.0, 2.01]), [CONSISTENT]);
    assert_eq!(at([3.4, 3.41]), [INCONSISTENT]);
    // Half the samples at 0.1 L, half at 0.9 L: the mode could be either.
    let split = {
        let mut r = records(&[(
            "L7",
            physics(4.0, 1e-3, 1e-2),
            json!({"length": 4.0}),
            vec![Some(("3_1", 0.4)); 100],
        )]);
        for (i, rec) in r.iter_mut().enumerate() {
            if i % 2 == 1 {
                rec.series.size.iter_mut().for_each(|s| *s = 3.6);
            }
        }
        r
    };
    assert_eq!(
        verdicts(&split, &["length"], "The knot-size PDF"),
        [UNCONSTRAINED]
    );
}

#[test]
fn radius_limit_is_an_equivalence_at_fixed_resolution() {
    let pair = |small: Samples, points_small: usize| {
        let mut r = records(&[
            (
                "L7",
                physics(4.0, 1e-3, 5e-3),
                json!({"radius": 5e-3}),
                small,
            ),
            (
                "L7",
                physics(4.0, 1e-3, 1e-2),
                json!({"radius": 1e-2}),
                periodic(MANY, 10, 2, "3_1", 1.0),
            ),
        ]);
        for rec in r.iter_mut().take(4) {
            rec.settings.scene.numerics.points = points_small;
        }
        let same = r[4].settings.scene.numerics.points;
        verdicts(&r, &["radius"], "P reaches its small-r₀ limit")
            .into_iter()
            .map(|v| (v, same))
            .collect::<Vec<_>>()
    };
    let n = Numerics::default().points;
    let same = periodic(MANY, 10, 2, "3_1", 1.0);
    assert_eq!(pair(same.clone(), n)[0].0, CONSISTENT);
    assert_eq!(
        pair(periodic(MANY, 10, 6, "3_1", 1.0), n)[0].0,
        INCONSISTENT
    );
    // Twice the resolution at the smaller r₀ (fig8): radius and resolution are mixed.
    assert_eq!(pair(same, 2 * n)[0].0, UNCONSTRAINED);
}

#[test]
fn probability_against_ftle_is_a_rank_test_at_every_horizon() {
    let flows = ["L1", "L2", "L3", "L4", "L5", "L6", "L7", "L8"];
    let run = |ftle: &dyn Fn(usize) -> f64| {
        let pts: Vec<(&str, Physics, Value, Samples)> = flows
            .iter()
            .enumerate()
            .map(|(i, f)| {
                (
                    *f,
                    physics(4.0, 1e-3, 1e-2),
                    json!({"flow": f}),
                    periodic(MANY, 20, i + 1, "3_1", 1.0),
                )
            })
            .collect();
        let recs = records(&pts);
        let keys = vec!["flow".to_string()];
        let points = group_points(&recs, &keys);
        let results: Vec<FtleResult> = flows
            .iter()
            .enumerate()
            .map(|(i, f)| FtleResult {
                settings: crate::ftle::FtleSettings {
                    engine: "v".into(),
                    flow: f.to_string(),
                    spec: FlowSpec::from_label(f).unwrap(),
                    horizons: vec![10.0, 100.0],
                    tracers: 1,
                    seed: 0,
                },
                rows: [10.0, 100.0]
                    .iter()
                    .map(|&h| crate::ftle::HorizonRow {
                        horizon: h,
                        mean: ftle(i) / h.sqrt(),
                        std_error: 0.0,
                        chaotic_fraction: 1.0,
                        chaotic_mean: None,
                    })
                    .collect(),
            })
            .collect();
        probability_grows_with_ftle(&points, &keys, &results)[0]
            .verdict
            .clone()
    };
    assert_eq!(run(&|i| i as f64 + 1.0), SUPPORTED);
    assert_eq!(run(&|i| 10.0 - i as f64), INCONSISTENT);
    assert_eq!(
        run(&|i| [3.0, 7.0, 1.0, 8.0, 2.0, 6.0, 4.0, 5.0][i]),
        UNCONSTRAINED
    );
}
