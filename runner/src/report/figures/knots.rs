//! Knot types: by crossing number, within a crossing number, by unknotting number (Favier Fig. 3).

use super::{FigureInput, FigureWriter};
use crate::format::sig;
use crate::plots::{self, Bar, Line, Scale};
use crate::report::analysis;
use crate::report::data::{self, ALWAYS_DRAWN_CROSSINGS, MAX_TYPE_BARS};
use crate::report::ReportError;
use engine::stats::KnotTypeCounts;

pub(super) fn draw(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    by_crossing(w, f)?;
    // Fig. 3c and its inset are at one point (see `data::knot_type_point`), named in both.
    let whose = f
        .type_point
        .map_or_else(String::new, |(i, _)| type_point_text(f, i));
    within_crossing(w, f, &whose)?;
    by_unknotting(w, f, &whose)
}

/// Knot types by crossing number versus the first numeric sweep key (Favier Fig. 3b).
fn by_crossing(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    let FigureInput { input, points, .. } = *f;
    let numeric_keys = super::numeric_keys(input, points);
    let x_key = numeric_keys.first().map(|k| k.as_str());
    let crossings = data::crossing_numbers(points);
    // One curve only (the one with most knotted samples), so that lines join comparable points.
    let chosen: Vec<usize> = match x_key {
        Some(k) => analysis::curves_along(points, &input.sweep_keys, k)
            .into_iter()
            .max_by_key(|(_, m)| m.iter().map(|&i| points[i].types.knotted).sum::<usize>())
            .map(|(_, m)| m)
            .unwrap_or_default(),
        None => (0..points.len()).collect(),
    };
    let chosen_label = x_key
        .and_then(|k| {
            chosen
                .first()
                .map(|&i| analysis::curve_label(&points[i], &input.sweep_keys, k))
        })
        .unwrap_or_default();
    let x_of = |i: usize| {
        x_key
            .and_then(|k| points[i].coordinate(k))
            .unwrap_or(i as f64)
    };
    let with_knots: Vec<usize> = chosen
        .iter()
        .copied()
        .filter(|&i| points[i].types.knotted > 0)
        .collect();
    let mut lines: Vec<Line> = crossings
        .iter()
        .map(|&c| Line {
            label: format!("{c}_x"),
            points: with_knots
                .iter()
                .map(|&i| (x_of(i), points[i].types.crossing_fraction(c).0))
                .collect(),
            errors: with_knots
                .iter()
                .map(|&i| points[i].types.crossing_fraction(c).1)
                .collect(),
            bin_width: None,
        })
        .collect();
    if with_knots.iter().any(|&i| points[i].types.composite > 0) {
        lines.push(Line {
            label: "composite".into(),
            points: with_knots
                .iter()
                .map(|&i| (x_of(i), points[i].types.composite_fraction().0))
                .collect(),
            errors: with_knots
                .iter()
                .map(|&i| points[i].types.composite_fraction().1)
                .collect(),
            bin_width: None,
        });
    }
    let drawn = if lines.is_empty() {
        Err("no identified knot".to_string())
    } else {
        plots::line_plot(
            &w.path("knot_crossing"),
            "Knots by crossing number",
            &x_key.map_or_else(|| "point".to_string(), super::probability::axis_symbol),
            "fraction of knotted samples",
            (Scale::Linear, Scale::Linear),
            &lines,
            None,
        )?;
        Ok(())
    };
    w.add("knot_crossing", "Fraction of knots by crossing number", format!("Favier Fig. 3b: number of knotted samples with a given crossing number over all knotted samples; composites counted apart.{}", if chosen_label.is_empty() { String::new() } else { format!(" Curve: {chosen_label}.") }), drawn)?;
    Ok(())
}

/// Types within their crossing number, with unknotting numbers (Favier Fig. 3c).
fn within_crossing(w: &mut FigureWriter, f: &FigureInput, whose: &str) -> Result<(), ReportError> {
    let FigureInput {
        unknotting,
        type_point,
        ..
    } = *f;
    // Types within their crossing number, with unknotting numbers (Fig. 3c, at λ = 10), at one
    // point (see `data::knot_type_point`). Beyond ~24 bars the labels overlap: the rarest types
    // of more than 6 crossings are pooled (CSV only).
    let within = type_point.map_or(&[][..], |(_, types)| types);
    let shown = data::drawn_types(within);
    let type_bars: Vec<Bar> = within
        .iter()
        .zip(&shown)
        .map(|(t, &drawn)| Bar {
            label: t.name.clone(),
            value: t.fraction,
            error: t.error,
            samples: Some(t.count),
            annotation: Some(match t.unknotting {
                Some(u) => format!("u={u} n={}", t.count),
                None => format!("n={}", t.count),
            }),
            group: t.crossings as usize,
            drawn,
        })
        .collect();
    let left_out: Vec<&Bar> = type_bars.iter().filter(|b| !b.drawn).collect();
    let pooled_samples: usize = left_out.iter().filter_map(|b| b.samples).sum();
    let prime_samples: usize = within.iter().map(|t| t.count).sum();
    let drawn = if type_bars.is_empty() {
        Err("no identified prime knot".to_string())
    } else {
        let title = if left_out.is_empty() {
            "Knot types within their crossing number".to_string()
        } else {
            format!(
                "Knot types within their crossing number: {} of {} types drawn, {} pooled as others (n = {pooled_samples})",
                type_bars.len() - left_out.len(),
                type_bars.len(),
                left_out.len()
            )
        };
        plots::bar_chart(
            &w.path("knot_types"),
            &title,
            "fraction within crossing number",
            &type_bars,
        )?;
        Ok(())
    };
    let unknot_note = if unknotting.is_some() {
        "u: unknotting number from the knot table."
    } else {
        "No unknotting-number table was given to the report."
    };
    let cut_note = if left_out.is_empty() {
        String::new()
    } else {
        format!(
            " Drawn: every type of at most {ALWAYS_DRAWN_CROSSINGS} crossings that occurred and the most frequent others, {MAX_TYPE_BARS} bars at most (more cannot be labelled legibly). Not drawn: the other {} types, {pooled_samples} samples ({} % of the prime knotted samples), pooled as \"others\"; a fraction within a crossing number cannot be pooled across crossing numbers, so they have no bar. Every type is in the table above and in the CSV (column status; its last row, others, sums the pooled ones).",
            left_out.len(),
            sig(100.0 * pooled_samples as f64 / prime_samples.max(1) as f64),
        )
    };
    w.add(
        "knot_types",
        "Knot types within their crossing number",
        format!("Favier Fig. 3c{whose}. Error bars: binomial, √(f(1−f)/n) with n the knotted samples of that crossing number (the paper's; correlated samples make the true errors larger). Above each bar: u, its unknotting number, and n, its knotted samples. {unknot_note}{cut_note}"),
        drawn,
    )?;
    Ok(())
}

/// Favier Fig. 3c inset: the prime knots by unknotting number.
fn by_unknotting(w: &mut FigureWriter, f: &FigureInput, whose: &str) -> Result<(), ReportError> {
    let FigureInput {
        unknotting,
        points,
        type_point,
        ..
    } = *f;
    let at_point = type_point.map(|(i, _)| &points[i]);
    let drawn = match (unknotting, at_point) {
        (None, _) => Err("no unknotting-number table was given to the report".to_string()),
        (Some(_), None) => Err("no identified prime knot".to_string()),
        (Some(lookup), Some(p)) => unknotting_inset(w, &p.types, &lookup)?,
    };
    w.add(
        "knot_unknotting",
        "Fraction of knots by unknotting number",
        format!(
            "Favier Fig. 3c inset{whose}: bars, the prime knots of at most 9 crossings by \
             unknotting number, as a fraction of them all; symbols, the knots of 7, 8 and 9 \
             crossings each as a fraction of their own crossing number (the paper's yellow, blue \
             and red), drawn where that crossing number occurred. Error bars: binomial."
        ),
        drawn,
    )?;
    Ok(())
}

/// `, at <point>` with why that point, for the captions of Fig. 3c and its inset.
fn type_point_text(f: &FigureInput, i: usize) -> String {
    let label = &f.points[i].label;
    if analysis::nearest_with_knots(f.points, &f.input.sweep_keys, "length", 10.0) == Some(i) {
        format!(", at {label}, the λ nearest the paper's 10")
    } else if f.points.len() > 1 {
        format!(", at {label}, the point with the most knotted samples (the paper's is at λ = 10)")
    } else {
        format!(", at {label}")
    }
}

/// The inset of Fig. 3c: bars for every prime of at most 9 crossings, symbols for 7, 8 and 9
/// crossings on their own. `Err` (why) when nothing has at most 9 crossings.
fn unknotting_inset(
    w: &mut FigureWriter,
    types: &engine::stats::KnotTypeCounts,
    lookup: &dyn Fn(&str) -> Option<u32>,
) -> Result<Result<(), String>, ReportError> {
    let by_u = types.by_unknotting(lookup, 9);
    if by_u.is_empty() {
        return Ok(Err("no prime knot with at most 9 crossings".to_string()));
    }
    let bars: Vec<Bar> = by_u
        .iter()
        .map(|(u, (fr, er))| Bar {
            label: u.map_or_else(|| "unknown".into(), |u| format!("u = {u}")),
            value: *fr,
            error: *er,
            samples: None,
            annotation: None,
            group: 0,
            drawn: true,
        })
        .collect();
    let markers: Vec<plots::BarMarkers> = [7, 8, 9]
        .into_iter()
        .filter(|c| types.by_crossing.contains_key(c))
        .map(|c| {
            let only = KnotTypeCounts {
                primes: types
                    .primes
                    .iter()
                    .filter(|(name, _)| {
                        matches!(name.parse(), Ok(engine::knot::KnotName::Prime(f)) if f.prime.crossings == c)
                    })
                    .map(|(n, &k)| (n.clone(), k))
                    .collect(),
                ..KnotTypeCounts::default()
            };
            let within = only.by_unknotting(lookup, 9);
            plots::BarMarkers {
                label: format!("{c} crossings"),
                values: by_u.keys().map(|u| within.get(u).copied()).collect(),
            }
        })
        .collect();
    plots::bar_chart_with_markers(
        &w.path("knot_unknotting"),
        "Knots by unknotting number",
        "fraction",
        &bars,
        &markers,
    )?;
    Ok(Ok(()))
}
