//! SVG figures for reports (plotters, SVG backend only).
//!
//! Text: plotters' SVG backend writes `<text>` elements itself and, without its `ttf` feature,
//! sizes labels with a built-in estimate (`style::font::naive`), so no system font or font-kit
//! is needed; the viewer picks a sans-serif font. Logarithmic axes are drawn by plotting
//! log10 of the data on a linear axis with tick labels formatted back to values, which keeps
//! one code path for lin/log and handles data spanning decades.

mod axes;
mod bar_chart;
mod conformations;
mod csv;
mod error_plot;
mod kymograph;
mod legend;
mod line_plot;

pub use axes::{decade_label, Scale};
pub use bar_chart::{bar_chart, bar_chart_with_markers, Bar, BarMarkers};
pub use conformations::{conformations, ConformationPanel};
pub use error_plot::{error_plot, Curve, ErrorPoint};
pub use kymograph::{kymograph, KnottedSpan};
pub use line_plot::{line_plot, Line};

use crate::format::short_number;
use axes::*;
use csv::*;
use legend::*;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// A figure that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("figure {path}: {message}")]
pub struct PlotError {
    pub path: PathBuf,
    pub message: String,
}

pub(crate) type DrawResult = Result<(), Box<dyn std::error::Error>>;

pub(crate) fn finish(path: &Path, result: DrawResult) -> Result<(), PlotError> {
    result.map_err(|e| PlotError {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points of every `tag` element of an SVG with `attr` equal to `value`.
    fn shapes(svg: &str, tag: &str, attr: &str, value: &str) -> Vec<Vec<(f64, f64)>> {
        let doc = roxmltree::Document::parse(svg).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name(tag) && n.attribute(attr) == Some(value))
            .map(|n| {
                n.attribute("points")
                    .unwrap_or("")
                    .split_whitespace()
                    .filter_map(|p| {
                        let (x, y) = p.split_once(',')?;
                        Some((x.parse().ok()?, y.parse().ok()?))
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn a_one_sample_knotted_episode_of_a_long_run_is_drawn_visibly_wide() {
        // 0.25 turnover times in 1000 is a fifth of a pixel: the episode marked at t = 748 of
        // fig2a's kymograph could not be seen.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("k.svg");
        let span = KnottedSpan {
            time: 748.0,
            duration: 0.25,
            s_start: 0.5,
            s_end: 3.5,
        };
        kymograph(&path, "k", (0.0, 1000.0), 4.0, &[span], &[748.0]).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let red: Vec<f64> = doc
            .descendants()
            .filter(|n| n.has_tag_name("rect") && n.attribute("fill") == Some("#D62728"))
            .map(|n| n.attribute("width").unwrap().parse().unwrap())
            .collect();
        assert_eq!(red.len(), 1, "{svg}");
        assert!(red[0] >= 2.0, "drawn {} px wide", red[0]);
        // The CSV keeps the data's duration.
        let csv = std::fs::read_to_string(path.with_extension("csv")).unwrap();
        assert!(csv.contains("748,0.25,"), "{csv}");
    }

    #[test]
    fn regression_issue_9_clipped_bar_marker_sits_on_the_axis_floor() {
        // The smallest P is 3e-3, but a 95 % bound at 2e-4 takes the axis down to 1e-4: the
        // marker of the bar that reaches P = 0 was drawn at P = 1e-3 (smallest P / 3).
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("p.svg");
        let point = |x: f64, y: f64, e: f64, bound: Option<f64>| ErrorPoint {
            x,
            y,
            thin_error: e,
            thick: (y - e, y + e),
            upper_bound: bound,
            tag: String::new(),
        };
        let curve = Curve {
            label: "c".into(),
            points: vec![
                point(1.0, 3e-3, 4e-3, None),
                point(2.0, 1e-2, 1e-3, None),
                point(3.0, 0.0, 0.0, Some(2e-4)),
            ],
            fit: None,
            fit_label: String::new(),
            reference: None,
            reference_label: String::new(),
        };
        error_plot(
            &path,
            "t",
            "λ",
            "P",
            (Scale::Linear, Scale::Log),
            &[curve],
            None,
        )
        .unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        let markers = shapes(&svg, "polygon", "fill", "#000000");
        // One on the plot, one in the legend.
        assert_eq!(markers.len(), 2, "{markers:?}");
        let tip = markers[0].iter().map(|p| p.1).fold(f64::MIN, f64::max);
        // The bound's hollow triangle (at 2e-4, above the floor) lies above the tip.
        let bound_low = shapes(&svg, "polyline", "fill", "none")
            .into_iter()
            .filter(|s| s.len() == 4 && s[0] == s[3])
            .map(|s| s.iter().map(|p| p.1).fold(f64::MIN, f64::max))
            .next()
            .expect("bound marker");
        assert!(tip > bound_low + 5.0, "tip {tip}, bound {bound_low}");
        // The tip is where the clipped thin bar (at the tip's x) ends, and where the y axis
        // ends: on the axis floor.
        let tip_x = markers[0].iter().map(|p| p.0).sum::<f64>() / 3.0;
        let vertical = |s: &Vec<(f64, f64)>| s.len() == 2 && s[0].0 == s[1].0;
        let lowest_bar = shapes(&svg, "polyline", "stroke", "#000000")
            .into_iter()
            .filter(|s| {
                vertical(s) && (s[0].0 - tip_x).abs() < 0.5 && (s[0].1 - s[1].1).abs() > 6.0
            })
            .map(|s| s[0].1.max(s[1].1))
            .fold(f64::MIN, f64::max);
        // The y axis is the first vertical line drawn.
        let axis_bottom = shapes(&svg, "polyline", "stroke", "#000000")
            .into_iter()
            .find(vertical)
            .map(|s| s[0].1.max(s[1].1))
            .expect("y axis");
        assert!(
            (tip - axis_bottom).abs() < 1.0,
            "tip {tip}, axis {axis_bottom}"
        );
        assert!(
            (tip - lowest_bar).abs() < 1.0,
            "tip {tip}, bar end {lowest_bar}"
        );
    }

    /// Issue 21: fig2b's three flows had no knot at λ = 1.5 and 2, with equal n, so equal
    /// bounds: their triangles were drawn on top of one another and read as one. They are set
    /// side by side, 11 px apart, centred on the abscissa; a lone one stays on it.
    #[test]
    fn upper_bound_triangles_of_curves_at_one_abscissa_are_set_side_by_side() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("b.svg");
        let point = |x: f64, y: f64, bound: Option<f64>| ErrorPoint {
            x,
            y,
            thin_error: 0.0,
            thick: (y, y),
            upper_bound: bound,
            tag: String::new(),
        };
        let curve = |label: &str, lone: bool| Curve {
            label: label.into(),
            points: vec![
                point(2.0, 0.0, Some(3e-4)),
                point(4.0, 1e-2, None),
                point(3.0, if lone { 0.0 } else { 1e-3 }, lone.then_some(3e-4)),
            ],
            ..Curve::default()
        };
        let curves = [curve("a", true), curve("b", false), curve("c", false)];
        error_plot(
            &path,
            "t",
            "λ",
            "P",
            (Scale::Linear, Scale::Log),
            &curves,
            None,
        )
        .unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        // Hollow triangles are closed 4-point polylines; their centres, per colour.
        let centre = |s: &Vec<(f64, f64)>| (s[0].0 + s[1].0) / 2.0;
        let triangles = |colour: &str| -> Vec<f64> {
            shapes(&svg, "polyline", "stroke", colour)
                .iter()
                .filter(|s| s.len() == 4 && s[0] == s[3])
                .map(centre)
                .collect()
        };
        let (a, b, c) = (
            triangles("#1F77B4"),
            triangles("#FF7F0E"),
            triangles("#2CA02C"),
        );
        assert_eq!((a.len(), b.len(), c.len()), (2, 1, 1), "{svg}");
        // At x = 2: three triangles, 11 px apart, in curve order; a's lone one at x = 3 is
        // centred: it lies the distance of one abscissa step from the middle one at x = 2.
        let at_2 = [a[0].min(a[1]), b[0], c[0]];
        assert!(
            (at_2[1] - at_2[0] - 11.0).abs() < 0.6 && (at_2[2] - at_2[1] - 11.0).abs() < 0.6,
            "{at_2:?}"
        );
        let lone = a[0].max(a[1]);
        let doc = roxmltree::Document::parse(&svg).unwrap();
        let at_4: f64 = doc
            .descendants()
            .find(|n| n.has_tag_name("circle") && n.attribute("fill") == Some("#1F77B4"))
            .and_then(|n| n.attribute("cx")?.parse().ok())
            .expect("a's marker at x = 4");
        assert!(
            (lone - (at_2[1] + at_4) / 2.0).abs() < 0.6,
            "x = 3 at {lone}, x = 2 at {}, x = 4 at {at_4}",
            at_2[1]
        );
    }

    /// A legend in a corner with data hid points (fig2a at St = 0: flow 111 at Γ = 1e-4): where
    /// every corner holds data, the legend is drawn in a column beside the axes, every entry
    /// in it; with an empty corner it stays inside, in that corner, and the figure keeps its width.
    #[test]
    fn the_legend_moves_beside_the_axes_when_every_corner_holds_data() {
        let point = |x: f64, y: f64| ErrorPoint {
            x,
            y,
            thin_error: 0.05 * y,
            thick: (0.9 * y, 1.1 * y),
            upper_bound: None,
            tag: String::new(),
        };
        let curve = |points: Vec<ErrorPoint>| Curve {
            label: "flow = test".into(),
            points,
            fit_label: "our fit".into(),
            fit: Some(vec![(1.0, 1.0), (10.0, 10.0)]),
            ..Curve::default()
        };
        let dir = tempfile::tempdir().unwrap();
        let draw = |name: &str, points: Vec<ErrorPoint>| {
            let path = dir.path().join(name);
            error_plot(
                &path,
                "t",
                "x",
                "y",
                (Scale::Linear, Scale::Linear),
                &[curve(points)],
                None,
            )
            .unwrap();
            let svg = std::fs::read_to_string(&path).unwrap();
            let doc = roxmltree::Document::parse(&svg).unwrap();
            let width = doc.root_element().attribute("width").unwrap().to_string();
            // Each text with its x: the legend's labels lie right of the axes (x > 800) or not.
            let texts: Vec<(String, f64)> = doc
                .descendants()
                .filter(|n| n.has_tag_name("text"))
                .filter_map(|n| {
                    let x = n.attribute("x")?.parse().ok()?;
                    Some((n.text()?.trim().to_string(), x))
                })
                .collect();
            (width, texts)
        };
        let corners = vec![
            point(1.0, 1.0),
            point(1.0, 10.0),
            point(10.0, 1.0),
            point(10.0, 10.0),
        ];
        let (width, texts) = draw("corners.svg", corners);
        assert_eq!(width, "1120");
        for label in [
            "flow = test",
            "our fit",
            "thin bar with caps: binomial error",
        ] {
            assert!(
                texts.iter().any(|(t, x)| t == label && *x > 800.0),
                "{label} not beside the axes: {texts:?}"
            );
        }
        let diagonal = vec![point(1.0, 1.0), point(5.0, 5.0), point(10.0, 10.0)];
        let (width, texts) = draw("diagonal.svg", diagonal);
        assert_eq!(width, "820");
        assert!(texts.iter().any(|(t, x)| t == "flow = test" && *x < 800.0));
    }
}
