//! Knot sizes: the ideal trefoil's bound and the peak of the size PDF.

use super::*;

pub(super) fn tight_knot_bound(points: &[PointStats]) -> ClaimRow {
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

/// The mode of knot size / fiber length per point (bins of 0.05, 95 % bootstrap over
/// realizations) against "near half" taken as 0.35 to 0.65: consistent where the interval lies
/// inside, inconsistent where it lies outside, else not constrained.
pub(super) fn size_peak_near_half(points: &[PointStats]) -> Option<ClaimRow> {
    const NEAR_HALF: (f64, f64) = (0.35, 0.65);
    const MIN_SIZES: usize = 20;
    let mut parts = Vec::new();
    let (mut inside, mut outside, mut open) = (0, 0, 0);
    for (k, p) in points.iter().enumerate() {
        let Some(length) = p.scene.as_ref().map(|s| s.physics.length) else {
            continue;
        };
        let groups: Vec<Vec<f64>> = p
            .series()
            .iter()
            .map(|s| {
                engine::stats::knot_sizes(&[*s])
                    .into_iter()
                    .map(|l| l / length)
                    .collect()
            })
            .collect();
        if groups.iter().map(Vec::len).sum::<usize>() < MIN_SIZES {
            continue;
        }
        let Some(m) = mode_over_groups(&groups, 0.05, 400, 0x51_2e + k as u64) else {
            continue;
        };
        if m.low >= NEAR_HALF.0 && m.high <= NEAR_HALF.1 {
            inside += 1;
        } else if m.high < NEAR_HALF.0 || m.low > NEAR_HALF.1 {
            outside += 1;
        } else {
            open += 1;
        }
        parts.push(format!(
            "{}: {} [{}, {}]",
            p.label,
            sig(m.mode),
            sig(m.low),
            sig(m.high)
        ));
    }
    if parts.is_empty() {
        return None;
    }
    let verdict = if outside > 0 {
        INCONSISTENT
    } else if open == 0 && inside > 0 {
        CONSISTENT
    } else {
        UNCONSTRAINED
    };
    Some(row(
        "The knot-size PDF peaks near half the fiber length",
        "Sec. V and Fig. 6a (near half taken as 0.35–0.65 of the length)",
        format!(
            "mode of size / length with its 95 % interval (bootstrap over realizations): {}",
            parts.join("; ")
        ),
        verdict,
    ))
}
