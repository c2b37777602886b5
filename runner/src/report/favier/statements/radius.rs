//! The fiber radius (App. A): the trend of P with r₀ and its small-r₀ limit.

use super::*;

/// Grid points per unit length of a point (its resolution).
fn resolution(p: &PointStats) -> Option<f64> {
    let s = p.scene.as_ref()?;
    Some(s.numerics.points as f64 / s.physics.length)
}

/// The asymptote's margin: P(r₀) within ±30 % of P(10⁻²) counts as reached.
const ASYMPTOTE_MARGIN: f64 = 0.3;

/// Where the paper makes the radius statements.
const SOURCE: &str = "App. A and Fig. 8";

pub(super) fn radius_trend(points: &[PointStats], keys: &[String]) -> Vec<ClaimRow> {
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
        rows.push(falls_with_radius(points, &members, &curve));
        rows.extend(limit_by_one_hundredth(points, &members, &curve));
    }
    rows
}

/// A point's P with its r₀, as the radius statements print it.
fn show(p: &PointStats) -> String {
    let r = sig(p.coordinate("radius").unwrap_or(f64::NAN));
    format!("{} at r₀ = {r}", p_text(p))
}

/// "P falls rapidly as r₀ grows": the smallest r₀ against the largest, significant either way.
fn falls_with_radius(points: &[PointStats], members: &[usize], curve: &str) -> ClaimRow {
    // Sorted by r0.
    let (small, large) = (&points[members[0]], &points[members[members.len() - 1]]);
    let verdict = if significantly_above(small, large) {
        CONSISTENT
    } else if significantly_above(large, small) {
        INCONSISTENT
    } else {
        UNCONSTRAINED
    };
    row(
        "P falls rapidly as r₀ grows",
        SOURCE,
        format!("{curve}: {}, {}", show(small), show(large)),
        verdict,
    )
}

/// "P reaches its small-r₀ limit by r₀ = 10⁻²": an equivalence test against each smaller r₀ at
/// the same resolution; `None` where the sweep holds no r₀ = 10⁻² or nothing below it.
fn limit_by_one_hundredth(
    points: &[PointStats],
    members: &[usize],
    curve: &str,
) -> Option<ClaimRow> {
    // The limit: r₀ = 10⁻² against the smaller r₀, at the same resolution only.
    let main = members.iter().map(|&i| &points[i]).find(|p| {
        p.coordinate("radius")
            .is_some_and(|x| (x - 1e-2).abs() < 1e-9)
    });
    let main = main?;
    let smaller: Vec<&PointStats> = members
        .iter()
        .map(|&i| &points[i])
        .filter(|p| p.coordinate("radius") < main.coordinate("radius"))
        .collect();
    if smaller.is_empty() {
        return None;
    }
    let claim = "P reaches its small-r₀ limit by r₀ = 10⁻² (the value used throughout)";
    let source = "App. A and Fig. 8 (equivalence within ±30 % of P(10⁻²), two one-sided tests at 5 %, at fixed resolution)";
    let same: Vec<&&PointStats> = smaller
        .iter()
        .filter(|p| resolution(p) == resolution(main))
        .collect();
    if same.is_empty() {
        let mixed = smaller
            .iter()
            .map(|p| {
                format!(
                    "{} with {} points per unit length against {}",
                    show(p),
                    resolution(p).map_or("?".into(), sig),
                    resolution(main).map_or("?".into(), sig)
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        return Some(row(
            claim,
            source,
            format!(
                "{curve}: {}; {mixed}: r₀ and resolution change together, so no point tests the limit at fixed resolution",
                show(main)
            ),
            UNCONSTRAINED,
        ));
    }
    let outcomes: Vec<hypothesis::Outcome> = same
        .iter()
        .map(|p| hypothesis::equivalence(est(main), est(p), ASYMPTOTE_MARGIN * est(main).p))
        .collect();
    use hypothesis::Outcome::*;
    let verdict = if outcomes.contains(&Contradicted) {
        INCONSISTENT
    } else if outcomes.iter().all(|o| *o == Supported) {
        CONSISTENT
    } else {
        UNCONSTRAINED
    };
    Some(row(
        claim,
        source,
        format!(
            "{curve}: {}; {}",
            show(main),
            same.iter().map(|p| show(p)).collect::<Vec<_>>().join(", ")
        ),
        verdict,
    ))
}
