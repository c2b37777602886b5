//! Finite-difference operators on the non-uniform grid.
//!
//! Weights from Fornberg's algorithm (B. Fornberg, "Generation of finite difference formulas on
//! arbitrarily spaced grids", Math. Comp. 51, 1988). On a non-uniform grid a stencil of m points
//! gives derivative d to order m − d, so derivative d at order p uses m = p + d points, centred
//! where the grid allows and shifted one-sided near the ends.

use std::ops::Range;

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

/// Rows per block of the interior kernels: 8 rows of a vector field are 24 lanes, six
/// 256-bit accumulators, enough independent sums to hide the add latency. The scalar kernel
/// takes two blocks at a time (four accumulators).
const ROWS: usize = 8;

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
    /// Whole blocks of [`ROWS`] centred rows (`start[i] = i - width / 2`).
    blocked: Range<usize>,
    /// Their weights block by block, k-major within a block (`[block][k][row]`), so that a block
    /// reads weight k of its rows from consecutive lanes.
    blocked_wt: Vec<f64>,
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
        let first = width / 2;
        let centred = n - width + 1;
        let blocked = first..first + centred / ROWS * ROWS;
        debug_assert!(blocked.clone().all(|i| start[i] + width / 2 == i));
        let blocked_wt = blocked
            .clone()
            .step_by(ROWS)
            .flat_map(|b| (0..width).flat_map(move |k| (b..b + ROWS).map(move |i| (i, k))))
            .map(|(i, k)| weights[i * width + k])
            .collect();
        Self {
            width,
            start,
            weights,
            blocked,
            blocked_wt,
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
        // The stencil width as a constant lets the compiler unroll the inner loops; the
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
            _ => self.apply3_rows(f, out, 0..out.len()),
        }
    }

    /// The blocked rows [`ROWS`] at a time, each row's sum in the same order as
    /// [`Self::apply3_rows`] (0.0, then + w_k f_k for k = 0, 1, …), so bit-identical to it; the
    /// other rows (boundary, remainder) row by row. Flattened, row r's component c is lane
    /// 3 r + c of the block and reads lane 3 r + c shifted by 3 k: the points stay interleaved,
    /// only the weights are spread over lanes.
    fn apply3_fixed<const W: usize>(&self, f: &[[f64; 3]], out: &mut [[f64; 3]]) {
        let Range { start, end } = self.blocked;
        self.apply3_rows(f, out, 0..start);
        self.apply3_rows(f, out, end..out.len());
        let f = &f.as_flattened()[3 * (start - W / 2)..];
        let blocks = self.blocked_wt.chunks_exact(W * ROWS);
        let out = out[start..end]
            .as_flattened_mut()
            .chunks_exact_mut(3 * ROWS);
        for (b, (w, o)) in blocks.zip(out).enumerate() {
            let x = &f[3 * ROWS * b..][..3 * (ROWS + W - 1)];
            let mut acc = [0.0; 3 * ROWS];
            for k in 0..W {
                for l in 0..3 * ROWS {
                    acc[l] += w[k * ROWS + l / 3] * x[3 * k + l];
                }
            }
            o.copy_from_slice(&acc);
        }
    }

    /// Rows `rows` one at a time.
    fn apply3_rows(&self, f: &[[f64; 3]], out: &mut [[f64; 3]], rows: Range<usize>) {
        for i in rows {
            let (lo, w) = self.row(i);
            let mut acc = [0.0; 3];
            for (wk, fk) in w.iter().zip(&f[lo..lo + self.width]) {
                acc[0] += wk * fk[0];
                acc[1] += wk * fk[1];
                acc[2] += wk * fk[2];
            }
            out[i] = acc;
        }
    }

    /// Applies the operator to a scalar field.
    pub fn apply(&self, f: &[f64], out: &mut [f64]) {
        match self.width {
            3 => self.apply_fixed::<3>(f, out),
            4 => self.apply_fixed::<4>(f, out),
            5 => self.apply_fixed::<5>(f, out),
            6 => self.apply_fixed::<6>(f, out),
            7 => self.apply_fixed::<7>(f, out),
            8 => self.apply_fixed::<8>(f, out),
            9 => self.apply_fixed::<9>(f, out),
            10 => self.apply_fixed::<10>(f, out),
            _ => self.apply_rows(f, out, 0..out.len()),
        }
    }

    /// The blocked rows two blocks at a time, each sum in the order of [`Self::apply_rows`];
    /// the other rows (an odd last block too) row by row.
    fn apply_fixed<const W: usize>(&self, f: &[f64], out: &mut [f64]) {
        let start = self.blocked.start;
        let end = start + self.blocked.len() / (2 * ROWS) * (2 * ROWS);
        self.apply_rows(f, out, 0..start);
        self.apply_rows(f, out, end..out.len());
        let f = &f[start - W / 2..];
        let pairs = self.blocked_wt.chunks_exact(2 * W * ROWS);
        let out = out[start..end].chunks_exact_mut(2 * ROWS);
        for (b, (w, o)) in pairs.zip(out).enumerate() {
            let x = &f[2 * ROWS * b..][..2 * ROWS + W - 1];
            // -0.0, where `Iterator::sum` of f64 starts.
            let mut acc = [-0.0; 2 * ROWS];
            for k in 0..W {
                for l in 0..2 * ROWS {
                    acc[l] += w[(l / ROWS * W + k) * ROWS + l % ROWS] * x[k + l];
                }
            }
            o.copy_from_slice(&acc);
        }
    }

    /// Rows `rows` one at a time.
    fn apply_rows(&self, f: &[f64], out: &mut [f64], rows: Range<usize>) {
        for i in rows {
            let (lo, w) = self.row(i);
            out[i] = w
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
    fn blocked_kernels_match_row_loop_bit_for_bit() {
        // Sizes with and without a partial last block; a stretch of ±0.0 makes whole rows sum
        // to signed zeros, where the initial accumulator shows.
        for n in [11, 40, 77, 131] {
            let s = super::super::grid::grid_points(3.0, n, 0.25);
            let val = |j: usize| match j % 40 {
                9..=26 if j.is_multiple_of(2) => 0.0,
                9..=26 => -0.0,
                _ => (1.3 * j as f64).sin(),
            };
            let f: Vec<f64> = (0..n).map(val).collect();
            let f3: Vec<[f64; 3]> = (0..n).map(|j| [val(j), val(j + 3), -val(j + 5)]).collect();
            for p in [2, 4, 6] {
                for d in 1..=4 {
                    let st = Stencil::new(&s, d, p);
                    let (mut new, mut old) = (vec![0.0; n], vec![0.0; n]);
                    st.apply(&f, &mut new);
                    st.apply_rows(&f, &mut old, 0..n);
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&new), bits(&old), "scalar n={n} p={p} d={d}");
                    let (mut new3, mut old3) = (vec![[0.0; 3]; n], vec![[0.0; 3]; n]);
                    st.apply3(&f3, &mut new3);
                    st.apply3_rows(&f3, &mut old3, 0..n);
                    assert_eq!(
                        bits(new3.as_flattened()),
                        bits(old3.as_flattened()),
                        "vector n={n} p={p} d={d}"
                    );
                }
            }
        }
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
