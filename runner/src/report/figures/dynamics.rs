//! Lifetimes, sizes, the kymograph and conformations (Favier Figs. 1, 5b, 6).

use super::{FigureInput, FigureWriter};
use crate::format::{opt, sig};
use crate::plots::{self, ConformationPanel, KnottedSpan, Line, Scale};
use crate::record::{RealizationRecord, Snapshot};
use crate::report::analysis::{self, PointStats};
use crate::report::ReportError;
use engine::stats::TREFOIL_ROPELENGTH;

pub(super) fn draw(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    lifetimes(w, f)?;
    sizes(w, f)?;
    let example = Example::of(&f.input.records);
    kymograph(w, &example, f)?;
    conformations(w, &example, f)
}

/// Favier Fig. 6a: the PDF of the knotted portion's arc length at the points with most sizes.
fn sizes(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    let points = f.points;
    let mut ranked: Vec<usize> = (0..points.len()).collect();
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
                errors: Vec::new(),
                bin_width: None,
            })
        })
        .collect();
    let radius = points
        .iter()
        .find_map(|p| p.scene.as_ref().map(|s| s.physics.radius));
    let bound = radius.map(|r| TREFOIL_ROPELENGTH * 2.0 * r);
    let drawn = if size_lines.is_empty() {
        Err("no knotted portion was located".to_string())
    } else {
        plots::line_plot(
            &w.path("knot_sizes"),
            "Knot size PDF",
            "knot size ℓ (arc length)",
            "PDF",
            (Scale::Linear, Scale::Linear),
            &size_lines,
            bound.map(|b| (b, "ideal trefoil: 16.372 × 2r₀")),
        )?;
        Ok(())
    };
    w.add("knot_sizes", "PDF of knot sizes", format!("Favier Fig. 6a: arc length of the knotted portion. Dashed line: the ideal trefoil's ropelength, 16.372 tube diameters (Denne et al. 2006), with the tube diameter 2r₀ = contact range here, i.e. {}; the paper's caption writes 16.372 r₀, which would be half of it.", opt(bound)), drawn)?;
    Ok(())
}

/// The example realization of Favier Fig. 1 and the conformations shown from it.
struct Example<'a> {
    /// The realization with most located knotted samples near λ = 6, for the kymograph.
    best: Option<&'a RealizationRecord>,
    /// The realization whose conformations are shown: `best`, else the first with snapshots.
    shown: Option<&'a RealizationRecord>,
    /// Up to three of its snapshots, knotted first, in time order.
    snaps: Vec<(&'a RealizationRecord, &'a Snapshot)>,
}

impl<'a> Example<'a> {
    fn of(records: &'a [RealizationRecord]) -> Self {
        let best = analysis::example_realization(records).map(|i| &records[i]);
        // Conformations (Fig. 1a) of one realization, as the paper's: the example's (knotted
        // first), else those of the first record that kept any; never mixed across points.
        let shown = best.or_else(|| {
            records
                .iter()
                .find(|r| r.snapshots.iter().any(|s| s.positions.len() >= 2))
        });
        let mut snaps: Vec<(&RealizationRecord, &crate::record::Snapshot)> = shown
            .iter()
            .flat_map(|r| r.snapshots.iter().map(move |s| (*r, s)))
            .filter(|(_, s)| s.positions.len() >= 2)
            .collect();
        snaps.sort_by_key(|(_, s)| u8::from(s.start < 0));
        snaps.truncate(3);
        // Shown in time order.
        snaps.sort_by(|a, b| a.1.time.total_cmp(&b.1.time));
        Example { best, shown, snaps }
    }
}

/// The point label of the point that holds record `r`.
fn point_label(points: &[PointStats], r: &RealizationRecord) -> String {
    points
        .iter()
        .find(|p| p.records.iter().any(|x| x.key == r.key))
        .map_or_else(String::new, |p| p.label.clone())
}

/// Favier Fig. 1b: the knotted portion of the example realization versus time.
fn kymograph(w: &mut FigureWriter, e: &Example, f: &FigureInput) -> Result<(), ReportError> {
    let Example { best, snaps, .. } = e;
    let best = *best;
    let drawn = match best {
        Some(r) => {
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
            let marks: Vec<f64> = snaps
                .iter()
                .filter(|(x, _)| x.key == r.key)
                .map(|(_, s)| s.time)
                .collect();
            let label = point_label(f.points, r);
            let title = format!(
                "Knotted portion, realization {} {}",
                r.realization,
                parenthesised(&label)
            );
            plots::kymograph(
                &w.path("kymograph"),
                &title,
                (t0, t1),
                length,
                &spans,
                &marks,
            )?;
            Ok(())
        }
        None => Err("no realization has a located knotted portion".to_string()),
    };
    let note = match best.and_then(analysis::scene_of) {
        Some(s) if (s.physics.length - 6.0).abs() > 1e-9 => format!(
            " No realization at λ = 6 holds a located knot; this one is at λ = {}.",
            sig(s.physics.length)
        ),
        _ => String::new(),
    };
    w.add("kymograph", "Knotted portion versus time", format!("Favier Fig. 1b: arc length s along the fiber versus time t for the example realization (at the λ nearest the paper's 6, the one with the most located knotted samples); red: the knotted portion; dotted lines: the times of the conformations below.{note}"), drawn)?;
    Ok(())
}

/// Favier Fig. 1a: up to three conformations of the example realization.
fn conformations(w: &mut FigureWriter, e: &Example, f: &FigureInput) -> Result<(), ReportError> {
    let Example { shown, snaps, .. } = e;
    let shown = *shown;
    let panels: Vec<ConformationPanel> = snaps
        .iter()
        .map(|(r, s)| panel(r, s, &point_label(f.points, r)))
        .collect();
    let drawn = if panels.is_empty() {
        Err("no snapshot in the records".to_string())
    } else {
        plots::conformations(
            &w.path("conformations"),
            "Conformations, centred, projected on x–y (darker and thicker: nearer, larger z)",
            &panels,
        )?;
        Ok(())
    };
    let colours = if !panels.is_empty() && panels.iter().all(|p| !p.analysed) {
        format!(" {NOT_ANALYSED}: the fiber is drawn in blue throughout, with no knot type and no knotted portion.")
    } else {
        " Blue: unknotted part; red: the knotted portion.".to_string()
    };
    w.add(
        "conformations",
        "Fiber conformations",
        format!(
            "Favier Fig. 1a: up to three conformations of one realization{}, knotted ones first, in \
             time order; each centred on its centre of mass (coordinates are unwrapped, the flow \
             being periodic with period 1 in x, y and z) and projected on the x–y plane; the depth \
             z sets the shade and the line width (darker and thicker: larger z, towards the \
             viewer).{colours}",
            shown.map_or_else(String::new, |r| format!(
                " (#{} at {}, the kymograph's when it has one)",
                r.realization,
                point_label(f.points, r).trim_start_matches('(').trim_end_matches(')')
            ))
        ),
        drawn,
    )?;
    Ok(())
}

/// Lifetime PDFs (Favier Fig. 5b, at λ = 12 with and without contact): when the length is
/// swept, the points at the λ nearest 12 that hold complete lifetimes (one curve each, e.g.
/// contact on and off), else the points with the most of them (at most 6); one bin width for
/// every curve, so that their densities compare.
fn lifetimes(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    let FigureInput { input, points, .. } = *f;
    let (chosen, at_12) = lifetime_points(points, &input.sweep_keys);
    let (lines, bins) = lifetime_lines(points, &chosen);
    let censored: usize = chosen
        .iter()
        .map(|&i| points[i].lifetimes.censored.len())
        .sum();
    let drawn = if lines.is_empty() {
        Err("no knot both appeared and disappeared within a realization".to_string())
    } else {
        plots::line_plot(
            &w.path("knot_lifetimes"),
            "Knot lifetime PDF",
            "lifetime t (turnover times)",
            "PDF",
            (Scale::Linear, Scale::Log),
            &lines,
            None,
        )?;
        Ok(())
    };
    let whose = match at_12 {
        Some(l) if (l - 12.0).abs() < 1e-9 => "at λ = 12, as the paper's".to_string(),
        Some(l) => format!("at λ = {}, the swept λ nearest the paper's 12", sig(l)),
        None => format!(
            "the paper's is at λ = 12; here the length is not swept, and the {} point(s) with the \
             most complete lifetimes are drawn",
            chosen.len()
        ),
    };
    let width = bins.map_or_else(String::new, |(q, (_, k))| {
        format!(
            " in linear bins of {} turnover times ({k} sample interval(s), the same for every curve)",
            sig(k as f64 * q)
        )
    });
    w.add("knot_lifetimes", "PDF of knot lifetimes", format!("Favier Fig. 5b ({whose}): PDF of the time from a knot's appearance to its disappearance{width}, centred on the values (lifetimes are quantised to the sample interval); empty bins are not drawn on the log axis. {censored} knot(s) of these points present at the start or end of a realization are censored (their lifetime is unknown) and left out; the table above gives every point."), drawn)
}

/// The points whose lifetimes are drawn, and the swept λ they are at when it is swept: those
/// at the λ nearest 12 with complete lifetimes, else the (at most 6) with the most of them.
fn lifetime_points(points: &[PointStats], sweep_keys: &[String]) -> (Vec<usize>, Option<f64>) {
    let with_lifetimes: Vec<usize> = (0..points.len())
        .filter(|&i| !points[i].lifetimes.complete.is_empty())
        .collect();
    let at_12 = analysis::nearest_with_knots(points, sweep_keys, "length", 12.0).and_then(|_| {
        with_lifetimes
            .iter()
            .filter_map(|&i| points[i].coordinate("length"))
            .min_by(|a, b| (a - 12.0).abs().total_cmp(&(b - 12.0).abs()))
    });
    let chosen: Vec<usize> = match at_12 {
        Some(l) => with_lifetimes
            .iter()
            .copied()
            .filter(|&i| points[i].coordinate("length") == Some(l))
            .collect(),
        None => {
            let mut ranked = with_lifetimes;
            ranked.sort_by_key(|&i| std::cmp::Reverse(points[i].lifetimes.complete.len()));
            ranked.truncate(6);
            ranked.sort_unstable();
            ranked
        }
    };
    (chosen, at_12)
}

/// Lifetime bins shared by every curve: the sample interval and (first bin, width), both in
/// sample intervals.
type Bins = (f64, (i64, i64));

/// One PDF line per chosen point over shared bins, and the bins.
fn lifetime_lines(points: &[PointStats], chosen: &[usize]) -> (Vec<Line>, Option<Bins>) {
    // Lifetimes are whole numbers of sample intervals: linear bins that are whole multiples
    // of the interval, centred on the values (log bins would split the quanta unevenly).
    let quantum = chosen
        .iter()
        .flat_map(|&i| points[i].records.iter())
        .map(|r| engine::stats::lifetimes::sample_interval(&r.series))
        .find(|d| d.is_finite() && *d > 0.0);
    let values: Vec<&[f64]> = chosen
        .iter()
        .map(|&i| points[i].lifetimes.complete.as_slice())
        .collect();
    let bins = quantum.and_then(|q| Some((q, shared_bins(&values, q, 30)?)));
    let lines: Vec<Line> = match bins {
        Some((q, b)) => chosen
            .iter()
            .zip(&values)
            .map(|(&i, v)| Line {
                label: format!("{} ({} lifetimes)", points[i].label, v.len()),
                points: quantised_pdf(v, q, b),
                errors: Vec::new(),
                bin_width: Some(b.1 as f64 * q),
            })
            .collect(),
        None => Vec::new(),
    };
    (lines, bins)
}

/// How a conformation of a run without knot analysis is described.
pub(super) const NOT_ANALYSED: &str = "Knots were not analysed (`analysis: {knots: false}`)";

/// `label` in parentheses, once: the point label of a manifest without a sweep is already
/// "(single point)".
fn parenthesised(label: &str) -> String {
    if label.starts_with('(') && label.ends_with(')') {
        label.to_string()
    } else {
        format!("({label})")
    }
}

/// A conformation panel titled with its knot (or that knots were not analysed), time, point
/// and realization.
pub(super) fn panel(r: &RealizationRecord, s: &Snapshot, point: &str) -> ConformationPanel {
    let knot = analysis::snapshot_knot(r, s);
    let name = knot.map_or_else(|| "knots not analysed".to_string(), |k| k.to_string());
    ConformationPanel {
        title: format!(
            "{name} at t = {} ({}, #{})",
            sig(s.time),
            point.trim_start_matches('(').trim_end_matches(')'),
            r.realization
        ),
        points: s.positions.clone(),
        knotted: (knot.is_some() && s.start >= 0 && s.end >= s.start)
            .then_some((s.start as usize, s.end as usize)),
        analysed: knot.is_some(),
    }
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

/// Bins shared by several PDFs of values quantised to `quantum`: their lowest quantum and a
/// width of a whole number of quanta, so that at most `max_bins` bins span every value.
fn shared_bins(values: &[&[f64]], quantum: f64, max_bins: usize) -> Option<(i64, i64)> {
    let q = values
        .iter()
        .flat_map(|v| v.iter())
        .map(|v| (v / quantum).round() as i64);
    let (lo, hi) = q.fold(None, |acc: Option<(i64, i64)>, v| {
        Some(acc.map_or((v, v), |(a, b)| (a.min(v), b.max(v))))
    })?;
    Some((
        lo,
        ((hi - lo + 1) as usize).div_ceil(max_bins).max(1) as i64,
    ))
}

/// PDF of values quantised to `quantum`, in bins of `width` quanta from quantum `lo` on, whose
/// edges fall halfway between quanta; empty bins are left out. The non-empty bins (centre,
/// density).
fn quantised_pdf(values: &[f64], quantum: f64, (lo, width): (i64, i64)) -> Vec<(f64, f64)> {
    let mut counts: std::collections::BTreeMap<i64, usize> = std::collections::BTreeMap::new();
    for v in values {
        *counts
            .entry(((v / quantum).round() as i64 - lo) / width)
            .or_default() += 1;
    }
    let norm = values.len() as f64 * width as f64 * quantum;
    counts
        .into_iter()
        .map(|(b, c)| {
            let centre = (lo + b * width) as f64 + 0.5 * (width - 1) as f64;
            (centre * quantum, c as f64 / norm)
        })
        .collect()
}
