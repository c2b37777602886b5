//! The paper's statements that are not fitted parameters (Favier Secs. III–V, App. A), each
//! a stated test against this run's data with three outcomes: **consistent** (or
//! **supported**), **inconsistent**, or **not constrained at this scale**. *Consistent* is
//! given only where the same data could have said *inconsistent* (issue 21). Only the
//! statements that the sweep bears on are listed.
//!
//! P is compared through its 95 % interval ([`engine::stats::Bracketed`]: start-corrected,
//! covering on synthetic processes); knot types through knotting episodes per realization
//! ([`engine::stats::CountDifference`]); an absence of knots through the interval's bound on
//! the effective number of independent samples.

use crate::format::sig;
use crate::ftle::FtleResult;
use crate::report::analysis::{curve_label, curves_along, PointStats};
use crate::report::favier::classification::alexander_only;
use crate::report::favier::paper_values::paper_values;
use engine::stats::hypothesis::{self, Bracketed};
use engine::stats::{
    common_mean, mode_over_groups, spearman, CountDifference, FitModel, KnotSeries, SampleKnot,
    TREFOIL_ROPELENGTH,
};
use serde::Serialize;
use std::collections::BTreeMap;

mod flows;
mod gamma;
mod knot_types;
mod radius;
mod sizes;

use flows::{groups_except, l7_most_knot_prone, probability_grows_with_ftle};
use gamma::{first_knots_in_gamma, no_knots_below_1_5, plateau_at_small_gamma};
use knot_types::{
    appearances_by_realization, eight_twenty_leads, six_one_over_six_two, trefoil_most_probable,
};
use radius::radius_trend;
use sizes::{size_peak_near_half, tight_knot_bound};

pub const CONSISTENT: &str = "consistent";
pub const SUPPORTED: &str = "supported";
pub const INCONSISTENT: &str = "inconsistent";
pub const UNCONSTRAINED: &str = "not constrained at this scale";

/// One statement of the paper against ours.
#[derive(Clone, Debug, Serialize)]
pub struct ClaimRow {
    /// The statement, as the paper makes it.
    pub claim: String,
    pub source: String,
    /// What this run's data say, with numbers.
    pub ours: String,
    pub verdict: String,
}

fn row(claim: &str, source: &str, ours: String, verdict: &str) -> ClaimRow {
    ClaimRow {
        claim: claim.into(),
        source: source.into(),
        ours,
        verdict: verdict.into(),
    }
}

fn est(p: &PointStats) -> Bracketed {
    Bracketed::of(&p.estimate)
}

/// "P = p [low, high]", or the 95 % bound of a point without knots.
fn p_text(p: &PointStats) -> String {
    let e = est(p);
    if p.estimate.knotted == 0 {
        format!("P < {} at 95 %", sig(e.high))
    } else {
        format!("P = {} [{}, {}]", sig(e.p), sig(e.low), sig(e.high))
    }
}

/// `a` exceeds `b` at 95 %.
fn significantly_above(a: &PointStats, b: &PointStats) -> bool {
    hypothesis::significantly_above(est(a), est(b))
}

/// Independent samples of a point, one per turnover time (the flow's decorrelation time, as the
/// bounds take it): what a law's P must be multiplied by to give an expected count of knots.
fn independent_samples(p: &PointStats) -> f64 {
    p.series()
        .iter()
        .filter(|s| s.len() >= 2)
        .map(|s| s.time[s.len() - 1] - s.time[0])
        .sum()
}

/// Whether a point may support a statement: when half or more of its realizations failed, its
/// samples stop early, in the tangled states that caused the failures, and its P is biased.
pub fn supports_claims(p: &PointStats) -> bool {
    2 * p.failed < p.records.len()
}

/// Every statement the sweep bears on, from the points that [`supports_claims`] admits; `ftle`
/// holds the flows' cached FTLE (for the FTLE ranking), empty when the report has none.
pub fn claims(
    all_points: &[PointStats],
    sweep_keys: &[String],
    ftle: &[FtleResult],
) -> Vec<ClaimRow> {
    let admitted: Vec<PointStats> = all_points
        .iter()
        .filter(|p| supports_claims(p))
        .cloned()
        .collect();
    let points = &admitted[..];
    let swept = |k: &str| sweep_keys.iter().any(|s| s == k);
    let mut rows = Vec::new();
    if swept("rigidity") {
        rows.extend(first_knots_in_gamma(points, sweep_keys));
        rows.extend(plateau_at_small_gamma(points, sweep_keys));
    }
    if swept("length") {
        rows.extend(no_knots_below_1_5(points, sweep_keys));
    }
    if points.iter().any(|p| p.estimate.knotted > 0) {
        rows.push(trefoil_most_probable(points));
        rows.push(tight_knot_bound(points));
        rows.extend(size_peak_near_half(points));
        let appearances = appearances_by_realization(points);
        rows.extend(six_one_over_six_two(&appearances));
        rows.extend(eight_twenty_leads(&appearances));
    }
    if swept("flow") {
        rows.extend(l7_most_knot_prone(points, sweep_keys));
        rows.extend(probability_grows_with_ftle(points, sweep_keys, ftle));
    }
    if swept("radius") {
        rows.extend(radius_trend(points, sweep_keys));
    }
    rows
}

#[cfg(test)]
mod tests;
