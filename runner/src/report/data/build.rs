//! The report data built from its input: per-point rows, fits, types, lifetimes, composites,
//! provenance.

use super::text::scale_note;
use super::*;
use crate::record::Outcome;
use crate::report::analysis::{CurveFit, PointStats};
use crate::report::ReportInput;
use engine::stats::{FitError, FitModel, KnotTypeCounts, Verdict, TREFOIL_ROPELENGTH};

pub(super) fn is_composite(k: &engine::stats::SampleKnot) -> bool {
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

/// How a point's 95 % interval was found, in words.
fn interval_method_text(m: &engine::stats::IntervalMethod) -> String {
    use engine::stats::IntervalMethod;
    match m {
        IntervalMethod::Realizations { dof } => {
            format!("t ({dof} dof) between realizations, or episodes' Poisson if wider")
        }
        IntervalMethod::Runs => "episodes' Poisson".into(),
        IntervalMethod::RuleOfThree { effective_samples } => format!(
            "rule of three on n_eff = {}",
            crate::format::sig(*effective_samples)
        ),
        IntervalMethod::Empty => "no samples".into(),
    }
}

pub(super) fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

pub(super) fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

pub(super) fn median(v: &mut [f64]) -> Option<f64> {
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

/// The report's tables (figures are added by the caller once drawn). Long because it is the
/// one place that fills every field of [`ReportData`]: a struct literal, one line per field.
pub fn build(
    input: &ReportInput,
    points: &[PointStats],
    fits: &[CurveFit],
    within: &[engine::stats::knot_types::TypeFraction],
    figure_types: Option<(usize, &[engine::stats::knot_types::TypeFraction])>,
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
    let analysed = total_samples as f64 / per_time;
    let health_rows = crate::report::health::rows(
        points,
        input.duration,
        |p| input.transient_at(&p.point),
        input.samples_per_time,
    );
    let cpu: f64 = input.records.iter().map(|r| r.wall_seconds).sum();
    let mut cache_keys: Vec<String> = input.records.iter().map(|r| r.key.clone()).collect();
    cache_keys.sort();

    let probability_rows = points
        .iter()
        .map(|p| probability_row(p, per_time))
        .collect();

    let (crossing_columns, crossing_rows) = crossing_table(points);

    let (type_rows, type_cut) = type_table(points, within, figure_types);

    let lifetime_rows = points.iter().map(lifetime_row).collect();
    let size_rows = points.iter().map(size_row).collect();

    let series: Vec<&engine::stats::KnotSeries> = input.records.iter().map(|r| &r.series).collect();
    let classification = crate::report::favier::classification::classify(&series);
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
        later_transients: super::text::later_transients(input, points),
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
        analysed_time: analysed,
        simulated_time: health_rows.iter().map(|h| h.simulated).sum(),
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
        targets: target_rows(input),
        elsewhere: input
            .elsewhere
            .iter()
            .map(|e| ElsewhereRow {
                point: crate::report::analysis::point_label(&e.coords, &input.sweep_keys),
                held: e.clone(),
            })
            .collect(),
        stationarity_rows: points.iter().filter_map(stationarity_row).collect(),
        health_rows,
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
        fit_ranges: input
            .settings
            .fit_range
            .iter()
            .map(|(key, [lo, hi])| format!("{key} from {lo} to {hi}"))
            .collect(),
        joint_rows: joint_table(fits),
        claims: crate::report::favier::statements::claims(points, &input.sweep_keys, &input.ftle),
        claims_left_out: points
            .iter()
            .filter(|p| !crate::report::favier::statements::supports_claims(p))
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
        ftle_rows: ftle_rows(input),
        ftle_ranking: if input.ftle.len() > 1 {
            crate::ftle::ranking_check(&input.ftle)
        } else {
            Vec::new()
        },
        figures: Vec::new(),
    }
}

/// One point's row of the probability table; what was not measured is `None` with the reason.
/// The target table's rows (none for a plan without a target).
fn target_rows(input: &ReportInput) -> Vec<TargetRow> {
    use crate::format::sig;
    input
        .targets
        .iter()
        .map(|t| TargetRow {
            point: crate::report::analysis::point_label(&t.point, &input.sweep_keys),
            relative_error_target: t.relative_error_target,
            max_turnover_times: t.max_turnover_times,
            standing: match t.standing {
                crate::target::Standing::Met => "met".into(),
                crate::target::Standing::BudgetSpent => "budget spent".into(),
                crate::target::Standing::Running => format!("round {} running", t.rounds),
            },
            rounds: t.rounds,
            realizations: t.realizations,
            duration: t.duration,
            turnover_times: t.turnover_times,
            p: match (t.upper_bound_95, t.p, t.interval_95) {
                (Some(bound), _, _) => format!("no knot: < {} (95 % upper bound)", sig(bound)),
                (None, Some(p), Some([low, high])) => {
                    format!("{} [{}, {}]", sig(p), sig(low), sig(high))
                }
                _ => "—".into(),
            },
            relative_error: t.relative_error,
        })
        .collect()
}

/// A point's early third against the rest of its analysed samples; none without enough to
/// compare (fewer than 3 realizations, or no knot).
fn stationarity_row(p: &PointStats) -> Option<StationarityRow> {
    let indicators: Vec<Vec<bool>> = p
        .series()
        .iter()
        .map(|s| (0..s.len()).map(|i| s.is_knotted(i)).collect())
        .collect();
    let e = engine::stats::early_against_late(&indicators)?;
    Some(StationarityRow {
        point: p.label.clone(),
        realizations: e.realizations,
        early: e.early,
        late: e.late,
        difference: e.difference,
        half_width_95: e.half_width_95,
        verdict: match e.drift() {
            engine::stats::Drift::EarlyLow => "**early P low**: a longer transient is needed",
            engine::stats::Drift::EarlyHigh => "**early P high**",
            engine::stats::Drift::None => "no significant difference",
        },
    })
}

fn probability_row(p: &PointStats, per_time: f64) -> ProbabilityRow {
    let e = &p.estimate;
    let measured = e.correlation();
    let (low, high) = e.interval_95();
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
        tau: measured
            .as_ref()
            .ok()
            .map(|c| c.autocorrelation_time / per_time),
        n_eff: measured.as_ref().ok().map(|c| c.effective_samples),
        honest: measured.as_ref().ok().map(|c| c.honest_error),
        method: if measured.is_ok() {
            e.honest_error_method().to_string()
        } else {
            "—".into()
        },
        ratio: measured
            .as_ref()
            .ok()
            .filter(|_| e.binomial_error > 0.0)
            .map(|c| c.honest_error / e.binomial_error),
        not_measured: measured.err().map(|why| why.to_string()),
        p_corrected: finite(e.interval.p),
        interval_95: (low.is_finite() && high.is_finite()).then_some([low, high]),
        interval_method: interval_method_text(&e.interval.method),
        start_bias: e.interval.start_bias.map(|b| b.to_string()),
        upper_95: e.upper_bound_95_correlated(),
    }
}

/// Every crossing number seen at any point, ascending.
pub fn crossing_numbers(points: &[PointStats]) -> Vec<u32> {
    let mut crossings: Vec<u32> = points
        .iter()
        .flat_map(|p| p.types.by_crossing.keys().copied())
        .collect();
    crossings.sort_unstable();
    crossings.dedup();
    crossings
}

/// Knot types by crossing number, per point: the column names and a row per point.
fn crossing_table(points: &[PointStats]) -> (Vec<String>, Vec<CellsRow>) {
    let crossings = crossing_numbers(points);
    let mut crossing_columns: Vec<String> = crossings.iter().map(|c| format!("{c}_x")).collect();
    crossing_columns.push("composite".into());
    let rows = points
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
    (crossing_columns, rows)
}

/// The knot-type table and what the Fig. 3c figure draws of it.
fn type_table(
    points: &[PointStats],
    within: &[engine::stats::knot_types::TypeFraction],
    figure_types: Option<(usize, &[engine::stats::knot_types::TypeFraction])>,
) -> (Vec<TypeRow>, TypeCut) {
    // The figure draws one point's types (Fig. 3c): the cut describes those, and a pooled row
    // is `drawn` when the figure has a bar of its type.
    let (figure_point, figure_within) = figure_types.unwrap_or((0, &[]));
    let figure_drawn = drawn_types(figure_within);
    let bar_of = |name: &str| {
        figure_within
            .iter()
            .zip(&figure_drawn)
            .any(|(t, &d)| d && t.name == name)
    };
    let type_rows: Vec<TypeRow> = within
        .iter()
        .map(|t| TypeRow {
            name: t.name.clone(),
            crossings: t.crossings,
            count: t.count,
            fraction: t.fraction,
            unknotting: t.unknotting,
            drawn: bar_of(&t.name),
        })
        .collect();
    let pooled_in_figure = figure_within.iter().zip(&figure_drawn).filter(|(_, &d)| !d);
    let type_cut = TypeCut {
        point: figure_types.map_or_else(String::new, |_| points[figure_point].label.clone()),
        types: figure_within.len(),
        drawn: figure_drawn.iter().filter(|&&d| d).count(),
        pooled: pooled_in_figure.clone().count(),
        pooled_samples: pooled_in_figure.map(|(t, _)| t.count).sum(),
    };
    (type_rows, type_cut)
}

/// One point's knot lifetimes: events, complete and censored, mean and median.
fn lifetime_row(p: &PointStats) -> LifetimeRow {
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
}

/// One point's located knot sizes beside the ideal trefoil's bound.
fn size_row(p: &PointStats) -> SizeRow {
    SizeRow {
        point: p.label.clone(),
        located: p.sizes.len(),
        mean: mean(&p.sizes),
        smallest: finite(p.sizes.iter().copied().fold(f64::NAN, f64::min)),
        trefoil_bound: p
            .scene
            .as_ref()
            .map(|s| TREFOIL_ROPELENGTH * 2.0 * s.physics.radius),
    }
}

/// The FTLE table: every flow's mean at each horizon.
fn ftle_rows(input: &ReportInput) -> Vec<FtleRow> {
    input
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
        .collect()
}

pub(super) fn provenance(input: &ReportInput, points: &[PointStats]) -> Provenance {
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

pub(super) fn fit_table(fits: &[CurveFit]) -> Vec<FitRow> {
    let mut rows = Vec::new();
    for f in fits {
        match &f.outcome {
            Ok(fit) => rows.extend(
                f.model
                    .parameter_names()
                    .iter()
                    .enumerate()
                    .map(|(k, name)| parameter_row(f, fit, k, name)),
            ),
            Err(e) => rows.push(refused_row(f, e)),
        }
    }
    rows
}

/// The joint test of the paper's values on each fitted curve that has one.
pub(super) fn joint_table(fits: &[CurveFit]) -> Vec<JointRow> {
    fits.iter()
        .filter_map(|f| {
            let joint = f.joint.as_ref()?;
            let fit = f.outcome.as_ref().ok()?;
            let names = f.model.parameter_names();
            let printed: Vec<String> = f
                .paper
                .iter()
                .flatten()
                .filter(|v| names.contains(&v.parameter))
                .map(|v| format!("{} = {}", symbol(v.parameter), v.printed))
                .collect();
            let base = JointRow {
                curve: f.curve.clone(),
                law: law_text(f.model).into(),
                tested: printed.join(", "),
                amplitude: None,
                statistic: None,
                p_value: None,
                replicates: 0,
                pinned: 0,
                refused: String::new(),
                verdict: String::new(),
            };
            Some(match joint {
                Err(e) => JointRow {
                    refused: refusal_sentence(e),
                    verdict: "not compared".into(),
                    ..base
                },
                Ok(t) => {
                    let tested: Vec<usize> = (0..names.len())
                        .filter(|&k| t.tested.iter().any(|n| n == names[k]))
                        .collect();
                    let verdict = if t.rejects() {
                        Verdict::Inconsistent
                    } else if tested.iter().all(|&k| fit.constrains(k)) {
                        Verdict::Consistent
                    } else {
                        Verdict::Unconstrained
                    };
                    JointRow {
                        amplitude: (tested.len() < names.len()).then(|| t.params[0]),
                        statistic: Some(t.statistic),
                        p_value: Some(t.p_value),
                        replicates: t.replicates,
                        pinned: t.pinned,
                        verdict: verdict.as_str().into(),
                        ..base
                    }
                }
            })
        })
        .collect()
}

/// The paper column of a parameter the paper does not quote: the amplitude of the length law,
/// fitted with λc and δ held at the paper's, else a dash.
fn amplitude_note(f: &CurveFit, k: usize) -> String {
    match (&f.paper_params, f.model) {
        (Some(p), FitModel::LengthPowerLaw) if k == 0 => format!(
            "not quoted; {} with λc and δ held at the paper's",
            crate::format::sig(p[0])
        ),
        _ => "—".into(),
    }
}

/// The row of parameter k (`name`) of a fit, against the paper's value where it quotes one.
fn parameter_row(f: &CurveFit, fit: &engine::stats::fit::Fit, k: usize, name: &str) -> FitRow {
    let (l68, h68) = fit.interval_68[k];
    let (l95, h95) = fit.interval_95[k];
    let verdict_on = |published: f64| fit.verdict(k, published);
    let unconstrained = !fit.constrains(k);
    // Another parameter pushed against its bound holds this one's interval with it.
    let limited_by = fit
        .bound_limited()
        .filter(|&j| j != k && !fit.at_bound[k])
        .map_or_else(String::new, |j| f.model.parameter_names()[j].to_string());
    let q = f
        .paper
        .iter()
        .flatten()
        .find(|v| v.parameter == name)
        .copied();
    FitRow {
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
        limited_by,
        paper: q.map(|v| v.value),
        paper_printed: q.map_or_else(|| amplitude_note(f, k), |v| v.printed.into()),
        paper_source: q.map_or_else(String::new, |v| v.source.into()),
        verdict: q.map_or_else(String::new, |v| verdict_on(v.value).as_str().into()),
        chi2_dof: (fit.dof > 0).then(|| fit.chi2 / fit.dof as f64),
        points: fit.x_used.len(),
    }
}

/// The one row of a refused fit: why, and the paper's values uncompared.
fn refused_row(f: &CurveFit, e: &FitError) -> FitRow {
    let paper = f.paper.clone().unwrap_or_default();
    FitRow {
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
        limited_by: String::new(),
        paper: None,
        paper_printed: if paper.is_empty() {
            "—".into()
        } else {
            let mut text: Vec<String> = paper
                .iter()
                .map(|v| format!("{} = {}", symbol(v.parameter), v.printed))
                .collect();
            if f.paper_params.is_some() && f.model == FitModel::LengthPowerLaw {
                text.push(amplitude_note(f, 0).replace("not quoted; ", "A = "));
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
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use engine::stats::fit::{Fit, JointTest};

    fn curve(lambda_c_95: (f64, f64), joint: Result<JointTest, FitError>) -> CurveFit {
        let model = FitModel::LengthPowerLaw;
        CurveFit {
            model,
            curve: "flow = L7".into(),
            flow: "L7".into(),
            contact: true,
            members: vec![0; 8],
            outcome: Ok(Fit {
                model,
                params: vec![1e-3, 2.3, 2.9],
                std_errors: vec![1e-4, 0.1, 0.2],
                interval_68: vec![(9e-4, 1.1e-3), lambda_c_95, (2.7, 3.1)],
                interval_95: vec![(8e-4, 1.2e-3), lambda_c_95, (2.5, 3.3)],
                chi2: 4.0,
                dof: 5,
                x_used: vec![3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 14.0],
                bootstrap_converged: 200,
                upper_bounds: vec![None, Some(3.0), None],
                at_bound: vec![false; 3],
                condition: 10.0,
            }),
            paper: crate::report::analysis::paper_values(model, "L7", true),
            paper_params: None,
            joint: Some(joint),
        }
    }

    fn tested(p_value: f64) -> Result<JointTest, FitError> {
        Ok(JointTest {
            tested: vec!["lambda_c".into(), "delta".into()],
            params: vec![4e-4, 2.1, 2.9],
            statistic: 1.0,
            p_value,
            replicates: 200,
            pinned: 20,
        })
    }

    /// Rejection is a verdict whatever the marginals; agreement needs every tested parameter
    /// constrained, and none is when λc's interval reaches its bound.
    #[test]
    fn the_joint_verdict_rejects_on_p_and_agrees_only_where_the_fit_constrains() {
        let verdict = |c: CurveFit| joint_table(&[c])[0].verdict.clone();
        assert_eq!(verdict(curve((2.1, 2.5), tested(0.3))), "consistent");
        assert_eq!(verdict(curve((2.1, 2.5), tested(0.01))), "inconsistent");
        assert_eq!(verdict(curve((1.2, 3.0), tested(0.3))), "unconstrained");
        assert_eq!(verdict(curve((1.2, 3.0), tested(0.01))), "inconsistent");
        let refused = joint_table(&[curve(
            (2.1, 2.5),
            Err(FitError::TooThin("4 point(s) with knots".into())),
        )]);
        assert_eq!(refused[0].verdict, "not compared");
        assert!(
            refused[0].refused.contains("4 point(s)"),
            "{}",
            refused[0].refused
        );
        let row = &joint_table(&[curve((2.1, 2.5), tested(0.3))])[0];
        assert_eq!(row.tested, "λc = 2.1, δ = 2.9");
        assert_eq!(row.amplitude, Some(4e-4));
        // The marginal rows: δ loses its verdict with λc against the bound, and says why.
        let rows = fit_table(&[curve((1.2, 3.0), tested(0.3))]);
        let delta = rows.iter().find(|r| r.parameter == "delta").unwrap();
        assert_eq!(delta.verdict, "unconstrained");
        assert_eq!(delta.limited_by, "lambda_c");
    }
}
