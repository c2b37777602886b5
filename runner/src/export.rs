//! Placeholder until the exporter lands (issue 4).
use std::path::Path;

/// Writes a legacy-VTK polyline with a `knotted` point field (1 inside the knotted portion).
pub fn write_vtk_polyline(
    path: &Path,
    points: &[[f64; 3]],
    knotted: Option<(usize, usize)>,
) -> std::io::Result<()> {
    use std::io::Write;
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(
        f,
        "# vtk DataFile Version 3.0\nknotflow fiber\nASCII\nDATASET POLYDATA\nPOINTS {} double",
        points.len()
    )?;
    for p in points {
        writeln!(f, "{} {} {}", p[0], p[1], p[2])?;
    }
    write!(f, "LINES 1 {}\n{}", points.len() + 1, points.len())?;
    for i in 0..points.len() {
        write!(f, " {i}")?;
    }
    writeln!(
        f,
        "\nPOINT_DATA {}\nSCALARS knotted int 1\nLOOKUP_TABLE default",
        points.len()
    )?;
    for i in 0..points.len() {
        let k = knotted.is_some_and(|(a, b)| i >= a && i <= b);
        writeln!(f, "{}", k as u8)?;
    }
    f.flush()
}
