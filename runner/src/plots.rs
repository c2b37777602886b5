//! SVG figures for reports (plotters, SVG backend only).
//!
//! Text: plotters' SVG backend writes `<text>` elements itself and, without its `ttf` feature,
//! sizes labels with a built-in estimate (`style::font::naive`), so no system font or font-kit
//! is needed; the viewer picks a sans-serif font. Logarithmic axes are drawn by plotting
//! log10 of the data on a linear axis with tick labels formatted back to values, which keeps
//! one code path for lin/log and handles data spanning decades.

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

type DrawResult = Result<(), Box<dyn std::error::Error>>;

fn finish(path: &Path, result: DrawResult) -> Result<(), PlotError> {
    result.map_err(|e| PlotError {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Writes the data of a figure as CSV beside its SVG (`<name>.csv`), so that it can be replotted
/// with numpy or pandas. Strings are always quoted; numbers use Rust's shortest round-trip form.
fn write_csv(svg: &Path, header: &[&str], rows: &[Vec<Cell>]) -> Result<(), PlotError> {
    let mut text = header.join(",");
    text.push('\n');
    for row in rows {
        let cells: Vec<String> = row
            .iter()
            .map(|c| match c {
                Cell::Text(s) => format!("\"{}\"", s.replace('"', "\"\"")),
                Cell::Num(v) if v.is_finite() => format!("{v}"),
                Cell::Num(_) => String::new(),
            })
            .collect();
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    let path = svg.with_extension("csv");
    std::fs::write(&path, text).map_err(|e| PlotError {
        path,
        message: e.to_string(),
    })
}

enum Cell {
    Text(String),
    Num(f64),
}

fn text(s: &str) -> Cell {
    Cell::Text(s.to_string())
}

/// Axis scale.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    Linear,
    Log,
}

impl Scale {
    fn map(self, v: f64) -> Option<f64> {
        match self {
            Scale::Linear => v.is_finite().then_some(v),
            Scale::Log => (v.is_finite() && v > 0.0).then(|| v.log10()),
        }
    }
    fn label(self, v: f64) -> String {
        match self {
            Scale::Linear => short_number(v),
            Scale::Log => decade_label(v),
        }
    }
    /// Log axes span whole decades, so that their ticks fall on powers of ten; returns the
    /// range and the number of labels to ask for.
    fn axis(self, (lo, hi): (f64, f64)) -> (f64, f64, usize) {
        match self {
            Scale::Linear => (lo, hi, 8),
            Scale::Log => {
                let (a, b) = (lo.floor(), hi.ceil().max(lo.floor() + 1.0));
                (a, b, ((b - a) as usize + 1).min(12))
            }
        }
    }
}

/// One axis of a lin/log chart: its description, scale, range (in mapped units) and labels.
struct ScaledAxis<'a> {
    desc: &'a str,
    scale: Scale,
    range: (f64, f64),
    labels: usize,
}

impl<'a> ScaledAxis<'a> {
    fn new(desc: &'a str, scale: Scale, range: (f64, f64), labels: usize) -> Self {
        Self {
            desc,
            scale,
            range,
            labels,
        }
    }
}

/// A chart with two f64 axes.
type XyChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The titled frame of the error-bar and line plots: axes, tick labels in data units, no
/// light grid lines. `x_label_area` is the height (px) under the x axis.
fn scaled_chart<'a, DB: DrawingBackend + 'a>(
    area: &'a DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x_label_area: u32,
    x: ScaledAxis,
    y: ScaledAxis,
) -> Result<XyChart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(x_label_area)
        .y_label_area_size(70)
        .build_cartesian_2d(x.range.0..x.range.1, y.range.0..y.range.1)?;
    chart
        .configure_mesh()
        .x_desc(x.desc)
        .y_desc(y.desc)
        .x_labels(x.labels)
        .y_labels(y.labels)
        .axis_desc_style(("sans-serif", 18))
        .x_label_formatter(&|v| x.scale.label(*v))
        .y_label_formatter(&|v| y.scale.label(*v))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    Ok(chart)
}

/// `10⁻³` at integer exponents; empty between decades (log axes are labelled by decade only).
pub fn decade_label(exponent: f64) -> String {
    if (exponent - exponent.round()).abs() > 1e-9 {
        return String::new();
    }
    let k = exponent.round() as i64;
    if k == 0 {
        return "1".into();
    }
    let digits: String = k
        .to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'][d as usize - '0' as usize],
        })
        .collect();
    format!("10{digits}")
}

use crate::format::short_number;

/// Padded range of the mapped values (never empty).
fn range(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        let w = if lo.abs() > 0.0 { lo.abs() * 0.1 } else { 0.5 };
        return (lo - w, hi + w);
    }
    let w = (hi - lo) * pad;
    (lo - w, hi + w)
}

const PALETTE_SIZE: usize = 9;

fn palette(i: usize) -> RGBColor {
    const COLOURS: [RGBColor; PALETTE_SIZE] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(23, 190, 207),
        RGBColor(188, 189, 34),
    ];
    COLOURS[i % COLOURS.len()]
}

/// One data point with two error bars.
#[derive(Clone, Debug, PartialEq)]
pub struct ErrorPoint {
    pub x: f64,
    pub y: f64,
    /// Drawn thin with caps (e.g. the binomial error).
    pub thin_error: f64,
    /// Drawn thick without caps (e.g. the correlation-aware error).
    pub thick_error: f64,
    /// Where nothing was seen (y = 0): an upper bound, drawn as a hollow downward triangle.
    pub upper_bound: Option<f64>,
    /// Written beside the marker (a flow's name in Favier Fig. 4); empty for none.
    pub tag: String,
}

/// A labelled set of points with an optional smooth curve (a fit), dashed, and an optional
/// reference curve (the paper's law), dotted; each line has its own legend entry.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Curve {
    pub label: String,
    pub points: Vec<ErrorPoint>,
    pub fit: Option<Vec<(f64, f64)>>,
    /// Legend text of the fit line.
    pub fit_label: String,
    pub reference: Option<Vec<(f64, f64)>>,
    pub reference_label: String,
}

/// Points with two error bars and fit curves. Points that the scale cannot show (y ≤ 0 on a
/// log axis) are left out; lower error bars that would cross zero on a log axis are clipped at
/// the axis floor and marked there with a downward triangle (explained in the legend).
pub fn error_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    (x_scale, y_scale): (Scale, Scale),
    curves: &[Curve],
) -> Result<(), PlotError> {
    let mut rows = Vec::new();
    for c in curves {
        for p in &c.points {
            rows.push(vec![
                text(&c.label),
                text("point"),
                Cell::Num(p.x),
                Cell::Num(p.y),
                Cell::Num(p.thin_error),
                Cell::Num(p.thick_error),
                Cell::Num(p.upper_bound.unwrap_or(f64::NAN)),
            ]);
        }
        for (kind, line) in [("fit", &c.fit), ("paper", &c.reference)] {
            for &(x, y) in line.iter().flatten() {
                let nan = Cell::Num(f64::NAN);
                rows.push(vec![
                    text(&c.label),
                    text(kind),
                    Cell::Num(x),
                    Cell::Num(y),
                    nan,
                    Cell::Num(f64::NAN),
                    Cell::Num(f64::NAN),
                ]);
            }
        }
    }
    write_csv(
        path,
        &[
            "series",
            "kind",
            x_label,
            y_label,
            "binomial_error",
            "honest_error",
            "upper_bound_95",
        ],
        &rows,
    )?;
    finish(
        path,
        draw_error_plot(path, title, x_label, y_label, x_scale, y_scale, curves),
    )
}

/// A filled downward triangle whose tip is at `$at` (a lower bar clipped at the axis).
macro_rules! floor_marker {
    ($at:expr) => {
        EmptyElement::at($at) + Polygon::new(vec![(-5, -10), (5, -10), (0, 0)], BLACK.filled())
    };
}

fn draw_error_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    xs: Scale,
    ys: Scale,
    curves: &[Curve],
) -> DrawResult {
    let visible = |p: &ErrorPoint| xs.map(p.x).is_some() && ys.map(p.y).is_some();
    let bounded = |p: &ErrorPoint| {
        p.upper_bound
            .filter(|_| !visible(p))
            .and_then(|b| Some((xs.map(p.x)?, ys.map(b)?)))
    };
    let (x0, x1) = range(
        curves.iter().flat_map(|c| {
            c.points
                .iter()
                .filter(|p| visible(p) || bounded(p).is_some())
                .filter_map(|p| xs.map(p.x))
        }),
        0.06,
    );
    let y_floor = curves
        .iter()
        .flat_map(|c| c.points.iter())
        .filter(|p| p.y > 0.0)
        .map(|p| p.y)
        .fold(f64::INFINITY, f64::min)
        / 3.0;
    let y_lo = |p: &ErrorPoint| {
        let lo = p.y - p.thin_error.max(p.thick_error);
        if ys == Scale::Log && lo <= 0.0 {
            y_floor
        } else {
            lo
        }
    };
    let (y0, y1) = range(
        curves.iter().flat_map(|c| {
            c.points
                .iter()
                .filter(|p| visible(p))
                .flat_map(|p| {
                    [
                        ys.map(y_lo(p)),
                        ys.map(p.y + p.thin_error.max(p.thick_error)),
                    ]
                })
                .flatten()
                .chain(c.points.iter().filter_map(|p| bounded(p).map(|b| b.1)))
        }),
        0.06,
    );
    let (x0, x1, nx) = xs.axis((x0, x1));
    let (y0, y1, ny) = ys.axis((y0, y1));
    // A legend in a corner that holds data would hide points: then it goes in a column beside
    // the axes (plotters clamps its own legend to the plotting area, so that one is drawn here).
    let (corner, covered) = emptiest_corner(
        &curve_marks(curves, |x, y| Some((xs.map(x)?, ys.map(y)?))),
        (x0, x1, y0, y1),
    );
    let beside = covered > 0;
    let root = SVGBackend::new(path, (if beside { 1120 } else { 820 }, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let (plot_area, legend_area) = root.split_horizontally(if beside { 800 } else { 820 });
    let mut legend: Vec<(Glyph, RGBColor, String)> = Vec::new();
    let mut chart = scaled_chart(
        &plot_area,
        title,
        50,
        ScaledAxis::new(x_label, xs, (x0, x1), nx),
        ScaledAxis::new(y_label, ys, (y0, y1), ny),
    )?;
    // Lower bars that reach P ≤ 0 on a log axis end at the axis itself (its bottom, y0, after
    // rounding to a decade), where their marker is drawn: not at the smallest P / 3, which
    // can lie a decade above the axis.
    let floor = (ys == Scale::Log).then_some(y0);
    let mut clipped_any = false;
    let mut bound_any = false;
    let mut bars_any = false;
    for (i, curve) in curves.iter().enumerate() {
        let colour = palette(i);
        let pts: Vec<(f64, f64)> = curve
            .points
            .iter()
            .filter(|p| visible(p))
            .filter_map(|p| Some((xs.map(p.x)?, ys.map(p.y)?)))
            .collect();
        chart
            .draw_series(
                pts.iter()
                    .map(|&(x, y)| Circle::new((x, y), 4, colour.filled())),
            )?
            .label(curve.label.clone())
            .legend(move |at| Glyph::Marker.at(colour, at));
        legend.push((Glyph::Marker, colour, curve.label.clone()));
        // Tags to the right of their markers, at the point or, without one, its bound.
        chart.draw_series(
            curve
                .points
                .iter()
                .filter(|p| !p.tag.is_empty())
                .filter_map(|p| {
                    let y = if p.y > 0.0 { p.y } else { p.upper_bound? };
                    Some(
                        EmptyElement::at((xs.map(p.x)?, ys.map(y)?))
                            + Text::new(p.tag.clone(), (7, -13), ("sans-serif", 12).into_font()),
                    )
                }),
        )?;
        let cap = (x1 - x0) * 0.006;
        for b in curve.points.iter().filter_map(bounded) {
            bound_any = true;
            chart.draw_series(std::iter::once(
                EmptyElement::at(b)
                    + PathElement::new(
                        vec![(-5, -4), (5, -4), (0, 5), (-5, -4)],
                        colour.stroke_width(2),
                    ),
            ))?;
        }
        for p in curve.points.iter().filter(|p| visible(p)) {
            let (Some(x), Some(top)) = (xs.map(p.x), ys.map(p.y + p.thick_error)) else {
                continue;
            };
            bars_any |= p.thin_error > 0.0 || p.thick_error > 0.0;
            let lowest = p.y - p.thin_error.max(p.thick_error);
            let clip = |v: f64| match floor {
                Some(f) => ys.map(v).map_or(f, |m| m.max(f)),
                None => v,
            };
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(x, clip(p.y - p.thick_error)), (x, top)],
                colour.stroke_width(3),
            )))?;
            if let Some(t) = ys.map(p.y + p.thin_error) {
                let b = clip(p.y - p.thin_error);
                chart.draw_series(capped_bar(x, b, t, cap, BLACK.stroke_width(1)))?;
            }
            if let (Some(f), true) = (floor, lowest <= 0.0) {
                clipped_any = true;
                chart.draw_series(std::iter::once(floor_marker!((x, f))))?;
            }
        }
        let to_line = |v: &[(f64, f64)]| -> Vec<(f64, f64)> {
            v.iter()
                .filter_map(|&(x, y)| Some((xs.map(x)?, ys.map(y)?)))
                .filter(|&(x, y)| x >= x0 && x <= x1 && y >= y0 && y <= y1)
                .collect()
        };
        if let Some(fit) = &curve.fit {
            legend.push((Glyph::Fit, colour, curve.fit_label.clone()));
            chart
                .draw_series(DashedLineSeries::new(
                    to_line(fit),
                    6,
                    4,
                    colour.stroke_width(2),
                ))?
                .label(curve.fit_label.clone())
                .legend(move |at| Glyph::Fit.at(colour, at));
        }
        if let Some(reference) = &curve.reference {
            legend.push((Glyph::Reference, colour, curve.reference_label.clone()));
            chart
                .draw_series(DashedLineSeries::new(
                    to_line(reference),
                    2,
                    4,
                    colour.stroke_width(2),
                ))?
                .label(curve.reference_label.clone())
                .legend(move |at| Glyph::Reference.at(colour, at));
        }
    }
    let notes = [
        (
            bars_any,
            Glyph::ThinBar,
            BLACK,
            "thin bar with caps: binomial error",
        ),
        (
            bars_any,
            Glyph::ThickBar,
            RGBColor(90, 90, 90),
            "thick bar: error with sample correlation",
        ),
        (
            bound_any,
            Glyph::Bound,
            BLACK,
            "no knotted sample: 95 % upper bound 3/n",
        ),
        (
            clipped_any,
            Glyph::Floor,
            BLACK,
            "lower bar reaches P = 0, clipped at the axis",
        ),
    ];
    let notes = notes
        .into_iter()
        .filter(|n| n.0)
        .map(|(_, g, c, l)| (g, c, l));
    if beside {
        legend.extend(notes.map(|(g, c, l)| (g, c, l.to_string())));
        draw_glyph_legend(&legend_area, &legend)?;
        root.present()?;
        return Ok(());
    }
    for (glyph, colour, label) in notes {
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label(label)
            .legend(move |at| glyph.at(colour, at));
    }
    chart
        .configure_series_labels()
        .position(corner)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

/// A vertical error bar from `lo` to `hi` at `x` with caps of half-width `cap`.
fn capped_bar(
    x: f64,
    lo: f64,
    hi: f64,
    cap: f64,
    style: ShapeStyle,
) -> [PathElement<(f64, f64)>; 3] {
    [
        PathElement::new(vec![(x, lo), (x, hi)], style),
        PathElement::new(vec![(x - cap, hi), (x + cap, hi)], style),
        PathElement::new(vec![(x - cap, lo), (x + cap, lo)], style),
    ]
}

/// Keeps the legend off the data: the corner (a box of 45 % of the width and 40 % of the
/// height) that the fewest of `marks` (points and error-bar ends, in the axes' coordinates)
/// fall in, with that number; of equals, upper right, lower right, upper left, lower left.
fn emptiest_corner(
    marks: &[(f64, f64)],
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> (SeriesLabelPosition, usize) {
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let inside = |&(x, y): &(f64, f64), right: bool, top: bool| {
        let (fx, fy) = ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0));
        (if right { fx > 0.55 } else { fx < 0.45 }) && (if top { fy > 0.6 } else { fy < 0.4 })
    };
    corners
        .into_iter()
        .map(|(corner, right, top)| {
            let count = marks.iter().filter(|m| inside(m, right, top)).count();
            (corner, count)
        })
        .min_by_key(|&(_, count)| count)
        .unwrap_or((SeriesLabelPosition::UpperRight, 0))
}

/// The marks of error-plot curves that a legend should not cover, mapped by `at`.
fn curve_marks(curves: &[Curve], at: impl Fn(f64, f64) -> Option<(f64, f64)>) -> Vec<(f64, f64)> {
    curves
        .iter()
        .flat_map(|c| &c.points)
        .flat_map(|p| {
            let e = p.thin_error.max(p.thick_error);
            [p.y, p.y + e, p.y - e].map(|y| at(p.x, y))
        })
        .flatten()
        .collect()
}

/// A labelled polyline.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// Binomial error bars, one per point; empty for none.
    pub errors: Vec<f64>,
    /// A histogram's bin width: the line breaks where bins are missing (empty bins of a PDF on
    /// a log axis), rather than drawing a plateau across them. `None`: one unbroken line.
    pub bin_width: Option<f64>,
}

/// Lines with markers, and an optional labelled vertical marker line (e.g. a bound).
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    (x_scale, y_scale): (Scale, Scale),
    lines: &[Line],
    vertical: Option<(f64, &str)>,
) -> Result<(), PlotError> {
    let with_errors = lines.iter().any(|l| !l.errors.is_empty());
    let rows: Vec<Vec<Cell>> = lines
        .iter()
        .flat_map(|l| {
            l.points.iter().enumerate().map(move |(i, &(x, y))| {
                let mut row = vec![text(&l.label), Cell::Num(x), Cell::Num(y)];
                if with_errors {
                    row.push(l.errors.get(i).map_or_else(|| text(""), |&e| Cell::Num(e)));
                }
                row
            })
        })
        .collect();
    let mut header = vec!["series", x_label, y_label];
    if with_errors {
        header.push("binomial_error");
    }
    write_csv(path, &header, &rows)?;
    finish(
        path,
        draw_line_plot(
            path, title, x_label, y_label, x_scale, y_scale, lines, vertical,
        ),
    )
}

#[allow(clippy::too_many_arguments)]
fn draw_line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    xs: Scale,
    ys: Scale,
    lines: &[Line],
    vertical: Option<(f64, &str)>,
) -> DrawResult {
    let mapped: Vec<Vec<(f64, f64)>> = lines
        .iter()
        .map(|l| {
            l.points
                .iter()
                .filter_map(|&(x, y)| Some((xs.map(x)?, ys.map(y)?)))
                .collect()
        })
        .collect();
    let vx = vertical.and_then(|(v, _)| xs.map(v));
    let (x0, x1, nx) = xs.axis(range(mapped.iter().flatten().map(|p| p.0).chain(vx), 0.05));
    let (y0, y1, ny) = ys.axis(range(mapped.iter().flatten().map(|p| p.1), 0.08));
    // A long legend (Fig. 3b has a line per crossing number) goes in a column of its own, to
    // the right of the axes, where it covers nothing.
    let outside = lines.len() + usize::from(vertical.is_some()) > 6;
    let root = SVGBackend::new(path, (if outside { 1050 } else { 820 }, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let (plot_area, legend_area) = root.split_horizontally(if outside { 800 } else { 820 });
    let mut chart = scaled_chart(
        &plot_area,
        title,
        45,
        ScaledAxis::new(x_label, xs, (x0, x1), nx),
        ScaledAxis::new(y_label, ys, (y0, y1), ny),
    )?;
    let cap = (x1 - x0) * 0.006;
    for (i, (line, pts)) in lines.iter().zip(&mapped).enumerate() {
        let colour = palette(i);
        // Past the palette's colours, lines are dashed, so that no two look alike.
        // Runs of consecutive bins (or the whole line), each drawn on its own.
        let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
        let mut last_x: Option<f64> = None;
        for (&(x, _), &m) in line
            .points
            .iter()
            .filter(|&&(x, y)| xs.map(x).is_some() && ys.map(y).is_some())
            .zip(pts)
        {
            let gap = matches!((last_x, line.bin_width), (Some(l), Some(w)) if x - l > 1.5 * w);
            if gap || runs.is_empty() {
                runs.push(Vec::new());
            }
            runs.last_mut().expect("pushed").push(m);
            last_x = Some(x);
        }
        for run in runs.iter().skip(1) {
            if i < PALETTE_SIZE {
                chart.draw_series(LineSeries::new(run.clone(), colour.stroke_width(2)))?;
            } else {
                chart.draw_series(DashedLineSeries::new(
                    run.clone(),
                    6,
                    4,
                    colour.stroke_width(2),
                ))?;
            }
        }
        let first = runs.first().cloned().unwrap_or_default();
        if i < PALETTE_SIZE {
            chart
                .draw_series(LineSeries::new(first, colour.stroke_width(2)))?
                .label(line.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        } else {
            chart
                .draw_series(DashedLineSeries::new(first, 6, 4, colour.stroke_width(2)))?
                .label(line.label.clone())
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (7, 0)], colour.stroke_width(2))
                        + PathElement::new(vec![(12, 0), (19, 0)], colour.stroke_width(2))
                });
        }
        chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, colour.filled())))?;
        for (&(x, y), &e) in line.points.iter().zip(&line.errors) {
            let (Some(mx), Some(lo), Some(hi)) =
                (xs.map(x), ys.map((y - e).max(0.0)), ys.map(y + e))
            else {
                continue;
            };
            chart.draw_series(capped_bar(mx, lo, hi, cap, colour.stroke_width(1)))?;
        }
    }
    if lines.iter().any(|l| !l.errors.is_empty()) {
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label("bars with caps: binomial error (as the paper's)")
            .legend(|(x, y)| PathElement::new(vec![(x + 10, y - 6), (x + 10, y + 6)], BLACK));
    }
    if let (Some(x), Some((_, label))) = (vx, vertical) {
        chart
            .draw_series(DashedLineSeries::new(
                vec![(x, y0), (x, y1)],
                4,
                4,
                BLACK.stroke_width(1),
            ))?
            .label(label.to_string())
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    }
    if outside {
        draw_side_legend(&legend_area, lines, vertical.map(|(_, l)| l))?;
        root.present()?;
        return Ok(());
    }
    // Lines run between their markers: sample them too, so that the legend avoids the lines.
    let marks: Vec<(f64, f64)> = mapped
        .iter()
        .flat_map(|pts| {
            pts.windows(2)
                .flat_map(|w| {
                    (0..=8).map(move |k| {
                        let t = k as f64 / 8.0;
                        (
                            w[0].0 + t * (w[1].0 - w[0].0),
                            w[0].1 + t * (w[1].1 - w[0].1),
                        )
                    })
                })
                .chain(pts.iter().copied())
                .collect::<Vec<_>>()
        })
        .collect();
    chart
        .configure_series_labels()
        .position(emptiest_corner(&marks, (x0, x1, y0, y1)).0)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}

/// What a legend row of an error plot shows beside its label.
#[derive(Clone, Copy, Debug)]
enum Glyph {
    /// A curve's point marker.
    Marker,
    /// Our fit: dashes.
    Fit,
    /// The paper's law: dots.
    Reference,
    ThinBar,
    ThickBar,
    /// The open triangle of a point without knots.
    Bound,
    /// The filled triangle of a lower bar clipped at the axis.
    Floor,
}

impl Glyph {
    /// The glyph in `colour` with its left end at `at` (where plotters puts legend glyphs).
    fn at(self, colour: RGBColor, at: (i32, i32)) -> GlyphElement {
        GlyphElement {
            glyph: self,
            colour,
            at,
        }
    }
}

/// One glyph as one plotters element, so that the legend inside the axes (plotters' series
/// labels, which take one element type per closure) and the column beside them draw the
/// same shapes from one definition.
struct GlyphElement {
    glyph: Glyph,
    colour: RGBColor,
    at: (i32, i32),
}

impl<'a> plotters::element::PointCollection<'a, (i32, i32)> for &'a GlyphElement {
    type Point = &'a (i32, i32);
    type IntoIter = std::iter::Once<&'a (i32, i32)>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<DB: DrawingBackend> plotters::element::Drawable<DB> for GlyphElement {
    fn draw<I: Iterator<Item = (i32, i32)>>(
        &self,
        mut at: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), plotters_backend::DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = at.next() else {
            return Ok(());
        };
        let colour = self.colour;
        let mut path = |points: &[(i32, i32)], style: ShapeStyle| {
            backend.draw_path(points.iter().map(|&(dx, dy)| (x + dx, y + dy)), &style)
        };
        let thin = colour.stroke_width(1);
        let thick = colour.stroke_width(2);
        match self.glyph {
            Glyph::Marker => {
                return backend.draw_circle((x + 10, y), 4, &colour.filled(), true);
            }
            Glyph::Fit => {
                path(&[(0, 0), (7, 0)], thick)?;
                path(&[(12, 0), (19, 0)], thick)?;
            }
            Glyph::Reference => {
                for (a, b) in [(0, 2), (6, 8), (12, 14), (18, 20)] {
                    path(&[(a, 0), (b, 0)], thick)?;
                }
            }
            Glyph::ThinBar => path(&[(10, -6), (10, 6)], thin)?,
            Glyph::ThickBar => path(&[(10, -6), (10, 6)], colour.stroke_width(3))?,
            Glyph::Bound => path(&[(5, -4), (15, -4), (10, 5), (5, -4)], thick)?,
            Glyph::Floor => {
                // The floor marker's triangle, tip at (x + 10, y + 5).
                let tip = (x + 10, y + 5);
                return backend.fill_polygon(
                    [(-5, -10), (5, -10), (0, 0)].map(|(dx, dy)| (tip.0 + dx, tip.1 + dy)),
                    &colour.filled().color.to_backend_color(),
                );
            }
        }
        Ok(())
    }
}

/// An error plot's legend in its own column beside the axes, one row per entry.
fn draw_glyph_legend(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    entries: &[(Glyph, RGBColor, String)],
) -> DrawResult {
    let font = ("sans-serif", 13).into_font();
    for (k, (glyph, colour, label)) in entries.iter().enumerate() {
        let y = 70 + 20 * k as i32;
        area.draw(&glyph.at(*colour, (8, y)))?;
        area.draw(&Text::new(label.clone(), (40, y - 7), font.clone()))?;
    }
    Ok(())
}

/// The legend of [`draw_line_plot`] in its own column: one row per line (solid for the
/// palette's first cycle, dashed after it), then the error bars and the vertical marker.
fn draw_side_legend(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    lines: &[Line],
    vertical: Option<&str>,
) -> DrawResult {
    let font = ("sans-serif", 13).into_font();
    let row = |k: usize| 70 + 20 * k as i32;
    for (k, line) in lines.iter().enumerate() {
        let colour = palette(k);
        let y = row(k);
        if k < PALETTE_SIZE {
            area.draw(&PathElement::new(
                vec![(8, y), (32, y)],
                colour.stroke_width(2),
            ))?;
            area.draw(&Circle::new((20, y), 3, colour.filled()))?;
        } else {
            // Dashes only: a marker would hide the gaps that tell this line from solid ones.
            for (a, b) in [(6, 11), (16, 22), (27, 32)] {
                area.draw(&PathElement::new(
                    vec![(a, y), (b, y)],
                    colour.stroke_width(2),
                ))?;
            }
        }
        area.draw(&Text::new(line.label.clone(), (40, y - 7), font.clone()))?;
    }
    let mut k = lines.len();
    if lines.iter().any(|l| !l.errors.is_empty()) {
        let y = row(k);
        area.draw(&PathElement::new(vec![(20, y - 6), (20, y + 6)], BLACK))?;
        area.draw(&Text::new(
            "binomial error (as the paper's)",
            (40, y - 7),
            font.clone(),
        ))?;
        k += 1;
    }
    if let Some(label) = vertical {
        let y = row(k);
        area.draw(&PathElement::new(vec![(8, y), (32, y)], BLACK))?;
        area.draw(&Text::new(label.to_string(), (40, y - 7), font))?;
    }
    Ok(())
}

/// One bar of a bar chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Bar {
    pub label: String,
    pub value: f64,
    pub error: f64,
    /// Samples behind the bar (the CSV's `samples` column; empty when not given).
    pub samples: Option<usize>,
    /// Text drawn above the bar, one line per word (e.g. an unknotting number and n).
    pub annotation: Option<String>,
    /// Bars with the same group share a colour (e.g. a crossing number).
    pub group: usize,
    /// False: listed in the CSV and summed into its `others` row, but not drawn (more bars
    /// than can be labelled legibly).
    pub drawn: bool,
}

/// Vertical bars with error bars and annotations; only the `drawn` bars appear in the SVG.
/// The CSV lists every bar in the order given, with a `status` column, and, when some are
/// left out, a last row `others` that sums their samples.
pub fn bar_chart(path: &Path, title: &str, y_label: &str, bars: &[Bar]) -> Result<(), PlotError> {
    let status = |b: &Bar| {
        if b.drawn {
            "drawn"
        } else {
            "pooled into others"
        }
    };
    let mut rows: Vec<Vec<Cell>> = bars
        .iter()
        .map(|b| {
            vec![
                text(&b.label),
                Cell::Num(b.group as f64),
                Cell::Num(b.value),
                Cell::Num(b.error),
                Cell::Num(b.samples.map_or(f64::NAN, |n| n as f64)),
                text(b.annotation.as_deref().unwrap_or("")),
                text(status(b)),
            ]
        })
        .collect();
    let pooled: Vec<&Bar> = bars.iter().filter(|b| !b.drawn).collect();
    if !pooled.is_empty() {
        let samples: Option<usize> = pooled.iter().map(|b| b.samples).sum();
        rows.push(vec![
            text("others"),
            Cell::Num(f64::NAN),
            Cell::Num(f64::NAN),
            Cell::Num(f64::NAN),
            Cell::Num(samples.map_or(f64::NAN, |n| n as f64)),
            text(&format!("{} rows pooled, not drawn", pooled.len())),
            text("others: sum of the pooled rows"),
        ]);
    }
    write_csv(
        path,
        &[
            "label",
            "group",
            y_label,
            "error",
            "samples",
            "annotation",
            "status",
        ],
        &rows,
    )?;
    let drawn: Vec<Bar> = bars.iter().filter(|b| b.drawn).cloned().collect();
    finish(path, draw_bar_chart(path, title, y_label, &drawn))
}

fn draw_bar_chart(path: &Path, title: &str, y_label: &str, bars: &[Bar]) -> DrawResult {
    let n = bars.len().max(1);
    let lines = bars
        .iter()
        .map(|b| b.annotation.as_deref().map_or(0, |a| a.split(' ').count()))
        .max()
        .unwrap_or(0);
    // Room above the tallest bar for its annotation lines (about 4 % of the axis each).
    let top = bars
        .iter()
        .map(|b| b.value + if b.error.is_finite() { b.error } else { 0.0 })
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max)
        .max(1e-12)
        * (1.1 + 0.05 * lines as f64);
    // About 52 px a bar: a label such as `10_132` or `n=12345` in 12 px type is ~45 px wide.
    let width = (100 + 52 * n as u32).clamp(600, 1800);
    let root = SVGBackend::new(path, (width, 520)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(60)
        .y_label_area_size(70)
        .build_cartesian_2d((0..n.max(2) - 1).into_segmented(), 0.0..top)?;
    let labels: Vec<String> = bars.iter().map(|b| b.label.clone()).collect();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .y_desc(y_label)
        .x_labels(n)
        .x_label_formatter(&|v| match v {
            SegmentValue::CenterOf(i) | SegmentValue::Exact(i) => {
                labels.get(*i).cloned().unwrap_or_default()
            }
            SegmentValue::Last => String::new(),
        })
        .x_label_style(("sans-serif", 12))
        .y_label_formatter(&|v| short_number(*v))
        .draw()?;
    for (i, bar) in bars.iter().enumerate() {
        let colour = palette(bar.group);
        let value = if bar.value.is_finite() {
            bar.value
        } else {
            0.0
        };
        let mut rect = Rectangle::new(
            [
                (SegmentValue::Exact(i), 0.0),
                (SegmentValue::Exact(i + 1), value),
            ],
            colour.mix(0.8).filled(),
        );
        rect.set_margin(0, 0, 4, 4);
        chart.draw_series(std::iter::once(rect))?;
        if bar.error.is_finite() && bar.error > 0.0 {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![
                    (SegmentValue::CenterOf(i), (value - bar.error).max(0.0)),
                    (SegmentValue::CenterOf(i), value + bar.error),
                ],
                BLACK.stroke_width(1),
            )))?;
        }
        if let Some(text) = &bar.annotation {
            let base = value
                + if bar.error.is_finite() {
                    bar.error
                } else {
                    0.0
                }
                + top * 0.01;
            // One word a line, the last word lowest, so that narrow bars do not overlap.
            for (k, word) in text.split(' ').rev().enumerate() {
                chart.draw_series(std::iter::once(Text::new(
                    word.to_string(),
                    (SegmentValue::CenterOf(i), base + top * 0.045 * k as f64),
                    ("sans-serif", 12).into_font().color(&BLACK).pos(
                        plotters::style::text_anchor::Pos::new(
                            plotters::style::text_anchor::HPos::Center,
                            plotters::style::text_anchor::VPos::Bottom,
                        ),
                    ),
                )))?;
            }
        }
    }
    root.present()?;
    Ok(())
}

/// Knotted portion of one sample, as arc-length bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KnottedSpan {
    pub time: f64,
    pub duration: f64,
    pub s_start: f64,
    pub s_end: f64,
}

/// Arc length along the fiber versus time, knotted portions in red (Favier Fig. 1b).
pub fn kymograph(
    path: &Path,
    title: &str,
    (t0, t1): (f64, f64),
    length: f64,
    spans: &[KnottedSpan],
    marks: &[f64],
) -> Result<(), PlotError> {
    let mut rows: Vec<Vec<Cell>> = spans
        .iter()
        .map(|s| {
            vec![
                text("knotted"),
                Cell::Num(s.time),
                Cell::Num(s.duration),
                Cell::Num(s.s_start),
                Cell::Num(s.s_end),
            ]
        })
        .collect();
    rows.extend(marks.iter().map(|&m| {
        vec![
            text("conformation"),
            Cell::Num(m),
            Cell::Num(0.0),
            Cell::Num(0.0),
            Cell::Num(length),
        ]
    }));
    write_csv(path, &["kind", "t", "duration", "s_start", "s_end"], &rows)?;
    finish(
        path,
        draw_kymograph(path, title, (t0, t1), length, spans, marks),
    )
}

fn draw_kymograph(
    path: &Path,
    title: &str,
    (t0, t1): (f64, f64),
    length: f64,
    spans: &[KnottedSpan],
    marks: &[f64],
) -> DrawResult {
    let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
    let root = SVGBackend::new(path, (900, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart: XyChart<_> = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(t0..t1, 0.0..length)?;
    chart
        .configure_mesh()
        .x_desc("t (turnover times)")
        .y_desc("s (arc length)")
        .axis_desc_style(("sans-serif", 18))
        .x_label_formatter(&|v| short_number(*v))
        .y_label_formatter(&|v| short_number(*v))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    chart.draw_series(std::iter::once(Rectangle::new(
        [(t0, 0.0), (t1, length)],
        RGBColor(198, 219, 239).filled(),
    )))?;
    // Dotted verticals at the times of the conformations shown (as Favier Fig. 1b), drawn under
    // the knotted portions: the conformations are chosen at knotted times, and a line on top
    // hid the episode it marks.
    for &m in marks.iter().filter(|m| (t0..=t1).contains(*m)) {
        chart.draw_series(DashedLineSeries::new(
            vec![(m, 0.0), (m, length)],
            2,
            4,
            RGBColor(60, 60, 60).stroke_width(1),
        ))?;
    }
    // A one-sample episode of a long run is a fraction of a pixel wide: drawn at least 2 px
    // wide, so that every knotted portion in the data (and at every marked time) can be seen.
    let width_px = chart.plotting_area().dim_in_pixel().0.max(1) as f64;
    let min_duration = 2.0 * (t1 - t0) / width_px;
    chart.draw_series(spans.iter().map(|s| {
        Rectangle::new(
            [
                (s.time, s.s_start),
                (s.time + s.duration.max(min_duration), s.s_end),
            ],
            RGBColor(214, 39, 40).filled(),
        )
    }))?;
    root.present()?;
    Ok(())
}

/// One conformation panel: 3D points and the knotted index range (inclusive).
#[derive(Clone, Debug, PartialEq)]
pub struct ConformationPanel {
    pub title: String,
    pub points: Vec<[f64; 3]>,
    pub knotted: Option<(usize, usize)>,
    /// False when the knots were not analysed: the CSV's `knotted` column is left empty
    /// rather than claiming 0.
    pub analysed: bool,
}

/// Conformations side by side, each centred on its centre of mass and projected on x–y; the
/// depth z sets shade and width (darker, thicker: larger z). Blue fiber, red knotted portion
/// (Favier Figs. 1a, 3a).
pub fn conformations(
    path: &Path,
    title: &str,
    panels: &[ConformationPanel],
) -> Result<(), PlotError> {
    let rows: Vec<Vec<Cell>> = panels
        .iter()
        .flat_map(|p| {
            p.points.iter().enumerate().map(move |(i, x)| {
                let knotted = p.knotted.is_some_and(|(a, b)| a <= i && i <= b);
                vec![
                    text(&p.title),
                    Cell::Num(i as f64),
                    Cell::Num(x[0]),
                    Cell::Num(x[1]),
                    Cell::Num(x[2]),
                    Cell::Num(if p.analysed {
                        f64::from(u8::from(knotted))
                    } else {
                        f64::NAN
                    }),
                ]
            })
        })
        .collect();
    write_csv(path, &["panel", "index", "x", "y", "z", "knotted"], &rows)?;
    finish(path, draw_conformations(path, title, panels))
}

fn draw_conformations(path: &Path, title: &str, panels: &[ConformationPanel]) -> DrawResult {
    let k = panels.len().max(1);
    // At least 640 px, so that a single panel still shows the whole figure title; the panels
    // keep their 380 px, centred, so that x and y keep the same scale.
    let panels_width = 380 * k as u32;
    let width = panels_width.max(640);
    let root = SVGBackend::new(path, (width, 440)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 16))?;
    let side = (width - panels_width) / 2;
    let areas = root.margin(0, 0, side, side).split_evenly((1, k));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        let n = panel.points.len().max(1) as f64;
        let centre: [f64; 3] =
            std::array::from_fn(|c| panel.points.iter().map(|p| p[c]).sum::<f64>() / n);
        let pts: Vec<[f64; 3]> = panel
            .points
            .iter()
            .map(|p| std::array::from_fn(|c| p[c] - centre[c]))
            .collect();
        let (x0, x1) = range(pts.iter().map(|p| p[0]), 0.05);
        let (y0, y1) = range(pts.iter().map(|p| p[1]), 0.05);
        let (z0, z1) = range(pts.iter().map(|p| p[2]), 0.0);
        // Equal aspect: widen the narrower axis.
        let half = 0.5 * (x1 - x0).max(y1 - y0);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 14))
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(40)
            .build_cartesian_2d(cx - half..cx + half, cy - half..cy + half)?;
        chart
            .configure_mesh()
            .x_labels(4)
            .y_labels(4)
            .x_desc("x − x̄")
            .y_desc("y − ȳ")
            .x_label_formatter(&|v| short_number(*v))
            .y_label_formatter(&|v| short_number(*v))
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        let knotted = |i: usize| panel.knotted.is_some_and(|(a, b)| a <= i && i <= b);
        // Far segments first, so that near ones are drawn over them.
        let mut order: Vec<usize> = (0..pts.len().saturating_sub(1)).collect();
        order.sort_by(|&a, &b| (pts[a][2] + pts[a + 1][2]).total_cmp(&(pts[b][2] + pts[b + 1][2])));
        for i in order {
            let depth = ((0.5 * (pts[i][2] + pts[i + 1][2]) - z0) / (z1 - z0)).clamp(0.0, 1.0);
            let base = if knotted(i) && knotted(i + 1) {
                (214.0, 39.0, 40.0)
            } else {
                (31.0, 119.0, 180.0)
            };
            // Far: mixed towards white; near: full colour.
            let fade = 0.65 * (1.0 - depth);
            let mix = |c: f64| (c + (255.0 - c) * fade).round() as u8;
            let colour = RGBColor(mix(base.0), mix(base.1), mix(base.2));
            let width = 1 + (3.0 * depth).round() as u32;
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(pts[i][0], pts[i][1]), (pts[i + 1][0], pts[i + 1][1])],
                colour.stroke_width(width),
            )))?;
        }
    }
    root.present()?;
    Ok(())
}

/// A placeholder figure that says why the real one could not be drawn, so that every figure the
/// template lists exists.
pub fn message_figure(path: &Path, title: &str, message: &str) -> Result<(), PlotError> {
    let draw = || -> DrawResult {
        let root = SVGBackend::new(path, (700, 200)).into_drawing_area();
        root.fill(&WHITE)?;
        root.draw(&Text::new(
            title.to_string(),
            (20, 40),
            ("sans-serif", 20).into_font(),
        ))?;
        root.draw(&Text::new(
            message.to_string(),
            (20, 100),
            ("sans-serif", 15).into_font(),
        ))?;
        root.present()?;
        Ok(())
    };
    finish(path, draw())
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
            thick_error: e,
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
        error_plot(&path, "t", "λ", "P", (Scale::Linear, Scale::Log), &[curve]).unwrap();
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

    /// A legend in a corner with data hid points (fig2a at St = 0: flow 111 at Γ = 1e-4): where
    /// every corner holds data, the legend is drawn in a column beside the axes, every entry
    /// in it; with an empty corner it stays inside, in that corner, and the figure keeps its width.
    #[test]
    fn the_legend_moves_beside_the_axes_when_every_corner_holds_data() {
        let point = |x: f64, y: f64| ErrorPoint {
            x,
            y,
            thin_error: 0.05 * y,
            thick_error: 0.1 * y,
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
