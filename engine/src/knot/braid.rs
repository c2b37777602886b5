//! Closed 3D curves from braid words, for tests and benchmarks.

use super::geometry::Point;

/// The closure of a braid word (generator σ_i as `i`, its inverse as `-i`) as a closed polyline
/// wound round the z axis: strand position p runs at radius `2s + p`; each generator turns the
/// braid by `2π/len`, swapping two neighbouring strands, one passing above the other.
/// `samples` points per strand per generator. Panics if the closure is not a knot.
pub fn braid_closure(word: &[i32], samples: usize) -> Vec<Point> {
    let strands = word
        .iter()
        .map(|g| g.unsigned_abs() as usize)
        .max()
        .unwrap_or(0)
        + 1;
    let len = word.len().max(1);
    let radius0 = 2.0 * strands as f64;
    let dphi = std::f64::consts::TAU / len as f64;
    let mut pts = Vec::with_capacity(strands * len * samples);
    let mut pos = 0usize;
    for _lap in 0..strands {
        for (step, &g) in word.iter().enumerate() {
            let i = g.unsigned_abs() as usize - 1;
            let (from, to, lift) = if pos == i {
                (i, i + 1, if g > 0 { 1.0 } else { -1.0 })
            } else if pos == i + 1 {
                (i + 1, i, if g > 0 { -1.0 } else { 1.0 })
            } else {
                (pos, pos, 0.0)
            };
            for k in 0..samples {
                let f = k as f64 / samples as f64;
                let smooth = f * f * (3.0 - 2.0 * f);
                let r = radius0 + from as f64 + (to as f64 - from as f64) * smooth;
                let phi = (step as f64 + f) * dphi;
                let z = 0.6 * lift * (std::f64::consts::PI * f).sin();
                pts.push([r * phi.cos(), r * phi.sin(), z]);
            }
            pos = to;
        }
        if pos == 0 {
            assert_eq!(
                pts.len(),
                strands * len * samples,
                "braid closure has several components"
            );
            break;
        }
    }
    assert_eq!(pos, 0, "braid closure does not close");
    pts
}

/// Resamples a closed polyline to `n` points equally spaced in arc length.
pub fn resample_ring(ring: &[Point], n: usize) -> Vec<Point> {
    let m = ring.len();
    let seg = |i: usize| {
        let (a, b) = (ring[i], ring[(i + 1) % m]);
        ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt()
    };
    let total: f64 = (0..m).map(seg).sum();
    let mut out = Vec::with_capacity(n);
    let (mut i, mut acc) = (0usize, 0.0);
    for k in 0..n {
        let target = total * k as f64 / n as f64;
        while acc + seg(i) < target && i + 1 < m {
            acc += seg(i);
            i += 1;
        }
        let f = ((target - acc) / seg(i)).clamp(0.0, 1.0);
        let (a, b) = (ring[i], ring[(i + 1) % m]);
        out.push(std::array::from_fn(|c| a[c] + f * (b[c] - a[c])));
    }
    out
}

/// A test knot: the braid closure of `word` (mirrored through z = 0 if `mirror`), randomly
/// rotated, resampled to `n` points and displaced by uniform noise of amplitude `noise`
/// (strands are about 1 apart); seeded.
pub fn knot_curve(word: &[i32], mirror: bool, n: usize, noise: f64, seed: u64) -> Vec<Point> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut c = braid_closure(word, 8);
    if mirror {
        c.iter_mut().for_each(|p| p[2] = -p[2]);
    }
    let rot = super::geometry::random_rotation(&mut rng);
    resample_ring(&c, n)
        .into_iter()
        .map(|p| {
            let q: Point =
                std::array::from_fn(|r| rot[r][0] * p[0] + rot[r][1] * p[1] + rot[r][2] * p[2]);
            std::array::from_fn(|r| q[r] + noise * (2.0 * rng.gen::<f64>() - 1.0))
        })
        .collect()
}
