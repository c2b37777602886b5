//! Knot signature by the Gordon–Litherland formula: σ = sign(G) − μ, with G the Goeritz matrix of
//! a checkerboard colouring of the diagram and μ the sum of the incidence numbers of the
//! crossings of type II. Mirror images have opposite signatures, so it also carries chirality,
//! and it separates pairs that Alexander and Jones confuse (5_1/10_132, 6_2/12n_25).

use super::budget::{Exceeded, Meter};
use super::diagram::Diagram;

/// Faces of the planar diagram: `face[x][k]` is the face at the corner of crossing `x` between
/// its PD slots `k` and `k+1` (counter-clockwise). Returns the number of faces too.
fn faces(pd: &[[u32; 4]]) -> (Vec<[usize; 4]>, usize) {
    let n = pd.len();
    // Where each edge label occurs: (crossing, slot), twice.
    let mut occ: Vec<Vec<(usize, usize)>> = vec![Vec::new(); 2 * n];
    for (x, c) in pd.iter().enumerate() {
        for (s, &e) in c.iter().enumerate() {
            occ[e as usize].push((x, s));
        }
    }
    let mut face = vec![[usize::MAX; 4]; n];
    let mut count = 0;
    for x0 in 0..n {
        for k0 in 0..4 {
            if face[x0][k0] != usize::MAX {
                continue;
            }
            let (mut x, mut k) = (x0, k0);
            while face[x][k] == usize::MAX {
                face[x][k] = count;
                let slot = (k + 1) % 4;
                let e = pd[x][slot] as usize;
                let &(y, m) = occ[e]
                    .iter()
                    .find(|&&o| o != (x, slot))
                    .expect("edge has two ends");
                x = y;
                k = m;
            }
            count += 1;
        }
    }
    (face, count)
}

/// [`signature`] after checking its cost against the meter: symmetric Bareiss elimination of
/// the Goeritz matrix, about (n/2)³ i128 steps and 16·(n/2)² bytes on n crossings.
pub(crate) fn signature_metered(d: &Diagram, meter: &Meter) -> Result<Option<i32>, Exceeded> {
    let w = (d.crossings() / 2 + 2) as f64;
    meter.fits(w * w * w, 16.0 * w * w + 64.0 * d.crossings() as f64)?;
    meter.check()?;
    Ok(signature(d))
}

/// Signature of the knot of a diagram (0 for fewer than 3 crossings), exactly, from the
/// inertia of the integer Goeritz matrix; `None` if that overflows i128 (see
/// [`symmetric_signature`](crate::linalg::symmetric_signature)).
pub(crate) fn signature(d: &Diagram) -> Option<i32> {
    if d.crossings() < 3 {
        return Some(0);
    }
    let pd = d.pd();
    let (face, nf) = faces(&pd);
    debug_assert_eq!(
        nf,
        pd.len() + 2,
        "a connected planar diagram has n + 2 faces"
    );
    // Checkerboard colouring: corners k and k+1 of a crossing lie across an edge.
    let mut colour = vec![u8::MAX; nf];
    colour[face[0][0]] = 0;
    let mut changed = true;
    while changed {
        changed = false;
        for f in &face {
            for k in 0..4 {
                let (a, b) = (f[k], f[(k + 1) % 4]);
                if colour[a] != u8::MAX && colour[b] == u8::MAX {
                    colour[b] = 1 - colour[a];
                    changed = true;
                } else if colour[b] != u8::MAX && colour[a] == u8::MAX {
                    colour[a] = 1 - colour[b];
                    changed = true;
                }
            }
        }
    }
    let mut white_index = vec![usize::MAX; nf];
    let mut nw = 0;
    for (f, &c) in colour.iter().enumerate() {
        if c == 0 {
            white_index[f] = nw;
            nw += 1;
        }
    }
    let mut g = vec![vec![0i128; nw]; nw];
    let mut mu = 0i32;
    for (x, f) in face.iter().enumerate() {
        // Corners 1 and 3 (slots b–c and d–a) are the regions the A-smoothing joins; the
        // incidence number η is −1 when they are white (checked against KnotInfo's signatures).
        let a_white = colour[f[1]] == 0;
        let eta: i32 = if a_white { -1 } else { 1 };
        let (i, j) = if a_white {
            (white_index[f[1]], white_index[f[3]])
        } else {
            (white_index[f[0]], white_index[f[2]])
        };
        if i != j {
            let e = eta as i128;
            g[i][j] -= e;
            g[j][i] -= e;
            g[i][i] += e;
            g[j][j] += e;
        }
        // The oriented smoothing is the A-smoothing at positive crossings: type II when it
        // joins the white corners.
        if (d.sign[x] > 0) != a_white {
            mu += eta;
        }
    }
    let reduced: Vec<Vec<i128>> = g[1..].iter().map(|r| r[1..].to_vec()).collect();
    Some(crate::linalg::symmetric_signature(reduced)? - mu)
}
