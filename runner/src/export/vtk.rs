//! Legacy VTK (ASCII, version 3.0) POLYDATA: one polyline through the fiber's points, with the
//! integer point field `knotted` (0/1). ParaView and VisIt read it directly.

use super::{Conformation, ConformationExporter};
use std::io::Write;

/// Legacy-VTK polyline exporter.
#[derive(Clone, Copy, Debug, Default)]
pub struct VtkPolyline;

impl ConformationExporter for VtkPolyline {
    fn extension(&self) -> &'static str {
        "vtk"
    }

    fn write(&self, c: &Conformation, out: &mut dyn Write) -> std::io::Result<()> {
        let n = c.positions.len();
        writeln!(out, "# vtk DataFile Version 3.0")?;
        // The header line is free text (at most 256 characters): time and knot type when known.
        let knot: String = c
            .knot
            .chars()
            .filter(|ch| !ch.is_control())
            .take(64)
            .collect();
        if c.time.is_finite() {
            writeln!(out, "knotflow conformation t={} knot={}", c.time, knot)?;
        } else {
            writeln!(out, "knotflow conformation")?;
        }
        writeln!(out, "ASCII")?;
        writeln!(out, "DATASET POLYDATA")?;
        writeln!(out, "POINTS {n} double")?;
        for p in c.positions {
            // `{}` prints the shortest representation that round-trips.
            writeln!(out, "{} {} {}", p[0], p[1], p[2])?;
        }
        writeln!(out, "LINES 1 {}", n + 1)?;
        write!(out, "{n}")?;
        for i in 0..n {
            write!(out, " {i}")?;
        }
        writeln!(out)?;
        writeln!(out, "POINT_DATA {n}")?;
        writeln!(out, "SCALARS knotted int 1")?;
        writeln!(out, "LOOKUP_TABLE default")?;
        for k in c.knotted_field() {
            writeln!(out, "{k}")?;
        }
        Ok(())
    }
}
