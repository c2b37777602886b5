//! Knot size by the engine's top-down search against a brute-force bottom-up one: the shortest
//! sub-arc whose ring has the whole chain's knot type (KymoKnot's bottom-up search without its
//! check of the complementary arc, so never longer than its portion). A study of whether the
//! search scheme explains the knot-size verdict (docs/accuracy-and-performance.md, "Knot size").
//!
//! Reads one JSON object per line, `{"length": λ, "positions": [[x, y, z], …]}`, on stdin;
//! writes per knotted chain both sizes as fractions of its arc length.
//!
//!     cargo run --release -p knotflow-engine --example knot_size_schemes -- 4 < snapshots.jsonl

use engine::knot::{Closure, KnotAnalyzer, KnotOptions};
use std::io::BufRead;

fn arc_length(p: &[[f64; 3]], a: usize, b: usize) -> f64 {
    p[a..=b]
        .windows(2)
        .map(|w| {
            (0..3)
                .map(|k| (w[1][k] - w[0][k]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .sum()
}

fn main() {
    let stride: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(4)
        .max(1);
    let mut plain = KnotAnalyzer::new(KnotOptions::new(Closure::MinimallyInterfering, false));
    let mut located = KnotAnalyzer::new(KnotOptions::new(Closure::MinimallyInterfering, true));
    for (line_number, line) in std::io::stdin().lock().lines().enumerate() {
        let parsed = line
            .map_err(|e| e.to_string())
            .and_then(|l| serde_json::from_str::<serde_json::Value>(&l).map_err(|e| e.to_string()))
            .and_then(|v| {
                let points: Option<Vec<[f64; 3]>> = v["positions"].as_array().and_then(|a| {
                    a.iter()
                        .map(|q| Some([q[0].as_f64()?, q[1].as_f64()?, q[2].as_f64()?]))
                        .collect()
                });
                Ok((
                    v["length"].as_f64(),
                    points.ok_or("no `positions` of [x, y, z]")?,
                ))
            });
        let (length, p) = match parsed {
            Ok(x) => x,
            Err(e) => {
                eprintln!("error: line {}: {e}", line_number + 1);
                std::process::exit(1);
            }
        };
        let whole = match located.analyze_open(&p) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("error: line {}: {e}", line_number + 1);
                std::process::exit(1);
            }
        };
        if !whole.knot.is_knotted() {
            continue;
        }
        let total = arc_length(&p, 0, p.len() - 1);
        // The shortest window in points, and the shortest by arc among those of that width.
        let mut bottom_up = None;
        for width in (8..=p.len()).step_by(stride) {
            bottom_up = (0..=p.len() - width)
                .step_by(stride)
                .filter(|&s| {
                    plain
                        .analyze_open(&p[s..s + width])
                        .is_ok_and(|r| r.knot == whole.knot)
                })
                .map(|s| arc_length(&p, s, s + width - 1))
                .min_by(f64::total_cmp);
            if bottom_up.is_some() {
                break;
            }
        }
        println!(
            "{}",
            serde_json::json!({
                "length": length,
                "knot": whole.knot.to_string(),
                "top_down": whole.portion.map(|q| q.length / total),
                "bottom_up": bottom_up.map(|l| l / total),
            })
        );
    }
}
