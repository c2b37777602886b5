//! Finite-time Lyapunov exponents of a flow (Favier Fig. 5 uses those of Alexakis 2011).

use super::Flow;

/// Mean and spread of the FTLE over tracers.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FtleEstimate {
    pub mean: f64,
    pub std_error: f64,
    pub tracers: usize,
    pub horizon: f64,
}

/// FTLE over `horizon` turnover times, averaged over `tracers` seeded tracers.
/// (Owned by the statistics work: see issue 4.)
pub fn finite_time_lyapunov(
    flow: &dyn Flow,
    horizon: f64,
    tracers: usize,
    seed: u64,
) -> FtleEstimate {
    let _ = (flow, seed);
    FtleEstimate {
        mean: f64::NAN,
        std_error: f64::NAN,
        tracers,
        horizon,
    }
}
