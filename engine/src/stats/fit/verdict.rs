//! The verdict of a comparison: consistent, inconsistent, or not constrained by the data.

/// How a fitted parameter compares with a published value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Verdict {
    /// The published value lies inside our 95 % interval.
    Consistent,
    /// It lies outside an interval that does constrain the parameter.
    Inconsistent,
    /// The data do not constrain the parameter: it ended at a bound, or its 95 % interval is
    /// wider than its value.
    Unconstrained,
}

impl Verdict {
    /// The verdict on `published` for a parameter fitted to `value` with 95 % interval `interval_95`; `at_bound` when a bound, not the data, limits it (see [`Fit::verdict`]).
    ///
    /// [`Fit::verdict`]: super::Fit::verdict
    pub fn of(value: f64, interval_95: (f64, f64), at_bound: bool, published: f64) -> Self {
        let (lo, hi) = interval_95;
        if at_bound || !(lo.is_finite() && hi.is_finite()) || hi - lo > value.abs() {
            Verdict::Unconstrained
        } else if lo <= published && published <= hi {
            Verdict::Consistent
        } else {
            Verdict::Inconsistent
        }
    }
    /// `consistent`, `inconsistent` or `unconstrained`.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Consistent => "consistent",
            Verdict::Inconsistent => "inconsistent",
            Verdict::Unconstrained => "unconstrained",
        }
    }
}
