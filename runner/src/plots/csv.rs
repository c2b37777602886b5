//! CSV sidecars: each figure's data beside its SVG (`name.csv`), for readers who re-plot.

use super::*;

/// Writes the data of a figure as CSV beside its SVG (`<name>.csv`), so that it can be replotted
/// with numpy or pandas. Strings are always quoted; numbers use Rust's shortest round-trip form.
pub(super) fn write_csv(svg: &Path, header: &[&str], rows: &[Vec<Cell>]) -> Result<(), PlotError> {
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

pub(super) enum Cell {
    Text(String),
    Num(f64),
}

pub(super) fn text(s: &str) -> Cell {
    Cell::Text(s.to_string())
}
