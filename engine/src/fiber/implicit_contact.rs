//! Linearly implicit contact: the step solves
//!   (A ⊗ I₃ + Σ_p k_p a_p b_pᵀ) X^{n+1} = r + F_c(X^n) + Σ_p k_p a_p b_pᵀ X^n,
//! i.e. F_c(X^{n+1}) ≈ F_c(X^n) − J (X^{n+1} − X^n) with the normal stiffness J of every active
//! pair p = (i, j): b_p = (e_i − e_j) ⊗ n̂_p picks the change of the pair distance, a_p is
//! its spread force K e_i − K e_j along n̂_p as the model applies it at each receiving point
//! ([`ForceResponse`]; K the contact kernel, free-end rows zeroed).
//! The linearisation error is O(|X^{n+1} − X^n|²), so BDF2 stays second order, and a pressed
//! pair is integrated implicitly however stiff it is (ω dt ≈ 5 at dt = 2e-3 was the cause of
//! the dense-contact failures).
//!
//! A is the scalar banded operator shared by x, y and z; the contact part has rank m (the
//! active pairs), so it is added by the Woodbury identity:
//!   M⁻¹ r = y − Ā⁻¹ U c,   y = Ā⁻¹ r,   (diag(1/k) + Bᵀ Ā⁻¹ U) c = Bᵀ y.
//! The m × m capacitance system is solved by GMRES, never formed: a product with it costs one
//! three-column banded solve and O(m) kernel work. Scaled by √k on both sides it reads
//! (I + √K Bᵀ Ā⁻¹ U √K) ĉ = √K Bᵀ y, identity plus the pairs' compliance coupling, which
//! converges in a few tens of iterations where the direct solve (multi-column banded solve for
//! Z = Ā⁻¹ U and a dense LU) cost O(N m + m³) per step: 93 % of a λ = 12 run at m ≈ 300 pairs.
//! GMRES without restart is exact after m iterations, so it is also the fallback.
//!
//! The first guess ([`ContactGuess`], `Numerics::contact_guess`; ĉ = 0 up to numerics-6). Since
//! ĉ = √K Bᵀ X^{n+1} exactly (c = K Bᵀ X^{n+1}: each pair's stiffness times its new separation),
//! `predicted`, the default, starts from √K Bᵀ (X^n + dt (3 V^n − V^{n−1}) / 2): 17.8 → 12.3 iterations per
//! solve on a crumpled λ = 12 state, the same tolerance 1e-13 ‖g‖ on the residual
//! (docs/accuracy-and-performance.md).

use super::banded::BandedLu;
use super::contact::{ContactModel, ContactPair};
use super::ContactGuess;

/// X^n, V^n, V^{n−1} (when the history holds it) and dt, for the
/// [`ContactGuess::Predicted`] guess.
#[derive(Clone, Copy)]
pub struct Motion<'a> {
    pub x: &'a [[f64; 3]],
    pub v: &'a [[f64; 3]],
    pub v_old: Option<&'a [[f64; 3]]>,
    pub dt: f64,
}

impl Motion<'_> {
    /// X^{n+1} predicted at point l: X^n + dt (3 V^n − V^{n−1}) / 2 (error O(dt³)), or
    /// X^n + dt V^n without V^{n−1}.
    fn predict(&self, l: usize) -> [f64; 3] {
        let (x, v, dt) = (self.x[l], self.v[l], self.dt);
        match self.v_old {
            Some(old) => std::array::from_fn(|k| x[k] + dt * (1.5 * v[k] - 0.5 * old[l][k])),
            None => std::array::from_fn(|k| x[k] + dt * v[k]),
        }
    }
}

/// Reusable buffers of the Woodbury correction.
#[derive(Default)]
pub struct ContactCoupling {
    /// Pairs whose correction is applied (copied, so the model can move on).
    pub(crate) pairs: Vec<ContactPair>,
    /// Spread force rows of every pair: pair q owns `spread[offsets[q]..offsets[q + 1]]`.
    spread: Vec<(u32, [f64; 3])>,
    offsets: Vec<usize>,
    /// √k of every pair.
    root_k: Vec<f64>,
    /// A field on the grid (U v, then Ā⁻¹ U v).
    field: Vec<[f64; 3]>,
    /// Krylov basis, column-major (m values per vector), and the Hessenberg matrix.
    basis: Vec<f64>,
    hessenberg: Vec<f64>,
    /// GMRES's per-pair vectors, kept so that a step allocates nothing.
    krylov: KrylovScratch,
    /// GMRES iterations of the last correction.
    pub(crate) last_iterations: usize,
    /// Corrections applied and GMRES iterations summed over them (for the benchmark).
    pub(crate) solves: u64,
    pub(crate) total_iterations: u64,
    /// Pairs summed over the solves (for the benchmark).
    pub(crate) total_pairs: u64,
    /// GMRES's first guess ([`super::Numerics::contact_guess`]).
    pub(crate) guess: ContactGuess,
    /// GMRES stops when the scaled residual falls below this fraction of the scaled right
    /// side ([`super::Numerics::contact_tolerance`]).
    pub(crate) tolerance: StoppingRule,
}

/// [`ContactCoupling::tolerance`], whose default is the stopping rule of every numerics version.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct StoppingRule(pub(crate) f64);

impl Default for StoppingRule {
    fn default() -> Self {
        Self(super::DEFAULT_CONTACT_TOLERANCE)
    }
}

/// How the position equation applies a force at a grid point, and so how the correction must
/// apply its linearised pair force there (tangent t = X_s at the receiving point).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForceResponse {
    /// St > 0: the force enters as it is. The correction carries only its part normal to t,
    /// so that it does not stretch the fiber (the tension, computed before the solve, balances
    /// the explicit force); the tangential part stays explicit, where inertia bounds its rate
    /// (ω dt = √(k/St) dt below 2 at the tangential fractions that occur).
    Inertial,
    /// St = 0: the force enters through the mobility I + t tᵀ of the anisotropic drag, as the
    /// explicit force does. Nothing bounds an explicit tangential stiffness here (k dt ≈ 25
    /// per pair at dt = 4e-3), so the correction carries the whole mobile force: a tangential
    /// part left explicit made the stretch flip sign from step to step beside dense contact.
    Overdamped,
}

impl ForceResponse {
    /// The direction in which a unit pair force along `n` acts at a point with tangent `t`.
    fn direction(self, n: [f64; 3], t: [f64; 3]) -> [f64; 3] {
        let tn = t[0] * n[0] + t[1] * n[1] + t[2] * n[2];
        let gain = match self {
            Self::Inertial => -tn / (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]),
            Self::Overdamped => tn,
        };
        [n[0] + gain * t[0], n[1] + gain * t[1], n[2] + gain * t[2]]
    }
}

/// Per-pair vectors of one correction: the right side g, the solution ĉ, the Givens rotations,
/// the least-squares residual, the new Krylov vector w, the current basis vector v and the
/// back-substituted coefficients c.
#[derive(Default)]
struct KrylovScratch {
    g: Vec<f64>,
    coef: Vec<f64>,
    cs: Vec<f64>,
    sn: Vec<f64>,
    residual: Vec<f64>,
    w: Vec<f64>,
    v: Vec<f64>,
    c: Vec<f64>,
}

fn along(n: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    n[0] * (a[0] - b[0]) + n[1] * (a[1] - b[1]) + n[2] * (a[2] - b[2])
}

impl ContactCoupling {
    /// Visits the non-zero rows of a_p: (row, weight × direction).
    fn spread_force(
        p: &ContactPair,
        model: &ContactModel,
        response: ForceResponse,
        tangents: &[[f64; 3]],
        interior: &std::ops::Range<usize>,
        mut visit: impl FnMut(usize, [f64; 3]),
    ) {
        for (node, sign) in [(p.i as usize, 1.0), (p.j as usize, -1.0)] {
            let (lo, w) = model.kernel(node);
            for (k, wk) in w.iter().enumerate() {
                let l = lo + k;
                if interior.contains(&l) {
                    let d = response.direction(p.normal, tangents[l]);
                    visit(l, [sign * wk * d[0], sign * wk * d[1], sign * wk * d[2]]);
                }
            }
        }
    }

    /// Adds Σ_p k_p a_p (b_pᵀ X^n) to the right-hand side rows `interior`.
    pub fn add_linearisation(
        pairs: &[ContactPair],
        model: &ContactModel,
        response: ForceResponse,
        x: &[[f64; 3]],
        tangents: &[[f64; 3]],
        interior: std::ops::Range<usize>,
        rhs: &mut [[f64; 3]],
    ) {
        for p in pairs {
            let (i, j) = (p.i as usize, p.j as usize);
            let sep = along(p.normal, x[i], x[j]);
            Self::spread_force(p, model, response, tangents, &interior, |l, a| {
                for c in 0..3 {
                    rhs[l][c] += p.stiffness * sep * a[c];
                }
            });
        }
    }

    /// field ← Ā⁻¹ U √K v: the displacement that pair coefficients v cause.
    fn solve_spread(&mut self, lu: &BandedLu, v: &[f64]) {
        self.field.iter_mut().for_each(|f| *f = [0.0; 3]);
        for (q, &vq) in v.iter().enumerate() {
            let c = vq * self.root_k[q];
            for &(l, a) in &self.spread[self.offsets[q]..self.offsets[q + 1]] {
                let f = &mut self.field[l as usize];
                for k in 0..3 {
                    f[k] += c * a[k];
                }
            }
        }
        lu.solve(&mut self.field);
    }

    /// out ← (I + √K Bᵀ Ā⁻¹ U √K) v.
    fn apply_capacitance(&mut self, lu: &BandedLu, v: &[f64], out: &mut [f64]) {
        self.solve_spread(lu, v);
        for (r, p) in self.pairs.iter().enumerate() {
            let z = along(p.normal, self.field[p.i as usize], self.field[p.j as usize]);
            out[r] = v[r] + self.root_k[r] * z;
        }
    }

    /// Turns y = Ā⁻¹ r' (already solved, in place) into M⁻¹ r'. `lu` is the factored A.
    /// Returns false when GMRES does not reach its tolerance within m iterations (the
    /// capacitance matrix is singular to working precision).
    #[allow(clippy::too_many_arguments)] // the step's fields, each read once
    pub fn correct(
        &mut self,
        lu: &BandedLu,
        model: &ContactModel,
        response: ForceResponse,
        tangents: &[[f64; 3]],
        interior: std::ops::Range<usize>,
        y: &mut [[f64; 3]],
        motion: Motion,
    ) -> bool {
        let m = self.pairs.len();
        self.last_iterations = 0;
        if m == 0 {
            return true;
        }
        self.spread.clear();
        self.offsets.clear();
        self.offsets.push(0);
        for p in &self.pairs {
            let spread = &mut self.spread;
            Self::spread_force(p, model, response, tangents, &interior, |l, a| {
                spread.push((l as u32, a))
            });
            self.offsets.push(self.spread.len());
        }
        self.root_k.clear();
        self.root_k
            .extend(self.pairs.iter().map(|p| p.stiffness.sqrt()));
        self.field.resize(y.len(), [0.0; 3]);

        // GMRES from ĉ = 0 (or the first guess of `self.guess`) on Ĉ ĉ = g, g = √K Bᵀ y:
        // Arnoldi with modified Gram–Schmidt, Givens rotations for the least-squares problem.
        let mut krylov = std::mem::take(&mut self.krylov);
        let converged = self.solve_capacitance(lu, &mut krylov, y, motion);
        if converged {
            // y ← y − Ā⁻¹ U √K ĉ.
            self.solve_spread(lu, &krylov.coef);
            for (yl, fl) in y.iter_mut().zip(&self.field) {
                for k in 0..3 {
                    yl[k] -= fl[k];
                }
            }
        }
        self.krylov = krylov;
        converged
    }

    /// ĉ = Ĉ⁻¹ g into `krylov.coef` (g = √K Bᵀ y); false without convergence.
    fn solve_capacitance(
        &mut self,
        lu: &BandedLu,
        krylov: &mut KrylovScratch,
        y: &[[f64; 3]],
        motion: Motion,
    ) -> bool {
        let m = self.pairs.len();
        krylov.g.clear();
        krylov.g.extend(
            self.pairs
                .iter()
                .zip(&self.root_k)
                .map(|(p, rk)| rk * along(p.normal, y[p.i as usize], y[p.j as usize])),
        );
        let beta = krylov.g.iter().map(|v| v * v).sum::<f64>().sqrt();
        krylov.coef.clear();
        krylov.coef.resize(m, 0.0);
        if beta > 0.0 {
            let tolerance = self.tolerance.0 * beta;
            // A warm start's guess ĉ0: GMRES then solves for the correction from the residual
            // g − Ĉ ĉ0, to the same absolute tolerance.
            let mut start = beta;
            if self.guess(&mut krylov.coef, motion) {
                krylov.w.resize(m, 0.0);
                self.apply_capacitance(lu, &krylov.coef, &mut krylov.w);
                for (gi, wi) in krylov.g.iter_mut().zip(&krylov.w) {
                    *gi -= wi;
                }
                start = krylov.g.iter().map(|v| v * v).sum::<f64>().sqrt();
            }
            let iterations = if start <= tolerance {
                0
            } else {
                let Some(iterations) = self.gmres(lu, krylov, start, tolerance) else {
                    return false;
                };
                iterations
            };
            self.last_iterations = iterations;
            self.solves += 1;
            self.total_iterations += iterations as u64;
            self.total_pairs += m as u64;
        }
        true
    }

    /// The first guess ĉ0 into `x` (zero: unchanged); false when it is all zero.
    fn guess(&self, x: &mut [f64], motion: Motion) -> bool {
        let mut any = false;
        for ((xq, p), rk) in x.iter_mut().zip(&self.pairs).zip(&self.root_k) {
            *xq = match self.guess {
                ContactGuess::Zero => 0.0,
                ContactGuess::Predicted => {
                    let (i, j) = (p.i as usize, p.j as usize);
                    rk * along(p.normal, motion.predict(i), motion.predict(j))
                }
            };
            any |= *xq != 0.0;
        }
        any
    }

    /// Solves Ĉ δ = r (‖r‖ = beta; `krylov.g`) until the residual is below `tolerance`, and
    /// adds δ to `krylov.coef`; returns the iterations, or None without convergence.
    fn gmres(
        &mut self,
        lu: &BandedLu,
        krylov: &mut KrylovScratch,
        beta: f64,
        tolerance: f64,
    ) -> Option<usize> {
        let KrylovScratch {
            g,
            coef: x,
            cs,
            sn,
            residual,
            w,
            v,
            c,
        } = krylov;
        let m = g.len();
        let cap = m + 1;
        self.basis.clear();
        self.basis.extend(g.iter().map(|v| v / beta));
        self.hessenberg.clear();
        self.hessenberg.resize(cap * m, 0.0); // column k holds h[0..=k+1][k]
        cs.clear();
        sn.clear();
        residual.clear();
        residual.resize(cap, 0.0);
        residual[0] = beta;
        w.clear();
        w.resize(m, 0.0);
        let mut done = 0;
        for k in 0..m {
            v.clear();
            v.extend_from_slice(&self.basis[k * m..(k + 1) * m]);
            self.apply_capacitance(lu, v, w);
            let h = &mut self.hessenberg[k * cap..(k + 1) * cap];
            for (j, hj) in h.iter_mut().enumerate().take(k + 1) {
                let vj = &self.basis[j * m..(j + 1) * m];
                *hj = vj.iter().zip(w.iter()).map(|(a, b)| a * b).sum::<f64>();
                for (wi, vi) in w.iter_mut().zip(vj) {
                    *wi -= *hj * vi;
                }
            }
            let norm = w.iter().map(|v| v * v).sum::<f64>().sqrt();
            h[k + 1] = norm;
            for j in 0..k {
                let (a, b) = (h[j], h[j + 1]);
                h[j] = cs[j] * a + sn[j] * b;
                h[j + 1] = -sn[j] * a + cs[j] * b;
            }
            let r = h[k].hypot(h[k + 1]);
            if r == 0.0 || !r.is_finite() {
                return None;
            }
            cs.push(h[k] / r);
            sn.push(h[k + 1] / r);
            h[k] = r;
            h[k + 1] = 0.0;
            residual[k + 1] = -sn[k] * residual[k];
            residual[k] *= cs[k];
            done = k + 1;
            if residual[k + 1].abs() <= tolerance || norm == 0.0 {
                break;
            }
            self.basis.extend(w.iter().map(|v| v / norm));
        }
        if residual[done].abs() > tolerance {
            return None;
        }
        // Back substitution for the Krylov coefficients, then x = V c.
        c.clear();
        c.extend_from_slice(&residual[..done]);
        for i in (0..done).rev() {
            for j in i + 1..done {
                c[i] -= self.hessenberg[j * cap + i] * c[j];
            }
            c[i] /= self.hessenberg[i * cap + i];
        }
        // x starts at zero (cold) or at the guess (warm): x += V c.
        for (j, cj) in c.iter().enumerate() {
            for (xi, vi) in x.iter_mut().zip(&self.basis[j * m..(j + 1) * m]) {
                *xi += cj * vi;
            }
        }
        Some(done)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The spread force points where each model's equation moves a point under a unit pair
    /// force: normal to the tangent at St > 0, through the mobility I + t tᵀ at St = 0.
    #[test]
    fn each_model_receives_the_pair_force_as_its_equation_applies_it() {
        let t = [0.6, 0.8 * 0.999, 0.02]; // |t| ≠ 1 by a little, as on the discrete grid
        let n = [0.48, -0.6, 0.64];
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let response = |stokes| {
            let physics = crate::fiber::Physics {
                stokes,
                ..Default::default()
            };
            crate::fiber::model::for_physics(&physics).force_response()
        };
        let inertial = response(1e-2).direction(n, t);
        assert!(dot(inertial, t).abs() < 1e-15, "{inertial:?}");
        let mobile = response(0.0).direction(n, t);
        let tn = dot(t, n);
        for k in 0..3 {
            assert!((mobile[k] - (n[k] + t[k] * tn)).abs() < 1e-15, "{mobile:?}");
        }
        // Along the tangent the overdamped fiber moves twice as far (drag ratio 2).
        assert!(((dot(mobile, t) - tn) / tn - dot(t, t)).abs() < 1e-14);
    }

    /// The GMRES correction solves the full coupled system (A ⊗ I₃ + Σ k a bᵀ) x = r: checked
    /// by its residual against a dense product, with pairs dense enough that their spread
    /// forces overlap and stiff enough that the contact part dominates A.
    #[test]
    fn correction_solves_the_coupled_system() {
        for response in [ForceResponse::Inertial, ForceResponse::Overdamped] {
            correction_solves_the_coupled_system_for(response);
        }
    }

    /// (~95 lines: one hand-built system, its reference solution and the comparison.)
    /// The hand-built system of the tests: a non-symmetric banded operator (factored, and
    /// dense for the residual), 40 overlapping pairs (stiffness 50–450 times `stiffness`:
    /// at 1 GMRES needs all 40 iterations, at 0.05 it converges geometrically, in fewer), a
    /// random right side.
    struct Synthetic {
        n: usize,
        dense: Vec<Vec<f64>>,
        lu: BandedLu,
        model: ContactModel,
        tangents: Vec<[f64; 3]>,
        pairs: Vec<ContactPair>,
        interior: std::ops::Range<usize>,
        r: Vec<[f64; 3]>,
    }

    fn synthetic(stiffness: f64) -> Synthetic {
        let n = 120;
        let s: Vec<f64> = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
        let ds = s[1];
        let quad: Vec<f64> = (0..n)
            .map(|i| if i == 0 || i == n - 1 { ds / 2.0 } else { ds })
            .collect();
        let model = ContactModel::new(1e3, 0.01, 1.0, &s, &quad);
        // A non-symmetric banded operator like the step's: c0 I + Γ D4-like band + advection.
        let (kl, ku) = (3, 3);
        let mut dense = vec![vec![0.0; n]; n];
        let mut lu = BandedLu::new(n, kl, ku);
        let mut rng = 1u64;
        let mut next = || {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((rng >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for i in 0..n {
            for j in i.saturating_sub(kl)..(i + ku + 1).min(n) {
                let v = if i == j { 40.0 } else { 3.0 * next() };
                dense[i][j] = v;
                lu.add(i, j, v);
            }
        }
        lu.factor().unwrap();
        let tangents: Vec<[f64; 3]> = (0..n).map(|i| [1.0, 0.1 * (i as f64).sin(), 0.0]).collect();
        let mut pairs = Vec::new();
        for q in 0..40 {
            let (i, j) = (10 + q, 109 - q / 2);
            let a = 0.3 * q as f64;
            let nrm = [0.0, a.cos(), a.sin()];
            pairs.push(ContactPair {
                i: i as u32,
                j: j as u32,
                normal: nrm,
                stiffness: stiffness * (50.0 + 400.0 * (next() + 0.5)),
            });
        }
        let interior = 2..n - 2;
        let r: Vec<[f64; 3]> = (0..n).map(|_| [next(), next(), next()]).collect();
        Synthetic {
            n,
            dense,
            lu,
            model,
            tangents,
            pairs,
            interior,
            r,
        }
    }

    const NO_MOTION: Motion = Motion {
        x: &[],
        v: &[],
        v_old: None,
        dt: 0.0,
    };

    fn correction_solves_the_coupled_system_for(response: ForceResponse) {
        let Synthetic {
            n,
            dense,
            lu,
            model,
            tangents,
            pairs,
            interior,
            r,
        } = synthetic(1.0);
        let mut x = r.clone();
        lu.solve(&mut x);
        // From zero: the motion is not needed, and the iterations are those of the system.
        let mut coupling = ContactCoupling {
            pairs: pairs.clone(),
            guess: ContactGuess::Zero,
            ..Default::default()
        };
        assert!(coupling.correct(
            &lu,
            &model,
            response,
            &tangents,
            interior.clone(),
            &mut x,
            NO_MOTION
        ));
        assert!(coupling.last_iterations > 1 && coupling.last_iterations <= pairs.len());

        // Residual of the full system, dense.
        let mut res: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let mut v = [0.0; 3];
                for (j, aij) in dense[i].iter().enumerate() {
                    for c in 0..3 {
                        v[c] += aij * x[j][c];
                    }
                }
                v
            })
            .collect();
        for p in &pairs {
            let sep = along(p.normal, x[p.i as usize], x[p.j as usize]);
            ContactCoupling::spread_force(p, &model, response, &tangents, &interior, |l, a| {
                for c in 0..3 {
                    res[l][c] += p.stiffness * sep * a[c];
                }
            });
        }
        let norm = |f: &[[f64; 3]]| f.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
        for (rl, bl) in res.iter_mut().zip(&r) {
            for c in 0..3 {
                rl[c] -= bl[c];
            }
        }
        let rel = norm(&res) / norm(&r);
        assert!(rel < 1e-11, "relative residual {rel}");
        // The contact part matters: without it the residual would be large.
        let mut plain = r.clone();
        lu.solve(&mut plain);
        let moved = norm(
            &plain
                .iter()
                .zip(&x)
                .map(|(a, b)| [a[0] - b[0], a[1] - b[1], a[2] - b[2]])
                .collect::<Vec<_>>(),
        );
        assert!(
            moved > 1e-2 * norm(&plain),
            "contact changed x by only {moved}"
        );
    }

    /// Solves the synthetic system for right side `r` with `coupling`; returns the solution.
    fn solve_with(
        coupling: &mut ContactCoupling,
        sys: &Synthetic,
        r: &[[f64; 3]],
        motion: Motion,
    ) -> Vec<[f64; 3]> {
        let mut x = r.to_vec();
        sys.lu.solve(&mut x);
        coupling.pairs.clone_from(&sys.pairs);
        let response = ForceResponse::Inertial;
        let (t, i) = (&sys.tangents, sys.interior.clone());
        assert!(coupling.correct(&sys.lu, &sys.model, response, t, i, &mut x, motion));
        x
    }

    fn relative_difference(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
        let norm = |f: &mut dyn Iterator<Item = f64>| f.map(|v| v * v).sum::<f64>().sqrt();
        let diff = norm(
            &mut a
                .iter()
                .flatten()
                .zip(b.iter().flatten())
                .map(|(x, y)| x - y),
        );
        diff / norm(&mut b.iter().flatten().copied())
    }

    /// The `Predicted` guess √k b_pᵀ (X^n + dt (3 V^n − V^{n−1}) / 2): from a motion whose
    /// prediction lands near the solution, GMRES needs fewer iterations than from zero and
    /// reaches the same solution (ĉ = √K Bᵀ X^{n+1} holds for any right side).
    #[test]
    fn predicted_guess_converges_faster_to_the_same_solution() {
        let sys = synthetic(0.05);
        let mut cold = ContactCoupling {
            guess: ContactGuess::Zero,
            ..Default::default()
        };
        let x_cold = solve_with(&mut cold, &sys, &sys.r, NO_MOTION);
        let dt = 1e-3;
        let v: Vec<[f64; 3]> = (0..sys.n)
            .map(|l| [(l as f64).cos(), (0.5 * l as f64).sin(), 1.0])
            .collect();
        // X^n such that the prediction misses the solution by 1e-6 of its size.
        let x_n: Vec<[f64; 3]> = x_cold
            .iter()
            .zip(&v)
            .enumerate()
            .map(|(l, (x, v))| {
                std::array::from_fn(|k| x[k] * (1.0 + 1e-6 * (l as f64).sin()) - dt * v[k])
            })
            .collect();
        let motion = Motion {
            x: &x_n,
            v: &v,
            v_old: Some(&v),
            dt,
        };
        let mut warm = ContactCoupling {
            guess: ContactGuess::Predicted,
            ..Default::default()
        };
        let x_warm = solve_with(&mut warm, &sys, &sys.r, motion);
        assert!(
            warm.last_iterations + 3 <= cold.last_iterations,
            "warm {} cold {}",
            warm.last_iterations,
            cold.last_iterations
        );
        let d = relative_difference(&x_warm, &x_cold);
        assert!(d < 1e-12, "predicted and cold solutions differ by {d:e}");
        // Without V^{n−1} the prediction is X^n + dt V^n: the same here (V^{n−1} = V^n).
        let first_order = Motion {
            v_old: None,
            ..motion
        };
        let x_first = solve_with(&mut warm, &sys, &sys.r, first_order);
        assert!(relative_difference(&x_first, &x_cold) < 1e-12);
    }

    /// `Numerics::contact_tolerance`: a looser stopping rule takes fewer iterations, and moves
    /// the solution by no more than the tolerance allows. A residual below tol ‖g‖ bounds the
    /// coefficients' error by ‖Ĉ⁻¹‖ tol ‖g‖, and Ĉ (the identity plus the pairs' compliance
    /// coupling) is well conditioned, so the solution's error stays within a small multiple
    /// of tol (1.4 × at 1e-7 here).
    #[test]
    fn a_looser_contact_tolerance_takes_fewer_iterations_within_its_error() {
        let sys = synthetic(1.0);
        let solve = |tolerance: f64| {
            let mut coupling = ContactCoupling {
                guess: ContactGuess::Zero,
                tolerance: StoppingRule(tolerance),
                ..Default::default()
            };
            let x = solve_with(&mut coupling, &sys, &sys.r, NO_MOTION);
            (x, coupling.last_iterations)
        };
        let (reference, tight) = solve(crate::fiber::DEFAULT_CONTACT_TOLERANCE);
        let mut previous = tight;
        for tolerance in [1e-10, 1e-7, 1e-4, 1e-2] {
            let (x, iterations) = solve(tolerance);
            let error = relative_difference(&x, &reference);
            assert!(
                iterations <= previous,
                "{iterations} > {previous} at {tolerance:e}"
            );
            assert!(error < 10.0 * tolerance, "error {error:e} at {tolerance:e}");
            previous = iterations;
        }
        assert!(previous + 3 <= tight, "{previous} against {tight}");
    }
}
