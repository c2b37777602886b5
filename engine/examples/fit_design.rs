//! Does a larger budget at the onset constrain λc? The fit and its bootstrap (the reports' own)
//! on synthetic sweeps shaped like fig2b's `target_128` campaign, under two designs: every
//! point at 40 realizations, and the same with 160 at λ = 2.5 (`run.target.budget_law`).
//!
//! Each realization is a two-state Markov chain of 2800 samples (700 analysed turnover times at
//! 4 samples each) with the law's knotted fraction and each point's measured correlation time
//! (`scripts/fit_design_forecast.py`'s τ, in turnover times per independent sample). Prints, per
//! design: sweeps the guard refused, sweeps whose λc is constrained (not limited by its bound,
//! interval narrower than its value), the median width of λc's and δ's 95 % intervals, how
//! often they hold the truth (and on which side λc's misses), the median best fits, and how
//! often the joint test of the truth is made and rejects. Results: docs/accuracy-and-
//! performance.md, "Where the turnover times decide λc".
//!
//!     cargo run --release -p knotflow-engine --example fit_design -- [sweeps] [seed]

use engine::stats::{
    fit_points, probability_with_sampling, test_published, FitGuard, FitModel, FitPoint,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

mod synthetic;
use synthetic::{realization_counts, telegraph};

const SAMPLES: usize = 2800;
const SAMPLES_PER_TURNOVER: f64 = 4.0;

/// (λ, τ in turnover times per independent sample), as measured after round 3 (λ = 3's 15.7
/// is one long knot's, so the neighbours' 3 is used; λ ≤ 2 have no knots, τ irrelevant).
const POINTS: [(f64, f64); 12] = [
    (1.0, 1.0),
    (1.25, 1.0),
    (1.5, 1.0),
    (2.0, 1.0),
    (2.5, 2.8),
    (3.0, 3.0),
    (4.0, 2.0),
    (5.0, 6.3),
    (6.0, 9.8),
    (8.0, 47.2),
    (10.0, 137.6),
    (12.0, 214.7),
];

/// A realization with stationary fraction `p` and integrated correlation time `tau_samples`.
fn realization(rng: &mut ChaCha8Rng, p: f64, tau_samples: f64) -> Vec<bool> {
    // τ_int = (2 − rate) / rate for the two-state chain.
    let rate = (2.0 / (tau_samples + 1.0)).min(1.0);
    telegraph(rng, SAMPLES, p, rate)
}

fn point(x: f64, data: &[Vec<bool>]) -> FitPoint {
    FitPoint {
        x,
        sigma: probability_with_sampling(data, SAMPLES_PER_TURNOVER).fit_sigma(),
        realizations: realization_counts(data),
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<u64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sweeps = args.first().copied().unwrap_or(100);
    let seed = args.get(1).copied().unwrap_or(1);
    let model = FitModel::LengthPowerLaw;
    let truth = [4.55e-4, 2.1, 2.9];
    let guard = FitGuard {
        bootstrap: 100,
        ..FitGuard::default()
    };
    println!("truth (A, λc, δ) = {truth:?}; {sweeps} sweeps per design, seed {seed}");
    println!("design | refused | λc constrained | median 95 % width λc, δ | truth inside λc, δ (λc's interval above, below it) | median best λc, δ | joint test made | rejects | λc's basic interval: holds the truth, median width");
    for (name, onset) in [("40 everywhere", 40), ("160 at λ = 2.5", 160)] {
        let (mut refused, mut constrained, mut made, mut rejects) = (0, 0, 0, 0);
        let (mut inside_lc, mut inside_d) = (0, 0);
        let (mut width_lc, mut width_d) = (Vec::new(), Vec::new());
        let (mut best_lc, mut best_d) = (Vec::new(), Vec::new());
        let (mut above, mut below) = (0, 0);
        // The basic bootstrap interval (2θ̂ − q_hi, 2θ̂ − q_lo): the percentile one reflected.
        let (mut basic_inside, mut basic_width) = (0, Vec::new());
        for s in 0..sweeps {
            // The same stream per sweep in both designs: the onset's first 40 realizations too.
            let mut rng = ChaCha8Rng::seed_from_u64(seed * 1_000_003 + s);
            let points: Vec<FitPoint> = POINTS
                .iter()
                .map(|&(x, tau)| {
                    let p = model.evaluate(&truth, x);
                    let count = if x == 2.5 { onset } else { 40 };
                    let mut data: Vec<Vec<bool>> = (0..40)
                        .map(|_| realization(&mut rng, p, tau * SAMPLES_PER_TURNOVER))
                        .collect();
                    data.truncate(count.min(40));
                    let mut extra = ChaCha8Rng::seed_from_u64(seed * 7_919 + s * 131 + 17);
                    data.extend(
                        (40..count).map(|_| realization(&mut extra, p, tau * SAMPLES_PER_TURNOVER)),
                    );
                    point(x, &data)
                })
                .collect();
            let fit = match fit_points(model, &points, &guard, s) {
                Ok(f) => f,
                Err(_) => {
                    refused += 1;
                    continue;
                }
            };
            if fit.constrains(1) {
                constrained += 1;
            }
            best_lc.push(fit.params[1]);
            best_d.push(fit.params[2]);
            above += usize::from(fit.interval_95[1].0 > truth[1]);
            below += usize::from(fit.interval_95[1].1 < truth[1]);
            let (lo, hi) = fit.interval_95[1];
            let basic = (2.0 * fit.params[1] - hi, 2.0 * fit.params[1] - lo);
            basic_inside += usize::from(basic.0 <= truth[1] && truth[1] <= basic.1);
            basic_width.push(basic.1 - basic.0);
            for (k, (inside, widths)) in [
                (1, (&mut inside_lc, &mut width_lc)),
                (2, (&mut inside_d, &mut width_d)),
            ] {
                let (lo, hi) = fit.interval_95[k];
                *inside += usize::from(lo <= truth[k] && truth[k] <= hi);
                widths.push(hi - lo);
            }
            if let Ok(t) = test_published(
                model,
                &points,
                &[None, Some(truth[1]), Some(truth[2])],
                &guard,
                s,
            ) {
                made += 1;
                rejects += usize::from(t.rejects());
            }
        }
        let fitted = sweeps as usize - refused;
        println!(
            "{name} | {refused} | {constrained}/{fitted} | {:.2}, {:.2} | {inside_lc}/{fitted}, {inside_d}/{fitted} ({above}, {below}) | {:.2}, {:.2} | {made}/{fitted} | {rejects}/{made} | {basic_inside}/{fitted}, {:.2}",
            median(width_lc),
            median(width_d),
            median(best_lc),
            median(best_d),
            median(basic_width)
        );
    }
}
