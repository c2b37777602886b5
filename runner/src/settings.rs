//! The typed settings of a manifest and of one realization: what the manifest layer produces,
//! what the cache key hashes, and what a record carries. A neutral layer: the manifest, the
//! plan, the cache and the reports all depend on it, and it depends on none of them.

use engine::fiber::SceneSpec;
use engine::knot::KnotOptions;
use engine::stats::fit::FitModel;
use serde::{Deserialize, Serialize};

/// The manifest's `run:` block, validated.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSettings {
    /// Simulated time per realization (turnover times).
    pub duration: f64,
    /// Samples with time < transient are not analysed. With a [`SweptLaw`], the least
    /// transient of any point (and what compact results keep).
    pub transient: f64,
    /// A later start of the analysis at some sweep points (`run.transient_law`); none: every
    /// point reads from `transient`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transient_law: Option<SweptLaw>,
    /// Conformations sampled (and analysed) per turnover time.
    pub samples_per_time: f64,
    /// Realizations per sweep point.
    pub realizations: usize,
    /// Checkpoint interval (turnover times). Not part of the key: it does not change results.
    pub checkpoint_every: f64,
    /// A precision to reach instead of a fixed count ([`crate::target`]); `duration` and
    /// `realizations` are then the first round's. Not part of the key: a targeted run's
    /// realizations are those of a fixed run with the same index.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<Target>,
}

/// Realizations a target adds before it extends any ([`crate::target::decide`]): the
/// interval's jackknife between realizations has R − 1 degrees of freedom (Student's t at 95 %
/// is 12.7 for two realizations, 2.4 for eight), and no length narrows it while R is small.
/// Here, below the manifest layer, because the manifest bounds a target's reach with it.
pub const MIN_REALIZATIONS_TO_EXTEND: usize = 8;

/// `run.target`: add or extend realizations until the 95 % interval of P is this narrow, or
/// the point has spent its budget.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Target {
    /// Half-width of the 95 % interval over the estimate it brackets, in (0, 1).
    pub relative_error: f64,
    /// Turnover times the point's realizations may add up to, transients included; with a
    /// `budget_law`, the least budget of any point.
    pub max_turnover_times: f64,
    /// Whether a round may lengthen the realizations (default); `false`: rounds only add
    /// realizations, each `run.duration` long, so that every round's work is new
    /// realizations whether or not the cache holds the end states ([`crate::target::decide`]).
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub extend: bool,
    /// A larger budget at some sweep points (`run.target.budget_law`): where a fit's
    /// parameter is decided, not where each point's own precision is cheapest to reach.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub budget_law: Option<SweptLaw>,
}

impl Target {
    /// The budget of the sweep point at `coords`: `max_turnover_times`, or the law there if
    /// larger.
    pub fn budget_at(&self, coords: &serde_json::Map<String, serde_json::Value>) -> f64 {
        law_at(self.max_turnover_times, self.budget_law.as_ref(), coords)
    }

    /// The target of the sweep point at `coords`: its own budget, no law.
    pub fn at(&self, coords: &serde_json::Map<String, serde_json::Value>) -> Target {
        Target {
            max_turnover_times: self.budget_at(coords),
            budget_law: None,
            ..self.clone()
        }
    }
}

fn yes() -> bool {
    true
}

fn is_true(b: &bool) -> bool {
    *b
}

/// A setting of each sweep point as a function of one swept parameter, linear between the
/// given `(value, setting)` anchors and constant beyond them, never below the setting it
/// raises. `run.transient_law`: a fiber starts straight, and how long it takes to reach the
/// stationary state grows with its length (docs, "λ = 12 relaxes more slowly"): one transient
/// for every point either biases the long fibers' P low or throws away the short ones'
/// samples. `run.target.budget_law`: more turnover times where a fit's parameter is decided.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweptLaw {
    /// The swept parameter it is a function of (e.g. `length`).
    pub by: String,
    /// `(value, setting)` anchors in increasing value.
    pub points: Vec<(f64, f64)>,
}

impl SweptLaw {
    /// The law at `x`: interpolated between the anchors, the end value beyond them.
    pub fn at(&self, x: f64) -> f64 {
        let (first, last) = (self.points[0], self.points[self.points.len() - 1]);
        if x <= first.0 {
            return first.1;
        }
        if x >= last.0 {
            return last.1;
        }
        let i = self.points.partition_point(|p| p.0 <= x);
        let ((x0, y0), (x1, y1)) = (self.points[i - 1], self.points[i]);
        y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    }
}

/// The setting of the sweep point at `coords` under `law`, never below `least`.
pub fn law_at(
    least: f64,
    law: Option<&SweptLaw>,
    coords: &serde_json::Map<String, serde_json::Value>,
) -> f64 {
    let at = law.and_then(|law| Some(law.at(coords.get(&law.by)?.as_f64()?)));
    at.map_or(least, |t| t.max(least))
}

impl RunSettings {
    /// The transient of the sweep point at `coords`: `transient`, or the law there if later.
    pub fn transient_at(&self, coords: &serde_json::Map<String, serde_json::Value>) -> f64 {
        law_at(self.transient, self.transient_law.as_ref(), coords)
    }

    /// The part of the run block that a trajectory depends on (and so is hashed), under
    /// `scheme`: since issue 24 only the sampling, so that a longer run extends a shorter one.
    pub fn identity(&self, scheme: KeyScheme) -> RunIdentity {
        let legacy = scheme == KeyScheme::DurationKeyed;
        RunIdentity {
            duration: legacy.then_some(self.duration),
            transient: legacy.then_some(self.transient),
            samples_per_time: self.samples_per_time,
        }
    }
}

/// Which run settings a realization's key holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyScheme {
    /// Record format 1 (before issue 24): the key holds `duration` and `transient`, so each
    /// length was its own trajectory. Read only: committed results and old caches render.
    DurationKeyed,
    /// Record format 2: one trajectory per realization whatever its length; the record says
    /// how far it was simulated, and every sample from t = 0 is analysed.
    Trajectory,
}

/// The manifest's `analysis:` block, validated.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AnalysisSettings {
    pub knot: KnotOptions,
    /// How many first-of-their-type knotted conformations to keep per realization (the final
    /// conformation is kept in addition).
    pub snapshots: usize,
    /// Knot-analyse the samples (default true). Off, for scenes that need only the dynamics,
    /// no sample is analysed and the records hold no knot series. Left out of the hashed text
    /// when true, so that the keys of every analysed run stay what they were.
    #[serde(default = "analysed", skip_serializing_if = "is_analysed")]
    pub knots: bool,
    /// Turnover times between the three conformations kept of a tight-knot transition (Favier
    /// Fig. 6b): every so often a frame is taken, and the record keeps the three successive
    /// frames that end at the smallest located knot seen at a frame. Absent (the default):
    /// none kept, and left out of the hashed text so that other keys stay what they were.
    /// Costs three conformations of memory and of record size.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transition_interval: Option<f64>,
}

fn analysed() -> bool {
    true
}

fn is_analysed(knots: &bool) -> bool {
    *knots
}

impl Default for AnalysisSettings {
    /// The engine's knot options and 6 snapshots (the manifest's defaults).
    fn default() -> Self {
        Self {
            knot: KnotOptions::default(),
            snapshots: 6,
            knots: true,
            transition_interval: None,
        }
    }
}

/// The manifest's `report:` block. Parsed with the manifest so that a typo is refused before
/// any computing; read by the report layer.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSettings {
    /// Template file name in `templates/` (default `default.md.tera`).
    pub template: Option<String>,
    /// Fits to compute, e.g. `[gamma_exponential, length_power_law]`. Empty: every law whose
    /// abscissa (rigidity, length) is swept.
    #[serde(default)]
    pub fits: Vec<String>,
    /// The stretch of a law's abscissa it is fitted on, e.g. `{rigidity: [1.0e-3, 1.0e-2]}`
    /// (ends included): the points outside it are drawn but not fitted. A law without an entry
    /// is fitted to all its points.
    #[serde(default)]
    pub fit_range: std::collections::BTreeMap<String, [f64; 2]>,
    /// Figures drawn only when asked for, e.g. `[tight_transition, composite_knots]` or
    /// `[knot_examples]`.
    #[serde(default)]
    pub panels: Vec<Panel>,
}

/// The sweep key that a law is a function of.
pub fn abscissa(model: FitModel) -> &'static str {
    match model {
        FitModel::GammaExponential => "rigidity",
        FitModel::LengthPowerLaw => "length",
    }
}

/// A figure of one of the paper's experiments that other reports leave out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Panel {
    /// Favier Fig. 6b: three successive conformations of a tight-knot transition (needs
    /// `analysis.transition_interval`).
    TightTransition,
    /// Favier Fig. 7: how many composite knots appeared, and an example conformation.
    CompositeKnots,
    /// Favier Fig. 3a: one conformation of each prime knot type seen at the λ nearest 6.
    KnotExamples,
}

/// The hashed part of [`RunSettings`]. `duration` and `transient` are set only under
/// [`KeyScheme::DurationKeyed`] (and then hashed as before); absent, they are not written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunIdentity {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transient: Option<f64>,
    pub samples_per_time: f64,
}

impl RunIdentity {
    pub fn scheme(&self) -> KeyScheme {
        if self.duration.is_some() {
            KeyScheme::DurationKeyed
        } else {
            KeyScheme::Trajectory
        }
    }
}

/// Everything that identifies one realization: its canonical JSON is what the cache key
/// hashes (see [`crate::key`], which also holds [`TaskSettings::key`]), and a record stores it
/// as `settings`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSettings {
    pub analysis: AnalysisSettings,
    /// [`engine::NUMERICS_VERSION`] at the time of computing.
    pub engine: String,
    pub realization: usize,
    pub run: RunIdentity,
    pub scene: SceneSpec,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> SweptLaw {
        SweptLaw {
            by: "length".into(),
            points: vec![(10.0, 300.0), (12.0, 500.0), (16.0, 600.0)],
        }
    }

    #[test]
    fn a_transient_law_interpolates_and_holds_its_ends() {
        let law = law();
        for (x, t) in [
            (1.0, 300.0),
            (10.0, 300.0),
            (11.0, 400.0),
            (12.0, 500.0),
            (14.0, 550.0),
            (16.0, 600.0),
            (40.0, 600.0),
        ] {
            assert!(
                (law.at(x) - t).abs() < 1e-9,
                "at {x}: {} against {t}",
                law.at(x)
            );
        }
    }

    #[test]
    fn a_points_budget_is_the_larger_of_the_targets_and_its_law() {
        let target = Target {
            relative_error: 0.15,
            max_turnover_times: 40_000.0,
            extend: false,
            budget_law: Some(SweptLaw {
                by: "length".into(),
                points: vec![(2.0, 0.0), (2.5, 160_000.0), (3.0, 0.0)],
            }),
        };
        let at = |length: f64| {
            let mut m = serde_json::Map::new();
            m.insert("length".into(), length.into());
            m
        };
        // Raised at 2.5 only; halfway up the law's slope, and the floor where the law is lower.
        for (length, budget) in [
            (1.0, 40_000.0),
            (2.5, 160_000.0),
            (2.75, 80_000.0),
            (4.0, 40_000.0),
        ] {
            assert_eq!(target.budget_at(&at(length)), budget, "at λ = {length}");
        }
        let point = target.at(&at(2.5));
        assert_eq!(
            (point.max_turnover_times, point.budget_law),
            (160_000.0, None)
        );
        assert_eq!((point.relative_error, point.extend), (0.15, false));
    }

    #[test]
    fn a_point_reads_from_the_later_of_the_floor_and_the_law() {
        let coords = |v: serde_json::Value| {
            let mut m = serde_json::Map::new();
            m.insert("length".into(), v);
            m
        };
        let law = law();
        assert_eq!(law_at(350.0, Some(&law), &coords(10.0.into())), 350.0);
        assert_eq!(law_at(350.0, Some(&law), &coords(12.0.into())), 500.0);
        // Not a number there, or no law: the floor.
        assert_eq!(law_at(350.0, Some(&law), &coords("L7".into())), 350.0);
        assert_eq!(law_at(350.0, None, &coords(12.0.into())), 350.0);
    }
}
