//! Inertial model (St > 0), with V = X_t and D = I − ½ X_s X_sᵀ:
//!   St V_t + V + Γ X_ssss − (T X_s)_s = u − ½ X_s X_s·(u − V) + F_c,
//! the left side implicit (isotropic, so one scalar banded matrix serves x, y and z), the right
//! side explicit. Tension (T = 0 at the ends), from ∂_s(eq)·X_s and the twice-differentiated
//! constraint, with the length penalty entering as a target for ë, e = ½(|X_s|² − 1):
//!   T_ss − |X_ss|² T = St(ë* − |V_s|²) − Γ(3|X_sss|² + 4 X_ss·X_ssss) − ½ X_s·(u_s − V_s)
//!                      + ½ X_ss·(u − V) − X_s·∂_s F_c,    ë* = −2κ ė − κ² e,  ė = X_s·V_s
//! (the ½ X_s·V_s = ½ ė term vanishes for the exact constraint; keeping it makes the discrete
//! constraint follow ë* instead of an extra drag-damped version of it).
//!
//! Stability, measured: BDF3 is only A(α)-stable, and with St > 0 the weakly damped bending
//! oscillations (eigenvalues −1/2St ± i√(Γk⁴/St)) fall inside its instability lobe (Re z ≥
//! −0.083) when dt < St/6; such settings are refused ([`crate::fiber::SceneSpec::validate`]).
//! BDF1/2 are A-stable.

use super::{BdfWeights, FiberModel};
use crate::fiber::fd::Stencil;
use crate::fiber::fields::Fields;
use crate::fiber::implicit_contact::ForceResponse;
use crate::fiber::vec3::{dot, map3};

/// St > 0.
pub(in crate::fiber) struct Inertial {
    pub stokes: f64,
    pub rigidity: f64,
}

impl FiberModel for Inertial {
    fn velocity_derivatives(&self, d1: &Stencil, v: &[[f64; 3]], vs: &mut [[f64; 3]]) {
        d1.apply3(v, vs);
    }

    fn tension_weight(&self) -> f64 {
        1.0
    }

    fn tension_rhs(&self, f: &Fields, v: &[[f64; 3]], kappa: f64, rhs: &mut [[f64; 1]]) {
        let (st, gamma) = (self.stokes, self.rigidity);
        for i in 1..rhs.len() - 1 {
            let (xs, xss, xsss, xssss) = (f.xs[i], f.xss[i], f.xsss[i], f.xssss[i]);
            let bend = gamma * (3.0 * dot(xsss, xsss) + 4.0 * dot(xss, xssss));
            let (_, fcs) = f.contact_at(i);
            let (v, vs) = (v[i], f.vs[i]);
            let e = 0.5 * (dot(xs, xs) - 1.0);
            let edot = dot(xs, vs);
            let eddot = -2.0 * kappa * edot - kappa * kappa * e;
            let w = map3(|k| f.u[i][k] - v[k]);
            rhs[i][0] = st * (eddot - dot(vs, vs)) - bend - 0.5 * (dot(xs, f.us[i]) - edot)
                + 0.5 * dot(xss, w)
                - dot(xs, fcs);
        }
    }

    fn explicit_terms(&self, f: &Fields, v: &[[f64; 3]], e: &mut [[f64; 3]]) {
        for i in 0..e.len() {
            let (t, v) = (f.xs[i], v[i]);
            let w = map3(|k| f.u[i][k] - v[k]);
            let tw = dot(t, w);
            e[i] = map3(|k| f.u[i][k] - 0.5 * t[k] * tw);
        }
    }

    /// The force enters as it is (drag D acts on V, not on F_c).
    fn mobile_forces(&self, _: &[[f64; 3]], fc: &[[f64; 3]], out: &mut [[f64; 3]]) {
        out.copy_from_slice(fc);
    }

    fn force_response(&self) -> ForceResponse {
        ForceResponse::Inertial
    }

    /// St (a0 X^{n+1} − ΣX)/dt² terms and the drag's (a0 X^{n+1} − ΣX)/dt.
    fn bdf_weights(&self, a0: f64, dt: f64) -> BdfWeights {
        let st = self.stokes;
        BdfWeights {
            c0: st * a0 * a0 / (dt * dt) + a0 / dt,
            cx: st * a0 / (dt * dt) + 1.0 / dt,
            cv: st / dt,
        }
    }
}
