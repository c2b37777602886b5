//! The non-uniform grid: s(ξ) = λ (ξ − c sin(2πξ) / 2π) on uniform ξ ∈ [0, 1], which clusters
//! points towards the free ends (spacing λ(1 − c)/(N − 1) there, λ(1 + c)/(N − 1) mid-fiber)
//! where one-sided stencils and the boundary conditions need the resolution.

use std::f64::consts::PI;

/// Arc-length coordinates of the N grid points.
pub fn grid_points(length: f64, n: usize, clustering: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let xi = i as f64 / (n - 1) as f64;
            let s = length * (xi - clustering * (2.0 * PI * xi).sin() / (2.0 * PI));
            // Pin the ends exactly.
            if i == n - 1 {
                length
            } else {
                s
            }
        })
        .collect()
}

/// Largest spacing between consecutive grid points.
pub fn widest_spacing(length: f64, n: usize, clustering: f64) -> f64 {
    let s = grid_points(length, n, clustering);
    s.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max)
}

/// Smallest N whose widest spacing is at most `spacing`.
pub fn points_for_spacing(length: f64, spacing: f64, clustering: f64) -> usize {
    let mut n = ((length * (1.0 + clustering) / spacing).ceil() as usize + 1).max(2);
    while widest_spacing(length, n, clustering) > spacing {
        n += 1;
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_is_monotone_and_clustered() {
        let s = grid_points(4.0, 101, 0.25);
        assert_eq!(s[0], 0.0);
        assert_eq!(s[100], 4.0);
        assert!(s.windows(2).all(|w| w[1] > w[0]));
        let end = s[1] - s[0];
        let mid = s[51] - s[50];
        assert!((end / mid - 0.75 / 1.25).abs() < 1e-2);
        let n = points_for_spacing(4.0, 0.02, 0.25);
        assert!(widest_spacing(4.0, n, 0.25) <= 0.02);
        assert!(widest_spacing(4.0, n - 1, 0.25) > 0.02);
    }
}
