//! Identifying and locating the knot of a chain read from a file.
//!
//! `cargo run --release -p knotflow-engine --example identify_file -- [FILE]`
//! FILE holds one open chain, one `x y z` point per line (`#` starts a comment). Without FILE
//! the example writes one first: a trefoil tied in the middle of a chain with long tails.

use engine::knot::{braid_closure, resample_ring, Closure, KnotAnalyzer, KnotOptions};
use std::path::PathBuf;

/// Reads `x y z` lines; errors name the line.
fn read_chain(path: &std::path::Path) -> Result<Vec<[f64; 3]>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut points = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let xyz: Vec<f64> = line
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{} line {}: {e}", path.display(), k + 1))?;
        match xyz[..] {
            [x, y, z] => points.push([x, y, z]),
            _ => {
                return Err(format!(
                    "{} line {}: expected `x y z`",
                    path.display(),
                    k + 1
                ))
            }
        }
    }
    Ok(points)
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
    let path = match std::env::args().nth(1) {
        Some(p) => PathBuf::from(p),
        None => {
            let p = std::env::temp_dir().join("knotflow_example_chain.xyz");
            let text: String = open_trefoil(0)
                .iter()
                .map(|p| format!("{} {} {}\n", p[0], p[1], p[2]))
                .collect();
            std::fs::write(&p, text)?;
            println!("wrote a demo chain to {}", p.display());
            p
        }
    };
    let chain = read_chain(&path)?;
    let mut analyzer = KnotAnalyzer::new(KnotOptions {
        closure: Closure::MinimallyInterfering,
        locate: true,
    });
    let report = analyzer.analyze_open(&chain)?;
    println!("{} points: {}", chain.len(), report.knot);
    let candidates: Vec<String> = report.candidates.iter().map(|c| c.to_string()).collect();
    println!("candidates: {}", candidates.join(", "));
    println!("alexander: {}", report.alexander);
    println!("jones: {}", report.jones);
    println!("signature: {}", report.signature);
    if let Some(p) = &report.portion {
        println!(
            "knotted portion: points {}..={} of {}, arc length {:.3}",
            p.start,
            p.end,
            chain.len(),
            p.length
        );
    }
    Ok(())
}
