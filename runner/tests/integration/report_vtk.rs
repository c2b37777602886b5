//! The VTK exporter's exact output on a hand-built conformation.

use runner::export::{
    frame_path, write_conformation, write_vtk_polyline, Conformation, ConformationExporter,
    ExportError, VtkPolyline,
};

#[test]
fn vtk_polyline_has_the_exact_legacy_layout() {
    let positions = [
        [0.0, 0.0, 0.0],
        [1.0, 0.5, -0.25],
        [2.0, 1.0, 1e-3],
        [3.5, 0.0, 0.0],
    ];
    let c = Conformation {
        time: 12.5,
        knot: "3_1",
        positions: &positions,
        knotted: Some((1, 2)),
    };
    let mut out = Vec::new();
    VtkPolyline.write(&c, &mut out).unwrap();
    let expected = "\
# vtk DataFile Version 3.0
knotflow conformation t=12.5 knot=3_1
ASCII
DATASET POLYDATA
POINTS 4 double
0 0 0
1 0.5 -0.25
2 1 0.001
3.5 0 0
LINES 1 5
4 0 1 2 3
POINT_DATA 4
SCALARS knotted int 1
LOOKUP_TABLE default
0
1
1
0
";
    assert_eq!(String::from_utf8(out).unwrap(), expected);
}

#[test]
fn vtk_files_are_written_per_frame_and_bad_ranges_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let positions = [[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
    let path = frame_path(&dir.path().join("vtk"), "run", 7, &VtkPolyline);
    assert!(path.ends_with("vtk/run_000007.vtk"));
    let unknotted = Conformation {
        time: 0.0,
        knot: "0_1",
        positions: &positions,
        knotted: None,
    };
    write_conformation(&path, &unknotted, &VtkPolyline).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("# vtk DataFile Version 3.0\nknotflow conformation t=0 knot=0_1\n"));
    assert!(text.ends_with("LOOKUP_TABLE default\n0\n0\n0\n"));
    // The call `runner simulate --vtk` makes.
    write_vtk_polyline(&path, &positions, None).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("# vtk DataFile Version 3.0\nknotflow conformation\nASCII\n"));
    assert!(text.ends_with("LOOKUP_TABLE default\n0\n0\n0\n"));
    write_vtk_polyline(&path, &positions, Some((0, 1))).unwrap();
    assert!(std::fs::read_to_string(&path)
        .unwrap()
        .ends_with("default\n1\n1\n0\n"));
    let e = write_vtk_polyline(&path, &positions, Some((2, 5))).unwrap_err();
    assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
    assert!(e.to_string().contains("2..=5"), "{e}");
    let bad = Conformation {
        knotted: Some((1, 3)),
        ..unknotted
    };
    match write_conformation(&path, &bad, &VtkPolyline) {
        Err(ExportError::BadRange {
            start: 1,
            end: 3,
            points: 3,
            ..
        }) => {}
        other => panic!("expected BadRange, got {other:?}"),
    }
}
