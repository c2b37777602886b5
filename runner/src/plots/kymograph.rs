//! Kymographs: the knotted portion along the fiber against time.

use super::*;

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

pub(super) fn draw_kymograph(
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
