//! Stage 7b (optional, [`super::Numerics::constraint_corrections`]): a tension correction
//! that moves the solved X^{n+1} onto the linearised length constraint, so that the
//! constraint does not lag behind the explicitly extrapolated tension.
//!
//! The step solves A X^{n+1} = r, A = c0 I + Γ D4 − T* D2 − w T*_s D1, with the tension
//! taken from the extrapolated T*. An extra tension δT adds the force g = w δT_s X_s + δT X_ss
//! (the form in which A carries the tension) and moves X^{n+1} by δX = A⁻¹ g. The change of
//! e = ½(|X_s|² − 1) is X_s·δX_s; for a straight fiber under constant T* the operators commute,
//! A (X_s·δX_s) = X_s·g_s, so the δT that makes e(X^{n+1} + δX) = 0 to first order solves
//!   w |X_s|² δT_ss + (w + 1)(X_s·X_ss) δT_s + (X_s·X_sss) δT = −A e,   δT = 0 at the ends,
//! at X^{n+1} (the left side is X_s·g_s: the model's tension operator w T_ss − |X_ss|² T when
//! |X_s| = 1). The right side must be the whole A e, not its leading term c0 e: the stretch
//! that contact leaves is a few grid points wide, where the bending term Γ k⁴ ≫ c0, and a δT
//! sized by c0 alone moves it by a fraction c0 / (c0 + Γ k⁴) (under 1 % at 3 grid points).
//! The update is δX = A⁻¹ g with A's factors, without the contact
//! pairs' Woodbury coupling: with it, the pairs resist a correction the δT was not sized
//! for (measured in docs/accuracy-and-performance.md). V^{n+1} follows from the
//! corrected X^{n+1} by the BDF formula, as without the correction. It is a projection onto
//! the constraint through the step's own operator (a pressure projection, Chorin): the force
//! that holds the length acts within the step instead of one step late.
//! Cost per correction: two derivatives of X^{n+1}, three of e, one solve with the tension's
//! factors and one three-column solve with A's factors.

use super::fd::Derivatives;
use super::tension::TensionSolve;
use super::vec3::dot;

/// The implicit operator c0 I + Γ D4 − T* D2 − w T*_s D1, as the correction reads it.
#[derive(Clone, Copy)]
pub(super) struct Operator<'a> {
    pub c0: f64,
    pub gamma: f64,
    pub tension_weight: f64,
    pub t_star: &'a [f64],
    pub t_s: &'a [f64],
}

/// A correction is skipped when the largest |e| of X^{n+1} is already below this: far below
/// the errors the checks bound (1e-3 in length, 5e-2 in stretch), and it leaves the calm
/// stretches of a run, where e stays small without help, at the cost of the scheme without
/// corrections plus one derivative.
pub(super) const CORRECTION_TOLERANCE: f64 = 1e-5;

/// Buffers of the correction: its right side, δT and δT_s, the derivatives of X^{n+1} and e.
pub(super) struct ConstraintProjection {
    /// Right side, then δT.
    t: Vec<[f64; 1]>,
    dt_field: Vec<f64>,
    dts: Vec<f64>,
    xs: Vec<[f64; 3]>,
    xss: Vec<[f64; 3]>,
    /// e = ½(|X_s|² − 1) of X^{n+1} and its derivatives e_s, e_ss, e_ssss.
    e: Vec<f64>,
    es: [Vec<f64>; 3],
    /// The force g, then δX.
    pub force: Vec<[f64; 3]>,
}

impl ConstraintProjection {
    pub fn new(n: usize) -> Self {
        Self {
            t: vec![[0.0]; n],
            dt_field: vec![0.0; n],
            dts: vec![0.0; n],
            xs: vec![[0.0; 3]; n],
            xss: vec![[0.0; 3]; n],
            e: vec![0.0; n],
            es: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
            force: vec![[0.0; 3]; n],
        }
    }

    /// The force g of the δT that puts `x` on the linearised constraint into [`Self::force`]
    /// (rows `interior` only; the free-end rows stay zero), for the implicit `operator`. The
    /// δT operator is the tension's, factored at X^n in stage 4 of this step (`tension`): the
    /// left side above at |X_s| = 1, an O(dt) change from X^{n+1}, and one factorisation
    /// less. False, and no force, when max |e| ≤ [`CORRECTION_TOLERANCE`].
    pub fn correction_force(
        &mut self,
        ops: &Derivatives,
        x: &[[f64; 3]],
        operator: Operator<'_>,
        tension: &TensionSolve,
        interior: std::ops::Range<usize>,
    ) -> bool {
        let n = x.len();
        let w = operator.tension_weight;
        let [d1, d2, _, d4] = &ops.d;
        d1.apply3(x, &mut self.xs);
        let mut worst: f64 = 0.0;
        for (e, xs) in self.e.iter_mut().zip(&self.xs) {
            *e = 0.5 * (dot(*xs, *xs) - 1.0);
            worst = worst.max(e.abs());
        }
        if worst <= CORRECTION_TOLERANCE {
            return false;
        }
        d2.apply3(x, &mut self.xss);
        d1.apply(&self.e, &mut self.es[0]);
        d2.apply(&self.e, &mut self.es[1]);
        d4.apply(&self.e, &mut self.es[2]);
        for i in 1..n - 1 {
            let [e1, e2, e4] = [self.es[0][i], self.es[1][i], self.es[2][i]];
            let (t, ts) = (operator.t_star[i], operator.t_s[i]);
            self.t[i][0] = -(operator.c0 * self.e[i] + operator.gamma * e4 - t * e2 - w * ts * e1);
        }
        for i in [0, n - 1] {
            self.t[i][0] = 0.0;
        }
        tension.apply_inverse(&mut self.t);
        for (o, t) in self.dt_field.iter_mut().zip(&self.t) {
            *o = t[0];
        }
        d1.apply(&self.dt_field, &mut self.dts);
        self.force.iter_mut().for_each(|f| *f = [0.0; 3]);
        for i in interior {
            let (a, b) = (w * self.dts[i], self.dt_field[i]);
            let (xs, xss) = (self.xs[i], self.xss[i]);
            self.force[i] = [
                a * xs[0] + b * xss[0],
                a * xs[1] + b * xss[1],
                a * xs[2] + b * xss[2],
            ];
        }
        true
    }
}
