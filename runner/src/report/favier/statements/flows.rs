//! Statements across flows: the L7 ranking and P against the FTLE.

use super::*;
use engine::stats::RankCorrelation;

/// Points grouped by their coordinates other than `except` (the label lists the others).
pub(super) fn groups_except(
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

fn at_label(label: &str) -> String {
    if label.is_empty() {
        String::new()
    } else {
        format!(" ({label})")
    }
}

/// A ranking needs significance both ways: supported where L7 exceeds every other flow at
/// 95 %, inconsistent where another flow exceeds L7 at 95 %, else not constrained.
pub(super) fn l7_most_knot_prone(points: &[PointStats], keys: &[String]) -> Vec<ClaimRow> {
    const CLAIM: &str = "L7 is the most knot-prone of the 14 flows";
    const SOURCE: &str = "Sec. III D and Fig. 4";
    groups_except(points, keys, &["flow"])
        .into_iter()
        .filter(|(_, g)| g.len() >= 3)
        .filter_map(|(label, g)| {
            let g: Vec<&PointStats> = g.into_iter().map(|i| &points[i]).collect();
            let l7 = *g.iter().find(|p| p.flow == "L7")?;
            let top = *g
                .iter()
                .filter(|p| p.flow != "L7")
                .max_by(|a, b| est(a).p.total_cmp(&est(b).p))?;
            let at = at_label(&label);
            let rank = 1 + g.iter().filter(|p| est(p).p > est(l7).p).count();
            let beaten_by: Vec<&str> = g
                .iter()
                .filter(|p| p.flow != "L7" && significantly_above(p, l7))
                .map(|p| p.flow.as_str())
                .collect();
            let not_below: Vec<&str> = g
                .iter()
                .filter(|p| p.flow != "L7" && !significantly_above(l7, p))
                .map(|p| p.flow.as_str())
                .collect();
            let mut ours = format!(
                "L7 ranks {rank} of {}{at}: {}; the highest other, {}, {}",
                g.len(),
                p_text(l7),
                top.flow,
                p_text(top)
            );
            let verdict = if !beaten_by.is_empty() {
                ours.push_str(&format!("; above L7 at 95 %: {}", beaten_by.join(", ")));
                INCONSISTENT
            } else if not_below.is_empty() {
                ours.push_str("; L7 above every other at 95 %");
                SUPPORTED
            } else {
                ours.push_str(&format!("; not below L7 at 95 %: {}", not_below.join(", ")));
                UNCONSTRAINED
            };
            Some(row(CLAIM, SOURCE, ours, verdict))
        })
        .collect()
}

/// Spearman's ρ between the flows' FTLE and P, with a permutation p-value, at every horizon
/// the FTLE was computed for (the FTLE is not converged in its horizon, so the verdict must
/// hold over the whole range): supported where ρ > 0 at 5 % (one-sided) at every horizon,
/// inconsistent where ρ < 0 at 5 % at every horizon, else not constrained.
pub(super) fn probability_grows_with_ftle(
    points: &[PointStats],
    keys: &[String],
    ftle: &[FtleResult],
) -> Vec<ClaimRow> {
    const CLAIM: &str = "P increases with the flow's finite-time Lyapunov exponent";
    const SOURCE: &str = "Sec. III D and Fig. 4";
    const PERMUTATIONS: usize = 20_000;
    if ftle.is_empty() {
        return Vec::new();
    }
    let mut horizons: Vec<f64> = ftle
        .iter()
        .flat_map(|r| r.rows.iter().map(|row| row.horizon))
        .collect();
    horizons.sort_by(f64::total_cmp);
    horizons.dedup();
    groups_except(points, keys, &["flow"])
        .into_iter()
        .enumerate()
        .filter_map(|(gi, (label, members))| {
            let tests = rank_tests(points, &members, ftle, &horizons, PERMUTATIONS, gi);
            if tests.is_empty() {
                return None;
            }
            let shown = tests
                .iter()
                .map(|(h, n, r)| {
                    format!(
                        "T = {}: ρ = {:.2} over {n} flows (p = {} for an increase)",
                        sig(*h),
                        r.rho,
                        sig(r.p_increasing)
                    )
                })
                .collect::<Vec<_>>()
                .join("; ");
            let range = l7_range(ftle, &horizons);
            let verdict = if tests.iter().all(|(_, _, r)| r.p_increasing < 0.05) {
                SUPPORTED
            } else if tests.iter().all(|(_, _, r)| r.p_decreasing < 0.05) {
                INCONSISTENT
            } else {
                UNCONSTRAINED
            };
            Some(row(
                CLAIM,
                SOURCE,
                format!(
                    "Spearman's ρ of P against the FTLE{}, permutation p-values ({PERMUTATIONS} permutations): {shown}{range}",
                    at_label(&label)
                ),
                verdict,
            ))
        })
        .collect()
}

/// A flow's mean FTLE at horizon `horizon`, if computed.
fn ftle_at(ftle: &[FtleResult], flow: &str, horizon: f64) -> Option<f64> {
    ftle.iter()
        .find(|r| r.settings.flow == flow)?
        .rows
        .iter()
        .find(|row| row.horizon == horizon)
        .map(|row| row.mean)
}

/// Spearman's ρ between FTLE and P over the flows of group `gi` (`members`), at each horizon
/// where at least four of them have an FTLE: (horizon, flows, ρ).
fn rank_tests(
    points: &[PointStats],
    members: &[usize],
    ftle: &[FtleResult],
    horizons: &[f64],
    permutations: usize,
    gi: usize,
) -> Vec<(f64, usize, RankCorrelation)> {
    let mut tests = Vec::new();
    for (hi, &h) in horizons.iter().enumerate() {
        let pairs: Vec<(f64, f64)> = members
            .iter()
            .filter_map(|&i| Some((ftle_at(ftle, &points[i].flow, h)?, est(&points[i]).p)))
            .collect();
        if pairs.len() < 4 {
            continue;
        }
        let (x, y): (Vec<f64>, Vec<f64>) = pairs.into_iter().unzip();
        let seed = 0xf71e + (gi * 64 + hi) as u64;
        if let Some(r) = spearman(&x, &y, permutations, seed) {
            tests.push((h, x.len(), r));
        }
    }
    tests
}

/// How L7's FTLE moves over the horizons, the reason the test is made at every one.
fn l7_range(ftle: &[FtleResult], horizons: &[f64]) -> String {
    let l7: Vec<f64> = horizons
        .iter()
        .filter_map(|&h| ftle_at(ftle, "L7", h))
        .collect();
    if l7.len() >= 2 {
        format!(
            "; the FTLE is not converged in its horizon (L7: {} at T = {} to {} at T = {}), so the test is made at every T",
            sig(l7[0]),
            sig(horizons[0]),
            sig(l7[l7.len() - 1]),
            sig(horizons[horizons.len() - 1])
        )
    } else {
        String::new()
    }
}
