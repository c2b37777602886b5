//! Stage 7 of a step: the implicit solve for X^{n+1}. The operator
//!   c0 I + Γ D4 − T* D2 − w T*_s D1
//! (weights from the model, T* the extrapolated tension) is the same scalar banded matrix for
//! x, y and z, so one factorisation serves three right-hand sides. The two end points of each
//! end carry the free-end conditions X_ss = 0 and X_sss = 0 instead of the equation.
//! With implicit contact, the pairs' linearised forces are added to the right side and their
//! rank-m coupling by the Woodbury correction ([`super::implicit_contact`]).

use super::banded::{BandedLu, SingularMatrix};
use super::contact::ContactModel;
use super::fd::Derivatives;
use super::implicit_contact::{ContactCoupling, ForceResponse};
use super::model::BdfWeights;
use super::stepper::Extrapolation;
use super::vec3::map3;
use std::ops::Range;

/// The implicit operator, its right-hand side and the contact coupling's buffers.
pub(super) struct ImplicitSolve {
    lu: BandedLu,
    /// Right side, then X^{n+1}.
    pub x: Vec<[f64; 3]>,
    pub coupling: ContactCoupling,
}

/// The rows that carry the equation (the others carry the free-end conditions).
fn interior(n: usize) -> Range<usize> {
    2..n - 2
}

/// Free ends: X_ss = 0 and X_sss = 0 replace the equations of the two end points:
/// (matrix row, derivative order − 1, stencil point).
fn free_end_rows(n: usize) -> [(usize, usize, usize); 4] {
    [(0, 1, 0), (1, 2, 0), (n - 2, 2, n - 1), (n - 1, 1, n - 1)]
}

impl ImplicitSolve {
    pub fn new(ops: &Derivatives, n: usize) -> Self {
        let [o1, o2, _, o4] = &ops.d;
        let mut rows: Vec<_> = free_end_rows(n)
            .iter()
            .map(|&(row, d, at)| (row, &ops.d[d], at))
            .collect();
        for i in interior(n) {
            rows.extend([(i, o4, i), (i, o2, i), (i, o1, i)]);
        }
        Self {
            lu: BandedLu::for_stencil_rows(n, &rows),
            x: vec![[0.0; 3]; n],
            coupling: ContactCoupling::default(),
        }
    }

    /// Assembles the operator with rigidity `gamma` and tension weight `tension_weight`, and
    /// its right side E* + cx Σa X + cv Σa V, plus `contact_force` where contact is implicit
    /// (explicit contact is part of E*).
    pub fn assemble(
        &mut self,
        ops: &Derivatives,
        (gamma, tension_weight): (f64, f64),
        w: BdfWeights,
        ex: &Extrapolation,
        contact_force: Option<&[[f64; 3]]>,
    ) {
        let n = self.x.len();
        let [d1, d2, _, d4] = &ops.d;
        let lu = &mut self.lu;
        lu.clear();
        self.coupling.pairs.clear();
        for i in interior(n) {
            lu.add(i, i, w.c0);
            let (lo, wt) = d4.row(i);
            lu.add_row(i, lo, wt, gamma);
            let (lo, wt) = d2.row(i);
            lu.add_row(i, lo, wt, -ex.t_star[i]);
            let (lo, wt) = d1.row(i);
            lu.add_row(i, lo, wt, -tension_weight * ex.t_s[i]);
            self.x[i] = map3(|k| ex.e[i][k] + w.cx * ex.sum_x[i][k] + w.cv * ex.sum_v[i][k]);
            if let Some(fc) = contact_force {
                (0..3).for_each(|k| self.x[i][k] += fc[i][k]);
            }
        }
        for (row, d, at) in free_end_rows(n) {
            let (lo, wt) = ops.d[d].row(at);
            for (k, wk) in wt.iter().enumerate() {
                lu.add(row, lo + k, *wk);
            }
            self.x[row] = [0.0; 3];
        }
    }

    /// Takes the pairs of `contact` into the implicit coupling and adds their linearised
    /// forces about X^n (positions `x`, tangents `xs`) to the right side.
    pub fn linearise_contact(
        &mut self,
        contact: &ContactModel,
        response: ForceResponse,
        x: &[[f64; 3]],
        xs: &[[f64; 3]],
    ) {
        self.coupling.pairs.extend_from_slice(&contact.pairs);
        let n = self.x.len();
        ContactCoupling::add_linearisation(
            &contact.pairs,
            contact,
            response,
            x,
            xs,
            interior(n),
            &mut self.x,
        );
    }

    /// Factors and solves: `self.x` becomes X^{n+1} before any contact correction.
    pub fn solve(&mut self) -> Result<(), SingularMatrix> {
        self.lu.factor()?;
        self.lu.solve(&mut self.x);
        Ok(())
    }

    /// The rows that carry the equation of motion (the others carry the free-end conditions).
    pub fn interior_rows(&self) -> Range<usize> {
        interior(self.x.len())
    }

    /// `field` ← A⁻¹ `field` with the factored operator, without the contact pairs'
    /// coupling (the constraint correction's response, [`super::projection`]).
    pub fn respond(&self, field: &mut [[f64; 3]]) {
        self.lu.solve(field);
    }

    /// The Woodbury correction for the pairs taken by [`ImplicitSolve::linearise_contact`]
    /// (none: nothing to do); false when their capacitance matrix is singular.
    pub fn correct_contact(
        &mut self,
        contact: &ContactModel,
        response: ForceResponse,
        xs: &[[f64; 3]],
    ) -> bool {
        if self.coupling.pairs.is_empty() {
            return true;
        }
        let n = self.x.len();
        self.coupling
            .correct(&self.lu, contact, response, xs, interior(n), &mut self.x)
    }
}
