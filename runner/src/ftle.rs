//! Finite-time Lyapunov exponents of ABC flows as a cached computation (`runner ftle`), so
//! that reports (Favier Fig. 4) read them and integrate nothing.
//!
//! Favier took his FTLE values from Alexakis (2011), which is not available here; we measure
//! them (engine::flow::finite_time_lyapunov: tracers uniform in the unit cell, largest singular
//! value of the deformation gradient) and compare only the ranking that the paper states.
//! Results live in `<cache>/ftle/<sha256>.json`, keyed by the canonical JSON of
//! [`FtleSettings`].

use crate::key::{canonical_json, sha256_hex};
use engine::flow::{finite_time_lyapunov, FlowSpec};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What a result depends on (hashed for its cache file name).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FtleSettings {
    pub engine: String,
    /// Table I label.
    pub flow: String,
    /// The normalised flow.
    pub spec: FlowSpec,
    /// Horizons, turnover times, increasing.
    pub horizons: Vec<f64>,
    pub tracers: usize,
    /// Tracer i starts from the ChaCha8 stream seeded with `seed + i`.
    pub seed: u64,
}

impl FtleSettings {
    /// The defaults used by reports: 256 tracers, horizons 10, 25, 50 and 100 turnover times.
    pub fn default_for(flow: &str) -> Option<Self> {
        Some(Self {
            engine: engine::NUMERICS_VERSION.to_string(),
            flow: flow.to_string(),
            spec: FlowSpec::from_label(flow).ok()?.normalised().ok()?,
            horizons: vec![10.0, 25.0, 50.0, 100.0],
            tracers: 256,
            seed: 1,
        })
    }
    fn key(&self) -> String {
        sha256_hex(&canonical_json(self).expect("finite settings"))
    }
}

/// The FTLE at one horizon.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HorizonRow {
    pub horizon: f64,
    pub mean: f64,
    /// Standard deviation over tracers / √tracers.
    pub std_error: f64,
    /// Tracers whose FTLE exceeds 2 ln(T)/T, the value that linear (shear-like) growth of the
    /// deformation reaches: the rest sit in regular islands.
    pub chaotic_fraction: f64,
    /// Mean over the chaotic tracers only (`None` when none; JSON has no NaN).
    pub chaotic_mean: Option<f64>,
}

/// One flow's cached result.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FtleResult {
    pub settings: FtleSettings,
    pub rows: Vec<HorizonRow>,
}

impl FtleResult {
    /// The row at the longest horizon (the value used in figures).
    pub fn longest(&self) -> Option<&HorizonRow> {
        self.rows.last()
    }
}

fn path(cache_dir: &Path, settings: &FtleSettings) -> PathBuf {
    cache_dir
        .join("ftle")
        .join(format!("{}.json", settings.key()))
}

/// The cached result for `settings`, if present and readable.
pub fn load(cache_dir: &Path, settings: &FtleSettings) -> Option<FtleResult> {
    let text = std::fs::read_to_string(path(cache_dir, settings)).ok()?;
    let r: FtleResult = serde_json::from_str(&text).ok()?;
    (r.settings == *settings).then_some(r)
}

/// Computes (tracers in parallel) and stores the result; returns it.
pub fn compute(cache_dir: &Path, settings: &FtleSettings) -> Result<FtleResult, String> {
    let flow = settings
        .spec
        .build()
        .map_err(|e| format!("flow {}: {e}", settings.flow))?;
    // Per tracer and horizon: one tracer per call, seeded seed + i, so the set of tracers is
    // the same at every horizon.
    let values: Vec<Vec<f64>> = settings
        .horizons
        .iter()
        .map(|&h| {
            (0..settings.tracers)
                .into_par_iter()
                .map(|i| finite_time_lyapunov(flow.as_ref(), h, 1, settings.seed + i as u64).mean)
                .collect()
        })
        .collect();
    let rows = settings
        .horizons
        .iter()
        .zip(&values)
        .map(|(&h, v)| {
            let n = v.len() as f64;
            let mean = v.iter().sum::<f64>() / n;
            let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
            let threshold = 2.0 * h.ln() / h;
            let chaotic: Vec<f64> = v.iter().copied().filter(|&x| x > threshold).collect();
            HorizonRow {
                horizon: h,
                mean,
                std_error: (var / n).sqrt(),
                chaotic_fraction: chaotic.len() as f64 / n,
                chaotic_mean: (!chaotic.is_empty())
                    .then(|| chaotic.iter().sum::<f64>() / chaotic.len() as f64),
            }
        })
        .collect();
    let result = FtleResult {
        settings: settings.clone(),
        rows,
    };
    let file = path(cache_dir, settings);
    let dir = file.parent().expect("has a parent");
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let tmp = file.with_extension("json.tmp");
    std::fs::write(
        &tmp,
        serde_json::to_string_pretty(&result).expect("plain data"),
    )
    .and_then(|()| std::fs::rename(&tmp, &file))
    .map_err(|e| format!("{}: {e}", file.display()))?;
    Ok(result)
}

/// The cached results with default settings for `flows` (those not cached are left out).
pub fn cached(cache_dir: &Path, flows: &[String]) -> Vec<FtleResult> {
    flows
        .iter()
        .filter_map(|f| load(cache_dir, &FtleSettings::default_for(f)?))
        .collect()
}

/// The paper's statement on the ranking (Sec. III D, from Alexakis 2011) against ours: L10 has
/// the largest FTLE, L7 a comparatively low one, RF zero. One line per claim.
pub fn ranking_check(results: &[FtleResult]) -> Vec<String> {
    let value = |f: &str| {
        results
            .iter()
            .find(|r| r.settings.flow == f)
            .and_then(|r| r.longest().map(|row| (row.mean, row.std_error)))
    };
    let mut sorted: Vec<(&str, f64)> = results
        .iter()
        .filter_map(|r| Some((r.settings.flow.as_str(), r.longest()?.mean)))
        .collect();
    sorted.sort_by(|a, b| b.1.total_cmp(&a.1));
    let rank = |f: &str| sorted.iter().position(|(g, _)| *g == f).map(|p| p + 1);
    let n = sorted.len();
    let mut out = Vec::new();
    match (rank("L10"), value("L10")) {
        (Some(r), Some((v, e))) => out.push(format!(
            "L10 largest (paper): ours ranks it {r} of {n} at {v:.3} ± {e:.3}{}",
            if r == 1 { ", agrees" } else { ", differs" }
        )),
        _ => out.push("L10 largest (paper): L10 not computed".into()),
    }
    match (rank("L7"), value("L7")) {
        (Some(r), Some((v, e))) => out.push(format!(
            "L7 comparatively low (paper): ours ranks it {r} of {n} at {v:.3} ± {e:.3}{}",
            if 2 * r > n { ", agrees" } else { ", differs" }
        )),
        _ => out.push("L7 comparatively low (paper): L7 not computed".into()),
    }
    let rf = results.iter().find(|r| r.settings.flow == "RF");
    match (value("RF"), rf.and_then(FtleResult::longest)) {
        (Some((v, e)), Some(row)) => out.push(format!(
            "RF zero (paper): ours {v:.3} ± {e:.3} at T = {}, chaotic fraction {:.2}{}",
            row.horizon,
            row.chaotic_fraction,
            if row.chaotic_fraction < 0.01 {
                ", agrees: every tracer is regular and its FTLE decays as ln T / T"
            } else {
                ", differs"
            }
        )),
        _ => out.push("RF zero (paper): RF not computed".into()),
    }
    out
}
