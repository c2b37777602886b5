//! Wall time per stage of a step. The step reads the clock once between stages ([`lap`]);
//! the stages themselves never touch it.

use std::time::Instant;

/// Wall time spent per term of a step (seconds, accumulated). Reading the clock costs about
/// 20 ns, ten times a step: below 1e-3 of a step at N = 256, and it never touches the numbers.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StageTimers {
    /// Finite-difference derivatives X_s … X_ssss and V_s.
    pub derivatives: f64,
    /// Flow velocity and gradient at the grid points.
    pub flow: f64,
    /// Contact neighbour search: the Verlet displacement check and cell-list rebuilds.
    pub contact_search: f64,
    /// Contact pair forces, their spreading and derivative, and the implicit-contact
    /// linearisation on the right-hand side.
    pub contact_forces: f64,
    /// The implicit-contact Woodbury correction (GMRES on the pairs' capacitance system).
    pub contact_implicit: f64,
    /// Tension boundary-value problem: assembly, factorisation, solve.
    pub tension: f64,
    /// Explicit terms, BDF sums, and the bending operator's assembly, factorisation and solve.
    pub bending: f64,
    /// Finite values and the length and stretch errors.
    pub checks: f64,
    /// Strand-passage test between the old and the new state (contact on only).
    pub crossings: f64,
    /// Knot analysis of the samples, for callers that analyse them (`runner bench --knots`).
    pub knots: f64,
}

impl StageTimers {
    /// Sum of all terms.
    pub fn total(&self) -> f64 {
        self.terms().iter().map(|(_, v)| v).sum()
    }

    /// (name, seconds) of every term, in the order of a step.
    pub fn terms(&self) -> [(&'static str, f64); 10] {
        [
            ("flow", self.flow),
            ("derivatives", self.derivatives),
            ("contact search", self.contact_search),
            ("contact forces", self.contact_forces),
            ("implicit contact (Woodbury)", self.contact_implicit),
            ("tension solve", self.tension),
            ("bending + implicit solve", self.bending),
            ("checks (length, finite)", self.checks),
            ("crossing checks", self.crossings),
            ("knot analysis", self.knots),
        ]
    }
}

/// Adds the time since `since` to `slot` and returns now: the start of the next stage.
#[inline]
pub(super) fn lap(slot: &mut f64, since: Instant) -> Instant {
    let now = Instant::now();
    *slot += (now - since).as_secs_f64();
    now
}
