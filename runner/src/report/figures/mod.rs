//! The report's figures, one module per figure family. Each family reads the typed statistics
//! (points, fits, pooled knot types) and writes SVGs through [`FigureWriter`], which records the
//! caption, or why a figure could not be drawn, for the template.

mod dynamics;
mod knots;
mod panels;
mod probability;

use super::analysis::{CurveFit, PointStats};
use super::{ReportError, ReportInput, UnknottingLookup};
use crate::plots::{self, ErrorPoint};
use std::path::{Path, PathBuf};

pub use super::data::Figure;

/// Everything the figure families read.
pub struct FigureInput<'a> {
    pub input: &'a ReportInput,
    pub unknotting: Option<UnknottingLookup>,
    pub points: &'a [PointStats<'a>],
    pub fits: &'a [CurveFit],
    pub pooled: &'a engine::stats::KnotTypeCounts,
    pub within: &'a [engine::stats::knot_types::TypeFraction],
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
        let (note, data) = match drawn {
            Ok(()) => (String::new(), format!("{}/{key}.csv", self.prefix)),
            Err(reason) => {
                plots::message_figure(&self.path(key), title, &format!("Not drawn: {reason}"))?;
                // No data: a CSV left by an earlier report of the same name would mislead.
                let _ = std::fs::remove_file(self.path(key).with_extension("csv"));
                (format!("Not drawn: {reason}."), String::new())
            }
        };
        self.figures.push(Figure {
            key: key.to_string(),
            title: title.to_string(),
            file: format!("{}/{key}.svg", self.prefix),
            caption,
            note,
            data,
        });
        Ok(())
    }
}

/// A point's probability with its two error bars (binomial thin, correlation-aware thick).
fn error_point(p: &PointStats, x: f64) -> ErrorPoint {
    ErrorPoint {
        x,
        y: p.estimate.p,
        thin_error: p.estimate.binomial_error,
        thick_error: p.estimate.honest_error(),
        upper_bound: p.estimate.upper_bound_95(),
        tag: String::new(),
    }
}

const BARS: &str = "Thin bars with caps: binomial error √(p(1−p)/n) (the paper's); thick bars: the error that accounts for \
                correlation between samples (see the table). Hollow downward triangles: points without any knotted sample, drawn at their \
                95 % upper bound 3/n (n samples taken as independent); filled triangles on the axis: lower bars that reach P = 0.";

/// Draws every figure family in the template's order.
pub fn draw_all(w: &mut FigureWriter, f: &FigureInput) -> Result<(), ReportError> {
    probability::draw(w, f)?;
    knots::draw(w, f)?;
    dynamics::draw(w, f)?;
    panels::draw(w, f)
}
