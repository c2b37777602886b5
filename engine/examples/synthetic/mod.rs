//! Synthetic knotted indicators with a known probability and correlation time, shared by the
//! statistics' tests (`tests/integration/stats.rs`) and the `fit_design` example.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Two-state Markov chain with stationary knotted fraction `p` and per-sample switching
/// scale `rate`: P(0→1) = p·rate, P(1→0) = (1−p)·rate. Its lag-k autocorrelation is
/// (1 − rate)^k, so τ_int = (2 − rate) / rate. Starts from the stationary law.
pub fn telegraph(rng: &mut ChaCha8Rng, n: usize, p: f64, rate: f64) -> Vec<bool> {
    let mut state = rng.gen::<f64>() < p;
    (0..n)
        .map(|_| {
            let flip = if state { (1.0 - p) * rate } else { p * rate };
            if rng.gen::<f64>() < flip {
                state = !state;
            }
            state
        })
        .collect()
}

/// Each realization's samples, knotted samples and knotting events (rising edges), as a fit
/// point holds them.
pub fn realization_counts(data: &[Vec<bool>]) -> Vec<engine::stats::RealizationCounts> {
    data.iter()
        .map(|d| engine::stats::RealizationCounts {
            samples: d.len(),
            knotted: d.iter().filter(|&&k| k).count(),
            events: (0..d.len())
                .filter(|&i| d[i] && (i == 0 || !d[i - 1]))
                .count(),
        })
        .collect()
}
