//! Typed report data: every number of the report's tables as a number (`null` where the data
//! give none). This is exactly what `summary.json` holds and what the template formats, so a
//! numpy or pandas user reads the same values as the Markdown shows.

//!
//! One module per job: this one is the schema (the serialised types); [`build`] computes them
//! from the report's input and statistics; `text` holds the sentences and symbols.

mod build;
mod text;

pub use build::{build, composites, crossing_numbers, pooled_types};
pub use text::{law_text, refusal_sentence, symbol};

use serde::Serialize;

/// One figure as the template lists it.
#[derive(Clone, Debug, Serialize)]
pub struct Figure {
    pub key: String,
    pub title: String,
    /// The SVG, relative to the Markdown file (empty when not drawn: no file is written).
    pub file: String,
    pub caption: String,
    /// Set when the figure could not be drawn from these data: why.
    pub note: String,
    /// The figure's data as CSV, relative to the Markdown file (empty when not drawn).
    pub data: String,
}

/// The whole report.
#[derive(Clone, Debug, Serialize)]
pub struct ReportData {
    pub name: String,
    pub title: String,
    pub description: String,
    pub profile: String,
    pub manifest_text: String,
    pub engine_version: String,
    /// This runner's numerics version, only where it differs from `engine_version` (absent,
    /// not null, otherwise: the same-version report is what it was before the field existed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub runner_engine_version: Option<String>,
    pub sweep_keys: Vec<String>,
    /// Turnover times per realization, transient included.
    pub duration: f64,
    /// The least transient of any point, and the points read from later (see
    /// `text::later_transients`).
    pub transient: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub later_transients: Option<String>,
    pub samples_per_time: f64,
    pub planned: usize,
    pub found: usize,
    pub missing: usize,
    pub failed: usize,
    /// Realizations whose samples were not knot-analysed (`analysis: {knots: false}`).
    pub knots_off: usize,
    pub total_samples: usize,
    /// Turnover times covered by the analysed samples (after the transient), over all
    /// realizations: `total_samples / samples_per_time`.
    pub analysed_time: f64,
    /// Turnover times simulated over all realizations, transients included, up to the failure
    /// of a failed realization (the sum of the health table's column).
    pub simulated_time: f64,
    /// Sum of the realizations' wall times: the CPU time of the sweep (one core each).
    pub cpu_hours: f64,
    /// Longest single realization (hours): elapsed time cannot be shorter than this.
    pub longest_realization_hours: f64,
    pub provenance: Provenance,
    pub cache_keys: Vec<String>,
    pub failures: Vec<String>,
    pub probability_rows: Vec<ProbabilityRow>,
    /// A `run.target` plan's points: where each target stands (absent without a target, so
    /// that the reports of fixed plans are what they were).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub targets: Vec<TargetRow>,
    /// The points' configurations in other committed compact results (absent where there are
    /// none): where else the same statistics are held, and their P.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub elsewhere: Vec<ElsewhereRow>,
    /// Each point's first third of the analysed samples against the rest (absent where no
    /// point has enough to compare).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub stationarity_rows: Vec<StationarityRow>,
    /// Outcomes, recoveries and worst errors per point.
    pub health_rows: Vec<crate::report::health::HealthRow>,
    pub fit_rows: Vec<FitRow>,
    /// The stretches of an abscissa that its law is fitted on (`report.fit_range`), e.g.
    /// "rigidity from 0.001 to 0.01"; absent where every law takes all its points.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub fit_ranges: Vec<String>,
    /// The joint test of the paper's parameter set on each fitted curve that has one.
    pub joint_rows: Vec<JointRow>,
    /// Where the paper prints the values compared.
    pub paper_sources: Vec<String>,
    /// The paper's other statements (onsets, absences, rankings, bounds) against ours.
    pub claims: Vec<crate::report::favier::statements::ClaimRow>,
    /// Points that support no statement (see `favier::statements::supports_claims`).
    pub claims_left_out: Vec<String>,
    pub crossing_columns: Vec<String>,
    pub crossing_rows: Vec<CellsRow>,
    pub type_rows: Vec<TypeRow>,
    /// The types that the knot-type figure pools as "others".
    pub type_cut: TypeCut,
    pub lifetime_rows: Vec<LifetimeRow>,
    pub size_rows: Vec<SizeRow>,
    pub scale_note: String,
    /// Our names beside the Alexander-only classification the paper used.
    pub classification_rows: Vec<crate::report::favier::classification::ClassificationRow>,
    /// Composite knots (Favier Fig. 7), when the manifest asks for that panel.
    pub composites: Option<Composites>,
    /// The paper's open question: granny, square or 8_20 among knots with 8_20's polynomial.
    pub eight_twenty: crate::report::favier::classification::EightTwenty,
    /// The cached FTLE of the flows (`runner ftle`), by horizon.
    pub ftle_rows: Vec<FtleRow>,
    /// The paper's ranking statements checked against ours.
    pub ftle_ranking: Vec<String>,
    pub figures: Vec<Figure>,
}

/// One point's early-against-late comparison ([`engine::stats::early_against_late`]).
#[derive(Clone, Debug, Serialize)]
pub struct StationarityRow {
    pub point: String,
    pub realizations: usize,
    pub early: f64,
    pub late: f64,
    pub difference: f64,
    pub half_width_95: f64,
    pub verdict: &'static str,
}

/// One row of the table of the same configurations in other committed results.
#[derive(Clone, Debug, Serialize)]
pub struct ElsewhereRow {
    pub point: String,
    /// What the other file holds (its fields appear beside `point`).
    #[serde(flatten)]
    pub held: crate::holdings::Elsewhere,
}

#[derive(Clone, Debug, Serialize)]
pub struct FtleRow {
    pub flow: String,
    pub tracers: usize,
    pub horizon: f64,
    pub mean: f64,
    pub std_error: f64,
    pub chaotic_fraction: f64,
    pub chaotic_mean: Option<f64>,
}

/// Where the numbers come from, taken from the records (not from the moment of rendering), so
/// that a report regenerated from the same results is byte-identical.
#[derive(Clone, Debug, Serialize)]
pub struct Provenance {
    /// Renders this report again from the cache, computing nothing.
    pub report_command: String,
    /// Computes what is missing from the cache, then renders.
    pub run_command: String,
    /// Distinct numerics of the records: `dt = …, BDF order …, FD order …, N = …`.
    pub numerics: Vec<String>,
    pub seeds: String,
    /// The commits that computed the records, with their tree state and how many each.
    pub commits: Vec<CommitRow>,
    /// Records written before provenance was recorded (no commit, no dates).
    pub unrecorded: usize,
    /// Earliest start of a realization's computation (UTC).
    pub first_started: Option<String>,
    /// Latest end of one (UTC).
    pub last_finished: Option<String>,
    /// From the first start to the last end, hours: the elapsed time of the sweep, including
    /// any pause between interrupted and resumed runs.
    pub elapsed_hours: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct CommitRow {
    pub commit: String,
    /// `clean`, `dirty` (the engine or runner code had uncommitted changes) or `unknown`.
    pub tree: crate::provenance::Tree,
    pub realizations: usize,
}

/// One point of a `run.target` plan, its statistics those of its last complete round.
#[derive(Clone, Debug, Serialize)]
pub struct TargetRow {
    pub point: String,
    pub relative_error_target: f64,
    /// Turnover times the point may spend, transients included.
    pub max_turnover_times: f64,
    /// "met", "budget spent" or the round still running.
    pub standing: String,
    pub rounds: usize,
    pub realizations: usize,
    /// Turnover times per realization.
    pub duration: f64,
    /// Turnover times of all its realizations, transients included.
    pub turnover_times: f64,
    /// P with its 95 % interval, or the 95 % upper bound of a point without a knot.
    pub p: String,
    /// Half-width of the 95 % interval over P (none without a knot).
    pub relative_error: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct ProbabilityRow {
    pub point: String,
    pub flow: String,
    pub realizations: usize,
    /// Grid points N of this point's fiber.
    pub grid_points: Option<usize>,
    pub failed: usize,
    /// Failed realizations over realizations at this point.
    pub failed_fraction: f64,
    /// Realizations completed after recovery (all their samples count).
    pub recovered: usize,
    pub samples: usize,
    pub knotted: usize,
    pub events: usize,
    pub p: f64,
    pub binomial: f64,
    pub between: Option<f64>,
    pub batch: Option<f64>,
    /// Integrated autocorrelation time in turnover times; `None` where it was not measured
    /// (`not_measured` says why).
    pub tau: Option<f64>,
    pub n_eff: Option<f64>,
    pub honest: Option<f64>,
    pub method: String,
    /// Honest over binomial error; `None` when either is not measured or the binomial is 0.
    pub ratio: Option<f64>,
    /// Why τ, n_eff and the honest error are `null` (a point without a knotted, or without an
    /// unknotted, sample: the indicator is constant); `None` where they were measured.
    pub not_measured: Option<String>,
    /// P corrected for the realizations' unknotted start (issue 21): what the interval brackets.
    pub p_corrected: Option<f64>,
    /// The 95 % interval of P (`ProbabilityEstimate::interval_95`): what every comparison,
    /// bound and verdict of the report uses.
    pub interval_95: Option<[f64; 2]>,
    /// How the interval was found.
    pub interval_method: String,
    /// Set where knots live so long that the start correction is uncertain: by how much the
    /// plain fraction P may be low, in words.
    pub start_bias: Option<String>,
    /// Where no sample was knotted: the 95 % upper bound on the effective number of
    /// independent samples n / τ, τ taken as one turnover time (the interval's upper limit).
    pub upper_95: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct FitRow {
    pub curve: String,
    pub law: String,
    /// Empty when fitted; otherwise why not, in one sentence.
    pub refused: String,
    pub parameter: String,
    /// The best fit; shown as a result only when `constrained`.
    pub value: Option<f64>,
    pub std_error: Option<f64>,
    pub interval_68: Option<[f64; 2]>,
    pub interval_95: Option<[f64; 2]>,
    /// Upper bound imposed on the parameter (λc: the smallest λ with knots).
    pub bound: Option<f64>,
    pub at_bound: bool,
    /// False when the parameter ended at its bound or its 95 % interval is wider than its value,
    /// or when another parameter of the fit is limited by its bound (`limited_by`).
    pub constrained: bool,
    /// The parameter whose bound limits this one's interval (empty: none, or this one's own).
    pub limited_by: String,
    pub paper: Option<f64>,
    /// The paper's value as it prints it (or, for A, which it does not quote, our amplitude
    /// with its λc and δ held fixed).
    pub paper_printed: String,
    pub paper_source: String,
    /// consistent, inconsistent or unconstrained where the paper quotes the parameter;
    /// `not compared` when the fit was refused; empty otherwise.
    pub verdict: String,
    pub chi2_dof: Option<f64>,
    pub points: usize,
}

/// The joint test of the paper's values on one curve ([`engine::stats::test_published`]).
#[derive(Clone, Debug, Serialize)]
pub struct JointRow {
    pub curve: String,
    pub law: String,
    /// The values tested, as the paper prints them (`λc = 2.1, δ = 2.9`).
    pub tested: String,
    /// The amplitude refitted with the rest held, where the paper quotes none.
    pub amplitude: Option<f64>,
    /// D(paper) − D(best), quasi-likelihood deviance over the pooled inflation.
    pub statistic: Option<f64>,
    pub p_value: Option<f64>,
    pub replicates: usize,
    /// Replicates that put λc at its bound.
    pub pinned: usize,
    /// Empty when tested; otherwise why not, in one sentence.
    pub refused: String,
    /// inconsistent (p < 0.05), consistent (p ≥ 0.05 and the fit constrains every tested
    /// parameter), unconstrained, or `not compared`.
    pub verdict: String,
}

#[derive(Clone, Debug, Serialize)]
pub struct CellsRow {
    pub point: String,
    pub knotted: usize,
    pub cells: Vec<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct TypeRow {
    pub name: String,
    pub crossings: u32,
    pub count: usize,
    pub fraction: f64,
    pub unknotting: Option<u32>,
    /// The knot-type figure (one point's types) has a bar of this type; false: it did not occur
    /// there, or is pooled there as "others" (see [`drawn_types`]).
    pub drawn: bool,
}

/// What the knot-type figure (one point's types, see [`knot_type_point`]) leaves out: the
/// types pooled as "others".
#[derive(Clone, Debug, Default, Serialize)]
pub struct TypeCut {
    /// The figure's point (empty when it is not drawn).
    pub point: String,
    /// Prime types at that point.
    pub types: usize,
    pub drawn: usize,
    pub pooled: usize,
    pub pooled_samples: usize,
}

/// Most bars the knot-type figure labels legibly (about 52 px each: 1350 px for 24).
pub const MAX_TYPE_BARS: usize = 24;
/// Types of at most this many crossings are drawn whatever their count: Favier's Fig. 3c
/// shows every one of them.
pub const ALWAYS_DRAWN_CROSSINGS: u32 = 6;

/// The point whose knot types Favier Fig. 3c and its inset draw (the paper's is at λ = 10):
/// when the length is swept, the one nearest λ = 10 (see [`crate::report::analysis::nearest_with_knots`]);
/// else the point with the most knotted samples (the first of equals). One point, so that a
/// panel never pools different physics; `None` without knotted samples.
pub fn knot_type_point(
    points: &[crate::report::analysis::PointStats],
    sweep_keys: &[String],
) -> Option<usize> {
    crate::report::analysis::nearest_with_knots(points, sweep_keys, "length", 10.0).or_else(|| {
        (0..points.len())
            .filter(|&i| points[i].types.knotted > 0)
            .min_by_key(|&i| (std::cmp::Reverse(points[i].types.knotted), i))
    })
}

/// Which of `within` (kept in its order) the knot-type figure draws: every type of at most
/// [`ALWAYS_DRAWN_CROSSINGS`] crossings, then the most frequent others (ties: the earlier in
/// knot order) until [`MAX_TYPE_BARS`] bars.
pub fn drawn_types(within: &[engine::stats::knot_types::TypeFraction]) -> Vec<bool> {
    let mut drawn: Vec<bool> = within
        .iter()
        .map(|t| t.crossings <= ALWAYS_DRAWN_CROSSINGS)
        .collect();
    let mut rest: Vec<usize> = (0..within.len()).filter(|&i| !drawn[i]).collect();
    rest.sort_by_key(|&i| (std::cmp::Reverse(within[i].count), i));
    let room = MAX_TYPE_BARS.saturating_sub(drawn.iter().filter(|&&d| d).count());
    for &i in rest.iter().take(room) {
        drawn[i] = true;
    }
    drawn
}

#[derive(Clone, Debug, Serialize)]
pub struct LifetimeRow {
    pub point: String,
    pub events: usize,
    pub complete: usize,
    pub censored: usize,
    pub mean: Option<f64>,
    pub median: Option<f64>,
    pub longest_censored: Option<f64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct SizeRow {
    pub point: String,
    pub located: usize,
    pub mean: Option<f64>,
    pub smallest: Option<f64>,
    pub trefoil_bound: Option<f64>,
}

/// One composite knot type, as identified (with chirality: a granny knot is not a square one).
#[derive(Clone, Debug, Serialize)]
pub struct CompositeRow {
    pub name: String,
    pub samples: usize,
    /// Runs of consecutive samples with this knot: how many times it appeared.
    pub appearances: usize,
    pub realizations: usize,
}

/// The composite knots of all records (Favier Fig. 7 reports how many appeared).
#[derive(Clone, Debug, Serialize)]
pub struct Composites {
    /// Most samples first (ties: by name).
    pub rows: Vec<CompositeRow>,
    pub samples: usize,
    pub appearances: usize,
    /// Realizations in which a composite knot appeared, of `total_realizations`.
    pub realizations: usize,
    pub total_realizations: usize,
    /// Knotted samples of any kind, for the composites' share.
    pub knotted_samples: usize,
}
