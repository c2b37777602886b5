//! Reports (issue 4): Markdown from tera templates plus SVG figures, rendered from cached
//! records alone (no simulation). [`render_report`] writes `<out>/<name>.md`, the figures in
//! `<out>/<name>/`, and `<out>/<name>/summary.json` with every number of the tables.

pub mod analysis;

use crate::plots::{self, Bar, ConformationPanel, Curve, ErrorPoint, KnottedSpan, Line, Scale};
use crate::record::{Outcome, RealizationRecord};
use analysis::{CurveFit, PointStats};
use engine::stats::{log_binned_pdf, FitError, FitGuard, FitModel, TREFOIL_ROPELENGTH};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The manifest's `report:` block.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSettings {
    /// Template file name in `templates/` (default `default.md.tera`).
    pub template: Option<String>,
    /// Fits to compute, e.g. `[gamma_exponential, length_power_law]`. Empty: every law whose
    /// abscissa (rigidity, length) is swept.
    #[serde(default)]
    pub fits: Vec<String>,
}

/// Unknotting number of a prime knot by name without chirality (`3_1` → 1); `None` if unknown.
pub type UnknottingLookup = fn(&str) -> Option<u32>;

/// Everything a report needs; built by the runner from the manifest and the cache.
#[derive(Clone, Debug, Default)]
pub struct ReportInput {
    pub name: String,
    pub title: String,
    pub description: String,
    pub profile: String,
    /// The manifest as written (YAML text).
    pub manifest_text: String,
    pub engine_version: String,
    /// Names of the swept parameters, in manifest order.
    pub sweep_keys: Vec<String>,
    pub duration: f64,
    pub transient: f64,
    pub samples_per_time: f64,
    pub settings: ReportSettings,
    /// Every realization of the plan found in the cache (missing ones are simply absent).
    pub records: Vec<RealizationRecord>,
    /// Realizations planned in total (to say how many are missing).
    pub planned: usize,
}

#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("template {0}: {1}")]
    Template(String, String),
    #[error("{0}: {1}")]
    Io(PathBuf, std::io::Error),
    #[error(transparent)]
    Plot(#[from] plots::PlotError),
    #[error("report.fits: unknown fit `{0}`: expected gamma_exponential or length_power_law")]
    UnknownFit(String),
}

/// Default template name.
pub const DEFAULT_TEMPLATE: &str = "default.md.tera";

/// Renders `<out_dir>/<name>.md` and its SVG figures (in `<out_dir>/<name>/`); returns the
/// Markdown path. Without a knot table: unknotting numbers are left out (see
/// [`render_report_with`]).
pub fn render_report(
    input: &ReportInput,
    template_dir: &Path,
    out_dir: &Path,
) -> Result<PathBuf, ReportError> {
    render_report_with(input, template_dir, out_dir, None)
}

/// [`render_report`] with unknotting numbers from `unknotting` (the knot table's lookup, e.g.
/// `|name| engine::knot::table::table().get(name)?.unknotting.parse().ok()`).
pub fn render_report_with(
    input: &ReportInput,
    template_dir: &Path,
    out_dir: &Path,
    unknotting: Option<UnknottingLookup>,
) -> Result<PathBuf, ReportError> {
    let template_name = input
        .settings
        .template
        .clone()
        .unwrap_or_else(|| DEFAULT_TEMPLATE.to_string());
    let template_path = template_dir.join(&template_name);
    let template_text = std::fs::read_to_string(&template_path)
        .map_err(|e| ReportError::Io(template_path.clone(), e))?;
    let (models, unknown) = analysis::fits_to_make(&input.settings.fits, &input.sweep_keys);
    if let Some(name) = unknown.into_iter().next() {
        return Err(ReportError::UnknownFit(name));
    }

    let figure_dir = out_dir.join(&input.name);
    std::fs::create_dir_all(&figure_dir).map_err(|e| ReportError::Io(figure_dir.clone(), e))?;

    let points = analysis::group_points(&input.records, &input.sweep_keys);
    let fits = analysis::fit_curves(&points, &input.sweep_keys, &models, &FitGuard::default());
    let context = build_context(input, unknotting, &points, &fits, &figure_dir)?;

    let summary_path = figure_dir.join("summary.json");
    let summary = serde_json::to_string_pretty(&context).expect("the context is plain data");
    std::fs::write(&summary_path, summary).map_err(|e| ReportError::Io(summary_path.clone(), e))?;

    let mut tera = tera::Tera::default();
    tera.add_raw_template(&template_name, &template_text)
        .map_err(|e| ReportError::Template(template_path.display().to_string(), error_chain(&e)))?;
    let ctx = tera::Context::from_serialize(&context)
        .map_err(|e| ReportError::Template(template_name.clone(), error_chain(&e)))?;
    let text = tera
        .render(&template_name, &ctx)
        .map_err(|e| ReportError::Template(template_path.display().to_string(), error_chain(&e)))?;
    let path = out_dir.join(format!("{}.md", input.name));
    std::fs::write(&path, text).map_err(|e| ReportError::Io(path.clone(), e))?;
    Ok(path)
}

fn error_chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut source = e.source();
    while let Some(inner) = source {
        s.push_str(": ");
        s.push_str(&inner.to_string());
        source = inner.source();
    }
    s
}

/// Significant-figure formatting for tables (`—` for missing values).
pub fn sig(v: f64) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.2e}")
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or_else(|| "—".into(), sig)
}

#[derive(Serialize)]
struct Context {
    name: String,
    title: String,
    description: String,
    profile: String,
    manifest_text: String,
    engine_version: String,
    sweep_keys: Vec<String>,
    duration: f64,
    transient: f64,
    samples_per_time: f64,
    planned: usize,
    found: usize,
    missing: usize,
    failed: usize,
    total_samples: usize,
    simulated_time: String,
    wall_hours: String,
    cache_keys: Vec<String>,
    failures: Vec<String>,
    probability_rows: Vec<ProbabilityRow>,
    fit_rows: Vec<FitRow>,
    crossing_columns: Vec<String>,
    crossing_rows: Vec<CellsRow>,
    type_rows: Vec<TypeRow>,
    lifetime_rows: Vec<LifetimeRow>,
    size_rows: Vec<SizeRow>,
    scale_note: String,
    figures: Vec<Figure>,
}

#[derive(Serialize)]
struct ProbabilityRow {
    point: String,
    flow: String,
    realizations: usize,
    failed: usize,
    samples: usize,
    knotted: usize,
    events: usize,
    p: String,
    binomial: String,
    between: String,
    batch: String,
    tau: String,
    n_eff: String,
    honest: String,
    method: String,
    ratio: String,
}

#[derive(Serialize)]
struct FitRow {
    curve: String,
    law: String,
    /// Empty when fitted; otherwise why not.
    refused: String,
    parameter: String,
    value: String,
    std_error: String,
    interval_68: String,
    interval_95: String,
    paper: String,
    chi2_dof: String,
    points: usize,
}

#[derive(Serialize)]
struct CellsRow {
    point: String,
    knotted: usize,
    cells: Vec<String>,
}

#[derive(Serialize)]
struct TypeRow {
    name: String,
    crossings: u32,
    count: usize,
    fraction: String,
    unknotting: String,
}

#[derive(Serialize)]
struct LifetimeRow {
    point: String,
    events: usize,
    complete: usize,
    censored: usize,
    mean: String,
    median: String,
    longest_censored: String,
}

#[derive(Serialize)]
struct SizeRow {
    point: String,
    located: usize,
    mean: String,
    smallest: String,
    trefoil_bound: String,
}

#[derive(Serialize)]
struct Figure {
    key: String,
    title: String,
    /// Path relative to the Markdown file.
    file: String,
    caption: String,
    /// Set when the figure could not be drawn from these data (the SVG says so too).
    note: String,
}

struct FigureWriter<'a> {
    dir: &'a Path,
    prefix: String,
    figures: Vec<Figure>,
}

impl FigureWriter<'_> {
    fn path(&self, key: &str) -> PathBuf {
        self.dir.join(format!("{key}.svg"))
    }
    fn add(
        &mut self,
        key: &str,
        title: &str,
        caption: String,
        drawn: Result<(), String>,
    ) -> Result<(), ReportError> {
        let note = match drawn {
            Ok(()) => String::new(),
            Err(reason) => {
                plots::message_figure(&self.path(key), title, &format!("Not drawn: {reason}"))?;
                format!("Not drawn: {reason}.")
            }
        };
        self.figures.push(Figure {
            key: key.to_string(),
            title: title.to_string(),
            file: format!("{}/{key}.svg", self.prefix),
            caption,
            note,
        });
        Ok(())
    }
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn build_context(
    input: &ReportInput,
    unknotting: Option<UnknottingLookup>,
    points: &[PointStats],
    fits: &[CurveFit],
    figure_dir: &Path,
) -> Result<Context, ReportError> {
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
    let simulated: f64 = input
        .records
        .iter()
        .map(|r| r.series.len() as f64 / input.samples_per_time.max(f64::MIN_POSITIVE))
        .sum();
    let wall: f64 = input.records.iter().map(|r| r.wall_seconds).sum();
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
                failed: p.failed,
                samples: e.samples,
                knotted: e.knotted,
                events: p.lifetimes.events(),
                p: sig(e.p),
                binomial: sig(e.binomial_error),
                between: opt(e.between_realizations_error),
                batch: opt(e.batch_means_error),
                tau: sig(e.autocorrelation_time / input.samples_per_time.max(f64::MIN_POSITIVE)),
                n_eff: sig(e.effective_samples),
                honest: sig(e.honest_error()),
                method: e.honest_error_method().to_string(),
                ratio: if e.binomial_error > 0.0 {
                    sig(e.honest_error() / e.binomial_error)
                } else {
                    "—".into()
                },
            }
        })
        .collect();

    let fit_rows = fit_table(fits);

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
            let mut cells: Vec<String> = crossings
                .iter()
                .map(|&c| sig(p.types.crossing_fraction(c).0))
                .collect();
            cells.push(sig(p.types.composite_fraction().0));
            CellsRow {
                point: p.label.clone(),
                knotted: p.types.knotted,
                cells,
            }
        })
        .collect();

    // Pooled over all points (the types are the same families whatever the point).
    let mut pooled = engine::stats::KnotTypeCounts::default();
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
    let lookup = |name: &str| unknotting.and_then(|f| f(name));
    let within = pooled.within_crossing(&lookup);
    let type_rows = within
        .iter()
        .map(|t| TypeRow {
            name: t.name.clone(),
            crossings: t.crossings,
            count: t.count,
            fraction: sig(t.fraction),
            unknotting: t.unknotting.map_or_else(|| "?".into(), |u| u.to_string()),
        })
        .collect();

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
                mean: if complete.is_empty() {
                    "—".into()
                } else {
                    sig(complete.iter().sum::<f64>() / complete.len() as f64)
                },
                median: sig(median(&mut complete)),
                longest_censored: sig(l.censored.iter().copied().fold(f64::NAN, f64::max)),
            }
        })
        .collect();
    let size_rows = points
        .iter()
        .map(|p| SizeRow {
            point: p.label.clone(),
            located: p.sizes.len(),
            mean: if p.sizes.is_empty() {
                "—".into()
            } else {
                sig(p.sizes.iter().sum::<f64>() / p.sizes.len() as f64)
            },
            smallest: sig(p.sizes.iter().copied().fold(f64::NAN, f64::min)),
            trefoil_bound: sig(
                TREFOIL_ROPELENGTH * p.scene.as_ref().map_or(f64::NAN, |s| s.physics.radius)
            ),
        })
        .collect();

    let mut writer = FigureWriter {
        dir: figure_dir,
        prefix: input.name.clone(),
        figures: Vec::new(),
    };
    draw_figures(
        &mut writer,
        input,
        unknotting,
        points,
        fits,
        &pooled,
        &within,
    )?;

    Ok(Context {
        name: input.name.clone(),
        title: input.title.clone(),
        description: input.description.clone(),
        profile: input.profile.clone(),
        manifest_text: input.manifest_text.clone(),
        engine_version: input.engine_version.clone(),
        sweep_keys: input.sweep_keys.clone(),
        duration: input.duration,
        transient: input.transient,
        samples_per_time: input.samples_per_time,
        planned: input.planned,
        found: input.records.len(),
        missing: input.planned.saturating_sub(input.records.len()),
        failed: failures.len(),
        total_samples,
        simulated_time: sig(simulated),
        wall_hours: sig(wall / 3600.0),
        cache_keys,
        failures,
        probability_rows,
        fit_rows,
        crossing_columns,
        crossing_rows,
        type_rows,
        lifetime_rows,
        size_rows,
        scale_note: scale_note(input, points, fits),
        figures: writer.figures,
    })
}

fn law_text(model: FitModel) -> &'static str {
    match model {
        FitModel::GammaExponential => "P = α exp(−β Γ²)",
        FitModel::LengthPowerLaw => "P = A (λ − λc)^δ",
    }
}

fn fit_table(fits: &[CurveFit]) -> Vec<FitRow> {
    let mut rows = Vec::new();
    for f in fits {
        let paper = analysis::paper_values(f.model, &f.flow, f.contact);
        match &f.outcome {
            Ok(fit) => {
                for (k, name) in f.model.parameter_names().iter().enumerate() {
                    let paper_value = paper
                        .as_ref()
                        .and_then(|p| p.iter().find(|(n, _)| n == name))
                        .map_or_else(|| "—".into(), |(_, v)| sig(*v));
                    let (l68, h68) = fit.interval_68[k];
                    let (l95, h95) = fit.interval_95[k];
                    rows.push(FitRow {
                        curve: f.curve.clone(),
                        law: law_text(f.model).into(),
                        refused: String::new(),
                        parameter: name.to_string(),
                        value: sig(fit.params[k]),
                        std_error: sig(fit.std_errors[k]),
                        interval_68: format!("[{}, {}]", sig(l68), sig(h68)),
                        interval_95: format!("[{}, {}]", sig(l95), sig(h95)),
                        paper: paper_value,
                        chi2_dof: if fit.dof > 0 {
                            sig(fit.chi2 / fit.dof as f64)
                        } else {
                            "—".into()
                        },
                        points: fit.x_used.len(),
                    });
                }
            }
            Err(e) => rows.push(FitRow {
                curve: f.curve.clone(),
                law: law_text(f.model).into(),
                refused: match e {
                    FitError::TooThin(reason) => format!("too thin for a fit: {reason}"),
                    other => other.to_string(),
                },
                parameter: String::new(),
                value: String::new(),
                std_error: String::new(),
                interval_68: String::new(),
                interval_95: String::new(),
                paper: paper
                    .map(|p| {
                        p.iter()
                            .map(|(n, v)| format!("{n} = {}", sig(*v)))
                            .collect::<Vec<_>>()
                            .join(", ")
                    })
                    .unwrap_or_else(|| "—".into()),
                chi2_dof: String::new(),
                points: f.members.len(),
            }),
        }
    }
    rows
}

fn scale_note(input: &ReportInput, points: &[PointStats], fits: &[CurveFit]) -> String {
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

fn draw_figures(
    w: &mut FigureWriter,
    input: &ReportInput,
    unknotting: Option<UnknottingLookup>,
    points: &[PointStats],
    fits: &[CurveFit],
    pooled: &engine::stats::KnotTypeCounts,
    within: &[engine::stats::knot_types::TypeFraction],
) -> Result<(), ReportError> {
    let error_point = |p: &PointStats, x: f64| ErrorPoint {
        x,
        y: p.estimate.p,
        thin_error: p.estimate.binomial_error,
        thick_error: p.estimate.honest_error(),
    };
    let bars = "Thin bars with caps: binomial error √(p(1−p)/n) (the paper's); thick bars: the error that accounts for \
                correlation between samples (see the table). Points with P = 0 cannot be shown on a log scale.";
    let numeric_keys: Vec<&String> = input
        .sweep_keys
        .iter()
        // `flow: 111` reads as a number but is a label.
        .filter(|k| k.as_str() != "flow")
        .filter(|k| {
            points
                .iter()
                .any(|p| p.point.get(*k).is_some_and(|v| v.is_number()))
        })
        .collect();

    // Probability versus each numeric sweep key, with the fits along it.
    for key in &numeric_keys {
        let fit_model = [FitModel::GammaExponential, FitModel::LengthPowerLaw]
            .into_iter()
            .find(|m| analysis::abscissa(*m) == key.as_str());
        let curves: Vec<Curve> = analysis::curves_along(points, &input.sweep_keys, key)
            .into_iter()
            .map(|(label, members)| {
                let xs: Vec<f64> = members
                    .iter()
                    .filter_map(|&i| points[i].coordinate(key))
                    .collect();
                let fit = fit_model.and_then(|m| fit_line(fits, m, &label, &xs));
                Curve {
                    label,
                    points: members
                        .iter()
                        .map(|&i| {
                            error_point(&points[i], points[i].coordinate(key).unwrap_or(f64::NAN))
                        })
                        .collect(),
                    fit,
                }
            })
            .collect();
        let log_x = key.as_str() == "rigidity";
        let figure_key = format!("probability_{key}");
        let drawn = if curves.iter().any(|c| c.points.iter().any(|p| p.y > 0.0)) {
            plots::error_plot(
                &w.path(&figure_key),
                &format!("Knot probability vs {key}"),
                key,
                "knot probability",
                (if log_x { Scale::Log } else { Scale::Linear }, Scale::Log),
                &curves,
            )?;
            Ok(())
        } else {
            Err("no knotted sample at any point".to_string())
        };
        let fit_text = if fit_model.is_some() {
            " Dashed: weighted least-squares fit of the law in the fit table."
        } else {
            ""
        };
        w.add(
            &figure_key,
            &format!("Knot probability vs {key}"),
            format!("Log scale. {bars}{fit_text}"),
            drawn,
        )?;

        if key.as_str() == "rigidity" {
            let squared: Vec<Curve> = curves
                .iter()
                .map(|c| Curve {
                    label: c.label.clone(),
                    points: c
                        .points
                        .iter()
                        .map(|p| ErrorPoint {
                            x: p.x * p.x,
                            ..p.clone()
                        })
                        .collect(),
                    fit: c
                        .fit
                        .as_ref()
                        .map(|f| f.iter().map(|&(x, y)| (x * x, y)).collect()),
                })
                .collect();
            let drawn = if squared.iter().any(|c| c.points.iter().any(|p| p.y > 0.0)) {
                plots::error_plot(
                    &w.path("probability_gamma_squared"),
                    "Knot probability vs rigidity squared",
                    "rigidity^2",
                    "knot probability",
                    (Scale::Linear, Scale::Log),
                    &squared,
                )?;
                Ok(())
            } else {
                Err("no knotted sample at any point".to_string())
            };
            w.add(
                "probability_gamma_squared",
                "Knot probability vs Γ² (lin-log)",
                format!("Favier Fig. 2a inset: an exponential in Γ² is a straight line. {bars}"),
                drawn,
            )?;
        }
        if key.as_str() == "length" {
            let mut curves_lc = Vec::new();
            for f in fits.iter().filter(|f| f.model == FitModel::LengthPowerLaw) {
                let Ok(fit) = &f.outcome else { continue };
                let lc = fit.params[1];
                let pts: Vec<ErrorPoint> = f
                    .members
                    .iter()
                    .filter_map(|&i| {
                        let x = points[i].coordinate("length")? - lc;
                        (x > 0.0).then(|| error_point(&points[i], x))
                    })
                    .collect();
                let xmax = pts.iter().map(|p| p.x).fold(0.0, f64::max);
                let xmin = pts.iter().map(|p| p.x).fold(f64::INFINITY, f64::min);
                let line = (0..=60)
                    .map(|k| {
                        let x = xmin * (xmax / xmin).powf(k as f64 / 60.0);
                        (x, fit.params[0] * x.powf(fit.params[2]))
                    })
                    .collect();
                curves_lc.push(Curve {
                    label: format!("{} (λc = {})", f.curve, sig(lc)),
                    points: pts,
                    fit: Some(line),
                });
            }
            let drawn = if curves_lc.iter().any(|c| !c.points.is_empty()) {
                plots::error_plot(
                    &w.path("probability_lambda_minus_lambda_c"),
                    "Knot probability vs length above threshold",
                    "lambda - lambda_c",
                    "knot probability",
                    (Scale::Log, Scale::Log),
                    &curves_lc,
                )?;
                Ok(())
            } else {
                Err("no power-law fit succeeded (see the fit table)".to_string())
            };
            w.add(
                "probability_lambda_minus_lambda_c",
                "Knot probability vs λ − λc (log-log)",
                format!(
                    "Favier Fig. 2b inset: the power law is a straight line of slope δ. {bars}"
                ),
                drawn,
            )?;
        }
    }

    // Probability versus FTLE when several flows are compared (Favier Fig. 5).
    let flows: Vec<&PointStats> = points.iter().filter(|p| p.scene.is_some()).collect();
    let mut distinct: Vec<&str> = flows.iter().map(|p| p.flow.as_str()).collect();
    distinct.sort_unstable();
    distinct.dedup();
    if input.sweep_keys.iter().any(|k| k == "flow") || distinct.len() > 1 {
        let mut ftle_of: Vec<(String, f64)> = Vec::new();
        // Flows whose FTLE is Alexakis' (Table I reference) rather than measured here.
        let mut referenced: Vec<String> = Vec::new();
        let mut curves: Vec<Curve> = Vec::new();
        for p in &flows {
            let ftle = match ftle_of.iter().find(|(f, _)| *f == p.flow) {
                Some((_, v)) => *v,
                None => {
                    let reference = engine::flow::TABLE_I
                        .iter()
                        .find(|row| row.label == p.flow)
                        .and_then(|row| row.ftle_reference);
                    let v = match reference {
                        Some(v) => {
                            referenced.push(p.flow.clone());
                            v
                        }
                        None => {
                            let Ok(flow) = p.scene.as_ref().expect("filtered").flow.build() else {
                                continue;
                            };
                            engine::flow::finite_time_lyapunov(
                                flow.as_ref(),
                                FTLE_HORIZON,
                                FTLE_TRACERS,
                                1,
                            )
                            .mean
                        }
                    };
                    ftle_of.push((p.flow.clone(), v));
                    v
                }
            };
            let label = analysis::curve_label(p, &input.sweep_keys, "flow");
            let label = if label.is_empty() {
                "flows".to_string()
            } else {
                label
            };
            match curves.iter_mut().find(|c| c.label == label) {
                Some(c) => c.points.push(error_point(p, ftle)),
                None => curves.push(Curve {
                    label,
                    points: vec![error_point(p, ftle)],
                    fit: None,
                }),
            }
        }
        let pts: Vec<ErrorPoint> = curves.iter().flat_map(|c| c.points.clone()).collect();
        let drawn = if pts.iter().any(|p| p.y > 0.0) {
            plots::error_plot(
                &w.path("probability_ftle"),
                "Knot probability vs FTLE",
                "FTLE (1/turnover time)",
                "knot probability",
                (Scale::Linear, Scale::Log),
                &curves,
            )?;
            Ok(())
        } else {
            Err("no knotted sample for any flow".to_string())
        };
        w.add("probability_ftle", "Knot probability vs finite-time Lyapunov exponent", format!("Favier Fig. 5. FTLE from Alexakis (2011) where Table I has it ({}); otherwise measured here ({FTLE_TRACERS} tracers, horizon {FTLE_HORIZON} turnover times, largest singular value of the deformation gradient; not Alexakis' definition, so compare trends, not values). {bars}", if referenced.is_empty() { "none here".to_string() } else { referenced.join(", ") }), drawn)?;
    }

    // Knot types by crossing number versus the first numeric sweep key (Fig. 4b).
    let x_key = numeric_keys.first().map(|k| k.as_str());
    let mut crossings: Vec<u32> = points
        .iter()
        .flat_map(|p| p.types.by_crossing.keys().copied())
        .collect();
    crossings.sort_unstable();
    crossings.dedup();
    // One curve only (the one with most knotted samples), so that lines join comparable points.
    let chosen: Vec<usize> = match x_key {
        Some(k) => analysis::curves_along(points, &input.sweep_keys, k)
            .into_iter()
            .max_by_key(|(_, m)| m.iter().map(|&i| points[i].types.knotted).sum::<usize>())
            .map(|(_, m)| m)
            .unwrap_or_default(),
        None => (0..points.len()).collect(),
    };
    let chosen_label = x_key
        .and_then(|k| {
            chosen
                .first()
                .map(|&i| analysis::curve_label(&points[i], &input.sweep_keys, k))
        })
        .unwrap_or_default();
    let x_of = |i: usize| {
        x_key
            .and_then(|k| points[i].coordinate(k))
            .unwrap_or(i as f64)
    };
    let with_knots: Vec<usize> = chosen
        .iter()
        .copied()
        .filter(|&i| points[i].types.knotted > 0)
        .collect();
    let mut lines: Vec<Line> = crossings
        .iter()
        .map(|&c| Line {
            label: format!("{c}_x"),
            points: with_knots
                .iter()
                .map(|&i| (x_of(i), points[i].types.crossing_fraction(c).0))
                .collect(),
        })
        .collect();
    if with_knots.iter().any(|&i| points[i].types.composite > 0) {
        lines.push(Line {
            label: "composite".into(),
            points: with_knots
                .iter()
                .map(|&i| (x_of(i), points[i].types.composite_fraction().0))
                .collect(),
        });
    }
    let drawn = if lines.is_empty() {
        Err("no identified knot".to_string())
    } else {
        plots::line_plot(
            &w.path("knot_crossing"),
            "Knots by crossing number",
            x_key.unwrap_or("point"),
            "fraction of knotted samples",
            (Scale::Linear, Scale::Linear),
            &lines,
            None,
        )?;
        Ok(())
    };
    w.add("knot_crossing", "Fraction of knots by crossing number", format!("Favier Fig. 4b: number of knotted samples with a given crossing number over all knotted samples; composites counted apart.{}", if chosen_label.is_empty() { String::new() } else { format!(" Curve: {chosen_label}.") }), drawn)?;

    // Types within their crossing number, with unknotting numbers (Fig. 4c).
    let type_bars: Vec<Bar> = within
        .iter()
        .map(|t| Bar {
            label: t.name.clone(),
            value: t.fraction,
            error: t.error,
            annotation: t.unknotting.map(|u| u.to_string()),
            group: t.crossings as usize,
        })
        .collect();
    let drawn = if type_bars.is_empty() {
        Err("no identified prime knot".to_string())
    } else {
        plots::bar_chart(
            &w.path("knot_types"),
            "Knot types within their crossing number",
            "fraction within crossing number",
            &type_bars,
        )?;
        Ok(())
    };
    let unknot_note = if unknotting.is_some() {
        "Numbers above the bars: unknotting numbers."
    } else {
        "No unknotting-number table was given to the report."
    };
    w.add(
        "knot_types",
        "Knot types within their crossing number",
        format!("Favier Fig. 4c, pooled over all points; binomial error bars. {unknot_note}"),
        drawn,
    )?;

    let drawn = match unknotting {
        None => Err("no unknotting-number table was given to the report".to_string()),
        Some(f) => {
            let by_u = pooled.by_unknotting(&|n| f(n), 9);
            if by_u.is_empty() {
                Err("no prime knot with at most 9 crossings".to_string())
            } else {
                let bars: Vec<Bar> = by_u
                    .iter()
                    .map(|(u, (fr, er))| Bar {
                        label: u.map_or_else(|| "unknown".into(), |u| format!("u = {u}")),
                        value: *fr,
                        error: *er,
                        annotation: None,
                        group: 0,
                    })
                    .collect();
                plots::bar_chart(
                    &w.path("knot_unknotting"),
                    "Knots by unknotting number",
                    "fraction of prime knots (≤ 9 crossings)",
                    &bars,
                )?;
                Ok(())
            }
        }
    };
    w.add(
        "knot_unknotting",
        "Fraction of knots by unknotting number",
        "Favier Fig. 4c inset: prime knots with at most 9 crossings, pooled over all points."
            .into(),
        drawn,
    )?;

    // Lifetime and size PDFs: the points with the most events (at most 6 curves).
    let mut ranked: Vec<usize> = (0..points.len()).collect();
    ranked.sort_by_key(|&i| std::cmp::Reverse(points[i].lifetimes.complete.len()));
    let lifetime_lines: Vec<Line> = ranked
        .iter()
        .take(6)
        .filter_map(|&i| {
            let pdf = log_binned_pdf(&points[i].lifetimes.complete, 5)?;
            let pts = pdf
                .centres(true)
                .into_iter()
                .zip(pdf.density)
                .filter(|(_, d)| *d > 0.0)
                .collect();
            Some(Line {
                label: points[i].label.clone(),
                points: pts,
            })
        })
        .collect();
    let censored: usize = points.iter().map(|p| p.lifetimes.censored.len()).sum();
    let drawn = if lifetime_lines.is_empty() {
        Err("no knot both appeared and disappeared within a realization".to_string())
    } else {
        plots::line_plot(
            &w.path("knot_lifetimes"),
            "Knot lifetime PDF",
            "lifetime (turnover times)",
            "PDF",
            (Scale::Log, Scale::Log),
            &lifetime_lines,
            None,
        )?;
        Ok(())
    };
    w.add("knot_lifetimes", "PDF of knot lifetimes", format!("Favier Fig. 6b: log-binned PDF of the time from a knot's appearance to its disappearance. {censored} knot(s) present at the start or end of a realization are censored (their lifetime is unknown) and left out."), drawn)?;

    ranked.sort_by_key(|&i| std::cmp::Reverse(points[i].sizes.len()));
    let size_lines: Vec<Line> = ranked
        .iter()
        .take(6)
        .filter_map(|&i| {
            let pdf = engine::stats::lifetimes::linear_pdf(&points[i].sizes, 20)?;
            let pts = pdf.centres(false).into_iter().zip(pdf.density).collect();
            Some(Line {
                label: points[i].label.clone(),
                points: pts,
            })
        })
        .collect();
    let radius = points
        .iter()
        .find_map(|p| p.scene.as_ref().map(|s| s.physics.radius));
    let bound = radius.map(|r| TREFOIL_ROPELENGTH * r);
    let drawn = if size_lines.is_empty() {
        Err("no knotted portion was located".to_string())
    } else {
        plots::line_plot(
            &w.path("knot_sizes"),
            "Knot size PDF",
            "knot size (arc length)",
            "PDF",
            (Scale::Linear, Scale::Linear),
            &size_lines,
            bound.map(|b| (b, "trefoil bound 16.372 r0")),
        )?;
        Ok(())
    };
    w.add("knot_sizes", "PDF of knot sizes", format!("Favier Fig. 7a: arc length of the knotted portion; dashed line: the minimal trefoil length 16.372 r0 = {} quoted by Favier.", opt(bound)), drawn)?;

    let point_label = |r: &RealizationRecord| {
        points
            .iter()
            .find(|p| p.records.iter().any(|x| x.key == r.key))
            .map_or_else(String::new, |p| p.label.clone())
    };
    // Kymograph of the realization with the most knotted samples (Fig. 1b).
    let best = input.records.iter().max_by_key(|r| {
        (0..r.series.len())
            .filter(|&i| r.series.is_knotted(i))
            .count()
    });
    let drawn = match best {
        Some(r)
            if (0..r.series.len()).any(|i| r.series.is_knotted(i) && r.series.start[i] >= 0) =>
        {
            let scene = analysis::scene_of(r);
            let (length, arclength) = match &scene {
                Some(s) => (
                    s.physics.length,
                    engine::fiber::grid_points(
                        s.physics.length,
                        s.numerics.points,
                        s.numerics.grid_clustering,
                    ),
                ),
                None => {
                    let n = r.series.end.iter().copied().max().unwrap_or(1).max(1) as usize + 1;
                    (1.0, (0..n).map(|i| i as f64 / (n - 1) as f64).collect())
                }
            };
            let s_of = |i: i64| arclength.get(i.max(0) as usize).copied().unwrap_or(length);
            let dt = engine::stats::lifetimes::sample_interval(&r.series);
            let spans = kymograph_spans(&r.series, dt, &s_of);
            let t0 = r.series.time.first().copied().unwrap_or(0.0);
            let t1 = r.series.time.last().copied().unwrap_or(1.0) + dt;
            let label = point_label(r);
            let title = format!("Knotted portion, realization {} ({label})", r.realization);
            plots::kymograph(&w.path("kymograph"), &title, (t0, t1), length, &spans)?;
            Ok(())
        }
        _ => Err("no realization has a located knotted portion".to_string()),
    };
    w.add("kymograph", "Knotted portion versus time", "Favier Fig. 1b: arc length along the fiber versus time for the realization with the most knotted samples; red: the knotted portion.".into(), drawn)?;

    // Snapshot conformations, knotted ones first (Figs. 1a, 4a).
    let mut snaps: Vec<(&RealizationRecord, &crate::record::Snapshot)> = input
        .records
        .iter()
        .flat_map(|r| r.snapshots.iter().map(move |s| (r, s)))
        .collect();
    snaps.sort_by_key(|(_, s)| u8::from(s.start < 0));
    let panels: Vec<ConformationPanel> = snaps
        .iter()
        .filter(|(_, s)| s.positions.len() >= 2)
        .take(3)
        .map(|(r, s)| ConformationPanel {
            title: format!(
                "{} at t = {} ({}, #{})",
                s.knot,
                sig(s.time),
                point_label(r),
                r.realization
            ),
            points: s.positions.iter().map(|p| (p[0], p[1])).collect(),
            knotted: (s.start >= 0 && s.end >= s.start)
                .then_some((s.start as usize, s.end as usize)),
        })
        .collect();
    let drawn = if panels.is_empty() {
        Err("no snapshot in the records".to_string())
    } else {
        plots::conformations(
            &w.path("conformations"),
            "Conformations (x-y projection)",
            &panels,
        )?;
        Ok(())
    };
    w.add(
        "conformations",
        "Fiber conformations",
        "Favier Figs. 1a, 4a: projection on the x-y plane; blue: fiber, red: knotted portion."
            .into(),
        drawn,
    )?;
    Ok(())
}

/// Tracers and horizon for the FTLE of each flow in the report (cheap: well under a second
/// per flow; the horizon is long enough for regular flows to fall well below chaotic ones).
const FTLE_TRACERS: usize = 32;
const FTLE_HORIZON: f64 = 50.0;

/// Knotted spans for the kymograph, merged into at most ~2000 time bins so that long runs do
/// not make huge SVG files (a bin spans the union of its samples' knotted portions).
fn kymograph_spans(
    series: &engine::stats::KnotSeries,
    dt: f64,
    s_of: &dyn Fn(i64) -> f64,
) -> Vec<KnottedSpan> {
    let located: Vec<usize> = (0..series.len())
        .filter(|&i| series.is_knotted(i) && series.start[i] >= 0)
        .collect();
    const MAX_SPANS: usize = 2000;
    if located.len() <= MAX_SPANS {
        return located
            .iter()
            .map(|&i| KnottedSpan {
                time: series.time[i],
                duration: dt,
                s_start: s_of(series.start[i]),
                s_end: s_of(series.end[i]),
            })
            .collect();
    }
    let t0 = series.time[0];
    let t1 = series.time[series.len() - 1] + dt;
    let width = (t1 - t0) / MAX_SPANS as f64;
    let mut bins: Vec<Option<(f64, f64)>> = vec![None; MAX_SPANS];
    for &i in &located {
        let b = (((series.time[i] - t0) / width) as usize).min(MAX_SPANS - 1);
        let (a, e) = (s_of(series.start[i]), s_of(series.end[i]));
        bins[b] = Some(bins[b].map_or((a, e), |(x, y)| (x.min(a), y.max(e))));
    }
    bins.iter()
        .enumerate()
        .filter_map(|(b, span)| {
            span.map(|(a, e)| KnottedSpan {
                time: t0 + b as f64 * width,
                duration: width,
                s_start: a,
                s_end: e,
            })
        })
        .collect()
}

/// Points of the fitted curve for `label`, spanning the fitted range.
fn fit_line(
    fits: &[CurveFit],
    model: FitModel,
    label: &str,
    xs: &[f64],
) -> Option<Vec<(f64, f64)>> {
    let f = fits.iter().find(|f| f.model == model && f.curve == label)?;
    let fit = f.outcome.as_ref().ok()?;
    let lo = fit
        .x_used
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .min(xs.iter().copied().fold(f64::INFINITY, f64::min));
    let hi = fit.x_used.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lo = match model {
        FitModel::GammaExponential => fit.x_used.iter().copied().fold(f64::INFINITY, f64::min),
        FitModel::LengthPowerLaw => lo.max(fit.params[1]),
    };
    Some(
        (0..=80)
            .map(|k| {
                let x = lo + (hi - lo) * k as f64 / 80.0;
                (x, model.evaluate(&fit.params, x))
            })
            .collect(),
    )
}
