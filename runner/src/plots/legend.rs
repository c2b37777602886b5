//! Legends: where an error plot's legend goes (the emptiest corner, else a column beside the
//! axes) and the glyphs of its rows.

use super::*;

/// Keeps the legend off the data: the corner (a box of 45 % of the width and 40 % of the
/// height) that the fewest of `marks` (points and error-bar ends, in the axes' coordinates)
/// fall in, with that number; of equals, upper right, lower right, upper left, lower left.
pub(super) fn emptiest_corner(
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
pub(super) fn curve_marks(
    curves: &[Curve],
    at: impl Fn(f64, f64) -> Option<(f64, f64)>,
) -> Vec<(f64, f64)> {
    curves
        .iter()
        .flat_map(|c| &c.points)
        .flat_map(|p| [p.y, p.highest(), p.lowest()].map(|y| at(p.x, y)))
        .flatten()
        .collect()
}

/// What a legend row of an error plot shows beside its label.
#[derive(Clone, Copy, Debug)]
pub(super) enum Glyph {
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
    /// A marked abscissa: a solid line.
    Vertical,
}

impl Glyph {
    /// The glyph in `colour` with its left end at `at` (where plotters puts legend glyphs).
    pub(super) fn at(self, colour: RGBColor, at: (i32, i32)) -> GlyphElement {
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
pub(super) struct GlyphElement {
    pub(super) glyph: Glyph,
    pub(super) colour: RGBColor,
    pub(super) at: (i32, i32),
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
            Glyph::Vertical => path(&[(0, 0), (20, 0)], thick)?,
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
pub(super) fn draw_glyph_legend(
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
pub(super) fn draw_side_legend(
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
