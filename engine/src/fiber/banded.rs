//! Banded LU with threshold pivoting (LAPACK's gbtrf/gbtrs, with a relaxed pivot choice),
//! O(N · kl · (kl+ku)). The fiber's implicit operators are banded with half-widths set by the
//! FD stencils.
//!
//! Threshold pivoting keeps the diagonal entry as pivot unless it is below
//! [`PIVOT_THRESHOLD`] times the largest entry of its column. Partial pivoting (threshold 1)
//! swapped rows in 3–100 % of the columns of the fiber's operators, and every swap widens a
//! row of U from ku to kl + ku; at 0.1 the swaps drop to 0–3 % and the factorisation costs
//! about half, while the growth of the entries stays bounded by (1 + 1/τ) per elimination
//! step (measured: solutions agree with partial pivoting to ~1e-11 relative).

use super::fd::Stencil;

/// The pivot threshold τ of every factorisation: row k stays the pivot row while
/// |a_kk| ≥ τ · max_i |a_ik|.
pub const PIVOT_THRESHOLD: f64 = 0.1;

/// A square banded matrix, row-major band storage: row i holds columns i−kl ..= i+ku+kl (the
/// extra kl columns receive fill-in from pivoting).
#[derive(Clone, Debug)]
pub struct BandedLu {
    n: usize,
    kl: usize,
    ku: usize,
    /// Row stride = kl + ku + kl + 1; entry (i, j) at i*stride + (j + kl − i).
    data: Vec<f64>,
    pivots: Vec<usize>,
    /// Last column holding a non-zero of each row of U (i + ku unless pivoting filled it in):
    /// row operations stop there, so a factorisation that never pivots costs N·kl·ku.
    row_end: Vec<usize>,
    /// 1 / U_kk: multiplications instead of divisions in the factor and the back-substitution.
    inv_diag: Vec<f64>,
    /// Last structurally non-zero column of each row as assembled (default: i + ku).
    extent: Vec<usize>,
    /// First structurally non-zero column of each row as assembled (default: i − kl).
    start: Vec<usize>,
    /// During the factorisation: a column at or before the first non-zero of each row, as
    /// `start` widened by pivoting; the pivot search of column k stops at the last row that
    /// can hold a non-zero there.
    first: Vec<usize>,
    /// Last row holding a non-zero multiplier of each column of L: the forward substitution
    /// stops there.
    col_end: Vec<usize>,
    /// τ of the pivot choice ([`PIVOT_THRESHOLD`]; 1 is partial pivoting).
    pivot_threshold: f64,
    /// (rows below the diagonal, columns right of it) of a column of the band's interior as
    /// assembled: the columns of that shape that do not pivot take the kernels compiled for
    /// it ([`Shape`]).
    shape: Shape,
    /// Whether each row's first structural column is at or after the previous row's (an FD
    /// operator's are): then [`BandedLu::clear_fill`] need not clear the whole band.
    monotone_start: bool,
    factored: bool,
}

/// The shape (R, C) of a column k of the elimination: multipliers in rows k+1 ..= k+R, each
/// updating columns k+1 ..= k+C. In the interior of an FD operator every column has the
/// same shape (R, C) = (w/2, w − w/2 − 1) for the widest interior stencil of w points, and
/// pivots are rare, so nearly all the work runs in loops of constant length: unrolled, without
/// the loop and bounds overhead that dominated columns of 5–7 short rows. Other columns, the
/// ends and pivots, take the general loops; both perform the same operations in the same order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Shape(usize, usize);

/// Calls `$body` with the constants `$r`, `$c` of `$shape` where it is one of the FD
/// operators' interior shapes (FD2–FD6: the tension's D2 and the implicit operator's D4), and
/// with (0, 0), the general loops for every column, otherwise.
macro_rules! with_shape {
    ($shape:expr, $r:ident, $c:ident => $body:expr) => {
        match $shape {
            Shape(2, 1) => {
                const $r: usize = 2;
                const $c: usize = 1;
                $body
            }
            Shape(3, 2) => {
                const $r: usize = 3;
                const $c: usize = 2;
                $body
            }
            Shape(4, 3) => {
                const $r: usize = 4;
                const $c: usize = 3;
                $body
            }
            Shape(5, 4) => {
                const $r: usize = 5;
                const $c: usize = 4;
                $body
            }
            _ => {
                const $r: usize = 0;
                const $c: usize = 0;
                $body
            }
        }
    };
}

#[derive(Debug, Clone, PartialEq)]
pub struct SingularMatrix {
    pub row: usize,
}

impl BandedLu {
    pub fn new(n: usize, kl: usize, ku: usize) -> Self {
        let stride = 2 * kl + ku + 1;
        let mut lu = Self {
            n,
            kl,
            ku,
            data: vec![0.0; n * stride],
            pivots: vec![0; n],
            row_end: vec![0; n],
            inv_diag: vec![0.0; n],
            col_end: vec![0; n],
            extent: (0..n).map(|i| (i + ku).min(n.saturating_sub(1))).collect(),
            start: (0..n).map(|i| i.saturating_sub(kl)).collect(),
            first: vec![0; n],
            pivot_threshold: PIVOT_THRESHOLD,
            shape: Shape(0, 0),
            monotone_start: true,
            factored: false,
        };
        lu.structure_set();
        lu
    }

    #[cfg(test)]
    /// The same matrix factorised with pivot threshold `tau` in (0, 1] (1: partial pivoting).
    pub fn with_pivot_threshold(mut self, tau: f64) -> Self {
        assert!(
            tau > 0.0 && tau <= 1.0,
            "pivot threshold {tau} outside (0, 1]"
        );
        self.pivot_threshold = tau;
        self
    }

    #[cfg(test)]
    /// Number of row swaps of the last factorisation.
    pub fn pivot_count(&self) -> usize {
        self.pivots
            .iter()
            .enumerate()
            .filter(|&(k, &p)| p != k)
            .count()
    }

    /// The band of the operator assembled from `rows`: each (row, stencil, at) adds the
    /// stencil's row at point `at` to matrix row `row`. The half-widths are exact and each
    /// row's extent is its last column, so that the factorisation skips the band's structural
    /// zeros.
    pub fn for_stencil_rows(n: usize, rows: &[(usize, &Stencil, usize)]) -> Self {
        let (mut kl, mut ku) = (0, 0);
        let (mut first, mut last): (Vec<usize>, Vec<usize>) = ((0..n).collect(), (0..n).collect());
        for &(row, op, at) in rows {
            let (lo, _) = op.row(at);
            let end = lo + op.width - 1;
            kl = kl.max(row.saturating_sub(lo));
            ku = ku.max(end.saturating_sub(row));
            first[row] = first[row].min(lo);
            last[row] = last[row].max(end);
        }
        let mut lu = Self::new(n, kl, ku);
        lu.start = first;
        lu.set_row_extents(&last);
        lu
    }

    /// What follows from the rows' structure: the interior's shape, and whether the rows'
    /// first columns increase.
    fn structure_set(&mut self) {
        self.shape = self.interior_shape();
        self.monotone_start = self.start.windows(2).all(|w| w[0] <= w[1]);
    }

    /// The shape of the middle column before pivoting, from the rows' extents: that of the
    /// interior.
    fn interior_shape(&self) -> Shape {
        if self.n == 0 {
            return Shape(0, 0);
        }
        let k = self.n / 2;
        let last = (k..=(k + self.kl).min(self.n - 1))
            .rev()
            .find(|&i| self.start[i] <= k)
            .unwrap_or(k);
        Shape(last - k, self.extent[k] - k)
    }

    #[inline]
    fn stride(&self) -> usize {
        2 * self.kl + self.ku + 1
    }

    pub fn clear(&mut self) {
        self.data.iter_mut().for_each(|x| *x = 0.0);
        self.factored = false;
    }

    /// Zeroes what the last factorisation wrote outside the rows' structure (each row's
    /// columns as assembled): pivoting's fill-in. For an assembly that then writes every entry
    /// of every row's structure with [`BandedLu::row_mut`], it leaves the band that
    /// [`BandedLu::clear`] would, without clearing the whole band (2–3 times a row's width)
    /// first. The factorisation writes row i only from its first structural column on when
    /// those increase with i, as an FD operator's do; otherwise this is `clear`.
    pub fn clear_fill(&mut self) {
        if !self.monotone_start {
            return self.clear();
        }
        let s = self.stride();
        for (i, (&end, &filled)) in self.extent.iter().zip(&self.row_end).enumerate() {
            if filled > end {
                let at = i * s + self.kl - i;
                self.data[at + end + 1..=at + filled].fill(0.0);
            }
        }
        self.factored = false;
    }

    /// Adds `v` to entry (i, j); |i − j| must lie within the band.
    #[cfg(test)]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        debug_assert!(
            j + self.kl >= i && j <= i + self.ku,
            "({i},{j}) outside band"
        );
        let s = self.stride();
        self.data[i * s + j + self.kl - i] += v;
    }

    /// Declares the last column that each row's entries can reach (the sparsity pattern of
    /// what will be assembled). The FD operators' interior rows are narrower than the band,
    /// which the one-sided end stencils set: bounding each row's operations by its own extent
    /// skips only operations on exact zeros, so the factors are the same to the bit (up to the
    /// sign of a zero entry).
    pub fn set_row_extents(&mut self, last: &[usize]) {
        assert_eq!(last.len(), self.n);
        for (i, (e, &l)) in self.extent.iter_mut().zip(last).enumerate() {
            assert!(
                l >= i && l <= i + self.ku,
                "row {i}: extent {l} outside the band"
            );
            *e = l;
        }
        self.structure_set();
    }

    /// Adds `scale · w[k]` to entries (i, lo + k): one stencil row (the products are those of
    /// [`BandedLu::add`] with `scale * w[k]`).
    #[cfg(test)]
    pub fn add_row(&mut self, i: usize, lo: usize, w: &[f64], scale: f64) {
        debug_assert!(lo + self.kl >= i && lo + w.len() <= i + self.ku + 1);
        let s = self.stride();
        let at = i * s + lo + self.kl - i;
        for (d, wk) in self.data[at..at + w.len()].iter_mut().zip(w) {
            *d += scale * wk;
        }
    }

    /// Entries (i, lo .. lo + len) of row i, to be written directly (the band as assembled,
    /// before [`BandedLu::factor`]).
    #[inline]
    pub fn row_mut(&mut self, i: usize, lo: usize, len: usize) -> &mut [f64] {
        debug_assert!(lo + self.kl >= i && lo + len <= i + self.ku + 1);
        let s = self.stride();
        let at = i * s + lo + self.kl - i;
        self.factored = false;
        &mut self.data[at..at + len]
    }

    /// Factorises in place. Work follows the non-zeros: row operations stop at each row's
    /// extent (widened by pivoting fill-in), and zero multipliers are skipped.
    pub fn factor(&mut self) -> Result<(), SingularMatrix> {
        with_shape!(self.shape, R, C => self.factor_as::<R, C>())
    }

    /// [`BandedLu::factor`] with the columns of shape (R, C) that keep their pivot row in
    /// [`eliminate`].
    fn factor_as<const R: usize, const C: usize>(&mut self) -> Result<(), SingularMatrix> {
        let (n, kl) = (self.n, self.kl);
        let s = self.stride();
        // Entry (i, k) sits at i*s + k+kl−i: down a column, rows are s − 1 apart.
        let down = s - 1;
        self.row_end.copy_from_slice(&self.extent);
        self.first.copy_from_slice(&self.start);
        for k in 0..n {
            // Pivot search in column k over rows k ..= k+kl that can hold a non-zero there (the
            // FD operators' interior rows are narrower than the band): the rows skipped hold
            // exact zeros, which neither win the search (strict >) nor eliminate anything, so
            // the factors read by `solve` are the same to the bit.
            let mut last = (k + kl).min(n - 1);
            while last > k && self.first[last] > k {
                last -= 1;
            }
            let at = k * s + kl;
            let diagonal = self.data[at].abs();
            let (below, best) = if R > 0 && last - k == R {
                largest(&self.data[at..at + R * down + 1], down, R)
            } else {
                largest(&self.data[at..], down, last - k)
            };
            let mut p = k + below;
            if best == 0.0 || !best.is_finite() {
                return Err(SingularMatrix { row: k });
            }
            if diagonal >= self.pivot_threshold * best {
                p = k;
            }
            self.pivots[k] = p;
            let jmax = self.row_end[k].max(self.row_end[p]);
            if R > 0 && p == k && last - k == R && jmax - k == C {
                let inv_pivot = 1.0 / self.data[at];
                self.inv_diag[k] = inv_pivot;
                let column = &mut self.data[at..at + R * down + C + 1];
                let row_end = (&mut self.row_end[k + 1..k + 1 + R]).try_into().unwrap();
                self.col_end[k] = k + eliminate::<R, C>(column, down, inv_pivot, jmax, row_end);
                continue;
            }
            let cols = jmax - k + 1;
            if p != k {
                self.row_end.swap(k, p);
                self.row_end[k] = jmax;
                // Row p now holds row k's columns k..: non-zeros from column k on.
                self.first[p] = k;
                // Columns k..=jmax of rows k and p: offsets kl.. in row k, kl+k−p.. in row p.
                let (head, tail) = self.data.split_at_mut(p * s);
                let row_k = &mut head[k * s + kl..k * s + kl + cols];
                let row_p = &mut tail[kl + k - p..kl + k - p + cols];
                row_k.swap_with_slice(row_p);
            }
            let inv_pivot = 1.0 / self.data[at];
            self.inv_diag[k] = inv_pivot;
            let (head, tail) = self.data.split_at_mut((k + 1) * s);
            let u_row = &head[at + 1..at + cols];
            let mut col_end = k;
            for i in k + 1..=last {
                let base = (i - k - 1) * s;
                let at = base + k + kl - i;
                let lik = tail[at] * inv_pivot;
                tail[at] = lik;
                if lik != 0.0 {
                    col_end = i;
                    let target = &mut tail[at + 1..at + cols];
                    for (t, u) in target.iter_mut().zip(u_row) {
                        *t -= lik * u;
                    }
                    self.row_end[i] = self.row_end[i].max(jmax);
                }
            }
            self.col_end[k] = col_end;
        }
        self.factored = true;
        Ok(())
    }

    /// Solves A x = b in place for `M` right-hand sides stored per row.
    pub fn solve<const M: usize>(&self, b: &mut [[f64; M]]) {
        assert!(self.factored, "solve before factor");
        with_shape!(self.shape, R, C => self.solve_as::<M, R, C>(b))
    }

    /// [`BandedLu::solve`] with the columns of L of R rows and the rows of U of C columns in
    /// loops of constant length (the same operations in the same order).
    fn solve_as<const M: usize, const R: usize, const C: usize>(&self, b: &mut [[f64; M]]) {
        let (n, kl) = (self.n, self.kl);
        let s = self.stride();
        let down = s - 1;
        // Both substitutions are chains: each row waits for the row just computed. That row
        // is carried in a register as well as stored, so that the next one does not wait for
        // the store to be read back.
        let (mut carried, mut current) = ([0.0; M], false);
        for k in 0..n {
            let p = self.pivots[k];
            if p != k {
                b.swap(k, p);
                current = false;
            }
            let bk = if current { carried } else { b[k] };
            let at = k * s + kl;
            let rows = self.col_end[k] - k;
            if R > 0 && rows == R {
                let column = &self.data[at..at + R * down + 1];
                let below: &mut [[f64; M]; R] = (&mut b[k + 1..k + 1 + R]).try_into().unwrap();
                for (m, bi) in below.iter_mut().enumerate() {
                    let l = column[(m + 1) * down];
                    for c in 0..M {
                        bi[c] -= l * bk[c];
                    }
                }
                (carried, current) = (below[0], true);
                continue;
            }
            for (m, bi) in b[k + 1..=k + rows].iter_mut().enumerate() {
                let l = self.data[at + (m + 1) * down];
                for c in 0..M {
                    bi[c] -= l * bk[c];
                }
            }
            if rows > 0 {
                carried = b[k + 1];
            }
            current = rows > 0;
        }
        // x[k+1] at row k.
        let mut newest = [0.0; M];
        for k in (0..n).rev() {
            let mut acc = b[k];
            let at = k * s + kl;
            let width = self.row_end[k] - k;
            if C > 0 && width == C {
                let row: &[f64; C] = self.data[at + 1..at + 1 + C].try_into().unwrap();
                let after: &[[f64; M]; C] = b[k + 1..k + 1 + C].try_into().unwrap();
                for c in 0..M {
                    acc[c] -= row[0] * newest[c];
                }
                for (u, bj) in row[1..].iter().zip(&after[1..]) {
                    for c in 0..M {
                        acc[c] -= u * bj[c];
                    }
                }
            } else {
                let row = &self.data[at + 1..at + 1 + width];
                for (u, bj) in row.iter().zip(&b[k + 1..=k + width]) {
                    for c in 0..M {
                        acc[c] -= u * bj[c];
                    }
                }
            }
            let inv = self.inv_diag[k];
            newest = acc.map(|a| a * inv);
            b[k] = newest;
        }
    }
}

/// The pivot search: (m, |a|) of the largest |a| of `rows` + 1 entries `down` apart from
/// the start of `column`, the first of them on a tie (m = 0: the diagonal).
#[inline(always)]
fn largest(column: &[f64], down: usize, rows: usize) -> (usize, f64) {
    let (mut at, mut best) = (0, column[0].abs());
    for m in 1..=rows {
        let v = column[m * down].abs();
        if v > best {
            best = v;
            at = m;
        }
    }
    (at, best)
}

/// Column k of the factorisation in the shape (R, C), pivot row kept: `column` starts at the
/// diagonal entry, rows `down` apart. Stores the multipliers, updates each row whose multiplier
/// is non-zero over columns k+1 ..= k+C (and its `row_end` to at least `jmax` = k+C), and
/// returns the offset below k of the last such row (0: none), as the general loop does.
#[inline(always)]
fn eliminate<const R: usize, const C: usize>(
    column: &mut [f64],
    down: usize,
    inv_pivot: f64,
    jmax: usize,
    row_end: &mut [usize; R],
) -> usize {
    let (pivot_row, below) = column.split_at_mut(down);
    let u: [f64; C] = pivot_row[1..=C].try_into().unwrap();
    let mut last = 0;
    for (m, end) in row_end.iter_mut().enumerate() {
        let row = &mut below[m * down..m * down + C + 1];
        let lik = row[0] * inv_pivot;
        row[0] = lik;
        if lik != 0.0 {
            last = m + 1;
            for (t, u) in row[1..].iter_mut().zip(&u) {
                *t -= lik * u;
            }
            *end = (*end).max(jmax);
        }
    }
    last
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn solves_random_banded_system_needing_pivots() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (n, kl, ku) = (60, 3, 4);
        let mut dense = vec![vec![0.0; n]; n];
        let mut lu = BandedLu::new(n, kl, ku);
        for i in 0..n {
            for j in i.saturating_sub(kl)..=(i + ku).min(n - 1) {
                // Zero diagonal forces pivoting.
                let v = if i == j {
                    0.0
                } else {
                    rng.gen_range(-1.0..1.0)
                };
                dense[i][j] = v;
                lu.add(i, j, v);
            }
        }
        let x: Vec<[f64; 2]> = (0..n).map(|i| [i as f64, (i as f64).sin()]).collect();
        let mut b: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let mut r = [0.0; 2];
                for j in 0..n {
                    r[0] += dense[i][j] * x[j][0];
                    r[1] += dense[i][j] * x[j][1];
                }
                r
            })
            .collect();
        lu.factor().unwrap();
        lu.solve(&mut b);
        for i in 0..n {
            for c in 0..2 {
                assert!(
                    (b[i][c] - x[i][c]).abs() < 1e-9 * (1.0 + x[i][c].abs()),
                    "{i} {c}"
                );
            }
        }
    }

    /// The implicit position operator c0 I + Γ D4 − T D2 − T_s D1 of a step (λ = 12, N = 768,
    /// FD6, free-end rows X_ss = X_sss = 0 at both ends), with tension `t(s)`.
    fn step_operator(c0: f64, gamma: f64, t: impl Fn(f64) -> (f64, f64)) -> BandedLu {
        let n = 768;
        let s = crate::fiber::grid::grid_points(12.0, n, 0.25);
        let ops = crate::fiber::fd::Derivatives::new(&s, 6);
        let [d1, d2, d3, d4] = &ops.d;
        let ends = [
            (0, d2, 0),
            (1, d3, 0),
            (n - 2, d3, n - 1),
            (n - 1, d2, n - 1),
        ];
        let mut rows: Vec<(usize, &Stencil, usize)> = ends.to_vec();
        for i in 2..n - 2 {
            rows.extend([(i, d4, i), (i, d2, i), (i, d1, i)]);
        }
        let mut lu = BandedLu::for_stencil_rows(n, &rows);
        for (row, op, at) in ends {
            let (lo, w) = op.row(at);
            lu.add_row(row, lo, w, 1.0);
        }
        for i in 2..n - 2 {
            let (tension, tension_s) = t(s[i]);
            lu.add(i, i, c0);
            for (op, scale) in [(d4, gamma), (d2, -tension), (d1, -tension_s)] {
                let (lo, w) = op.row(i);
                lu.add_row(i, lo, w, scale);
            }
        }
        lu
    }

    /// Threshold pivoting (τ = 0.1) on the step's operators: at most 4 % of the columns swap
    /// rows (measured 3, 5, 14, 25 of 768, against partial pivoting's 343, 11, 767, 723), and
    /// the solution is partial pivoting's to 1e-10 relative.
    #[test]
    fn threshold_pivoting_swaps_little_and_agrees_with_partial_pivoting() {
        type Tension<'a> = &'a dyn Fn(f64) -> (f64, f64);
        let cases: [(f64, f64, Tension); 4] = [
            (6375.0, 1e-3, &|_| (1.0, 0.0)),
            (6375.0, 1e-4, &|s| (0.3 * (s).sin(), 0.3 * s.cos())),
            (750.0, 1e-3, &|_| (-5.0, 0.0)),
            (6375.0, 0.1, &|s| {
                (1.0 + 0.5 * (0.5 * s).cos(), -0.25 * (0.5 * s).sin())
            }),
        ];
        for (case, (c0, gamma, t)) in cases.into_iter().enumerate() {
            let mut threshold = step_operator(c0, gamma, t);
            let mut partial = threshold.clone().with_pivot_threshold(1.0);
            threshold.factor().unwrap();
            partial.factor().unwrap();
            let n = threshold.n;
            assert!(
                threshold.pivot_count() <= (n / 25).min(partial.pivot_count()),
                "case {case}: {} swaps against partial pivoting's {}",
                threshold.pivot_count(),
                partial.pivot_count()
            );
            let b: Vec<[f64; 3]> = (0..n)
                .map(|i| {
                    let x = i as f64 / n as f64;
                    [x.sin(), (3.0 * x).cos(), 1.0 + x * x]
                })
                .collect();
            let (mut x, mut y) = (b.clone(), b);
            threshold.solve(&mut x);
            partial.solve(&mut y);
            let scale = y.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
            let worst = x
                .iter()
                .flatten()
                .zip(y.iter().flatten())
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(
                worst <= 1e-10 * scale,
                "case {case}: differ by {worst:e} of {scale:e}"
            );
        }
    }

    /// The pivot search and elimination skip the rows that the assembled structure keeps zero
    /// in each column: the solution is the same to the bit as with the whole band searched,
    /// on a stencil-shaped matrix whose small diagonal forces pivoting.
    #[test]
    fn skipping_structural_zeros_keeps_the_solution_bit_identical() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let n = 80;
        let s: Vec<f64> = (0..n)
            .map(|i| (i as f64 / (n - 1) as f64).powf(1.3))
            .collect();
        let d2 = Stencil::new(&s, 2, 6);
        let rows: Vec<_> = (0..n).map(|i| (i, &d2, i)).collect();
        let mut narrow = BandedLu::for_stencil_rows(n, &rows);
        for i in 0..n {
            let (lo, _) = d2.row(i);
            let w: Vec<f64> = (0..d2.width)
                .map(|k| {
                    if lo + k == i {
                        1e-3
                    } else {
                        rng.gen_range(-1.0..1.0)
                    }
                })
                .collect();
            narrow.add_row(i, lo, &w, 1.0);
        }
        let mut whole_band = narrow.clone();
        whole_band.start = (0..n).map(|i| i.saturating_sub(whole_band.kl)).collect();
        assert!(narrow
            .start
            .iter()
            .zip(&whole_band.start)
            .any(|(a, b)| a > b));
        narrow.factor().unwrap();
        whole_band.factor().unwrap();
        assert!(
            narrow.pivots.iter().enumerate().any(|(k, &p)| p != k),
            "no pivoting"
        );
        let b: Vec<[f64; 3]> = (0..n).map(|i| [1.0, (i as f64).sin(), s[i]]).collect();
        let (mut x, mut y) = (b.clone(), b);
        narrow.solve(&mut x);
        whole_band.solve(&mut y);
        let bits = |v: &[[f64; 3]]| v.iter().flatten().map(|f| f.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&x), bits(&y));
    }

    /// The kernels of the interior's shape perform the general loops' operations: on
    /// stencil-shaped matrices of every FD order's operators, some with diagonals small enough
    /// to pivot, the factors and the solutions of 1 and 3 right sides are the same to the bit
    /// as with every column taken by the general loops. And `clear_fill` followed by writing
    /// each row whole leaves the band that `clear` does, after a factorisation with fill-in.
    #[test]
    fn kernels_of_the_interior_shape_are_bit_identical_to_the_general_loops() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let n = 90;
        let s: Vec<f64> = (0..n)
            .map(|i| (i as f64 / (n - 1) as f64).powf(1.2))
            .collect();
        let mut shapes = Vec::new();
        for (fd, small_diagonal) in [(2, 0.0), (4, 0.0), (6, 0.0), (4, 0.05), (6, 0.02)] {
            let ops = crate::fiber::fd::Derivatives::new(&s, fd);
            let [d1, d2, _, d4] = &ops.d;
            for stencils in [vec![d2], vec![d4, d2, d1]] {
                let rows: Vec<_> = (0..n)
                    .flat_map(|i| stencils.iter().map(move |&op| (i, op, i)))
                    .collect();
                let mut fast = BandedLu::for_stencil_rows(n, &rows);
                let mut values = Vec::new();
                let mut fill = |lu: &mut BandedLu, values: &mut Vec<f64>, fresh: bool| {
                    let mut at = 0;
                    for i in 0..n {
                        let (lo, hi) = (lu.start[i], lu.extent[i]);
                        for (j, e) in (lo..=hi).zip(lu.row_mut(i, lo, hi - lo + 1)) {
                            if fresh {
                                let v = if j == i {
                                    1.0 + small_diagonal * rng.gen_range(-1.0..1.0)
                                } else {
                                    rng.gen_range(-1.0..1.0)
                                };
                                values.push(v);
                            }
                            *e = values[at];
                            at += 1;
                        }
                    }
                };
                fill(&mut fast, &mut values, true);
                let mut general = fast.clone();
                general.shape = Shape(0, 0);
                shapes.push(fast.shape);
                fast.factor().unwrap();
                general.factor().unwrap();
                let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&fast.data), bits(&general.data), "fd {fd}: factors");
                assert_eq!(fast.pivots, general.pivots);
                let b3: Vec<[f64; 3]> = (0..n).map(|i| [1.0, (i as f64).cos(), s[i]]).collect();
                let b1: Vec<[f64; 1]> = (0..n).map(|i| [(i as f64).sin()]).collect();
                let (mut x3, mut y3, mut x1, mut y1) = (b3.clone(), b3, b1.clone(), b1);
                fast.solve(&mut x3);
                general.solve(&mut y3);
                fast.solve(&mut x1);
                general.solve(&mut y1);
                assert_eq!(bits(x3.as_flattened()), bits(y3.as_flattened()));
                assert_eq!(bits(x1.as_flattened()), bits(y1.as_flattened()));
                if small_diagonal > 0.0 {
                    assert!(fast.pivot_count() > 0, "fd {fd}: no pivoting");
                    assert!(fast.row_end.iter().zip(&fast.extent).any(|(r, e)| r > e));
                    let mut cleared = fast.clone();
                    cleared.clear();
                    fast.clear_fill();
                    fill(&mut cleared, &mut values, false);
                    fill(&mut fast, &mut values, false);
                    assert_eq!(bits(&fast.data), bits(&cleared.data), "fd {fd}: clear_fill");
                }
            }
        }
        // Every compiled shape was exercised: the tension's and the implicit operator's.
        for shape in [Shape(2, 1), Shape(3, 2), Shape(4, 3), Shape(5, 4)] {
            assert!(shapes.contains(&shape), "{shape:?} not among {shapes:?}");
        }
    }
}
