//! Does the 95 % interval of P cover (issue 21)? Alternating renewal processes with a known
//! stationary P, sampled as the runs are: unknotted waits exponential, knotted lifetimes
//! exponential, lognormal or Pareto; 2600 samples per realization (650 turnover times at 4 per
//! turnover time); 4, 16 or 64 realizations; started stationary or unknotted (as a straight
//! fiber starts).
//!
//! Each case runs `KNOTFLOW_COVERAGE_TRIALS` independent data sets (default 400) and asserts:
//! - **coverage** ≥ 0.90 − 2 √(0.9 · 0.1 / trials), i.e. the trial count's two-sigma binomial
//!   tolerance below the required 0.90 (0.870 at 400 trials);
//! - **no simple widening**: the median width ≤ 2 × 3.92 × the estimator's spread over trials.
//!
//! The old interval P ± 1.96 × honest error is measured on the worst case too, to show the
//! test can fail (it covers ~0.5 there).

use engine::stats::{
    early_against_late, interval_from_indicators, probability_from_indicators, Drift,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const SAMPLES: usize = 2600;
const DT: f64 = 0.25;

#[derive(Clone, Copy, Debug)]
enum Lifetime {
    Exponential,
    /// σ of ln τ.
    LogNormal(f64),
    /// Tail exponent α.
    Pareto(f64),
}

#[derive(Clone, Copy, Debug)]
struct Case {
    lifetime: Lifetime,
    /// Mean knotted lifetime (turnover times).
    mean: f64,
    p: f64,
    realizations: usize,
    stationary: bool,
    samples: usize,
    /// The knotting rate grows linearly from 0 at t = a to its stationary value at t = b, as
    /// from a straight fiber's start (docs: "The approach to the stationary state").
    ramp: Option<(f64, f64)>,
}

fn exponential(rng: &mut ChaCha8Rng, mean: f64) -> f64 {
    -mean * (1.0 - rng.gen::<f64>()).ln()
}

fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let u = 1.0 - rng.gen::<f64>();
    let v: f64 = rng.gen();
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

/// A knotted lifetime of mean `mean`; `length_biased` draws from x f(x)/mean instead (the law
/// of the lifetime in progress at a random time, whose uniform fraction is the residual).
fn lifetime(rng: &mut ChaCha8Rng, law: Lifetime, mean: f64, length_biased: bool) -> f64 {
    match law {
        Lifetime::Exponential if length_biased => exponential(rng, mean) + exponential(rng, mean),
        Lifetime::Exponential => exponential(rng, mean),
        Lifetime::LogNormal(s) => {
            let mu = mean.ln() - 0.5 * s * s + if length_biased { s * s } else { 0.0 };
            (mu + s * standard_normal(rng)).exp()
        }
        Lifetime::Pareto(a) => {
            let scale = mean * (a - 1.0) / a;
            let exponent = if length_biased { a - 1.0 } else { a };
            scale * (1.0 - rng.gen::<f64>()).powf(-1.0 / exponent)
        }
    }
}

/// The end of an unknotted wait begun at `from`: exponential of mean `wait`, or under the
/// case's ramp an inhomogeneous Poisson process drawn by thinning.
fn unknotted_until(rng: &mut ChaCha8Rng, c: &Case, from: f64, wait: f64) -> f64 {
    let Some((a, b)) = c.ramp else {
        return from + exponential(rng, wait);
    };
    let mut t = from;
    loop {
        t += exponential(rng, wait);
        if rng.gen::<f64>() < ((t - a) / (b - a)).clamp(0.0, 1.0) {
            return t;
        }
    }
}

/// One realization of the alternating renewal process, sampled every DT.
fn realization(rng: &mut ChaCha8Rng, c: &Case) -> Vec<bool> {
    let wait = c.mean * (1.0 - c.p) / c.p;
    let mut knotted = c.stationary && rng.gen::<f64>() < c.p;
    let mut end = if knotted {
        rng.gen::<f64>() * lifetime(rng, c.lifetime, c.mean, true)
    } else {
        unknotted_until(rng, c, 0.0, wait)
    };
    (0..c.samples)
        .map(|i| {
            let t = i as f64 * DT;
            while t >= end {
                knotted = !knotted;
                end = if knotted {
                    end + lifetime(rng, c.lifetime, c.mean, false)
                } else {
                    unknotted_until(rng, c, end, wait)
                };
            }
            knotted
        })
        .collect()
}

struct Outcome {
    coverage: f64,
    /// Median width / (3.92 × the spread of the point estimate over trials).
    width_ratio: f64,
    /// Mean estimate / P − 1.
    bias: f64,
}

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    x[x.len() / 2]
}

/// Runs `trials` data sets of `case`; `interval` gives the point estimate and its interval.
fn measure(
    case: &Case,
    trials: usize,
    seed: u64,
    interval: impl Fn(&[Vec<bool>]) -> (f64, (f64, f64)),
) -> Outcome {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut covered, mut widths, mut estimates) = (0, Vec::new(), Vec::new());
    for _ in 0..trials {
        let data: Vec<Vec<bool>> = (0..case.realizations)
            .map(|_| realization(&mut rng, case))
            .collect();
        let (p, (low, high)) = interval(&data);
        covered += usize::from(low <= case.p && case.p <= high);
        widths.push(high - low);
        estimates.push(p);
    }
    let n = trials as f64;
    let mean = estimates.iter().sum::<f64>() / n;
    let spread = (estimates.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    Outcome {
        coverage: covered as f64 / n,
        width_ratio: median(widths) / (3.92 * spread),
        bias: mean / case.p - 1.0,
    }
}

/// The new interval (the cheap path: what `ProbabilityEstimate::interval_95` holds, checked
/// equal in `the_estimate_holds_the_same_interval`).
fn new_interval(data: &[Vec<bool>]) -> (f64, (f64, f64)) {
    let e = interval_from_indicators(data, 4.0);
    (e.p, (e.low, e.high))
}

fn old_interval(data: &[Vec<bool>]) -> (f64, (f64, f64)) {
    let e = probability_from_indicators(data);
    let h = e.honest_error();
    (e.p, (e.p - 1.96 * h, e.p + 1.96 * h))
}

#[test]
fn the_estimate_holds_the_same_interval() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for (_, case) in cases().iter().step_by(5) {
        let data: Vec<Vec<bool>> = (0..case.realizations)
            .map(|_| realization(&mut rng, case))
            .collect();
        let e = engine::stats::probability_with_sampling(&data, 4.0);
        assert_eq!(e.interval, interval_from_indicators(&data, 4.0));
        let (low, high) = e.interval_95();
        assert!(
            low <= e.interval.p && e.interval.p <= high,
            "{:?}",
            e.interval
        );
        assert!(e.interval.p >= 0.0 && high <= 1.0);
    }
}

fn trials() -> usize {
    std::env::var("KNOTFLOW_COVERAGE_TRIALS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(400)
}

/// The issue's table (exponential P = 0.0015, lognormal σ = 1.5 of mean 30 turnover times
/// P = 0.07, Pareto α = 1.5 of mean 50 P = 0.2) at 4, 16 and 64 realizations, plus two milder
/// ones (exponential of mean 10, P = 0.07; lognormal σ = 1 of mean 5, P = 0.02).
fn cases() -> Vec<(&'static str, Case)> {
    let laws = [
        (
            "exponential 1 TT, P = 0.0015",
            Lifetime::Exponential,
            1.0,
            0.0015,
        ),
        (
            "lognormal 30 TT, P = 0.07",
            Lifetime::LogNormal(1.5),
            30.0,
            0.07,
        ),
        ("Pareto 50 TT, P = 0.2", Lifetime::Pareto(1.5), 50.0, 0.2),
        (
            "exponential 10 TT, P = 0.07",
            Lifetime::Exponential,
            10.0,
            0.07,
        ),
        (
            "lognormal σ = 1 5 TT, P = 0.02",
            Lifetime::LogNormal(1.0),
            5.0,
            0.02,
        ),
    ];
    let mut out = Vec::new();
    for (name, lifetime, mean, p) in laws {
        for realizations in [4, 16, 64] {
            for stationary in [false, true] {
                out.push((
                    name,
                    Case {
                        lifetime,
                        mean,
                        p,
                        realizations,
                        stationary,
                        samples: SAMPLES,
                        ramp: None,
                    },
                ));
            }
        }
    }
    out
}

#[test]
fn the_95_interval_covers_on_alternating_renewal_processes() {
    let trials = trials();
    let tolerance = 2.0 * (0.9f64 * 0.1 / trials as f64).sqrt();
    let mut failures = Vec::new();
    println!("| lifetimes | R | start | coverage | median width / 3.92 σ | bias of P |");
    for (i, (name, case)) in cases().iter().enumerate() {
        let o = measure(case, trials, 21_000 + i as u64, new_interval);
        let start = if case.stationary {
            "stationary"
        } else {
            "unknotted"
        };
        println!(
            "| {name} | {} | {start} | {:.3} | {:.2} | {:+.3} |",
            case.realizations, o.coverage, o.width_ratio, o.bias
        );
        if o.coverage < 0.90 - tolerance || o.width_ratio > 2.0 {
            failures.push(format!(
                "{name}, {} realizations, {start}: coverage {:.3} (need ≥ {:.3}), width ratio {:.2} (need ≤ 2)",
                case.realizations,
                o.coverage,
                0.90 - tolerance,
                o.width_ratio
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Regression test named after the bug: the old honest bar covered 0.44 on Pareto lifetimes
/// with 64 unknotted starts (issue 21); the new interval covers there.
#[test]
fn issue_21_old_honest_bar_misses_long_lived_knots_from_an_unknotted_start() {
    let case = Case {
        lifetime: Lifetime::Pareto(1.5),
        mean: 50.0,
        p: 0.2,
        realizations: 64,
        stationary: false,
        samples: SAMPLES,
        ramp: None,
    };
    // The old estimator's FFTs make this the slow part: 60 trials (σ of a coverage ≈ 0.065).
    let trials = 60;
    let old = measure(&case, trials, 2121, old_interval);
    let new = measure(&case, trials, 2121, new_interval);
    println!(
        "old coverage {:.3} (bias {:+.3}), new {:.3} (bias {:+.3})",
        old.coverage, old.bias, new.coverage, new.bias
    );
    assert!(old.coverage < 0.75, "old {:.3}", old.coverage);
    assert!(
        old.bias < -0.1,
        "the unknotted start biases P low: {:+.3}",
        old.bias
    );
    assert!(new.coverage >= 0.85, "new {:.3}", new.coverage);
    assert!(
        new.bias > old.bias + 0.03,
        "{:+.3} vs {:+.3}",
        new.bias,
        old.bias
    );
}

/// A straight start: no knot for ~100 turnover times, the stationary P only from ~300 (the
/// committed L7 runs at λ = 6–12). Lognormal lifetimes of mean 30 turnover times, P = 0.07
/// (about λ = 8), 40 realizations of 1000 turnover times (the target profiles' budget):
/// analysed from t = 5, P is ~20 % low in every data set, a bias that the interval (built
/// from the scatter between realizations) does not see and that only its width hides
/// (coverage 0.93 here, 0.87 at 160 realizations); from t = 300 (the target profiles'
/// `transient`) P is unbiased.
#[test]
fn a_growing_knotting_rate_needs_the_transient_that_the_target_profiles_take() {
    let case = Case {
        lifetime: Lifetime::LogNormal(1.5),
        mean: 30.0,
        p: 0.07,
        realizations: 40,
        stationary: false,
        samples: 4000,
        ramp: Some((50.0, 300.0)),
    };
    let from = |t: f64| {
        let first = (t / DT) as usize;
        move |data: &[Vec<bool>]| {
            let kept: Vec<Vec<bool>> = data.iter().map(|r| r[first..].to_vec()).collect();
            new_interval(&kept)
        }
    };
    let trials = 200;
    let early = measure(&case, trials, 300, from(5.0));
    let late = measure(&case, trials, 300, from(300.0));
    println!(
        "from t = 5: coverage {:.3}, bias {:+.3}, width/3.92σ {:.2}; from t = 300: coverage {:.3}, bias {:+.3}",
        early.coverage, early.bias, early.width_ratio, late.coverage, late.bias
    );
    assert!(early.bias < -0.1, "from t = 5: bias {:+.3}", early.bias);
    assert!(
        late.bias.abs() < 0.05,
        "from t = 300: bias {:+.3}",
        late.bias
    );
    let tolerance = 2.0 * (0.9f64 * 0.1 / trials as f64).sqrt();
    assert!(
        late.coverage >= 0.90 - tolerance,
        "from t = 300: coverage {:.3}",
        late.coverage
    );
}

/// The reports' early-against-late check: on stationary processes it flags about the 5 % its
/// two-sided 95 % test allows; on the growing knotting rate read from t = 5 (P 20 % low) it
/// flags a third of the data sets of 16 realizations (a weak test: long-lived knots scatter
/// each realization's thirds), and read from t = 300 no more than stationary ones.
#[test]
fn the_stationarity_check_flags_a_growing_rate_and_little_else() {
    let trials = 200;
    let flagged = |case: &Case, first: usize, seed: u64| {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let hits = (0..trials)
            .filter(|_| {
                let data: Vec<Vec<bool>> = (0..case.realizations)
                    .map(|_| realization(&mut rng, case)[first..].to_vec())
                    .collect();
                early_against_late(&data).is_some_and(|e| e.drift() != Drift::None)
            })
            .count();
        hits as f64 / trials as f64
    };
    let stationary = Case {
        lifetime: Lifetime::LogNormal(1.5),
        mean: 30.0,
        p: 0.07,
        realizations: 16,
        stationary: true,
        samples: 4000,
        ramp: None,
    };
    let growing = Case {
        stationary: false,
        ramp: Some((50.0, 300.0)),
        ..stationary
    };
    let false_alarms = flagged(&stationary, 20, 41);
    let caught = flagged(&growing, 20, 42);
    let after = flagged(&growing, 1200, 43);
    println!("flagged: stationary {false_alarms:.3}, growing from t = 5 {caught:.3}, from t = 300 {after:.3}");
    // 5 % allowed, plus two binomial sigmas at 200 trials.
    assert!(false_alarms <= 0.081, "stationary: {false_alarms:.3}");
    assert!(
        caught >= 0.25 && caught >= 4.0 * false_alarms,
        "growing, from t = 5: {caught:.3} (stationary {false_alarms:.3})"
    );
    assert!(after <= 0.081, "growing, from t = 300: {after:.3}");
}

/// The coverage table of issue 21, old (P ± 1.96 × honest error) beside new (`interval_95`),
/// for every case: `cargo test --release -p knotflow-engine --test integration
/// coverage_table_old_and_new -- --ignored --nocapture` (KNOTFLOW_COVERAGE_TRIALS trials per
/// case, default 400; the old estimator's FFTs make it minutes). Asserts what the table must
/// show: the new interval covers where the old one fails.
#[test]
#[ignore = "long: prints the old and new coverage table of every case"]
fn coverage_table_old_and_new() {
    let trials = trials();
    let tolerance = 2.0 * (0.9f64 * 0.1 / trials as f64).sqrt();
    println!("{trials} trials per case");
    println!("| lifetimes | R | start | old coverage | new coverage | new width / 3.92 σ | old bias | new bias |");
    println!("|---|---|---|---|---|---|---|---|");
    let (mut old_worst, mut new_worst) = (1.0f64, 1.0f64);
    for (i, (name, case)) in cases().iter().enumerate() {
        let seed = 21_000 + i as u64;
        let old = measure(case, trials, seed, old_interval);
        let new = measure(case, trials, seed, new_interval);
        let start = if case.stationary {
            "stationary"
        } else {
            "unknotted"
        };
        println!(
            "| {name} | {} | {start} | {:.3} | {:.3} | {:.2} | {:+.3} | {:+.3} |",
            case.realizations, old.coverage, new.coverage, new.width_ratio, old.bias, new.bias
        );
        old_worst = old_worst.min(old.coverage);
        new_worst = new_worst.min(new.coverage);
    }
    assert!(old_worst < 0.90 - tolerance, "old worst {old_worst:.3}");
    assert!(new_worst >= 0.90 - tolerance, "new worst {new_worst:.3}");
}

/// The comparison of two points (`runner compare`, issue 25's resolution question): z of
/// their difference, each side's error toward the other from its 95 % interval. Two arms of
/// 32 and 16 stationary realizations of 2800 samples (700 turnover times after a transient, as
/// the resolution runs read them): at equal P, z must exceed 1.96 in about 5 % of the data
/// sets (at most 5 % plus the trial count's two-sigma tolerance). Its power at twice the P
/// is asserted where knots are short-lived (≥ 0.5); where they live ~30 turnover times it is
/// low (measured 0.15: the interval is conservative there), which is why a "same P" verdict
/// needs the equivalence test and not a failure to reject. The ratio's 95 % interval
/// (`ratio_interval_95`, and pooled over two pairs) must cover the true ratio as the interval
/// of P does (≥ 0.90 less the trial count's tolerance).
#[test]
fn the_difference_test_of_two_points_holds_its_false_alarm_rate_and_sees_a_doubling() {
    use engine::stats::hypothesis::{
        difference_z, pooled_ratio_95, ratio_interval_95, Bracketed, Z_95,
    };
    let trials = trials();
    let arm = |rng: &mut ChaCha8Rng, case: &Case, realizations: usize| {
        let data: Vec<Vec<bool>> = (0..realizations).map(|_| realization(rng, case)).collect();
        let e = interval_from_indicators(&data, 4.0);
        Bracketed {
            p: e.p,
            low: e.low,
            high: e.high,
        }
    };
    // (name, lifetimes, mean lifetime, P, least power asserted at 2 P)
    let laws = [
        (
            "lognormal σ = 1 5 TT, P = 0.02",
            Lifetime::LogNormal(1.0),
            5.0,
            0.02,
            0.5,
        ),
        (
            "lognormal 30 TT, P = 0.07",
            Lifetime::LogNormal(1.5),
            30.0,
            0.07,
            0.0,
        ),
        (
            "exponential 1 TT, P = 0.0025",
            Lifetime::Exponential,
            1.0,
            0.0025,
            0.5,
        ),
    ];
    let tolerance = 2.0 * (0.05f64 * 0.95 / trials as f64).sqrt();
    println!("| lifetimes | false alarms at equal P | detections at 2 P |");
    for (k, (name, lifetime, mean, p, least_power)) in laws.into_iter().enumerate() {
        let case = |p| Case {
            lifetime,
            mean,
            p,
            realizations: 0,
            stationary: true,
            samples: 2800,
            ramp: None,
        };
        let mut rng = ChaCha8Rng::seed_from_u64(31_000 + k as u64);
        let (mut alarms, mut detections) = (0, 0);
        // Ratio intervals that cover the true ratio (1, 2, and 2 pooled over two pairs), of
        // those that are bounded.
        let (mut covered, mut bounded) = ([0usize; 3], [0usize; 3]);
        let mut tally = |k: usize, ratio: Option<(f64, f64, f64)>, truth: f64| {
            if let Some((_, low, high)) = ratio {
                bounded[k] += 1;
                covered[k] += usize::from(low <= truth && truth <= high);
            }
        };
        for _ in 0..trials {
            let a = arm(&mut rng, &case(p), 32);
            let same = arm(&mut rng, &case(p), 16);
            let double = arm(&mut rng, &case(2.0 * p), 16);
            alarms += usize::from(difference_z(same, a).is_some_and(|z| z.abs() > Z_95));
            detections += usize::from(difference_z(double, a).is_some_and(|z| z > Z_95));
            tally(0, ratio_interval_95(a, same), 1.0);
            tally(1, ratio_interval_95(a, double), 2.0);
            let (a2, double2) = (
                arm(&mut rng, &case(p), 16),
                arm(&mut rng, &case(2.0 * p), 16),
            );
            let pooled = pooled_ratio_95(&[(a, double), (a2, double2)]);
            tally(2, pooled.map(|p| (p.ratio, p.low, p.high)), 2.0);
        }
        let coverage: Vec<f64> = (0..3)
            .map(|k| covered[k] as f64 / bounded[k].max(1) as f64)
            .collect();
        println!(
            "ratio coverage (equal, doubled, doubled pooled) {coverage:.3?} of {bounded:?} bounded"
        );
        let needed = 0.90 - 2.0 * (0.9f64 * 0.1 / trials as f64).sqrt();
        for (k, c) in coverage.iter().enumerate() {
            assert!(bounded[k] * 10 >= trials * 9, "{name}: {bounded:?} bounded");
            assert!(*c >= needed, "{name}: ratio interval {k} covers {c}");
        }
        let (alarm_rate, power) = (
            alarms as f64 / trials as f64,
            detections as f64 / trials as f64,
        );
        println!("| {name} | {alarm_rate:.3} | {power:.3} |");
        assert!(
            alarm_rate <= 0.05 + tolerance,
            "{name}: z > 1.96 in {alarm_rate} of {trials} data sets at equal P"
        );
        assert!(
            power >= least_power,
            "{name}: a doubling seen in only {power}"
        );
    }
}
