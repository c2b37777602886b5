//! Lifetimes, sizes, the kymograph and conformations (Favier Figs. 1, 5b, 6).

use super::{FigureInput, FigureWriter};
use crate::plots::{self, ConformationPanel, KnottedSpan, Line, Scale};
use crate::record::RealizationRecord;
use crate::report::analysis;
use crate::report::render::{opt, sig};
use crate::report::ReportError;
use engine::stats::{log_binned_pdf, TREFOIL_ROPELENGTH};

pub(super) fn draw(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    let FigureInput { input, points, .. } = *f;
    // Lifetime and size PDFs: the points with the most events (at most 6 curves).
    let mut ranked: Vec<usize> = (0..points.len()).collect();
    ranked.sort_by_key(|&i| std::cmp::Reverse(points[i].lifetimes.complete.len()));
    let lifetime_lines: Vec<Line> = ranked
        .iter()
        .take(6)
        .filter_map(|&i| {
            let pdf = log_binned_pdf(&points[i].lifetimes.complete, 5)?;
            let pts = pdf
                .centres(true)
                .into_iter()
                .zip(pdf.density)
                .filter(|(_, d)| *d > 0.0)
                .collect();
            Some(Line {
                label: points[i].label.clone(),
                points: pts,
            })
        })
        .collect();
    let censored: usize = points.iter().map(|p| p.lifetimes.censored.len()).sum();
    let drawn = if lifetime_lines.is_empty() {
        Err("no knot both appeared and disappeared within a realization".to_string())
    } else {
        plots::line_plot(
            &w.path("knot_lifetimes"),
            "Knot lifetime PDF",
            "lifetime (turnover times)",
            "PDF",
            (Scale::Log, Scale::Log),
            &lifetime_lines,
            None,
        )?;
        Ok(())
    };
    w.add("knot_lifetimes", "PDF of knot lifetimes", format!("Favier Fig. 6b: log-binned PDF of the time from a knot's appearance to its disappearance. {censored} knot(s) present at the start or end of a realization are censored (their lifetime is unknown) and left out."), drawn)?;

    ranked.sort_by_key(|&i| std::cmp::Reverse(points[i].sizes.len()));
    let size_lines: Vec<Line> = ranked
        .iter()
        .take(6)
        .filter_map(|&i| {
            let pdf = engine::stats::lifetimes::linear_pdf(&points[i].sizes, 20)?;
            let pts = pdf.centres(false).into_iter().zip(pdf.density).collect();
            Some(Line {
                label: points[i].label.clone(),
                points: pts,
            })
        })
        .collect();
    let radius = points
        .iter()
        .find_map(|p| p.scene.as_ref().map(|s| s.physics.radius));
    let bound = radius.map(|r| TREFOIL_ROPELENGTH * r);
    let drawn = if size_lines.is_empty() {
        Err("no knotted portion was located".to_string())
    } else {
        plots::line_plot(
            &w.path("knot_sizes"),
            "Knot size PDF",
            "knot size (arc length)",
            "PDF",
            (Scale::Linear, Scale::Linear),
            &size_lines,
            bound.map(|b| (b, "trefoil bound 16.372 r0")),
        )?;
        Ok(())
    };
    w.add("knot_sizes", "PDF of knot sizes", format!("Favier Fig. 7a: arc length of the knotted portion; dashed line: the minimal trefoil length 16.372 r0 = {} quoted by Favier.", opt(bound)), drawn)?;

    let point_label = |r: &RealizationRecord| {
        points
            .iter()
            .find(|p| p.records.iter().any(|x| x.key == r.key))
            .map_or_else(String::new, |p| p.label.clone())
    };
    // Kymograph of the realization with the most knotted samples (Fig. 1b).
    let best = input.records.iter().max_by_key(|r| {
        (0..r.series.len())
            .filter(|&i| r.series.is_knotted(i))
            .count()
    });
    let drawn = match best {
        Some(r)
            if (0..r.series.len()).any(|i| r.series.is_knotted(i) && r.series.start[i] >= 0) =>
        {
            let scene = analysis::scene_of(r);
            let (length, arclength) = match &scene {
                Some(s) => (
                    s.physics.length,
                    engine::fiber::grid_points(
                        s.physics.length,
                        s.numerics.points,
                        s.numerics.grid_clustering,
                    ),
                ),
                None => {
                    let n = r.series.end.iter().copied().max().unwrap_or(1).max(1) as usize + 1;
                    (1.0, (0..n).map(|i| i as f64 / (n - 1) as f64).collect())
                }
            };
            let s_of = |i: i64| arclength.get(i.max(0) as usize).copied().unwrap_or(length);
            let dt = engine::stats::lifetimes::sample_interval(&r.series);
            let spans = kymograph_spans(&r.series, dt, &s_of);
            let t0 = r.series.time.first().copied().unwrap_or(0.0);
            let t1 = r.series.time.last().copied().unwrap_or(1.0) + dt;
            let label = point_label(r);
            let title = format!("Knotted portion, realization {} ({label})", r.realization);
            plots::kymograph(&w.path("kymograph"), &title, (t0, t1), length, &spans)?;
            Ok(())
        }
        _ => Err("no realization has a located knotted portion".to_string()),
    };
    w.add("kymograph", "Knotted portion versus time", "Favier Fig. 1b: arc length along the fiber versus time for the realization with the most knotted samples; red: the knotted portion.".into(), drawn)?;

    // Snapshot conformations, knotted ones first (Figs. 1a, 4a).
    let mut snaps: Vec<(&RealizationRecord, &crate::record::Snapshot)> = input
        .records
        .iter()
        .flat_map(|r| r.snapshots.iter().map(move |s| (r, s)))
        .collect();
    snaps.sort_by_key(|(_, s)| u8::from(s.start < 0));
    let panels: Vec<ConformationPanel> = snaps
        .iter()
        .filter(|(_, s)| s.positions.len() >= 2)
        .take(3)
        .map(|(r, s)| ConformationPanel {
            title: format!(
                "{} at t = {} ({}, #{})",
                s.knot,
                sig(s.time),
                point_label(r),
                r.realization
            ),
            points: s.positions.iter().map(|p| (p[0], p[1])).collect(),
            knotted: (s.start >= 0 && s.end >= s.start)
                .then_some((s.start as usize, s.end as usize)),
        })
        .collect();
    let drawn = if panels.is_empty() {
        Err("no snapshot in the records".to_string())
    } else {
        plots::conformations(
            &w.path("conformations"),
            "Conformations (x-y projection)",
            &panels,
        )?;
        Ok(())
    };
    w.add(
        "conformations",
        "Fiber conformations",
        "Favier Figs. 1a, 4a: projection on the x-y plane; blue: fiber, red: knotted portion."
            .into(),
        drawn,
    )?;
    Ok(())
}

/// Knotted spans for the kymograph, merged into at most ~2000 time bins so that long runs do
/// not make huge SVG files (a bin spans the union of its samples' knotted portions).
fn kymograph_spans(
    series: &engine::stats::KnotSeries,
    dt: f64,
    s_of: &dyn Fn(i64) -> f64,
) -> Vec<KnottedSpan> {
    let located: Vec<usize> = (0..series.len())
        .filter(|&i| series.is_knotted(i) && series.start[i] >= 0)
        .collect();
    const MAX_SPANS: usize = 2000;
    if located.len() <= MAX_SPANS {
        return located
            .iter()
            .map(|&i| KnottedSpan {
                time: series.time[i],
                duration: dt,
                s_start: s_of(series.start[i]),
                s_end: s_of(series.end[i]),
            })
            .collect();
    }
    let t0 = series.time[0];
    let t1 = series.time[series.len() - 1] + dt;
    let width = (t1 - t0) / MAX_SPANS as f64;
    let mut bins: Vec<Option<(f64, f64)>> = vec![None; MAX_SPANS];
    for &i in &located {
        let b = (((series.time[i] - t0) / width) as usize).min(MAX_SPANS - 1);
        let (a, e) = (s_of(series.start[i]), s_of(series.end[i]));
        bins[b] = Some(bins[b].map_or((a, e), |(x, y)| (x.min(a), y.max(e))));
    }
    bins.iter()
        .enumerate()
        .filter_map(|(b, span)| {
            span.map(|(a, e)| KnottedSpan {
                time: t0 + b as f64 * width,
                duration: width,
                s_start: a,
                s_end: e,
            })
        })
        .collect()
}
