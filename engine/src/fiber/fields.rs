//! Stages 1 and 2 of a step: the fields at level n that every later stage reads, and the
//! derivatives and flow that fill them. The contact stage (3, [`super::contact`]) adds F_c.

use super::fd::Derivatives;
use crate::flow::Flow;

/// Grid fields of the state X^n, V^n: what the stages compute and the models read.
pub(super) struct Fields {
    /// X_s … X_ssss.
    pub xs: Vec<[f64; 3]>,
    pub xss: Vec<[f64; 3]>,
    pub xsss: Vec<[f64; 3]>,
    pub xssss: Vec<[f64; 3]>,
    /// V_s, for the models that read it ([`super::model::FiberModel::velocity_derivatives`]).
    pub vs: Vec<[f64; 3]>,
    /// Flow velocity u(X^n) and its derivative along the fiber u_s = ∇u · X_s.
    pub u: Vec<[f64; 3]>,
    pub us: Vec<[f64; 3]>,
    /// Contact force F_c(X^n) and ∂_s F_c; read only where `contact` is true.
    pub fc: Vec<[f64; 3]>,
    pub fcs: Vec<[f64; 3]>,
    /// Whether a pair is in range this step (F_c is then non-zero somewhere).
    pub contact: bool,
    /// F_c through the model's mobility ([`super::model::FiberModel::mobile_forces`]).
    pub fc_mobile: Vec<[f64; 3]>,
}

impl Fields {
    pub fn new(n: usize) -> Self {
        let z3 = vec![[0.0; 3]; n];
        Self {
            xs: z3.clone(),
            xss: z3.clone(),
            xsss: z3.clone(),
            xssss: z3.clone(),
            vs: z3.clone(),
            u: z3.clone(),
            us: z3.clone(),
            fc: z3.clone(),
            fcs: z3.clone(),
            contact: false,
            fc_mobile: z3,
        }
    }

    /// Stage 1: X_s … X_ssss of `x` (FD on the non-uniform grid).
    pub fn derivatives(&mut self, ops: &Derivatives, x: &[[f64; 3]]) {
        let [d1, d2, d3, d4] = &ops.d;
        d1.apply3(x, &mut self.xs);
        d2.apply3(x, &mut self.xss);
        d3.apply3(x, &mut self.xsss);
        d4.apply3(x, &mut self.xssss);
    }

    /// Stage 2: u(X^n) and u_s at `time` (zero, without evaluating, for a quiescent fluid).
    /// Needs X_s (stage 1).
    pub fn flow(&mut self, flow: &dyn Flow, x: &[[f64; 3]], time: f64) {
        if flow.is_quiescent() {
            self.u.iter_mut().for_each(|v| *v = [0.0; 3]);
            self.us.iter_mut().for_each(|v| *v = [0.0; 3]);
            return;
        }
        flow.velocity_along(x, &self.xs, time, &mut self.u, &mut self.us);
    }

    /// F_c and ∂_s F_c at point `i`, zero when no pair is in range.
    #[inline(always)]
    pub fn contact_at(&self, i: usize) -> ([f64; 3], [f64; 3]) {
        if self.contact {
            (self.fc[i], self.fcs[i])
        } else {
            ([0.0; 3], [0.0; 3])
        }
    }
}
