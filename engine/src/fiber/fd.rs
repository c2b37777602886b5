//! Finite-difference operators on the non-uniform grid.
//!
//! Weights from Fornberg's algorithm (B. Fornberg, "Generation of finite difference formulas on
//! arbitrarily spaced grids", Math. Comp. 51, 1988). On a non-uniform grid a stencil of m points
//! gives derivative d to order m − d, so derivative d at order p uses m = p + d points, centred
//! where the grid allows and shifted one-sided near the ends.

/// Fornberg weights: `w[d][j]` approximates the d-th derivative at `z` from values at `x[j]`,
/// for d = 0..=max_derivative.
pub fn fornberg_weights(z: f64, x: &[f64], max_derivative: usize) -> Vec<Vec<f64>> {
    let n = x.len();
    let m = max_derivative;
    let mut c = vec![vec![0.0; n]; m + 1];
    let mut c1 = 1.0;
    let mut c4 = x[0] - z;
    c[0][0] = 1.0;
    for i in 1..n {
        let mn = i.min(m);
        let mut c2 = 1.0;
        let c5 = c4;
        c4 = x[i] - z;
        for j in 0..i {
            let c3 = x[i] - x[j];
            c2 *= c3;
            if j == i - 1 {
                for k in (1..=mn).rev() {
                    c[k][i] = c1 * (k as f64 * c[k - 1][i - 1] - c5 * c[k][i - 1]) / c2;
                }
                c[0][i] = -c1 * c5 * c[0][i - 1] / c2;
            }
            for k in (1..=mn).rev() {
                c[k][j] = (c4 * c[k][j] - k as f64 * c[k - 1][j]) / c3;
            }
            c[0][j] = c4 * c[0][j] / c3;
        }
        c1 = c2;
    }
    c
}

/// One derivative operator: for point i, `weights[i*width..(i+1)*width]` act on points
/// `start[i]..start[i]+width`.
#[derive(Clone, Debug)]
pub struct Stencil {
    /// Points per row of the stencil.
    pub width: usize,
    /// First point that row i acts on.
    pub start: Vec<usize>,
    /// Row-major weights, `width` per point.
    pub weights: Vec<f64>,
}

impl Stencil {
    /// Derivative `d` of order `p` on grid `s`.
    pub fn new(s: &[f64], d: usize, p: usize) -> Self {
        let n = s.len();
        let width = (p + d).min(n);
        let mut start = Vec::with_capacity(n);
        let mut weights = Vec::with_capacity(n * width);
        for i in 0..n {
            let lo = i.saturating_sub(width / 2).min(n - width);
            let w = fornberg_weights(s[i], &s[lo..lo + width], d);
            start.push(lo);
            weights.extend_from_slice(&w[d]);
        }
        Self {
            width,
            start,
            weights,
        }
    }

    #[inline]
    /// Row i: its first point and its weights.
    pub fn row(&self, i: usize) -> (usize, &[f64]) {
        (
            self.start[i],
            &self.weights[i * self.width..(i + 1) * self.width],
        )
    }

    /// Applies the operator to a vector field.
    pub fn apply3(&self, f: &[[f64; 3]], out: &mut [[f64; 3]]) {
        // The stencil width as a constant lets the compiler unroll the inner loop; the
        // summation order is the same for every width, so so are the results.
        match self.width {
            3 => self.apply3_fixed::<3>(f, out),
            4 => self.apply3_fixed::<4>(f, out),
            5 => self.apply3_fixed::<5>(f, out),
            6 => self.apply3_fixed::<6>(f, out),
            7 => self.apply3_fixed::<7>(f, out),
            8 => self.apply3_fixed::<8>(f, out),
            9 => self.apply3_fixed::<9>(f, out),
            10 => self.apply3_fixed::<10>(f, out),
            _ => self.apply3_any(f, out),
        }
    }

    fn apply3_fixed<const W: usize>(&self, f: &[[f64; 3]], out: &mut [[f64; 3]]) {
        let rows = self.weights.chunks_exact(W).zip(&self.start);
        for (o, (w, &lo)) in out.iter_mut().zip(rows) {
            let w: &[f64; W] = w.try_into().expect("chunks of W");
            let fk: &[[f64; 3]; W] = f[lo..lo + W].try_into().expect("W points");
            let mut acc = [0.0; 3];
            for k in 0..W {
                acc[0] += w[k] * fk[k][0];
                acc[1] += w[k] * fk[k][1];
                acc[2] += w[k] * fk[k][2];
            }
            *o = acc;
        }
    }

    fn apply3_any(&self, f: &[[f64; 3]], out: &mut [[f64; 3]]) {
        for (i, o) in out.iter_mut().enumerate() {
            let (lo, w) = self.row(i);
            let mut acc = [0.0; 3];
            for (wk, fk) in w.iter().zip(&f[lo..lo + self.width]) {
                acc[0] += wk * fk[0];
                acc[1] += wk * fk[1];
                acc[2] += wk * fk[2];
            }
            *o = acc;
        }
    }

    /// Applies the operator to a scalar field.
    pub fn apply(&self, f: &[f64], out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            let (lo, w) = self.row(i);
            *o = w
                .iter()
                .zip(&f[lo..lo + self.width])
                .map(|(a, b)| a * b)
                .sum();
        }
    }
}

/// First to fourth derivatives on one grid.
#[derive(Clone, Debug)]
pub struct Derivatives {
    /// `d[k]` is the (k + 1)-th derivative.
    pub d: [Stencil; 4],
}

impl Derivatives {
    /// Fornberg weights of accuracy `order` for the first four derivatives on the grid `s`.
    pub fn new(s: &[f64], order: usize) -> Self {
        Self {
            d: [1, 2, 3, 4].map(|k| Stencil::new(s, k, order)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fornberg_reproduces_centred_formulas() {
        let w = fornberg_weights(0.0, &[-1.0, 0.0, 1.0], 2);
        assert!((w[1][0] + 0.5).abs() < 1e-15 && (w[1][2] - 0.5).abs() < 1e-15);
        assert!((w[2][0] - 1.0).abs() < 1e-15 && (w[2][1] + 2.0).abs() < 1e-15);
    }

    #[test]
    fn observed_order_on_clustered_grid() {
        // d^k/ds^k sin(s) on the clustered grid: the error falls as N^-p.
        for p in [2, 4, 6] {
            for d in 1..=4 {
                let err = |n: usize| {
                    let s = super::super::grid::grid_points(3.0, n, 0.25);
                    let st = Stencil::new(&s, d, p);
                    let f: Vec<f64> = s.iter().map(|x| x.sin()).collect();
                    let mut out = vec![0.0; n];
                    st.apply(&f, &mut out);
                    let exact = |x: f64| [x.cos(), -x.sin(), -x.cos(), x.sin()][d - 1];
                    s.iter()
                        .zip(&out)
                        .map(|(x, o)| (o - exact(*x)).abs())
                        .fold(0.0, f64::max)
                };
                // Coarse enough that the sixth-order fourth derivative stays above round-off.
                let (e1, e2) = (err(20), err(40));
                let observed = (e1 / e2).log2();
                assert!(
                    observed > p as f64 - 0.5,
                    "p={p} d={d}: observed order {observed:.2} ({e1:.2e} → {e2:.2e})"
                );
            }
        }
    }
}
