//! Figures of single experiments that other reports leave out, drawn when the manifest asks
//! for them (`report.panels`): examples of the knot types (Favier Fig. 3a), the tight-knot
//! transition (Fig. 6b) and the composite knots (Fig. 7). Each is drawn from the records
//! alone, and says why when it cannot be.

use super::dynamics::panel;
use super::{FigureInput, FigureWriter};
use crate::format::{opt, short_number, sig};
use crate::plots;
use crate::record::RealizationRecord;
use crate::report::analysis;
use crate::report::data;
use crate::report::ReportError;
use crate::settings::Panel;
use engine::stats::TREFOIL_ROPELENGTH;

pub(super) fn draw(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    let asked = &f.input.settings.panels;
    if asked.contains(&Panel::KnotExamples) {
        knot_examples(w, f)?;
    }
    if asked.contains(&Panel::TightTransition) {
        tight_transition(w, f)?;
    }
    if asked.contains(&Panel::CompositeKnots) {
        composite_knots(w, f)?;
    }
    Ok(())
}

/// `key = value, …` of the record's sweep point.
fn point_label(f: &FigureInput, r: &RealizationRecord) -> String {
    f.points
        .iter()
        .find(|p| p.records.iter().any(|x| x.key == r.key))
        .map_or_else(String::new, |p| p.label.clone())
}

/// The located knot's size at a snapshot's time, from the record's series.
fn size_at(r: &RealizationRecord, time: f64) -> Option<f64> {
    let s = &r.series;
    let i = s.time.iter().position(|&t| t == time)?;
    (s.start[i] >= 0).then_some(s.size[i])
}

fn tight_transition(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    let records = &f.input.records;
    let interval = records
        .iter()
        .find_map(|r| r.settings.analysis.transition_interval);
    let every = interval.map_or_else(|| "a fixed number of".to_string(), short_number);
    let mut caption = format!(
        "Favier Fig. 6b: three successive conformations, {every} turnover times apart. While a \
         realization runs, one sample every {every} turnover times (analysis.transition_interval) \
         is kept as a frame, and the record keeps the three successive frames that end at the \
         smallest located knot seen at a frame."
    );
    let drawn = match analysis::transition_example(records) {
        None if records.is_empty() => Err("no record in the cache or the compact results".into()),
        None if interval.is_none() => Err(
            "these records kept no frames: they were computed without analysis.transition_interval"
                .into(),
        ),
        None => Err(format!(
            "no realization had a located knot at a frame with two frames before it (frames every {every} turnover times)"
        )),
        Some(i) => {
            let r = &records[i];
            let label = point_label(f, r);
            let sizes: Vec<Option<f64>> = r.transition.iter().map(|s| size_at(r, s.time)).collect();
            let panels: Vec<plots::ConformationPanel> = r
                .transition
                .iter()
                .zip(&sizes)
                .map(|(s, size)| {
                    let mut p = panel(r, s, &label);
                    p.title = format!("{}, ℓ = {}", p.title, opt(*size));
                    p
                })
                .collect();
            let bound = analysis::scene_of(r).map(|s| TREFOIL_ROPELENGTH * 2.0 * s.physics.radius);
            let path: Vec<String> = sizes.iter().map(|s| opt(*s)).collect();
            let length = analysis::scene_of(r).map(|s| s.physics.length);
            let where_ = match length {
                Some(l) if (l - 6.0).abs() < 1e-9 => "at λ = 6, as the paper's",
                Some(_) => {
                    "not at the paper's λ = 6: no record at λ = 6 holds a tighter transition, \
                     and the compact results keep the frames of the drawn one only"
                }
                None => "the paper's example is at λ = 6",
            };
            caption.push_str(&format!(
                " Shown: of all records, the one whose transition ends at the tightest knot (ℓ/2r₀; of \
                 equals, the one nearest the paper's λ = 6, then the first in plan order): realization \
                 #{} at {label}, {where_}. The knot's size ℓ (arc length of the \
                 knotted portion; — where none was located) goes {}; the ideal trefoil's 16.372 × 2r₀ \
                 is {}{}. Time runs from left to right; red: the knotted portion; shade and width by \
                 depth as in the conformations.",
                r.realization,
                path.join(" → "),
                opt(bound),
                match (sizes.last().copied().flatten(), bound) {
                    (Some(l), Some(b)) => format!(", so the last frame's knot is {} × the ideal", sig(l / b)),
                    _ => String::new(),
                }
            ));
            plots::conformations(
                &w.path("tight_transition"),
                &format!("Tight-knot transition: frames {every} turnover times apart"),
                &panels,
            )?;
            Ok(())
        }
    };
    w.add("tight_transition", "Tight-knot transition", caption, drawn)
}

fn composite_knots(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    let records = &f.input.records;
    let c = data::composites(records);
    let by_type: Vec<String> = c
        .rows
        .iter()
        .map(|r| {
            format!(
                "{}: {} appearance(s), {} samples",
                r.name, r.appearances, r.samples
            )
        })
        .collect();
    let mut caption = format!(
        "Favier Fig. 7: composite knots (connected sums of prime knots). In these records: {} \
         appearance(s) (runs of consecutive samples) in {} knotted samples ({} % of the {} knotted \
         samples), in {} of {} realizations.",
        c.appearances,
        c.samples,
        sig(100.0 * c.samples as f64 / c.knotted_samples.max(1) as f64),
        c.knotted_samples,
        c.realizations,
        c.total_realizations
    );
    if !by_type.is_empty() {
        caption.push_str(&format!(
            " By type, as identified (with chirality, so that a granny knot is not a square one): {}.",
            by_type.join("; ")
        ));
    }
    // The most frequent composite type that has a kept conformation; of it, the first in plan
    // order (each realization keeps the first conformation of each knot type it meets).
    let example = c.rows.iter().find_map(|row| {
        records.iter().find_map(|r| {
            r.snapshots
                .iter()
                .find(|s| analysis::snapshot_knot(r, s).is_some_and(|k| k.to_string() == row.name))
                .map(|s| (r, s, row))
        })
    });
    let drawn = match example {
        None if c.rows.is_empty() => Err("no composite knot was seen in these records".to_string()),
        None => Err(format!(
            "composite knots were seen, but no conformation of one was kept (each realization keeps the first conformation of at most analysis.snapshots = {} knot types)",
            records.first().map_or(0, |r| r.settings.analysis.snapshots)
        )),
        Some((r, s, row)) => {
            let label = point_label(f, r);
            caption.push_str(&format!(
                " Drawn: the first kept conformation of the most frequent composite type that has \
                 one, {}, in plan order: realization #{} at {label}, t = {}. Red: the located knotted \
                 portion, one for the whole composite (the paper colours its two prime summands \
                 apart); shade and width by depth as in the conformations.",
                row.name,
                r.realization,
                sig(s.time)
            ));
            plots::conformations(
                &w.path("composite_knots"),
                &format!("Composite knot {}", row.name),
                &[panel(r, s, &label)],
            )?;
            Ok(())
        }
    };
    w.add("composite_knots", "Composite knots", caption, drawn)
}

/// Favier Fig. 3a: one conformation of each prime knot type (chirality set aside) that the
/// records kept at the λ nearest the paper's 6 (the point with knots nearest it; without a
/// length sweep, the point with the most knotted samples), in knot-table order, at most 6; of
/// each type, the first kept in plan order.
fn knot_examples(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    let points = f.points;
    let at =
        analysis::nearest_with_knots(points, &f.input.sweep_keys, "length", 6.0).or_else(|| {
            (0..points.len())
                .filter(|&i| points[i].types.knotted > 0)
                .min_by_key(|&i| (std::cmp::Reverse(points[i].types.knotted), i))
        });
    let mut examples: Vec<(
        engine::knot::PrimeKnot,
        &RealizationRecord,
        &crate::record::Snapshot,
    )> = Vec::new();
    for r in at.iter().flat_map(|&i| points[i].records.iter()) {
        for s in r.snapshots.iter().filter(|s| s.positions.len() >= 2) {
            if let Some(engine::stats::SampleKnot::Knot(engine::knot::KnotName::Prime(k))) =
                analysis::snapshot_knot(r, s)
            {
                if !examples.iter().any(|(p, ..)| *p == k.prime) {
                    examples.push((k.prime, r, s));
                }
            }
        }
    }
    examples.sort_by_key(|(p, ..)| *p);
    let seen = examples.len();
    examples.truncate(6);
    let label = at.map_or_else(String::new, |i| points[i].label.clone());
    let names: Vec<String> = examples.iter().map(|(p, ..)| p.name()).collect();
    let caption =
        format!(
        "Favier Fig. 3a: examples of the knot types seen at λ = 6 (the paper shows 3_1, 4_1, 5_1, \
         5_2, 6_1 and 7_2). Here, at {label}: one conformation of each prime type the records \
         kept there ({seen} type(s){}; each realization keeps the first conformation of each \
         type it meets, up to analysis.snapshots), in knot-table order, of each the first in plan \
         order: {}. Red: the knotted portion; shade and width by depth as in the conformations.",
        if seen > 6 { ", the first 6 drawn" } else { "" },
        if names.is_empty() { "none".to_string() } else { names.join(", ") }
    );
    let drawn = if examples.is_empty() {
        Err(match at {
            None => "no knotted sample in these records".to_string(),
            Some(_) => format!("no conformation of a prime knot was kept at {label}"),
        })
    } else {
        let panels: Vec<plots::ConformationPanel> = examples
            .iter()
            .map(|(_, r, s)| panel(r, s, &point_label(f, r)))
            .collect();
        plots::conformations(
            &w.path("knot_examples"),
            &format!("Knot types seen at {label}"),
            &panels,
        )?;
        Ok(())
    };
    w.add("knot_examples", "Examples of knot types", caption, drawn)
}
