//! Linearly implicit contact: the step solves
//!   (A ⊗ I₃ + Σ_p k_p a_p b_pᵀ) X^{n+1} = r + F_c(X^n) + Σ_p k_p a_p b_pᵀ X^n,
//! i.e. F_c(X^{n+1}) ≈ F_c(X^n) − J (X^{n+1} − X^n) with the normal stiffness J of every active
//! pair p = (i, j): b_p = (e_i − e_j) ⊗ n̂_p picks the change of the pair distance, a_p =
//! (K e_i − K e_j) ⊗ n̂_p is its spread force (K the contact kernel, free-end rows zeroed).
//! The linearisation error is O(|X^{n+1} − X^n|²), so BDF2 stays second order, and a pressed
//! pair is integrated implicitly however stiff it is (ω dt ≈ 5 at dt = 2e-3 was the cause of
//! the dense-contact failures).
//!
//! A is the scalar banded operator shared by x, y and z; the contact part has rank m (the
//! active pairs), so it is added by the Woodbury identity:
//!   M⁻¹ r = Ā⁻¹ r − Z (diag(1/k) + Bᵀ Z)⁻¹ Bᵀ Ā⁻¹ r,   Z = Ā⁻¹ U,
//! with one multi-column banded solve (z_q = Ā⁻¹ a_q for all pairs at once) and an m × m dense LU.

use super::banded::BandedLu;
use super::contact::{ContactModel, ContactPair};

/// Reusable buffers of the Woodbury correction.
#[derive(Default)]
pub struct ContactCoupling {
    /// z_q = Ā⁻¹ a_q for every pair q, row-major (N × 3·pairs).
    z: Vec<f64>,
    /// Pairs whose correction is applied (copied, so the model can move on).
    pub(crate) pairs: Vec<ContactPair>,
}

/// The spread force direction of pair `p` at grid point `l`: n̂ without its component along the
/// receiving tangent t_l, so that the implicit correction does not stretch the fiber (the
/// tension, computed before the solve, only balances the explicit force).
fn receiving_direction(n: [f64; 3], t: [f64; 3]) -> [f64; 3] {
    let tt = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
    let tn = (t[0] * n[0] + t[1] * n[1] + t[2] * n[2]) / tt;
    [n[0] - tn * t[0], n[1] - tn * t[1], n[2] - tn * t[2]]
}

impl ContactCoupling {
    /// Visits the non-zero rows of a_p: (row, weight × direction).
    fn spread_force(
        p: &ContactPair,
        model: &ContactModel,
        tangents: &[[f64; 3]],
        interior: &std::ops::Range<usize>,
        mut visit: impl FnMut(usize, [f64; 3]),
    ) {
        for (node, sign) in [(p.i as usize, 1.0), (p.j as usize, -1.0)] {
            let (lo, w) = model.kernel(node);
            for (k, wk) in w.iter().enumerate() {
                let l = lo + k;
                if interior.contains(&l) {
                    let d = receiving_direction(p.normal, tangents[l]);
                    visit(l, [sign * wk * d[0], sign * wk * d[1], sign * wk * d[2]]);
                }
            }
        }
    }

    /// Adds Σ_p k_p a_p (b_pᵀ X^n) to the right-hand side rows `interior`.
    pub fn add_linearisation(
        pairs: &[ContactPair],
        model: &ContactModel,
        x: &[[f64; 3]],
        tangents: &[[f64; 3]],
        interior: std::ops::Range<usize>,
        rhs: &mut [[f64; 3]],
    ) {
        for p in pairs {
            let (i, j) = (p.i as usize, p.j as usize);
            let n = p.normal;
            let sep = (0..3).map(|c| n[c] * (x[i][c] - x[j][c])).sum::<f64>();
            Self::spread_force(p, model, tangents, &interior, |l, a| {
                for c in 0..3 {
                    rhs[l][c] += p.stiffness * sep * a[c];
                }
            });
        }
    }

    /// Turns y = Ā⁻¹ r' (already solved, in place) into M⁻¹ r'. `lu` is the factored A.
    /// Returns false when the capacitance matrix is singular.
    pub fn correct(
        &mut self,
        lu: &BandedLu,
        model: &ContactModel,
        tangents: &[[f64; 3]],
        interior: std::ops::Range<usize>,
        y: &mut [[f64; 3]],
    ) -> bool {
        let pairs = &self.pairs;
        let m = pairs.len();
        if m == 0 {
            return true;
        }
        let n = y.len();
        // Z row-major: row l holds z_q[l] for every pair q (3m values), so that one banded
        // solve serves all pairs (the per-column arithmetic is that of m separate solves).
        let cols = 3 * m;
        self.z.clear();
        self.z.resize(n * cols, 0.0);
        for (q, p) in pairs.iter().enumerate() {
            let z = &mut self.z;
            Self::spread_force(p, model, tangents, &interior, |l, a| {
                for c in 0..3 {
                    z[l * cols + 3 * q + c] += a[c];
                }
            });
        }
        lu.solve_rows(&mut self.z, cols);
        let z = &self.z;
        let at = |l: usize, q: usize| -> [f64; 3] {
            let r = l * cols + 3 * q;
            [z[r], z[r + 1], z[r + 2]]
        };
        // Capacitance C = diag(1/k) + Bᵀ Z and the reduced right-hand side Bᵀ y.
        let along = |nrm: [f64; 3], a: [f64; 3], b: [f64; 3]| {
            (0..3).map(|k| nrm[k] * (a[k] - b[k])).sum::<f64>()
        };
        let mut cap = nalgebra::DMatrix::<f64>::zeros(m, m);
        let mut w = nalgebra::DVector::<f64>::zeros(m);
        for (r, p) in pairs.iter().enumerate() {
            let (i, j) = (p.i as usize, p.j as usize);
            for q in 0..m {
                cap[(r, q)] = along(p.normal, at(i, q), at(j, q));
            }
            cap[(r, r)] += 1.0 / p.stiffness;
            w[r] = along(p.normal, y[i], y[j]);
        }
        let Some(coef) = cap.lu().solve(&w) else {
            return false;
        };
        for (l, yl) in y.iter_mut().enumerate() {
            let zl = &z[l * cols..(l + 1) * cols];
            for (cq, zq) in coef.iter().zip(zl.chunks_exact(3)) {
                for k in 0..3 {
                    yl[k] -= cq * zq[k];
                }
            }
        }
        true
    }
}
