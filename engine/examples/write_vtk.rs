//! Writing a conformation as a legacy VTK polyline, with its knotted portion as a point field
//! (ParaView and VisIt read it directly).
//!
//! `cargo run --release -p knotflow-engine --example write_vtk -- [OUT.vtk]`
//! A loosely tied trefoil is relaxed for half a turnover time in still fluid; its last
//! conformation is identified, located and written (default: `knotflow_example.vtk` in the
//! temporary folder). The engine writes no file formats itself: this is the whole writer.

use engine::fiber::{Initial, Numerics, Physics, SceneSpec, Simulation};
use engine::flow::FlowSpec;
use engine::knot::{braid_closure, resample_ring, KnotAnalyzer, KnotOptions, Portion};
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

/// A trefoil (closure of the braid σ1³) cut open on its outer strand, with two straight tails
/// leaving it radially, side by side; `smoothing` passes of Laplacian smoothing with the ends
/// held take out the kinks (a simulation's initial curve needs a smooth, straight-ended fiber).
fn open_trefoil(smoothing: usize) -> Vec<[f64; 3]> {
    let ring = resample_ring(&braid_closure(&[1, 1, 1], 8), 600);
    let r2 = |p: &[f64; 3]| p[0] * p[0] + p[1] * p[1];
    let cut = (0..ring.len())
        .max_by(|&a, &b| r2(&ring[a]).total_cmp(&r2(&ring[b])))
        .expect("a non-empty ring");
    let open: Vec<[f64; 3]> = (30..ring.len() - 30)
        .map(|k| ring[(cut + k) % ring.len()])
        .collect();
    let (first, last) = (open[0], open[open.len() - 1]);
    let tail = |from: [f64; 3], k: usize| {
        let r = (from[0] * from[0] + from[1] * from[1]).sqrt();
        [
            from[0] + from[0] / r * 0.02 * k as f64,
            from[1] + from[1] / r * 0.02 * k as f64,
            from[2],
        ]
    };
    let mut chain: Vec<[f64; 3]> = (1..=400).rev().map(|k| tail(first, k)).collect();
    chain.extend(open);
    chain.extend((1..=400).map(|k| tail(last, k)));
    for _ in 0..smoothing {
        let prev = chain.clone();
        for i in 1..chain.len() - 1 {
            chain[i] = std::array::from_fn(|c| {
                0.25 * prev[i - 1][c] + 0.5 * prev[i][c] + 0.25 * prev[i + 1][c]
            });
        }
    }
    chain
}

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
