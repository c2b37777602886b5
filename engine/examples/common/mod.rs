//! The open trefoil shared by the examples.

use engine::knot::{braid_closure, resample_ring};

/// A trefoil (closure of the braid σ1³) cut open on its outer strand, with two straight tails
/// leaving it radially, side by side; `smoothing` passes of Laplacian smoothing with the ends
/// held take out the kinks (a simulation's initial curve needs a smooth, straight-ended fiber).
pub fn open_trefoil(smoothing: usize) -> Vec<[f64; 3]> {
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
