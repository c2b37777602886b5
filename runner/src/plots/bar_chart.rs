//! Bar charts: one bar per category, with optional error bars.

use super::*;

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

/// Symbols drawn over the bars (Favier Fig. 3c inset: one crossing number on its own), one
/// value and error per bar, `None` where the series has none.
#[derive(Clone, Debug, PartialEq)]
pub struct BarMarkers {
    pub label: String,
    pub values: Vec<Option<(f64, f64)>>,
}

/// Vertical bars with error bars and annotations; only the `drawn` bars appear in the SVG.
/// The CSV lists every bar in the order given, with a `status` column, and, when some are
/// left out, a last row `others` that sums their samples.
pub fn bar_chart(path: &Path, title: &str, y_label: &str, bars: &[Bar]) -> Result<(), PlotError> {
    bar_chart_with_markers(path, title, y_label, bars, &[])
}

/// [`bar_chart`] with symbols over the bars, one shape and colour per series, in a legend at
/// the upper right; the CSV adds one row per symbol (status `marker: <series>`). Every bar is
/// drawn (markers are per bar, so none may be pooled).
pub fn bar_chart_with_markers(
    path: &Path,
    title: &str,
    y_label: &str,
    bars: &[Bar],
    markers: &[BarMarkers],
) -> Result<(), PlotError> {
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
    for m in markers {
        for (b, v) in bars.iter().zip(&m.values) {
            if let Some((value, error)) = v {
                rows.push(vec![
                    text(&b.label),
                    Cell::Num(f64::NAN),
                    Cell::Num(*value),
                    Cell::Num(*error),
                    Cell::Num(f64::NAN),
                    text(""),
                    text(&format!("marker: {}", m.label)),
                ]);
            }
        }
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
    let markers = if drawn.len() == bars.len() {
        markers
    } else {
        &[]
    };
    finish(path, draw_bar_chart(path, title, y_label, &drawn, markers))
}

/// The colours of marker series: yellow, blue and red, as the paper's 7, 8 and 9 crossings.
const MARKER_COLOURS: [RGBColor; 3] = [
    RGBColor(230, 170, 0),
    RGBColor(31, 90, 200),
    RGBColor(214, 39, 40),
];

/// The outline of marker `k` (a disc, a triangle, a square, in turn), in pixels around a
/// centre `dx` pixels right of its anchor.
fn marker_outline(k: usize, dx: i32) -> Vec<(i32, i32)> {
    match k % 3 {
        0 => (0..12)
            .map(|j| {
                let a = std::f64::consts::TAU * j as f64 / 12.0;
                (
                    dx + (5.5 * a.cos()).round() as i32,
                    (5.5 * a.sin()).round() as i32,
                )
            })
            .collect(),
        1 => vec![(dx - 6, 5), (dx + 6, 5), (dx, -6)],
        _ => vec![(dx - 5, -5), (dx + 5, -5), (dx + 5, 5), (dx - 5, 5)],
    }
}

fn marker_colour(k: usize) -> RGBColor {
    MARKER_COLOURS[k % MARKER_COLOURS.len()]
}

pub(super) fn draw_bar_chart(
    path: &Path,
    title: &str,
    y_label: &str,
    bars: &[Bar],
    markers: &[BarMarkers],
) -> DrawResult {
    let n = bars.len().max(1);
    let lines = bars
        .iter()
        .map(|b| b.annotation.as_deref().map_or(0, |a| a.split(' ').count()))
        .max()
        .unwrap_or(0);
    // Room above the tallest bar for its annotation lines (about 4 % of the axis each).
    let marker_top = markers
        .iter()
        .flat_map(|m| m.values.iter().flatten())
        .map(|&(v, _)| v);
    let top = bars
        .iter()
        .map(|b| b.value + if b.error.is_finite() { b.error } else { 0.0 })
        .chain(marker_top)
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
    // Symbols side by side over their bar, 12 px apart.
    for (k, m) in markers.iter().enumerate() {
        let dx = (12.0 * (k as f64 - (markers.len() as f64 - 1.0) / 2.0)) as i32;
        for (i, v) in m.values.iter().enumerate().take(bars.len()) {
            if let Some((value, _)) = v {
                chart.draw_series(std::iter::once(
                    EmptyElement::at((SegmentValue::CenterOf(i), *value))
                        + Polygon::new(marker_outline(k, dx), marker_colour(k).filled()),
                ))?;
            }
        }
    }
    let right = root.dim_in_pixel().0 as i32;
    if !markers.is_empty() {
        root.draw(&Rectangle::new(
            [(right - 176, 54), (right - 164, 66)],
            palette(0).mix(0.8).filled(),
        ))?;
        root.draw(&Text::new(
            "bars: ≤ 9 crossings",
            (right - 155, 53),
            ("sans-serif", 13).into_font(),
        ))?;
    }
    for (k, m) in markers.iter().enumerate() {
        let y = 80 + 20 * k as i32;
        root.draw(
            &(EmptyElement::at((right - 170, y))
                + Polygon::new(marker_outline(k, 0), marker_colour(k).filled())),
        )?;
        root.draw(&Text::new(
            m.label.clone(),
            (right - 155, y - 7),
            ("sans-serif", 13).into_font(),
        ))?;
    }
    root.present()?;
    Ok(())
}
