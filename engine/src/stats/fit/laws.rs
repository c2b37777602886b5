//! The paper's two laws, P(Γ) = α exp(−βΓ²) and P(λ) = A (λ − λc)^δ, the points they are
//! fitted to, and the bound on λc.

/// The two laws of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum FitModel {
    /// P(Γ) = α exp(−βΓ²); parameters [α, β].
    GammaExponential,
    /// P(λ) = A (λ − λc)^δ for λ > λc, 0 below; parameters [A, λc, δ].
    LengthPowerLaw,
}

impl FitModel {
    /// Parameter names in order, as `summary.json` and the paper's values use them.
    pub fn parameter_names(self) -> &'static [&'static str] {
        match self {
            FitModel::GammaExponential => &["alpha", "beta"],
            FitModel::LengthPowerLaw => &["A", "lambda_c", "delta"],
        }
    }

    /// The range each parameter can take, in [`FitModel::parameter_names`] order: α is P at
    /// Γ = 0, so at most 1; the rate β and the amplitude A are not negative. A bootstrap
    /// interval that leaves it says the data do not bound the parameter (see [`fit_points`]).
    ///
    /// [`fit_points`]: super::fit_points
    pub fn parameter_ranges(self) -> &'static [(f64, f64)] {
        const ANY: (f64, f64) = (f64::NEG_INFINITY, f64::INFINITY);
        match self {
            FitModel::GammaExponential => &[(0.0, 1.0), (0.0, f64::INFINITY)],
            FitModel::LengthPowerLaw => &[(0.0, f64::INFINITY), ANY, ANY],
        }
    }

    /// The law at `x` (Γ or λ) for `params`.
    pub fn evaluate(self, params: &[f64], x: f64) -> f64 {
        match self {
            FitModel::GammaExponential => params[0] * (-params[1] * x * x).exp(),
            FitModel::LengthPowerLaw => {
                if x > params[1] {
                    params[0] * (x - params[1]).powf(params[2])
                } else {
                    0.0
                }
            }
        }
    }

    /// Parses a manifest name (`gamma_exponential`, `length_power_law`).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "gamma_exponential" => Some(FitModel::GammaExponential),
            "length_power_law" => Some(FitModel::LengthPowerLaw),
            _ => None,
        }
    }

    /// The manifest name (inverse of [`FitModel::from_name`]).
    pub fn name(self) -> &'static str {
        match self {
            FitModel::GammaExponential => "gamma_exponential",
            FitModel::LengthPowerLaw => "length_power_law",
        }
    }
}

/// Counts of one realization at one parameter point: what the bootstrap resamples.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RealizationCounts {
    /// Samples after the transient.
    pub samples: usize,
    /// Knotted samples among them.
    pub knotted: usize,
    /// Distinct knotting events (runs of knotted samples).
    pub events: usize,
}

/// One parameter point of a fit: its abscissa, error bar, and per-realization counts. The error
/// bars start the fit and set the pooled variance inflation; the final weights come from the
/// model (see [`fit_points`](super::fit_points)).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FitPoint {
    /// Abscissa: Γ or λ.
    pub x: f64,
    /// Error bar used as the weight (kept fixed across bootstrap replicates).
    pub sigma: f64,
    /// Counts of each realization at this point.
    pub realizations: Vec<RealizationCounts>,
}

impl FitPoint {
    /// Knotted fraction of all samples (NaN without samples).
    pub fn probability(&self) -> f64 {
        let n: usize = self.realizations.iter().map(|r| r.samples).sum();
        let k: usize = self.realizations.iter().map(|r| r.knotted).sum();
        if n == 0 {
            f64::NAN
        } else {
            k as f64 / n as f64
        }
    }
    /// Knotting events over all realizations.
    pub fn events(&self) -> usize {
        self.realizations.iter().map(|r| r.events).sum()
    }
    /// Samples over all realizations.
    pub fn samples(&self) -> usize {
        self.realizations.iter().map(|r| r.samples).sum()
    }
}

/// Smallest abscissa with P > 0 (infinite when none).
pub(super) fn first_knotted(x: &[f64], y: &[f64]) -> f64 {
    x.iter()
        .zip(y)
        .filter(|(_, &yi)| yi > 0.0)
        .map(|(&xi, _)| xi)
        .fold(f64::INFINITY, f64::min)
}

/// The upper bound on λc: knots were seen at the smallest knotted λ, so the threshold lies below
/// it. `None` for laws without a bounded parameter.
pub fn lambda_c_bound(model: FitModel, x: &[f64], y: &[f64]) -> Option<f64> {
    (model == FitModel::LengthPowerLaw).then(|| first_knotted(x, y))
}

/// The law as the solver sees it: NaN (a rejected step) where λc reaches its bound.
pub(super) fn bounded(model: FitModel, bound: Option<f64>) -> impl Fn(&[f64], f64) -> f64 {
    move |theta: &[f64], xi: f64| match bound {
        Some(b) if theta[1] >= b => f64::NAN,
        _ => model.evaluate(theta, xi),
    }
}
