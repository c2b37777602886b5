//! The report's figures, one module per figure family. Each family reads the typed statistics
//! (points, fits, pooled knot types) and writes SVGs through [`FigureWriter`], which records the
//! caption, or why a figure could not be drawn (then no file is written), for the template.

mod dynamics;
mod knots;
mod panels;
mod probability;

use super::analysis::{CurveFit, PointStats};
use super::{ReportError, ReportInput, UnknottingLookup};
use crate::plots::ErrorPoint;
use std::path::{Path, PathBuf};

pub use super::data::Figure;

/// Everything the figure families read.
pub struct FigureInput<'a> {
    pub input: &'a ReportInput,
    pub unknotting: Option<UnknottingLookup>,
    pub points: &'a [PointStats<'a>],
    pub fits: &'a [CurveFit],
    /// The point whose knot types Fig. 3c draws ([`super::data::knot_type_point`]) and its
    /// types within their crossing numbers.
    pub type_point: Option<(usize, &'a [engine::stats::knot_types::TypeFraction])>,
}

pub struct FigureWriter<'a> {
    dir: &'a Path,
    prefix: String,
    pub figures: Vec<Figure>,
}

impl<'a> FigureWriter<'a> {
    pub fn new(dir: &'a Path, prefix: &str) -> Self {
        Self {
            dir,
            prefix: prefix.to_string(),
            figures: Vec::new(),
        }
    }

    fn path(&self, key: &str) -> PathBuf {
        self.dir.join(format!("{key}.svg"))
    }
    fn add(
        &mut self,
        key: &str,
        title: &str,
        caption: String,
        drawn: Result<(), String>,
    ) -> Result<(), ReportError> {
        let (note, file, data) = match drawn {
            Ok(()) => (
                String::new(),
                format!("{}/{key}.svg", self.prefix),
                format!("{}/{key}.csv", self.prefix),
            ),
            Err(reason) => {
                // No figure: the report says why in words, rather than in a picture of a
                // sentence; a figure or CSV left by an earlier report of that name would mislead.
                let _ = std::fs::remove_file(self.path(key));
                let _ = std::fs::remove_file(self.path(key).with_extension("csv"));
                (
                    format!("Not drawn: {reason}."),
                    String::new(),
                    String::new(),
                )
            }
        };
        self.figures.push(Figure {
            key: key.to_string(),
            title: title.to_string(),
            file,
            caption,
            note,
            data,
        });
        Ok(())
    }
}

/// The sweep keys that a figure can use as an axis: numeric (`flow: 111` reads as a number
/// but is a label) with two or more values; `contact_force: [1e3, off]` has one number and is
/// a label too (its curves are told apart in the legend).
fn numeric_keys<'a>(input: &'a ReportInput, points: &[PointStats]) -> Vec<&'a String> {
    input
        .sweep_keys
        .iter()
        .filter(|k| k.as_str() != "flow")
        .filter(|k| {
            let mut values: Vec<f64> = points
                .iter()
                .filter_map(|p| p.point.get(*k).and_then(serde_json::Value::as_f64))
                .collect();
            values.sort_by(f64::total_cmp);
            values.dedup();
            values.len() >= 2
        })
        .collect()
}

/// A point's probability with its two error bars (binomial thin, the 95 % interval thick).
fn error_point(p: &PointStats, x: f64) -> ErrorPoint {
    ErrorPoint {
        x,
        y: p.estimate.p,
        thin_error: p.estimate.binomial_error,
        thick: p.estimate.interval_95(),
        upper_bound: p.estimate.upper_bound_95_correlated(),
        tag: String::new(),
    }
}

const BARS: &str = "Thin bars with caps: binomial error √(p(1−p)/n) (the paper's); thick bars: the 95 % interval, which counts \
                correlation between samples and the unknotted start (see the table; it brackets the start-corrected P). Hollow downward \
                triangles: points without any knotted sample, drawn at their 95 % upper bound on the effective number of independent \
                samples; filled triangles on the axis: lower bars clipped there (they reach P = 0, or fall below a third of the smallest P).";

/// Draws every figure family in the template's order.
pub fn draw_all(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    probability::draw(w, f)?;
    knots::draw(w, f)?;
    dynamics::draw(w, f)?;
    panels::draw(w, f)
}
