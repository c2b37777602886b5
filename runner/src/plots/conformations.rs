//! Conformations: fiber shapes projected in panels, the knotted portion highlighted.

use super::*;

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

pub(super) fn draw_conformations(
    path: &Path,
    title: &str,
    panels: &[ConformationPanel],
) -> DrawResult {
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
