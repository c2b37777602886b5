//! Identifying and locating the knot of a chain read from a file.
//!
//! `cargo run --release -p knotflow-engine --example identify_file -- [FILE]`
//! FILE holds one open chain, one `x y z` point per line (`#` starts a comment). Without FILE
//! the example writes one first: a trefoil tied in the middle of a chain with long tails.

use engine::knot::{Closure, KnotAnalyzer, KnotOptions};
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

mod common;
use common::open_trefoil;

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
        ..Default::default()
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
