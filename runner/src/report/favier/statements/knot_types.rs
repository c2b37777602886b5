//! Knot-type statements, counted by knotting episodes (appearances of a type) per
//! realization, with the paper's Alexander-only names.

use super::*;

/// The paper's name (the Alexander polynomial's first match, as KymoKnot's) of a sample's knot.
fn paper_name(kind: &SampleKnot, cache: &mut BTreeMap<String, String>) -> String {
    match kind {
        SampleKnot::Knot(k) => {
            let ours = k.unsigned().to_string();
            cache
                .entry(ours.clone())
                .or_insert_with(|| alexander_only(k).unwrap_or(ours))
                .clone()
        }
        SampleKnot::AnalysisFailed => "?".into(),
    }
}

/// Appearances (runs of consecutive samples of one type: the knotting episodes of that type)
/// per type, in each realization of each point, by the paper's names.
fn appearances_of(
    series: &KnotSeries,
    cache: &mut BTreeMap<String, String>,
) -> BTreeMap<String, usize> {
    let mut out = BTreeMap::new();
    for i in 0..series.len() {
        if series.is_knotted(i) && (i == 0 || series.knot[i - 1] != series.knot[i]) {
            *out.entry(paper_name(series.knot_at(i), cache)).or_default() += 1;
        }
    }
    out
}

pub(super) fn appearances_by_realization(points: &[PointStats]) -> Vec<BTreeMap<String, usize>> {
    let mut cache = BTreeMap::new();
    points
        .iter()
        .flat_map(|p| p.series())
        .map(|s| appearances_of(s, &mut cache))
        .collect()
}

/// Per realization, (count of `a`, count of `b`).
fn pair(realizations: &[BTreeMap<String, usize>], a: &str, b: &str) -> Vec<(usize, usize)> {
    let get = |m: &BTreeMap<String, usize>, k: &str| m.get(k).copied().unwrap_or(0);
    realizations
        .iter()
        .map(|m| (get(m, a), get(m, b)))
        .collect()
}

fn count_text(d: &CountDifference, a: &str, b: &str) -> String {
    format!(
        "{a}: {} against {b}: {} episodes (difference {} ± {})",
        d.a,
        d.b,
        d.a as i64 - d.b as i64,
        sig(d.std_error)
    )
}

/// "a ≫ b": supported where a leads significantly, inconsistent where b does.
fn leads(d: &CountDifference) -> &'static str {
    if d.a_leads() {
        SUPPORTED
    } else if d.b_leads() {
        INCONSISTENT
    } else {
        UNCONSTRAINED
    }
}

pub(super) fn six_one_over_six_two(realizations: &[BTreeMap<String, usize>]) -> Option<ClaimRow> {
    let d = CountDifference::of(&pair(realizations, "6_1", "6_2"));
    (d.a + d.b > 0).then(|| {
        row(
            "6_1 is far more probable than 6_2",
            "Sec. IV and Fig. 3c (counted here by knotting episodes, Alexander-only names)",
            count_text(&d, "6_1", "6_2"),
            leads(&d),
        )
    })
}

/// 8_20 (by the Alexander polynomial: granny and square knots included, as the paper's first
/// match names them) against every other 8-crossing type.
pub(super) fn eight_twenty_leads(realizations: &[BTreeMap<String, usize>]) -> Option<ClaimRow> {
    let mut others: Vec<String> = realizations
        .iter()
        .flat_map(|m| m.keys())
        .filter(|k| k.starts_with("8_") && k.as_str() != "8_20")
        .cloned()
        .collect();
    others.sort();
    others.dedup();
    let total_20: usize = realizations.iter().filter_map(|m| m.get("8_20")).sum();
    if others.is_empty() && total_20 == 0 {
        return None;
    }
    let tests: Vec<(String, CountDifference)> = others
        .iter()
        .map(|o| {
            (
                o.clone(),
                CountDifference::of(&pair(realizations, "8_20", o)),
            )
        })
        .collect();
    let verdict = if tests.iter().any(|(_, d)| d.b_leads()) {
        INCONSISTENT
    } else if !tests.is_empty() && tests.iter().all(|(_, d)| d.a_leads()) {
        SUPPORTED
    } else {
        UNCONSTRAINED
    };
    let mut strongest: Vec<&(String, CountDifference)> = tests.iter().collect();
    strongest.sort_by_key(|(_, d)| std::cmp::Reverse(d.b));
    let shown = if strongest.is_empty() {
        format!("8_20: {total_20} episodes; no other 8-crossing type")
    } else {
        strongest
            .iter()
            .take(3)
            .map(|(o, d)| count_text(d, "8_20", o))
            .collect::<Vec<_>>()
            .join("; ")
    };
    Some(row(
        "8_20 is the most probable knot with 8 crossings",
        "Sec. IV and Fig. 3c (by knotting episodes, Alexander-only names: granny and square knots count as 8_20)",
        shown,
        verdict,
    ))
}

/// Per point with at least [`MIN_EPISODES`] episodes: 3_1 against the type with the most
/// episodes. Inconsistent where another type leads significantly anywhere; consistent where
/// 3_1 leads significantly at every such point.
pub(super) fn trefoil_most_probable(points: &[PointStats]) -> ClaimRow {
    const CLAIM: &str = "The trefoil 3_1 is the most probable knot in every case";
    const SOURCE: &str = "Sec. IV (by knotting episodes of each type, per point)";
    const MIN_EPISODES: usize = 5;
    let mut cache = BTreeMap::new();
    let (mut leading, mut behind, mut undecided) = (Vec::new(), Vec::new(), Vec::new());
    for p in points {
        let per: Vec<BTreeMap<String, usize>> = p
            .series()
            .iter()
            .map(|s| appearances_of(s, &mut cache))
            .collect();
        let mut totals: BTreeMap<&str, usize> = BTreeMap::new();
        for m in &per {
            for (k, v) in m {
                *totals.entry(k.as_str()).or_default() += v;
            }
        }
        if totals.values().sum::<usize>() < MIN_EPISODES {
            continue;
        }
        let Some((other, _)) = totals
            .iter()
            .filter(|(k, _)| **k != "3_1")
            .max_by_key(|(_, &n)| n)
        else {
            leading.push(format!("{} (3_1 only)", p.label));
            continue;
        };
        let d = CountDifference::of(&pair(&per, "3_1", other));
        let text = format!("{}: {}", p.label, count_text(&d, "3_1", other));
        if d.a_leads() {
            leading.push(p.label.clone());
        } else if d.b_leads() {
            behind.push(text);
        } else {
            undecided.push(text);
        }
    }
    let tested = leading.len() + behind.len() + undecided.len();
    let mut ours = format!(
        "{tested} point(s) with ≥ {MIN_EPISODES} episodes; 3_1 leads significantly at {}",
        leading.len()
    );
    if !behind.is_empty() {
        ours.push_str(&format!(
            "; another type leads significantly at {}",
            behind.join("; ")
        ));
    }
    if !undecided.is_empty() {
        ours.push_str(&format!(
            "; no significant lead at {}",
            undecided.join("; ")
        ));
    }
    let verdict = if !behind.is_empty() {
        INCONSISTENT
    } else if tested > 0 && undecided.is_empty() {
        CONSISTENT
    } else {
        UNCONSTRAINED
    };
    row(CLAIM, SOURCE, ours, verdict)
}
