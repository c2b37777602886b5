//! Axes: linear and logarithmic scales (log10 of the data on a linear axis, ticks labelled
//! back to values), the chart frame, padded ranges and the palette.

use super::*;

/// Axis scale.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    Linear,
    Log,
}

impl Scale {
    pub(super) fn map(self, v: f64) -> Option<f64> {
        match self {
            Scale::Linear => v.is_finite().then_some(v),
            Scale::Log => (v.is_finite() && v > 0.0).then(|| v.log10()),
        }
    }
    pub(super) fn label(self, v: f64) -> String {
        match self {
            Scale::Linear => short_number(v),
            Scale::Log => decade_label(v),
        }
    }
    /// Log axes span whole decades, so that their ticks fall on powers of ten; returns the
    /// range and the number of labels to ask for.
    pub(super) fn axis(self, (lo, hi): (f64, f64)) -> (f64, f64, usize) {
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
pub(super) struct ScaledAxis<'a> {
    pub(super) desc: &'a str,
    pub(super) scale: Scale,
    pub(super) range: (f64, f64),
    pub(super) labels: usize,
}

impl<'a> ScaledAxis<'a> {
    pub(super) fn new(desc: &'a str, scale: Scale, range: (f64, f64), labels: usize) -> Self {
        Self {
            desc,
            scale,
            range,
            labels,
        }
    }
}

/// A chart with two f64 axes.
pub(super) type XyChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The titled frame of the error-bar and line plots: axes, tick labels in data units, no
/// light grid lines. `x_label_area` is the height (px) under the x axis.
pub(super) fn scaled_chart<'a, DB: DrawingBackend + 'a>(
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

/// Padded range of the mapped values (never empty).
pub(super) fn range(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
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

pub(super) const PALETTE_SIZE: usize = 9;

pub(super) fn palette(i: usize) -> RGBColor {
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

/// A vertical error bar from `lo` to `hi` at `x` with caps of half-width `cap`.
pub(super) fn capped_bar(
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
