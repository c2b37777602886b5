//! Writing a conformation as a legacy VTK polyline, with its knotted portion as a point field
//! (ParaView and VisIt read it directly).
//!
//! `cargo run --release -p knotflow-engine --example write_vtk -- [OUT.vtk]`
//! A loosely tied trefoil is relaxed for half a turnover time in still fluid; its last
//! conformation is identified, located and written (default: `knotflow_example.vtk` in the
//! temporary folder). The engine writes no file formats itself: this is the whole writer.

use engine::fiber::{Initial, Numerics, Physics, SceneSpec, Simulation};
use engine::flow::FlowSpec;
use engine::knot::{KnotAnalyzer, KnotOptions, Portion};
use std::io::Write;

fn write_vtk(
    out: &mut dyn Write,
    points: &[[f64; 3]],
    knot: &str,
    portion: Option<&Portion>,
) -> std::io::Result<()> {
    let n = points.len();
    writeln!(out, "# vtk DataFile Version 3.0")?;
    writeln!(out, "knotflow conformation knot={knot}")?;
    writeln!(out, "ASCII\nDATASET POLYDATA\nPOINTS {n} double")?;
    for p in points {
        writeln!(out, "{} {} {}", p[0], p[1], p[2])?;
    }
    write!(out, "LINES 1 {}\n{n}", n + 1)?;
    for i in 0..n {
        write!(out, " {i}")?;
    }
    writeln!(
        out,
        "\nPOINT_DATA {n}\nSCALARS knotted int 1\nLOOKUP_TABLE default"
    )?;
    for i in 0..n {
        let inside = portion.is_some_and(|p| p.start <= i && i <= p.end);
        writeln!(out, "{}", u8::from(inside))?;
    }
    Ok(())
}

mod common;
use common::open_trefoil;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("knotflow_example.vtk"));
    let curve = open_trefoil(3000);
    let spec = SceneSpec {
        flow: FlowSpec::None,
        physics: Physics {
            rigidity: 1e-2,
            length: 6.0,
            ..Physics::default()
        },
        numerics: Numerics {
            points: 400,
            ..Numerics::default()
        },
        initial: Initial::Curve(curve),
    };
    let mut sim = Simulation::new(&spec, 0, 4.0)?;
    sim.run_sampled(0.5, &mut |_| true)?;
    let report = KnotAnalyzer::new(KnotOptions::default()).analyze_open(sim.positions())?;
    let mut file = std::io::BufWriter::new(std::fs::File::create(&path)?);
    write_vtk(
        &mut file,
        sim.positions(),
        &report.knot.to_string(),
        report.portion.as_ref(),
    )?;
    file.flush()?;
    println!(
        "t = {}: {} ({} points knotted) -> {}",
        sim.time(),
        report.knot,
        report.portion.map_or(0, |p| p.end + 1 - p.start),
        path.display()
    );
    Ok(())
}
