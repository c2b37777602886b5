//! Numerical health per point: how the realizations ended, how often the integrator had to
//! recover and why, and the worst errors that the accepted trajectories reached. A P is only as
//! good as these numbers: the paper keeps the length error below 1e-3, and a strand passage
//! changes the topology that P counts.

use super::analysis::PointStats;
use crate::record::{Outcome, RealizationRecord};
use serde::Serialize;
use std::collections::BTreeMap;

#[derive(Clone, Debug, Serialize)]
pub struct HealthRow {
    pub point: String,
    pub completed: usize,
    pub recovered: usize,
    pub failed: usize,
    /// Simulated turnover times, over all realizations of the point.
    pub simulated: f64,
    pub recoveries: usize,
    /// Recoveries per 1000 turnover times simulated.
    pub recovery_rate: Option<f64>,
    /// Recoveries by cause, `cause: count`, most frequent first (— when none).
    pub causes: String,
    /// Worst over the accepted trajectories (a rolled-back attempt does not count).
    pub length_error: Option<f64>,
    pub stretch_error: Option<f64>,
    /// Smallest distance between arc-distant grid points; none when no pair came within range.
    pub min_distance: Option<f64>,
    /// The same in units of the contact radius r0 (contact acts below 2).
    pub min_distance_r0: Option<f64>,
    pub max_active_pairs: usize,
    /// Realization wall time (one core) per simulated turnover time.
    pub seconds_per_turnover: Option<f64>,
}

/// What made a step fail, in a few words (the error text carries the numbers).
pub fn cause_class(cause: &str) -> &'static str {
    if cause.contains("length error") {
        "length error"
    } else if cause.contains("stretch error") {
        "stretch error"
    } else if cause.contains("self-crossing") {
        "strand passage"
    } else if cause.contains("non-finite") {
        "non-finite state"
    } else if cause.contains("singular") {
        "singular solve"
    } else {
        "other"
    }
}

/// Stored diagnostics use f64::MAX for "none" (JSON has no infinity).
fn stored(v: f64) -> Option<f64> {
    (v.is_finite() && v < f64::MAX).then_some(v)
}

/// `duration`: of every realization, `transient_of`: a point's, in turnover times.
pub fn rows(
    points: &[PointStats],
    duration: f64,
    transient_of: impl Fn(&PointStats) -> f64,
    samples_per_time: f64,
) -> Vec<HealthRow> {
    points
        .iter()
        .map(|p| {
            row(
                p.label.clone(),
                &p.records,
                p.scene.as_ref().map(|s| s.physics.radius),
                (duration, transient_of(p), samples_per_time),
            )
        })
        .collect()
}

/// The health of one point's realizations; `radius`: the contact radius r0, `run`: every
/// realization's duration and transient (turnover times) and samples per turnover time.
pub fn row(
    point: String,
    records: &[&RealizationRecord],
    radius: Option<f64>,
    (duration, transient, samples_per_time): (f64, f64, f64),
) -> HealthRow {
    let mut row = HealthRow {
        point,
        completed: 0,
        recovered: 0,
        failed: 0,
        simulated: 0.0,
        recoveries: 0,
        recovery_rate: None,
        causes: String::new(),
        length_error: None,
        stretch_error: None,
        min_distance: None,
        min_distance_r0: None,
        max_active_pairs: 0,
        seconds_per_turnover: None,
    };
    let mut causes: BTreeMap<&str, usize> = BTreeMap::new();
    let mut wall = 0.0;
    let worst = |acc: Option<f64>, v: Option<f64>, pick: fn(f64, f64) -> f64| match (acc, v) {
        (Some(a), Some(b)) => Some(pick(a, b)),
        (a, b) => a.or(b),
    };
    for r in records {
        match r.outcome {
            Outcome::Completed => row.completed += 1,
            Outcome::Recovered { .. } => row.recovered += 1,
            Outcome::Failed { .. } => row.failed += 1,
        }
        for rec in r.outcome.recoveries() {
            row.recoveries += 1;
            *causes.entry(cause_class(&rec.cause)).or_default() += 1;
        }
        row.simulated += match r.outcome {
            Outcome::Failed { time: Some(t), .. } => t,
            // The series holds the samples after the transient, one per interval.
            Outcome::Failed { time: None, .. } => {
                transient + r.series.len().saturating_sub(1) as f64 / samples_per_time
            }
            Outcome::Completed | Outcome::Recovered { .. } => duration,
        };
        wall += r.wall_seconds;
        let d = &r.diagnostics;
        row.length_error = worst(row.length_error, stored(d.length_error), f64::max);
        row.stretch_error = worst(row.stretch_error, stored(d.max_stretch_error), f64::max);
        row.min_distance = worst(row.min_distance, stored(d.min_distance), f64::min);
        row.max_active_pairs = row.max_active_pairs.max(d.active_contacts);
    }
    if let (Some(d), Some(r0)) = (row.min_distance, radius) {
        row.min_distance_r0 = Some(d / r0);
    }
    if row.simulated > 0.0 {
        row.recovery_rate = Some(1e3 * row.recoveries as f64 / row.simulated);
        row.seconds_per_turnover = Some(wall / row.simulated);
    }
    let mut by_count: Vec<(&str, usize)> = causes.into_iter().collect();
    by_count.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
    row.causes = by_count
        .iter()
        .map(|(c, n)| format!("{c}: {n}"))
        .collect::<Vec<_>>()
        .join(", ");
    if row.causes.is_empty() {
        row.causes = "—".into();
    }
    row
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn causes_are_classified_from_the_engine_messages() {
        assert_eq!(
            cause_class("numerical instability at t = 3: relative length error 1.2e-3 exceeds max_length_error 1.0e-3"),
            "length error"
        );
        assert_eq!(
            cause_class("numerical instability at t = 3: local stretch error 6e-2 exceeds max_stretch_error 5.0e-2"),
            "stretch error"
        );
        assert_eq!(
            cause_class(
                "self-crossing with contact on between samples at t = 89.4 (segments 240 and 402)"
            ),
            "strand passage"
        );
        assert_eq!(
            cause_class("numerical instability at t = 1: non-finite position at grid point 4"),
            "non-finite state"
        );
        assert_eq!(stored(f64::MAX), None);
        assert_eq!(stored(0.5), Some(0.5));
    }
}
