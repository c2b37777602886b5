//! Statistics against synthetic data with known answers.
#![allow(clippy::needless_range_loop)] // parameters are indexed k = 0, 1, 2 in every array

use engine::stats::fit::{fit_once, levenberg_marquardt};
use engine::stats::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[path = "../../examples/synthetic/mod.rs"]
mod synthetic;
use synthetic::{realization_counts, telegraph};

fn series_of(indicator: &[bool], dt: f64) -> KnotSeries {
    let mut s = KnotSeries::new();
    for (i, &k) in indicator.iter().enumerate() {
        if k {
            s.push(i as f64 * dt, &"3_1".parse().unwrap(), Some((0, 10, 1.0)));
        } else {
            s.push(i as f64 * dt, &engine::knot::KnotName::Unknot, None);
        }
    }
    s
}

#[test]
fn honest_error_exceeds_binomial_on_correlated_series_and_matches_the_true_spread() {
    let (p, rate) = (0.3, 0.02); // τ_int = 99 samples
    let tau_exact = (2.0 - rate) / rate;
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let mut estimates = Vec::new();
    for _ in 0..60 {
        let data: Vec<Vec<bool>> = (0..12)
            .map(|_| telegraph(&mut rng, 4000, p, rate))
            .collect();
        estimates.push(probability_from_indicators(&data));
    }
    let ps: Vec<f64> = estimates.iter().map(|e| e.p).collect();
    let mean_p = ps.iter().sum::<f64>() / ps.len() as f64;
    let true_spread =
        (ps.iter().map(|x| (x - mean_p).powi(2)).sum::<f64>() / (ps.len() - 1) as f64).sqrt();
    let avg = |f: &dyn Fn(&ProbabilityEstimate) -> f64| {
        estimates.iter().map(f).sum::<f64>() / estimates.len() as f64
    };
    let binomial = avg(&|e| e.binomial_error);
    let between = avg(&|e| e.between_realizations_error.unwrap());
    let batch = avg(&|e| e.batch_means_error.unwrap());
    let tau = avg(&|e| e.autocorrelation_time);
    println!("spread {true_spread:.5}, binomial {binomial:.5}, between {between:.5}, batch {batch:.5}, τ {tau:.1} (exact {tau_exact:.1})");
    // Expected ratio √τ ≈ 10.
    assert!(between > 5.0 * binomial && batch > 5.0 * binomial);
    // The honest estimates match the spread of p over independent data sets (60 sets: the
    // spread itself is known to ~10 %, each error bar to a few %).
    for (name, e) in [("between", between), ("batch", batch)] {
        assert!(
            (e / true_spread - 1.0).abs() < 0.3,
            "{name}: {e} vs true {true_spread}"
        );
    }
    assert!(
        (tau / tau_exact - 1.0).abs() < 0.3,
        "τ {tau} vs {tau_exact}"
    );
    assert!(estimates
        .iter()
        .all(|e| e.honest_error() > 3.0 * e.binomial_error));
    // With 12 realizations and batch means both available, the larger of the two is used.
    for e in &estimates {
        let (a, b) = (
            e.between_realizations_error.unwrap(),
            e.batch_means_error.unwrap(),
        );
        assert_eq!(e.honest_error(), a.max(b));
        let expected = if a >= b {
            "between realizations"
        } else {
            "batch means"
        };
        assert_eq!(e.honest_error_method(), expected);
    }
}

#[test]
fn honest_error_equals_binomial_on_independent_samples() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut ratios = Vec::new();
    let mut taus = Vec::new();
    // Compare variances (unbiased), not standard errors (biased low by √ for few realizations).
    for _ in 0..80 {
        let data: Vec<Vec<bool>> = (0..10)
            .map(|_| (0..2000).map(|_| rng.gen::<f64>() < 0.2).collect())
            .collect();
        let e = probability_from_indicators(&data);
        let var = |x: f64| (x / e.binomial_error).powi(2);
        ratios.push((
            var(e.between_realizations_error.unwrap()),
            var(e.batch_means_error.unwrap()),
        ));
        taus.push(e.autocorrelation_time);
    }
    let n = ratios.len() as f64;
    let between = ratios.iter().map(|r| r.0).sum::<f64>() / n;
    let batch = ratios.iter().map(|r| r.1).sum::<f64>() / n;
    let tau = taus.iter().sum::<f64>() / n;
    println!(
        "variance ratios: between/binomial {between:.3}, batch/binomial {batch:.3}, τ {tau:.3}"
    );
    // 80 sets × 9 degrees of freedom: the mean ratio is known to ±0.05 (1σ).
    assert!((between - 1.0).abs() < 0.15, "{between}");
    assert!((batch - 1.0).abs() < 0.15, "{batch}");
    assert!((tau - 1.0).abs() < 0.25, "{tau}");
}

#[test]
fn probability_of_knot_series_counts_knotted_samples() {
    let a = series_of(&[false, true, true, false], 0.25);
    let b = series_of(&[false, false, false, false, true, false], 0.25);
    let e = knot_probability(&[&a, &b]);
    assert_eq!((e.samples, e.knotted, e.realizations), (10, 3, 2));
    assert!((e.p - 0.3).abs() < 1e-15);
    assert!((e.binomial_error - (0.3f64 * 0.7 / 10.0).sqrt()).abs() < 1e-15);
    // Ratio estimator: f = (0.5, 1/6), n = (4, 6): √(2 · ((2 − 1.2)² + (1 − 1.8)²)) / 10.
    let expected = (2.0f64 * (0.64 + 0.64)).sqrt() / 10.0;
    assert!((e.between_realizations_error.unwrap() - expected).abs() < 1e-12);
    let empty = knot_probability(&[]);
    assert!(empty.p.is_nan() && empty.samples == 0);
}

#[test]
fn lm_recovers_exact_parameters_from_noiseless_data() {
    let x: Vec<f64> = (1..=8).map(|k| k as f64 * 1e-3).collect();
    let model = FitModel::GammaExponential;
    let truth = [2.6e-3, 9.6e4];
    let y: Vec<f64> = x.iter().map(|&g| model.evaluate(&truth, g)).collect();
    let sigma: Vec<f64> = y.iter().map(|v| 0.1 * v).collect();
    let fit = fit_once(model, &x, &y, &sigma).unwrap();
    for k in 0..2 {
        assert!(
            (fit.params[k] / truth[k] - 1.0).abs() < 1e-6,
            "{:?}",
            fit.params
        );
    }
    let model = FitModel::LengthPowerLaw;
    let truth = [6e-5, 2.1, 2.9];
    let x: Vec<f64> = (0..10).map(|k| 3.0 + k as f64).collect();
    let y: Vec<f64> = x.iter().map(|&l| model.evaluate(&truth, l)).collect();
    let sigma: Vec<f64> = y.iter().map(|v| 0.1 * v).collect();
    let fit = fit_once(model, &x, &y, &sigma).unwrap();
    for k in 0..3 {
        assert!(
            (fit.params[k] / truth[k] - 1.0).abs() < 1e-5,
            "{:?}",
            fit.params
        );
    }
    // A plain LM use: a line through exact points.
    let line = |t: &[f64], x: f64| t[0] + t[1] * x;
    let r = levenberg_marquardt(
        &line,
        &[0.0, 1.0, 2.0],
        &[1.0, 3.0, 5.0],
        &[1.0; 3],
        &[0.0, 0.0],
    )
    .unwrap();
    assert!((r.params[0] - 1.0).abs() < 1e-8 && (r.params[1] - 2.0).abs() < 1e-8);
    // Covariance of a 3-point unweighted line: Var(slope) = 1 / Σ(x − x̄)² = 1/2.
    assert!((r.covariance[1][1] - 0.5).abs() < 1e-6);
}

/// Per-realization telegraph data at each x for probability law `p_of`.
fn synthetic_points(
    rng: &mut ChaCha8Rng,
    xs: &[f64],
    p_of: &dyn Fn(f64) -> f64,
    realizations: usize,
    samples: usize,
) -> Vec<FitPoint> {
    xs.iter()
        .map(|&x| {
            let p = p_of(x);
            let data: Vec<Vec<bool>> = (0..realizations)
                .map(|_| telegraph(rng, samples, p, 0.2))
                .collect();
            fit_point(x, &data)
        })
        .collect()
}

/// The fit's view of one point's knotted indicators, one series per realization.
fn fit_point(x: f64, data: &[Vec<bool>]) -> FitPoint {
    FitPoint {
        x,
        sigma: probability_from_indicators(data).fit_sigma(),
        realizations: realization_counts(data),
    }
}

#[test]
fn gamma_fit_recovers_known_parameters_within_its_intervals() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let truth = [2.6e-3, 9.6e4];
    let model = FitModel::GammaExponential;
    // A low-Γ point off the law, left out by the caller (the runner's `report.fit_range`).
    let xs = [5e-4, 1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3];
    let law = |g: f64| {
        if g < 1e-3 {
            1e-4
        } else {
            model.evaluate(&truth, g)
        }
    };
    let mut points = synthetic_points(&mut rng, &xs, &law, 16, 40_000);
    points.retain(|p| p.x >= 1e-3);
    let fit = fit_points(model, &points, &FitGuard::default(), 5).unwrap();
    println!("{fit:?}");
    assert_eq!(fit.x_used.len(), 6);
    assert!(fit.bootstrap_converged > 150);
    for k in 0..2 {
        let (lo, hi) = fit.interval_95[k];
        assert!(
            lo <= truth[k] && truth[k] <= hi,
            "param {k}: {} not in [{lo}, {hi}]",
            truth[k]
        );
        // The interval is informative: narrower than the value itself.
        assert!(
            hi - lo < 0.5 * truth[k],
            "param {k}: interval [{lo}, {hi}] too wide"
        );
    }
}

#[test]
fn power_law_fit_recovers_known_parameters_within_its_intervals() {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let truth = [6e-5, 2.1, 2.9];
    let model = FitModel::LengthPowerLaw;
    let xs = [2.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0];
    let points = synthetic_points(&mut rng, &xs, &|l| model.evaluate(&truth, l), 16, 20_000);
    let fit = fit_points(model, &points, &FitGuard::default(), 6).unwrap();
    println!("{fit:?}");
    for k in 0..3 {
        let (lo, hi) = fit.interval_95[k];
        assert!(
            lo <= truth[k] && truth[k] <= hi,
            "param {k}: {} not in [{lo}, {hi}]",
            truth[k]
        );
    }
    let (lo, hi) = fit.interval_95[1];
    assert!(hi - lo < 1.5, "λc interval [{lo}, {hi}] is uninformative");
    // Away from its bound, λc leaves δ's verdict to δ's interval.
    assert_eq!(fit.bound_limited(), None);
    assert!(fit.constrains(2));
    assert_eq!(fit.verdict(2, truth[2]), Verdict::Consistent);
    assert_eq!(fit.verdict(2, 2.0 * truth[2]), Verdict::Inconsistent);
}

#[test]
fn thin_statistics_are_refused_not_fitted() {
    let counts = |k: usize| {
        vec![RealizationCounts {
            samples: 1000,
            knotted: k,
            events: k.min(1),
        }]
    };
    let points: Vec<FitPoint> = [0.0, 0.0, 3.0, 5.0]
        .iter()
        .zip([1e-3, 2e-3, 3e-3, 4e-3])
        .map(|(&k, x)| FitPoint {
            x,
            sigma: 1e-3,
            realizations: counts(k as usize),
        })
        .collect();
    // Only two points carry knots (P peaks at the last one for the Γ law anyway).
    match fit_points(FitModel::LengthPowerLaw, &points, &FitGuard::default(), 1) {
        Err(FitError::TooThin(reason)) => {
            assert!(reason.contains("2 point(s) with knots"), "{reason}")
        }
        other => panic!("expected TooThin, got {other:?}"),
    }
    // Enough points but too few events.
    let points: Vec<FitPoint> = (1..=5)
        .map(|i| FitPoint {
            x: 2.0 + i as f64,
            sigma: 1e-3,
            realizations: counts(i),
        })
        .collect();
    match fit_points(FitModel::LengthPowerLaw, &points, &FitGuard::default(), 1) {
        Err(FitError::TooThin(reason)) => {
            assert!(reason.contains("5 knotting event(s)"), "{reason}")
        }
        other => panic!("expected TooThin, got {other:?}"),
    }
}

#[test]
fn knot_type_fractions_by_crossing_within_crossing_and_by_unknotting() {
    let mut s = KnotSeries::new();
    // 10 knotted samples: 4× 3_1 (both chiralities), 2× 5_1, 1× 5_2, 2× composite, 1 unreadable.
    for (i, name) in [
        "0_1", "+3_1", "-3_1", "3_1", "3_1", "5_1", "5_1", "5_2", "3_1#3_1", "3_1#4_1", "?", "0_1",
    ]
    .iter()
    .enumerate()
    {
        match name.parse::<SampleKnot>().unwrap() {
            SampleKnot::Knot(k) => s.push(i as f64, &k, None),
            SampleKnot::AnalysisFailed => s.push_failed(i as f64),
        }
    }
    let c = KnotTypeCounts::from_series(&[&s]);
    assert_eq!(c.knotted, 10);
    assert_eq!(c.composite, 2);
    assert_eq!(c.unreadable, 1);
    assert_eq!(c.by_crossing.get(&3), Some(&4));
    assert_eq!(
        c.by_crossing.get(&4),
        None,
        "composites are not counted under a crossing number"
    );
    let (f, e) = c.crossing_fraction(5);
    assert!((f - 0.3).abs() < 1e-15 && (e - (0.3f64 * 0.7 / 10.0).sqrt()).abs() < 1e-15);
    assert!((c.composite_fraction().0 - 0.2).abs() < 1e-15);

    let table = |name: &str| match name {
        "3_1" | "5_2" => Some(1),
        "5_1" => Some(2),
        _ => None,
    };
    let within = c.within_crossing(&table);
    let names: Vec<&str> = within.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(names, ["3_1", "5_1", "5_2"]);
    assert!((within[0].fraction - 1.0).abs() < 1e-15);
    assert!((within[1].fraction - 2.0 / 3.0).abs() < 1e-15 && within[1].unknotting == Some(2));
    let by_u = c.by_unknotting(&table, 9);
    assert!((by_u[&Some(1)].0 - 5.0 / 7.0).abs() < 1e-15);
    assert!((by_u[&Some(2)].0 - 2.0 / 7.0).abs() < 1e-15);
    assert!(!by_u.contains_key(&None));
}

#[test]
fn lifetimes_split_complete_and_censored_runs() {
    // dt = 0.5: runs at [1,2] (complete, 1.0), [5] (complete, 0.5), [0] and [8,9] censored.
    let s = series_of(
        &[
            true, false, true, true, false, true, false, false, true, true,
        ],
        0.5,
    );
    let l = Lifetimes::from_series(&s);
    assert_eq!(l.complete, vec![1.0, 0.5]);
    assert_eq!(l.censored, vec![0.5, 1.0]);
    assert_eq!(l.events(), 4);
    assert_eq!(knot_events(&s), 4);
    assert_eq!(knot_sizes(&[&s]).len(), 6);
}

#[test]
fn log_binned_pdf_integrates_to_one_and_follows_an_exponential_law() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let values: Vec<f64> = (0..200_000)
        .map(|_| -(1.0 - rng.gen::<f64>()).ln())
        .collect();
    let pdf = log_binned_pdf(&values, 5).unwrap();
    let integral: f64 = pdf
        .density
        .iter()
        .zip(pdf.edges.windows(2))
        .map(|(d, w)| d * (w[1] - w[0]))
        .sum();
    assert!((integral - 1.0).abs() < 1e-12);
    assert_eq!(pdf.total, values.len());
    // Bins with ≥ 1000 counts: density within 5 % of the bin average of e^{−t}.
    for (k, w) in pdf.edges.windows(2).enumerate() {
        if pdf.counts[k] >= 1000 {
            let exact = ((-w[0]).exp() - (-w[1]).exp()) / (w[1] - w[0]);
            assert!(
                (pdf.density[k] / exact - 1.0).abs() < 0.05,
                "bin {k}: {} vs {exact}",
                pdf.density[k]
            );
        }
    }
    assert!(log_binned_pdf(&[0.0, -1.0], 5).is_none());
}

#[test]
fn bootstrap_intervals_cover_the_truth_at_about_their_nominal_rate() {
    // Sixty independent synthetic sweeps of 6 points × 12 realizations. Measured coverage of β
    // by the 95 % interval is about 90 % (percentile bootstrap over only 12 realizations runs
    // slightly narrow); we require ≥ 80 % (48/60), which a calibrated interval fails with
    // probability < 1e-6, and a 68 % interval that covers neither almost never nor always.
    let truth = [2.6e-3, 9.6e4];
    let model = FitModel::GammaExponential;
    let xs = [1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3];
    let (mut in95, mut in68) = (0, 0);
    let runs = 60;
    for seed in 0..runs {
        let mut rng = ChaCha8Rng::seed_from_u64(1000 + seed);
        let points = synthetic_points(&mut rng, &xs, &|g| model.evaluate(&truth, g), 12, 30_000);
        let guard = FitGuard {
            bootstrap: 100,
            ..FitGuard::default()
        };
        let fit = fit_points(model, &points, &guard, seed).unwrap();
        let (lo, hi) = fit.interval_95[1];
        in95 += usize::from(lo <= truth[1] && truth[1] <= hi);
        let (lo, hi) = fit.interval_68[1];
        in68 += usize::from(lo <= truth[1] && truth[1] <= hi);
    }
    println!("β covered: 95 % interval {in95}/{runs}, 68 % interval {in68}/{runs}");
    assert!(in95 >= 48, "95 % interval covered β in {in95}/{runs}");
    assert!(
        (28..=52).contains(&in68),
        "68 % interval covered β in {in68}/{runs}"
    );
}

/// On noisy data (10 % scatter, fixed seed) the fit stops at a minimum of χ² that it reports
/// truthfully: χ² recomputed from the parameters equals the one returned, moving any parameter
/// by a tenth of its standard error raises it, and the truth lies within 4 standard errors.
#[test]
fn lm_on_noisy_data_stops_at_a_true_minimum_of_chi2() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let cases: [(FitModel, Vec<f64>, Vec<f64>); 2] = [
        (
            FitModel::GammaExponential,
            vec![1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3],
            vec![2.6e-3, 9.6e4],
        ),
        (
            FitModel::LengthPowerLaw,
            vec![3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0],
            vec![6e-5, 2.1, 2.9],
        ),
    ];
    for (m, x, truth) in &cases {
        let y: Vec<f64> = x
            .iter()
            .map(|&xi| m.evaluate(truth, xi) * (1.0 + 0.1 * (rng.gen::<f64>() - 0.5)))
            .collect();
        let s: Vec<f64> = y.iter().map(|v| 0.05 * v).collect();
        let chi2 = |p: &[f64]| -> f64 {
            x.iter()
                .zip(&y)
                .zip(&s)
                .map(|((&xi, &yi), &si)| ((m.evaluate(p, xi) - yi) / si).powi(2))
                .sum()
        };
        let r = fit_once(*m, x, &y, &s).unwrap();
        let at_min = chi2(&r.params);
        assert!(
            (at_min - r.chi2).abs() <= 1e-9 * r.chi2.max(1.0),
            "{m:?}: reported χ² {} but the parameters give {at_min}",
            r.chi2
        );
        for k in 0..r.params.len() {
            let sd = r.covariance[k][k].sqrt();
            assert!(sd.is_finite() && sd > 0.0, "{m:?}: σ_{k} = {sd}");
            for sign in [-1.0, 1.0] {
                let mut p = r.params.clone();
                p[k] += sign * 0.1 * sd;
                assert!(
                    chi2(&p) > at_min,
                    "{m:?}: moving parameter {k} by {sign}·0.1σ lowers χ² below {at_min}"
                );
            }
            assert!(
                (r.params[k] - truth[k]).abs() < 4.0 * sd,
                "{m:?}: parameter {k} = {} is {:.1}σ from the truth {}",
                r.params[k],
                (r.params[k] - truth[k]).abs() / sd,
                truth[k]
            );
        }
    }
}

fn exact_points(model: FitModel, truth: &[f64], xs: &[f64], samples: usize) -> Vec<FitPoint> {
    xs.iter()
        .map(|&x| {
            let k = (model.evaluate(truth, x) * samples as f64).round() as usize;
            let p = k as f64 / samples as f64;
            FitPoint {
                x,
                sigma: (p.max(1.0 / samples as f64) / samples as f64).sqrt(),
                realizations: vec![
                    RealizationCounts {
                        samples: samples / 2,
                        knotted: k / 2,
                        events: k.div_ceil(20),
                    },
                    RealizationCounts {
                        samples: samples - samples / 2,
                        knotted: k - k / 2,
                        events: k.div_ceil(20),
                    },
                ],
            }
        })
        .collect()
}

/// Issue 9: the quickstart fitted three parameters to three points and printed the result.
#[test]
fn regression_issue_9_three_points_and_four_knotted_points_are_refused() {
    let model = FitModel::LengthPowerLaw;
    let truth = [6e-5, 2.1, 2.9];
    let three = exact_points(model, &truth, &[4.0, 5.0, 6.0], 400_000);
    let e = fit_points(model, &three, &FitGuard::default(), 1).unwrap_err();
    assert!(
        e.to_string().contains("3 point(s) with knots, at least 5"),
        "{e}"
    );
    // Five knotted points but only five in all, three parameters: 2 dof is the minimum.
    let guard = FitGuard {
        min_points_with_knots: 3,
        ..FitGuard::default()
    };
    let four = exact_points(model, &truth, &[4.0, 5.0, 6.0, 7.0], 400_000);
    let e = fit_points(model, &four, &guard, 1).unwrap_err();
    assert!(
        e.to_string()
            .contains("leave 1 degree(s) of freedom for 3 parameters"),
        "{e}"
    );
}

#[test]
fn lambda_c_stays_below_the_smallest_knotted_length_and_at_the_bound_is_unconstrained() {
    let model = FitModel::LengthPowerLaw;
    // A jump at λ = 3, where knots are first seen, then nearly flat: the fit pushes λc up
    // against the bound (just below 3, with a small δ).
    let xs = [3.0, 4.0, 5.0, 6.0, 7.0, 8.0];
    let counts = [1000, 8000, 9000, 9500, 9800, 10000];
    let points: Vec<FitPoint> = xs
        .iter()
        .zip(counts)
        .map(|(&x, k)| FitPoint {
            x,
            sigma: 1e-4,
            realizations: (0..4)
                .map(|_| RealizationCounts {
                    samples: 250_000,
                    knotted: k / 4,
                    events: 20,
                })
                .collect(),
        })
        .collect();
    let fit = fit_points(model, &points, &FitGuard::default(), 3).unwrap();
    assert_eq!(fit.upper_bounds[1], Some(3.0));
    assert!(fit.params[1] < 3.0, "λc = {}", fit.params[1]);
    assert!(
        fit.at_bound[1],
        "λc = {} should sit at its bound",
        fit.params[1]
    );
    let (lo, hi) = fit.interval_95[1];
    assert_eq!(
        Verdict::of(fit.params[1], (lo, hi), fit.at_bound[1], 2.1),
        Verdict::Unconstrained
    );
    // With λc held at its bound, δ's interval is conditional on it: no verdict on δ either,
    // whatever its width (fig2b target_128: δ [1.78, 2.66] was called inconsistent with 2.9).
    assert_eq!(fit.bound_limited(), Some(1));
    for k in 0..3 {
        assert!(!fit.constrains(k), "parameter {k}");
        assert_eq!(fit.verdict(k, fit.params[k]), Verdict::Unconstrained);
    }
}

#[test]
fn verdicts_follow_the_interval() {
    assert_eq!(
        Verdict::of(2.0, (1.8, 2.3), false, 2.1),
        Verdict::Consistent
    );
    assert_eq!(
        Verdict::of(2.0, (1.8, 2.05), false, 2.1),
        Verdict::Inconsistent
    );
    // An interval wider than the value constrains nothing.
    assert_eq!(
        Verdict::of(2.0, (-1.0, 5.0), false, 9.0),
        Verdict::Unconstrained
    );
    assert_eq!(
        Verdict::of(2.0, (1.9, 2.0), true, 2.5),
        Verdict::Unconstrained
    );
    assert_eq!(
        Verdict::of(2.0, (f64::NAN, 2.0), false, 2.0),
        Verdict::Unconstrained
    );
}

/// Issue 21 (fig5, contact off): λc = 2.54 [1.17, 3.00] under its bound 3 was called
/// consistent with 2.35, though only the bound limits the interval from above.
#[test]
fn issue_21_an_interval_that_reaches_its_bound_constrains_nothing() {
    let fit_with = |lambda_c: (f64, f64)| engine::stats::fit::Fit {
        model: FitModel::LengthPowerLaw,
        params: vec![1e-3, 2.54, 2.9],
        std_errors: vec![1e-4, 0.2, 0.3],
        interval_68: vec![(9e-4, 1.1e-3), lambda_c, (2.7, 3.1)],
        interval_95: vec![(8e-4, 1.2e-3), lambda_c, (2.5, 3.3)],
        chi2: 3.0,
        dof: 5,
        x_used: vec![3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 14.0],
        bootstrap_converged: 200,
        upper_bounds: vec![None, Some(3.0), None],
        at_bound: vec![false; 3],
        condition: 10.0,
    };
    let reaching = fit_with((1.17, 3.0));
    assert!(reaching.limited_by_bound(1));
    assert_eq!(reaching.verdict(1, 2.35), Verdict::Unconstrained);
    // δ's interval holds only with λc against the bound: no verdict on it either.
    assert_eq!(reaching.verdict(2, 2.9), Verdict::Unconstrained);
    let inside = fit_with((2.2, 2.8));
    assert_eq!(inside.bound_limited(), None);
    assert_eq!(inside.verdict(1, 2.35), Verdict::Consistent);
    assert_eq!(inside.verdict(2, 2.9), Verdict::Consistent);
    assert_eq!(
        fit_with((2.45, 2.8)).verdict(1, 2.35),
        Verdict::Inconsistent
    );
    assert_eq!(inside.verdict(2, 4.0), Verdict::Inconsistent);
}

#[test]
fn amplitude_with_the_shape_held_fixed_recovers_the_generating_one() {
    let model = FitModel::LengthPowerLaw;
    let truth = [6e-5, 2.1, 2.9];
    let points = exact_points(model, &truth, &[2.0, 3.0, 4.0, 6.0, 8.0, 10.0], 4_000_000);
    let a = fit_amplitude(model, &points, &truth[1..]).unwrap();
    assert!((a / truth[0] - 1.0).abs() < 0.01, "A = {a}");
    // No point above λc: nothing to fit.
    assert!(fit_amplitude(model, &points, &[20.0, 2.9]).is_none());
}

/// Synthetic L7-like sweeps for the joint test: `law` at the target campaign's λ grid, 8
/// realizations × 1000 samples, knot lifetimes growing along λ as the campaign's do (1 turnover
/// time at λ = 3, ~60 at λ = 12), so the pooled κ is wrong at most points.
fn campaign_like_sweep(
    rng: &mut ChaCha8Rng,
    law: &dyn Fn(f64) -> f64,
    realizations: usize,
) -> Vec<FitPoint> {
    let xs = [1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0];
    xs.iter()
        .map(|&x| {
            let p = law(x);
            let lifetime = 1.0 + 7.0 * (x - 3.0).max(0.0);
            let data: Vec<Vec<bool>> = (0..realizations)
                .map(|_| telegraph(rng, 1000, p, (1.0 / lifetime).min(1.0)))
                .collect();
            fit_point(x, &data)
        })
        .collect()
}

/// Rejections at 95 % of the paper's (λc, δ) = (2.1, 2.9) over `runs` sweeps of `truth`, and
/// the sweeps the guard refused.
fn joint_rejections(truth: [f64; 3], realizations: usize, runs: u64, seed: u64) -> (usize, usize) {
    let model = FitModel::LengthPowerLaw;
    let guard = FitGuard {
        bootstrap: 100,
        ..FitGuard::default()
    };
    let (mut rejected, mut refused) = (0, 0);
    for run in 0..runs {
        let mut rng = ChaCha8Rng::seed_from_u64(seed + run);
        let points = campaign_like_sweep(&mut rng, &|l| model.evaluate(&truth, l), realizations);
        match test_published(model, &points, &[None, Some(2.1), Some(2.9)], &guard, run) {
            Ok(t) => rejected += usize::from(t.rejects()),
            Err(_) => refused += 1,
        }
    }
    (rejected, refused)
}

/// The joint test's size (rejections of the true law) and power (rejections of the paper's
/// values where the truth is λc = 3, δ = 2, as `fig2b target_128`'s fit suggested), on sweeps
/// shaped like the target campaign's. Measured: at 8 realizations per point (one round) size
/// 8/131 = 6.1 % and power 50/187 = 27 %, with 69 and 13 sweeps not tested (most replicates
/// put λc at its bound); at 32 (four rounds) size 1/85 and power 73/100 (15 and 0 not tested).
/// Before the rule that leaves those sweeps untested, the size was 15/198: 8/75 where the best
/// fit itself sat at the bound. The pooled κ alone (T against χ²(2)) would reject 0/198 and
/// 1/198: it is set by the long-lived knots of large λ and overstates the spread where λc and
/// δ are decided.
#[test]
fn joint_test_of_the_papers_lambda_c_and_delta_has_its_nominal_size_and_power() {
    let (rejected, refused) = joint_rejections([5.8e-4, 2.1, 2.9], 8, 200, 7000);
    let (rejected_far, refused_far) = joint_rejections([3.3e-3, 3.0, 2.0], 8, 200, 9000);
    let (rejected_32, refused_32) = joint_rejections([5.8e-4, 2.1, 2.9], 32, 100, 11000);
    let (rejected_far_32, refused_far_32) = joint_rejections([3.3e-3, 3.0, 2.0], 32, 100, 13000);
    let (tested, tested_32) = (200 - refused, 100 - refused_32);
    println!(
        "8 realizations: size {rejected}/{tested}, power {rejected_far}/{} ({refused} and \
         {refused_far} not tested); 32: size {rejected_32}/{tested_32}, power \
         {rejected_far_32}/{} ({refused_32} and {refused_far_32} not tested)",
        200 - refused_far,
        100 - refused_far_32,
    );
    // Thin data leave λc at its bound often, but not mostly, and ever less with more rounds.
    assert!(
        refused <= 100 && refused_far <= 40,
        "{refused}, {refused_far} not tested"
    );
    assert!(
        refused_32 <= 30 && refused_far_32 <= 10,
        "{refused_32}, {refused_far_32}"
    );
    // Size: 5 % nominal, required ≤ 12 % of the sweeps tested.
    assert!(
        100 * rejected <= 12 * tested,
        "size at 8: {rejected}/{tested}"
    );
    assert!(
        100 * rejected_32 <= 12 * tested_32,
        "size at 32: {rejected_32}/{tested_32}"
    );
    // Power: it can come out against the paper, and more so with more rounds.
    assert!(
        rejected_far >= 30,
        "power at 8 realizations: {rejected_far}/200"
    );
    assert!(
        rejected_far_32 >= 55,
        "power at 32 realizations: {rejected_far_32}/100"
    );
}

/// The joint test of the paper's (α, β) on synthetic Γ sweeps shaped like fig2a's target
/// campaign (λ = 4, 8 realizations × 1000 samples per point, knot lifetimes of 4 samples).
fn gamma_joint_rejections(
    truth: [f64; 2],
    realizations: usize,
    runs: u64,
    seed: u64,
) -> (usize, usize) {
    let model = FitModel::GammaExponential;
    let guard = FitGuard {
        bootstrap: 100,
        ..FitGuard::default()
    };
    let xs = [1e-3, 2e-3, 3e-3, 4e-3, 5e-3];
    let (mut rejected, mut refused) = (0, 0);
    for run in 0..runs {
        let mut rng = ChaCha8Rng::seed_from_u64(seed + run);
        let points: Vec<FitPoint> = xs
            .iter()
            .map(|&g| {
                let p = model.evaluate(&truth, g);
                let data: Vec<Vec<bool>> = (0..realizations)
                    .map(|_| telegraph(&mut rng, 4000, p, 0.25))
                    .collect();
                fit_point(g, &data)
            })
            .collect();
        match test_published(model, &points, &[Some(2.6e-3), Some(9.6e4)], &guard, run) {
            Ok(t) => rejected += usize::from(t.rejects()),
            Err(_) => refused += 1,
        }
    }
    (rejected, refused)
}

/// The joint test on the Γ law has its size, and rejects the paper's (α, β) where the truth is
/// fig2a target's fit (6.4e-3, 1.45e5). Measured: size 8/163 at 8 realizations and 3/100 at 32,
/// power 148/150 at 8; the sweeps that the guard refuses (fewer than 5 points with knots: P is
/// 1e-4 at Γ = 5e-3) are not tested.
#[test]
fn joint_test_of_the_papers_alpha_and_beta_has_its_size_and_power() {
    let (rejected, refused) = gamma_joint_rejections([2.6e-3, 9.6e4], 8, 200, 31000);
    let (rejected_far, refused_far) = gamma_joint_rejections([6.4e-3, 1.45e5], 8, 200, 33000);
    let (rejected_32, refused_32) = gamma_joint_rejections([2.6e-3, 9.6e4], 32, 100, 35000);
    let (tested, tested_far, tested_32) = (200 - refused, 200 - refused_far, 100 - refused_32);
    println!(
        "α, β: size {rejected}/{tested} at 8, {rejected_32}/{tested_32} at 32; power \
         {rejected_far}/{tested_far} at 8"
    );
    assert!(tested >= 100 && tested_far >= 100 && tested_32 >= 80);
    assert!(
        100 * rejected <= 12 * tested,
        "size at 8: {rejected}/{tested}"
    );
    assert!(
        100 * rejected_32 <= 12 * tested_32,
        "size at 32: {rejected_32}/{tested_32}"
    );
    assert!(
        100 * rejected_far >= 70 * tested_far,
        "power at 8: {rejected_far}/{tested_far}"
    );
}
