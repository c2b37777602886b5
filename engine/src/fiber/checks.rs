//! Stage 8 of a step: the checks of the new state (finite values, length and stretch errors,
//! and with contact on, strand passage), and the diagnostics they and the samples report.

use super::contact::{find_crossing, ContactModel};
use super::fd::Derivatives;
use super::vec3::dot;
use super::{Diagnostics, FiberError, Numerics};

/// What the checks need of the scene.
pub(super) struct Checks {
    /// Trapezoid quadrature weights on the grid.
    pub quad: Vec<f64>,
    /// Fiber length λ.
    length: f64,
    max_length_error: f64,
    max_stretch_error: f64,
    /// A given initial curve that breaks the free-end conditions fails in the first steps:
    /// the error then says so.
    initial_is_curve: bool,
    /// X_s of the checked state: a buffer, so that a step allocates nothing.
    xs: Vec<[f64; 3]>,
}

impl Checks {
    pub fn new(s: &[f64], length: f64, numerics: &Numerics, initial_is_curve: bool) -> Self {
        let n = s.len();
        let mut quad = vec![0.0; n];
        for i in 0..n - 1 {
            let h = s[i + 1] - s[i];
            quad[i] += 0.5 * h;
            quad[i + 1] += 0.5 * h;
        }
        Self {
            quad,
            length,
            max_length_error: numerics.max_length_error,
            max_stretch_error: numerics.max_stretch_error,
            initial_is_curve,
            xs: vec![[0.0; 3]; n],
        }
    }

    /// Diagnostics of positions `x` after `steps` steps.
    pub fn diagnostics(
        &self,
        ops: &Derivatives,
        x: &[[f64; 3]],
        contact: Option<&ContactModel>,
        steps: u64,
    ) -> Diagnostics {
        let mut xs = vec![[0.0; 3]; x.len()];
        ops.d[0].apply3(x, &mut xs);
        self.diagnostics_of(&xs, contact, steps)
    }

    /// Diagnostics of a state with tangents `xs`, after `steps` steps.
    fn diagnostics_of(
        &self,
        xs: &[[f64; 3]],
        contact: Option<&ContactModel>,
        steps: u64,
    ) -> Diagnostics {
        let (length_error, max_stretch_error) = self.length_errors(xs);
        let (min_distance, active_contacts) = match contact {
            Some(c) => (c.min_distance.min(c.range), c.pairs.len()),
            None => (f64::MAX, 0),
        };
        Diagnostics {
            length_error,
            max_stretch_error,
            min_distance,
            active_contacts,
            steps,
        }
    }

    /// (|L − λ|/λ, max | |X_s| − 1 |).
    fn length_errors(&self, xs: &[[f64; 3]]) -> (f64, f64) {
        let mut len = 0.0;
        let mut worst: f64 = 0.0;
        for (w, d) in self.quad.iter().zip(xs) {
            let m = dot(*d, *d).sqrt();
            len += w * m;
            worst = worst.max((m - 1.0).abs());
        }
        ((len - self.length).abs() / self.length, worst)
    }

    /// Finite values and the tolerances at `time`, after `step` steps; folds the new
    /// diagnostics into `worst` and returns them.
    pub fn health(
        &mut self,
        ops: &Derivatives,
        x: &[[f64; 3]],
        contact: Option<&ContactModel>,
        (time, step): (f64, u64),
        worst: &mut Diagnostics,
    ) -> Result<Diagnostics, FiberError> {
        if let Some(i) = x.iter().position(|p| !p.iter().all(|v| v.is_finite())) {
            return Err(FiberError::Unstable {
                time,
                cause: format!("non-finite position at grid point {i}"),
                diagnostics: worst.clone(),
            });
        }
        let mut xs = std::mem::take(&mut self.xs);
        ops.d[0].apply3(x, &mut xs);
        let diag = self.diagnostics_of(&xs, contact, step);
        self.xs = xs;
        let w = worst;
        w.length_error = w.length_error.max(diag.length_error);
        w.max_stretch_error = w.max_stretch_error.max(diag.max_stretch_error);
        w.min_distance = if w.steps == 0 && w.min_distance == 0.0 {
            diag.min_distance
        } else {
            w.min_distance.min(diag.min_distance)
        };
        w.active_contacts = w.active_contacts.max(diag.active_contacts);
        w.steps = diag.steps;
        if diag.length_error > self.max_length_error || !diag.length_error.is_finite() {
            // A given curve that breaks the free-end conditions or has kinks fails at once.
            let hint = if self.initial_is_curve && step <= 10 {
                "; the initial curve must be smooth and straight at both ends (free ends need X_ss = X_sss = 0)"
            } else {
                ""
            };
            return Err(FiberError::Unstable {
                time,
                cause: format!(
                    "relative length error {:.3e} exceeds max_length_error {:.1e}{hint}",
                    diag.length_error, self.max_length_error
                ),
                diagnostics: diag,
            });
        }
        if diag.max_stretch_error > self.max_stretch_error {
            return Err(FiberError::Unstable {
                time,
                cause: format!(
                    "local stretch error {:.3e} exceeds max_stretch_error {:.1e}",
                    diag.max_stretch_error, self.max_stretch_error
                ),
                diagnostics: diag,
            });
        }
        Ok(diag)
    }

    /// Strand passage between `before` and `after` among the pairs in range of `contact`.
    pub fn crossing(
        contact: &ContactModel,
        before: &[[f64; 3]],
        after: &[[f64; 3]],
        time: f64,
        diagnostics: Diagnostics,
    ) -> Result<(), FiberError> {
        let pairs = contact.pairs.iter().map(|p| (p.i, p.j));
        match find_crossing(before, after, pairs) {
            Some((i, j)) => Err(FiberError::SelfCrossing {
                time,
                i,
                j,
                diagnostics,
            }),
            None => Ok(()),
        }
    }
}
