//! Initial conformations.

use super::{FiberError, Initial};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;
use std::f64::consts::PI;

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

/// Grid-point positions of the initial conformation (the fiber starts at rest).
pub fn initial_positions(
    initial: &Initial,
    s: &[f64],
    length: f64,
    seed: u64,
) -> Result<Vec<[f64; 3]>, FiberError> {
    match initial {
        Initial::RandomStraight => {
            let mut rng = ChaCha20Rng::seed_from_u64(seed);
            let z: f64 = rng.gen_range(-1.0..1.0);
            let phi: f64 = rng.gen_range(0.0..2.0 * PI);
            let r = (1.0 - z * z).sqrt();
            let dir = [r * phi.cos(), r * phi.sin(), z];
            let c: [f64; 3] = [rng.gen(), rng.gen(), rng.gen()];
            Ok(s.iter()
                .map(|&si| [0, 1, 2].map(|k| c[k] + (si - 0.5 * length) * dir[k]))
                .collect())
        }
        Initial::Mode { mode, amplitude } => {
            if *mode == 0 {
                return Err(FiberError::InvalidSetting {
                    field: "initial.mode".into(),
                    message: "modes are numbered from 1".into(),
                });
            }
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
            if a.abs() * free_free_mode(beta, length, 0.0).1.abs() >= 1.0 {
                return Err(FiberError::InvalidSetting {
                    field: "initial.amplitude".into(),
                    message: format!("{amplitude} is too large for mode {mode}: slope exceeds 1"),
                });
            }
            Ok(out)
        }
        Initial::Curve(curve) => resample_curve(curve, s, length),
    }
}

/// Resamples a polyline at arc lengths `s`, rescaled to total length `length`.
fn resample_curve(curve: &[[f64; 3]], s: &[f64], length: f64) -> Result<Vec<[f64; 3]>, FiberError> {
    let bad = |m: String| FiberError::InvalidSetting {
        field: "initial.file".into(),
        message: m,
    };
    if curve.len() < 2 {
        return Err(bad("a curve needs at least 2 points".into()));
    }
    let mut cum = vec![0.0];
    for (i, w) in curve.windows(2).enumerate() {
        let d = ((w[1][0] - w[0][0]).powi(2)
            + (w[1][1] - w[0][1]).powi(2)
            + (w[1][2] - w[0][2]).powi(2))
        .sqrt();
        if !d.is_finite() {
            return Err(bad(format!("point {} is not finite", i + 2)));
        }
        if d == 0.0 {
            return Err(bad(format!("points {} and {} coincide", i + 1, i + 2)));
        }
        cum.push(cum[i] + d);
    }
    let scale = length / cum[cum.len() - 1];
    let centre = curve[0];
    let mut out = Vec::with_capacity(s.len());
    let mut seg = 0;
    for &si in s {
        let target = si / scale;
        while seg + 2 < cum.len() && cum[seg + 1] < target {
            seg += 1;
        }
        let t = ((target - cum[seg]) / (cum[seg + 1] - cum[seg])).clamp(0.0, 1.0);
        let p = [0, 1, 2].map(|k| curve[seg][k] + t * (curve[seg + 1][k] - curve[seg][k]));
        out.push([0, 1, 2].map(|k| centre[k] + (p[k] - centre[k]) * scale));
    }
    Ok(out)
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
