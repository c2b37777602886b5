//! Background flows. A [`Flow`] gives the fluid velocity and its gradient at a point; the fiber
//! model only ever talks to this trait, so unsteady or other flows can be added later.

mod abc;
mod ftle;

pub use abc::{AbcFlow, TABLE_I};
pub use ftle::{finite_time_lyapunov, FtleEstimate};

/// A velocity field u(x, t). Steady flows ignore `t`.
pub trait Flow: Send + Sync {
    /// Velocity at `x` and time `t`.
    fn velocity(&self, x: [f64; 3], t: f64) -> [f64; 3];
    /// Velocity gradient `g[i][j] = ∂u_i/∂x_j` at `x` and time `t`.
    fn gradient(&self, x: [f64; 3], t: f64) -> [[f64; 3]; 3];
    /// Velocity and gradient together (flows override this to share work).
    fn velocity_and_gradient(&self, x: [f64; 3], t: f64) -> ([f64; 3], [[f64; 3]; 3]) {
        (self.velocity(x, t), self.gradient(x, t))
    }
    /// u at every point of `x` into `u`, and u_s = ∇u · X_s (the derivative along the fiber,
    /// tangents `xs`) into `us`: the flow stage of a step. A default method is compiled for each
    /// flow, so the per-point evaluation inlines into one loop (no virtual call per point).
    fn velocity_along(
        &self,
        x: &[[f64; 3]],
        xs: &[[f64; 3]],
        t: f64,
        u: &mut [[f64; 3]],
        us: &mut [[f64; 3]],
    ) {
        for (((x, s), u), us) in x.iter().zip(xs).zip(u).zip(us) {
            let (v, g) = self.velocity_and_gradient(*x, t);
            *u = v;
            let row = |r: [f64; 3]| r[0] * s[0] + r[1] * s[1] + r[2] * s[2];
            *us = [row(g[0]), row(g[1]), row(g[2])];
        }
    }
    /// True when the flow is zero everywhere, so callers may skip its evaluation.
    fn is_quiescent(&self) -> bool {
        false
    }
}

/// Serializable description of a flow; [`FlowSpec::build`] turns it into a [`Flow`].
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum FlowSpec {
    /// Quiescent fluid.
    None,
    /// Uniform velocity.
    Uniform([f64; 3]),
    /// Constant velocity gradient: u = G x.
    Linear([[f64; 3]; 3]),
    /// ABC flow with coefficients as given (normalised to A²+B²+C² = 1 by `build`).
    Abc([f64; 3]),
}

/// A flow description that cannot be built.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum FlowError {
    /// Not a Table I label.
    #[error("unknown flow label `{0}`: expected one of RF, 111, L1 … L12")]
    UnknownLabel(String),
    #[error("ABC coefficients {0:?} are all zero or not finite: give at least one non-zero finite value")]
    /// ABC coefficients that cannot be normalised.
    DegenerateAbc([f64; 3]),
    #[error("flow value {0} is not finite")]
    /// A velocity or gradient entry that is NaN or infinite.
    NotFinite(f64),
}

impl FlowSpec {
    /// The ABC flow of a Table I label (RF, 111, L1…L12).
    pub fn from_label(label: &str) -> Result<Self, FlowError> {
        TABLE_I
            .iter()
            .find(|row| row.label.eq_ignore_ascii_case(label))
            .map(|row| FlowSpec::Abc(row.abc()))
            .ok_or_else(|| FlowError::UnknownLabel(label.to_string()))
    }

    /// The ABC flow of polar angles (φ, ψ): A = cos ψ, B = sin ψ cos φ, C = sin ψ sin φ.
    pub fn from_angles(phi: f64, psi: f64) -> Self {
        FlowSpec::Abc([psi.cos(), psi.sin() * phi.cos(), psi.sin() * phi.sin()])
    }

    /// Normalised copy: ABC coefficients scaled to unit norm; other flows unchanged.
    pub fn normalised(&self) -> Result<Self, FlowError> {
        match self {
            FlowSpec::Abc(c) => {
                let n = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
                if !n.is_finite() || n == 0.0 {
                    return Err(FlowError::DegenerateAbc(*c));
                }
                Ok(FlowSpec::Abc([c[0] / n, c[1] / n, c[2] / n]))
            }
            FlowSpec::Uniform(u) => {
                check_finite(u.iter())?;
                Ok(self.clone())
            }
            FlowSpec::Linear(g) => {
                check_finite(g.iter().flatten())?;
                Ok(self.clone())
            }
            FlowSpec::None => Ok(self.clone()),
        }
    }

    /// Builds the flow (ABC coefficients normalised).
    pub fn build(&self) -> Result<Box<dyn Flow>, FlowError> {
        Ok(match self.normalised()? {
            FlowSpec::None => Box::new(Quiescent),
            FlowSpec::Uniform(u) => Box::new(UniformFlow(u)),
            FlowSpec::Linear(g) => Box::new(LinearFlow(g)),
            FlowSpec::Abc([a, b, c]) => Box::new(AbcFlow::new(a, b, c)),
        })
    }
}

fn check_finite<'a>(mut values: impl Iterator<Item = &'a f64>) -> Result<(), FlowError> {
    match values.find(|v| !v.is_finite()) {
        Some(v) => Err(FlowError::NotFinite(*v)),
        None => Ok(()),
    }
}

/// u = 0.
pub struct Quiescent;
impl Flow for Quiescent {
    fn velocity(&self, _: [f64; 3], _: f64) -> [f64; 3] {
        [0.0; 3]
    }
    fn gradient(&self, _: [f64; 3], _: f64) -> [[f64; 3]; 3] {
        [[0.0; 3]; 3]
    }
    fn is_quiescent(&self) -> bool {
        true
    }
}

/// u = U (constant).
pub struct UniformFlow(pub [f64; 3]);
impl Flow for UniformFlow {
    fn velocity(&self, _: [f64; 3], _: f64) -> [f64; 3] {
        self.0
    }
    fn gradient(&self, _: [f64; 3], _: f64) -> [[f64; 3]; 3] {
        [[0.0; 3]; 3]
    }
}

/// u = G x (constant velocity gradient G).
pub struct LinearFlow(pub [[f64; 3]; 3]);
impl Flow for LinearFlow {
    fn velocity(&self, x: [f64; 3], _: f64) -> [f64; 3] {
        let g = &self.0;
        [0, 1, 2].map(|i| g[i][0] * x[0] + g[i][1] * x[1] + g[i][2] * x[2])
    }
    fn gradient(&self, _: [f64; 3], _: f64) -> [[f64; 3]; 3] {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_normalised_and_match_angles() {
        for row in TABLE_I {
            let FlowSpec::Abc(c) = FlowSpec::from_label(row.label)
                .unwrap()
                .normalised()
                .unwrap()
            else {
                panic!()
            };
            let FlowSpec::Abc(d) = FlowSpec::from_angles(row.phi, row.psi) else {
                panic!()
            };
            for k in 0..3 {
                // Table I prints four decimals.
                assert!(
                    (c[k] - d[k]).abs() < 2e-3,
                    "{} {k}: {} vs {}",
                    row.label,
                    c[k],
                    d[k]
                );
            }
        }
        assert!(FlowSpec::from_label("L13").is_err());
    }

    #[test]
    fn abc_gradient_matches_finite_difference() {
        let flow = FlowSpec::from_label("L11").unwrap().build().unwrap();
        let x = [0.31, -0.72, 1.4];
        let g = flow.gradient(x, 0.0);
        let h = 1e-6;
        for j in 0..3 {
            let mut xp = x;
            let mut xm = x;
            xp[j] += h;
            xm[j] -= h;
            let (up, um) = (flow.velocity(xp, 0.0), flow.velocity(xm, 0.0));
            for i in 0..3 {
                let fd = (up[i] - um[i]) / (2.0 * h);
                assert!((fd - g[i][j]).abs() < 1e-8, "g[{i}][{j}]");
            }
        }
        // ABC flows are divergence-free.
        assert!((g[0][0] + g[1][1] + g[2][2]).abs() < 1e-14);
    }
}
