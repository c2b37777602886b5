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
use super::implicit_contact::{ContactCoupling, ForceResponse, Motion};
use super::model::BdfWeights;
use super::stepper::Extrapolation;
use super::vec3::map3;
use std::ops::Range;

/// The implicit operator, its right-hand side and the contact coupling's buffers.
pub(super) struct ImplicitSolve {
    lu: BandedLu,
    rows: OperatorRows,
    /// Right side, then X^{n+1}.
    pub x: Vec<[f64; 3]>,
    pub coupling: ContactCoupling,
}

/// The interior rows of the operator c0 I + Γ D4 − T* D2 − w T*_s D1, each over one window
/// of columns that holds all three stencils: the constant part c0 I + Γ D4 (recomputed when c0
/// or Γ changes, i.e. after a change of dt or BDF order), and D2's and D1's weights spread over
/// the window with zeros outside their stencils. A row is then written in one pass, entry by
/// entry, as (c0 δ + Γ w4) + (−T*) w2 + (−w T*_s) w1: the sums of three overlapping
/// `add_row`s, in the same order (x + 0·a = x), without re-reading what the previous stencil
/// stored (each such read stalled on the store before it).
struct OperatorRows {
    /// First column of each row's window, and where its entries start in the buffers.
    lo: Vec<usize>,
    offset: Vec<usize>,
    constant: Vec<f64>,
    d2: Vec<f64>,
    d1: Vec<f64>,
    /// (c0, Γ) of `constant`, as bits; None before the first assembly.
    constant_for: Option<(u64, u64)>,
    /// The windows' width, when every interior row has the same.
    width: Option<usize>,
}

impl OperatorRows {
    fn new(ops: &Derivatives, n: usize) -> Self {
        let [d1, d2, _, d4] = &ops.d;
        let (mut lo, mut offset) = (vec![0; n], vec![0; n + 1]);
        let (mut w2, mut w1) = (Vec::new(), Vec::new());
        for i in 0..n {
            offset[i] = w2.len();
            if !interior(n).contains(&i) {
                continue;
            }
            let windows = [d4.row(i), d2.row(i), d1.row(i)];
            let first = windows.iter().map(|(l, _)| *l).min().unwrap().min(i);
            let end = windows
                .iter()
                .map(|(l, w)| l + w.len())
                .max()
                .unwrap()
                .max(i + 1);
            lo[i] = first;
            let spread = |(l, w): (usize, &[f64]), out: &mut Vec<f64>| {
                let at = out.len();
                out.resize(at + end - first, 0.0);
                out[at + l - first..at + l - first + w.len()].copy_from_slice(w);
            };
            spread(d2.row(i), &mut w2);
            spread(d1.row(i), &mut w1);
        }
        offset[n] = w2.len();
        let rows = interior(n);
        let widths = offset[rows.start..=rows.end]
            .windows(2)
            .map(|w| w[1] - w[0]);
        let width = widths.clone().min().filter(|&w| widths.max() == Some(w));
        Self {
            width,
            lo,
            offset,
            constant: vec![0.0; w2.len()],
            d2: w2,
            d1: w1,
            constant_for: None,
        }
    }

    /// c0 I + Γ D4 on the interior rows, with the sums of `BandedLu::add` then `add_row`.
    fn set_constant_part(&mut self, ops: &Derivatives, c0: f64, gamma: f64) {
        let key = (c0.to_bits(), gamma.to_bits());
        if self.constant_for == Some(key) {
            return;
        }
        let n = self.lo.len();
        let d4 = &ops.d[3];
        for i in interior(n) {
            let row = &mut self.constant[self.offset[i]..self.offset[i + 1]];
            row.iter_mut().for_each(|c| *c = 0.0);
            row[i - self.lo[i]] += c0;
            let (l, w) = d4.row(i);
            for (c, wk) in row[l - self.lo[i]..].iter_mut().zip(w) {
                *c += gamma * wk;
            }
        }
        self.constant_for = Some(key);
    }

    /// Row i's first column, constant part, and D2 and D1 weights over its window.
    fn row(&self, i: usize) -> (usize, &[f64], &[f64], &[f64]) {
        let r = self.offset[i]..self.offset[i + 1];
        (
            self.lo[i],
            &self.constant[r.clone()],
            &self.d2[r.clone()],
            &self.d1[r],
        )
    }

    /// Writes the interior rows into `lu` with the tension T* (`t_star`, `t_s`) and weight
    /// `tension_weight`. Every interior window is D4's row (FD2–FD6: 6, 8 or 10 columns): a
    /// loop of that constant length, unrolled, where the general one paid its loop overhead on
    /// every row.
    fn write(&self, lu: &mut BandedLu, t_star: &[f64], t_s: &[f64], tension_weight: f64) {
        let n = self.lo.len();
        let a = |i: usize| (-t_star[i], -tension_weight * t_s[i]);
        match self.width {
            Some(6) => self.write_fixed::<6>(lu, a),
            Some(8) => self.write_fixed::<8>(lu, a),
            Some(10) => self.write_fixed::<10>(lu, a),
            _ => {
                for i in interior(n) {
                    let (lo, base, d2, d1) = self.row(i);
                    let (a2, a1) = a(i);
                    for (((entry, b), w2), w1) in lu
                        .row_mut(i, lo, base.len())
                        .iter_mut()
                        .zip(base)
                        .zip(d2)
                        .zip(d1)
                    {
                        *entry = (b + a2 * w2) + a1 * w1;
                    }
                }
            }
        }
    }

    /// [`OperatorRows::write`] for interior windows of `W` columns, with the coefficients
    /// (−T*, −w T*_s) of row i from `a`.
    fn write_fixed<const W: usize>(&self, lu: &mut BandedLu, a: impl Fn(usize) -> (f64, f64)) {
        let windows = (self.constant.chunks_exact(W))
            .zip(self.d2.chunks_exact(W))
            .zip(self.d1.chunks_exact(W));
        for (i, ((base, d2), d1)) in interior(self.lo.len()).zip(windows) {
            let (base, d2, d1): (&[f64; W], &[f64; W], &[f64; W]) = (
                base.try_into().unwrap(),
                d2.try_into().unwrap(),
                d1.try_into().unwrap(),
            );
            let entry: &mut [f64; W] = lu.row_mut(i, self.lo[i], W).try_into().unwrap();
            let (a2, a1) = a(i);
            for k in 0..W {
                entry[k] = (base[k] + a2 * d2[k]) + a1 * d1[k];
            }
        }
    }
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
            rows: OperatorRows::new(ops, n),
            x: vec![[0.0; 3]; n],
            coupling: ContactCoupling::default(),
        }
    }

    /// Sets the contact GMRES's first guess and stopping rule
    /// ([`super::Numerics::contact_guess`], [`super::Numerics::contact_tolerance`]).
    pub fn with_contact_solver(mut self, guess: super::ContactGuess, tolerance: f64) -> Self {
        self.coupling.guess = guess;
        self.coupling.tolerance = super::implicit_contact::StoppingRule(tolerance);
        self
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
        let lu = &mut self.lu;
        // Every row below is written whole.
        lu.clear_fill();
        self.coupling.pairs.clear();
        let rows = &mut self.rows;
        rows.set_constant_part(ops, w.c0, gamma);
        rows.write(lu, &ex.t_star, &ex.t_s, tension_weight);
        for i in interior(n) {
            self.x[i] = map3(|k| ex.e[i][k] + w.cx * ex.sum_x[i][k] + w.cv * ex.sum_v[i][k]);
            if let Some(fc) = contact_force {
                (0..3).for_each(|k| self.x[i][k] += fc[i][k]);
            }
        }
        for (row, d, at) in free_end_rows(n) {
            let (lo, wt) = ops.d[d].row(at);
            lu.row_mut(row, lo, wt.len()).copy_from_slice(wt);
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
    /// (none: nothing to do); false when their capacitance matrix is singular. `motion`
    /// (X^n, V^n, dt) serves [`super::ContactGuess::Predicted`].
    pub fn correct_contact(
        &mut self,
        contact: &ContactModel,
        response: ForceResponse,
        xs: &[[f64; 3]],
        motion: Motion,
    ) -> bool {
        if self.coupling.pairs.is_empty() {
            return true;
        }
        let n = self.x.len();
        self.coupling.correct(
            &self.lu,
            contact,
            response,
            xs,
            interior(n),
            &mut self.x,
            motion,
        )
    }
}
