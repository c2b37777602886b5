//! Initial conformations.

use super::Initial;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;
use std::f64::consts::PI;

/// An open trefoil tied in the middle of a fiber of arc length `length`: the classic
/// trefoil (sin t + 2 sin 2t, cos t − 2 cos 2t, −sin 3t), scaled so that its strands come no
/// closer than `strand_gap`, opened at its outermost point, and continued at both cut ends by
/// an arc of radius `bend` turning outwards (+x) into straight parallel tails. The curve is then
/// smoothed with a Gaussian of width `bend / 2` in arc length, so that its curvature is
/// continuous (a jump in X_ss is an unbounded bending force), and sampled every `bend / 40`.
/// The knotted part is about 23.7 strand gaps long (the ideal trefoil: 16.4 tube diameters).
pub fn open_trefoil(length: f64, strand_gap: f64, bend: f64) -> Vec<[f64; 3]> {
    let path = trefoil_with_tails(length, strand_gap, bend);
    let h = bend / 40.0;
    smoothed(&resample_by_arclength(&path, h), h, 0.5 * bend)
}

/// The polyline before smoothing: the opened trefoil, its two turning arcs and its straight
/// tails, `length` long in all.
fn trefoil_with_tails(length: f64, strand_gap: f64, bend: f64) -> Vec<[f64; 3]> {
    let curve = |t: f64| {
        [
            t.sin() + 2.0 * (2.0 * t).sin(),
            t.cos() - 2.0 * (2.0 * t).cos(),
            -(3.0 * t).sin(),
        ]
    };
    let tangent = |t: f64| {
        let d = [
            t.cos() + 4.0 * (2.0 * t).cos(),
            -t.sin() + 4.0 * (2.0 * t).sin(),
            -3.0 * (3.0 * t).cos(),
        ];
        let n = norm(d);
        d.map(|v| v / n)
    };
    // The unit trefoil's closest strands are 1.2143 apart; it moves 4.1 per unit t at its
    // outermost point (t = 0.86677, x maximal, tangent ⟂ x).
    let scale = strand_gap / 1.2143;
    let tip = 0.86677;
    let half_gap = 0.5 * (strand_gap + 2.0 * bend) / (4.1 * scale);
    let (t0, t1) = (tip + half_gap, tip + 2.0 * PI - half_gap);
    let mut knot: Vec<[f64; 3]> = (0..=4000)
        .map(|k| curve(t0 + (t1 - t0) * k as f64 / 4000.0).map(|v| v * scale))
        .collect();
    let back = turn_to_x(knot[0], tangent(t0).map(|v| -v), bend);
    let front = turn_to_x(knot[knot.len() - 1], tangent(t1), bend);
    let mut path: Vec<[f64; 3]> = back.into_iter().rev().collect();
    path.append(&mut knot);
    path.extend(front);
    let core: f64 = path.windows(2).map(|w| norm(sub(w[1], w[0]))).sum();
    let tail = 0.5 * (length - core);
    let (first, last) = (path[0], path[path.len() - 1]);
    path.insert(0, [first[0] + tail, first[1], first[2]]);
    path.push([last[0] + tail, last[1], last[2]]);
    path
}

/// From a cut end at p with outward unit direction d: the arc of radius `bend` that turns d
/// into +x.
fn turn_to_x(p: [f64; 3], d: [f64; 3], bend: f64) -> Vec<[f64; 3]> {
    let ex = [1.0, 0.0, 0.0];
    let c = d[0].clamp(-1.0, 1.0);
    let u = sub(ex, d.map(|v| v * c));
    let u = u.map(|v| v / norm(u));
    let phi = c.acos();
    (1..=200)
        .map(|k| {
            let f = phi * k as f64 / 200.0;
            [0, 1, 2].map(|i| p[i] + bend * (f.sin() * d[i] + (1.0 - f.cos()) * u[i]))
        })
        .collect()
}

/// Points `h` apart smoothed with a Gaussian of width `sigma`; the straight tails are
/// extended linearly beyond the ends so that the ends stay straight.
fn smoothed(uniform: &[[f64; 3]], h: f64, sigma: f64) -> Vec<[f64; 3]> {
    let w = (4.0 * sigma / h).ceil() as isize;
    let weights: Vec<f64> = (-w..=w)
        .map(|k| (-0.5 * (k as f64 * h / sigma).powi(2)).exp())
        .collect();
    let total: f64 = weights.iter().sum();
    let n = uniform.len() as isize;
    let at = |k: isize| -> [f64; 3] {
        let (i, o, dir) = if k < 0 {
            (0, -k, sub(uniform[0], uniform[1]))
        } else if k >= n {
            (
                n - 1,
                k - n + 1,
                sub(uniform[(n - 1) as usize], uniform[(n - 2) as usize]),
            )
        } else {
            (k, 0, [0.0; 3])
        };
        [0, 1, 2].map(|c| uniform[i as usize][c] + o as f64 * dir[c])
    };
    (0..n)
        .map(|k| {
            let mut p = [0.0; 3];
            for (j, wj) in (-w..=w).zip(&weights) {
                let q = at(k + j);
                (0..3).for_each(|c| p[c] += wj * q[c] / total);
            }
            p
        })
        .collect()
}

/// Points every `h` of arc length along the polyline `path` (its end included).
fn resample_by_arclength(path: &[[f64; 3]], h: f64) -> Vec<[f64; 3]> {
    let mut out = vec![path[0]];
    let (mut seg, mut along, mut next) = (0, 0.0, h);
    let total: f64 = path.windows(2).map(|w| norm(sub(w[1], w[0]))).sum();
    while next < total && seg + 1 < path.len() {
        let len = norm(sub(path[seg + 1], path[seg]));
        if along + len >= next {
            let f = (next - along) / len;
            out.push([0, 1, 2].map(|c| path[seg][c] + f * (path[seg + 1][c] - path[seg][c])));
            next += h;
        } else {
            along += len;
            seg += 1;
        }
    }
    out.push(path[path.len() - 1]);
    out
}

/// A helix along z of radius `radius` and pitch `pitch` with arc length `length`, sampled at
/// 4000 points: a long fiber packed into a 2r × 2r × (length · pitch / 2π r) box. With a pitch
/// below 2 r0 every turn presses on the next from the start (the dense-contact benchmark and
/// the tangled-start tests).
pub fn packed_helix(length: f64, radius: f64, pitch: f64) -> Vec<[f64; 3]> {
    let c = pitch / (2.0 * PI);
    let turns = length / (radius * radius + c * c).sqrt();
    let n = 4000;
    (0..n)
        .map(|k| {
            let t = turns * k as f64 / (n - 1) as f64;
            [radius * t.cos(), radius * t.sin(), c * t]
        })
        .collect()
}

/// kλ of free–free beam mode `n` (n ≥ 1): the n-th positive root of cos β cosh β = 1.
pub fn free_free_wavenumber(n: usize) -> f64 {
    let mut b = (n as f64 + 0.5) * PI;
    for _ in 0..50 {
        let f = b.cos() * b.cosh() - 1.0;
        let df = -b.sin() * b.cosh() + b.cos() * b.sinh();
        let step = f / df;
        b -= step;
        if step.abs() < 1e-14 * b {
            break;
        }
    }
    b
}

/// Free–free beam mode shape φ(x) on [0, λ], and its derivative, for kλ = `beta`.
pub fn free_free_mode(beta: f64, length: f64, x: f64) -> (f64, f64) {
    let k = beta / length;
    let sigma = (beta.cosh() - beta.cos()) / (beta.sinh() - beta.sin());
    let kx = k * x;
    let phi = kx.cosh() + kx.cos() - sigma * (kx.sinh() + kx.sin());
    let dphi = k * (kx.sinh() - kx.sin() - sigma * (kx.cosh() + kx.cos()));
    (phi, dphi)
}

/// Grid-point positions of the initial conformation (the fiber starts at rest), which
/// [`Initial::validate`] has accepted.
pub fn initial_positions(initial: &Initial, s: &[f64], length: f64, seed: u64) -> Vec<[f64; 3]> {
    match initial {
        Initial::RandomStraight => {
            let mut rng = ChaCha20Rng::seed_from_u64(seed);
            let z: f64 = rng.gen_range(-1.0..1.0);
            let phi: f64 = rng.gen_range(0.0..2.0 * PI);
            let r = (1.0 - z * z).sqrt();
            let dir = [r * phi.cos(), r * phi.sin(), z];
            let c: [f64; 3] = [rng.gen(), rng.gen(), rng.gen()];
            s.iter()
                .map(|&si| [0, 1, 2].map(|k| c[k] + (si - 0.5 * length) * dir[k]))
                .collect()
        }
        Initial::Mode { mode, amplitude } => {
            let beta = free_free_wavenumber(*mode);
            // y = a φ(s) normalised so that max |y| = a at the ends (|φ(0)| = 2); x chosen so
            // that |X_s| = 1 exactly: x' = sqrt(1 − y'^2), integrated with fine trapezoids.
            let a = amplitude / 2.0;
            let mut out = Vec::with_capacity(s.len());
            let mut x = 0.0;
            let mut prev_s = 0.0;
            let slope = |t: f64| {
                let d = a * free_free_mode(beta, length, t).1;
                (1.0 - d * d).max(0.0).sqrt()
            };
            for &si in s {
                let sub = 32;
                let h = (si - prev_s) / sub as f64;
                for k in 0..sub {
                    let t0 = prev_s + k as f64 * h;
                    x += 0.5 * h * (slope(t0) + slope(t0 + h));
                }
                prev_s = si;
                out.push([
                    x - 0.5 * length,
                    a * free_free_mode(beta, length, si).0,
                    0.0,
                ]);
            }
            out
        }
        Initial::Curve(curve) => resample_curve(curve, s, length),
    }
}

/// Why a given curve cannot start a run; `point` counts the curve's points from 1.
#[derive(Clone, Debug, PartialEq)]
pub struct CurveError {
    /// The offending point, counted from 1.
    pub point: usize,
    /// What is wrong with it.
    pub message: String,
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Checks a curve given as points, after it is rescaled to `length`: finite, no repeated
/// points, no kink (the spline through the points bending with a radius of curvature below
/// `radius`) and no overlap (two segments further apart than π r0 along the arc, as for
/// contact, but closer than `radius` in space).
pub fn check_curve(curve: &[[f64; 3]], length: f64, radius: f64) -> Result<(), CurveError> {
    let err = |point: usize, message: String| Err(CurveError { point, message });
    if curve.len() < 4 {
        return err(
            curve.len(),
            format!("a curve needs at least 4 points, found {}", curve.len()),
        );
    }
    if let Some(k) = curve.iter().position(|p| !p.iter().all(|v| v.is_finite())) {
        return err(k + 1, "the point is not finite".into());
    }
    let seg: Vec<f64> = curve.windows(2).map(|w| norm(sub(w[1], w[0]))).collect();
    if let Some(k) = seg.iter().position(|&d| d == 0.0) {
        return err(k + 2, format!("the point repeats point {}", k + 1));
    }
    // Kinks are judged on the spline that the grid will follow (a coarse polyline's corner
    // is rounded over a segment, which is not a kink).
    let per_segment = 8;
    let (dense, cum) = spline_samples(curve, per_segment);
    let scale = length / cum[cum.len() - 1];
    for v in 1..dense.len() - 1 {
        let (a, b) = (sub(dense[v], dense[v - 1]), sub(dense[v + 1], dense[v]));
        let (la, lb) = (norm(a), norm(b));
        let angle = (dot(a, b) / (la * lb)).clamp(-1.0, 1.0).acos();
        let r = 0.5 * (la + lb) * scale / angle.max(1e-300);
        if r < radius {
            let point = (v + per_segment / 2) / per_segment + 1;
            return err(
                point,
                format!("a kink: the curve bends with a radius of curvature {r:.3e}, below the fiber radius {radius}; give a smoother curve"),
            );
        }
    }
    let scale = length / seg.iter().sum::<f64>();
    // Overlaps: O(n²) over segment pairs, fine for the curves a user writes by hand or by
    // script (a cell list is not worth it here).
    // Segments closer than π r0 along the arc are neighbours (as for contact).
    let mut arc = vec![0.0];
    for d in &seg {
        arc.push(arc[arc.len() - 1] + d * scale);
    }
    for a in 0..seg.len() {
        for b in a + 2..seg.len() {
            if arc[b] - arc[a + 1] < std::f64::consts::PI * radius {
                continue;
            }
            let d = segment_distance(curve[a], curve[a + 1], curve[b], curve[b + 1]) * scale;
            if d < radius {
                return err(
                    b + 1,
                    format!("the segment from point {} comes within {d:.3e} of the segment from point {} (less than the fiber radius {radius}): the curve crosses or overlaps itself", b + 1, a + 1),
                );
            }
        }
    }
    Ok(())
}

/// Distance between segments p1p2 and q1q2.
fn segment_distance(p1: [f64; 3], p2: [f64; 3], q1: [f64; 3], q2: [f64; 3]) -> f64 {
    super::contact::closest_parameters(p1, p2, q1, q2).2
}

/// Catmull–Rom point of segment k at parameter t ∈ [0, 1] (end tangents by reflection).
fn catmull_rom(c: &[[f64; 3]], k: usize, t: f64) -> [f64; 3] {
    let n = c.len();
    let p1 = c[k];
    let p2 = c[k + 1];
    let p0 = if k == 0 {
        [0, 1, 2].map(|i| 2.0 * p1[i] - p2[i])
    } else {
        c[k - 1]
    };
    let p3 = if k + 2 >= n {
        [0, 1, 2].map(|i| 2.0 * p2[i] - p1[i])
    } else {
        c[k + 2]
    };
    let (t2, t3) = (t * t, t * t * t);
    [0, 1, 2].map(|i| {
        0.5 * (2.0 * p1[i]
            + (p2[i] - p0[i]) * t
            + (2.0 * p0[i] - 5.0 * p1[i] + 4.0 * p2[i] - p3[i]) * t2
            + (3.0 * p1[i] - p0[i] - 3.0 * p2[i] + p3[i]) * t3)
    })
}

/// Catmull–Rom samples through the points, `per_segment` per segment, and their cumulative
/// arc length.
fn spline_samples(curve: &[[f64; 3]], per_segment: usize) -> (Vec<[f64; 3]>, Vec<f64>) {
    let mut dense = vec![curve[0]];
    for k in 0..curve.len() - 1 {
        for m in 1..=per_segment {
            dense.push(catmull_rom(curve, k, m as f64 / per_segment as f64));
        }
    }
    let mut cum = vec![0.0];
    for w in dense.windows(2) {
        cum.push(cum[cum.len() - 1] + norm(sub(w[1], w[0])));
    }
    (dense, cum)
}

/// Quintic ramp 10u³ − 15u⁴ + 6u⁵: 0 at u = 0 with two vanishing derivatives, 1 at u = 1.
fn ramp(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * u * (10.0 + u * (-15.0 + 6.0 * u))
}

/// Rotates `v` about the unit `axis` by `angle` (Rodrigues).
fn rotate(v: [f64; 3], axis: [f64; 3], angle: f64) -> [f64; 3] {
    let (s, c) = angle.sin_cos();
    let kxv = [
        axis[1] * v[2] - axis[2] * v[1],
        axis[2] * v[0] - axis[0] * v[2],
        axis[0] * v[1] - axis[1] * v[0],
    ];
    let kv = dot(axis, v);
    [0, 1, 2].map(|i| v[i] * c + kxv[i] * s + axis[i] * kv * (1.0 - c))
}

/// Length of the end layer that `resample_curve` straightens: 5 % of the fiber, at least
/// eight grid spacings at the ends.
pub fn end_layer(s: &[f64]) -> f64 {
    let length = s[s.len() - 1] - s[0];
    (0.05 * length).max(8.0 * (s[1] - s[0]))
}

/// Puts a given curve on the grid: a Catmull–Rom spline through its points, rescaled to the
/// fiber length and sampled at arc lengths `s`, rebuilt from unit segment directions so that
/// every segment has exactly its grid length. The free ends need X_ss = X_sss = 0, which a
/// curve from a file rarely meets: in an end layer of length [`end_layer`] the turning of the
/// tangent between segments is scaled by a quintic ramp that vanishes, with its first two
/// derivatives, at the end. Curvature and its derivative thus go to zero at both ends, and
/// the rest of the curve is untouched (the ends are bent by at most the layer's total
/// turning).
fn resample_curve(curve: &[[f64; 3]], s: &[f64], length: f64) -> Vec<[f64; 3]> {
    // Dense spline samples and their cumulative arc length.
    let (dense, cum) = spline_samples(curve, (4 * s.len() / curve.len()).max(8));
    let scale = length / cum[cum.len() - 1];
    let mut on_grid = Vec::with_capacity(s.len());
    let mut seg = 0;
    for &si in s {
        let target = si / scale;
        while seg + 2 < cum.len() && cum[seg + 1] < target {
            seg += 1;
        }
        let t = ((target - cum[seg]) / (cum[seg + 1] - cum[seg])).clamp(0.0, 1.0);
        on_grid.push(
            [0, 1, 2].map(|k| (dense[seg][k] + t * (dense[seg + 1][k] - dense[seg][k])) * scale),
        );
    }
    let n = s.len();
    let mut dir: Vec<[f64; 3]> = on_grid
        .windows(2)
        .map(|w| {
            let d = sub(w[1], w[0]);
            d.map(|v| v / norm(d))
        })
        .collect();
    let layer = end_layer(s);
    // Forward end: walk from the layer boundary to s = 0, re-applying each original turn
    // scaled by the ramp at that segment's distance from the end.
    let relax = |dir: &mut Vec<[f64; 3]>, order: Vec<usize>, dist: &dyn Fn(usize) -> f64| {
        let original = dir.clone();
        for w in order.windows(2) {
            let (inner, outer) = (w[0], w[1]);
            let (a, b) = (original[inner], original[outer]);
            let axis = [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ];
            let sin = norm(axis);
            let angle = sin.atan2(dot(a, b));
            dir[outer] = if sin > 0.0 {
                rotate(
                    dir[inner],
                    axis.map(|v| v / sin),
                    ramp(dist(outer) / layer) * angle,
                )
            } else {
                dir[inner]
            };
        }
    };
    let mid = |i: usize| 0.5 * (s[i] + s[i + 1]);
    let first: Vec<usize> = (0..n - 1).filter(|&i| mid(i) < layer).collect();
    if let Some(&boundary) = first.last() {
        let order: Vec<usize> = (0..=(boundary + 1).min(n - 2)).rev().collect();
        relax(&mut dir, order, &|i| mid(i) - s[0]);
    }
    let last: Vec<usize> = (0..n - 1).filter(|&i| s[n - 1] - mid(i) < layer).collect();
    if let Some(&boundary) = last.first() {
        let order: Vec<usize> = (boundary.saturating_sub(1)..n - 1).collect();
        relax(&mut dir, order, &|i| s[n - 1] - mid(i));
    }
    let mut out = Vec::with_capacity(n);
    out.push(on_grid[0]);
    for i in 0..n - 1 {
        let h = s[i + 1] - s[i];
        let p = out[i];
        out.push([0, 1, 2].map(|k| p[k] + h * dir[i][k]));
    }
    // Keep the centre of the given curve where it was.
    let (c0, c1) = (centroid(&on_grid), centroid(&out));
    out.into_iter()
        .map(|p| [0, 1, 2].map(|k| p[k] - c1[k] + c0[k]))
        .collect()
}

fn centroid(x: &[[f64; 3]]) -> [f64; 3] {
    let n = x.len() as f64;
    x.iter().fold([0.0; 3], |a, p| {
        [a[0] + p[0] / n, a[1] + p[1] / n, a[2] + p[2] / n]
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beam_wavenumbers_match_the_classical_values() {
        for (n, b) in [(1, 4.7300), (2, 7.8532), (3, 10.9956), (4, 14.1372)] {
            assert!((free_free_wavenumber(n) - b).abs() < 1e-4, "mode {n}");
        }
    }

    #[test]
    fn mode_satisfies_free_end_conditions() {
        let beta = free_free_wavenumber(2);
        let h = 1e-4;
        let f = |x: f64| free_free_mode(beta, 2.0, x).0;
        // φ'' ≈ 0 at both ends.
        for x0 in [h, 2.0 - h] {
            let d2 = (f(x0 + h) - 2.0 * f(x0) + f(x0 - h)) / (h * h);
            assert!(d2.abs() < 1e-2 * (beta / 2.0).powi(2), "{d2}");
        }
    }
}
