//! Stage 4 of a step: the tension T^n from its boundary-value problem
//!   w T_ss − |X_ss|² T = rhs,   T = 0 at both free ends,
//! with the weight w and the right side from the model ([`super::model`]: the inertial and
//! the overdamped tension equations are written there). One banded solve per step.

use super::banded::{BandedLu, SingularMatrix};
use super::fd::{Derivatives, Stencil};
use super::fields::Fields;
use super::model::FiberModel;
use super::vec3::dot;

/// The tension operator and its solution.
pub(super) struct TensionSolve {
    lu: BandedLu,
    /// Right side, then T^n (one column).
    t: Vec<[f64; 1]>,
    /// T^n as a plain field, for the tension history.
    pub tension: Vec<f64>,
}

impl TensionSolve {
    pub fn new(ops: &Derivatives, n: usize) -> Self {
        let rows: Vec<_> = (1..n - 1).map(|i| (i, &ops.d[1], i)).collect();
        Self {
            lu: BandedLu::for_stencil_rows(n, &rows),
            t: vec![[0.0]; n],
            tension: vec![0.0; n],
        }
    }

    /// Assembles, factors and solves for T^n at the state of `f` (stages 1–3 done), with
    /// velocities `v` and penalty rate `kappa`.
    pub fn solve(
        &mut self,
        ops: &Derivatives,
        model: &dyn FiberModel,
        f: &Fields,
        v: &[[f64; 3]],
        kappa: f64,
    ) -> Result<(), SingularMatrix> {
        let n = self.t.len();
        let d2 = &ops.d[1];
        let weight = model.tension_weight();
        // Each row is written whole (its structure: D2's row, or the diagonal at the ends),
        // with the sums of adding to a cleared band: 0 + weight w_k, then the diagonal's
        // −|X_ss|².
        self.lu.clear_fill();
        let lu = &mut self.lu;
        match d2.width {
            4 => write_rows::<4>(lu, d2, weight, &f.xss),
            6 => write_rows::<6>(lu, d2, weight, &f.xss),
            8 => write_rows::<8>(lu, d2, weight, &f.xss),
            _ => {
                for i in 1..n - 1 {
                    let (lo, w) = d2.row(i);
                    let row = lu.row_mut(i, lo, w.len());
                    for (e, wk) in row.iter_mut().zip(w) {
                        *e = 0.0 + weight * wk;
                    }
                    row[i - lo] = (0.0 + weight * w[i - lo]) + -dot(f.xss[i], f.xss[i]);
                }
            }
        }
        model.tension_rhs(f, v, kappa, &mut self.t);
        for i in [0, n - 1] {
            self.lu.row_mut(i, i, 1)[0] = 1.0;
            self.t[i][0] = 0.0;
        }
        self.lu.factor()?;
        self.lu.solve(&mut self.t);
        for (o, t) in self.tension.iter_mut().zip(&self.t) {
            *o = t[0];
        }
        Ok(())
    }

    /// `rhs` ← the tension operator's inverse applied to it, with the factors of the last
    /// [`TensionSolve::solve`] (the rows 0 and n−1 carry T = 0: set them to 0).
    pub fn apply_inverse(&self, rhs: &mut [[f64; 1]]) {
        self.lu.solve(rhs);
    }
}

/// The rows 1 ..= n−2 of the tension operator, `weight` D2 − |X_ss|² I, for D2's rows of `W`
/// points (FD2–FD6: 4, 6, 8): loops of constant length, unrolled. The diagonal is written
/// again rather than read back: a load of what the row's vector store has just written waits
/// for the store.
fn write_rows<const W: usize>(lu: &mut BandedLu, d2: &Stencil, weight: f64, xss: &[[f64; 3]]) {
    let n = xss.len();
    let rows = d2.weights.chunks_exact(W).zip(&d2.start).enumerate();
    for (i, (w, &lo)) in rows.take(n - 1).skip(1) {
        let w: &[f64; W] = w.try_into().unwrap();
        let row: &mut [f64; W] = lu.row_mut(i, lo, W).try_into().unwrap();
        for k in 0..W {
            row[k] = 0.0 + weight * w[k];
        }
        row[i - lo] = (0.0 + weight * w[i - lo]) + -dot(xss[i], xss[i]);
    }
}
