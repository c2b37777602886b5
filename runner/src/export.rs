//! Conformation exporters, one file per format behind [`ConformationExporter`].
//! `runner simulate --vtk` writes one legacy-VTK polyline per sample with [`write_vtk_polyline`]
//! (or [`write_conformation`], which also records the time and knot type in the header).

mod vtk;

pub use vtk::VtkPolyline;

use std::io::Write;
use std::path::{Path, PathBuf};

/// One conformation to export.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conformation<'a> {
    pub time: f64,
    /// Knot name (`0_1` when unknotted).
    pub knot: &'a str,
    pub positions: &'a [[f64; 3]],
    /// Knotted portion as an inclusive range of point indices, when located.
    pub knotted: Option<(usize, usize)>,
}

impl Conformation<'_> {
    /// 1 for points inside the knotted portion, 0 elsewhere.
    pub fn knotted_field(&self) -> Vec<u8> {
        (0..self.positions.len())
            .map(|i| u8::from(self.knotted.is_some_and(|(a, b)| a <= i && i <= b)))
            .collect()
    }
}

/// A file format for conformations.
pub trait ConformationExporter {
    /// File extension without the dot.
    fn extension(&self) -> &'static str;
    fn write(&self, conformation: &Conformation, out: &mut dyn Write) -> std::io::Result<()>;
}

#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(
        "conformation at t = {time}: knotted range {start}..={end} is outside its {points} points"
    )]
    BadRange {
        time: f64,
        start: usize,
        end: usize,
        points: usize,
    },
}

/// `<dir>/<stem>_<index:06>.<ext>`: frame files that ParaView groups into a time series.
pub fn frame_path(
    dir: &Path,
    stem: &str,
    index: usize,
    exporter: &dyn ConformationExporter,
) -> PathBuf {
    dir.join(format!("{stem}_{index:06}.{}", exporter.extension()))
}

/// Writes one conformation to `path` (parent folders are created).
pub fn write_conformation(
    path: &Path,
    conformation: &Conformation,
    exporter: &dyn ConformationExporter,
) -> Result<(), ExportError> {
    if let Some((start, end)) = conformation.knotted {
        if start > end || end >= conformation.positions.len() {
            return Err(ExportError::BadRange {
                time: conformation.time,
                start,
                end,
                points: conformation.positions.len(),
            });
        }
    }
    let io = |source| ExportError::Io {
        path: path.to_path_buf(),
        source,
    };
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(io)?;
    }
    let file = std::fs::File::create(path).map_err(io)?;
    let mut out = std::io::BufWriter::new(file);
    exporter.write(conformation, &mut out).map_err(io)?;
    out.flush().map_err(io)
}

/// Writes a legacy-VTK polyline with the point field `knotted` (1 on points `start..=end`).
/// Same signature as the placeholder that `runner simulate --vtk` calls; a knotted range
/// outside the points is an `InvalidInput` error.
pub fn write_vtk_polyline(
    path: &Path,
    points: &[[f64; 3]],
    knotted: Option<(usize, usize)>,
) -> std::io::Result<()> {
    let conformation = Conformation {
        time: f64::NAN,
        knot: "",
        positions: points,
        knotted,
    };
    write_conformation(path, &conformation, &VtkPolyline).map_err(|e| match e {
        ExportError::Io { source, .. } => source,
        bad @ ExportError::BadRange { .. } => {
            std::io::Error::new(std::io::ErrorKind::InvalidInput, bad.to_string())
        }
    })
}
