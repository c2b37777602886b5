//! Line plots: series of (x, y), optionally with shaded knotted spans.

use super::*;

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

/// Long because its layers (lines, error bars, marks, legend) draw into one plotters chart
/// and share its scales; apart, each would take them all as arguments.
#[allow(clippy::too_many_arguments)]
pub(super) fn draw_line_plot(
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
