//! Error plots: points with error bars, fitted and paper curves, on lin or log axes.

use super::*;

/// One data point with two error bars.
#[derive(Clone, Debug, PartialEq)]
pub struct ErrorPoint {
    pub x: f64,
    pub y: f64,
    /// Drawn thin with caps (e.g. the binomial error).
    pub thin_error: f64,
    /// Drawn thick without caps: the ends (low, high) of an interval in data units (e.g. the
    /// 95 % interval, which counts correlation and may be asymmetric about `y`).
    pub thick: (f64, f64),
    /// Where nothing was seen (y = 0): an upper bound, drawn as a hollow downward triangle.
    pub upper_bound: Option<f64>,
    /// Written beside the marker (a flow's name in Favier Fig. 4); empty for none.
    pub tag: String,
}

impl ErrorPoint {
    /// The lowest end of either bar.
    pub(super) fn lowest(&self) -> f64 {
        (self.y - self.thin_error).min(self.thick.0)
    }

    /// The highest end of either bar.
    pub(super) fn highest(&self) -> f64 {
        (self.y + self.thin_error).max(self.thick.1)
    }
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

/// Points with two error bars and fit curves, and an optional labelled vertical line (e.g.
/// the paper's r₀ = 1e-2). Points that the scale cannot show (y ≤ 0 on a log axis) are left
/// out; lower error bars that would cross zero (or fall below a third of the smallest point) on
/// a log axis are clipped at the axis floor and
/// marked there with a downward triangle (explained in the legend).
pub fn error_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    (x_scale, y_scale): (Scale, Scale),
    curves: &[Curve],
    vertical: Option<(f64, &str)>,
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
                Cell::Num(p.thick.0),
                Cell::Num(p.thick.1),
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
            "low_95",
            "high_95",
            "upper_bound_95",
        ],
        &rows,
    )?;
    finish(
        path,
        draw_error_plot(
            path,
            title,
            (x_label, y_label),
            (x_scale, y_scale),
            curves,
            vertical,
        ),
    )
}

/// Pixel offsets that set side by side the upper-bound triangles of different curves at the
/// same abscissa (equal n gives equal bounds, which would draw one triangle over another):
/// per curve, per point, 11 px apart, centred on the abscissa.
fn bound_offsets(curves: &[Curve], bounded: impl Fn(&ErrorPoint) -> bool) -> Vec<Vec<i32>> {
    let xs: Vec<Vec<Option<f64>>> = curves
        .iter()
        .map(|c| c.points.iter().map(|p| bounded(p).then_some(p.x)).collect())
        .collect();
    xs.iter()
        .enumerate()
        .map(|(i, row)| {
            row.iter()
                .map(|x| {
                    let Some(x) = x else { return 0 };
                    let same: Vec<usize> = (0..xs.len())
                        .filter(|&j| xs[j].iter().flatten().any(|v| v == x))
                        .collect();
                    let k = same.iter().position(|&j| j == i).unwrap_or(0) as f64;
                    (11.0 * (k - (same.len() as f64 - 1.0) / 2.0)).round() as i32
                })
                .collect()
        })
        .collect()
}

/// The vertical marker line's colour (the paper's gray line at r₀ = 1e-2).
const GREY: RGBColor = RGBColor(150, 150, 150);

/// A filled downward triangle whose tip is at `$at` (a lower bar clipped at the axis).
macro_rules! floor_marker {
    ($at:expr) => {
        EmptyElement::at($at) + Polygon::new(vec![(-5, -10), (5, -10), (0, 0)], BLACK.filled())
    };
}

pub(super) fn draw_error_plot(
    path: &Path,
    title: &str,
    (x_label, y_label): (&str, &str),
    (xs, ys): (Scale, Scale),
    curves: &[Curve],
    vertical: Option<(f64, &str)>,
) -> DrawResult {
    let visible = |p: &ErrorPoint| xs.map(p.x).is_some() && ys.map(p.y).is_some();
    let bounded = |p: &ErrorPoint| {
        p.upper_bound
            .filter(|_| !visible(p))
            .and_then(|b| Some((xs.map(p.x)?, ys.map(b)?)))
    };
    let vx = vertical.and_then(|(v, _)| xs.map(v));
    let (x0, x1) = range(
        curves
            .iter()
            .flat_map(|c| {
                c.points
                    .iter()
                    .filter(|p| visible(p) || bounded(p).is_some())
                    .filter_map(|p| xs.map(p.x))
            })
            .chain(vx),
        0.06,
    );
    let offsets = bound_offsets(curves, |p| bounded(p).is_some());
    let y_floor = curves
        .iter()
        .flat_map(|c| c.points.iter())
        .filter(|p| p.y > 0.0)
        .map(|p| p.y)
        .fold(f64::INFINITY, f64::min)
        / 3.0;
    let y_lo = |p: &ErrorPoint| {
        // A lower end far below every point (an interval reaching 1e-27) would squash the
        // axis: on a log axis it is clipped at the floor, like one that reaches zero.
        let lo = p.lowest();
        if ys == Scale::Log && lo < y_floor {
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
                .flat_map(|p| [ys.map(y_lo(p)), ys.map(p.highest())])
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
    // Under the points, so that it hides none of their bars.
    if let (Some(x), Some((_, label))) = (vx, vertical) {
        legend.push((Glyph::Vertical, GREY, label.to_string()));
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(x, y0), (x, y1)],
                GREY.stroke_width(2),
            )))?
            .label(label.to_string())
            .legend(|at| Glyph::Vertical.at(GREY, at));
    }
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
        for (p, &dx) in curve.points.iter().zip(&offsets[i]) {
            let Some(b) = bounded(p) else { continue };
            bound_any = true;
            chart.draw_series(std::iter::once(
                EmptyElement::at(b)
                    + PathElement::new(
                        vec![(dx - 5, -4), (dx + 5, -4), (dx, 5), (dx - 5, -4)],
                        colour.stroke_width(2),
                    ),
            ))?;
        }
        for p in curve.points.iter().filter(|p| visible(p)) {
            let (Some(x), Some(top)) = (xs.map(p.x), ys.map(p.thick.1)) else {
                continue;
            };
            bars_any |= p.thin_error > 0.0 || p.thick.1 > p.thick.0;
            let lowest = p.lowest();
            let clip = |v: f64| match floor {
                Some(f) => ys.map(v).map_or(f, |m| m.max(f)),
                None => v,
            };
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(x, clip(p.thick.0)), (x, top)],
                colour.stroke_width(3),
            )))?;
            if let Some(t) = ys.map(p.y + p.thin_error) {
                let b = clip(p.y - p.thin_error);
                chart.draw_series(capped_bar(x, b, t, cap, BLACK.stroke_width(1)))?;
            }
            let below = |f: f64| ys.map(lowest).is_none_or(|m| m < f);
            if let Some(f) = floor.filter(|&f| below(f)) {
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
            "thick bar: 95 % interval",
        ),
        (
            bound_any,
            Glyph::Bound,
            BLACK,
            "no knotted sample: 95 % upper bound",
        ),
        (
            clipped_any,
            Glyph::Floor,
            BLACK,
            "lower bar clipped at the axis",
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
