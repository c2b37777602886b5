//! The paper's statements that are not fitted parameters (Favier Secs. III–V, App. A), each
//! against this run's data with a verdict: **consistent**, **inconsistent**, or **not
//! constrained at this scale** (the data could not tell either way). Only the statements that
//! the sweep bears on are listed.
//!
//! Uncertainties are the honest errors of the probability table (sample correlation included);
//! "significant" means more than two combined standard errors. An absence of knots gives the
//! 95 % bound 3/n (samples taken as independent, as the paper's binomial errors do).

use crate::format::sig;
use crate::report::analysis::{curve_label, curves_along, PointStats};
use engine::stats::{SampleKnot, TREFOIL_ROPELENGTH};
use serde::Serialize;
use std::collections::BTreeMap;

pub const CONSISTENT: &str = "consistent";
pub const INCONSISTENT: &str = "inconsistent";
pub const UNCONSTRAINED: &str = "not constrained at this scale";

/// One statement of the paper against ours.
#[derive(Clone, Debug, Serialize)]
pub struct ClaimRow {
    /// The statement, as the paper makes it.
    pub claim: String,
    pub source: String,
    /// What this run's data say, with numbers.
    pub ours: String,
    pub verdict: String,
}

fn row(claim: &str, source: &str, ours: String, verdict: &str) -> ClaimRow {
    ClaimRow {
        claim: claim.into(),
        source: source.into(),
        ours,
        verdict: verdict.into(),
    }
}

/// The 95 % upper bound of a point without knots.
fn bound(p: &PointStats) -> f64 {
    3.0 / p.estimate.samples.max(1) as f64
}

/// "P = p ± error", or the 95 % bound of a point without knots.
fn p_text(p: &PointStats) -> String {
    if p.estimate.p == 0.0 {
        format!("P < {} at 95 %", sig(bound(p)))
    } else {
        format!("P = {} ± {}", sig(p.estimate.p), sig(err(p)))
    }
}

fn err(p: &PointStats) -> f64 {
    p.estimate.honest_error()
}

/// `a` exceeds `b` by more than two combined standard errors.
fn significantly_above(a: &PointStats, b: &PointStats) -> bool {
    a.estimate.p - b.estimate.p > 2.0 * err(a).hypot(err(b))
}

/// Whether a point may support a statement: when half or more of its realizations failed, its
/// samples stop early, in the tangled states that caused the failures, and its P is biased.
pub fn supports_claims(p: &PointStats) -> bool {
    2 * p.failed < p.records.len()
}

/// Every statement the sweep bears on, from the points that [`supports_claims`] admits.
pub fn claims(all_points: &[PointStats], sweep_keys: &[String]) -> Vec<ClaimRow> {
    let admitted: Vec<PointStats> = all_points
        .iter()
        .filter(|p| supports_claims(p))
        .cloned()
        .collect();
    let points = &admitted[..];
    let swept = |k: &str| sweep_keys.iter().any(|s| s == k);
    let mut rows = Vec::new();
    if swept("rigidity") {
        rows.extend(first_knots_in_gamma(points, sweep_keys));
    }
    if swept("length") {
        rows.extend(no_knots_below_1_5(points, sweep_keys));
    }
    if points.iter().any(|p| p.estimate.knotted > 0) {
        rows.push(trefoil_most_probable(points));
        rows.push(tight_knot_bound(points));
    }
    if swept("flow") {
        rows.extend(l7_most_knot_prone(points, sweep_keys));
    }
    if swept("radius") {
        rows.extend(radius_trend(points, sweep_keys));
    }
    rows
}

fn first_knots_in_gamma(points: &[PointStats], keys: &[String]) -> Vec<ClaimRow> {
    const CLAIM: &str = "The first knots appear at Γ ≈ 10⁻² (≈ taken as within half a decade, 3.2×10⁻³ to 3.2×10⁻²)";
    const SOURCE: &str = "Sec. III B, for L7, L11 and 111";
    let half_decade = 10f64.sqrt();
    curves_along(points, keys, "rigidity")
        .into_iter()
        .filter(|(_, m)| m.len() >= 2)
        .map(|(curve, members)| {
            let gamma = |i: usize| points[i].coordinate("rigidity").unwrap_or(f64::NAN);
            let knotted: Vec<usize> = members
                .iter()
                .copied()
                .filter(|&i| points[i].estimate.knotted > 0)
                .collect();
            let Some(&top) = knotted
                .iter()
                .max_by(|&&a, &&b| gamma(a).total_cmp(&gamma(b)))
            else {
                return row(
                    CLAIM,
                    SOURCE,
                    format!("{curve}: no knotted sample at any Γ"),
                    UNCONSTRAINED,
                );
            };
            let x = gamma(top);
            let above: Vec<String> = members
                .iter()
                .filter(|&&i| gamma(i) > x)
                .map(|&i| format!("P < {} at Γ = {}", sig(bound(&points[i])), sig(gamma(i))))
                .collect();
            let mut ours = format!("{curve}: knots up to Γ = {}", sig(x));
            if !above.is_empty() {
                ours.push_str(&format!(", none above ({})", above.join(", ")));
            }
            let verdict = if x > 1e-2 * half_decade {
                INCONSISTENT
            } else if x >= 1e-2 / half_decade {
                CONSISTENT
            } else {
                // The paper's onset is where its 5×10⁶ conformations first caught a knot (P of
                // order 10⁻⁶): far below what 3/n bounds here.
                ours.push_str(&format!(
                    "; the sweep {} and its bounds are far above the paper's detection limit \
                     (about 1/(5×10⁶))",
                    if members.iter().any(|&i| gamma(i) >= 1e-2 / half_decade) {
                        "samples Γ ≥ 3.2×10⁻³ too thinly to see knots there"
                    } else {
                        "stops below 3.2×10⁻³"
                    }
                ));
                UNCONSTRAINED
            };
            row(CLAIM, SOURCE, ours, verdict)
        })
        .collect()
}

fn no_knots_below_1_5(points: &[PointStats], keys: &[String]) -> Vec<ClaimRow> {
    const CLAIM: &str =
        "No knot for λ < 1.5, after 5×10⁶ independent conformations (P below about 6×10⁻⁷ at 95 %)";
    const SOURCE: &str = "Sec. III C";
    curves_along(points, keys, "length")
        .into_iter()
        .map(|(curve, members)| {
            let length = |i: usize| points[i].coordinate("length").unwrap_or(f64::NAN);
            // λ ≈ 1.5 included: the paper's own grid puts its first point with knots above it.
            let short: Vec<usize> = members
                .iter()
                .copied()
                .filter(|&i| length(i) <= 1.5 + 1e-9)
                .collect();
            if short.is_empty() {
                let least = members
                    .iter()
                    .map(|&i| length(i))
                    .fold(f64::INFINITY, f64::min);
                return row(
                    CLAIM,
                    SOURCE,
                    format!("{curve}: the sweep starts at λ = {}", sig(least)),
                    UNCONSTRAINED,
                );
            }
            let knotted: Vec<String> = short
                .iter()
                .filter(|&&i| points[i].estimate.knotted > 0)
                .map(|&i| {
                    format!(
                        "P = {} at λ = {}",
                        sig(points[i].estimate.p),
                        sig(length(i))
                    )
                })
                .collect();
            if knotted.is_empty() {
                let bounds: Vec<String> = short
                    .iter()
                    .map(|&i| format!("P < {} at λ = {}", sig(bound(&points[i])), sig(length(i))))
                    .collect();
                row(
                    CLAIM,
                    SOURCE,
                    format!(
                        "{curve}: no knot ({}; a weaker bound than the paper's)",
                        bounds.join(", ")
                    ),
                    CONSISTENT,
                )
            } else {
                row(
                    CLAIM,
                    SOURCE,
                    format!("{curve}: knots at λ ≤ 1.5 ({})", knotted.join(", ")),
                    INCONSISTENT,
                )
            }
        })
        .collect()
}

/// The knot type (chirality dropped) at the first sample of each knotting event.
fn events_by_type(points: &[PointStats]) -> BTreeMap<String, usize> {
    let mut out = BTreeMap::new();
    for p in points {
        for s in p.series() {
            for i in 0..s.len() {
                if s.is_knotted(i) && (i == 0 || !s.is_knotted(i - 1)) {
                    let name = match &s.kinds[s.knot[i] as usize] {
                        SampleKnot::Knot(k) => k.unsigned().to_string(),
                        SampleKnot::AnalysisFailed => "?".into(),
                    };
                    *out.entry(name).or_default() += 1;
                }
            }
        }
    }
    out
}

fn trefoil_most_probable(points: &[PointStats]) -> ClaimRow {
    const CLAIM: &str = "The trefoil 3_1 is the most probable knot in every case";
    const SOURCE: &str = "Sec. IV";
    let events = events_by_type(points);
    let total: usize = events.values().sum();
    let trefoils = events.get("3_1").copied().unwrap_or(0);
    let (other, other_n) = events
        .iter()
        .filter(|(k, _)| k.as_str() != "3_1")
        .max_by_key(|(_, &n)| n)
        .map_or(("none".to_string(), 0), |(k, &n)| (k.clone(), n));
    // Per point, by knotted samples.
    let with_knots: Vec<&PointStats> = points.iter().filter(|p| p.types.knotted > 0).collect();
    let modal = with_knots
        .iter()
        .filter(|p| {
            let t = p.types.primes.get("3_1").copied().unwrap_or(0);
            p.types.primes.values().all(|&n| n <= t) && p.types.composite <= t
        })
        .count();
    let ours = format!(
        "{trefoils} of {total} knotting events began as 3_1 (the next type, {other}: {other_n}); \
         3_1 holds the most knotted samples at {modal} of {} point(s) with knots",
        with_knots.len()
    );
    // Events, not samples, are the independent draws of a type.
    let verdict = if total < 5 {
        UNCONSTRAINED
    } else if trefoils >= other_n {
        CONSISTENT
    } else if (other_n - trefoils) as f64 > 2.0 * ((other_n + trefoils) as f64).sqrt() {
        INCONSISTENT
    } else {
        UNCONSTRAINED
    };
    row(
        CLAIM,
        SOURCE,
        if total < 5 {
            format!("{ours}; fewer than 5 events")
        } else {
            ours
        },
        verdict,
    )
}

fn tight_knot_bound(points: &[PointStats]) -> ClaimRow {
    const CLAIM: &str =
        "Knots stay far from tight: none is as short as the ideal trefoil's ropelength";
    const SOURCE: &str = "Sec. V and Fig. 6a (which write 16.372 r₀; the ideal ropelength is 16.372 tube diameters, 2r₀ here)";
    let smallest = points
        .iter()
        .filter_map(|p| {
            let r = p.scene.as_ref()?.physics.radius;
            let s = p.sizes.iter().copied().fold(f64::INFINITY, f64::min);
            s.is_finite()
                .then(|| (s, TREFOIL_ROPELENGTH * 2.0 * r, p.label.clone()))
        })
        .min_by(|a, b| (a.0 / a.1).total_cmp(&(b.0 / b.1)));
    match smallest {
        None => row(
            CLAIM,
            SOURCE,
            "no knotted portion was located".into(),
            UNCONSTRAINED,
        ),
        Some((s, b, label)) => row(
            CLAIM,
            SOURCE,
            format!(
                "smallest knot {} ({label}) = {} × the bound 16.372 × 2r₀ = {}",
                sig(s),
                sig(s / b),
                sig(b)
            ),
            if s > b { CONSISTENT } else { INCONSISTENT },
        ),
    }
}

/// Points grouped by their coordinates other than `except` (the label lists the others).
fn groups_except(
    points: &[PointStats],
    keys: &[String],
    except: &[&str],
) -> Vec<(String, Vec<usize>)> {
    let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
    for (i, p) in points.iter().enumerate() {
        let label = curve_label(p, keys, except[0])
            .split(", ")
            .filter(|part| !except.iter().any(|k| part.starts_with(&format!("{k} = "))))
            .collect::<Vec<_>>()
            .join(", ");
        match groups.iter_mut().find(|(l, _)| *l == label) {
            Some((_, v)) => v.push(i),
            None => groups.push((label, vec![i])),
        }
    }
    groups
}

fn l7_most_knot_prone(points: &[PointStats], keys: &[String]) -> Vec<ClaimRow> {
    const CLAIM: &str = "L7 is the most knot-prone of the 14 flows";
    const SOURCE: &str = "Sec. III D and Fig. 4";
    let groups: Vec<(String, Vec<&PointStats>)> = groups_except(points, keys, &["flow"])
        .into_iter()
        .map(|(l, m)| (l, m.into_iter().map(|i| &points[i]).collect()))
        .collect();
    groups
        .into_iter()
        .filter(|(_, g)| g.len() >= 3)
        .filter_map(|(label, g)| {
            let l7 = *g.iter().find(|p| p.flow == "L7")?;
            let top = *g
                .iter()
                .max_by(|a, b| a.estimate.p.total_cmp(&b.estimate.p))?;
            let at = if label.is_empty() {
                String::new()
            } else {
                format!(" ({label})")
            };
            if top.estimate.p == 0.0 {
                // A ranking of zeros says nothing: give the bounds instead.
                let bound = g.iter().map(|p| bound(p)).fold(0.0, f64::max);
                let ours = format!(
                    "no knotted sample in any of the {} flows{at}: P < {} at 95 % in each",
                    g.len(),
                    sig(bound)
                );
                return Some(row(CLAIM, SOURCE, ours, UNCONSTRAINED));
            }
            let rank = 1 + g.iter().filter(|p| p.estimate.p > l7.estimate.p).count();
            let ours = format!(
                "L7 ranks {rank} of {}{at}: {}; the highest, {}, {}",
                g.len(),
                p_text(l7),
                top.flow,
                p_text(top)
            );
            let verdict = if top.flow == "L7" || top.estimate.p == l7.estimate.p {
                CONSISTENT
            } else if significantly_above(top, l7) {
                INCONSISTENT
            } else {
                UNCONSTRAINED
            };
            Some(row(CLAIM, SOURCE, ours, verdict))
        })
        .collect()
}

fn radius_trend(points: &[PointStats], keys: &[String]) -> Vec<ClaimRow> {
    const SOURCE: &str = "App. A and Fig. 8";
    let mut rows = Vec::new();
    // The grid-spacing rule makes N per length vary with r₀: one curve all the same.
    for (curve, mut members) in groups_except(points, keys, &["radius", "points_per_length"]) {
        members.retain(|&i| points[i].coordinate("radius").is_some());
        members.sort_by(|&a, &b| {
            let r = |i: usize| points[i].coordinate("radius").unwrap_or(0.0);
            r(a).total_cmp(&r(b))
        });
        if members.len() < 2 {
            continue;
        }
        let curve = if curve.is_empty() {
            "all points".to_string()
        } else {
            curve
        };
        // Sorted by r0.
        let (small, large) = (&points[members[0]], &points[members[members.len() - 1]]);
        let r = |p: &PointStats| sig(p.coordinate("radius").unwrap_or(f64::NAN));
        let show = |p: &PointStats| {
            format!(
                "P = {} ± {} at r₀ = {}",
                sig(p.estimate.p),
                sig(err(p)),
                r(p)
            )
        };
        let verdict = if significantly_above(small, large) {
            CONSISTENT
        } else if significantly_above(large, small) {
            INCONSISTENT
        } else {
            UNCONSTRAINED
        };
        rows.push(row(
            "P falls rapidly as r₀ grows",
            SOURCE,
            format!("{curve}: {}, {}", show(small), show(large)),
            verdict,
        ));
        // The limit: r₀ = 10⁻² against the smallest r₀ below it.
        let main = members.iter().map(|&i| &points[i]).find(|p| {
            p.coordinate("radius")
                .is_some_and(|x| (x - 1e-2).abs() < 1e-9)
        });
        if let Some(main) = main.filter(|m| small.coordinate("radius") < m.coordinate("radius")) {
            let combined = err(small).hypot(err(main));
            let diff = (small.estimate.p - main.estimate.p).abs();
            let verdict = if diff > 2.0 * combined {
                INCONSISTENT
            } else if combined < 0.5 * main.estimate.p {
                CONSISTENT
            } else {
                UNCONSTRAINED
            };
            rows.push(row(
                "P reaches its small-r₀ limit by r₀ = 10⁻² (the value used throughout)",
                SOURCE,
                format!(
                    "{curve}: {}, {} (difference {} ± {})",
                    show(small),
                    show(main),
                    sig(small.estimate.p - main.estimate.p),
                    sig(combined)
                ),
                verdict,
            ));
        }
    }
    rows
}
