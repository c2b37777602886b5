//! Typed report data: every number of the report's tables as a number (`null` where the data
//! give none). This is exactly what `summary.json` holds and what the template formats, so a
//! numpy or pandas user reads the same values as the Markdown shows.

use super::analysis::{CurveFit, PointStats};
use super::ReportInput;
use crate::record::Outcome;
use engine::stats::{FitError, FitModel, KnotTypeCounts, Verdict, TREFOIL_ROPELENGTH};
use serde::Serialize;

/// One figure as the template lists it.
#[derive(Clone, Debug, Serialize)]
pub struct Figure {
    pub key: String,
    pub title: String,
    /// Path relative to the Markdown file.
    pub file: String,
    pub caption: String,
    /// Set when the figure could not be drawn from these data (the SVG says so too).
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
    pub transient: f64,
    pub samples_per_time: f64,
    pub planned: usize,
    pub found: usize,
    pub missing: usize,
    pub failed: usize,
    /// Realizations whose samples were not knot-analysed (`analysis: {knots: false}`).
    pub knots_off: usize,
    pub total_samples: usize,
    /// Turnover times of samples over all realizations.
    pub simulated_time: f64,
    /// Sum of the realizations' wall times: the CPU time of the sweep (one core each).
    pub cpu_hours: f64,
    /// Longest single realization (hours): elapsed time cannot be shorter than this.
    pub longest_realization_hours: f64,
    pub provenance: Provenance,
    pub cache_keys: Vec<String>,
    pub failures: Vec<String>,
    pub probability_rows: Vec<ProbabilityRow>,
    /// Outcomes, recoveries and worst errors per point.
    pub health_rows: Vec<super::health::HealthRow>,
    pub fit_rows: Vec<FitRow>,
    /// Where the paper prints the values compared.
    pub paper_sources: Vec<String>,
    /// The paper's other statements (onsets, absences, rankings, bounds) against ours.
    pub claims: Vec<super::favier::statements::ClaimRow>,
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
    pub classification_rows: Vec<super::favier::classification::ClassificationRow>,
    /// Composite knots (Favier Fig. 7), when the manifest asks for that panel.
    pub composites: Option<Composites>,
    /// The paper's open question: granny, square or 8_20 among knots with 8_20's polynomial.
    pub eight_twenty: super::favier::classification::EightTwenty,
    /// The cached FTLE of the flows (`runner ftle`), by horizon.
    pub ftle_rows: Vec<FtleRow>,
    /// The paper's ranking statements checked against ours.
    pub ftle_ranking: Vec<String>,
    pub figures: Vec<Figure>,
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
    /// Integrated autocorrelation time in turnover times.
    pub tau: f64,
    pub n_eff: f64,
    pub honest: f64,
    pub method: String,
    /// Honest over binomial error; `None` when the binomial error is 0.
    pub ratio: Option<f64>,
    /// Where no sample was knotted: the 95 % upper bound 3/n (rule of three, samples taken as
    /// independent as the paper's binomial errors do; correlation makes the true bound larger).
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
    /// False when the parameter ended at its bound or its 95 % interval is wider than its value.
    pub constrained: bool,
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
    /// Drawn in the knot-type figure; false: pooled there as "others" (see [`drawn_types`]).
    pub drawn: bool,
}

/// What the knot-type figure leaves out: the types pooled as "others".
#[derive(Clone, Debug, Default, Serialize)]
pub struct TypeCut {
    pub drawn: usize,
    pub pooled: usize,
    pub pooled_samples: usize,
}

/// Most bars the knot-type figure labels legibly (about 52 px each: 1350 px for 24).
pub const MAX_TYPE_BARS: usize = 24;
/// Types of at most this many crossings are drawn whatever their count: Favier's Fig. 3c
/// shows every one of them.
pub const ALWAYS_DRAWN_CROSSINGS: u32 = 6;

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

fn is_composite(k: &engine::stats::SampleKnot) -> bool {
    matches!(
        k,
        engine::stats::SampleKnot::Knot(engine::knot::KnotName::Composite(_))
    )
}

pub fn composites(records: &[crate::record::RealizationRecord]) -> Composites {
    let mut rows: Vec<CompositeRow> = Vec::new();
    let mut with_any = 0;
    let mut knotted = 0;
    for r in records {
        let s = &r.series;
        let mut seen_here: Vec<String> = Vec::new();
        for i in 0..s.len() {
            knotted += usize::from(s.is_knotted(i));
            let kind = s.knot_at(i);
            if !is_composite(kind) {
                continue;
            }
            let name = kind.to_string();
            let row = match rows.iter_mut().position(|row| row.name == name) {
                Some(k) => &mut rows[k],
                None => {
                    rows.push(CompositeRow {
                        name: name.clone(),
                        samples: 0,
                        appearances: 0,
                        realizations: 0,
                    });
                    rows.last_mut().expect("just pushed")
                }
            };
            row.samples += 1;
            row.appearances += usize::from(i == 0 || s.knot[i - 1] != s.knot[i]);
            if !seen_here.contains(&name) {
                row.realizations += 1;
                seen_here.push(name);
            }
        }
        with_any += usize::from(!seen_here.is_empty());
    }
    rows.sort_by(|a, b| b.samples.cmp(&a.samples).then(a.name.cmp(&b.name)));
    Composites {
        samples: rows.iter().map(|r| r.samples).sum(),
        appearances: rows.iter().map(|r| r.appearances).sum(),
        realizations: with_any,
        total_realizations: records.len(),
        knotted_samples: knotted,
        rows,
    }
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

/// Knot types pooled over all points (the types are the same families whatever the point).
pub fn pooled_types(points: &[PointStats]) -> KnotTypeCounts {
    let mut pooled = KnotTypeCounts::default();
    for p in points {
        pooled.knotted += p.types.knotted;
        pooled.composite += p.types.composite;
        pooled.unreadable += p.types.unreadable;
        for (k, v) in &p.types.primes {
            *pooled.primes.entry(k.clone()).or_default() += v;
        }
        for (k, v) in &p.types.by_crossing {
            *pooled.by_crossing.entry(*k).or_default() += v;
        }
    }
    pooled
}

/// The report's tables (figures are added by the caller once drawn).
pub fn build(
    input: &ReportInput,
    points: &[PointStats],
    fits: &[CurveFit],
    within: &[engine::stats::knot_types::TypeFraction],
) -> ReportData {
    let per_time = input.samples_per_time.max(f64::MIN_POSITIVE);
    let failures: Vec<String> = input
        .records
        .iter()
        .filter_map(|r| match &r.outcome {
            Outcome::Failed { error, .. } => Some(format!(
                "realization {} of `{}`: {error}",
                r.realization,
                serde_json::Value::Object(r.point.clone())
            )),
            Outcome::Completed | Outcome::Recovered { .. } => None,
        })
        .collect();
    let total_samples: usize = input.records.iter().map(|r| r.series.len()).sum();
    let simulated = total_samples as f64 / per_time;
    let cpu: f64 = input.records.iter().map(|r| r.wall_seconds).sum();
    let mut cache_keys: Vec<String> = input.records.iter().map(|r| r.key.clone()).collect();
    cache_keys.sort();

    let probability_rows = points
        .iter()
        .map(|p| {
            let e = &p.estimate;
            ProbabilityRow {
                point: p.label.clone(),
                flow: p.flow.clone(),
                realizations: e.realizations,
                grid_points: p.scene.as_ref().map(|s| s.numerics.points),
                failed: p.failed,
                failed_fraction: p.failed as f64 / p.records.len().max(1) as f64,
                recovered: p.recovered,
                samples: e.samples,
                knotted: e.knotted,
                events: p.lifetimes.events(),
                p: e.p,
                binomial: e.binomial_error,
                between: e.between_realizations_error,
                batch: e.batch_means_error,
                tau: e.autocorrelation_time / per_time,
                n_eff: e.effective_samples,
                honest: e.honest_error(),
                method: e.honest_error_method().to_string(),
                ratio: (e.binomial_error > 0.0).then(|| e.honest_error() / e.binomial_error),
                upper_95: e.upper_bound_95(),
            }
        })
        .collect();

    // Knot types by crossing number, per point.
    let mut crossings: Vec<u32> = points
        .iter()
        .flat_map(|p| p.types.by_crossing.keys().copied())
        .collect();
    crossings.sort_unstable();
    crossings.dedup();
    let mut crossing_columns: Vec<String> = crossings.iter().map(|c| format!("{c}_x")).collect();
    crossing_columns.push("composite".into());
    let crossing_rows = points
        .iter()
        .map(|p| {
            let mut cells: Vec<f64> = crossings
                .iter()
                .map(|&c| p.types.crossing_fraction(c).0)
                .collect();
            cells.push(p.types.composite_fraction().0);
            CellsRow {
                point: p.label.clone(),
                knotted: p.types.knotted,
                cells,
            }
        })
        .collect();

    let drawn = drawn_types(within);
    let type_rows: Vec<TypeRow> = within
        .iter()
        .zip(&drawn)
        .map(|(t, &drawn)| TypeRow {
            name: t.name.clone(),
            crossings: t.crossings,
            count: t.count,
            fraction: t.fraction,
            unknotting: t.unknotting,
            drawn,
        })
        .collect();
    let type_cut = TypeCut {
        drawn: type_rows.iter().filter(|t| t.drawn).count(),
        pooled: type_rows.iter().filter(|t| !t.drawn).count(),
        pooled_samples: type_rows.iter().filter(|t| !t.drawn).map(|t| t.count).sum(),
    };

    let lifetime_rows = points
        .iter()
        .map(|p| {
            let l = &p.lifetimes;
            let mut complete = l.complete.clone();
            LifetimeRow {
                point: p.label.clone(),
                events: l.events(),
                complete: l.complete.len(),
                censored: l.censored.len(),
                mean: mean(&complete),
                median: median(&mut complete),
                longest_censored: finite(l.censored.iter().copied().fold(f64::NAN, f64::max)),
            }
        })
        .collect();
    let size_rows = points
        .iter()
        .map(|p| SizeRow {
            point: p.label.clone(),
            located: p.sizes.len(),
            mean: mean(&p.sizes),
            smallest: finite(p.sizes.iter().copied().fold(f64::NAN, f64::min)),
            trefoil_bound: p
                .scene
                .as_ref()
                .map(|s| TREFOIL_ROPELENGTH * 2.0 * s.physics.radius),
        })
        .collect();

    let series: Vec<&engine::stats::KnotSeries> = input.records.iter().map(|r| &r.series).collect();
    let classification = super::favier::classification::classify(&series);
    ReportData {
        name: input.name.clone(),
        title: input.title.clone(),
        description: input.description.clone(),
        profile: input.profile.clone(),
        manifest_text: input.manifest_text.clone(),
        engine_version: input.engine_version.clone(),
        runner_engine_version: input.runner_engine_version.clone(),
        sweep_keys: input.sweep_keys.clone(),
        duration: input.duration,
        transient: input.transient,
        samples_per_time: input.samples_per_time,
        planned: input.planned,
        found: input.records.len(),
        missing: input.planned.saturating_sub(input.records.len()),
        failed: failures.len(),
        knots_off: input
            .records
            .iter()
            .filter(|r| !r.settings.analysis.knots)
            .count(),
        total_samples,
        simulated_time: simulated,
        cpu_hours: cpu / 3600.0,
        longest_realization_hours: input
            .records
            .iter()
            .map(|r| r.wall_seconds)
            .fold(0.0, f64::max)
            / 3600.0,
        provenance: provenance(input, points),
        cache_keys,
        failures,
        probability_rows,
        health_rows: super::health::rows(
            points,
            input.duration,
            input.transient,
            input.samples_per_time,
        ),
        paper_sources: {
            let mut s: Vec<String> = fits
                .iter()
                .flat_map(|f| f.paper.iter().flatten().map(|v| v.source.to_string()))
                .collect();
            s.dedup();
            s.sort();
            s.dedup();
            s
        },
        fit_rows: fit_table(fits),
        claims: super::favier::statements::claims(points, &input.sweep_keys),
        claims_left_out: points
            .iter()
            .filter(|p| !super::favier::statements::supports_claims(p))
            .map(|p| format!("{} ({} of {} failed)", p.label, p.failed, p.records.len()))
            .collect(),
        crossing_columns,
        crossing_rows,
        type_rows,
        type_cut,
        lifetime_rows,
        size_rows,
        scale_note: scale_note(input, points, fits),
        classification_rows: classification.0,
        composites: input
            .settings
            .panels
            .contains(&crate::settings::Panel::CompositeKnots)
            .then(|| composites(&input.records)),
        eight_twenty: classification.1,
        ftle_rows: input
            .ftle
            .iter()
            .flat_map(|r| {
                r.rows.iter().map(|row| FtleRow {
                    flow: r.settings.flow.clone(),
                    tracers: r.settings.tracers,
                    horizon: row.horizon,
                    mean: row.mean,
                    std_error: row.std_error,
                    chaotic_fraction: row.chaotic_fraction,
                    chaotic_mean: row.chaotic_mean,
                })
            })
            .collect(),
        ftle_ranking: if input.ftle.len() > 1 {
            crate::ftle::ranking_check(&input.ftle)
        } else {
            Vec::new()
        },
        figures: Vec::new(),
    }
}

fn provenance(input: &ReportInput, points: &[PointStats]) -> Provenance {
    let profile = format!("--profile {}", input.profile);
    let manifest = format!("experiments/{}.yaml", input.name);
    let mut numerics: Vec<String> = points
        .iter()
        .filter_map(|p| p.scene.as_ref())
        .map(|s| {
            let n = &s.numerics;
            format!(
                "dt = {} (requested; the step divides the sample interval), BDF order {}, \
                 finite differences of order {}, grid clustering {}",
                crate::format::sig(n.dt),
                n.bdf_order,
                n.fd_order,
                crate::format::sig(n.grid_clustering)
            )
        })
        .collect();
    numerics.sort();
    numerics.dedup();
    let recorded: Vec<&crate::provenance::Computed> = input
        .records
        .iter()
        .filter_map(|r| r.computed.as_ref())
        .collect();
    let mut commits: Vec<CommitRow> = Vec::new();
    for c in &recorded {
        match commits
            .iter_mut()
            .find(|row| row.commit == c.commit && row.tree == c.tree)
        {
            Some(row) => row.realizations += 1,
            None => commits.push(CommitRow {
                commit: c.commit.clone(),
                tree: c.tree,
                realizations: 1,
            }),
        }
    }
    commits.sort_by(|a, b| {
        b.realizations
            .cmp(&a.realizations)
            .then(a.commit.cmp(&b.commit))
    });
    let parsed = |f: fn(&crate::provenance::Computed) -> &str| {
        recorded
            .iter()
            .filter_map(move |c| crate::provenance::parse_utc(f(c)))
    };
    let first = parsed(|c| &c.started).min();
    let last = parsed(|c| &c.finished).max();
    Provenance {
        report_command: format!("cargo run --release --bin runner -- report {manifest} {profile}"),
        run_command: format!("cargo run --release --bin runner -- run {manifest} {profile}"),
        numerics,
        seeds: "Each realization's seed is the first 8 bytes (big-endian u64) of its cache key, the \
                SHA-256 of its canonical settings (scene, run, analysis, engine version, realization \
                index), so a result depends only on its settings, not on --jobs or scheduling. The \
                fits' bootstrap uses fixed seeds (0x5eed + curve index)."
            .into(),
        commits,
        unrecorded: input.records.len() - recorded.len(),
        first_started: first.map(crate::provenance::format_utc),
        last_finished: last.map(crate::provenance::format_utc),
        elapsed_hours: first.zip(last).map(|(a, b)| (b - a) as f64 / 3600.0),
    }
}

pub fn law_text(model: FitModel) -> &'static str {
    match model {
        FitModel::GammaExponential => "P = α exp(−β Γ²)",
        FitModel::LengthPowerLaw => "P = A (λ − λc)^δ",
    }
}

fn fit_table(fits: &[CurveFit]) -> Vec<FitRow> {
    use crate::format::sig;
    let mut rows = Vec::new();
    for f in fits {
        let paper = f.paper.clone().unwrap_or_default();
        let quoted = |name: &str| paper.iter().find(|v| v.parameter == name).copied();
        let amplitude_note = |k: usize| match (&f.paper_params, f.model) {
            (Some(p), FitModel::LengthPowerLaw) if k == 0 => format!(
                "not quoted; {} with λc and δ held at the paper's",
                sig(p[0])
            ),
            _ => "—".into(),
        };
        match &f.outcome {
            Ok(fit) => {
                for (k, name) in f.model.parameter_names().iter().enumerate() {
                    let (l68, h68) = fit.interval_68[k];
                    let (l95, h95) = fit.interval_95[k];
                    let unconstrained =
                        Verdict::of(fit.params[k], (l95, h95), fit.at_bound[k], 0.0)
                            == Verdict::Unconstrained;
                    let q = quoted(name);
                    rows.push(FitRow {
                        curve: f.curve.clone(),
                        law: law_text(f.model).into(),
                        refused: String::new(),
                        parameter: name.to_string(),
                        value: finite(fit.params[k]),
                        std_error: finite(fit.std_errors[k]),
                        interval_68: Some([l68, h68]),
                        interval_95: Some([l95, h95]),
                        bound: fit.upper_bounds[k],
                        at_bound: fit.at_bound[k],
                        constrained: !unconstrained,
                        paper: q.map(|v| v.value),
                        paper_printed: q.map_or_else(|| amplitude_note(k), |v| v.printed.into()),
                        paper_source: q.map_or_else(String::new, |v| v.source.into()),
                        verdict: q.map_or_else(String::new, |v| {
                            Verdict::of(fit.params[k], (l95, h95), fit.at_bound[k], v.value)
                                .as_str()
                                .into()
                        }),
                        chi2_dof: (fit.dof > 0).then(|| fit.chi2 / fit.dof as f64),
                        points: fit.x_used.len(),
                    });
                }
            }
            Err(e) => rows.push(FitRow {
                curve: f.curve.clone(),
                law: law_text(f.model).into(),
                refused: refusal_sentence(e),
                parameter: String::new(),
                value: None,
                std_error: None,
                interval_68: None,
                interval_95: None,
                bound: None,
                at_bound: false,
                constrained: false,
                paper: None,
                paper_printed: if paper.is_empty() {
                    "—".into()
                } else {
                    let mut text: Vec<String> = paper
                        .iter()
                        .map(|v| format!("{} = {}", symbol(v.parameter), v.printed))
                        .collect();
                    if f.paper_params.is_some() && f.model == FitModel::LengthPowerLaw {
                        text.push(amplitude_note(0).replace("not quoted; ", "A = "));
                    }
                    text.join(", ")
                },
                paper_source: paper.first().map_or_else(String::new, |v| v.source.into()),
                verdict: if paper.is_empty() {
                    String::new()
                } else {
                    "not compared".into()
                },
                chi2_dof: None,
                points: f.members.len(),
            }),
        }
    }
    rows
}

/// The paper's symbol for a parameter name.
pub fn symbol(parameter: &str) -> &str {
    match parameter {
        "alpha" => "α",
        "beta" => "β",
        "lambda_c" => "λc",
        "delta" => "δ",
        other => other,
    }
}

/// One sentence: why a fit was not made.
pub fn refusal_sentence(e: &FitError) -> String {
    let reason = match e {
        FitError::TooThin(r) => format!("Refused, too thin: {r}."),
        FitError::IllConditioned(r) => format!("Refused, ill-conditioned: {r}."),
        FitError::NoConvergence(r) => format!("Refused, no convergence: {r}."),
        FitError::InvalidInput(r) => format!("Refused, invalid input: {r}."),
    };
    reason
}

fn scale_note(input: &ReportInput, points: &[PointStats], fits: &[CurveFit]) -> String {
    use crate::format::sig;
    let per_point: Vec<f64> = points
        .iter()
        .map(|p| p.estimate.samples as f64 / input.samples_per_time.max(f64::MIN_POSITIVE))
        .collect();
    let least = per_point.iter().copied().fold(f64::INFINITY, f64::min);
    let events: usize = points.iter().map(|p| p.lifetimes.events()).sum();
    let refused = fits.iter().filter(|f| f.outcome.is_err()).count();
    let mut note = format!(
        "Profile `{}`: {} realization(s) found of {} planned, {} turnover time(s) of samples per realization after a transient of {}; \
         the thinnest point holds {} turnover time(s) in all, and {} knotting event(s) were seen over the whole sweep. ",
        input.profile,
        input.records.len(),
        input.planned,
        sig(input.duration - input.transient),
        sig(input.transient),
        sig(if least.is_finite() { least } else { 0.0 }),
        events,
    );
    note.push_str(
        "Favier's probabilities lie between 1e-5 and 1e-2 and come from very long integrations; a probability p estimated from \
         n_eff effective samples has a relative error of about 1/√(p·n_eff), so points with few knotting events carry \
         little weight and fits of small runs can differ from the paper's values well beyond their quoted intervals if the \
         model itself is not yet right (the intervals only account for sampling noise between realizations). ",
    );
    if refused > 0 {
        note.push_str(&format!(
            "{refused} fit(s) were refused as too thin rather than reported as numbers."
        ));
    }
    note
}
