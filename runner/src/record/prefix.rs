//! A trajectory read at a shorter length (issue 24). A record of format 2 holds every sample
//! from t = 0 up to how far it was simulated; a manifest asking for `duration` and `transient`
//! sees the samples in [transient, duration] — exactly what a record of that length holds
//! there, since extending a trajectory appends to it bit for bit. What is not a prefix is said
//! here: the final conformation and the worst diagnostics stay those of the whole trajectory.

use super::{Outcome, RealizationRecord};
use crate::settings::RunSettings;
use engine::stats::{KnotSeries, SampleKnot};

/// Times within a millionth of a sample interval are the same time (as in the execution).
fn tolerance(samples_per_time: f64) -> f64 {
    1e-6 / samples_per_time
}

impl RealizationRecord {
    /// 1 when the key holds the duration (`settings.run.duration`, before issue 24), 2 when
    /// the record says how far its trajectory was simulated (`duration`).
    pub fn format(&self) -> u32 {
        if self.settings.run.duration.is_some() {
            1
        } else {
            2
        }
    }

    /// The format's rule, checked when a record is read: a length in exactly one place.
    pub fn check_format(&self) -> Result<(), String> {
        match (self.settings.run.duration, self.duration) {
            (Some(_), None) | (None, Some(_)) => Ok(()),
            (Some(_), Some(_)) => Err(
                "both `duration` and `settings.run.duration` are set: neither record format 1 \
                 nor 2"
                    .into(),
            ),
            (None, None) => {
                Err("no `duration`: a record of format 2 says how far it was simulated".into())
            }
        }
    }

    /// Turnover times this trajectory was simulated to (asked for: a failed one ended early).
    pub fn simulated_duration(&self) -> f64 {
        self.duration.or(self.settings.run.duration).unwrap_or(0.0)
    }

    /// Turnover times it was integrated: to its failure, or as far as it was simulated.
    pub fn reached_duration(&self) -> f64 {
        match self.outcome {
            Outcome::Failed { time: Some(t), .. } => t.min(self.simulated_duration()),
            _ => self.simulated_duration(),
        }
    }

    /// Whether it holds a run of `duration`. A failed trajectory holds every length: it
    /// ended, and computing it again gives the same end.
    pub fn covers(&self, duration: f64) -> bool {
        !self.outcome.is_complete()
            || self.simulated_duration() >= duration - tolerance(self.settings.run.samples_per_time)
    }

    /// The record as a run of `run` sees it, `None` when too short (it must be extended).
    /// Format 1 records are returned as they are: their key fixes their length and transient.
    pub fn prefix(self, run: &RunSettings) -> Option<Self> {
        if !self.covers(run.duration) {
            return None;
        }
        if self.format() == 1 {
            return Some(self);
        }
        let end = run.duration + tolerance(run.samples_per_time);
        let mut r = self;
        // The prefix's share of the computing, pro rata, so that a cost per turnover time read
        // from it is the trajectory's.
        let reached = r.reached_duration();
        if reached > run.duration {
            let share = run.duration / reached;
            r.wall_seconds *= share;
            if let Some(cpu) = r.computed.as_mut().and_then(|c| c.cpu_seconds.as_mut()) {
                *cpu *= share;
            }
        }
        r.series = r.series.between(run.transient, end);
        // The last conformation is the trajectory's end (kept); the others are the first of
        // their knot type, kept where the prefix holds them.
        let last = r.snapshots.pop_if(|s| s.time > end);
        r.snapshots.retain(|s| s.time <= end);
        r.snapshots.extend(last);
        if r.transition.iter().any(|f| f.time > end) {
            r.transition.clear();
        }
        r.knot_limits.retain(|l| l.time <= end);
        r.outcome = r.outcome.before(end);
        r.duration = Some(run.duration);
        Some(r)
    }
}

impl Outcome {
    /// The outcome of the trajectory's part up to `end`.
    fn before(self, end: f64) -> Self {
        let failed_later = matches!(&self, Outcome::Failed { time: Some(t), .. } if *t > end);
        if !failed_later {
            return self;
        }
        let recoveries: Vec<_> = self
            .recoveries()
            .iter()
            .filter(|r| r.failed_at <= end)
            .cloned()
            .collect();
        if recoveries.is_empty() {
            Outcome::Completed
        } else {
            Outcome::Recovered { recoveries }
        }
    }
}

/// The samples with `from` ≤ t ≤ `to`, rebuilt as the run that analysed only them built its
/// series (so `kinds` lists only the results they hold, in order of first appearance).
trait Between {
    fn between(&self, from: f64, to: f64) -> Self;
}

impl Between for KnotSeries {
    fn between(&self, from: f64, to: f64) -> Self {
        let from = from - 1e-9 * from.max(1.0);
        let mut out = KnotSeries::new();
        for i in 0..self.len() {
            let t = self.time[i];
            if t < from || t > to {
                continue;
            }
            let portion = (self.start[i] >= 0 && self.end[i] >= 0)
                .then(|| (self.start[i] as usize, self.end[i] as usize, self.size[i]));
            match &self.kinds[self.knot[i] as usize] {
                SampleKnot::Knot(k) => out.push(t, k, portion),
                SampleKnot::AnalysisFailed => out.push_failed(t),
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::test_record;

    fn run(duration: f64) -> RunSettings {
        RunSettings {
            duration,
            transient: 0.0,
            transient_law: None,
            samples_per_time: 4.0,
            realizations: 1,
            checkpoint_every: 1.0,
            target: None,
        }
    }

    #[test]
    fn a_prefix_carries_its_share_of_the_computing() {
        let mut long = test_record(0, 8.0);
        long.duration = Some(4.0);
        long.computed = Some(crate::provenance::Computed::by_this_build(
            "2026-01-01T00:00:00Z".into(),
            Some(6.0),
        ));
        let half = long.clone().prefix(&run(2.0)).unwrap();
        assert_eq!((half.simulated_duration(), half.wall_seconds), (2.0, 4.0));
        assert_eq!(half.computed.unwrap().cpu_seconds, Some(3.0));
        // The whole length: unchanged.
        assert_eq!(long.clone().prefix(&run(4.0)).unwrap().wall_seconds, 8.0);
        // Failed at t = 1: all of its computing went into the first turnover time, which
        // every prefix from t = 1 on holds.
        long.outcome = Outcome::Failed {
            error: "test".into(),
            time: Some(1.0),
            recoveries: vec![],
        };
        assert_eq!(long.reached_duration(), 1.0);
        assert_eq!(long.prefix(&run(2.0)).unwrap().wall_seconds, 8.0);
    }
}
