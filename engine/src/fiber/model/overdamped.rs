//! Overdamped model (St = 0): X_t = u + (I + X_s X_sᵀ)[(T X_s)_s − Γ X_ssss + F_c], with
//! −Γ X_ssss and 2 T_s X_s + T X_ss implicit and the tangential bending part
//! X_s·X_ssss = −3 X_ss·X_sss explicit; tension (Tornberg & Shelley 2004, eq. 24):
//!   2T_ss − |X_ss|² T = K|X_s|(1 − |X_s|) − X_s·u_s − Γ(6|X_sss|² + 7 X_ss·X_ssss)
//!                       − 2 X_s·∂_s F_c − X_ss·F_c.

use super::{BdfWeights, FiberModel};
use crate::fiber::fd::Stencil;
use crate::fiber::fields::Fields;
use crate::fiber::implicit_contact::ForceResponse;
use crate::fiber::vec3::{dot, map3};

/// St = 0.
pub(in crate::fiber) struct Overdamped {
    pub rigidity: f64,
}

impl FiberModel for Overdamped {
    /// No term reads V: the velocity is only the BDF derivative of X.
    fn velocity_derivatives(&self, _: &Stencil, _: &[[f64; 3]], _: &mut [[f64; 3]]) {}

    fn tension_weight(&self) -> f64 {
        2.0
    }

    fn tension_rhs(&self, f: &Fields, _: &[[f64; 3]], kappa: f64, rhs: &mut [[f64; 1]]) {
        let gamma = self.rigidity;
        for i in 1..rhs.len() - 1 {
            let (xs, xss, xsss, xssss) = (f.xs[i], f.xss[i], f.xsss[i], f.xssss[i]);
            let bend = gamma * (6.0 * dot(xsss, xsss) + 7.0 * dot(xss, xssss));
            let stretch = dot(xs, xs).sqrt();
            let (fc, fcs) = f.contact_at(i);
            rhs[i][0] = kappa * stretch * (1.0 - stretch)
                - dot(xs, f.us[i])
                - bend
                - 2.0 * dot(xs, fcs)
                - dot(xss, fc);
        }
    }

    fn explicit_terms(&self, f: &Fields, _: &[[f64; 3]], e: &mut [[f64; 3]]) {
        let gamma = self.rigidity;
        for i in 0..e.len() {
            let t = f.xs[i];
            let tang = 3.0 * gamma * dot(f.xss[i], f.xsss[i]);
            e[i] = map3(|k| f.u[i][k] + t[k] * tang);
        }
    }

    /// The mobility I + X_s X_sᵀ of the anisotropic drag.
    fn mobile_forces(&self, xs: &[[f64; 3]], fc: &[[f64; 3]], out: &mut [[f64; 3]]) {
        for i in 0..out.len() {
            let (t, fc) = (xs[i], fc[i]);
            let tf = dot(t, fc);
            out[i] = map3(|k| fc[k] + t[k] * tf);
        }
    }

    fn force_response(&self) -> ForceResponse {
        ForceResponse::Overdamped
    }

    fn bdf_weights(&self, a0: f64, dt: f64) -> BdfWeights {
        BdfWeights {
            c0: a0 / dt,
            cx: 1.0 / dt,
            cv: 0.0,
        }
    }
}
